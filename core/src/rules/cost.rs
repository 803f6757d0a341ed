//! The cost model, in one place: a route is judged by
//! F = G + H + A + D, all in nmi-equivalents, where for each move
//! - G, the distance: its length (as the move table has it, a multiple of
//!   its quantum), nmi;
//! - A, the turning cost: `turn_weight * turn_deg`, the turn from the
//!   incoming direction (or from the initial heading, at the start);
//! - D, the deviation cost: `deviation_weight * length * deviation`, the
//!   deviation being the end node's distance from the reference route;
//!
//! and H is the admissible estimate of the G + A + D still to go
//! ([`crate::heuristic`]), 0 at the goal.
//!
//! A move's own G + A + D is [`MoveCost`], worked out by
//! [`Rules::move_cost`] (the one formula); a label of the search holds the
//! sum over the moves so far, its cost so far
//! ([`crate::search::Expansion::cost_so_far`]), and the open list orders
//! by cost so far + H. [`Terms`] splits a route's cost into G, A and D
//! again ([`Rules::terms`]), and [`StateCost`] gives the terms of a state
//! of a search ([`crate::search::Search::cost_of`]).

use super::Rules;
use crate::model::airspace::CellId;

/// What a move costs, when it is allowed: its G + A + D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveCost {
    /// G: the move's length as the move table has it (rounded up to a
    /// multiple of its quantum), nmi.
    pub length_nmi: f64,
    /// The turn the move makes, degrees, `0..=180`, as
    /// [`Rules::turn_judged`] has it (0 where headings do not matter).
    pub turn_deg: f64,
    /// Deviation of the end node from the reference route, nmi.
    pub deviation_nmi: f64,
    /// The move's share of the route cost: `length_nmi + turn_weight *
    /// turn_deg + deviation_weight * length_nmi * deviation_nmi`.
    pub cost: f64,
}

/// The terms of the cost of a route: F = G + A + D at the goal (H = 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    /// G: distance flown, nmi.
    pub distance_nmi: f64,
    /// Sum of the turn angles, degrees.
    pub turn_deg: f64,
    /// A: `turn_weight * turn_deg`.
    pub turn_cost: f64,
    /// Sum over moves of length * deviation of the end node, nmi^2.
    pub deviation: f64,
    /// D: `deviation_weight * deviation`.
    pub deviation_cost: f64,
    /// G + A + D.
    pub total: f64,
}

/// F = G + H + A + D of a state of a search
/// ([`crate::search::Search::cost_of`]): the terms of the best route known
/// to it, and H from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateCost {
    /// G, A and D of the best route known to the state, worked out again
    /// from its cells ([`Rules::terms`]).
    pub terms: Terms,
    /// G + A + D as the search summed it, move by move: its label's cost.
    /// It is `terms.total` but for the rounding of the sums.
    pub cost_so_far: f64,
    /// H of the state's cell, as far as the search knows it
    /// ([`crate::search::Search::h`]).
    pub h: Option<f64>,
}

impl StateCost {
    /// F = G + H + A + D, the key the open list orders the state by: its
    /// cost so far plus H (where H is known).
    pub fn f(&self) -> Option<f64> {
        self.h.map(|h| self.cost_so_far + h)
    }
}

impl Rules {
    /// What a move of `length_nmi` that turns `turn_deg` and ends
    /// `deviation_nmi` from the reference route costs: G + A + D.
    #[inline(always)]
    pub fn move_cost(&self, length_nmi: f64, turn_deg: f64, deviation_nmi: f64) -> MoveCost {
        let cost = length_nmi
            + self.cost.turn_weight * turn_deg
            + self.deviation_cost(length_nmi, deviation_nmi);
        MoveCost {
            length_nmi,
            turn_deg,
            deviation_nmi,
            cost,
        }
    }

    /// [`Rules::move_cost`] without the turn, whatever the heading: G + D,
    /// the least a move costs ([`Rules::static_cost`]).
    #[inline(always)]
    pub(super) fn static_move_cost(&self, length_nmi: f64, deviation_nmi: f64) -> f64 {
        length_nmi + self.deviation_cost(length_nmi, deviation_nmi)
    }

    /// D of a move of `length_nmi` whose end deviates `deviation_nmi`.
    #[inline(always)]
    fn deviation_cost(&self, length_nmi: f64, deviation_nmi: f64) -> f64 {
        self.cost.deviation_weight * length_nmi * deviation_nmi
    }

    /// The cost terms of a route given by its cells (consecutive cells one
    /// move apart), without checking the rules.
    pub fn terms(&self, cells: &[CellId]) -> Terms {
        let mut t = Terms::default();
        let mut incoming = None;
        for w in cells.windows(2) {
            let (ca, ra) = self.grid().col_row(w[0]);
            let (cb, rb) = self.grid().col_row(w[1]);
            let dir = self
                .moves()
                .index_of(cb as i32 - ca as i32, rb as i32 - ra as i32)
                .expect("consecutive route cells are one move apart");
            let len = self.table().step(dir).length_nmi;
            let turn = self.turn(incoming, dir);
            t.distance_nmi += len;
            t.turn_deg += turn;
            t.deviation += len * self.deviation(w[1]);
            incoming = Some(dir);
        }
        t.turn_cost = self.cost.turn_weight * t.turn_deg;
        t.deviation_cost = self.cost.deviation_weight * t.deviation;
        t.total = t.distance_nmi + t.turn_cost + t.deviation_cost;
        t
    }
}
