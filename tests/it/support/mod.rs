//! Test support: the tier the tests run in ([`full_tier`],
//! [`proptest_config`], [`big_map_every`]; see `main.rs`) and where the
//! vendored data is ([`movingai_data`]); a fresh folder for a test
//! ([`TempDir`]); for the property tests, an
//! independent rule checker ([`checker`]), brute-force reference searches
//! built on it ([`brute`]), and random scenario generators ([`scengen`]).
//!
//! None of the last three calls `skyroute_core::rules`, `skyroute_core::model::geometry`,
//! `skyroute_core::model::moves` or `skyroute_core::search`: it reads the scenario's data
//! types, uses `Grid::centre` / `Grid::cell_at` for cell centres and
//! snapping, and re-implements every rule from the written contract.

pub mod brute;
pub mod checker;
pub mod scengen;

use proptest::test_runner::Config as ProptestConfig;
use std::path::PathBuf;

/// Whether the full tier runs: `SKYROUTE_FULL_TESTS=1` (the only place that
/// reads it).
pub fn full_tier() -> bool {
    std::env::var("SKYROUTE_FULL_TESTS").is_ok_and(|v| v == "1")
}

/// A property's cases: `default` in the default tier, `full` in the full
/// one, unless `PROPTEST_CASES` asks for another number (for a longer
/// hunt, or a shorter one). Generators that reject draws may reject 20 per
/// case.
pub fn proptest_config(default: u32, full: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(if full_tier() { full } else { default });
    ProptestConfig {
        cases,
        max_global_rejects: 20 * cases,
        ..ProptestConfig::default()
    }
}

/// Which Moving AI queries of the big maps (maze512-4-0, brc202d) a test
/// runs: query `i` when `i % big_map_every() == 0`: every one in the full
/// tier, every 10th in the default one (the scenario files list queries by
/// length bucket, so a tenth still covers every length).
pub fn big_map_every() -> usize {
    if full_tier() { 1 } else { 10 }
}

/// The Moving AI maps and scenarios vendored in `tests/data/movingai/`
/// (see its README).
pub fn movingai_data() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/movingai"))
}

/// A fresh, empty folder for one test, under Cargo's temporary folder for
/// tests; removed when dropped.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A folder named after the test (`tag`), the process and a counter.
    pub fn new(tag: &str) -> TempDir {
        use std::sync::atomic::{AtomicU32, Ordering};
        static N: AtomicU32 = AtomicU32::new(0);
        let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("a temporary folder");
        TempDir(p)
    }

    /// The folder.
    pub fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
