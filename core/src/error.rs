//! The library's one error type.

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
    /// A random scenario that could not be made.
    #[error(transparent)]
    Random(#[from] RandomError),
    /// A file that could not be read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        /// The file, as it was named.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A path that names no regular file: a directory, a FIFO, a device or
    /// a socket. Refused before it is opened for reading (a FIFO would wait
    /// for a writer; a device such as `/dev/zero` never ends).
    #[error("{}: cannot read {kind}: expected a regular file", path.display())]
    NotAFile {
        /// The path, as it was named.
        path: PathBuf,
        /// What it names, such as `a FIFO (named pipe)` or `a directory`.
        kind: &'static str,
    },
    /// A file larger than the input limit ([`crate::load::DEFAULT_MAX_INPUT_MIB`]
    /// MiB, or what [`crate::load::MAX_INPUT_MIB_VAR`] sets). Refused before it
    /// is read, or as soon as it has given more than the limit.
    #[error(
        "{}: {}: set SKYROUTE_MAX_INPUT_MIB to a larger number of MiB to read it",
        path.display(),
        too_large(*size, *limit)
    )]
    TooLarge {
        /// The file, as it was named.
        path: PathBuf,
        /// Its size in bytes; `None` when it gave more bytes than it said
        /// it had (it grew, or it is a file such as those of `/proc`).
        size: Option<u64>,
        /// The limit, in bytes.
        limit: u64,
    },
    /// A value of [`crate::load::MAX_INPUT_MIB_VAR`] that is not a whole
    /// number of MiB from 1 to the ceiling.
    #[error(
        "SKYROUTE_MAX_INPUT_MIB: expected a whole number of MiB from 1 to {max_mib}, found `{value}`"
    )]
    InputLimit {
        /// The value, as it was set.
        value: String,
        /// The largest it may be, [`crate::load::MAX_INPUT_MIB_CEILING`].
        max_mib: u64,
    },
}

/// The middle of [`Error::TooLarge`]'s message: the size, and the limit
/// in MiB.
fn too_large(size: Option<u64>, limit: u64) -> String {
    const MIB: u64 = 1 << 20;
    let limit = if limit.is_multiple_of(MIB) {
        format!("{} MiB", limit / MIB)
    } else {
        format!("{limit} bytes")
    };
    match size {
        Some(n) => format!(
            "the file has {n} bytes ({:.1} MiB), more than the input limit of {limit}",
            n as f64 / MIB as f64
        ),
        None => format!("the file has more bytes than the input limit of {limit}"),
    }
}

/// A result whose error is [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A scenario that could not be loaded: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}{}: {message}", place_line_column(*line, *column), field_part(field.as_deref()))]
pub struct LoadError {
    /// The file as it was named, or ``scenario `NAME` (built in code)``.
    pub file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    pub line: usize,
    /// 1-based, in characters.
    pub column: usize,
    /// The field's path, such as `restricted[1].circle.radius_nmi`.
    pub field: Option<String>,
    /// What was expected, and what was found.
    pub message: String,
}

/// `:line:column`, or nothing when the error is not about a place in the text.
fn place_line_column(line: usize, column: usize) -> String {
    if line > 0 {
        format!(":{line}:{column}")
    } else {
        String::new()
    }
}

/// `: field `path``, or nothing.
fn field_part(field: Option<&str>) -> String {
    field.map_or(String::new(), |f| format!(": field `{f}`"))
}

/// Bad benchmark input: the file, the line and, for a query, the field.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}{}: {message}", place_line(*line), field_part(field.as_deref()))]
pub struct FormatError {
    /// The file, as it was named.
    pub file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    pub line: usize,
    /// The field of a query line, such as `start_x`.
    pub field: Option<String>,
    /// What was expected, and what was found.
    pub message: String,
}

/// `:line`, or nothing when the error is not about a place in the text.
fn place_line(line: usize) -> String {
    if line > 0 {
        format!(":{line}")
    } else {
        String::new()
    }
}

/// Why [`crate::random::random_scenario`] gave no scenario.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RandomError {
    /// More areas, weather cells or aircraft than a random scenario may have.
    #[error("{what}: expected at most {max}, found {count}")]
    TooMany {
        /// `restricted`, `weather` or `traffic`.
        what: &'static str,
        /// How many were asked for.
        count: usize,
        /// The most allowed ([`crate::random::MAX_ITEMS`]).
        max: usize,
    },
    /// The grid's state space is too large for the search: every draw would
    /// fail the same way, so none is tried.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// No draw had a route.
    #[error("no draw of {draws} had a route; use fewer obstacles")]
    NoRoute {
        /// The draws tried ([`crate::random::MAX_DRAWS`]).
        draws: u64,
    },
}

/// A query the search cannot be set up for.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// A value the rules rely on is not what a validated scenario has: a
    /// scenario changed in code after it was built.
    #[error("{field}: {message}")]
    Invalid {
        /// The field's path, such as `aircraft.start`.
        field: String,
        /// What was expected, and what was found.
        message: String,
    },
    /// Rules asked for on a compiled airspace that is not the scenario's
    /// ([`crate::rules::CompiledAirspace::fits`]).
    #[error(
        "the compiled airspace is not the scenario's (its grid, neighbourhood, areas or static weather differ)"
    )]
    OtherAirspace,
    /// More states (cells x headings x time slots) than a search may hold.
    #[error(
        "the state space has {states} states, more than the {max} a search may hold: use fewer move directions, fewer time slots or a coarser grid"
    )]
    TooManyStates {
        /// The states the query needs.
        states: usize,
        /// The most a search may hold.
        max: usize,
    },
}
