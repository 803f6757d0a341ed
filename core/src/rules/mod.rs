//! The rules a route must obey and the cost it is judged by, for one query.
//!
//! A move runs in a straight line, at the airplane's constant speed, from a
//! cell centre to the centre of the cell one move away. It is allowed when
//! - the turn from the incoming direction (or the initial heading, at the
//!   start) is at most Amax;
//! - its end node lies within Dmax of the reference route, the segment
//!   between the scenario's snapped gates;
//! - no point of it touches a static area;
//! - no point of it touches a weather shape (grown by its margin) where that
//!   weather is at the moment the point is flown;
//! - at every instant of it, every other aircraft is at least the separation
//!   limit away (closest point of approach on the segment).
//!
//! Its cost is `length + turn_weight * turn_deg + deviation_weight * length *
//! deviation(end node)`, all in nmi-equivalents.

use crate::model::airspace::{CellId, Grid, Traffic, TrafficBound, Weather, WeatherBound};
use crate::model::geometry::{
    Shape, TOUCH_EPS, Vec2, angle_between_deg, heading_vec, point_segment_distance, v2,
};
use crate::model::moves::{Moves, Neighborhood};
use crate::scenario::{CostWeights, Limits, Scenario};
use std::sync::Arc;

/// Tolerance on the turn and deviation limits, so that a turn of exactly
/// Amax computed in floating point is allowed.
pub const LIMIT_EPS: f64 = 1e-9;

/// Why a move was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    Amax,
    Dmax,
    Restricted,
    Weather,
    Separation,
}

impl Rule {
    pub const ALL: [Rule; 5] = [
        Rule::Amax,
        Rule::Dmax,
        Rule::Restricted,
        Rule::Weather,
        Rule::Separation,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Rule::Amax => "amax",
            Rule::Dmax => "dmax",
            Rule::Restricted => "restricted",
            Rule::Weather => "weather",
            Rule::Separation => "separation",
        }
    }
}

/// A fixed-size set of bits.
#[derive(Clone, Debug, Default)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64)])
    }
    #[inline]
    fn get(&self, i: usize) -> bool {
        self.0[i >> 6] >> (i & 63) & 1 == 1
    }
    fn set(&mut self, i: usize) {
        self.0[i >> 6] |= 1 << (i & 63);
    }
}

/// Everything static about the obstacles, compiled once per scenario and
/// neighbourhood: for every cell, a bit per direction saying whether the
/// move that way touches a static area, and another for static weather, so
/// that judging a move against them is one load and one bit test.
#[derive(Debug)]
pub struct StaticObstacles {
    restricted_cells: Bits,
    /// Obstacle cells of both layers (restricted and weather).
    blocked_cells: Bits,
    /// Whether every static obstacle is a set of cells (no shapes, no
    /// margins), so that a move is blocked exactly when a cell of its
    /// footprint is: what jump point search needs.
    cells_only: bool,
    /// For every cell, a bit per move that touches a static area (an
    /// obstacle cell in its footprint, or a shape) and, above those, a bit
    /// per move that touches static weather (grown by its margin): one
    /// load judges every move from a cell. As narrow as the neighbourhood
    /// allows, to keep the array small (see [`Self::masks`]).
    masks: Masks,
    /// The free cells as bits, for jump point search, made when first
    /// asked for.
    jump_bits: std::sync::OnceLock<crate::search::jump::JumpBits>,
    /// The grid they were compiled for.
    grid: Grid,
}

impl StaticObstacles {
    /// Compiles the static areas, and the weather that does not move.
    pub fn compile<'a>(
        grid: &Grid,
        moves: &Moves,
        areas: impl Iterator<Item = &'a Shape>,
        static_weather: impl Iterator<Item = &'a Weather>,
    ) -> StaticObstacles {
        let n = grid.cell_count();
        let mut restricted_cells = Bits::new(n);
        let mut weather_cells = Bits::new(n);
        let mut restricted = vec![0u32; n];
        let mut weather = vec![0u32; n];
        let mut cells_only = true;
        for shape in areas {
            match shape {
                Shape::Cells { cells, .. } => {
                    for c in cells {
                        restricted_cells.set(grid.id(c[0], c[1]) as usize);
                    }
                }
                other => {
                    cells_only = false;
                    mark_moves(grid, moves, other, 0.0, &mut restricted)
                }
            }
        }
        for w in static_weather {
            match &w.shape {
                Shape::Cells { cells, .. } if w.margin_nmi == 0.0 => {
                    for c in cells {
                        weather_cells.set(grid.id(c[0], c[1]) as usize);
                    }
                }
                other => {
                    cells_only = false;
                    mark_moves(grid, moves, other, w.margin_nmi, &mut weather)
                }
            }
        }
        mark_cell_moves(grid, moves, &restricted_cells, &mut restricted);
        mark_cell_moves(grid, moves, &weather_cells, &mut weather);
        let mut blocked_cells = restricted_cells.clone();
        for (b, w) in blocked_cells.0.iter_mut().zip(&weather_cells.0) {
            *b |= w;
        }
        let masks = Masks::new(moves.len(), &restricted, &weather);
        StaticObstacles {
            blocked_cells,
            cells_only,
            restricted_cells,
            masks,
            jump_bits: std::sync::OnceLock::new(),
            grid: *grid,
        }
    }

    /// The free cells as bits ([`crate::search::jump::JumpBits`]) of the grid
    /// these obstacles were compiled for.
    pub fn jump_bits(&self) -> &crate::search::jump::JumpBits {
        self.jump_bits
            .get_or_init(|| crate::search::jump::JumpBits::new(&self.grid, self))
    }

    /// Whether a cell is an obstacle cell of the restricted layer.
    pub fn is_restricted_cell(&self, cell: CellId) -> bool {
        self.restricted_cells.get(cell as usize)
    }

    /// Whether a cell is an obstacle cell of either layer.
    #[inline]
    pub fn is_blocked_cell(&self, cell: CellId) -> bool {
        self.blocked_cells.get(cell as usize)
    }

    /// Whether every static obstacle is a set of cells.
    pub fn cells_only(&self) -> bool {
        self.cells_only
    }

    /// The moves from `cell` that touch a static area (bit `dir`), and
    /// those that touch static weather (bit `32 + dir`): [`Self::blocks`]
    /// for every move at once.
    #[inline]
    pub fn masks(&self, cell: CellId) -> u64 {
        self.masks.get(cell as usize)
    }

    /// The static rule the move `dir` from `cell` breaks, if any.
    #[inline]
    pub fn blocks(&self, cell: CellId, dir: usize) -> Option<Rule> {
        StaticObstacles::blocked_by(self.masks(cell), dir)
    }

    /// [`Self::blocks`] from the cell's [`Self::masks`].
    #[inline]
    pub fn blocked_by(m: u64, dir: usize) -> Option<Rule> {
        if m >> dir & 1 == 1 {
            Some(Rule::Restricted)
        } else if m >> (32 + dir) & 1 == 1 {
            Some(Rule::Weather)
        } else {
            None
        }
    }
}

/// The obstacle masks of [`StaticObstacles`]: `d` bits for the restricted
/// moves, then `d` for the weather, `d` the number of moves (8, 16 or 32).
#[derive(Debug)]
enum Masks {
    D8(Vec<u16>),
    D16(Vec<u32>),
    D32(Vec<u64>),
}

impl Masks {
    fn new(moves: usize, restricted: &[u32], weather: &[u32]) -> Masks {
        let pairs = restricted.iter().zip(weather);
        match moves {
            0..=8 => Masks::D8(pairs.map(|(&r, &w)| (r | w << 8) as u16).collect()),
            9..=16 => Masks::D16(pairs.map(|(&r, &w)| r | w << 16).collect()),
            _ => Masks::D32(pairs.map(|(&r, &w)| r as u64 | (w as u64) << 32).collect()),
        }
    }

    /// The masks of cell `i`, the restricted moves in bits 0..32 and the
    /// weather in bits 32..64.
    #[inline]
    fn get(&self, i: usize) -> u64 {
        match self {
            Masks::D8(m) => {
                let x = m[i] as u64;
                x & 0xff | (x >> 8) << 32
            }
            Masks::D16(m) => {
                let x = m[i] as u64;
                x & 0xffff | (x >> 16) << 32
            }
            Masks::D32(m) => m[i],
        }
    }
}

/// Marks every move whose footprint holds an obstacle cell: for each
/// obstacle cell and each footprint offset, the move from the cell that
/// far back (work in proportion to the obstacle cells, not the grid).
fn mark_cell_moves(grid: &Grid, moves: &Moves, cells: &Bits, masks: &mut [u32]) {
    for (w, &word) in cells.0.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            let x = w * 64 + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (cx, cy) = grid.col_row(x as CellId);
            for (d, m) in moves.moves.iter().enumerate() {
                for &(fx, fy) in &m.footprint {
                    let (ox, oy) = (cx as i64 - fx as i64, cy as i64 - fy as i64);
                    let (Some(origin), Some(_)) = (
                        grid.checked_id(ox, oy),
                        grid.checked_id(ox + m.dx as i64, oy + m.dy as i64),
                    ) else {
                        continue;
                    };
                    masks[origin as usize] |= 1 << d;
                }
            }
        }
    }
}

/// Marks every move that passes within `margin` of `shape`.
fn mark_moves(grid: &Grid, moves: &Moves, shape: &Shape, margin: f64, masks: &mut [u32]) {
    let reach = moves.moves.iter().map(|m| m.len).fold(0.0, f64::max) * grid.cell_nmi;
    let b = shape.bbox().grown(margin + reach + grid.cell_nmi);
    let s = grid.cell_nmi;
    let c0 = (b.min.x / s).floor().max(0.0) as i64;
    let r0 = (b.min.y / s).floor().max(0.0) as i64;
    let c1 = ((b.max.x / s).ceil() as i64).min(grid.cols as i64 - 1);
    let r1 = ((b.max.y / s).ceil() as i64).min(grid.rows as i64 - 1);
    for r in r0..=r1 {
        for c in c0..=c1 {
            let from = grid.id(c as u32, r as u32);
            let a = grid.centre(from);
            for (k, m) in moves.moves.iter().enumerate() {
                let Some(to) = grid.checked_id(c + m.dx as i64, r + m.dy as i64) else {
                    continue;
                };
                if shape.segment_distance(a, grid.centre(to)) <= margin + TOUCH_EPS {
                    masks[from as usize] |= 1 << k;
                }
            }
        }
    }
}

/// Where something moves, the search keeps a time coordinate in its states:
/// `slot = floor((t - t_lb(cell)) / step_s)`, clamped to `0..slots`, where
/// `t_lb(cell)` is the earliest any route could arrive at the cell (the
/// straight line from the start at full speed). Of all the arrivals at one
/// (cell, heading, slot) only the cheapest is extended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeSlots {
    pub step_s: f64,
    pub slots: u32,
}

/// The most moves a neighbourhood has (32 directions), the bits of a move
/// mask.
pub const MAX_MOVES: usize = 32;

/// One move laid on a grid.
#[derive(Clone, Copy, Debug, Default)]
pub struct MoveStep {
    pub dx: i32,
    pub dy: i32,
    /// The change of cell id.
    pub id_delta: isize,
    /// The length, rounded up to a multiple of the table's quantum.
    pub length_nmi: f64,
    /// The length in quanta (0 where the table has no quantum).
    pub quanta: u64,
}

/// The moves laid on one grid: for each direction, the change of cell id
/// and the length, so that the hot loop does no division.
///
/// Lengths are rounded up to a multiple of a power of two, the quantum,
/// chosen per grid so that no sum of lengths a search forms (at most one
/// move per state and the distance to go) reaches 2^49 quanta
/// ([`G_BITS`]): those sums are then exact, in any order. Routes of equal
/// length cost exactly the same (a tie, not a rounding difference), and
/// A* on plain rules adds and compares costs as whole numbers of quanta
/// (G in 49 bits of an 8-byte record, H in quanta: the octile distance
/// exactly, the straight line rounded down, [`GoalDistance::at_quanta`];
/// F exact, [`crate::search::queue::RadixHeap::set_exact`]). The quantum is below
/// 2^-22 of a cell's width on the largest grid (4096 x 4096, 32
/// directions; below 2^-29 on a 512 x 512 map of 8 directions), and
/// rounding up keeps every H that is a straight-line distance admissible.
#[derive(Debug)]
pub struct MoveTable {
    /// Indexed by direction; the first `len` are the neighbourhood's.
    steps: [MoveStep; MAX_MOVES],
    len: usize,
    /// The longest step along either axis: a cell at least this far from
    /// every edge has all its moves inside the grid.
    pub reach: u32,
    /// The power of two that lengths are multiples of, nmi (see above).
    quantum_nmi: f64,
    cell_nmi: f64,
    /// The longest step's length, nmi.
    longest_nmi: f64,
}

impl MoveTable {
    fn new(grid: &Grid, moves: &Moves) -> MoveTable {
        assert!(moves.len() <= MAX_MOVES, "a move mask has 32 bits");
        let cols = grid.cols as isize;
        let longest = moves.moves.iter().map(|m| m.len).fold(1.0, f64::max);
        let mut t = MoveTable {
            steps: [MoveStep::default(); MAX_MOVES],
            len: moves.len(),
            reach: 0,
            quantum_nmi: length_quantum(grid, longest),
            cell_nmi: grid.cell_nmi,
            longest_nmi: 0.0,
        };
        for i in 0..moves.len() {
            let m = &moves.moves[i];
            let length_nmi = t.length_nmi(m.len);
            t.steps[i] = MoveStep {
                dx: m.dx,
                dy: m.dy,
                id_delta: m.dy as isize * cols + m.dx as isize,
                length_nmi,
                quanta: t.quanta(length_nmi),
            };
            t.reach = t.reach.max(m.dx.unsigned_abs()).max(m.dy.unsigned_abs());
            t.longest_nmi = t.longest_nmi.max(length_nmi);
        }
        t
    }

    /// The longest step's length, nmi.
    pub fn longest_nmi(&self) -> f64 {
        self.longest_nmi
    }

    /// The power of two that the lengths are multiples of, nmi (0 where
    /// the grid is too fine for one).
    pub fn quantum_nmi(&self) -> f64 {
        self.quantum_nmi
    }

    /// A multiple of the quantum, in quanta (0 where there is none).
    pub fn quanta(&self, nmi: f64) -> u64 {
        if self.quantum_nmi == 0.0 {
            return 0;
        }
        (nmi / self.quantum_nmi) as u64
    }

    /// The lengths of a straight and a diagonal move of one cell, as the
    /// table has them (for the octile distance and for jumps).
    pub fn octile_lengths(&self) -> (f64, f64) {
        (
            self.length_nmi(1.0),
            self.length_nmi(std::f64::consts::SQRT_2),
        )
    }

    /// The length of a move of `cells` cell widths, as the table has it
    /// (rounded up to a multiple of the quantum).
    pub fn length_nmi(&self, cells: f64) -> f64 {
        let q = self.quantum_nmi;
        let exact = cells * self.cell_nmi;
        if q == 0.0 {
            return exact;
        }
        (exact / q).ceil() * q
    }

    /// The move `dir` (below [`MAX_MOVES`]; the index wraps, so that the
    /// hot loops need no bounds check).
    #[inline(always)]
    pub fn step(&self, dir: usize) -> &MoveStep {
        &self.steps[dir % MAX_MOVES]
    }

    /// Bit `dir` set for every move from `(c, r)` that ends inside a grid of
    /// `cols x rows`.
    #[inline]
    pub fn inside_mask(&self, c: u32, r: u32, cols: u32, rows: u32) -> u32 {
        let k = self.reach;
        if c >= k && r >= k && c + k < cols && r + k < rows {
            return (1u64 << self.len).wrapping_sub(1) as u32;
        }
        let (c, r) = (c as i64, r as i64);
        (0..self.len)
            .filter(|&d| {
                let s = &self.steps[d];
                let (nc, nr) = (c + s.dx as i64, r + s.dy as i64);
                nc >= 0 && nr >= 0 && nc < cols as i64 && nr < rows as i64
            })
            .fold(0, |m, d| m | 1 << d)
    }
}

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

/// A move to judge: `dir` from a cell, leaving its centre `a` at time `t`
/// for the centre `b` of its target, reached at `tb` (`t + length /
/// speed`, as [`Rules::check`] computes it). `masks` are the cell's
/// [`StaticObstacles::masks`].
#[derive(Clone, Copy, Debug)]
pub struct Leg {
    pub masks: u64,
    pub dir: usize,
    pub a: Vec2,
    pub t: f64,
    pub b: Vec2,
    pub tb: f64,
}

/// The moving weather and other aircraft that a move from one point at one
/// time may meet ([`Rules::nearby`]), by their indices.
#[derive(Clone, Debug, Default)]
pub struct Nearby {
    weather: Vec<u32>,
    traffic: Vec<u32>,
}

impl Nearby {
    /// Room for all that moves in `rules`, so that [`Rules::nearby`] does
    /// not allocate.
    pub fn reserve(&mut self, rules: &Rules) {
        self.weather.reserve(rules.moving_weather.len());
        self.traffic.reserve(rules.traffic.len());
    }

    /// Whether nothing that moves is near.
    pub fn is_empty(&self) -> bool {
        self.weather.is_empty() && self.traffic.is_empty()
    }
}

/// The rules and cost of one planning query.
#[derive(Clone, Debug)]
pub struct Rules {
    pub grid: Grid,
    pub moves: Arc<Moves>,
    pub table: Arc<MoveTable>,
    obstacles: Arc<StaticObstacles>,
    /// Weather that moves (static weather is compiled into the obstacles),
    /// with the bounds that cull its tests ([`Weather::may_touch`]).
    moving_weather: Arc<[(Weather, WeatherBound)]>,
    /// Other aircraft, with the bounds that cull their tests
    /// ([`Traffic::may_come_within`]).
    traffic: Arc<[(Traffic, TrafficBound)]>,
    pub limits: Limits,
    pub cost: CostWeights,
    /// The airplane's speed, nmi per second.
    speed_nmi_s: f64,
    /// Where this query starts: cell, time and the heading flown into it.
    pub start: CellId,
    pub t0: f64,
    pub initial_heading_deg: Option<f64>,
    pub goal: CellId,
    /// The reference route, between the scenario's snapped gates.
    pub reference: (Vec2, Vec2),
    /// `Some` when anything moves, so that time matters.
    pub time: Option<TimeSlots>,
}

impl Rules {
    /// The rules of a scenario, with the forecast known at t = 0.
    pub fn for_scenario(s: &Scenario) -> Rules {
        Rules::with_forecast(s, &s.weather, &s.traffic, s.search.neighborhood)
    }

    /// The rules of a scenario with the given forecast and neighbourhood,
    /// from the scenario's start gate at t = 0.
    pub fn with_forecast(
        s: &Scenario,
        weather: &[Weather],
        traffic: &[Traffic],
        neighborhood: Neighborhood,
    ) -> Rules {
        let moves = Arc::new(Moves::new(neighborhood));
        let obstacles = Arc::new(StaticObstacles::compile(
            &s.grid,
            &moves,
            s.restricted.iter().map(|a| &a.shape),
            weather.iter().filter(|w| !w.is_moving()),
        ));
        let table = Arc::new(MoveTable::new(&s.grid, &moves));
        Rules::assemble(s, (moves, table, obstacles), weather, traffic)
    }

    /// [`Rules::for_scenario`] of `s`, given the rules `known` of the
    /// scenario `known_s` (by [`Rules::for_scenario`]): where `s` has the
    /// same grid, neighbourhood, static areas and static weather, it
    /// shares their compiled moves and obstacles instead of compiling them
    /// again. A hotkey that changes a limit replans so. The rules are the
    /// same either way.
    pub fn for_scenario_after(s: &Scenario, (known_s, known): (&Scenario, &Rules)) -> Rules {
        fn statics(x: &Scenario) -> impl Iterator<Item = &Weather> {
            x.weather.iter().filter(|w| !w.is_moving())
        }
        let same = s.grid == known_s.grid
            && s.search.neighborhood == known_s.search.neighborhood
            && known.moves.neighborhood == s.search.neighborhood
            && known.grid == s.grid
            && s.restricted == known_s.restricted
            && statics(s).eq(statics(known_s));
        if !same {
            return Rules::for_scenario(s);
        }
        let compiled = (
            known.moves.clone(),
            known.table.clone(),
            known.obstacles.clone(),
        );
        Rules::assemble(s, compiled, &s.weather, &s.traffic)
    }

    /// Whether [`Rules::static_cost`] is the same function under both
    /// rules, between the same start and goal: all that H around the
    /// static obstacles ([`crate::heuristic::around_obstacles`]) depends on. The compiled
    /// moves, move table and obstacles must be shared (as
    /// [`Rules::for_scenario_after`] shares them), not only equal.
    pub fn same_static_costs(&self, other: &Rules) -> bool {
        self.grid == other.grid
            && Arc::ptr_eq(&self.moves, &other.moves)
            && Arc::ptr_eq(&self.table, &other.table)
            && Arc::ptr_eq(&self.obstacles, &other.obstacles)
            && self.start == other.start
            && self.goal == other.goal
            && self.reference == other.reference
            && self.limits.dmax_nmi == other.limits.dmax_nmi
            && self.cost.deviation_weight == other.cost.deviation_weight
    }

    /// The rules of `s` with compiled moves, move table and obstacles.
    fn assemble(
        s: &Scenario,
        (moves, table, obstacles): (Arc<Moves>, Arc<MoveTable>, Arc<StaticObstacles>),
        weather: &[Weather],
        traffic: &[Traffic],
    ) -> Rules {
        let grid = s.grid;
        let moving_weather: Arc<[_]> = weather
            .iter()
            .filter(|w| w.is_moving())
            .map(|w| (w.clone(), w.bound()))
            .collect();
        let traffic: Arc<[_]> = traffic.iter().map(|x| (x.clone(), x.bound())).collect();
        let start = grid.cell_at(s.aircraft.start).expect("validated gate");
        let goal = grid.cell_at(s.aircraft.goal).expect("validated gate");
        let time = (!moving_weather.is_empty() || !traffic.is_empty()).then_some(TimeSlots {
            step_s: s.search.time_step_s,
            slots: s.search.time_slots,
        });
        Rules {
            grid,
            table,
            moves,
            obstacles,
            moving_weather,
            traffic,
            limits: s.limits,
            cost: s.cost,
            speed_nmi_s: s.aircraft.speed_kt / 3600.0,
            start,
            t0: 0.0,
            initial_heading_deg: s.aircraft.initial_heading_deg,
            goal,
            reference: (grid.centre(start), grid.centre(goal)),
            time,
        }
    }

    pub fn static_obstacles(&self) -> &StaticObstacles {
        &self.obstacles
    }

    /// The weather that moves (static weather is compiled into
    /// [`Rules::static_obstacles`]).
    pub fn moving_weather(&self) -> impl ExactSizeIterator<Item = &Weather> + Clone {
        self.moving_weather.iter().map(|(w, _)| w)
    }

    /// The other aircraft.
    pub fn traffic(&self) -> impl ExactSizeIterator<Item = &Traffic> + Clone {
        self.traffic.iter().map(|(x, _)| x)
    }

    /// Whether the heading flown into a cell matters to any rule or cost
    /// after the first move. When it does not, the search drops it.
    pub fn heading_matters(&self) -> bool {
        self.limits.amax_deg < 180.0 - LIMIT_EPS || self.cost.turn_weight > 0.0
    }

    /// nmi per second.
    #[inline]
    pub fn speed_nmi_s(&self) -> f64 {
        self.speed_nmi_s
    }

    /// Distance of a cell centre from the reference route, nmi.
    #[inline]
    pub fn deviation(&self, cell: CellId) -> f64 {
        point_segment_distance(self.grid.centre(cell), self.reference.0, self.reference.1)
    }

    /// H of a plain search ([`Rules::is_plain`]), a lower bound on the cost
    /// from a cell to the goal: the straight-line distance, or with 8
    /// directions the octile distance (the length of the shortest
    /// 8-direction path on an open grid), which is tighter and still never
    /// more than any route's cost. Both are consistent: a move costs at
    /// least the drop in H it makes. For cells given by column and row (no
    /// division, no lookups). Other rules go round the static obstacles
    /// ([`crate::heuristic::around_obstacles`]; [`crate::search::Search::h`] gives the H a
    /// search uses).
    pub fn goal_distance(&self) -> GoalDistance {
        let (gc, gr) = self.grid.col_row(self.goal);
        let t = &self.table;
        let octile = (self.moves.neighborhood == Neighborhood::N8).then(|| t.octile_lengths());
        GoalDistance {
            goal: (gc as i64, gr as i64),
            cell_nmi: self.grid.cell_nmi,
            octile,
            octile_quanta: octile.map(|(s, d)| (t.quanta(s), t.quanta(d))),
            quantum_nmi: t.quantum_nmi(),
        }
    }

    /// Whether a move is judged by the static obstacles alone and costs
    /// its length: nothing moves, headings and deviation do not matter.
    /// [`Rules::check`] then reduces to [`StaticObstacles::blocks`], which
    /// the search reads for every move of a cell at once.
    pub fn is_plain(&self) -> bool {
        self.time.is_none() && !self.heading_matters() && !self.deviation_matters()
    }

    /// Whether a node's deviation from the reference route matters (Dmax
    /// or a deviation weight).
    #[inline]
    pub fn deviation_matters(&self) -> bool {
        self.limits.dmax_nmi.is_some() || self.cost.deviation_weight > 0.0
    }

    /// The earliest any route could reach a cell: `t_lb` of [`TimeSlots`].
    #[inline]
    pub fn earliest_arrival(&self, cell: CellId) -> f64 {
        self.earliest_arrival_from(self.grid.centre(self.start), self.grid.centre(cell))
    }

    /// [`Rules::earliest_arrival`] at the point `p`, for a caller that has
    /// the start's centre at hand (the search's inner loop).
    #[inline]
    pub fn earliest_arrival_from(&self, start_centre: Vec2, p: Vec2) -> f64 {
        self.t0 + (p - start_centre).norm() / self.speed_nmi_s()
    }

    /// The turn in degrees for move `dir` after move `incoming`, or after the
    /// initial heading when `incoming` is `None` (0 without one).
    #[inline]
    pub fn turn(&self, incoming: Option<usize>, dir: usize) -> f64 {
        match incoming {
            Some(a) => self.moves.turn(a, dir),
            None => match self.initial_heading_deg {
                Some(h) => {
                    let m = &self.moves.moves[dir];
                    angle_between_deg(heading_vec(h), v2(m.dx as f64, m.dy as f64))
                }
                None => 0.0,
            },
        }
    }

    /// The cell one move `dir` from `cell`, if inside the grid.
    #[inline]
    pub fn target(&self, cell: CellId, dir: usize) -> Option<CellId> {
        let (c, r) = self.grid.col_row(cell);
        let m = &self.moves.moves[dir];
        self.grid
            .checked_id(c as i64 + m.dx as i64, r as i64 + m.dy as i64)
    }

    /// Judges the move `dir` from `cell`, flown into with `incoming` (`None`
    /// at the start) and left at time `t`. `to` must be `target(cell, dir)`.
    /// Returns the move's cost, or the first rule it breaks, in the order
    /// Amax, Dmax, restricted, weather, separation.
    pub fn check(
        &self,
        cell: CellId,
        incoming: Option<usize>,
        dir: usize,
        to: CellId,
        t: f64,
    ) -> Result<MoveCost, Rule> {
        let (a, b) = (self.grid.centre(cell), self.grid.centre(to));
        self.check_at(cell, a, incoming, dir, b, t)
    }

    /// [`Rules::check`] for a caller that knows the centres `a` of `cell`
    /// and `b` of its target (the search's inner loop, which saves the
    /// divisions).
    #[inline]
    pub fn check_at(
        &self,
        cell: CellId,
        a: Vec2,
        incoming: Option<usize>,
        dir: usize,
        b: Vec2,
        t: f64,
    ) -> Result<MoveCost, Rule> {
        let turn_deg = self.turn_judged(incoming, dir);
        if turn_deg > self.limits.amax_deg + LIMIT_EPS {
            return Err(Rule::Amax);
        }
        // The arrival matters only where something moves.
        let tb = match self.time {
            Some(_) => t + self.table.step(dir).length_nmi / self.speed_nmi_s(),
            None => t,
        };
        let leg = Leg {
            masks: self.obstacles.masks(cell),
            dir,
            a,
            t,
            b,
            tb,
        };
        self.check_after_turn(&leg, turn_deg, None)
    }

    /// The turn the rules judge for move `dir` after `incoming`: the turn,
    /// or 0 where headings do not matter ([`Rules::heading_matters`]).
    #[inline]
    pub fn turn_judged(&self, incoming: Option<usize>, dir: usize) -> f64 {
        if self.heading_matters() {
            self.turn(incoming, dir)
        } else {
            0.0
        }
    }

    /// Bit `dir` set for every move that [`Rules::check`] lets pass its
    /// first test, the turn limit, after `incoming`: the search reads a
    /// move's Amax verdict from this mask.
    pub fn amax_mask(&self, incoming: Option<usize>) -> u32 {
        (0..self.moves.len())
            .filter(|&dir| self.turn_judged(incoming, dir) <= self.limits.amax_deg + LIMIT_EPS)
            .fold(0, |m, dir| m | 1 << dir)
    }

    /// The deviation of a move's end `b` from the reference route, nmi (0
    /// where it does not matter), or `Err(Dmax)` beyond Dmax.
    #[inline(always)]
    fn deviation_within_dmax(&self, b: Vec2) -> Result<f64, Rule> {
        let deviation_nmi = if self.deviation_matters() {
            point_segment_distance(b, self.reference.0, self.reference.1)
        } else {
            0.0
        };
        if let Some(dmax) = self.limits.dmax_nmi
            && deviation_nmi > dmax + LIMIT_EPS
        {
            return Err(Rule::Dmax);
        }
        Ok(deviation_nmi)
    }

    /// D of a move of `length_nmi` whose end deviates `deviation_nmi`.
    #[inline(always)]
    fn deviation_cost(&self, length_nmi: f64, deviation_nmi: f64) -> f64 {
        self.cost.deviation_weight * length_nmi * deviation_nmi
    }

    /// What the move `dir` into the cell centred at `b`, from a cell with
    /// the static obstacle masks `masks`, costs whatever the heading and
    /// the time: its length and its deviation cost, or `None` where Dmax
    /// or a static obstacle rejects it. The same move by
    /// [`Rules::check_after_turn`] is rejected too, or costs at least as
    /// much: it adds the turn's cost to the length first, and a rounded
    /// sum never falls as a term grows. So the least sum of these costs
    /// along a path to the goal is a lower bound of any route's cost from
    /// there ([`crate::heuristic::around_obstacles`]).
    #[inline]
    pub fn static_cost(&self, masks: u64, dir: usize, b: Vec2) -> Option<f64> {
        self.static_cost_at(masks, dir, self.static_deviation(b)?)
    }

    /// The deviation of a move's end `b` from the reference route, nmi,
    /// as [`Rules::static_cost`] has it: `None` beyond Dmax.
    #[inline]
    pub(crate) fn static_deviation(&self, b: Vec2) -> Option<f64> {
        self.deviation_within_dmax(b).ok()
    }

    /// [`Rules::static_cost`] of a move whose end's
    /// [`Rules::static_deviation`] is `deviation_nmi`: for all the moves
    /// into one cell, which share it.
    #[inline]
    pub(crate) fn static_cost_at(&self, masks: u64, dir: usize, deviation_nmi: f64) -> Option<f64> {
        if StaticObstacles::blocked_by(masks, dir).is_some() {
            return None;
        }
        let length_nmi = self.table.step(dir).length_nmi;
        Some(length_nmi + self.deviation_cost(length_nmi, deviation_nmi))
    }

    /// The rest of [`Rules::check_at`] for a move whose turn, `turn_deg`
    /// (from [`Rules::turn_judged`]), is within Amax: Dmax, the static
    /// areas, weather and separation, and the cost. `near` is
    /// [`Rules::nearby`] at `a` and `t`, or `None` to test everything that
    /// moves; the verdict is the same.
    #[inline(always)]
    pub fn check_after_turn(
        &self,
        leg: &Leg,
        turn_deg: f64,
        near: Option<&Nearby>,
    ) -> Result<MoveCost, Rule> {
        let Leg {
            masks,
            dir,
            a,
            t,
            b,
            tb,
        } = *leg;
        let deviation_nmi = self.deviation_within_dmax(b)?;
        if let Some(rule) = StaticObstacles::blocked_by(masks, dir) {
            return Err(rule);
        }
        let length_nmi = self.table.step(dir).length_nmi;
        if self.time.is_some() {
            let (weather, traffic) = (&self.moving_weather, &self.traffic);
            match near {
                None => self.moving_verdict(a, t, b, tb, weather.iter(), traffic.iter())?,
                Some(n) if n.is_empty() => {}
                Some(n) => self.moving_verdict(
                    a,
                    t,
                    b,
                    tb,
                    n.weather.iter().map(|&i| &weather[i as usize]),
                    n.traffic.iter().map(|&i| &traffic[i as usize]),
                )?,
            }
        }
        let cost = length_nmi
            + self.cost.turn_weight * turn_deg
            + self.deviation_cost(length_nmi, deviation_nmi);
        Ok(MoveCost {
            length_nmi,
            turn_deg,
            deviation_nmi,
            cost,
        })
    }

    /// The verdict of the moving weather and traffic given on the move
    /// from `a` at `t` to `b` at `tb`: weather first, then separation.
    #[inline(always)]
    fn moving_verdict<'a>(
        &self,
        a: Vec2,
        t: f64,
        b: Vec2,
        tb: f64,
        mut weather: impl Iterator<Item = &'a (Weather, WeatherBound)>,
        mut traffic: impl Iterator<Item = &'a (Traffic, TrafficBound)>,
    ) -> Result<(), Rule> {
        if weather.any(|(w, bound)| {
            w.may_touch(bound, a, t, b, tb) && w.clearance(a, t, b, tb) <= TOUCH_EPS
        }) {
            return Err(Rule::Weather);
        }
        let sep = self.limits.separation_nmi;
        if traffic.any(|(x, bound)| {
            x.may_come_within(bound, sep, a, t, b, tb)
                && x.closest_approach(a, t, b, tb)
                    .is_some_and(|(dist, _)| dist < sep)
        }) {
            return Err(Rule::Separation);
        }
        Ok(())
    }

    /// Which moving weather and other aircraft some move from `a` (a cell
    /// centre) at time `t` may meet, into `near`: the others are certainly
    /// out of reach of every move from there, which
    /// [`Rules::check_after_turn`] then skips. The search asks once per
    /// expansion instead of testing each of its moves against everything
    /// that moves.
    pub fn nearby(&self, a: Vec2, t: f64, near: &mut Nearby) {
        near.weather.clear();
        near.traffic.clear();
        if self.time.is_none() {
            return;
        }
        // Bounds of every move's length and arrival time as the moves'
        // own tests compute them (`|b - a|` from rounded centres, `t +
        // length / speed`): the culls grow with both.
        let longest = self.table.longest_nmi();
        let len = longest * (1.0 + 1e-9) + 1e-9 * (a.amax() + longest);
        let tb = t + longest / self.speed_nmi_s();
        for (i, (w, bound)) in self.moving_weather.iter().enumerate() {
            if w.may_touch_from(bound, a, t, len, tb) {
                near.weather.push(i as u32);
            }
        }
        let sep = self.limits.separation_nmi;
        for (i, (x, bound)) in self.traffic.iter().enumerate() {
            if x.may_come_within_from(bound, sep, a, t, len, tb) {
                near.traffic.push(i as u32);
            }
        }
    }

    /// Checks standing at the start at `t0`, for a route of no moves (start
    /// = goal): no traffic closer than the separation limit, no weather.
    pub fn check_start(&self) -> Result<(), Rule> {
        let p = self.grid.centre(self.start);
        if self.moving_weather().any(|w| w.covers(p, self.t0)) {
            return Err(Rule::Weather);
        }
        let sep = self.limits.separation_nmi;
        if self
            .traffic()
            .any(|x| x.position_at(self.t0).is_some_and(|q| (q - p).norm() < sep))
        {
            return Err(Rule::Separation);
        }
        Ok(())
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

/// The bits of G in quanta: sums below `2^G_BITS` quanta are exact in an
/// `f64` (up to 2^53), and fit the 49 bits a plain search's 8-byte record
/// has for G.
pub const G_BITS: u32 = 49;

/// The quantum of a grid's move lengths (see [`MoveTable`]): the least
/// power of two `q` with `bound < 2^G_BITS q`, where `bound` exceeds every sum
/// a search forms (a path through every cell once plus the distance to go,
/// with moves of `longest` cell widths), so `q <= bound / 2^(G_BITS - 1)`.
/// 0 (no rounding) where that is not a normal number (or the bound is not
/// finite: cells of some 1e300 nmi).
fn length_quantum(grid: &Grid, longest: f64) -> f64 {
    let moves = grid.cell_count() as f64 + grid.cols as f64 + grid.rows as f64;
    let bound = moves * longest * grid.cell_nmi;
    if !bound.is_normal() {
        return 0.0;
    }
    // floor(log2(bound)), exactly: the binary exponent of a normal number.
    let exponent = ((bound.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let q = 2f64.powi(exponent + 1 - G_BITS as i32);
    if q.is_normal() { q } else { 0.0 }
}

/// [`Rules::goal_distance`], H(n) of a plain search, for cells given by
/// column and row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalDistance {
    goal: (i64, i64),
    cell_nmi: f64,
    /// For the octile distance: the lengths of a straight and a diagonal
    /// move as the move table has them, so that H is exact like G.
    octile: Option<(f64, f64)>,
    /// The same in quanta of the move table.
    octile_quanta: Option<(u64, u64)>,
    quantum_nmi: f64,
}

impl GoalDistance {
    /// H at the cell `(c, r)`, nmi.
    #[inline]
    pub fn at(&self, c: i64, r: i64) -> f64 {
        let dx = (c - self.goal.0).abs() as f64;
        let dy = (r - self.goal.1).abs() as f64;
        if let Some((straight, diagonal)) = self.octile {
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            return (hi - lo) * straight + lo * diagonal;
        }
        (dx * dx + dy * dy).sqrt() * self.cell_nmi
    }

    /// H at the cell `(c, r)` in quanta of the move table, for a search
    /// whose G is in quanta (where the table has a quantum). The octile
    /// distance is a whole number of quanta, exactly [`GoalDistance::at`];
    /// the straight line is rounded down, and one quantum less against
    /// the rounding of the square root, so it stays admissible and
    /// consistent (G is whole quanta: if `h(a) <= c + h(b)` then
    /// `floor(h(a)) <= c + floor(h(b))`).
    #[inline]
    pub fn at_quanta(&self, c: i64, r: i64) -> u64 {
        let dx = (c - self.goal.0).unsigned_abs();
        let dy = (r - self.goal.1).unsigned_abs();
        if let Some((straight, diagonal)) = self.octile_quanta {
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            return (hi - lo) * straight + lo * diagonal;
        }
        ((self.at(c, r) / self.quantum_nmi) as u64).saturating_sub(1)
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{RandomSpec, random_scenario};

    /// The rules' verdict on weather and separation, by the exact tests
    /// alone (no culls).
    fn exact_verdict(rules: &Rules, a: Vec2, t: f64, b: Vec2, tb: f64) -> Option<Rule> {
        let sep = rules.limits.separation_nmi;
        if rules
            .moving_weather()
            .any(|w| w.clearance(a, t, b, tb) <= TOUCH_EPS)
        {
            Some(Rule::Weather)
        } else if rules.traffic().any(|x| {
            x.closest_approach(a, t, b, tb)
                .is_some_and(|(d, _)| d < sep)
        }) {
            Some(Rule::Separation)
        } else {
            None
        }
    }

    /// Rules for case 1 with another grid and neighbourhood.
    fn rules_on(cols: u32, rows: u32, cell_nmi: f64, n: Neighborhood) -> Rules {
        let mut s = Scenario::from_toml("case1.toml", crate::scenario::CASE1_TOML).unwrap();
        s.grid = Grid {
            cols,
            rows,
            cell_nmi,
        };
        s.search.neighborhood = n;
        Rules::for_scenario(&s)
    }

    #[test]
    fn move_lengths_are_multiples_of_the_quantum_and_sum_exactly() {
        for (cols, cell_nmi, n) in [
            (30, 2.0, Neighborhood::N8),
            (512, 1.0, Neighborhood::N8),
            (512, 1.9, Neighborhood::N8),
            (300, 0.3, Neighborhood::N16),
            (4096, 1.0, Neighborhood::N32),
            (4096, 1.3, Neighborhood::N32),
            (4096, 1.99, Neighborhood::N32),
        ] {
            let rules = rules_on(cols, cols, cell_nmi, n);
            let t = &rules.table;
            let q = t.quantum_nmi;
            assert!(
                q > 0.0 && q == 2f64.powi(q.log2() as i32),
                "{q} is a power of two"
            );
            // The bound on the sums a search forms is below 2^49 quanta,
            // and the quantum the least power of two that makes it so.
            let longest = rules.moves.moves.iter().map(|m| m.len).fold(1.0, f64::max);
            let bound = (cols as f64 * cols as f64 + 2.0 * cols as f64) * longest * cell_nmi;
            assert!(bound < 2f64.powi(G_BITS as i32) * q && bound >= 2f64.powi(48) * q);
            let most = if cols == 4096 { -22 } else { -29 };
            assert!(
                q < 2f64.powi(most) * cell_nmi,
                "{q} nmi for {cols} cells of {cell_nmi}"
            );
            let lengths: Vec<f64> = (0..t.len).map(|d| t.step(d).length_nmi).collect();
            for (d, &len) in lengths.iter().enumerate() {
                let exact = rules.moves.moves[d].len * cell_nmi;
                assert_eq!(
                    (len / q).fract(),
                    0.0,
                    "dir {d}: {len} is a multiple of {q}"
                );
                assert!(
                    len >= exact && len - exact < q,
                    "dir {d}: {len} rounds {exact} up"
                );
            }
            // A long walk, summed in two orders: the same bits (with the
            // lengths as they were, the orders differ in the last bits).
            let walk: Vec<f64> = (0..20_000)
                .map(|i| lengths[(i * 7 + i / 3) % t.len])
                .collect();
            let forward: f64 = walk.iter().sum();
            let backward: f64 = walk.iter().rev().sum();
            assert_eq!(forward.to_bits(), backward.to_bits(), "{cols} cells, {n:?}");
        }
    }

    #[test]
    fn cells_too_large_or_too_small_for_a_quantum_plan_unrounded() {
        for cell_nmi in [1e308, 1e-300] {
            let mut s = Scenario::from_toml("case1.toml", crate::scenario::CASE1_TOML).unwrap();
            s.grid = Grid {
                cols: 2,
                rows: 2,
                cell_nmi,
            };
            s.aircraft.start = crate::model::geometry::v2(0.5 * cell_nmi, 0.5 * cell_nmi);
            s.aircraft.goal = crate::model::geometry::v2(1.5 * cell_nmi, 1.5 * cell_nmi);
            (s.restricted, s.weather, s.traffic, s.updates) = Default::default();
            s.limits.dmax_nmi = None;
            let rules = Rules::for_scenario(&s);
            assert_eq!(rules.table.quantum_nmi(), 0.0, "{cell_nmi}");
            assert_eq!(rules.table.length_nmi(1.0), cell_nmi);
            let mut search = crate::search::Search::new(rules.clone(), false).unwrap();
            let route = search.run().expect("a route on a free grid");
            assert_eq!(*route.cells.last().unwrap(), rules.goal);
        }
    }

    #[test]
    fn the_octile_distance_is_the_exact_cost_of_a_free_path() {
        let mut rules = rules_on(512, 512, 1.0, Neighborhood::N8);
        rules.goal = rules.grid.id(500, 3);
        let h = rules.goal_distance();
        let (straight, diagonal) = (
            rules.table.step(2).length_nmi,
            rules.table.step(1).length_nmi,
        );
        assert_eq!((rules.moves.moves[2].dx, rules.moves.moves[2].dy), (1, 0));
        assert_eq!(rules.moves.moves[1].dx.abs(), 1);
        assert_eq!(rules.moves.moves[1].dy.abs(), 1);
        for (c, r) in [(0i64, 511i64), (17, 400), (499, 3), (500, 3), (3, 3)] {
            let (dx, dy) = ((500 - c).abs(), (3 - r).abs());
            // Diagonal moves first, then straight ones, added one by one.
            let mut g = 0.0;
            for _ in 0..dx.min(dy) {
                g += diagonal;
            }
            for _ in 0..(dx - dy).abs() {
                g += straight;
            }
            assert_eq!(h.at(c, r), g, "({c}, {r})");
        }
    }

    #[test]
    fn h_in_quanta_is_exact_for_8_moves_and_consistent_for_all() {
        for n in [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32] {
            let mut rules = rules_on(64, 48, 2.0, n);
            rules.goal = rules.grid.id(41, 7);
            let h = rules.goal_distance();
            let q = rules.table.quantum_nmi();
            for cell in 0..rules.grid.cell_count() as CellId {
                let (c, r) = rules.grid.col_row(cell);
                let (c, r) = (c as i64, r as i64);
                let hq = h.at_quanta(c, r);
                if n == Neighborhood::N8 {
                    assert_eq!(hq as f64 * q, h.at(c, r), "({c}, {r})");
                } else {
                    assert!(hq as f64 * q <= h.at(c, r), "({c}, {r}) {n:?}");
                }
                // Consistent: no move lowers G + H.
                for d in 0..rules.moves.len() {
                    let s = rules.table.step(d);
                    let (c2, r2) = (c + s.dx as i64, r + s.dy as i64);
                    if (0..64).contains(&c2) && (0..48).contains(&r2) {
                        assert!(
                            hq <= s.quanta + h.at_quanta(c2, r2),
                            "({c}, {r}) dir {d} {n:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn culled_verdicts_are_the_exact_verdicts() {
        let mut rejected = [0u32; Rule::ALL.len()];
        let mut near = Nearby::default();
        let (mut left_out, mut tested) = (0, 0);
        for seed in 1..=4 {
            let spec = RandomSpec {
                seed,
                cols: 30,
                rows: 30,
                restricted: 2,
                weather: 4,
                traffic: 20,
            };
            let Some(s) = random_scenario(&spec) else {
                continue;
            };
            let mut rules = Rules::for_scenario(&s);
            for sep in [1.0, 5.0, 12.0] {
                rules.limits.separation_nmi = sep;
                for cell in 0..rules.grid.cell_count() as CellId {
                    for dir in 0..rules.moves.len() {
                        let Some(to) = rules.target(cell, dir) else {
                            continue;
                        };
                        let (a, b) = (rules.grid.centre(cell), rules.grid.centre(to));
                        for t in [0.0, 97.0, 233.5, 401.0] {
                            let tb = t + rules.table.step(dir).length_nmi / rules.speed_nmi_s();
                            let leg = Leg {
                                masks: rules.static_obstacles().masks(cell),
                                dir,
                                a,
                                t,
                                b,
                                tb,
                            };
                            let got = rules.check_after_turn(&leg, 0.0, None).err();
                            rules.nearby(a, t, &mut near);
                            let by_near = rules.check_after_turn(&leg, 0.0, Some(&near)).err();
                            let want = match rules.static_obstacles().blocks(cell, dir) {
                                Some(rule) => Some(rule),
                                None => exact_verdict(&rules, a, t, b, tb),
                            };
                            assert_eq!(got, want, "seed {seed} cell {cell} dir {dir} t {t}");
                            assert_eq!(by_near, want, "nearby: seed {seed} cell {cell} dir {dir}");
                            if let Some(rule) = got {
                                rejected[rule as usize] += 1;
                            }
                            let all = rules.traffic().len() + rules.moving_weather().len();
                            left_out += all - near.weather.len() - near.traffic.len();
                            tested += all;
                        }
                    }
                }
            }
        }
        // The comparison saw both kinds of rejection, and clear moves.
        assert!(rejected[Rule::Weather as usize] > 100);
        assert!(rejected[Rule::Separation as usize] > 100);
        // `nearby` leaves most of what moves out, yet no verdict changes.
        assert!(left_out * 2 > tested, "{left_out} of {tested}");
    }
}
