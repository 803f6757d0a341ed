//! The A* search, as a stepper: [`Search::step`] expands one state and
//! reports what happened to each of its moves; a one-shot plan is the
//! stepper run to the end ([`Search::run`]).
//!
//! # State space
//! A state is `(cell, heading, slot)`:
//! - `cell`, the node (a cell centre);
//! - `heading`, the direction of the move that reached it, one of the
//!   neighbourhood's D directions, kept because Amax and the turn cost
//!   depend on it. When neither does (Amax = 180 and no turn weight) it is
//!   dropped (one heading);
//! - `slot`, a time coordinate kept only where weather moves or there is
//!   traffic (see [`crate::rules::TimeSlots`]): the arrival time measured
//!   from the earliest possible arrival at the cell, in slots of
//!   `time_step_s`, the last slot holding every later arrival.
//!
//! Each state keeps one label, the cheapest arrival (cost, then time) found;
//! the label carries its exact time, and every rule is checked with exact
//! times, so no route that is returned breaks a rule. The start is a state
//! of its own (it has no incoming heading). The first goal state taken from
//! the open list ends the search: with an admissible and consistent H, its
//! cost is the least of all routes in this state space. Where time is
//! kept, routes that meet a state with a dearer label than the one kept
//! there are not extended, which is the price of a finite state space.
//!
//! # H
//! - Plain rules (costs are lengths, nothing moves, no limits): the octile
//!   distance with 8 directions, else the straight line, which every move
//!   costs at least its drop of.
//! - All other rules: the least cost to the goal around the static
//!   obstacles, with Dmax and the deviation cost
//!   ([`crate::heuristic::around_obstacles`]), which drops only the turns
//!   and what moves: where an area lies across the straight line, the
//!   search expands far fewer states with it than with the straight line
//!   ([`Heuristic::StraightLine`]). Its reverse search goes on from query to query while the static
//!   costs stay the same ([`Rules::same_static_costs`]: after an Amax or a
//!   separation hotkey), and starts again otherwise (a new start, as in
//!   flight, or new rules compiled afresh).
//! - Dijkstra's algorithm ([`Heuristic::Dijkstra`]): 0.
//!
//! [`Heuristic::StraightLine`] keeps the closed form for all rules.
//!
//! # Storage
//! The open list is a radix heap (`crate::queue::RadixHeap`): A* with a
//! consistent heuristic takes out F values that never decrease, which is
//! all a radix heap needs. A plain search, whose F are whole quanta that lie within
//! twice the longest move above the least, uses Dial's buckets instead
//! (`crate::queue::DialQueue`), which never move an item twice; and
//! [`Search::run`] runs it as one loop over the same pop and expansion
//! that [`Search::step`] does one at a time.
//!
//! States live in one flat array indexed by `(cell * D + heading) * slots +
//! slot`, 16 bytes each (cost, parent, generation stamp), plus the label
//! times where time is kept; a plain search, whose states are cells, keeps
//! them in 8 bytes each instead (`CellRec`: G in quanta, the move in,
//! closed, an 8-bit generation), and does its arithmetic in whole quanta of
//! the move table: G, H and the open list's F are integers. The arrays are
//! allocated zeroed (the pages are only touched when used) and reused
//! between queries: a generation counter marks which entries belong to the
//! current query, so a new query clears nothing (the 8-byte records, once
//! in 255 queries).
//!
//! # Layers
//! The top-level modules of the library depend on each other in one
//! direction only (a test module may reach higher, for its fixtures):
//! `model` <- `scenario` <- `rules` <- `heuristic` <- `search` <- `plan` <-
//! `simulation`, `random`; `movingai` builds on `search`. `queue`, the open
//! lists, depends on nothing and serves both `heuristic` (its reverse
//! search) and `search`. The bitmap that jump points read
//! ([`crate::rules::JumpBits`]) is compiled and cached with the static
//! obstacles in `rules`; the jumps themselves are here ([`jump`]).
//! (`scenario` still calls `movingai` to load a `.map` file: the one edge
//! against these layers, outside this module.)

mod bits;
mod inspect;
pub mod jump;
mod labels;
mod options;
mod plain;
mod route;
mod setup;
mod timed;

pub use crate::error::SetupError;
pub use inspect::StateLabel;
pub use options::{Heuristic, JumpPoints, SearchOptions};
pub use route::{Route, Waypoint};

use crate::model::airspace::CellId;
use crate::rules::{MAX_MOVES, Nearby, Rule, Rules};
use bits::ColRow;
use labels::Labels;
use plain::Popped;
use std::time::Instant;

/// An index into the state array, or [`START`].
pub type StateId = u32;

/// The start state, which is not in the array.
pub const START: StateId = u32::MAX - 1;
const NONE: StateId = u32::MAX;

/// The most states one search may hold (4 GiB of state records).
pub const MAX_STATES: usize = 1 << 28;

/// What happened to one move of an expanded state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// A state reached for the first time in this query, now open.
    Opened(StateId),
    /// An open state given a better label: cheaper, or as cheap and
    /// earlier.
    Improved(StateId),
    /// A state whose label is as cheap or cheaper already.
    NotBetter(StateId),
    /// A state already expanded.
    Closed(StateId),
    /// The move breaks a rule.
    Rejected(Rule),
}

impl Outcome {
    /// A label kept for `id`: opened if the state is `fresh` (new to this
    /// query), else improved.
    #[inline(always)]
    fn kept(id: StateId, fresh: bool) -> Outcome {
        if fresh {
            Outcome::Opened(id)
        } else {
            Outcome::Improved(id)
        }
    }
}

/// One move considered from the expanded state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Successor {
    /// The move's direction, an index into the rules' `moves.moves`.
    pub dir: u8,
    /// The cell the move leads to (moves that would leave the grid are not
    /// listed).
    pub to: CellId,
    /// What became of the move.
    pub outcome: Outcome,
}

/// One expansion: the state, its label, and what became of each move.
#[derive(Clone, Debug, Default)]
pub struct Expansion {
    /// The state expanded ([`START`] for the start).
    pub state: StateId,
    /// The state's cell.
    pub cell: CellId,
    /// The label's cost so far, G + A + D ([`crate::rules::cost`]).
    pub cost_so_far: f64,
    /// H ([`Search::h`]).
    pub h: f64,
    /// The label's time at the cell, seconds, where time is kept
    /// ([`Rules::time`]); otherwise NaN, but for the start, which may have
    /// `t0`.
    pub t: f64,
    /// What became of each of its moves, in direction order (when stepping;
    /// [`Search::run`] records none).
    pub successors: Vec<Successor>,
}

/// What one call of [`Search::step`] did.
#[derive(Debug)]
pub enum Step<'a> {
    /// A state was expanded.
    Expanded(&'a Expansion),
    /// The goal was taken from the open list: the route is ready.
    Found,
    /// The open list is empty: there is no route.
    Exhausted,
}

/// Counts for one query.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// States expanded, the start included.
    pub expanded: u64,
    /// Labels put on the open list (opened or improved).
    pub pushed: u64,
    /// Moves rejected, by rule, in the order of [`Rule::ALL`].
    pub rejected: [u64; 5],
    /// The most entries the open list held.
    pub max_open: usize,
}

impl Stats {
    /// The moves rejected by `rule` ([`Stats::rejected`]).
    pub fn rejected_by(&self, rule: Rule) -> u64 {
        self.rejected[rule as usize]
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    NotStarted,
    Running,
    Found(StateId),
    Exhausted,
}

/// An A* search, stepped one expansion at a time, with buffers that are
/// reused by [`Search::reset`].
pub struct Search {
    rules: Rules,
    /// Which H, and when `run` jumps.
    options: SearchOptions,
    headings: usize,
    slots: usize,
    labels: Labels,
    /// `amax[h]`: the moves within Amax after heading `h`, and at `D` (the
    /// number of moves) those from the start ([`Rules::amax_mask`]).
    amax: Vec<u32>,
    /// `turns[h * D + dir]`: the turn the rules judge for move `dir` after
    /// heading `h` (`h = D` at the start; [`Rules::turn_judged`]).
    turns: Vec<f64>,
    status: Status,
    last: Expansion,
    /// Whether `step` records each move's outcome in `last`.
    record: bool,
    /// `Grid::col_row` without a division.
    col_row: ColRow,
    /// Whether moves are judged by the static obstacles alone
    /// ([`Rules::is_plain`]), so that expansions read their verdicts from
    /// the obstacle masks, and cost their lengths, exact multiples of the
    /// move table's quantum (so that the states are `CellRec`s).
    plain: bool,
    /// Whether this query is being searched by jump points (its parents
    /// are then jump points, and routes are filled in between them).
    jumping: bool,
    /// Scratch for the jump directions of one expansion.
    jump_dirs: Vec<(i64, i64)>,
    /// Scratch for what moves near one expansion ([`Rules::nearby`]).
    near: Nearby,
    /// Seconds to fly each move, `length / speed` (timed queries).
    leg_s: [f64; MAX_MOVES],
}

impl Search {
    /// The rules of the current query.
    pub fn rules(&self) -> &Rules {
        &self.rules
    }

    /// The counts of the current query so far.
    pub fn stats(&self) -> &Stats {
        &self.labels.stats
    }

    /// How this search runs.
    pub fn options(&self) -> SearchOptions {
        self.options
    }

    /// Whether H = 0 ([`Heuristic::Dijkstra`]).
    pub fn is_dijkstra(&self) -> bool {
        self.options.heuristic == Heuristic::Dijkstra
    }

    /// Whether the search has ended (found the goal or run out of states).
    pub fn is_done(&self) -> bool {
        matches!(self.status, Status::Found(_) | Status::Exhausted)
    }

    /// The last expansion reported by [`Search::step`] ([`Search::run`]
    /// records none).
    pub fn last_expansion(&self) -> &Expansion {
        &self.last
    }

    /// Number of entries on the open list (stale ones included).
    pub fn open_len(&self) -> usize {
        self.labels.heap.len() + self.labels.dial.len()
    }

    fn time_of(&self, state: StateId) -> f64 {
        if state == START {
            self.rules.t0
        } else if self.rules.time.is_some() {
            self.labels.times[state as usize]
        } else {
            f64::NAN
        }
    }

    /// Advances the search by one expansion.
    pub fn step(&mut self) -> Step<'_> {
        match self.status {
            Status::Found(_) => return Step::Found,
            Status::Exhausted => return Step::Exhausted,
            Status::NotStarted => {
                self.status = Status::Running;
                let start = self.rules.start;
                if start == self.rules.goal {
                    // A route of no moves: the airplane arrives at t0, and
                    // must be clear then.
                    if let Err(rule) = self.rules.check_start() {
                        self.labels.stats.rejected[rule as usize] += 1;
                        self.status = Status::Exhausted;
                        return Step::Exhausted;
                    }
                    self.status = Status::Found(START);
                    return Step::Found;
                }
                if self.labels.around {
                    // H of the start: the least cost of any route, which
                    // the inspector shows.
                    self.labels.reverse.at(&self.rules, start);
                }
                if self.jumping {
                    self.expand_jump(START, start, 0.0);
                } else if self.plain {
                    self.expand_plain(START, start, 0);
                } else {
                    self.expand(START, start, None, 0.0, self.rules.t0);
                }
                return Step::Expanded(&self.last);
            }
            Status::Running => {}
        }
        if self.compact() {
            return match self.labels.plain().pop(self.rules.goal) {
                Popped::Open(cell, g) => {
                    self.expand_plain(cell, cell, g);
                    Step::Expanded(&self.last)
                }
                Popped::Goal(cell) => {
                    self.status = Status::Found(cell);
                    Step::Found
                }
                Popped::Empty => {
                    self.status = Status::Exhausted;
                    Step::Exhausted
                }
            };
        }
        while let Some((_, state)) = self.labels.heap.pop_bits() {
            let r = self.labels.recs[state as usize];
            if r.stamp & 1 == 1 {
                continue; // an entry of a state expanded already
            }
            let (cell, heading, _) = self.decode(state);
            if cell == self.rules.goal {
                self.status = Status::Found(state);
                return Step::Found;
            }
            self.labels.recs[state as usize].stamp |= 1;
            if self.jumping {
                self.expand_jump(state, cell, r.cost_so_far);
            } else {
                let t = self.time_of(state);
                self.expand(state, cell, heading, r.cost_so_far, t);
            }
            return Step::Expanded(&self.last);
        }
        self.status = Status::Exhausted;
        Step::Exhausted
    }

    /// Counts an expansion, records it when stepping, and gives the cell's
    /// column and row.
    #[inline(always)]
    fn begin_expansion(&mut self, state: StateId, cell: CellId, g: f64, t: f64) -> (u32, u32) {
        let (c, r) = self.col_row.of(cell);
        let last = self.record.then_some(&mut self.last);
        self.labels.begin(&self.rules, last, state, cell, g, t);
        (c, r)
    }

    /// Runs the search to the end: the route, if there is one. It is
    /// [`Search::step`] in a loop, without recording each move's outcome.
    ///
    /// Where it is exact (8 directions, plain rules ([`Rules::is_plain`]),
    /// obstacles all cells) and pays ([`JumpPoints`]) it searches by jump
    /// points ([`crate::search::jump`]): the same least cost with far fewer
    /// expansions. Should that find no route, the plain search runs too,
    /// so that the counts of rejected moves say why.
    pub fn run(&mut self) -> Option<Route> {
        self.run_until(None)
            .expect("a search without a deadline runs to its end")
    }

    /// [`Search::run`], given up at `deadline` if it has not ended by
    /// then: `None` when it was (the search is then left where it stopped;
    /// reset it before using it again). The clock is read every 1,024
    /// expansions; the plain search of a grid without headings or time
    /// (bounded by the grid's cells) is not interrupted.
    pub fn run_until(&mut self, deadline: Option<Instant>) -> Option<Option<Route>> {
        let out_of_time = || deadline.is_some_and(|d| Instant::now() >= d);
        self.record = false;
        let ended = |search: &mut Search| -> bool {
            let mut n = 0u32;
            loop {
                if !matches!(search.step(), Step::Expanded(_)) {
                    return true;
                }
                n += 1;
                if n.is_multiple_of(1024) && out_of_time() {
                    return false;
                }
            }
        };
        if self.status == Status::NotStarted && self.will_jump() {
            self.jumping = true;
            if !ended(self) {
                self.record = true;
                return None;
            }
            if !matches!(self.status, Status::Found(_)) {
                let rules = self.rules.clone();
                self.reset(rules).expect("the same query fitted before");
            }
        }
        if self.compact() {
            // The start (or the first step), then the rest in one loop.
            if let Step::Expanded(_) = self.step() {
                self.run_plain();
            }
        }
        let done = ended(self);
        self.record = true;
        done.then(|| self.route())
    }

    /// When [`Search::run`] searches by jump points ([`JumpPoints::Auto`]
    /// by default; the benchmarks compare the plain search and jump
    /// points).
    pub fn set_jump_points(&mut self, when: JumpPoints) {
        self.options.jump_points = when;
    }

    /// When [`Search::run`] searches by jump points.
    pub fn jump_points(&self) -> JumpPoints {
        self.options.jump_points
    }

    /// Whether [`Search::run`] searches this query by jump points: where
    /// they are exact ([`Search::can_jump`]) and allowed, and, for
    /// [`JumpPoints::Auto`], where the grid is open enough that they pay
    /// ([`crate::rules::JumpBits::pays`]).
    pub fn will_jump(&self) -> bool {
        self.can_jump()
            && match self.options.jump_points {
                JumpPoints::Off => false,
                JumpPoints::On => true,
                JumpPoints::Auto => self.rules.static_obstacles().jump_bits().pays(),
            }
    }

    /// Whether jump point search gives this query's optimum.
    pub fn can_jump(&self) -> bool {
        let r = &self.rules;
        self.plain
            && r.moves().neighborhood == crate::model::moves::Neighborhood::N8
            && r.static_obstacles().cells_only()
    }
}
