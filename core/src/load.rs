//! Opening a scenario file of any format the library reads.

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
