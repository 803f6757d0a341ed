//! H(n) around the static obstacles: the least cost from a cell to the goal
//! when only what never changes counts (the static areas and weather, Dmax,
//! the lengths and the deviation cost), found lazily by a reverse
//! resumable A* (Silver, "Cooperative Pathfinding", AIIDE 2005).
//!
//! The straight line to the goal ignores everything between: where a
//! prohibited area lies across it, A* expands every state in front of the
//! area whose straight line is short before it turns to go round; and it
//! ignores the deviation cost and Dmax. This H is the exact least cost of
//! a relaxed problem (no turn limit, no turn cost, nothing that moves), so
//! it never overestimates a route's cost ([`Rules::static_cost`]) and is
//! consistent: a move costs at least the drop in H it makes. Where areas
//! lie across the straight line (the paper's case 1, or a grid of random
//! areas with a Dmax corridor), the search expands far fewer states with
//! it than with the straight line.
//!
//! The reverse search runs from the goal towards the start over the moves
//! reversed, with the straight line to the start as its own H, so that the
//! first cells asked for (around the start) cost only a corridor. It stops
//! as soon as the cell asked for is closed, and resumes when a cell not
//! closed yet is asked for. To close a cell it closes every cell of a
//! lower reverse F first: a few times the cells that the forward search
//! reaches, about as much work as the forward search itself. A cell that it never reaches cannot reach
//! the goal, and its H is infinite (no route leads on from it).
//!
//! What it found holds for every query whose rules have the same static
//! costs ([`Rules::same_static_costs`]), so a search goes on with it
//! (`ReverseDistance::keep`) rather than start again.

use crate::model::airspace::CellId;
use crate::model::geometry::v2;
use crate::queue::RadixHeap;
use crate::rules::Rules;

/// What H gives up to the rounding of sums: the reverse search adds the
/// same costs in another order than the forward search does. 1e-10 of a
/// cost covers the rounding of sums of a million moves.
const MARGIN: f64 = 1.0 - 1e-10;

/// The reverse resumable A* of one query, and its buffers, which are kept
/// from query to query ([`ReverseDistance::reset`]).
#[derive(Clone, Debug, Default)]
pub struct ReverseDistance {
    /// The least cost to the goal found so far, by cell (valid where the
    /// cell's stamp is of this query).
    cost: Vec<f64>,
    /// `generation << 1 | closed`; another generation means "not reached
    /// in this query".
    stamp: Vec<u32>,
    generation: u32,
    open: RadixHeap<CellId>,
    /// The start's column and row, for the reverse search's H.
    start: (f64, f64),
    /// Expansions of the reverse search in this query.
    expanded: u64,
}

impl ReverseDistance {
    /// An empty reverse search, with no buffers: [`ReverseDistance::reset`]
    /// must come before [`ReverseDistance::at`], which panics on a cell
    /// outside its buffers.
    pub fn new() -> ReverseDistance {
        ReverseDistance::default()
    }

    /// Goes on with the reverse search of the last query in a new one
    /// whose rules have the same static costs ([`Rules::same_static_costs`]):
    /// what it found holds. Only the count of expansions starts again.
    pub(crate) fn keep(&mut self) {
        self.expanded = 0;
    }

    /// Starts the reverse search of a query: only the goal is known.
    pub fn reset(&mut self, rules: &Rules) {
        let n = rules.grid().cell_count();
        if self.stamp.len() < n {
            self.stamp = vec![0; n];
            self.cost = vec![0.0; n];
            self.generation = 0;
        }
        self.generation += 1;
        if self.generation >= 1 << 31 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        self.open.clear();
        let (c, r) = rules.grid().col_row(rules.start);
        self.start = (c as f64, r as f64);
        self.expanded = 0;
        let goal = rules.goal as usize;
        self.cost[goal] = 0.0;
        self.stamp[goal] = self.generation << 1;
        self.open.push(self.h(rules, rules.goal), rules.goal);
    }

    /// The reverse search's own H: the straight line to the start, which no
    /// move's length is below, shrunk against the rounding. In cells, then
    /// nmi, so that it is finite on grids of any cell size.
    #[inline]
    fn h(&self, rules: &Rules, cell: CellId) -> f64 {
        let (c, r) = rules.grid().col_row(cell);
        let (dx, dy) = (c as f64 - self.start.0, r as f64 - self.start.1);
        (dx * dx + dy * dy).sqrt() * rules.grid().cell_nmi * MARGIN
    }

    /// The least cost from `cell` to the goal over the static obstacles
    /// (infinite where there is no way), less 1e-10 of it against the
    /// rounding: H of every state in the cell. Runs the reverse search on
    /// until the cell is closed.
    pub fn at(&mut self, rules: &Rules, cell: CellId) -> f64 {
        let closed = self.generation << 1 | 1;
        while self.stamp[cell as usize] != closed {
            if !self.expand_next(rules) {
                return f64::INFINITY;
            }
        }
        self.cost[cell as usize] * MARGIN
    }

    /// H of `cell` if the reverse search has closed it, or infinite if it
    /// has closed every cell that has a way to the goal and not this one.
    pub(crate) fn known(&self, cell: CellId) -> Option<f64> {
        let closed = self.generation << 1 | 1;
        if self.stamp.get(cell as usize) == Some(&closed) {
            return Some(self.cost[cell as usize] * MARGIN);
        }
        self.open.is_empty().then_some(f64::INFINITY)
    }

    /// Expansions of the reverse search in this query.
    pub(crate) fn expanded(&self) -> u64 {
        self.expanded
    }

    /// Closes the next cell of the reverse search and offers its cost to
    /// the cells that reach it in one move; `false` once none is left.
    fn expand_next(&mut self, rules: &Rules) -> bool {
        let open = self.generation << 1;
        let to = loop {
            let Some((_, cell)) = self.open.pop() else {
                return false;
            };
            if self.stamp[cell as usize] == open {
                break cell;
            }
        };
        self.stamp[to as usize] = open | 1;
        self.expanded += 1;
        let grid = rules.grid();
        let (c, r) = grid.col_row(to);
        let b = v2(
            (c as f64 + 0.5) * grid.cell_nmi,
            (r as f64 + 0.5) * grid.cell_nmi,
        );
        // Every move into the cell ends at `b`: one deviation for all.
        let Some(deviation) = rules.static_deviation(b) else {
            return true; // beyond Dmax: no move may end here
        };
        let to_cost = self.cost[to as usize];
        let obstacles = rules.static_obstacles();
        let table = rules.table();
        // Away from the edges every move into the cell is from inside.
        let k = table.reach;
        let interior = c >= k && r >= k && c + k < grid.cols && r + k < grid.rows;
        for dir in 0..rules.moves().len() {
            let step = table.step(dir);
            let from = if interior {
                (to as isize - step.id_delta) as CellId
            } else {
                match grid.checked_id(c as i64 - step.dx as i64, r as i64 - step.dy as i64) {
                    Some(from) => from,
                    None => continue,
                }
            };
            let s = self.stamp[from as usize];
            if s == open | 1 {
                continue;
            }
            let Some(m) = rules.static_cost_at(obstacles.masks(from), dir, deviation) else {
                continue;
            };
            let cost = to_cost + m;
            if s != open || cost < self.cost[from as usize] {
                self.cost[from as usize] = cost;
                self.stamp[from as usize] = open;
                self.open.push(cost + self.h(rules, from), from);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::moves::Neighborhood;
    use crate::random::{RandomSpec, random_scenario};
    use crate::scenario::Scenario;

    /// The least static cost from every cell to the goal by a plain
    /// Dijkstra over all cells (no H, no resuming): what the reverse search
    /// must give, whatever order the cells are asked for in.
    fn full_dijkstra(rules: &Rules) -> Vec<f64> {
        let grid = rules.grid();
        let mut cost = vec![f64::INFINITY; grid.cell_count()];
        let mut done = vec![false; grid.cell_count()];
        cost[rules.goal as usize] = 0.0;
        // O(n^2) selection: small grids, and nothing shared with the heap.
        while let Some(y) = (0..grid.cell_count())
            .filter(|&i| !done[i] && cost[i].is_finite())
            .min_by(|&a, &b| cost[a].total_cmp(&cost[b]))
        {
            done[y] = true;
            let b = grid.centre(y as CellId);
            let (c, r) = grid.col_row(y as CellId);
            for dir in 0..rules.moves().len() {
                let s = rules.table().step(dir);
                let Some(x) = grid.checked_id(c as i64 - s.dx as i64, r as i64 - s.dy as i64)
                else {
                    continue;
                };
                let masks = rules.static_obstacles().masks(x);
                if let Some(m) = rules.static_cost(masks, dir, b) {
                    cost[x as usize] = cost[x as usize].min(cost[y] + m);
                }
            }
        }
        cost
    }

    fn scenarios() -> Vec<Scenario> {
        let mut out = Vec::new();
        for seed in 0..6 {
            let spec = RandomSpec {
                seed,
                cols: 24,
                rows: 18,
                restricted: 6,
                ..RandomSpec::default()
            };
            let mut s = random_scenario(&spec).expect("a random scenario");
            s.search.neighborhood =
                [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32][seed as usize % 3];
            if seed % 2 == 1 {
                s.limits.dmax_nmi = Some(9.0);
            }
            out.push(s);
        }
        out
    }

    #[test]
    fn the_lazy_reverse_search_gives_the_least_static_cost_in_any_order() {
        let mut reverse = ReverseDistance::new();
        for (i, s) in scenarios().iter().enumerate() {
            let rules = Rules::for_scenario(s).unwrap();
            let exact = full_dijkstra(&rules);
            let n = rules.grid().cell_count() as CellId;
            // From the start outwards, and in a scattered order, in one
            // query each (the buffers are reused).
            for order in [
                (0..n).collect::<Vec<_>>(),
                (0..n).map(|k| (k * 7919 + i as CellId) % n).collect(),
            ] {
                reverse.reset(&rules);
                assert_eq!(
                    reverse.known(rules.goal),
                    None,
                    "nothing closed before asked"
                );
                for &cell in &order {
                    let h = reverse.at(&rules, cell);
                    let want = exact[cell as usize];
                    if want.is_infinite() {
                        assert!(
                            h.is_infinite(),
                            "scenario {i} cell {cell}: {h}, none expected"
                        );
                    } else {
                        assert!(
                            h <= want && h >= want * (1.0 - 1e-9),
                            "scenario {i} cell {cell}: {h} vs {want}"
                        );
                        assert_eq!(reverse.known(cell), Some(h));
                    }
                }
            }
        }
    }

    /// Every move the rules allow ([`Rules::check`], from every heading it
    /// may be flown in with, at several times) costs at least its static
    /// cost, and H is consistent over it: no forward move is one that the
    /// reverse search forbids or prices higher.
    #[test]
    fn h_is_consistent_over_every_move_the_rules_allow() {
        let mut reverse = ReverseDistance::new();
        let mut checked = 0;
        for s in scenarios() {
            let rules = Rules::for_scenario(&s).unwrap();
            assert!(rules.time.is_some(), "traffic and weather move");
            reverse.reset(&rules);
            let d = rules.moves().len();
            for x in 0..rules.grid().cell_count() as CellId {
                let hx = reverse.at(&rules, x);
                for dir in 0..d {
                    let Some(y) = rules.target(x, dir) else {
                        continue;
                    };
                    let hy = reverse.at(&rules, y);
                    for incoming in std::iter::once(None).chain((0..d).map(Some)) {
                        for t in [0.0, 40.0, 300.0] {
                            let Ok(m) = rules.check(x, incoming, dir, y, t) else {
                                continue;
                            };
                            let masks = rules.static_obstacles().masks(x);
                            let floor = rules.static_cost(masks, dir, rules.grid().centre(y));
                            assert!(
                                floor.is_some_and(|f| f <= m.cost),
                                "{x} -> {y}: {floor:?} vs {m:?}"
                            );
                            assert!(hx <= m.cost + hy, "{x} -> {y}: {hx} > {} + {hy}", m.cost);
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 100_000, "{checked} moves checked");
    }

    /// The reverse search's own H stays finite and ordered on grids of any
    /// cell size (it is worked out in cells): H is the least static cost
    /// on a walled grid of cells of 1e-3 to 1e3 nmi, the sizes a scenario
    /// may have.
    #[test]
    fn h_is_exact_on_grids_of_any_cell_size() {
        let mut reverse = ReverseDistance::new();
        for cell in [1e-3, 1.0, 7.3, 1e3] {
            let text = format!(
                "name = \"wall\"\n[grid]\ncols = 12\nrows = 9\ncell_nmi = {cell:e}\n\
                 [aircraft]\nstart = [{:e}, {:e}]\ngoal = [{:e}, {:e}]\nspeed_kt = 450.0\n\
                 [limits]\namax_deg = 90.0\n[cost]\nturn_weight = 0.01\ndeviation_weight = 0.0\n\
                 [search]\nneighborhood = 8\n\
                 [[restricted]]\nname = \"w\"\ncells = [[6, 0], [6, 1], [6, 2], [6, 3], [6, 4], [6, 5], [6, 6], [6, 7]]\n",
                0.5 * cell,
                4.5 * cell,
                11.5 * cell,
                4.5 * cell
            );
            let s = Scenario::from_toml("wall", &text).expect("valid");
            let rules = Rules::for_scenario(&s).unwrap();
            let exact = full_dijkstra(&rules);
            reverse.reset(&rules);
            for c in 0..rules.grid().cell_count() as CellId {
                let (h, want) = (reverse.at(&rules, c), exact[c as usize]);
                assert!(
                    h <= want && h >= want * (1.0 - 1e-9) || h == want,
                    "cells of {cell:e} nmi, cell {c}: {h:e} vs {want:e}"
                );
            }
        }
    }

    #[test]
    fn a_walled_in_cell_has_no_way_to_the_goal() {
        let text = crate::scenario::CASE1_TOML.replace(
            "[[restricted]]",
            "[[restricted]]\nname = \"wall\"\nkind = \"restricted\"\n\
             cells = [[4, 4], [5, 4], [6, 4], [4, 5], [6, 5], [4, 6], [5, 6], [6, 6]]\n\n[[restricted]]",
        );
        let s = Scenario::from_toml("walled", &text).expect("valid");
        let rules = Rules::for_scenario(&s).unwrap();
        let mut reverse = ReverseDistance::new();
        reverse.reset(&rules);
        assert_eq!(reverse.at(&rules, rules.goal), 0.0);
        let inside = rules.grid().id(5, 5);
        assert!(reverse.at(&rules, inside).is_infinite());
        // Finding that out took the whole reachable area, once.
        let all = reverse.expanded();
        assert!(reverse.at(&rules, rules.start).is_finite());
        assert_eq!(reverse.expanded(), all);
    }
}
