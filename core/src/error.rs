//! The library's one error type.

use crate::movingai::FormatError;
use crate::scenario::LoadError;
use crate::search::SetupError;
use std::path::PathBuf;

/// Everything that can go wrong in the library. Each variant's message says
/// where (the file, and the line, column and field where there is one) and
/// what was expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scenario, from a file or built in code, that is not valid.
    #[error(transparent)]
    Scenario(#[from] LoadError),
    /// A Moving AI `.map` or `.map.scen` file that is not valid, or a query
    /// that does not fit its map.
    #[error(transparent)]
    MovingAi(#[from] FormatError),
    /// A query that the search cannot hold.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// A file that could not be read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        /// The file, as it was named.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// A result whose error is [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
