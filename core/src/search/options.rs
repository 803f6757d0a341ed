//! How a search runs: which H it uses and when it jumps, as types rather
//! than flags ([`SearchOptions`]).

/// Which H, the estimate of the cost to go, a search uses
/// ([`crate::heuristic`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Heuristic {
    /// A* with the best H the search has: in a plain search
    /// ([`crate::rules::Rules::is_plain`]) the closed form (the octile
    /// distance with 8 directions, else the straight line), otherwise the
    /// least cost around the static obstacles
    /// ([`crate::heuristic::around_obstacles`]). What every plan does.
    #[default]
    Best,
    /// A* with the closed form alone
    /// ([`crate::heuristic::closed_form::GoalDistance`]), even where the
    /// rules are not plain.
    StraightLine,
    /// Dijkstra's algorithm: H = 0.
    Dijkstra,
}

/// Whether [`Search::run`](crate::search::Search::run) searches by jump
/// points where they are exact
/// ([`Search::can_jump`](crate::search::Search::can_jump)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JumpPoints {
    /// Never: always the plain search, state by state.
    Off,
    /// Where they pay ([`crate::rules::JumpBits::pays`]): on grids open
    /// enough that they are faster than the plain search. What every plan
    /// does.
    #[default]
    Auto,
    /// Wherever they are exact.
    On,
}

/// How a search runs. [`SearchOptions::default`] is what every plan does:
/// the best H, and jump points where they pay.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SearchOptions {
    /// Which H the search uses.
    pub heuristic: Heuristic,
    /// When [`Search::run`](crate::search::Search::run) searches by jump
    /// points.
    pub jump_points: JumpPoints,
}

impl SearchOptions {
    /// Dijkstra's algorithm (H = 0), jump points as by default.
    pub fn dijkstra() -> SearchOptions {
        SearchOptions {
            heuristic: Heuristic::Dijkstra,
            ..SearchOptions::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::plan;

    #[test]
    fn every_heuristic_finds_the_least_cost_and_the_best_expands_least() {
        let rules = crate::rules::case1();
        assert!(!rules.is_plain());
        let run = |heuristic| {
            let options = SearchOptions {
                heuristic,
                ..SearchOptions::default()
            };
            let p = plan(&rules, options).unwrap();
            (
                p.route().expect("case 1 has a route").cost,
                p.stats.expanded,
            )
        };
        let (best, straight, dijkstra) = (
            run(Heuristic::Best),
            run(Heuristic::StraightLine),
            run(Heuristic::Dijkstra),
        );
        assert_eq!(best, run(SearchOptions::default().heuristic));
        for (cost, _) in [straight, dijkstra] {
            assert!((cost - best.0).abs() < 1e-9, "{cost} against {}", best.0);
        }
        assert!(best.1 < straight.1 && straight.1 < dijkstra.1);
    }
}
