//! Scenario files: the TOML format (serde), its validation, and the errors
//! that say where (file, line, column, field) and what was expected.
//!
//! Loading goes in two passes. serde reads the text into the `File*` types,
//! which mirror the format and reject unknown keys and wrong types; then
//! `Scenario::from_file` checks every value and builds the domain types.
//! A check that fails names the field by its path (`restricted[2].circle`),
//! and the path is looked up in the parsed document to give the line and
//! column.

mod builder;
mod file;
mod map_layer;
mod path;
mod span;
mod validate;

pub use crate::error::LoadError;
pub use builder::ScenarioBuilder;
#[cfg(test)]
pub(crate) use path::MAX_MESSAGE_CHARS;
pub(crate) use path::one_line;

use crate::error::{Error, SetupError};
use crate::model::airspace::{Area, Grid, Traffic, Weather};
use crate::model::geometry::{TOUCH_EPS, Vec2};
use crate::model::moves::Neighborhood;
use file::{FileScenario, inline_array, inline_subtables};
use span::{invalid_error, line_col, serde_error};
use std::path::Path;

/// The largest number of cells along either side of the grid.
pub const MAX_GRID_SIDE: u32 = 4096;
/// The most time slots a (cell, heading) may have.
pub const MAX_TIME_SLOTS: u32 = 64;
/// The smallest cell, nmi (about 1.9 m).
pub const MIN_CELL_NMI: f64 = 1e-3;
/// The largest cell, nmi.
pub const MAX_CELL_NMI: f64 = 1e3;
/// The widest area, nmi: the Earth's circumference.
pub const MAX_EXTENT_NMI: f64 = 21_600.0;
/// The fastest airplane, knots.
pub const MAX_SPEED_KT: f64 = 2_000.0;
/// The largest turn or deviation weight.
pub const MAX_WEIGHT: f64 = 1e6;

fn setup_error(inv: path::Invalid) -> SetupError {
    SetupError::Invalid {
        field: path::format_path(&inv.path),
        message: inv.message,
    }
}

/// The paper's case 1, embedded so that `skyroute` runs from any folder.
pub const CASE1_TOML: &str = include_str!("../../../scenarios/case1.toml");

/// A validated scenario: from a file ([`Scenario::load`],
/// [`Scenario::from_toml`]) or built in code ([`Scenario::builder`]), never
/// by a struct literal outside this crate. Its fields may be read and
/// changed; a change is checked where the rules are made
/// ([`crate::rules::Rules::for_scenario`] and [`crate::rules::Rules::on`]
/// fail, naming the field, on what a file may not hold), or at once with
/// [`Scenario::to_builder`] and [`build`](ScenarioBuilder::build).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Scenario {
    /// The scenario's name, as shown in reports.
    pub name: String,
    /// A line or two on what it shows, if given.
    pub description: Option<String>,
    /// The grid over the area; coordinates are nmi from its south-west
    /// corner.
    pub grid: Grid,
    /// The airplane: gates, speed and initial heading.
    pub aircraft: Aircraft,
    /// The hard limits: Amax, Dmax and the separation.
    pub limits: Limits,
    /// The weights of the turning (A) and deviation (D) terms of the cost.
    pub cost: CostWeights,
    /// How the search discretises moves and time.
    pub search: SearchSettings,
    /// Static areas. Cells marked `#` in the map layer are one area named
    /// `map` of kind restricted.
    pub restricted: Vec<Area>,
    /// Weather as forecast at t = 0. Cells marked `~` in the map layer are
    /// one static weather named `map`.
    pub weather: Vec<Weather>,
    /// Other aircraft, as forecast at t = 0.
    pub traffic: Vec<Traffic>,
    /// Forecast updates, by time.
    pub updates: Vec<Update>,
}

/// The airplane to route: where it flies from and to, and how fast.
#[derive(Clone, Debug, PartialEq)]
pub struct Aircraft {
    /// The start gate as given, nmi (the route starts at its cell's centre).
    pub start: Vec2,
    /// The end gate as given, nmi.
    pub goal: Vec2,
    /// Speed, knots, constant along the route (greater than 0).
    pub speed_kt: f64,
    /// The heading at the start gate, degrees.
    /// 0 = north, clockwise, in `[0, 360)`; limits the first turn.
    /// `None`: the first move may take any direction, at no turn cost.
    pub initial_heading_deg: Option<f64>,
}

/// The hard limits a route must obey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest turn at any waypoint, degrees, `0..=180`.
    pub amax_deg: f64,
    /// Largest distance of any node from the reference route; `None` = no limit.
    /// Nmi; the reference route is the segment between the centres of the
    /// start and end gates' cells.
    pub dmax_nmi: Option<f64>,
    /// Smallest distance to any other aircraft at every instant, nmi.
    pub separation_nmi: f64,
}

/// The weights of the soft terms of the cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostWeights {
    /// nmi-equivalent per degree turned.
    pub turn_weight: f64,
    /// nmi-equivalent per nmi flown per nmi off the reference route.
    pub deviation_weight: f64,
}

/// How the search discretises the problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    /// The move directions: 8, 16 or 32.
    pub neighborhood: Neighborhood,
    /// Width of a time slot, seconds (only where something moves).
    pub time_step_s: f64,
    /// Time slots per (cell, heading), only where something moves.
    /// 1 to [`MAX_TIME_SLOTS`].
    pub time_slots: u32,
}

/// A forecast update, known from `at_s` on. Shapes and positions in it are
/// where things are at `at_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Update {
    /// When the update becomes known, seconds (0 or more).
    pub at_s: f64,
    /// Replaces the weather list (map `~` cells included), if given.
    pub weather: Option<Vec<Weather>>,
    /// Replaces the traffic list, if given.
    pub traffic: Option<Vec<Traffic>>,
}

impl Scenario {
    /// Whether the given point lies in a static area; the first one found.
    pub fn area_at(&self, p: Vec2) -> Option<&Area> {
        self.restricted
            .iter()
            .find(|a| a.shape.point_distance(p) <= TOUCH_EPS)
    }

    /// Checks the values the rules rely on (gates inside the grid, the
    /// speed, the heading, the limits, the weights and the time settings)
    /// as a file's validation does, for a scenario changed in code since it
    /// was built; [`crate::rules::Rules::on`] calls it.
    pub(crate) fn check_query(&self) -> Result<(), SetupError> {
        validate::query_values(
            &path::At::default(),
            &self.grid,
            &self.aircraft,
            &self.limits,
            &self.cost,
            &self.search,
        )
        .map_err(setup_error)
    }

    /// Checks every value as a file's validation does (the scenario written
    /// as a file and read back), but for the gates' clearance of areas and
    /// weather, for a scenario changed in code since it was built (or the
    /// world in force in flight); [`crate::rules::CompiledAirspace::compile`]
    /// calls it.
    pub(crate) fn check_all(&self) -> Result<(), SetupError> {
        Scenario::values_from_file(FileScenario::from(self))
            .map(|_| ())
            .map_err(setup_error)
    }

    /// Default width of a time slot: the time to fly half a cell.
    /// Seconds, for `cell_nmi` in nmi and `speed_kt` in knots.
    pub fn default_time_step_s(cell_nmi: f64, speed_kt: f64) -> f64 {
        0.5 * cell_nmi / speed_kt * 3600.0
    }

    /// Reads and validates a scenario file.
    /// Fails with [`Error::Read`] when it cannot be read, else with
    /// [`Error::Scenario`] saying where and what was expected.
    pub fn load(path: &Path) -> Result<Scenario, Error> {
        let bytes = crate::read::read_file(path)?;
        Scenario::from_bytes(&path.display().to_string(), &bytes)
    }

    /// Validates scenario text; `file` names it in errors.
    /// Fails with [`Error::Scenario`] (text that is not UTF-8 included).
    pub fn from_bytes(file: &str, bytes: &[u8]) -> Result<Scenario, Error> {
        match std::str::from_utf8(bytes) {
            Ok(text) => Scenario::from_toml(file, text),
            Err(e) => {
                let good = &bytes[..e.valid_up_to()];
                // The prefix is valid UTF-8 by construction.
                let (line, column) = line_col(&String::from_utf8_lossy(good), good.len());
                Err(LoadError {
                    file: file.to_string(),
                    line,
                    column,
                    field: None,
                    message: format!(
                        "expected UTF-8 text, found the byte 0x{:02X}, which is not",
                        bytes[e.valid_up_to()]
                    ),
                }
                .into())
            }
        }
    }

    /// Validates scenario text; `file` names it in errors.
    /// Fails with [`Error::Scenario`] saying where and what was expected.
    pub fn from_toml(file: &str, text: &str) -> Result<Scenario, Error> {
        let raw: FileScenario = toml::from_str(text).map_err(|e| serde_error(file, text, &e))?;
        Ok(Scenario::from_file(raw).map_err(|inv| invalid_error(file, text, inv))?)
    }

    /// The scenario as TOML that [`Scenario::from_toml`] reads back to an
    /// equal scenario.
    pub fn to_toml(&self) -> String {
        let f = FileScenario::from(self);
        let text = toml::to_string(&f).expect("a scenario always serialises");
        // Write shapes, points and update lists inline, as people write them.
        let mut doc: toml_edit::DocumentMut = text.parse().expect("toml writes valid TOML");
        for key in ["restricted", "weather", "traffic"] {
            if let Some(tables) = doc.get_mut(key).and_then(|i| i.as_array_of_tables_mut()) {
                tables.iter_mut().for_each(inline_subtables);
            }
        }
        if let Some(updates) = doc
            .get_mut("update")
            .and_then(|i| i.as_array_of_tables_mut())
        {
            for u in updates.iter_mut() {
                for key in ["weather", "traffic"] {
                    if let Some(item) = u.get_mut(key) {
                        let list = std::mem::take(item);
                        *item = match list.into_array_of_tables() {
                            Ok(a) => toml_edit::value(inline_array(a)),
                            Err(other) => other,
                        };
                    }
                }
            }
        }
        doc.to_string()
    }
}
