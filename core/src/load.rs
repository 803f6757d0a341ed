//! Opening a scenario file of any format the library reads.
//!
//! # What the library reads
//! Every file it reads (a TOML scenario, a Moving AI `.map` or
//! `.map.scen`, through [`open`], [`Scenario::load`] or the [`movingai`]
//! loaders) must be a regular file: a directory, a FIFO, a device or a
//! socket is refused with [`Error::NotAFile`] before it is opened (a FIFO
//! would wait for a writer, `/dev/zero` would never end). A link is
//! followed to what it names. A file may hold at most
//! [`DEFAULT_MAX_INPUT_MIB`] MiB, unless the environment variable
//! [`MAX_INPUT_MIB_VAR`] (`SKYROUTE_MAX_INPUT_MIB`) sets another whole
//! number of MiB; a larger file is refused with [`Error::TooLarge`] before
//! it is read, and a file that grows past the limit as it is read stops
//! there. A bad value of the variable is [`Error::InputLimit`].

pub use crate::read::{DEFAULT_MAX_INPUT_MIB, MAX_INPUT_MIB_CEILING, MAX_INPUT_MIB_VAR, file_kind};

use crate::error::Error;
use crate::movingai;
use crate::scenario::Scenario;
use std::path::Path;

/// Opens any scenario file: a Moving AI `.map` (with its gates from the
/// `.map.scen` beside it, see [`movingai::load_map_with_gates`]), else a
/// TOML scenario ([`Scenario::load`]). The error says where.
pub fn open(path: &Path) -> Result<Scenario, Error> {
    if path.extension().is_some_and(|x| x == "map") {
        movingai::load_map_with_gates(path)
    } else {
        Scenario::load(path)
    }
}
