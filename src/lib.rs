//! The `skyroute` program: its commands ([`cli`]) and its terminal UI
//! ([`ui`]), on the planning library [`skyroute_core`].

pub mod cli;
pub mod ui;
