//! `corrugation._core`: the native part of the Python package `corrugation`.
//!
//! Thin bindings of the library's typed APIs. Results are returned as dicts of floats
//! and numpy arrays (the pure-Python layer, `python/corrugation`, wraps them into
//! frozen dataclasses with `to_dict()`); their keys are the CLI's JSON keys. Units
//! are in every name (`_m`, `_kmh`, `_um`, `_hz`). Long computations run without the
//! GIL on a worker thread while the calling thread checks for signals, so Ctrl-C
//! raises `KeyboardInterrupt` and stops the computation at its next pass.

// `!(x > 0.0)` is the idiom that also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod convert;
mod design;
mod distributed;
mod models;
mod progress;
mod screen;
mod sims;
mod study;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<models::Site>()?;
    m.add_function(wrap_pyfunction!(models::speed_summary, m)?)?;
    m.add_function(wrap_pyfunction!(models::speed_pdf, m)?)?;
    m.add_function(wrap_pyfunction!(models::growth_rate, m)?)?;
    m.add_function(wrap_pyfunction!(models::growth_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(models::control, m)?)?;
    m.add_function(wrap_pyfunction!(models::compliance, m)?)?;
    m.add_function(wrap_pyfunction!(models::traction, m)?)?;
    m.add_function(wrap_pyfunction!(models::creep, m)?)?;
    m.add_function(wrap_pyfunction!(models::speed_stats, m)?)?;
    m.add_function(wrap_pyfunction!(models::read_speed_log_py, m)?)?;
    m.add_function(wrap_pyfunction!(models::fit_receptance, m)?)?;
    m.add_function(wrap_pyfunction!(sims::analyse_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(sims::tune, m)?)?;
    m.add_function(wrap_pyfunction!(sims::simulate_2d, m)?)?;
    m.add_function(wrap_pyfunction!(sims::simulate_3d, m)?)?;
    m.add_function(wrap_pyfunction!(sims::simulate_3d_small_amplitude, m)?)?;
    m.add_function(wrap_pyfunction!(study::case_study, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(design::plan, m)?)?;
    m.add_function(wrap_pyfunction!(screen::screen_network_local, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::screen_plan, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::screen_batch, m)?)?;
    m.add_class::<distributed::ScreenPlan>()?;
    m.add_function(wrap_pyfunction!(screen::lock_folder, m)?)?;
    m.add_class::<screen::FolderLockHandle>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
