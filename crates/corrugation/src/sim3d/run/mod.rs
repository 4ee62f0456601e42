//! Running the model: time integration, the pass-by-pass Monte Carlo, checkpoints, the driver and the request.

pub mod checkpoint;
pub mod driver;
pub mod exponential;
pub mod integrate;
pub mod modal_sums;
pub mod montecarlo;
pub mod request;
pub mod test_profile;
