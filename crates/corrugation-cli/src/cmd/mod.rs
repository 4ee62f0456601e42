pub mod case_study;
pub mod compliance;
pub mod control;
pub mod creep;
pub mod growth;
pub mod traction;
