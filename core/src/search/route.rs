//! A route found, and how the search reads it off its labels.

use super::{NONE, START, Search, StateId, Status};
use crate::model::airspace::CellId;
use crate::model::geometry::Vec2;
use crate::rules::Rules;

/// A route found: its cells and the times it reaches them.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The cells from the start to the goal, each one move from the last (the
    /// start alone where it is the goal).
    pub cells: Vec<CellId>,
    /// Seconds, the same length as `cells`.
    pub times: Vec<f64>,
    /// The cost the search gave it (G + A + D at the goal).
    pub cost: f64,
}

/// A node of a route: its cell, the cell's centre and the time the route
/// reaches it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// The cell, `row * cols + col`.
    pub cell: CellId,
    /// The cell's centre, nmi.
    pub position: Vec2,
    /// Seconds.
    pub t_s: f64,
}

impl Route {
    /// The route's nodes in order, with their positions under `rules` (the
    /// rules it was planned by) and times.
    pub fn waypoints<'a>(
        &'a self,
        rules: &'a Rules,
    ) -> impl ExactSizeIterator<Item = Waypoint> + Clone + 'a {
        self.cells
            .iter()
            .zip(&self.times)
            .map(|(&cell, &t_s)| Waypoint {
                cell,
                position: rules.grid().centre(cell),
                t_s,
            })
    }
}

impl Search {
    /// The route found, once the search has found the goal.
    pub fn route(&self) -> Option<Route> {
        match self.status {
            Status::Found(goal) => Some(self.route_to(goal)),
            _ => None,
        }
    }

    /// The best known route from the start to a reached state.
    pub fn route_to(&self, state: StateId) -> Route {
        // Each buffer is made at its final size: a plan allocates its route
        // and nothing else.
        let chain = std::iter::successors(Some(state), |&s| (s != START).then(|| self.parent(s)));
        let mut ids: Vec<StateId> = Vec::with_capacity(chain.clone().count());
        ids.extend(chain);
        debug_assert!(!ids.contains(&NONE));
        ids.reverse();
        let mut cells: Vec<CellId> = ids.iter().map(|&s| self.decode(s).0).collect();
        if self.jumping {
            // Fill in the straight runs between jump points.
            let g = self.rules.grid();
            let run = |w: &[CellId]| {
                let ((c0, r0), (c1, r1)) = (g.col_row(w[0]), g.col_row(w[1]));
                (
                    (c0, r0),
                    (c1, r1),
                    c0.abs_diff(c1).max(r0.abs_diff(r1)) as usize,
                )
            };
            let mut full =
                Vec::with_capacity(1 + cells.windows(2).map(|w| run(w).2).sum::<usize>());
            full.push(cells[0]);
            for w in cells.windows(2) {
                let ((c0, r0), (c1, r1), steps) = run(w);
                let (dx, dy) = (
                    (c1 as i64 - c0 as i64).signum(),
                    (r1 as i64 - r0 as i64).signum(),
                );
                full.extend(
                    (1..=steps as i64)
                        .map(|k| g.id((c0 as i64 + k * dx) as u32, (r0 as i64 + k * dy) as u32)),
                );
            }
            cells = full;
        }
        let times = if self.rules.time.is_some() {
            ids.iter().map(|&s| self.time_of(s)).collect()
        } else {
            let v = self.rules.speed_nmi_s();
            let mut t = self.rules.t0;
            let mut out = Vec::with_capacity(cells.len());
            out.push(t);
            for w in cells.windows(2) {
                t += (self.rules.grid().centre(w[1]) - self.rules.grid().centre(w[0])).norm() / v;
                out.push(t);
            }
            out
        };
        let cost = self.label(state).map_or(0.0, |l| l.0);
        Route { cells, times, cost }
    }
}

#[cfg(test)]
mod tests {
    use crate::plan::plan;
    use crate::search::SearchOptions;

    #[test]
    fn waypoints_are_the_cells_centres_at_the_route_times() {
        let rules = crate::rules::case1();
        let route = plan(&rules, SearchOptions::default())
            .unwrap()
            .into_route()
            .unwrap();
        let w: Vec<_> = route.waypoints(&rules).collect();
        assert_eq!(w.len(), route.cells.len());
        assert_eq!(route.waypoints(&rules).len(), route.cells.len());
        for (i, w) in w.iter().enumerate() {
            assert_eq!(w.cell, route.cells[i]);
            assert_eq!(w.position, rules.grid().centre(w.cell));
            assert_eq!(w.t_s, route.times[i]);
        }
        assert_eq!((w[0].cell, w[0].t_s), (rules.start, rules.t0));
        assert_eq!(w.last().unwrap().cell, rules.goal);
        assert!(w.windows(2).all(|p| p[0].t_s < p[1].t_s));
    }
}
