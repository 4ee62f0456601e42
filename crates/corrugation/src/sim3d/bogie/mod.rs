//! The vehicle: bogie frame, wheelsets and suspension, and its steady curving state.

pub mod curving;
pub mod lateral_coupling;
pub mod rail_contact;
pub mod vehicle;
