//! The model of the airspace: points and shapes ([`geometry`]), the grid
//! ([`grid`]), its areas and weather ([`airspace`]), other aircraft
//! ([`traffic`]), and the move directions with their cell footprints
//! ([`moves`]).

pub mod airspace;
pub mod geometry;
pub mod grid;
pub mod moves;
pub mod traffic;
