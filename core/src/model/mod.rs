//! The model of the airspace: points and shapes ([`geometry`]), polygons
//! of many vertices ([`polygon`]: the simple-polygon test, an index of
//! edges), the grid ([`grid`]), its areas and weather ([`airspace`]), other
//! aircraft ([`traffic`]), and the move directions with their cell
//! footprints ([`moves`]).

pub mod airspace;
pub mod geometry;
pub mod grid;
pub mod moves;
pub mod polygon;
pub mod traffic;
