//! The program's one error type: what can go wrong in the UI's public
//! calls (a bad key string, a scenario the planner cannot set up, the
//! terminal), each with the message the command line prints.

use skyroute_core::search::SetupError;
use std::io;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// `--keys` named a key there is none of (the name between `<` and `>`).
    #[error("unknown key name `<{name}>` in --keys")]
    Keys { name: String },
    /// The planner cannot search the scenario.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The terminal could not be set up, drawn or read.
    #[error("terminal: {0}")]
    Terminal(#[from] io::Error),
}
