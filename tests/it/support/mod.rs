//! Test support: where the vendored data is ([`movingai_data`]); and, for
//! the property tests, an independent rule checker ([`checker`]),
//! brute-force reference searches built on it ([`brute`]), and random
//! scenario generators ([`scengen`]).
//!
//! None of this calls `skyroute_core::rules`, `skyroute_core::model::geometry`,
//! `skyroute_core::model::moves` or `skyroute_core::search`: it reads the scenario's data
//! types, uses `Grid::centre` / `Grid::cell_at` for cell centres and
//! snapping, and re-implements every rule from the written contract.

pub mod brute;
pub mod checker;
pub mod scengen;

use std::path::PathBuf;

/// The Moving AI maps and scenarios vendored in `tests/data/movingai/`
/// (see its README).
pub fn movingai_data() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/movingai"))
}
