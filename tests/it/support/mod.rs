//! Test support shared by the property tests: an independent rule checker
//! ([`checker`]), brute-force reference searches built on it ([`brute`]),
//! and random scenario generators ([`scengen`]).
//!
//! None of this calls `skyroute_core::rules`, `skyroute_core::model::geometry`,
//! `skyroute_core::model::moves` or `skyroute_core::search`: it reads the scenario's data
//! types, uses `Grid::centre` / `Grid::cell_at` for cell centres and
//! snapping, and re-implements every rule from the written contract.

pub mod brute;
pub mod checker;
pub mod scengen;
