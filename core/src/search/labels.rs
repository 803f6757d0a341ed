//! The labels of one query's states: the state records (16 bytes, or 8 for
//! the cells of a plain search), the open lists, H and the counts.

use super::{Expansion, Outcome, StateId, Stats};
use crate::heuristic::around_obstacles::ReverseDistance;
use crate::heuristic::closed_form::GoalDistance;
use crate::model::airspace::CellId;
use crate::queue::{DialQueue, RadixHeap};
use crate::rules::Rules;

#[derive(Clone, Copy, Default, bytemuck::Zeroable)]
#[repr(C)]
pub(super) struct Rec {
    /// The label's cost so far, G + A + D ([`crate::rules::cost`]).
    pub(super) cost_so_far: f64,
    pub(super) parent: StateId,
    /// `generation << 1 | closed`; a generation other than the current one
    /// means "not reached in this query".
    pub(super) stamp: u32,
}

// The state record is 16 bytes: the budget per (cell, heading) state.
const _: () = assert!(std::mem::size_of::<Rec>() == 16);

/// The record of a cell in a plain search ([`Rules::is_plain`]), whose
/// states are cells: 8 bytes instead of 16, half the memory that an
/// expansion's loads range over (2 MB for a 512 x 512 map). From the low
/// bits up: the move into the cell plus one (its direction, or
/// [`CellRec::FROM_START`]), the closed bit, the generation (as
/// [`Rec::stamp`]'s: a record of another generation is of another query;
/// 8 bits, so the array is zeroed once in 255 queries), and G in quanta of
/// the move table, exact (G is a sum of lengths that are multiples of the
/// quantum, below 2^49 of them: [`crate::rules::MoveTable`]).
pub(super) struct CellRec;

impl CellRec {
    pub(super) const FROM: u64 = 0x3f;
    pub(super) const FROM_START: u64 = 33;
    pub(super) const CLOSED: u64 = 1 << 6;
    pub(super) const GENERATION_SHIFT: u32 = 7;
    pub(super) const GENERATIONS: u64 = 1 << 8;
    pub(super) const GENERATION: u64 = (Self::GENERATIONS - 1) << Self::GENERATION_SHIFT;
    pub(super) const G_SHIFT: u32 = 15;
}

// G's bits in a cell record are those the move table's quantum leaves it.
const _: () = assert!(64 - CellRec::G_SHIFT == crate::rules::G_BITS);

/// A label offered to a state: its cost, its time (where time is kept),
/// the state it comes from, and the column and row of the state's cell
/// (for H, worked out only if the label is kept).
#[derive(Clone, Copy)]
pub(super) struct Label {
    /// G + A + D from the start ([`crate::rules::cost`]).
    pub(super) cost_so_far: f64,
    pub(super) t: Option<f64>,
    pub(super) parent: StateId,
    pub(super) at: (i64, i64),
}

/// The labels of one query's states, its open list and its counts.
pub(super) struct Labels {
    pub(super) recs: Vec<Rec>,
    /// The label times, where time is kept.
    pub(super) times: Vec<f64>,
    /// The open list: F and the state. A state improved while open has
    /// several entries; the first taken out carries its label's F (the
    /// least of them, as a label only improves), and the rest are skipped
    /// as the state is closed by then.
    pub(super) heap: RadixHeap<StateId>,
    /// The open list of a plain search by cells: F in quanta.
    pub(super) dial: DialQueue<StateId>,
    pub(super) generation: u32,
    /// The records of a plain search ([`CellRec`]), by cell.
    pub(super) cells: Vec<u64>,
    /// The generation of `cells`, in place ([`CellRec::GENERATION`]).
    pub(super) cell_generation: u64,
    /// The move table's quantum, nmi, for G in `cells`.
    pub(super) quantum: f64,
    pub(super) stats: Stats,
    /// H; `None` for Dijkstra's algorithm (H = 0).
    pub(super) to_goal: Option<GoalDistance>,
    /// H around the static obstacles, where moves cost more than their
    /// length or the time matters (`around`): [`crate::heuristic::around_obstacles`].
    pub(super) reverse: ReverseDistance,
    pub(super) around: bool,
}

impl Labels {
    /// H of the states in the cell at column and row `at`.
    #[inline]
    pub(super) fn h(&mut self, rules: &Rules, at: (i64, i64)) -> f64 {
        match self.to_goal {
            None => 0.0,
            Some(_) if self.around => {
                let cell = rules.grid().id(at.0 as u32, at.1 as u32);
                self.reverse.at(rules, cell)
            }
            Some(d) => d.at(at.0, at.1),
        }
    }

    /// [`Self::h`] without working anything out: `None` where the reverse
    /// search has not closed the cell yet.
    pub(super) fn known_h(&self, rules: &Rules, at: (i64, i64)) -> Option<f64> {
        match self.to_goal {
            None => Some(0.0),
            Some(_) if self.around => {
                let cell = rules.grid().id(at.0 as u32, at.1 as u32);
                self.reverse.known(cell)
            }
            Some(d) => Some(d.at(at.0, at.1)),
        }
    }

    /// Counts an expansion of `state` (in `cell`, at `t`, reached at cost
    /// `g`) and, when recording (`last`), starts its record.
    pub(super) fn begin(
        &mut self,
        rules: &Rules,
        last: Option<&mut Expansion>,
        state: StateId,
        cell: CellId,
        g: f64,
        t: f64,
    ) {
        self.stats.expanded += 1;
        let Some(last) = last else {
            return; // not recording
        };
        last.state = state;
        last.cell = cell;
        last.cost_so_far = g;
        let (c, r) = rules.grid().col_row(cell);
        last.h = self.h(rules, (c as i64, r as i64));
        last.t = t;
        last.successors.clear();
    }

    /// Counts a state just put on the open list, and says how.
    #[inline(always)]
    pub(super) fn opened(&mut self, id: StateId, fresh: bool) -> Outcome {
        self.stats.pushed += 1;
        Outcome::kept(id, fresh)
    }

    /// A cost in quanta of the move table, nmi.
    #[inline]
    pub(super) fn nmi(&self, quanta: u64) -> f64 {
        quanta as f64 * self.quantum
    }

    /// G of a cell's record, nmi.
    #[inline]
    pub(super) fn cell_g(&self, r: u64) -> f64 {
        self.nmi(r >> CellRec::G_SHIFT)
    }

    /// Ends an expansion.
    pub(super) fn end(&mut self) {
        self.stats.max_open = self.stats.max_open.max(self.heap.len() + self.dial.len());
    }

    /// Offers a label to a state: it is kept (and the state opened) if the
    /// state is new to this query, or open with a dearer label (cost, then
    /// time). The open list holds F and the state only: the label is the
    /// state's record.
    #[inline(always)]
    pub(super) fn relax(&mut self, rules: &Rules, id: StateId, l: Label) -> Outcome {
        let open = self.generation << 1;
        let rec = &mut self.recs[id as usize];
        if rec.stamp == open | 1 {
            return Outcome::Closed(id);
        }
        let fresh = rec.stamp != open;
        // The label's time is read only on a tie of cost (it is another
        // array).
        let times = &self.times;
        let earlier = || l.t.is_some_and(|t| t < times[id as usize]);
        if !(fresh
            || l.cost_so_far < rec.cost_so_far
            || (l.cost_so_far == rec.cost_so_far && earlier()))
        {
            return Outcome::NotBetter(id);
        }
        *rec = Rec {
            cost_so_far: l.cost_so_far,
            parent: l.parent,
            stamp: open,
        };
        if let Some(t) = l.t {
            self.times[id as usize] = t;
        }
        let h = self.h(rules, l.at);
        self.heap.push(l.cost_so_far + h, id);
        self.opened(id, fresh)
    }
}
