//! skyroute: safe, fuel-efficient routes for a civil airplane across a gridded
//! airspace, by the constrained A* of Xie and Zhong, "Path planning for civil
//! airplanes based on A*" (NTU ATMRI), and beyond.
//!
//! This is the planning library, with no terminal or command-line
//! dependency; the `skyroute` binary builds its terminal UI and commands on
//! it. Its modules:
//! - [`model`]: points, shapes and exact segment and closest-approach tests
//!   ([`model::geometry`]); the grid, static areas, weather and traffic
//!   ([`model::airspace`]); the 8/16/32 move directions and their cell
//!   footprints ([`model::moves`]);
//! - [`scenario`]: the TOML scenario format and its validation;
//! - [`rules`]: the rules a move must obey and the cost of a route;
//! - [`search`]: the A* stepper over (cell, heading, time slot) states;
//!   its open lists ([`search::queue`]) and jump point search for the plain
//!   8-direction case ([`search::jump`]);
//! - [`heuristic`]: H around the static obstacles, by a reverse resumable A*;
//! - [`plan`]: one-shot planning and why there is no route;
//! - [`simulation`]: flying a route and replanning on forecast updates;
//! - [`random`]: seeded random scenarios;
//! - [`movingai`]: the Moving AI Lab benchmark formats and a runner.
//!
//! # Example
//! Plan the paper's case 1 (embedded in the crate) and check the route keeps
//! its separation from the crossing traffic:
//! ```
//! use skyroute_core::{plan::plan, rules::Rules, scenario::{Scenario, CASE1_TOML}, search::SearchOptions};
//!
//! let scenario = Scenario::from_toml("case1.toml", CASE1_TOML).unwrap();
//! let rules = Rules::for_scenario(&scenario);
//! let p = plan(&rules, SearchOptions::default()).unwrap();
//! let route = p.route.expect("case 1 has a route");
//! assert_eq!(route.cells[0], rules.start);
//! assert_eq!(*route.cells.last().unwrap(), rules.goal);
//! assert!(p.min_separation.unwrap().distance_nmi >= scenario.limits.separation_nmi);
//! // F = G + A + D at the goal, where H = 0.
//! let t = p.terms.unwrap();
//! assert!((t.total - (t.distance_nmi + t.turn_cost + t.deviation_cost)).abs() < 1e-9);
//! ```
//!
//! The same route, one expansion at a time:
//! ```
//! use skyroute_core::{rules::Rules, scenario::{Scenario, CASE1_TOML}, search::{Search, SearchOptions, Step}};
//!
//! let rules = Rules::for_scenario(&Scenario::from_toml("case1", CASE1_TOML).unwrap());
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

pub mod error;
pub mod heuristic;
pub mod load;
pub mod model;
pub mod movingai;
pub mod plan;
mod queue;
pub mod random;
pub mod rules;
pub mod scenario;
pub mod search;
pub mod simulation;
