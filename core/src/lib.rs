//! skyroute-core: safe, fuel-efficient routes for a civil airplane across
//! a gridded airspace, by the constrained A* of Xie and Zhong, "Path
//! planning for civil airplanes based on A*" (NTU ATMRI), and beyond.
//!
//! The planning library of skyroute, with no terminal or command-line
//! dependency (the `skyroute` program builds its terminal UI and commands
//! on it). A route's cost is F = G + H + A + D: distance, an admissible
//! estimate of the cost to go, turning and deviation from the reference
//! route ([`rules::cost`] is where the formula lives), under the hard
//! limits Amax (the largest turn), Dmax (the largest distance from the
//! reference route) and the separation minimum from other aircraft at every
//! instant.
//!
//! What a user needs is re-exported here; the modules, by layer:
//! - [`model`]: points, shapes and exact segment and closest-approach tests
//!   ([`model::geometry`]); the grid ([`model::grid`]); static areas and
//!   weather ([`model::airspace`]); other aircraft ([`model::traffic`]); the
//!   8/16/32 move directions and their cell footprints ([`model::moves`]);
//! - [`scenario`]: the TOML scenario format, its validation and a builder;
//! - [`rules`]: the rules a move must obey and the cost model;
//! - [`heuristic`]: H in closed form, and around the static obstacles by a
//!   reverse resumable A*;
//! - [`search`]: the A* stepper over (cell, heading, time slot) states, with
//!   jump point search for the plain 8-direction case;
//! - [`plan`](mod@plan): one-shot planning and why there is no route;
//! - [`simulation`]: flying a route and replanning on forecast updates;
//! - [`random`]: seeded random scenarios;
//! - [`movingai`]: the Moving AI Lab benchmark formats and a runner;
//! - [`load`]: opening a scenario file of either format;
//! - [`error`]: the library's one error type, [`Error`].
//!
//! # Example
//! Plan the paper's case 1 (embedded in the crate) and check the route keeps
//! its separation from the crossing traffic:
//! ```
//! use skyroute_core::{CASE1_TOML, PlanOutcome, Rules, Scenario, SearchOptions, plan};
//!
//! let scenario = Scenario::from_toml("case1.toml", CASE1_TOML).unwrap();
//! let rules = Rules::for_scenario(&scenario).unwrap();
//! let p = plan(&rules, SearchOptions::default()).unwrap();
//! let PlanOutcome::Found(found) = &p.outcome else {
//!     panic!("case 1 has a route");
//! };
//! assert_eq!(found.route.cells[0], rules.start);
//! assert_eq!(*found.route.cells.last().unwrap(), rules.goal);
//! let closest = found.min_separation.as_ref().expect("case 1 has traffic");
//! assert!(closest.distance_nmi >= scenario.limits.separation_nmi);
//! // F = G + A + D at the goal, where H = 0.
//! let t = found.terms;
//! assert!((t.total - (t.distance_nmi + t.turn_cost + t.deviation_cost)).abs() < 1e-9);
//! ```
//!
//! The same route, one expansion at a time:
//! ```
//! use skyroute_core::{CASE1_TOML, Rules, Scenario, Search, SearchOptions, Step};
//!
//! let rules = Rules::for_scenario(&Scenario::from_toml("case1", CASE1_TOML).unwrap()).unwrap();
//! let mut search = Search::new(rules, SearchOptions::default()).unwrap();
//! let mut steps = 0;
//! loop {
//!     match search.step() {
//!         Step::Expanded(e) => { steps += 1; assert!(e.successors.len() <= 16); }
//!         Step::Found => break,
//!         Step::Exhausted => unreachable!("case 1 has a route"),
//!     }
//! }
//! assert_eq!(steps as u64, search.stats().expanded);
//! assert!(search.route().is_some());
//! ```

#![warn(missing_docs)]

pub mod conflicts;
pub mod error;
pub mod heuristic;
pub mod load;
pub mod model;
pub mod movingai;
pub mod plan;
mod queue;
pub mod random;
mod read;
pub mod relax;
pub mod rules;
pub mod scenario;
pub mod search;
pub mod simulation;

pub use conflicts::{Conflict, ConflictKind};
pub use error::{Error, FormatError, LoadError, RandomError, Result, SetupError};
pub use load::open;
pub use model::airspace::{Area, AreaKind, CellId, Grid, Motion, Traffic, Weather};
pub use model::geometry::{Shape, Vec2, v2};
pub use model::moves::Neighborhood;
pub use plan::{FoundRoute, NoRoute, Plan, PlanOutcome, Separation, plan, plan_with};
pub use random::{RandomSpec, random_scenario};
pub use relax::{RelaxOptions, Relaxable, Relaxations, relaxations};
pub use rules::{CompiledAirspace, Rule, Rules, Terms};
pub use scenario::{
    Aircraft, CASE1_TOML, CostWeights, Limits, Scenario, ScenarioBuilder, SearchSettings, Update,
};
pub use search::{
    Expansion, Heuristic, JumpPoints, Outcome, Route, Search, SearchOptions, Stats, Step, Waypoint,
};
pub use simulation::{Flight, FlightStatus, Replan, Simulator, fly};
