//! Network screening (`corrugation::screen`): the whole network in this process
//! (rayon), or its batches one by one for a distributed run (`screen_plan` on the
//! client reads and validates the network once and returns each batch's rows;
//! `screen_batch` on a worker screens the rows its task carries; `screen_assemble`
//! on the client merges). Every function returns the JSON text of its result; the
//! Python layer (`corrugation._screen`) turns it into rows.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use crate::progress::{observed, screen_progress};
use corrugation::io::DataRoot;
use corrugation::screen::distributed::{batch_rows, batches};
use corrugation::screen::folder::{catalog_for, owned_outputs, strategies_for, write_outputs};
use corrugation::screen::lock::FolderLock;
use corrugation::screen::network::{Network, NetworkSite};
use corrugation::screen::{
    merge_reports, physical::NodeCache, report, screen_network_until, screen_sites_until, store,
    strategy, ScreenInputs, ScreenReport, ScreenSettings, SiteFailure, SiteResult,
};
use pyo3::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// The settings of `screen` as the command line takes and checks them (µm, km/h).
fn settings(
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
fn strategies(path: Option<&Path>) -> PyResult<Vec<strategy::Strategy>> {
    strategies_for(path).py()
}

/// The data root of a call: `data_root` confines every file a network names.
fn root(data_root: Option<&Path>) -> PyResult<DataRoot> {
    match data_root {
        Some(d) => DataRoot::confined(d).py(),
        None => Ok(DataRoot::unconfined()),
    }
}

/// A rayon pool of `threads` threads (None: the global pool, every core).
fn pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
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
fn run_in<T: Send>(pool: &Option<rayon::ThreadPool>, work: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(work),
        None => work(),
    }
}

fn report_json(r: &ScreenReport) -> serde_json::Value {
    json!({
        "results": r.results,
        "failures": r.failures,
        "computed": r.computed,
        "reused": r.reused,
        "nodes_computed": r.nodes_computed,
        "notes": r.notes,
    })
}

fn report_of(text: &str) -> PyResult<ScreenReport> {
    #[derive(serde::Deserialize)]
    struct Part {
        results: Vec<SiteResult>,
        failures: Vec<SiteFailure>,
        computed: usize,
        reused: usize,
        nodes_computed: usize,
        #[serde(default)]
        notes: Vec<String>,
    }
    let p: Part = serde_json::from_str(text)
        .map_err(|e| value_error(format!("invalid batch result: {e}")))?;
    Ok(ScreenReport {
        results: p.results,
        failures: p.failures,
        computed: p.computed,
        reused: p.reused,
        nodes_computed: p.nodes_computed,
        notes: p.notes,
    })
}

/// What `screen` writes and returns: results.csv, errors.csv and results.json as
/// text, and the notes; with `out_dir`, the files and the summary figures as the
/// CLI writes them (its previous result files removed first).
fn outputs(rep: &ScreenReport, network: &Network, out_dir: Option<&Path>) -> PyResult<String> {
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

/// The batches of a distributed run, each the JSON text of its rows (the task
/// carries them: a worker never reads the network). The network is read and
/// validated once; the sites of one physical configuration stay together, the
/// analytic ones go in chunks of `analytic_chunk` (0: about `target_tasks` chunks,
/// at least 64 sites each).
#[pyfunction]
#[pyo3(signature = (network_csv, types = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, analytic_chunk = 0,
    target_tasks = 8, data_root = None))]
pub fn screen_plan(
    py: Python<'_>,
    network_csv: PathBuf,
    types: Option<PathBuf>,
    node_step_kmh: f64,
    analytic_chunk: usize,
    target_tasks: usize,
    data_root: Option<PathBuf>,
) -> PyResult<Vec<String>> {
    let settings = settings(None, None, 100.0, None, node_step_kmh)?;
    let root = root(data_root.as_deref())?;
    let catalog = catalog_for(&network_csv, types.as_deref()).py()?;
    let baseline = [strategy::Strategy::baseline()];
    let inputs = ScreenInputs {
        strategies: &baseline,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    py.detach(|| {
        let network = Network::from_file_in(&network_csv, &root)?;
        let chunk = match analytic_chunk {
            0 => network.sites.len().div_ceil(target_tasks.max(1)).max(64),
            n => n,
        };
        batches(&network, &inputs, chunk)
            .iter()
            .map(|b| {
                serde_json::to_string(&batch_rows(&network, b))
                    .map_err(|e| corrugation::Error::Numerical(e.to_string()))
            })
            .collect::<corrugation::Result<Vec<String>>>()
    })
    .py()
}

/// Screens the rows of one task of a distributed run (`rows_json`, from
/// `screen_plan`) in a rayon pool of `threads` threads, without the GIL; returns
/// the batch's report as JSON for `screen_assemble`. Physical nodes are computed in
/// memory, or kept in `cache_dir` (a folder every worker can reach); with
/// `store_dir` (the run's `out_dir/sites`, shared) finished sites are kept and a
/// rerun of the run resumes.
#[pyfunction]
#[pyo3(signature = (rows_json, strategies_toml, types = None,
    initial_amplitude_um = None, limit_amplitude_um = 100.0, grind_cost_per_m = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, threads = Some(1),
    cache_dir = None, store_dir = None, network_csv = None, data_root = None,
    initial_roughness = None))]
#[allow(clippy::too_many_arguments)]
pub fn screen_batch(
    py: Python<'_>,
    rows_json: String,
    strategies_toml: Option<PathBuf>,
    types: Option<PathBuf>,
    initial_amplitude_um: Option<f64>,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
    threads: Option<usize>,
    cache_dir: Option<PathBuf>,
    store_dir: Option<PathBuf>,
    network_csv: Option<PathBuf>,
    data_root: Option<PathBuf>,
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
    let sites: Vec<NetworkSite> = serde_json::from_str(&rows_json)
        .map_err(|e| value_error(format!("invalid `rows_json` (from screen_plan): {e}")))?;
    let strategies = strategies(strategies_toml.as_deref())?;
    // `types/` beside the network is found from its path, as on the client.
    let beside = network_csv.unwrap_or_default();
    let catalog = catalog_for(&beside, types.as_deref()).py()?;
    let cache = match cache_dir {
        Some(d) => NodeCache::in_folder(d),
        None => NodeCache::in_memory(),
    };
    let folder_store = match &store_dir {
        Some(d) => Some(store::FolderStore::new(d).py()?),
        None => None,
    };
    let inputs = ScreenInputs {
        strategies: &strategies,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    let pool = pool(threads)?;
    let mut rep = interruptible(py, |stop| {
        run_in(&pool, || {
            let st: &dyn store::ResultStore = match &folder_store {
                Some(s) => s,
                None => &store::NoStore,
            };
            screen_sites_until(&sites, &inputs, st, &cache, &|_| {}, stop)
        })
    })?;
    rep.notes.extend(catalog.notes.iter().cloned());
    json_text(&report_json(&rep))
}

/// Merges the batch reports (`screen_batch`'s JSON) into the whole network's
/// (`screen::merge_reports`) and returns what `screen_network_local` returns.
#[pyfunction]
#[pyo3(signature = (network_csv, parts, out_dir = None, data_root = None))]
pub fn screen_assemble(
    py: Python<'_>,
    network_csv: PathBuf,
    parts: Vec<String>,
    out_dir: Option<PathBuf>,
    data_root: Option<PathBuf>,
) -> PyResult<String> {
    let root = root(data_root.as_deref())?;
    let network = py
        .detach(|| Network::from_file_in(&network_csv, &root))
        .py()?;
    let parts = parts
        .iter()
        .map(|p| report_of(p))
        .collect::<PyResult<Vec<_>>>()?;
    let rep = merge_reports(&network, parts);
    outputs(&rep, &network, out_dir.as_deref())
}
