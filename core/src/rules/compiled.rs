//! The compiled airspace: what the rules of every query on one scenario
//! share, compiled once. A query (gates, start time, limits, weights, what
//! moves) is laid on it by [`Rules::on`](super::Rules::on), so a hotkey
//! that changes a limit replans on the same compiled airspace by
//! construction.

use super::move_table::MoveTable;
use super::obstacles::StaticObstacles;
use crate::error::SetupError;
use crate::model::airspace::{Grid, Weather};
use crate::model::geometry::Shape;
use crate::model::moves::{Moves, Neighborhood};
use crate::scenario::Scenario;
use std::sync::Arc;

/// The grid, the move directions laid on it, and the static obstacles
/// (areas and weather that does not move) compiled for them, with what
/// they were compiled from, so that a scenario can be checked against
/// them ([`CompiledAirspace::fits`]).
#[derive(Debug)]
pub struct CompiledAirspace {
    grid: Grid,
    moves: Moves,
    table: MoveTable,
    obstacles: StaticObstacles,
    /// The shapes of the static areas, in the scenario's order.
    areas: Vec<Shape>,
    /// The weather that does not move, in the scenario's order.
    static_weather: Vec<Weather>,
}

impl CompiledAirspace {
    /// Compiles the airspace of a scenario: its grid, its neighbourhood, its
    /// static areas and the weather of its forecast that does not move.
    /// Fails, naming the field, when the scenario is not one its file would
    /// give (a scenario changed in code since it was built): the whole of it
    /// is checked as a file is, which costs what compiling costs.
    pub fn compile(s: &Scenario) -> Result<CompiledAirspace, SetupError> {
        s.check_all()?;
        let grid = s.grid;
        Ok(CompiledAirspace::of(
            grid,
            s.search.neighborhood,
            s.restricted.iter().map(|a| a.shape.clone()).collect(),
            s.weather
                .iter()
                .filter(|w| !w.is_moving())
                .cloned()
                .collect(),
        ))
    }

    fn of(
        grid: Grid,
        neighborhood: Neighborhood,
        areas: Vec<Shape>,
        static_weather: Vec<Weather>,
    ) -> CompiledAirspace {
        let moves = Moves::new(neighborhood);
        let obstacles =
            StaticObstacles::compile(&grid, &moves, areas.iter(), static_weather.iter());
        let table = MoveTable::new(&grid, &moves);
        CompiledAirspace {
            grid,
            moves,
            table,
            obstacles,
            areas,
            static_weather,
        }
    }

    /// Whether this is the compiled airspace of `s`: the same grid,
    /// neighbourhood, static areas and static weather, compared by value.
    pub fn fits(&self, s: &Scenario) -> bool {
        self.grid == s.grid
            && self.moves.neighborhood == s.search.neighborhood
            && self.areas.len() == s.restricted.len()
            && self
                .areas
                .iter()
                .zip(&s.restricted)
                .all(|(a, b)| *a == b.shape)
            && self
                .static_weather
                .iter()
                .eq(s.weather.iter().filter(|w| !w.is_moving()))
    }

    /// Whether both were compiled from the same grid, neighbourhood, areas
    /// and static weather (so their moves and obstacles are the same).
    pub fn same_as(&self, other: &CompiledAirspace) -> bool {
        std::ptr::eq(self, other)
            || (self.grid == other.grid
                && self.moves.neighborhood == other.moves.neighborhood
                && self.areas == other.areas
                && self.static_weather == other.static_weather)
    }

    /// `known` if it [`fits`](Self::fits) `s`, else `s` compiled: how the
    /// UI and the simulator replan after a change without compiling what
    /// did not change.
    pub fn reuse_or_compile(
        known: &Arc<CompiledAirspace>,
        s: &Scenario,
    ) -> Result<Arc<CompiledAirspace>, SetupError> {
        if known.fits(s) {
            Ok(known.clone())
        } else {
            CompiledAirspace::compile(s).map(Arc::new)
        }
    }

    /// The grid: cells `[col, row]`, row 0 southernmost, `CellId = row *
    /// cols + col`.
    #[inline]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The move directions of the neighbourhood, clockwise from north: a
    /// direction `dir` is an index into `moves().moves`.
    #[inline]
    pub fn moves(&self) -> &Moves {
        &self.moves
    }

    /// The moves laid on the grid: cell id steps, and lengths rounded up to
    /// a multiple of the table's quantum.
    #[inline]
    pub fn table(&self) -> &MoveTable {
        &self.table
    }

    /// The static areas and static weather, compiled per cell and move.
    #[inline]
    pub fn obstacles(&self) -> &StaticObstacles {
        &self.obstacles
    }
}
