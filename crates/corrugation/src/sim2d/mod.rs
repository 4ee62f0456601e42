//! The 2D time-domain corrugation model (Sections 2.1, 4.1, Appendix A): the rail
//! profile evolved pass by pass. Each pass at its own speed excites the modes from
//! the current profile (Eq. 6), and that pass's wear updates the profile
//! (Eq. 19, 20): z ← α z + Kb Σᵢ uᵢ, α = 1 + Kb.
//!
//! - [`kernel`]: exact first-order-hold discretisation of one mode;
//! - [`fast`]: the exact periodic-profile path (spectrum × H(2πV/λ), Eq. 25);
//! - [`nonlinear`]: Hertz contact with loss of contact and frictional-power wear;
//! - [`speeds`]: seeded or logged pass speeds;
//! - [`peak`]: dominant-peak spectrum and growth fit (Eq. 1);
//! - [`run`]: the pass loop, snapshots, accelerated wear, checkpoint and resume.

pub mod accel;
pub mod fast;
pub mod kernel;
pub mod nonlinear;
pub mod peak;
pub mod run;
pub mod speeds;
pub mod study;
pub mod test_profile;

pub use run::{Method, Outcome, RunConfig, Simulation, Snapshot};
pub use speeds::SpeedSource;

#[cfg(test)]
mod tests;
