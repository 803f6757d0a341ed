//! What a search holds, for display and tests: its states, labels and H.

use super::labels::CellRec;
use super::{START, Search, StateId, Status};
use crate::model::airspace::CellId;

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
        let (c, r) = self.rules.grid.col_row(cell);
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
        (r.stamp >> 1 == self.labels.generation).then_some((r.g, r.stamp & 1 == 1))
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
            d => (state as isize - self.rules.table.step(d as usize - 1).id_delta) as StateId,
        }
    }

    /// Every state reached in this query, with its cost and whether it was
    /// expanded (a scan of the whole array: for display, not for speed).
    pub fn reached(&self) -> impl Iterator<Item = (StateId, f64, bool)> + '_ {
        let states = self.rules.grid.cell_count() * self.headings * self.slots;
        (0..states as StateId).filter_map(|s| self.label(s).map(|(g, closed)| (s, g, closed)))
    }
}
