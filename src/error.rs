//! The program's one error type: what can go wrong in the UI's public
//! calls (a bad key string, an error of the planning library, such as a
//! scenario it cannot set up a search for, the terminal), each with the
//! message the command line prints.

use std::io;

/// What can go wrong in the program beyond the planning library's errors.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// `--keys` named a key there is none of (the name between `<` and `>`).
    #[error("unknown key name `<{name}>` in --keys")]
    Keys {
        /// The name as given.
        name: String,
    },
    /// An error of the planning library (a search it cannot set up, say).
    #[error(transparent)]
    Core(#[from] skyroute_core::error::Error),
    /// The terminal could not be set up, drawn or read.
    #[error("terminal: {0}")]
    Terminal(#[from] io::Error),
}
