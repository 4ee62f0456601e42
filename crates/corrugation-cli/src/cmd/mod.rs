pub mod case_study;
pub mod compliance;
pub mod control;
pub mod field;
pub mod generate_examples;
pub mod growth;
pub mod speeds;
pub mod traction;
