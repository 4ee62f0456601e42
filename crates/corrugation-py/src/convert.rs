//! Errors, JSON results and the interruptible runner shared by the bindings.

use corrugation::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// The library's error as a Python exception with the library's message: a file
/// that cannot be read or written → `OSError`; a cancelled run → `KeyboardInterrupt`;
/// everything else (bad value, bad file content, numerical failure) → `ValueError`.
pub fn py_err(e: Error) -> PyErr {
    match e {
        Error::Io { .. } => PyOSError::new_err(e.to_string()),
        Error::Cancelled => PyKeyboardInterrupt::new_err("cancelled"),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// `Result` of the library → `PyResult`.
pub trait OrPy<T> {
    fn py(self) -> PyResult<T>;
}

impl<T> OrPy<T> for corrugation::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(py_err)
    }
}

/// A value error with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The JSON text of a result (the Python layer parses it into dataclasses).
pub fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// How often the waiting thread checks for signals.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread without the GIL. The calling thread waits for it
/// and checks for signals every 50 ms: on Ctrl-C it sets the stop flag that `work`
/// polls (its progress hook), waits for it to return and raises the
/// `KeyboardInterrupt`. The result arrives by channel, so a finished computation
/// is returned at once.
pub fn interruptible<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> corrugation::Result<T> + Send,
{
    interruptible_when(py, None, work)
}

/// [`interruptible`], also stopped when `stop_when()` (called every 50 ms with the
/// GIL) is true: `work` returns at its next check and the call raises
/// `KeyboardInterrupt` ("cancelled"). An exception `stop_when` raises stops it too
/// and is raised. For a thread that receives no signals (a Dask task, whose
/// cancellation `stop_when` reports).
pub fn interruptible_when<T, F>(
    py: Python<'_>,
    stop_when: Option<&Bound<'_, PyAny>>,
    work: F,
) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> corrugation::Result<T> + Send,
{
    let stop = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        let stop_ref = &stop;
        let handle = scope.spawn(move || {
            let _ = tx.send(work(stop_ref));
        });
        let mut rx = rx;
        loop {
            let (back, got) = py.detach(move || {
                let got = rx.recv_timeout(SIGNAL_POLL);
                (rx, got)
            });
            rx = back;
            match got {
                Ok(result) => {
                    let _ = handle.join();
                    return result.map_err(py_err);
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    let _ = handle.join();
                    return Err(PyRuntimeError::new_err("the computation panicked"));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Some(e) = stop_reason(py, stop_when) {
                        stop.store(true, Ordering::SeqCst);
                        // The worker returns at its next check; its result is dropped.
                        let _ = py.detach(move || rx.recv());
                        let _ = handle.join();
                        return Err(e);
                    }
                }
            }
        }
    })
}

/// Why a waiting run must stop, if it must: a signal's exception (Ctrl-C), then
/// `stop_when()` true ("cancelled") or raising.
fn stop_reason(py: Python<'_>, stop_when: Option<&Bound<'_, PyAny>>) -> Option<PyErr> {
    if let Err(e) = py.check_signals() {
        return Some(e);
    }
    let f = stop_when?;
    match f.call0().and_then(|v| v.is_truthy()) {
        Ok(true) => Some(py_err(Error::Cancelled)),
        Ok(false) => None,
        Err(e) => Some(e),
    }
}

/// `initial_roughness` as the Python layer passes it (a spectrum's name, or a level
/// in dB as text), parsed as the CLI's `--initial-roughness`; the error names the key.
pub fn roughness(
    text: Option<&str>,
    initial_amplitude_um: Option<f64>,
) -> PyResult<Option<corrugation::field::InitialRoughness>> {
    if text.is_some() && initial_amplitude_um.is_some() {
        return Err(value_error(
            "initial_amplitude_um and initial_roughness conflict: both give the start; give one",
        ));
    }
    text.map(str::parse).transpose().py()
}
