pub mod case_study;
pub mod compliance;
pub mod control;
pub mod growth;
pub mod simulate_3d;
pub mod traction;
