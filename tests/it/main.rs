//! The integration tests, one crate so that they link once:
//! `cargo test --release --test it` runs them all; name a module to run
//! only its tests (`cargo test --release --test it movingai::`).
//!
//! Beside it stay their own binaries: `tests/alloc.rs` (it installs a
//! counting global allocator), `tests/ui.rs` and `tests/e2e_tmux.rs`.

mod cases;
mod cli;
mod jump;
mod movingai;
mod properties;
mod reuse;
mod scenario_errors;
mod support;
