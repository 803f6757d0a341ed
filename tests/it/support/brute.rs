//! Brute-force reference searches, built on the checker's own rule tests.
//!
//! - [`bellman_ford`], for scenarios where nothing moves: exhaustive
//!   relaxation over (cell, incoming move) states (plus the start) until
//!   nothing changes. This is the exact optimum over all routes.
//! - [`naive_dijkstra`], for scenarios with traffic or moving weather: a
//!   plain Dijkstra (H = 0) over the planner's documented state space
//!   (cell, incoming move, time slot), where each state keeps only its
//!   cheapest label (cost, then time) and only that label is extended.

use super::checker::{Checker, MoveFacts, P};
use skyroute_core::model::airspace::CellId;
use std::collections::{BTreeSet, HashMap};

/// The figures of every (cell, move) that are neither heading- nor
/// time-dependent: `table[cell * D + k]`.
fn static_table(ck: &Checker, moves: &[(i32, i32)]) -> Vec<Option<MoveFacts>> {
    let n = ck.grid.cell_count();
    let mut t = Vec::with_capacity(n * moves.len());
    for c in 0..n as CellId {
        for &d in moves {
            t.push(ck.static_facts(c, d));
        }
    }
    t
}

/// The exact least cost of a route in a static scenario, `None` if there is
/// no route.
pub fn bellman_ford(ck: &Checker) -> Option<f64> {
    assert!(!ck.timed(), "bellman_ford is for static scenarios");
    if ck.start == ck.goal {
        return Some(0.0);
    }
    let moves = ck.moves();
    let nd = moves.len();
    let table = static_table(ck, &moves);
    let n = ck.grid.cell_count();
    let mut dist = vec![f64::INFINITY; n * nd];
    // Relax every move out of a node whose incoming move is `incoming`.
    let relax = |dist: &mut Vec<f64>, from: CellId, incoming: Option<usize>, g: f64| -> bool {
        let mut changed = false;
        for (k, &d) in moves.iter().enumerate() {
            let Some(f) = &table[from as usize * nd + k] else {
                continue;
            };
            if !f.broken.is_empty() {
                continue;
            }
            let turn = ck.turn(incoming.map(|i| moves[i]), d);
            if !ck.turn_ok(turn) {
                continue;
            }
            let g2 = g + ck.move_cost(f.len, turn, f.dev);
            let slot = &mut dist[f.to as usize * nd + k];
            if g2 < *slot {
                *slot = g2;
                changed = true;
            }
        }
        changed
    };
    relax(&mut dist, ck.start, None, 0.0);
    loop {
        let mut changed = false;
        for s in 0..n * nd {
            let g = dist[s];
            if g.is_finite() {
                changed |= relax(&mut dist, (s / nd) as CellId, Some(s % nd), g);
            }
        }
        if !changed {
            break;
        }
    }
    let best = (0..nd)
        .map(|k| dist[ck.goal as usize * nd + k])
        .fold(f64::INFINITY, f64::min);
    best.is_finite().then_some(best)
}

/// How the planner discretises time, as documented: slots of `step_s`,
/// the last holding every later arrival, and each move flown at its length
/// rounded up to a multiple of the move table's power-of-two quantum (0:
/// none), which is what the planner's times and costs add up. (Arrival
/// times often fall exactly on a slot's edge, as a slot is often half a
/// cell's flight: a time worked out from exact lengths can then fall in
/// the slot before the planner's.)
#[derive(Clone, Copy, Debug)]
pub struct Slots {
    pub step_s: f64,
    pub slots: usize,
    pub quantum_nmi: f64,
}

impl Slots {
    /// The length the planner flies a move of `(dx, dy)` cells at, nmi.
    fn flown(&self, (dx, dy): (i32, i32), cell_nmi: f64) -> f64 {
        let exact = ((dx * dx + dy * dy) as f64).sqrt() * cell_nmi;
        if self.quantum_nmi == 0.0 {
            return exact;
        }
        (exact / self.quantum_nmi).ceil() * self.quantum_nmi
    }
}

/// A label: cost, time, and whether it has been extended.
#[derive(Clone, Copy, Debug)]
struct Label {
    g: f64,
    t: f64,
    closed: bool,
    parent: Option<(CellId, usize, usize)>,
}

/// What the naive Dijkstra found.
#[derive(Clone, Debug)]
pub struct DijkstraResult {
    pub cost: f64,
    pub cells: Vec<CellId>,
}

/// The cheapest route in the planner's (cell, heading, slot) state space,
/// by a plain Dijkstra. Headings are dropped (one heading) where neither
/// Amax nor the turn cost depends on them: Amax >= 180 and no turn weight.
pub fn naive_dijkstra(ck: &Checker, slots: Slots) -> Option<DijkstraResult> {
    if ck.start == ck.goal {
        // Arrived at t = 0, if the start is clear then.
        let a = ck.centre(ck.start);
        if !ck.timed_broken(a, 0.0, a, 0.0).is_empty() {
            return None;
        }
        return Some(DijkstraResult {
            cost: 0.0,
            cells: vec![ck.start],
        });
    }
    let moves = ck.moves();
    let nd = moves.len();
    let table = static_table(ck, &moves);
    let keep_heading = ck.amax < 180.0 || ck.turn_weight > 0.0;
    let start_p = ck.centre(ck.start);
    let t_lb = |c: CellId| -> f64 {
        let q: P = ck.centre(c);
        let (dx, dy) = (q.x - start_p.x, q.y - start_p.y);
        0.0 + (dx * dx + dy * dy).sqrt() / ck.speed_nmi_s
    };
    type Key = (CellId, usize, usize);
    let mut labels: HashMap<Key, Label> = HashMap::new();
    // Open entries: (cost bits, time bits, seq, key). Costs and times are
    // non-negative, so their bit patterns order like the numbers.
    let mut open: BTreeSet<(u64, u64, u64, Key)> = BTreeSet::new();
    let mut seq = 0u64;
    // The state being expanded; `None` is the start, a state of its own
    // (its cell, no incoming move, t = 0).
    let mut me: Option<Key> = None;
    loop {
        let (cell, incoming, g, t) = match me {
            None => (ck.start, None, 0.0, 0.0),
            Some(key) => {
                let l = labels[&key];
                (key.0, keep_heading.then_some(key.1), l.g, l.t)
            }
        };
        let a = ck.centre(cell);
        for (k, &d) in moves.iter().enumerate() {
            let Some(f) = &table[cell as usize * nd + k] else {
                continue;
            };
            if !f.broken.is_empty() {
                continue;
            }
            let turn = if keep_heading {
                ck.turn(incoming.map(|i| moves[i]), d)
            } else {
                0.0
            };
            if !ck.turn_ok(turn) {
                continue;
            }
            let len = slots.flown(d, ck.grid.cell_nmi);
            let t2 = t + len / ck.speed_nmi_s;
            if !ck.timed_broken(a, t, ck.centre(f.to), t2).is_empty() {
                continue;
            }
            let g2 = g + ck.move_cost(len, turn, f.dev);
            let rel = (t2 - t_lb(f.to)) / slots.step_s;
            let slot = (rel.max(0.0).floor() as usize).min(slots.slots - 1);
            let key = (f.to, if keep_heading { k } else { 0 }, slot);
            let better = match labels.get(&key) {
                None => true,
                Some(l) => !l.closed && (g2 < l.g || (g2 == l.g && t2 < l.t)),
            };
            if better {
                labels.insert(
                    key,
                    Label {
                        g: g2,
                        t: t2,
                        closed: false,
                        parent: me,
                    },
                );
                open.insert((g2.to_bits(), t2.to_bits(), seq, key));
                seq += 1;
            }
        }
        // The cheapest open label.
        let key = loop {
            let (gb, tb, _, key) = open.pop_first()?;
            let l = labels[&key];
            if !l.closed && l.g.to_bits() == gb && l.t.to_bits() == tb {
                break key;
            }
        };
        let l = labels[&key];
        if key.0 == ck.goal {
            let mut cells = vec![key.0];
            let mut at = l.parent;
            while let Some(k) = at {
                cells.push(k.0);
                at = labels[&k].parent;
            }
            cells.push(ck.start);
            cells.reverse();
            return Some(DijkstraResult { cost: l.g, cells });
        }
        labels.get_mut(&key).expect("open label").closed = true;
        me = Some(key);
    }
}
