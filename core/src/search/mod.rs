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
//!   obstacles, with Dmax and the deviation cost ([`crate::heuristic::around_obstacles`]),
//!   which drops only the turns and what moves. On the paper's case 1 the
//!   search expands 126 states with it instead of 3,643 with the straight
//!   line. Its reverse search goes on from query to query while the static
//!   costs stay the same ([`Rules::same_static_costs`]: after an Amax or a
//!   separation hotkey), and starts again otherwise (a new start, as in
//!   flight, or new rules compiled afresh).
//! - Dijkstra's algorithm (`dijkstra`): 0.
//!
//! # Storage
//! The open list is a radix heap ([`crate::search::queue`]): A* with a consistent
//! heuristic takes out F values that never decrease, which is all a radix
//! heap needs. A plain search, whose F are whole quanta that lie within
//! twice the longest move above the least, uses Dial's buckets instead
//! ([`crate::search::queue::DialQueue`]), which never move an item twice; and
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

pub mod jump;
pub mod queue;

use crate::heuristic::around_obstacles::ReverseDistance;
use crate::model::airspace::CellId;
use crate::model::geometry::v2;
use crate::rules::{GoalDistance, Leg, MAX_MOVES, MoveTable, Nearby, Rule, Rules, StaticObstacles};
use crate::search::queue::{DialQueue, RadixHeap};

/// An index into the state array, or [`START`].
pub type StateId = u32;

/// The start state, which is not in the array.
pub const START: StateId = u32::MAX - 1;
const NONE: StateId = u32::MAX;

/// The most states one search may hold (4 GiB of state records).
pub const MAX_STATES: usize = 1 << 28;

#[derive(Clone, Copy, Default, bytemuck::Zeroable)]
#[repr(C)]
struct Rec {
    g: f64,
    parent: StateId,
    /// `generation << 1 | closed`; a generation other than the current one
    /// means "not reached in this query".
    stamp: u32,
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
struct CellRec;

impl CellRec {
    const FROM: u64 = 0x3f;
    const FROM_START: u64 = 33;
    const CLOSED: u64 = 1 << 6;
    const GENERATION_SHIFT: u32 = 7;
    const GENERATIONS: u64 = 1 << 8;
    const GENERATION: u64 = (Self::GENERATIONS - 1) << Self::GENERATION_SHIFT;
    const G_SHIFT: u32 = 15;
}

// G's bits in a cell record are those the move table's quantum leaves it.
const _: () = assert!(64 - CellRec::G_SHIFT == crate::rules::G_BITS);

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
    pub dir: u8,
    pub to: CellId,
    pub outcome: Outcome,
}

/// One expansion: the state, its label, and what became of each move.
#[derive(Clone, Debug, Default)]
pub struct Expansion {
    pub state: StateId,
    pub cell: CellId,
    /// G + A + D so far.
    pub g: f64,
    /// H ([`Search::h`]).
    pub h: f64,
    pub t: f64,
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
    pub expanded: u64,
    /// Labels put on the open list (opened or improved).
    pub pushed: u64,
    /// Moves rejected, by rule, in the order of [`Rule::ALL`].
    pub rejected: [u64; 5],
    /// The most entries the open list held.
    pub max_open: usize,
}

impl Stats {
    pub fn rejected_by(&self, rule: Rule) -> u64 {
        self.rejected[rule as usize]
    }
}

/// A route found: its cells and the times it reaches them.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    pub cells: Vec<CellId>,
    /// Seconds, the same length as `cells`.
    pub times: Vec<f64>,
    /// The cost the search gave it (G + A + D at the goal).
    pub cost: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    NotStarted,
    Running,
    Found(StateId),
    Exhausted,
}

/// The search could not be set up.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SetupError {
    TooManyStates { states: usize, max: usize },
}

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetupError::TooManyStates { states, max } => write!(
                f,
                "the state space has {states} states, more than the {max} a search may hold: use fewer move directions, fewer time slots or a coarser grid"
            ),
        }
    }
}

impl std::error::Error for SetupError {}

/// The number of bits set in a move mask. `u32::count_ones` is one
/// instruction only where the target has POPCNT, which the default x86-64
/// target does not assume (it is a dozen there); the masks of 8 moves are
/// one byte, looked up.
#[inline(always)]
fn ones(mask: u32) -> u64 {
    const BYTE: [u8; 256] = {
        let mut t = [0; 256];
        let mut i = 0;
        while i < 256 {
            t[i] = (i as u32).count_ones() as u8;
            i += 1;
        }
        t
    };
    if mask < 256 {
        BYTE[mask as usize] as u64
    } else {
        mask.count_ones() as u64
    }
}

/// The set bits of a mask of moves, lowest first.
#[inline]
fn bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let dir = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            dir
        })
    })
}

/// A cell's column and row by a multiplication instead of a division
/// (Lemire, Kaser and Kurz, "Faster remainder by direct computation": with
/// `m = floor(2^64 / cols) + 1`, `id / cols` is the high 64 bits of `m *
/// id` for every 32-bit `id`); the search does this once per expansion.
#[derive(Clone, Copy, Debug)]
struct ColRow {
    cols: u32,
    /// `floor(2^64 / cols) + 1`, or 0 for one column.
    m: u64,
}

impl ColRow {
    fn new(cols: u32) -> ColRow {
        let m = if cols > 1 {
            u64::MAX / cols as u64 + 1
        } else {
            0
        };
        ColRow { cols, m }
    }

    #[inline]
    fn of(&self, id: CellId) -> (u32, u32) {
        if self.cols == 1 {
            return (0, id);
        }
        let row = ((self.m as u128 * id as u128) >> 64) as u32;
        (id - row * self.cols, row)
    }
}

/// A label offered to a state: its cost, its time (where time is kept),
/// the state it comes from, and the column and row of the state's cell
/// (for H, worked out only if the label is kept).
#[derive(Clone, Copy)]
struct Label {
    g: f64,
    t: Option<f64>,
    parent: StateId,
    at: (i64, i64),
}

/// The labels of one query's states, its open list and its counts.
struct Labels {
    recs: Vec<Rec>,
    /// The label times, where time is kept.
    times: Vec<f64>,
    /// The open list: F and the state. A state improved while open has
    /// several entries; the first taken out carries its label's F (the
    /// least of them, as a label only improves), and the rest are skipped
    /// as the state is closed by then.
    heap: RadixHeap<StateId>,
    /// The open list of a plain search by cells: F in quanta.
    dial: DialQueue<StateId>,
    generation: u32,
    /// The records of a plain search ([`CellRec`]), by cell.
    cells: Vec<u64>,
    /// The generation of `cells`, in place ([`CellRec::GENERATION`]).
    cell_generation: u64,
    /// The move table's quantum, nmi, for G in `cells`.
    quantum: f64,
    stats: Stats,
    /// H; `None` for Dijkstra's algorithm (H = 0).
    to_goal: Option<GoalDistance>,
    /// H around the static obstacles, where moves cost more than their
    /// length or the time matters (`around`): [`crate::heuristic::around_obstacles`].
    reverse: ReverseDistance,
    around: bool,
}

impl Labels {
    /// H of the states in the cell at column and row `at`.
    #[inline]
    fn h(&mut self, rules: &Rules, at: (i64, i64)) -> f64 {
        match self.to_goal {
            None => 0.0,
            Some(_) if self.around => {
                let cell = rules.grid.id(at.0 as u32, at.1 as u32);
                self.reverse.at(rules, cell)
            }
            Some(d) => d.at(at.0, at.1),
        }
    }

    /// [`Self::h`] without working anything out: `None` where the reverse
    /// search has not closed the cell yet.
    fn known_h(&self, rules: &Rules, at: (i64, i64)) -> Option<f64> {
        match self.to_goal {
            None => Some(0.0),
            Some(_) if self.around => {
                let cell = rules.grid.id(at.0 as u32, at.1 as u32);
                self.reverse.known(cell)
            }
            Some(d) => Some(d.at(at.0, at.1)),
        }
    }

    /// Counts an expansion of `state` (in `cell`, at `t`, reached at cost
    /// `g`) and, when recording (`last`), starts its record.
    fn begin(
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
        last.g = g;
        let (c, r) = rules.grid.col_row(cell);
        last.h = self.h(rules, (c as i64, r as i64));
        last.t = t;
        last.successors.clear();
    }

    /// The parts of the labels that a plain expansion writes, borrowed
    /// apart so that its loop keeps them in registers (through `&mut self`
    /// they would be read again after every push).
    #[inline(always)]
    fn plain(&mut self) -> PlainLabels<'_> {
        PlainLabels {
            cells: &mut self.cells,
            open: &mut self.dial,
            generation: self.cell_generation,
            to_goal: self.to_goal,
            stats: &mut self.stats,
        }
    }

    /// Counts a state just put on the open list, and says how.
    #[inline(always)]
    fn opened(&mut self, id: StateId, fresh: bool) -> Outcome {
        self.stats.pushed += 1;
        Outcome::kept(id, fresh)
    }

    /// A cost in quanta of the move table, nmi.
    #[inline]
    fn nmi(&self, quanta: u64) -> f64 {
        quanta as f64 * self.quantum
    }

    /// G of a cell's record, nmi.
    #[inline]
    fn cell_g(&self, r: u64) -> f64 {
        self.nmi(r >> CellRec::G_SHIFT)
    }

    /// Ends an expansion.
    fn end(&mut self) {
        self.stats.max_open = self.stats.max_open.max(self.heap.len() + self.dial.len());
    }

    /// Offers a label to a state: it is kept (and the state opened) if the
    /// state is new to this query, or open with a dearer label (cost, then
    /// time). The open list holds F and the state only: the label is the
    /// state's record.
    #[inline(always)]
    fn relax(&mut self, rules: &Rules, id: StateId, l: Label) -> Outcome {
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
        if !(fresh || l.g < rec.g || (l.g == rec.g && earlier())) {
            return Outcome::NotBetter(id);
        }
        *rec = Rec {
            g: l.g,
            parent: l.parent,
            stamp: open,
        };
        if let Some(t) = l.t {
            self.times[id as usize] = t;
        }
        let h = self.h(rules, l.at);
        self.heap.push(l.g + h, id);
        self.opened(id, fresh)
    }
}

/// [`Labels`] as a plain expansion relaxes them ([`Labels::plain`]).
struct PlainLabels<'a> {
    cells: &'a mut [u64],
    open: &'a mut DialQueue<StateId>,
    generation: u64,
    to_goal: Option<GoalDistance>,
    stats: &'a mut Stats,
}

/// What a plain expansion reads besides the labels: the moves, the static
/// obstacles and the grid.
struct PlainGrid<'a> {
    table: &'a MoveTable,
    obstacles: &'a StaticObstacles,
    col_row: ColRow,
    cols: u32,
    rows: u32,
    /// Whether the table has the 8 moves ([`PlainLabels::relax_all_eight`]).
    eight: bool,
}

impl PlainGrid<'_> {
    fn of(rules: &Rules, col_row: ColRow) -> PlainGrid<'_> {
        PlainGrid {
            table: &rules.table,
            obstacles: rules.static_obstacles(),
            col_row,
            cols: rules.grid.cols,
            rows: rules.grid.rows,
            eight: rules.moves.len() == 8,
        }
    }

    /// The column and row of `cell`, the moves from it that stay inside
    /// the grid, and those of them that the static areas and the static
    /// weather block.
    #[inline(always)]
    fn judge(&self, cell: CellId) -> ((u32, u32), u32, u32, u32) {
        let (c, r) = self.col_row.of(cell);
        let inside = self.table.inside_mask(c, r, self.cols, self.rows);
        let masks = self.obstacles.masks(cell);
        let restricted = masks as u32 & inside;
        let weather = (masks >> 32) as u32 & inside & !restricted;
        ((c, r), inside, restricted, weather)
    }

    /// The move `dir` from `cell` (at column and row `at`) reached at cost
    /// `g`: the cell it reaches, its record's move in (from [`START`] if
    /// `start`), its cost and its column and row.
    #[inline(always)]
    fn move_to(
        &self,
        cell: CellId,
        at: (u32, u32),
        dir: usize,
        g: u64,
        start: bool,
    ) -> (CellId, u64, u64, (i64, i64)) {
        let step = self.table.step(dir);
        let to = (cell as isize + step.id_delta) as CellId;
        let from = if start {
            CellRec::FROM_START
        } else {
            dir as u64 + 1
        };
        let at = (at.0 as i64 + step.dx as i64, at.1 as i64 + step.dy as i64);
        (to, from, g + step.quanta, at)
    }
}

/// What [`PlainLabels::pop`] took off the open list.
enum Popped {
    /// A cell to expand, and its G in quanta; it is closed now.
    Open(CellId, u64),
    /// The goal.
    Goal(CellId),
    /// Nothing: the open list is empty.
    Empty,
}

impl PlainLabels<'_> {
    /// [`Labels::relax`] in a plain search, in whole quanta of the move
    /// table: the label of `cell` at cost `g` (quanta), reached by the move
    /// `from` (a direction plus one, or [`CellRec::FROM_START`]). The open
    /// list's key is F in quanta, exact.
    #[inline(always)]
    fn relax(&mut self, cell: CellId, from: u64, g: u64, at: (i64, i64)) -> Outcome {
        let r = self.cells[cell as usize];
        if g >= self.below(r) {
            return if r & CellRec::CLOSED != 0 {
                Outcome::Closed(cell)
            } else {
                Outcome::NotBetter(cell)
            };
        }
        self.open_label(cell, from, g, at);
        Outcome::kept(cell, r & CellRec::GENERATION != self.generation)
    }

    /// The cost a label must be below to be kept by a cell whose record is
    /// `r`, worked out without branches (so that [`Self::relax`] has one,
    /// not three): any for a record of an earlier query, none for a closed
    /// cell, else its G.
    #[inline(always)]
    fn below(&self, r: u64) -> u64 {
        let fresh = r & CellRec::GENERATION != self.generation;
        let closed = r & CellRec::CLOSED != 0;
        std::hint::select_unpredictable(
            fresh,
            u64::MAX,
            std::hint::select_unpredictable(closed, 0, r >> CellRec::G_SHIFT),
        )
    }

    /// Keeps the label of `cell` at cost `g` (quanta), reached by the move
    /// `from`, and opens the cell.
    #[inline(always)]
    fn open_label(&mut self, cell: CellId, from: u64, g: u64, at: (i64, i64)) {
        self.cells[cell as usize] = g << CellRec::G_SHIFT | self.generation | from;
        let h = self.to_goal.map_or(0, |d| d.at_quanta(at.0, at.1));
        self.open.push(g + h, cell);
        self.stats.pushed += 1;
    }

    /// Takes the least F off the open list, skipping the entries of cells
    /// expanded already, and closes it unless it is the goal.
    #[inline(always)]
    fn pop(&mut self, goal: CellId) -> Popped {
        while let Some((_, cell)) = self.open.pop() {
            let r = self.cells[cell as usize];
            if r & CellRec::CLOSED != 0 {
                continue; // an entry of a cell expanded already
            }
            if cell == goal {
                return Popped::Goal(cell);
            }
            self.cells[cell as usize] = r | CellRec::CLOSED;
            return Popped::Open(cell, r >> CellRec::G_SHIFT);
        }
        Popped::Empty
    }

    /// Expands `cell` at cost `g` (quanta) without recording the moves'
    /// outcomes: counts it and its blocked moves, and relaxes the others.
    /// `start`: whether this is the start, whose moves come from
    /// [`START`].
    #[inline(always)]
    fn expand(&mut self, grid: &PlainGrid, cell: CellId, g: u64, start: bool) {
        let (at, inside, restricted, weather) = grid.judge(cell);
        self.stats.expanded += 1;
        self.stats.rejected[Rule::Restricted as usize] += ones(restricted);
        self.stats.rejected[Rule::Weather as usize] += ones(weather);
        let free = inside & !restricted & !weather;
        if grid.eight && inside == 0xff && !start {
            self.relax_all_eight(grid, cell, at, g, free);
        } else {
            for dir in bits(free) {
                let (to, from, g2, at2) = grid.move_to(cell, at, dir, g, start);
                self.relax(to, from, g2, at2);
            }
        }
        self.stats.max_open = self.stats.max_open.max(self.open.len());
    }

    /// The relaxes of [`Self::expand`] from a cell (not the start) whose 8
    /// moves all stay inside the grid, `free` those no obstacle blocks:
    /// first every move is judged without a branch (a blocked one too,
    /// whose target is read and its verdict dropped), then the kept ones
    /// are written and pushed, in the same order as one by one. The loop
    /// over the free moves and the branch on each one's verdict mispredict
    /// (their counts and outcomes are the data's); this way only the loop
    /// over the kept ones does: 1.4-1.6 fewer mispredicted branches an
    /// expansion on the Moving AI maps, for 40-105 more instructions.
    #[inline(always)]
    fn relax_all_eight(
        &mut self,
        grid: &PlainGrid,
        cell: CellId,
        at: (u32, u32),
        g: u64,
        free: u32,
    ) {
        let mut kept = 0u32;
        for dir in 0..8 {
            let to = (cell as isize + grid.table.step(dir).id_delta) as CellId;
            let g2 = g + grid.table.step(dir).quanta;
            let keep = (free >> dir & 1 == 1) & (g2 < self.below(self.cells[to as usize]));
            kept |= (keep as u32) << dir;
        }
        for dir in bits(kept) {
            let (to, from, g2, at2) = grid.move_to(cell, at, dir, g, false);
            self.open_label(to, from, g2, at2);
        }
    }
}

/// Whether [`Search::run`] searches by jump points where they are exact
/// ([`Search::can_jump`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JumpPoints {
    /// Never: always the plain search, state by state.
    Off,
    /// Where they pay ([`crate::search::jump::JumpBits::pays`]): on grids open
    /// enough that they are faster than the plain search. What every plan
    /// does.
    #[default]
    Auto,
    /// Wherever they are exact.
    On,
}

/// An A* search, stepped one expansion at a time, with buffers that are
/// reused by [`Search::reset`].
pub struct Search {
    rules: Rules,
    /// Use H = 0 (Dijkstra's algorithm) instead of the straight line.
    dijkstra: bool,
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
    /// Whether `run` uses jump point search where it is exact.
    jump_points: JumpPoints,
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
    /// A search for the query `rules`; `dijkstra` sets H = 0.
    pub fn new(rules: Rules, dijkstra: bool) -> Result<Search, SetupError> {
        let mut s = Search {
            rules: rules.clone(),
            dijkstra,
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
            col_row: ColRow::new(rules.grid.cols),
            jump_points: JumpPoints::Auto,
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
    pub fn states_needed(rules: &Rules) -> Result<(usize, usize, usize), SetupError> {
        let headings = if rules.heading_matters() {
            rules.moves.len()
        } else {
            1
        };
        let slots = rules.time.map_or(1, |t| t.slots as usize);
        let states = rules.grid.cell_count() * headings * slots;
        if states > MAX_STATES {
            return Err(SetupError::TooManyStates {
                states,
                max: MAX_STATES,
            });
        }
        Ok((states, headings, slots))
    }

    /// Starts a new query, keeping the buffers when they are big enough.
    pub fn reset(&mut self, rules: Rules) -> Result<(), SetupError> {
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
        let d = self.rules.moves.len();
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
            *leg = self.rules.table.step(dir).length_nmi / speed;
        }
        // Plain rules keep neither headings nor time slots.
        self.plain = self.rules.is_plain() && self.rules.table.quantum_nmi() > 0.0;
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
            l.quantum = self.rules.table.quantum_nmi();
            // F rises by at most twice the longest move over the least F
            // taken out (H is consistent; and a quantum or two of its
            // rounding): buckets of a 32nd of the shortest move or finer.
            let quanta = (0..d).map(|i| self.rules.table.step(i).quanta);
            let (least, most) = quanta.fold((u64::MAX, 0), |(a, b), q| (a.min(q), b.max(q)));
            l.dial.set_span(2 * most + 4, least / 32);
        }
        self.col_row = ColRow::new(self.rules.grid.cols);
        self.labels.to_goal = (!self.dijkstra).then(|| self.rules.goal_distance());
        // Plain costs are lengths, which the octile distance bounds well
        // (and exactly, in quanta); other costs and rules go round the
        // static obstacles.
        let around = !self.dijkstra && !self.plain;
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

    pub fn rules(&self) -> &Rules {
        &self.rules
    }

    pub fn stats(&self) -> &Stats {
        &self.labels.stats
    }

    pub fn is_dijkstra(&self) -> bool {
        self.dijkstra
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
    fn compact(&self) -> bool {
        self.plain && !self.jumping
    }

    /// The state a state's label comes from.
    fn parent(&self, state: StateId) -> StateId {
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
                self.expand_jump(state, cell, r.g);
            } else {
                let t = self.time_of(state);
                self.expand(state, cell, heading, r.g, t);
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

    fn expand(&mut self, state: StateId, cell: CellId, heading: Option<usize>, g: f64, t: f64) {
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
        let start_centre = rules.grid.centre(rules.start);
        let inv_step = timed.map_or(0.0, |ts| 1.0 / ts.step_s);
        let last_slot = timed.map_or(0.0, |ts| (ts.slots - 1) as f64);
        let table = &*rules.table;
        let cell_nmi = rules.grid.cell_nmi;
        let a = v2((c as f64 + 0.5) * cell_nmi, (r as f64 + 0.5) * cell_nmi);
        let inside = table.inside_mask(c, r, rules.grid.cols, rules.grid.rows);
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
                        g: g + m.cost,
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

    /// [`Search::expand`] where the rules are plain ([`Rules::is_plain`]):
    /// a move is allowed unless the static obstacles block it, and costs
    /// its length, so one load of the cell's obstacle masks judges all its
    /// moves. Costs are in whole quanta of the move table (`g` too), so
    /// the labels are compared and the open list ordered by integers.
    fn expand_plain(&mut self, state: StateId, cell: CellId, g: u64) {
        if !self.record {
            let grid = PlainGrid::of(&self.rules, self.col_row);
            self.labels.plain().expand(&grid, cell, g, state == START);
            return;
        }
        let g_nmi = self.labels.nmi(g);
        self.begin_expansion(state, cell, g_nmi, f64::NAN);
        let Search {
            rules,
            labels,
            last,
            col_row,
            ..
        } = self;
        let grid = PlainGrid::of(rules, *col_row);
        let (at, inside, restricted, weather) = grid.judge(cell);
        labels.stats.rejected[Rule::Restricted as usize] += ones(restricted);
        labels.stats.rejected[Rule::Weather as usize] += ones(weather);
        let mut plain = labels.plain();
        for dir in bits(inside) {
            let (to, from, g2, at2) = grid.move_to(cell, at, dir, g, state == START);
            let outcome = if restricted >> dir & 1 == 1 {
                Outcome::Rejected(Rule::Restricted)
            } else if weather >> dir & 1 == 1 {
                Outcome::Rejected(Rule::Weather)
            } else {
                plain.relax(to, from, g2, at2)
            };
            last.successors.push(Successor {
                dir: dir as u8,
                to,
                outcome,
            });
        }
        labels.end();
    }

    /// [`Search::step`] to the end in a plain search by cells, without
    /// recording: one loop over [`PlainLabels::pop`] and
    /// [`PlainLabels::expand`], which `step` runs one at a time, so that
    /// what they read stays in registers from one expansion to the next.
    fn run_plain(&mut self) {
        debug_assert!(self.compact() && !self.record && self.status == Status::Running);
        let goal = self.rules.goal;
        let grid = PlainGrid::of(&self.rules, self.col_row);
        let mut plain = self.labels.plain();
        self.status = loop {
            match plain.pop(goal) {
                Popped::Open(cell, g) => plain.expand(&grid, cell, g, false),
                Popped::Goal(cell) => break Status::Found(cell),
                Popped::Empty => break Status::Exhausted,
            }
        };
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
        self.record = false;
        if self.status == Status::NotStarted && self.will_jump() {
            self.jumping = true;
            while let Step::Expanded(_) = self.step() {}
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
        while let Step::Expanded(_) = self.step() {}
        self.record = true;
        self.route()
    }

    /// When [`Search::run`] searches by jump points ([`JumpPoints::Auto`]
    /// by default; the benchmarks compare the plain search and jump
    /// points).
    pub fn set_jump_points(&mut self, when: JumpPoints) {
        self.jump_points = when;
    }

    /// When [`Search::run`] searches by jump points.
    pub fn jump_points(&self) -> JumpPoints {
        self.jump_points
    }

    /// Whether [`Search::run`] searches this query by jump points: where
    /// they are exact ([`Search::can_jump`]) and allowed, and, for
    /// [`JumpPoints::Auto`], where the grid is open enough that they pay
    /// ([`crate::search::jump::JumpBits::pays`]).
    pub fn will_jump(&self) -> bool {
        self.can_jump()
            && match self.jump_points {
                JumpPoints::Off => false,
                JumpPoints::On => true,
                JumpPoints::Auto => self.rules.static_obstacles().jump_bits().pays(),
            }
    }

    /// Whether jump point search gives this query's optimum.
    pub fn can_jump(&self) -> bool {
        let r = &self.rules;
        self.plain
            && r.moves.neighborhood == crate::model::moves::Neighborhood::N8
            && r.static_obstacles().cells_only()
    }

    /// Expands a state by jump points: its successors are the jump points
    /// in the pruned directions, each a straight run of moves away.
    fn expand_jump(&mut self, state: StateId, cell: CellId, g: f64) {
        let (c, r) = self.begin_expansion(state, cell, g, f64::NAN);
        let (c, r) = (c as i64, r as i64);
        let Search {
            rules,
            labels,
            jump_dirs,
            ..
        } = self;
        let grid = rules.grid;
        let from = (state != START).then(|| {
            let p = labels.recs[state as usize].parent;
            let pc = if p == START { rules.start } else { p };
            let (pcc, pcr) = grid.col_row(pc);
            ((c - pcc as i64).signum(), (r - pcr as i64).signum())
        });
        let (gc, gr) = grid.col_row(rules.goal);
        let jg = crate::search::jump::JumpGrid {
            grid,
            bits: rules.static_obstacles().jump_bits(),
            goal: (gc as i64, gr as i64),
        };
        jg.directions(c, r, from, jump_dirs);
        let (straight, diagonal) = rules.table.octile_lengths();
        for &(dx, dy) in jump_dirs.iter() {
            let Some((jx, jy)) = jg.jump(c, r, dx, dy) else {
                continue;
            };
            // The moves' lengths as the table has them: exact multiples of
            // its quantum, so the same G as the moves one by one.
            let steps = (jx - c).abs().max((jy - r).abs()) as f64;
            let unit = if dx != 0 && dy != 0 {
                diagonal
            } else {
                straight
            };
            let label = Label {
                g: g + steps * unit,
                t: None,
                parent: state,
                at: (jx, jy),
            };
            labels.relax(rules, jg.id(jx, jy), label);
        }
        labels.end();
    }

    /// The route found, once the search has found the goal.
    pub fn route(&self) -> Option<Route> {
        match self.status {
            Status::Found(goal) => Some(self.route_to(goal)),
            _ => None,
        }
    }

    /// The best known route from the start to a reached state.
    pub fn route_to(&self, state: StateId) -> Route {
        // Each buffer is made at its final size: a plan allocates its route
        // and nothing else.
        let chain = std::iter::successors(Some(state), |&s| (s != START).then(|| self.parent(s)));
        let mut ids: Vec<StateId> = Vec::with_capacity(chain.clone().count());
        ids.extend(chain);
        debug_assert!(!ids.contains(&NONE));
        ids.reverse();
        let mut cells: Vec<CellId> = ids.iter().map(|&s| self.decode(s).0).collect();
        if self.jumping {
            // Fill in the straight runs between jump points.
            let g = self.rules.grid;
            let run = |w: &[CellId]| {
                let ((c0, r0), (c1, r1)) = (g.col_row(w[0]), g.col_row(w[1]));
                (
                    (c0, r0),
                    (c1, r1),
                    c0.abs_diff(c1).max(r0.abs_diff(r1)) as usize,
                )
            };
            let mut full =
                Vec::with_capacity(1 + cells.windows(2).map(|w| run(w).2).sum::<usize>());
            full.push(cells[0]);
            for w in cells.windows(2) {
                let ((c0, r0), (c1, r1), steps) = run(w);
                let (dx, dy) = (
                    (c1 as i64 - c0 as i64).signum(),
                    (r1 as i64 - r0 as i64).signum(),
                );
                full.extend(
                    (1..=steps as i64)
                        .map(|k| g.id((c0 as i64 + k * dx) as u32, (r0 as i64 + k * dy) as u32)),
                );
            }
            cells = full;
        }
        let times = if self.rules.time.is_some() {
            ids.iter().map(|&s| self.time_of(s)).collect()
        } else {
            let v = self.rules.speed_nmi_s();
            let mut t = self.rules.t0;
            let mut out = Vec::with_capacity(cells.len());
            out.push(t);
            for w in cells.windows(2) {
                t += (self.rules.grid.centre(w[1]) - self.rules.grid.centre(w[0])).norm() / v;
                out.push(t);
            }
            out
        };
        let cost = self.label(state).map_or(0.0, |l| l.0);
        Route { cells, times, cost }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain rules on a 40 x 40 grid of 1 nmi cells with a wall across
    /// the middle (a gap at its east end), start and goal as given.
    fn walled(start: (u32, u32), goal: (u32, u32)) -> Rules {
        let wall: Vec<String> = (0..39).map(|c| format!("[{c}, 20]")).collect();
        let text = format!(
            "name = \"walled\"\n[grid]\ncols = 40\nrows = 40\ncell_nmi = 1.0\n\
             [aircraft]\nstart = [0.5, 0.5]\ngoal = [39.5, 39.5]\nspeed_kt = 450.0\n\
             [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
             [search]\nneighborhood = 8\n[[restricted]]\nname = \"wall\"\ncells = [{}]\n",
            wall.join(", ")
        );
        let s = crate::scenario::Scenario::from_toml("walled", &text).unwrap();
        let mut rules = Rules::for_scenario(&s);
        rules.start = s.grid.id(start.0, start.1);
        rules.goal = s.grid.id(goal.0, goal.1);
        rules.reference = (s.grid.centre(rules.start), s.grid.centre(rules.goal));
        rules
    }

    #[test]
    fn cell_records_of_earlier_queries_never_leak_into_later_ones() {
        // One search, hundreds of queries: more than the 255 generations a
        // cell record tells apart. When a generation comes round again,
        // the records of the query that had it must be gone, and every
        // answer must be what a new search gives.
        let north = walled((0, 39), (12, 39));
        let south = walled((30, 5), (32, 6));
        let fresh = |rules: &Rules| {
            let mut s = Search::new(rules.clone(), false).unwrap();
            s.set_jump_points(JumpPoints::Off);
            let route = s.run().expect("a route");
            (route.cells, route.cost, s.stats().expanded)
        };
        let run = |s: &mut Search| {
            assert!(s.plain, "plain rules: cell records");
            let route = s.run().expect("a route");
            (route.cells, route.cost, s.stats().expanded)
        };
        let (want_north, want_south) = (fresh(&north), fresh(&south));
        let mut reused = Search::new(north.clone(), false).unwrap();
        reused.set_jump_points(JumpPoints::Off);
        assert_eq!(run(&mut reused), want_north);
        let first = reused.labels.cell_generation;
        let mut came_round = 0;
        for i in 1..600 {
            reused.reset(south.clone()).unwrap();
            if reused.labels.cell_generation == first {
                came_round += 1;
                for &c in &want_north.0 {
                    assert_eq!(reused.label(c), None, "query {i}, cell {c}");
                }
            }
            assert_eq!(run(&mut reused), want_south, "query {i}");
        }
        assert!(came_round >= 2, "the generations wrapped twice");
        reused.reset(north).unwrap();
        assert_eq!(run(&mut reused), want_north);
    }

    /// Plain rules on a 48 x 48 grid of 2 nmi cells, a fifth of them
    /// restricted (by a fixed seed), with `neighborhood` moves.
    fn scattered(neighborhood: u32, seed: u64) -> Rules {
        let mut x = seed | 1;
        let mut cells = Vec::new();
        for r in 0..48 {
            for c in 0..48 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                if x.is_multiple_of(5) && (c, r) != (1, 1) && (c, r) != (46, 40) {
                    cells.push(format!("[{c}, {r}]"));
                }
            }
        }
        let text = format!(
            "name = \"scattered\"\n[grid]\ncols = 48\nrows = 48\ncell_nmi = 2.0\n\
             [aircraft]\nstart = [3.0, 3.0]\ngoal = [93.0, 81.0]\nspeed_kt = 450.0\n\
             [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
             [search]\nneighborhood = {neighborhood}\n[[restricted]]\nname = \"scatter\"\ncells = [{}]\n",
            cells.join(", ")
        );
        let s = crate::scenario::Scenario::from_toml("scattered", &text).unwrap();
        Rules::for_scenario(&s)
    }

    #[test]
    fn running_a_plain_search_is_stepping_it_to_the_end() {
        // `run` loops over the plain search's pop and expansion without
        // recording; `step` records each move. Both, and any mix of them,
        // must expand the same cells in the same order: the same route,
        // cost and counts.
        let outcome = |s: &Search| {
            let route = s.route().map(|r| (r.cells, r.cost));
            let st = s.stats();
            (route, st.expanded, st.pushed, st.rejected, st.max_open)
        };
        let mut queries = vec![walled((0, 39), (12, 39)), walled((3, 2), (3, 30))];
        for n in [8, 16, 32] {
            for seed in [7, 0x9e37_79b9_7f4a_7c15] {
                queries.push(scattered(n, seed));
            }
        }
        for rules in queries {
            for dijkstra in [false, true] {
                let search = || {
                    let mut s = Search::new(rules.clone(), dijkstra).unwrap();
                    s.set_jump_points(JumpPoints::Off);
                    assert!(s.plain, "plain rules");
                    s
                };
                let mut ran = search();
                ran.run();
                let want = outcome(&ran);
                assert!(want.0.is_some(), "a route");
                let mut stepped = search();
                while let Step::Expanded(_) = stepped.step() {}
                assert_eq!(outcome(&stepped), want, "stepped, dijkstra {dijkstra}");
                for k in [1, 2, 17] {
                    let mut mixed = search();
                    for _ in 0..k {
                        mixed.step();
                    }
                    mixed.run();
                    assert_eq!(outcome(&mixed), want, "{k} steps then run");
                }
            }
        }
    }

    #[test]
    fn ones_counts_the_bits_of_any_mask() {
        for m in (0..1u32 << 16).chain([u32::MAX, 1 << 31, 0x8000_00ff, 0x0f0f_0f0f]) {
            assert_eq!(ones(m), m.count_ones() as u64, "{m:#x}");
        }
    }

    #[test]
    fn column_and_row_by_multiplication_match_the_division() {
        let mut x: u64 = 0x853c_49e6_748f_ea9b;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u32
        };
        for cols in [
            1,
            2,
            3,
            7,
            30,
            64,
            481,
            512,
            1000,
            4096,
            65_535,
            1 << 20,
            u32::MAX,
        ] {
            let cr = ColRow::new(cols);
            let edges = [0, 1, cols - 1, cols, u32::MAX - 1, u32::MAX];
            for id in edges.into_iter().chain((0..10_000).map(|_| rand())) {
                assert_eq!(cr.of(id), (id % cols, id / cols), "{id} / {cols}");
            }
        }
    }
}
