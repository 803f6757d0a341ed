//! The integration tests, one crate so that they link once:
//! `cargo test --release --test it` runs them all; name a module to run
//! only its tests (`cargo test --release --test it movingai::`).
//!
//! # Tiers
//! - Default (`cargo test --release`, the README's command): every test,
//!   with the Moving AI queries sampled (every query of arena, rmtst01 and
//!   random512-25-0, every 10th of maze512-4-0 and brc202d: 2,036 of the
//!   13,790), the property tests at 96 to 400 cases each (about 3,000
//!   in all) and the fuzz targets of `fuzz.rs` (about 1,400 inputs). Well
//!   under a minute on two cores, after the build.
//! - Full (`SKYROUTE_FULL_TESTS=1 cargo test --release`, what CI runs):
//!   the same tests, with every Moving AI query, larger samples of the
//!   plain search on them, some 120,000 property cases (2,048 to 16,384
//!   each) and about 28,000 fuzz inputs. Under 3 minutes on two busy
//!   cores.
//!
//! `support::full_tier` is the one place that reads the variable;
//! `PROPTEST_CASES=n` sets every property's cases in either tier. No test
//! times anything: speed is for `benches/`.
//!
//! Beside this crate stays one binary of its own: `tests/alloc.rs` (it
//! installs a counting global allocator, which would serve every test here).

mod advice;
mod cases;
mod changed_in_code;
mod cli;
mod e2e_tmux;
#[cfg(unix)] // FIFOs, modes and symlinks.
mod files;
mod flights;
mod fuzz;
mod jump;
mod layout;
mod map_gates;
mod movingai;
mod properties;
mod reuse;
mod scenario_errors;
mod support;
mod ui;
