//! The expansion of a state in general: headings, Amax and turn costs,
//! Dmax and deviation costs, and moving weather and traffic judged at the
//! exact times of each move, with the time slot of each arrival.

use super::bits::{bits, ones};
use super::labels::Label;
use super::{Outcome, START, Search, StateId, Successor};
use crate::model::airspace::CellId;
use crate::model::geometry::v2;
use crate::rules::{Leg, Rule};

impl Search {
    /// Expands `state` (in `cell`, reached with `heading` at cost `g` and
    /// time `t`): judges each of its moves by the rules and relaxes the
    /// states they reach.
    pub(super) fn expand(
        &mut self,
        state: StateId,
        cell: CellId,
        heading: Option<usize>,
        g: f64,
        t: f64,
    ) {
        let (c, r) = self.begin_expansion(state, cell, g, t);
        let Search {
            rules,
            headings,
            slots,
            labels,
            amax,
            turns,
            last,
            record,
            near,
            leg_s,
            ..
        } = self;
        let (headings, slots, record) = (*headings, *slots, *record);
        // The start has no incoming move: where headings are kept, the
        // initial heading (if any) limits its first move, which the rules
        // judge with `incoming = None`; where they are dropped, every state
        // is judged so and no turn matters.
        let incoming = if state == START { None } else { heading };
        let d = amax.len() - 1;
        let h = incoming.unwrap_or(d);
        let within_amax = amax[h];
        let turns = &turns[h * d..][..d];
        let masks = rules.static_obstacles().masks(cell);
        let timed = rules.time;
        // For the time slot (see `Rules::earliest_arrival`).
        let start_centre = rules.grid().centre(rules.start);
        let inv_step = timed.map_or(0.0, |ts| 1.0 / ts.step_s);
        let last_slot = timed.map_or(0.0, |ts| (ts.slots - 1) as f64);
        let table = rules.table();
        let cell_nmi = rules.grid().cell_nmi;
        let a = v2((c as f64 + 0.5) * cell_nmi, (r as f64 + 0.5) * cell_nmi);
        let inside = table.inside_mask(c, r, rules.grid().cols, rules.grid().rows);
        rules.nearby(a, t, near);
        labels.stats.rejected[Rule::Amax as usize] += ones(inside & !within_amax);
        // Moves beyond Amax are only visited to record them.
        let moves = if record { inside } else { inside & within_amax };
        for dir in bits(moves) {
            let step = table.step(dir);
            let (nc, nr) = (c as i64 + step.dx as i64, r as i64 + step.dy as i64);
            let to = (cell as isize + step.id_delta) as CellId;
            // Where time is kept, the arrival (as `Rules::check` has it).
            let tb = t + leg_s[dir];
            let checked = if within_amax >> dir & 1 == 0 {
                Err(Rule::Amax)
            } else {
                let b = v2((nc as f64 + 0.5) * cell_nmi, (nr as f64 + 0.5) * cell_nmi);
                let leg = Leg {
                    masks,
                    dir,
                    a,
                    t,
                    b,
                    tb,
                };
                rules
                    .check_after_turn(&leg, turns[dir], Some(near))
                    .map(|m| (m, b))
            };
            let outcome = match checked {
                Err(Rule::Amax) => Outcome::Rejected(Rule::Amax), // counted above
                Err(rule) => {
                    labels.stats.rejected[rule as usize] += 1;
                    Outcome::Rejected(rule)
                }
                Ok((m, b)) => {
                    let heading2 = if headings > 1 { dir } else { 0 };
                    let (t2, slot) = match timed {
                        Some(_) => {
                            let t2 = tb;
                            let t_lb = rules.earliest_arrival_from(start_centre, b);
                            let rel = (t2 - t_lb) * inv_step;
                            // (`rel` is clamped first, so that the conversion
                            // is to a small integer: cheaper than to usize.)
                            let slot = rel.max(0.0).min(last_slot) as u32 as usize;
                            (t2, slot)
                        }
                        None => (f64::NAN, 0),
                    };
                    let id = ((to as usize * headings + heading2) * slots + slot) as StateId;
                    let label = Label {
                        cost_so_far: g + m.cost,
                        t: timed.map(|_| t2),
                        parent: state,
                        at: (nc, nr),
                    };
                    labels.relax(rules, id, label)
                }
            };
            if record {
                last.successors.push(Successor {
                    dir: dir as u8,
                    to,
                    outcome,
                });
            }
        }
        labels.end();
    }
}
