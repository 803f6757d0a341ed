//! What a search holds, for display and tests: its states, labels and H.

use super::labels::CellRec;
use super::{START, Search, StateId, Status};
use crate::model::airspace::CellId;
use crate::rules::StateCost;

/// The label a search holds for a state: its cost so far (G + A + D,
/// [`crate::rules::cost`]) and whether the state was expanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateLabel {
    /// The state ([`START`] for the start).
    pub state: StateId,
    /// The label's cost so far, G + A + D, nmi-equivalents.
    pub cost_so_far: f64,
    /// Whether the state has been expanded.
    pub closed: bool,
}

impl Search {
    /// How many states each cell has (headings times slots); the states of
    /// cell `c` are `c * n .. (c + 1) * n`.
    pub fn states_per_cell(&self) -> usize {
        self.headings * self.slots
    }

    /// `(cell, heading, slot)` of a state; the start is its cell with no
    /// heading. The heading is `None` where the search drops headings.
    #[inline]
    pub fn decode(&self, state: StateId) -> (CellId, Option<usize>, usize) {
        if state == START {
            return (self.rules.start, None, 0);
        }
        if self.headings == 1 && self.slots == 1 {
            return (state, None, 0);
        }
        let s = state as usize;
        let slot = s % self.slots;
        let hd = (s / self.slots) % self.headings;
        let cell = (s / self.slots / self.headings) as CellId;
        (cell, (self.headings > 1).then_some(hd), slot)
    }

    /// H of the states in `cell` as this search has it: 0 for Dijkstra's
    /// algorithm, the octile distance (or straight line) in a plain search,
    /// else the least cost around the static obstacles
    /// ([`crate::heuristic::around_obstacles`]), known once the search has reached the cell
    /// (`None` before; infinite where no way leads to the goal).
    pub fn h(&self, cell: CellId) -> Option<f64> {
        let (c, r) = self.rules.grid().col_row(cell);
        self.labels.known_h(&self.rules, (c as i64, r as i64))
    }

    /// Makes the next [`Search::reset`] work H out afresh, even for rules
    /// with the same static costs (which otherwise go on with what the
    /// last query found): to time or test a query on its own.
    pub fn forget_h(&mut self) {
        if self.labels.around {
            self.labels.reverse.reset(&self.rules);
        }
    }

    /// The expansions of the reverse search behind [`Search::h`] in this
    /// query (0 where H needs none, or the last query's H held).
    pub fn reverse_expanded(&self) -> u64 {
        if self.labels.around {
            self.labels.reverse.expanded()
        } else {
            0
        }
    }

    /// Whether a state has been reached in this query, and if so whether it
    /// was expanded and its cost.
    pub fn label(&self, state: StateId) -> Option<(f64, bool)> {
        if state == START {
            return (self.status != Status::NotStarted).then_some((0.0, true));
        }
        if self.compact() {
            let l = &self.labels;
            let r = l.cells[state as usize];
            return (r & CellRec::GENERATION == l.cell_generation)
                .then(|| (l.cell_g(r), r & CellRec::CLOSED != 0));
        }
        let r = &self.labels.recs[state as usize];
        (r.stamp >> 1 == self.labels.generation).then_some((r.cost_so_far, r.stamp & 1 == 1))
    }

    /// Whether states have [`CellRec`] records: a plain search, state by
    /// state.
    #[inline]
    pub(super) fn compact(&self) -> bool {
        self.plain && !self.jumping
    }

    /// The state a state's label comes from.
    pub(super) fn parent(&self, state: StateId) -> StateId {
        if !self.compact() {
            return self.labels.recs[state as usize].parent;
        }
        match self.labels.cells[state as usize] & CellRec::FROM {
            CellRec::FROM_START => START,
            d => (state as isize - self.rules.table().step(d as usize - 1).id_delta) as StateId,
        }
    }

    /// Every state reached in this query, with its cost and whether it was
    /// expanded (a scan of the whole array: for display, not for speed).
    pub fn reached(&self) -> impl Iterator<Item = (StateId, f64, bool)> + '_ {
        let states = self.rules.grid().cell_count() * self.headings * self.slots;
        (0..states as StateId).filter_map(|s| self.label(s).map(|(g, closed)| (s, g, closed)))
    }

    /// The cheapest label this query holds for a cell, over its headings
    /// and time slots (the first of equal ones), or the start's label for
    /// the start cell; `None` where no state of the cell was reached.
    pub fn best_label(&self, cell: CellId) -> Option<StateLabel> {
        let label = |state| {
            self.label(state).map(|(cost_so_far, closed)| StateLabel {
                state,
                cost_so_far,
                closed,
            })
        };
        if cell == self.rules.start
            && let Some(l) = label(START)
        {
            return Some(l);
        }
        let per_cell = self.states_per_cell();
        let base = cell as usize * per_cell;
        (base..base + per_cell)
            .filter_map(|s| label(s as StateId))
            .min_by(|a, b| a.cost_so_far.total_cmp(&b.cost_so_far))
    }

    /// F = G + H + A + D of a reached state: the terms of the best route
    /// known to it ([`Search::route_to`], [`crate::rules::Rules::terms`]),
    /// its label's cost and H of its cell ([`Search::h`]); `None` where the
    /// state was not reached in this query.
    pub fn cost_of(&self, state: StateId) -> Option<StateCost> {
        let (cost_so_far, _) = self.label(state)?;
        let (cell, _, _) = self.decode(state);
        Some(StateCost {
            terms: self.rules.terms(&self.route_to(state).cells),
            cost_so_far,
            h: self.h(cell),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::model::airspace::CellId;
    use crate::search::{Search, SearchOptions, Step};

    fn case1() -> Search {
        Search::new(crate::rules::case1(), SearchOptions::default()).unwrap()
    }

    #[test]
    fn the_cost_of_an_expanded_state_is_its_label_and_h() {
        let mut search = case1();
        let mut expanded = 0;
        while let Step::Expanded(e) = search.step() {
            let (state, cost_so_far, h) = (e.state, e.cost_so_far, e.h);
            let c = search.cost_of(state).expect("an expanded state is reached");
            assert_eq!(c.cost_so_far, cost_so_far);
            assert_eq!(c.h, Some(h));
            assert_eq!(c.f(), Some(cost_so_far + h));
            assert!((c.terms.total - cost_so_far).abs() < 1e-9, "{c:?}");
            expanded += 1;
        }
        assert!(expanded > 100);
        let route = search.route().expect("case 1 has a route");
        let goal = search.best_label(search.rules().goal).unwrap();
        let c = search.cost_of(goal.state).unwrap();
        assert_eq!(c.terms, search.rules().terms(&route.cells));
        assert_eq!(c.cost_so_far, route.cost);
        assert_eq!(c.f(), Some(route.cost), "H is 0 at the goal");
    }

    #[test]
    fn the_best_label_of_a_cell_is_its_cheapest_state() {
        let mut search = case1();
        assert_eq!(search.best_label(search.rules().start), None);
        for _ in 0..60 {
            search.step();
        }
        let rules = search.rules().clone();
        let (mut reached, mut cells) = (0, 0);
        // The start state is not in the state array (`reached`): its cell
        // is checked below.
        for cell in (0..rules.grid().cell_count() as CellId).filter(|&c| c != rules.start) {
            let cheapest = search
                .reached()
                .filter(|&(s, _, _)| search.decode(s).0 == cell)
                .map(|(_, g, _)| g)
                .min_by(f64::total_cmp);
            let best = search.best_label(cell);
            assert_eq!(best.map(|l| l.cost_so_far), cheapest, "cell {cell}");
            if let Some(l) = best {
                assert_eq!(search.decode(l.state).0, cell);
                assert_eq!(search.label(l.state), Some((l.cost_so_far, l.closed)));
                assert!(search.cost_of(l.state).is_some());
                reached += 1;
            } else {
                cells += 1;
            }
        }
        assert!(reached > 60 && cells > 0, "{reached} reached, {cells} not");
        let start = search.best_label(rules.start).unwrap();
        assert_eq!(
            (start.state, start.cost_so_far, start.closed),
            (crate::search::START, 0.0, true)
        );
        assert_eq!(
            search.cost_of(start.state).unwrap().terms,
            Default::default()
        );
    }
}
