//! Network screening (`corrugation::screen`) of a whole network in this process
//! (rayon), and what its distributed form (`crate::distributed`) shares with it.
//! The result is JSON text; the Python layer (`corrugation._screen`) turns it into
//! rows.

use crate::convert::{json_text, value_error, OrPy};
use crate::progress::{observed, screen_progress};
use corrugation::io::DataRoot;
use corrugation::screen::folder::{catalog_for, owned_outputs, strategies_for, write_outputs};
use corrugation::screen::lock::FolderLock;
use corrugation::screen::network::Network;
use corrugation::screen::{
    physical::NodeCache, report, screen_network_until, store, strategy, ScreenInputs, ScreenReport,
    ScreenSettings,
};
use pyo3::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// The settings of `screen` as the command line takes and checks them (µm, km/h).
pub(crate) fn settings(
    initial_amplitude_um: Option<f64>,
    initial_roughness: Option<&str>,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
) -> PyResult<ScreenSettings> {
    // The `--initial-roughness` of the call: after a row's, site file's or track
    // type's own (the library's order).
    let roughness = crate::convert::roughness(initial_roughness, initial_amplitude_um)?;
    report::settings(
        initial_amplitude_um,
        roughness,
        limit_amplitude_um,
        grind_cost_per_m,
        node_step_kmh,
    )
    .py()
}

/// The strategies (baseline first), as `screen --strategies` reads them.
pub(crate) fn strategies(path: Option<&Path>) -> PyResult<Vec<strategy::Strategy>> {
    strategies_for(path).py()
}

/// The data root of a call: `data_root` confines every file a network names.
pub(crate) fn root(data_root: Option<&Path>) -> PyResult<DataRoot> {
    match data_root {
        Some(d) => DataRoot::confined(d).py(),
        None => Ok(DataRoot::unconfined()),
    }
}

/// A rayon pool of `threads` threads (None: the global pool, every core).
pub(crate) fn pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    let Some(n) = threads else {
        return Ok(None);
    };
    if !(1..=1024).contains(&n) {
        return Err(value_error(format!(
            "invalid `threads`: must be in [1, 1024], got {n}"
        )));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map(Some)
        .map_err(|e| value_error(e.to_string()))
}

/// Runs `work` in `pool` (None: the global pool).
pub(crate) fn run_in<T: Send>(
    pool: &Option<rayon::ThreadPool>,
    work: impl FnOnce() -> T + Send,
) -> T {
    match pool {
        Some(p) => p.install(work),
        None => work(),
    }
}

/// What `screen` writes and returns: results.csv, errors.csv and results.json as
/// text, and the notes; with `out_dir`, the files and the summary figures as the
/// CLI writes them (its previous result files removed first).
pub(crate) fn outputs(
    rep: &ScreenReport,
    network: &Network,
    out_dir: Option<&Path>,
) -> PyResult<String> {
    if let Some(dir) = out_dir {
        owned_outputs(dir).clear(true).py()?;
        write_outputs(dir, rep, network).py()?;
    }
    json_text(&json!({
        "results_csv": report::results_csv(rep).py()?,
        "errors_csv": report::errors_csv(&rep.failures),
        "summary": report::json(rep),
        "notes": rep.notes,
    }))
}

/// Locks `folder` (`screen::lock`); held by another run: `BlockingIOError` (an
/// `OSError`: the folder is busy, nothing is wrong with the arguments).
fn acquire(py: Python<'_>, folder: &Path, wait: bool) -> PyResult<FolderLock> {
    py.detach(|| FolderLock::acquire(folder, wait))
        .map_err(|e| match e {
            corrugation::Error::Request(m) => pyo3::exceptions::PyBlockingIOError::new_err(
                m.replace("pass --wait-for-lock", "pass wait_for_lock=True"),
            ),
            other => crate::convert::py_err(other),
        })
}

/// A held lock on a screening folder (`screen::lock`): a Dask client holds it on
/// `out_dir` and `cache_dir` from planning to the merged results.
#[pyclass(module = "corrugation._core")]
pub struct FolderLockHandle {
    lock: Option<FolderLock>,
}

#[pymethods]
impl FolderLockHandle {
    /// Releases the lock (also when the object is collected or the process ends).
    fn release(&mut self) {
        self.lock = None;
    }
}

/// Locks `folder` for this process: refused at once (`BlockingIOError` naming the
/// holder) when another run holds it, or with `wait` until it ends.
#[pyfunction]
#[pyo3(signature = (folder, wait = false))]
pub fn lock_folder(py: Python<'_>, folder: PathBuf, wait: bool) -> PyResult<FolderLockHandle> {
    let lock = acquire(py, &folder, wait)?;
    Ok(FolderLockHandle { lock: Some(lock) })
}

/// Screens a whole network in this process (rayon, without the GIL), as `screen`
/// does; with `out_dir` (locked for the run), finished sites and physical nodes
/// are kept there and a rerun resumes, and the CLI's output files are written.
/// `progress(event)`: `{"stage": 1, "stages": 1, "name": "screen"}`, then
/// `{"stage", "done", "total"}` in sites and physical speed nodes.
#[pyfunction]
#[pyo3(signature = (network_csv, strategies_toml = None, types = None,
    initial_amplitude_um = None, limit_amplitude_um = 100.0, grind_cost_per_m = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, out_dir = None,
    threads = None, data_root = None, wait_for_lock = false, progress = None,
    initial_roughness = None))]
#[allow(clippy::too_many_arguments)]
pub fn screen_network_local(
    py: Python<'_>,
    network_csv: PathBuf,
    strategies_toml: Option<PathBuf>,
    types: Option<PathBuf>,
    initial_amplitude_um: Option<f64>,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
    out_dir: Option<PathBuf>,
    threads: Option<usize>,
    data_root: Option<PathBuf>,
    wait_for_lock: bool,
    progress: Option<Py<PyAny>>,
    initial_roughness: Option<String>,
) -> PyResult<String> {
    let settings = settings(
        initial_amplitude_um,
        initial_roughness.as_deref(),
        limit_amplitude_um,
        grind_cost_per_m,
        node_step_kmh,
    )?;
    let root = root(data_root.as_deref())?;
    let catalog = catalog_for(&network_csv, types.as_deref()).py()?;
    let strategies = strategies(strategies_toml.as_deref())?;
    let pool = pool(threads)?;
    let network = py
        .detach(|| Network::from_file_in(&network_csv, &root))
        .py()?;
    let lock = match &out_dir {
        Some(d) => Some(acquire(py, d, wait_for_lock)?),
        None => None,
    };
    let (folder_store, cache) = match &out_dir {
        Some(d) => (
            Some(store::FolderStore::new(&d.join("sites")).py()?),
            NodeCache::in_folder(d.join("cache").join("physical")),
        ),
        None => (None, NodeCache::in_memory()),
    };
    let inputs = ScreenInputs {
        strategies: &strategies,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    // Ctrl-C stops the run; the sites finished so far stay in `out_dir`.
    let mut rep = observed(py, progress, |observer| {
        run_in(&pool, || {
            let st: &dyn store::ResultStore = match &folder_store {
                Some(s) => s,
                None => &store::NoStore,
            };
            let on_progress = screen_progress(observer);
            screen_network_until(
                &network,
                &inputs,
                st,
                &cache,
                &on_progress,
                observer.stop_flag(),
            )
        })
    })?;
    rep.notes.extend(catalog.notes.iter().cloned());
    let text = outputs(&rep, &network, out_dir.as_deref());
    drop(lock);
    text
}
