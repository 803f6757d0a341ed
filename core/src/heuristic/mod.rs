//! H, the admissible estimate of the cost to go: in closed form
//! ([`closed_form`]), or exact around the static obstacles
//! ([`around_obstacles`]).

pub mod around_obstacles;
pub mod closed_form;
