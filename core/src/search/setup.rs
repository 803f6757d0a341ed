//! Setting a search up: its buffers, made or reused for a new query, and
//! why a query may not fit.

use super::bits::ColRow;
use super::labels::{CellRec, Labels, Rec};
use super::{Expansion, Heuristic, MAX_STATES, Search, SearchOptions, Stats, Status};
use crate::error::{Error, SetupError};
use crate::heuristic::around_obstacles::ReverseDistance;
use crate::heuristic::closed_form::GoalDistance;
use crate::queue::{DialQueue, RadixHeap};
use crate::rules::{MAX_MOVES, Nearby, Rules};

impl Search {
    /// A search for the query `rules`, run as `options` say.
    pub fn new(rules: Rules, options: SearchOptions) -> Result<Search, Error> {
        let mut s = Search {
            rules: rules.clone(),
            options,
            headings: 0,
            slots: 0,
            labels: Labels {
                recs: Vec::new(),
                times: Vec::new(),
                heap: RadixHeap::new(),
                dial: DialQueue::new(),
                generation: 0,
                cells: Vec::new(),
                cell_generation: 0,
                quantum: 0.0,
                stats: Stats::default(),
                to_goal: None,
                reverse: ReverseDistance::new(),
                around: false,
            },
            amax: Vec::new(),
            turns: Vec::new(),
            status: Status::NotStarted,
            last: Expansion::default(),
            record: true,
            plain: false,
            col_row: ColRow::new(rules.grid().cols),
            jumping: false,
            jump_dirs: Vec::with_capacity(8),
            near: Nearby::default(),
            leg_s: [0.0; MAX_MOVES],
        };
        s.reset(rules)?;
        Ok(s)
    }

    /// The number of states a query needs (cells x headings x slots), or
    /// why it cannot be searched; [`Search::reset`] checks this first.
    pub fn states_needed(rules: &Rules) -> Result<(usize, usize, usize), Error> {
        let headings = if rules.heading_matters() {
            rules.moves().len()
        } else {
            1
        };
        let slots = rules.time.map_or(1, |t| t.slots as usize);
        let states = rules.grid().cell_count() * headings * slots;
        if states > MAX_STATES {
            return Err(SetupError::TooManyStates {
                states,
                max: MAX_STATES,
            }
            .into());
        }
        Ok((states, headings, slots))
    }

    /// Starts a new query, keeping the buffers when they are big enough.
    pub fn reset(&mut self, rules: Rules) -> Result<(), Error> {
        let (states, headings, slots) = Search::states_needed(&rules)?;
        let timed = rules.time.is_some();
        // H around the obstacles holds while the static costs are the same.
        let h_holds = self.labels.around && self.rules.same_static_costs(&rules);
        self.rules = rules;
        self.headings = headings;
        self.slots = slots;
        if self.labels.recs.len() < states {
            self.labels.recs = bytemuck::zeroed_vec(states);
            self.labels.generation = 0;
        }
        if timed && self.labels.times.len() < states {
            self.labels.times = vec![0.0; states];
        }
        self.labels.generation += 1;
        if self.labels.generation >= (1 << 31) {
            self.labels
                .recs
                .iter_mut()
                .for_each(|r| *r = Rec::default());
            self.labels.generation = 1;
        }
        self.labels.heap.clear();
        self.labels.dial.clear();
        self.amax.clear();
        let d = self.rules.moves().len();
        self.amax
            .extend((0..=d).map(|h| self.rules.amax_mask((h < d).then_some(h))));
        self.turns.clear();
        for h in 0..=d {
            let incoming = (h < d).then_some(h);
            let judged = (0..d).map(|dir| self.rules.turn_judged(incoming, dir));
            self.turns.extend(judged);
        }
        // What moves near an expansion is at most all that moves.
        self.near.reserve(&self.rules);
        let speed = self.rules.speed_nmi_s();
        for (dir, leg) in self.leg_s.iter_mut().enumerate().take(d) {
            *leg = self.rules.table().step(dir).length_nmi / speed;
        }
        // Plain rules keep neither headings nor time slots.
        self.plain = self.rules.is_plain() && self.rules.table().quantum_nmi() > 0.0;
        debug_assert!(!self.plain || (headings == 1 && slots == 1));
        if self.plain {
            let l = &mut self.labels;
            if l.cells.len() < states {
                l.cells = vec![0; states];
                l.cell_generation = 0;
            }
            l.cell_generation += 1 << CellRec::GENERATION_SHIFT;
            if l.cell_generation == CellRec::GENERATIONS << CellRec::GENERATION_SHIFT {
                l.cells.fill(0);
                l.cell_generation = 1 << CellRec::GENERATION_SHIFT;
            }
            l.quantum = self.rules.table().quantum_nmi();
            // F rises by at most twice the longest move over the least F
            // taken out (H is consistent; and a quantum or two of its
            // rounding): buckets of a 32nd of the shortest move or finer.
            let quanta = (0..d).map(|i| self.rules.table().step(i).quanta);
            let (least, most) = quanta.fold((u64::MAX, 0), |(a, b), q| (a.min(q), b.max(q)));
            l.dial.set_span(2 * most + 4, least / 32);
        }
        self.col_row = ColRow::new(self.rules.grid().cols);
        let heuristic = self.options.heuristic;
        self.labels.to_goal =
            (heuristic != Heuristic::Dijkstra).then(|| GoalDistance::of(&self.rules));
        // Plain costs are lengths, which the octile distance bounds well
        // (and exactly, in quanta); other costs and rules go round the
        // static obstacles.
        let around = heuristic == Heuristic::Best && !self.plain;
        if around && h_holds {
            self.labels.reverse.keep();
        } else if around {
            self.labels.reverse.reset(&self.rules);
        }
        self.labels.around = around;
        // Plain rules cost lengths only, which the move table makes exact
        // multiples of one quantum: the plain search's F is a whole number
        // of quanta, and jump points' F an exact sum (8 directions, octile
        // H), so the open list orders by the keys' bits.
        self.labels.heap.set_exact(self.plain);
        self.jumping = false;
        self.status = Status::NotStarted;
        self.labels.stats = Stats::default();
        Ok(())
    }
}
