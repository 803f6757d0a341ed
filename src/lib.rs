//! The `skyroute` program: its commands ([`cli`]) and its terminal UI
//! ([`ui`]), on the planning library [`skyroute_core`], with its one
//! [`error`] type.

pub mod cli;
pub mod error;
pub mod ui;
