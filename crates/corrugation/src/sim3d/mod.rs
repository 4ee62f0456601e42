//! 3D time-domain validation model (Sections 2.2, 4.2, 5 and Appendix B): a bogie with
//! two wheelsets in steady curving over a modal track, 3D contact and frictional wear,
//! evolved pass by pass with an accelerated wear factor, in several independent seeded
//! sets (Monte Carlo) whose mean growth rate carries a 95 % confidence interval.
//!
//! Its rooms follow the physics:
//! - [`bogie`]: the vehicle (bogie frame, wheelsets, suspension) and its steady
//!   curving state;
//! - [`rail`]: the modal rails and their blend along the sleeper bay;
//! - [`wheel_rail`]: contact geometry from profiles, the contact law, frictional wear;
//! - [`run`]: time integration, the pass-by-pass Monte Carlo, checkpoints, the
//!   driver and the request;
//! - [`analysis`]: estimators, paired comparisons, the calibration, linearisation,
//!   speed averaging, diagnosis, the study and its charts.
//!
//! The parameters come typed from the site file (`site::params_3d`).

pub mod analysis;
pub mod bogie;
pub mod rail;
pub mod run;
pub mod wheel_rail;

// The files keep their public paths (`sim3d::montecarlo`, …).
pub use analysis::{
    calibration, compare, diagnose, estimate, linear, report, speed_average, study,
};
pub use bogie::{curving, lateral_coupling, rail_contact, vehicle};
pub use rail::track;
pub use run::{
    checkpoint, driver, exponential, integrate, modal_sums, montecarlo, request, test_profile,
};
pub use wheel_rail::{contact_law, geometry, wear};

/// The 3D parameters, typed from the site file by the site module.
pub use crate::site::params_3d as params;

pub use params::Sim3dParams;
