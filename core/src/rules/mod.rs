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
//!
//! Here: [`Rules`], the query (gates, start time, limits and weights) on
//! its compiled airspace; the checks of a move ([`Rules::check`], [`Leg`]); the
//! cost model ([`cost`]); the moves laid on the grid ([`MoveTable`]); the
//! static obstacles compiled per grid ([`StaticObstacles`]) and the bitmap
//! jump points read ([`JumpBits`]); the time slots and what moves near a
//! move ([`TimeSlots`], [`Nearby`]).

mod checks;
mod compiled;
pub mod cost;
mod jump_bits;
mod move_table;
mod obstacles;
mod time;

pub use checks::Leg;
pub use compiled::CompiledAirspace;
pub use cost::{MoveCost, StateCost, Terms};
pub use jump_bits::{JumpBits, OPEN_SHARE_TO_JUMP};
pub use move_table::{G_BITS, MAX_MOVES, MoveStep, MoveTable};
pub use obstacles::StaticObstacles;
pub use time::{Nearby, TimeSlots};

use crate::error::SetupError;
use crate::model::airspace::{CellId, Grid, Traffic, TrafficBound, Weather, WeatherBound};
use crate::model::geometry::{Vec2, angle_between_deg, heading_vec, point_segment_distance, v2};
use crate::model::moves::Moves;
#[cfg(test)]
use crate::model::moves::Neighborhood;
use crate::scenario::{CostWeights, Limits, Scenario};
use std::sync::Arc;

/// Tolerance on the turn and deviation limits, so that a turn of exactly
/// Amax computed in floating point is allowed.
pub const LIMIT_EPS: f64 = 1e-9;

/// Why a move was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// The turn from the incoming direction, or from the initial heading at
    /// the start, is above Amax ([`Limits::amax_deg`]).
    Amax,
    /// The move's end node lies farther than Dmax from the reference route
    /// ([`Limits::dmax_nmi`]).
    Dmax,
    /// The move touches a static area.
    Restricted,
    /// The move touches weather grown by its margin: static weather, or
    /// moving weather where it is at the moment each point is flown (for a
    /// route of no moves, weather over the start at `t0`).
    Weather,
    /// Another aircraft comes closer than [`Limits::separation_nmi`] at some
    /// instant of the move (for a route of no moves, at the start at `t0`).
    Separation,
}

impl Rule {
    /// Every rule, in the order [`Rules::check`] applies them; `rule as usize`
    /// is its index here and in [`crate::search::Stats::rejected`].
    pub const ALL: [Rule; 5] = [
        Rule::Amax,
        Rule::Dmax,
        Rule::Restricted,
        Rule::Weather,
        Rule::Separation,
    ];

    /// The rules with a count above zero in `counts` (indexed in the
    /// order of [`Rule::ALL`], as [`crate::search::Stats::rejected`]), most
    /// frequent first (in that order among equal counts).
    pub fn by_count<T: Copy + Ord + Default>(counts: &[T; 5]) -> Vec<(Rule, T)> {
        let mut v: Vec<(Rule, T)> = Rule::ALL
            .iter()
            .map(|&r| (r, counts[r as usize]))
            .filter(|x| x.1 > T::default())
            .collect();
        v.sort_by_key(|x| std::cmp::Reverse(x.1));
        v
    }

    /// The rule's name in lower case (`"amax"`, `"dmax"`, `"restricted"`,
    /// `"weather"`, `"separation"`), as reports print it.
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

/// The rules and cost of one planning query: the query (gates, start time,
/// limits, weights, what moves) laid on a compiled airspace it shares
/// ([`CompiledAirspace`]).
#[derive(Clone, Debug)]
pub struct Rules {
    /// The grid, moves and static obstacles.
    airspace: Arc<CompiledAirspace>,
    /// Weather that moves (static weather is compiled into the obstacles),
    /// with the bounds that cull its tests ([`Weather::may_touch`]).
    moving_weather: Arc<[(Weather, WeatherBound)]>,
    /// Other aircraft, with the bounds that cull their tests
    /// ([`Traffic::may_come_within`]).
    traffic: Arc<[(Traffic, TrafficBound)]>,
    /// The hard limits: Amax, Dmax and the separation.
    pub limits: Limits,
    /// The weights of the turn cost A and the deviation cost D.
    pub cost: CostWeights,
    /// The airplane's speed, nmi per second.
    speed_nmi_s: f64,
    /// Where this query starts: cell, time and the heading flown into it.
    pub start: CellId,
    /// The time at `start`, seconds: 0 at the start gate, or when the
    /// airplane reaches `start` where the simulation replans in flight.
    pub t0: f64,
    /// The heading flown into `start`, degrees, 0 = north, clockwise, in
    /// `[0, 360)`; it limits and costs the first turn. `None`: the first move
    /// may take any direction, at no turn cost.
    pub initial_heading_deg: Option<f64>,
    /// The cell of the end gate, where every route ends.
    pub goal: CellId,
    /// The reference route, between the scenario's snapped gates.
    pub reference: (Vec2, Vec2),
    /// `Some` when anything moves, so that time matters.
    pub time: Option<TimeSlots>,
}

impl Rules {
    /// The rules of a scenario, with the forecast known at t = 0: its
    /// airspace compiled, and the query laid on it ([`Rules::on`]).
    pub fn for_scenario(s: &Scenario) -> Result<Rules, SetupError> {
        Rules::on(Arc::new(CompiledAirspace::compile(s)?), s)
    }

    /// The rules of the query of scenario `s` (gates, limits, weights,
    /// speed, time step, moving weather and traffic), from its start gate
    /// at t = 0, on `airspace`, which must be the compiled airspace of `s`
    /// ([`CompiledAirspace::fits`]). Fails, rather than panic later, when
    /// it is not, or when a value the rules rely on is not what a validated
    /// scenario has (a gate outside the grid, a speed that is not a
    /// positive number, ...): a scenario changed in code after it was built
    /// is checked here.
    pub fn on(airspace: Arc<CompiledAirspace>, s: &Scenario) -> Result<Rules, SetupError> {
        if !airspace.fits(s) {
            return Err(SetupError::OtherAirspace);
        }
        s.check_query()?;
        let grid = *airspace.grid();
        let start = grid.cell_at(s.aircraft.start).expect("checked gate");
        let goal = grid.cell_at(s.aircraft.goal).expect("checked gate");
        let moving_weather: Arc<[_]> = s
            .weather
            .iter()
            .filter(|w| w.is_moving())
            .map(|w| (w.clone(), w.bound()))
            .collect();
        let traffic: Arc<[_]> = s.traffic.iter().map(|x| (x.clone(), x.bound())).collect();
        let time = (!moving_weather.is_empty() || !traffic.is_empty()).then_some(TimeSlots {
            step_s: s.search.time_step_s,
            slots: s.search.time_slots,
        });
        Ok(Rules {
            airspace,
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
        })
    }

    /// The compiled airspace the query is laid on.
    pub fn airspace(&self) -> &Arc<CompiledAirspace> {
        &self.airspace
    }

    /// The grid: cells `[col, row]`, row 0 southernmost, `CellId = row *
    /// cols + col`.
    #[inline]
    pub fn grid(&self) -> &Grid {
        self.airspace.grid()
    }

    /// The move directions of the scenario's neighbourhood, clockwise from
    /// north: a direction `dir` is an index into `moves().moves`.
    #[inline]
    pub fn moves(&self) -> &Moves {
        self.airspace.moves()
    }

    /// The moves laid on the grid: cell id steps, and lengths rounded up to
    /// a multiple of the table's quantum.
    #[inline]
    pub fn table(&self) -> &MoveTable {
        self.airspace.table()
    }

    /// Whether [`Rules::static_cost`] is the same function under both
    /// rules, between the same start and goal: all that H around the
    /// static obstacles ([`crate::heuristic::around_obstacles`]) depends
    /// on: the same compiled airspace (by value), gates, reference route,
    /// Dmax and deviation weight.
    pub fn same_static_costs(&self, other: &Rules) -> bool {
        self.airspace.same_as(&other.airspace)
            && self.start == other.start
            && self.goal == other.goal
            && self.reference == other.reference
            && self.limits.dmax_nmi == other.limits.dmax_nmi
            && self.cost.deviation_weight == other.cost.deviation_weight
    }

    /// The static areas and static weather, compiled for this grid and
    /// neighbourhood.
    pub fn static_obstacles(&self) -> &StaticObstacles {
        self.airspace.obstacles()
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
        point_segment_distance(self.grid().centre(cell), self.reference.0, self.reference.1)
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

    /// The turn in degrees for move `dir` after move `incoming`, or after the
    /// initial heading when `incoming` is `None` (0 without one).
    #[inline]
    pub fn turn(&self, incoming: Option<usize>, dir: usize) -> f64 {
        match incoming {
            Some(a) => self.moves().turn(a, dir),
            None => match self.initial_heading_deg {
                Some(h) => {
                    let m = &self.moves().moves[dir];
                    angle_between_deg(heading_vec(h), v2(m.dx as f64, m.dy as f64))
                }
                None => 0.0,
            },
        }
    }

    /// The cell one move `dir` from `cell`, if inside the grid.
    #[inline]
    pub fn target(&self, cell: CellId, dir: usize) -> Option<CellId> {
        let (c, r) = self.grid().col_row(cell);
        let m = &self.moves().moves[dir];
        self.grid()
            .checked_id(c as i64 + m.dx as i64, r as i64 + m.dy as i64)
    }
}

/// The rules of the paper's case 1 (for tests).
#[cfg(test)]
pub(crate) fn case1() -> Rules {
    Rules::for_scenario(&Scenario::from_toml("case1.toml", crate::scenario::CASE1_TOML).unwrap())
        .unwrap()
}

/// Rules for case 1 with another grid and neighbourhood (for tests).
#[cfg(test)]
pub(crate) fn rules_on(cols: u32, rows: u32, cell_nmi: f64, n: Neighborhood) -> Rules {
    let mut s = Scenario::from_toml("case1.toml", crate::scenario::CASE1_TOML).unwrap();
    s.grid = Grid {
        cols,
        rows,
        cell_nmi,
    };
    s.search.neighborhood = n;
    Rules::for_scenario(&s).unwrap()
}

#[cfg(test)]
mod tests {
    use super::Rule;

    #[test]
    fn rules_by_count_are_the_counted_ones_most_frequent_first() {
        assert_eq!(Rule::by_count(&[0u32; 5]), vec![]);
        assert_eq!(
            Rule::by_count(&[3u32, 0, 7, 3, 1]),
            vec![
                (Rule::Restricted, 7),
                (Rule::Amax, 3),
                (Rule::Weather, 3),
                (Rule::Separation, 1)
            ]
        );
        assert_eq!(Rule::by_count(&[0u64, 2, 0, 0, 0]), vec![(Rule::Dmax, 2)]);
    }
}
