//! The cost of a move and of a route.

use super::Rules;
use crate::model::airspace::CellId;

/// What a move costs, when it is allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveCost {
    pub length_nmi: f64,
    pub turn_deg: f64,
    /// Deviation of the end node from the reference route, nmi.
    pub deviation_nmi: f64,
    /// The move's share of the route cost.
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

impl Rules {
    /// D of a move of `length_nmi` whose end deviates `deviation_nmi`.
    #[inline(always)]
    pub(super) fn deviation_cost(&self, length_nmi: f64, deviation_nmi: f64) -> f64 {
        self.cost.deviation_weight * length_nmi * deviation_nmi
    }

    /// The cost terms of a route given by its cells (consecutive cells one
    /// move apart), without checking the rules.
    pub fn terms(&self, cells: &[CellId]) -> Terms {
        let mut t = Terms::default();
        let mut incoming = None;
        for w in cells.windows(2) {
            let (ca, ra) = self.grid.col_row(w[0]);
            let (cb, rb) = self.grid.col_row(w[1]);
            let dir = self
                .moves
                .index_of(cb as i32 - ca as i32, rb as i32 - ra as i32)
                .expect("consecutive route cells are one move apart");
            let len = self.table.step(dir).length_nmi;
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
