pub mod case_study;
pub mod compliance;
pub mod control;
pub mod generate_examples;
pub mod growth;
pub mod traction;
