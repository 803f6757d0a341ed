//! The model of the airspace: points and shapes ([`geometry`]), the grid,
//! its areas, weather and traffic ([`airspace`]), and the move directions
//! with their cell footprints ([`moves`]).

pub mod airspace;
pub mod geometry;
pub mod moves;
