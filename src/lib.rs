//! skyroute: safe, fuel-efficient routes for a civil airplane across a gridded
//! airspace, by the constrained A* of Xie and Zhong, "Path planning for civil
//! airplanes based on A*" (NTU ATMRI), and beyond.
//!
//! The planning core (this library, without the terminal UI) is:
//! - [`geometry`]: points, shapes, exact segment and closest-approach tests;
//! - [`airspace`]: the grid, static areas, weather and traffic;
//! - [`scenario`]: the TOML scenario format and its validation;
//! - [`moves`]: the 8/16/32 move directions and their cell footprints;
//! - [`rules`]: the rules a move must obey and the cost of a route;
//! - [`search`]: the A* stepper over (cell, heading, time slot) states;
//! - [`plan`]: one-shot planning and why there is no route;
//! - [`simulation`]: flying a route and replanning on forecast updates;
//! - [`random`]: seeded random scenarios.

pub mod airspace;
pub mod geometry;
pub mod moves;
pub mod plan;
pub mod random;
pub mod report;
pub mod rules;
pub mod scenario;
pub mod search;
pub mod simulation;

pub mod cli;
