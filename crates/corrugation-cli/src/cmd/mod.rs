pub mod case_study;
pub mod compliance;
pub mod control;
pub mod growth;
pub mod simulate_2d;
pub mod traction;
