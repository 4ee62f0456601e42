//! # corrugation
//!
//! Prediction of wear-type rail corrugation growth at a site and of how much a change
//! of the pass-speed distribution slows it, after the case study in
//! `shared/reference/paper.md`. SI units inside; see the README for the equations.

pub mod control;
pub mod error;
pub mod growth;
pub mod io;
pub mod plot;
pub mod site;
pub mod speed;
pub mod units;

pub use error::{Error, Result};
