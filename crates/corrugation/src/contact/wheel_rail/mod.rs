//! Wheel–rail contact from measured profiles for one wheelset position: the
//! geometry of the wheelset on the track ([`track`]), the contact-point search with
//! multi-point contact on tread and flange ([`search`]), Hertz's normal problem per
//! patch ([`normal`]), the creepages from the wheelset's motion ([`kinematics`]) and
//! the tangential problem by one of the project's creep-force laws
//! ([`crate::contact::creep_forces`], FASTSIM by default), summed to the forces on
//! the rail ([`solve`]). [`options`] is the `wheel-rail` command's face.
//!
//! The vertical load is prescribed (as in CONTACT's benchmark runs, N = 1): the
//! wheelset's vertical position z is found such that the vertical force on the rail,
//! Σ (FN cos δ + FS sin δ) over the patches, equals it (bracketing, then bisection).
//! The patches are Hertzian ellipses; CONTACT solves the non-Hertzian problem on the
//! actual interpenetration area, which matters where the curvature changes across
//! the patch (gauge corner, flange root) — see docs/validation.md.

pub mod kinematics;
pub mod normal;
pub mod options;
pub mod search;
pub mod solve;
pub mod track;

pub use options::WheelRailOptions;
pub use solve::{
    wheel_rail_contact, ContactPatch, TrackForces, WheelRailContact, WheelRailRequest,
};
pub use track::{Side, TrackLayout, WheelsetPose};

#[cfg(test)]
#[path = "left_wheel_tests.rs"]
mod left_wheel_tests;
