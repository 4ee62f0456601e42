//! Levenberg–Marquardt fits: the modal fit of a measured receptance (Section 4.2,
//! Fig. 8, 9) and the tuning of the 2D model to field data (Section 4.1, Table 1).

pub mod receptance;

pub use receptance::{fit_receptance, FittedMode, ReceptanceFit};
pub mod tune;
pub mod workflow;

pub use tune::{tune, FieldData, GrowthPoint, Tuning};
