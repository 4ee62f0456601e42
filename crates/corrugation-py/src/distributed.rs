//! A network screened in batches on other processes (Dask): `screen_plan` on the
//! client reads and validates the network once and keeps it in a [`ScreenPlan`],
//! which gives each batch's rows as the bytes a task carries (`screen::wire`);
//! `screen_batch` on a worker screens them and returns its report as bytes; the
//! plan merges the reports (no second reading of the network, no text to parse)
//! into what `screen_network_local` returns.

use crate::convert::{interruptible_when, value_error, OrPy};
use crate::screen::{outputs, pool, root, run_in, settings, strategies};
use corrugation::screen::distributed::{batch_rows, batches};
use corrugation::screen::folder::catalog_for;
use corrugation::screen::network::Network;
use corrugation::screen::{
    merge_reports, physical::NodeCache, screen_sites_until, store, strategy, wire, ScreenInputs,
};
use pyo3::prelude::*;
use pyo3::pybacked::PyBackedBytes;
use pyo3::types::PyBytes;
use rayon::prelude::*;
use std::path::PathBuf;

/// The client's side of a distributed screen: the network, read and validated
/// once, and its batches (indices into its sites).
#[pyclass(module = "corrugation._core", frozen)]
pub struct ScreenPlan {
    network: Network,
    batches: Vec<Vec<usize>>,
}

#[pymethods]
impl ScreenPlan {
    /// The number of batches.
    fn __len__(&self) -> usize {
        self.batches.len()
    }

    /// The rows of batch `index` (the sites' rows, their files resolved), as the
    /// bytes its task carries to `screen_batch`.
    fn rows<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyBytes>> {
        let b = self.batches.get(index).ok_or_else(|| {
            value_error(format!(
                "invalid `index`: the plan has {} batches, got {index}",
                self.batches.len()
            ))
        })?;
        let bytes = wire::encode_rows(&batch_rows(&self.network, b)).py()?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Merges the batches' reports (`screen_batch`'s bytes, any order) into the
    /// whole network's and returns what `screen_network_local` returns; with
    /// `out_dir`, writes the CLI's output files there.
    #[pyo3(signature = (parts, out_dir = None))]
    fn assemble(
        &self,
        py: Python<'_>,
        parts: Vec<PyBackedBytes>,
        out_dir: Option<PathBuf>,
    ) -> PyResult<String> {
        let rep = py
            .detach(|| {
                let reports = parts
                    .par_iter()
                    .map(|p| wire::decode_report(p))
                    .collect::<corrugation::Result<Vec<_>>>()?;
                Ok(merge_reports(&self.network, reports))
            })
            .py()?;
        outputs(&rep, &self.network, out_dir.as_deref())
    }
}

/// Plans a distributed run: the network read and validated once; the sites of one
/// physical configuration stay together, the analytic ones go in chunks of
/// `analytic_chunk` (0: about `target_tasks` chunks, at least 64 sites each).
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
) -> PyResult<ScreenPlan> {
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
        let batches = batches(&network, &inputs, chunk);
        Ok(ScreenPlan { network, batches })
    })
    .py()
}

/// Screens the rows of one task of a distributed run (`rows`, from
/// `ScreenPlan.rows`) in a rayon pool of `threads` threads, without the GIL;
/// returns the batch's report as bytes for `ScreenPlan.assemble`. Physical nodes
/// are computed in memory, or kept in `cache_dir` (a folder every worker can
/// reach); with `store_dir` (the run's `out_dir/sites`, shared) finished sites are
/// kept and a rerun of the run resumes. `stop_when()`, polled every 50 ms, true:
/// the batch stops at its next site or speed node (`KeyboardInterrupt`), as for
/// Ctrl-C in the main thread (a task's thread receives no signal).
#[pyfunction]
#[pyo3(signature = (rows, strategies_toml, types = None,
    initial_amplitude_um = None, limit_amplitude_um = 100.0, grind_cost_per_m = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, threads = Some(1),
    cache_dir = None, store_dir = None, network_csv = None, data_root = None,
    initial_roughness = None, stop_when = None))]
#[allow(clippy::too_many_arguments)]
pub fn screen_batch<'py>(
    py: Python<'py>,
    rows: PyBackedBytes,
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
    stop_when: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyBytes>> {
    let settings = settings(
        initial_amplitude_um,
        initial_roughness.as_deref(),
        limit_amplitude_um,
        grind_cost_per_m,
        node_step_kmh,
    )?;
    let root = root(data_root.as_deref())?;
    let sites = wire::decode_rows(&rows).py()?;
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
    let mut rep = interruptible_when(py, stop_when.as_ref(), |stop| {
        run_in(&pool, || {
            let st: &dyn store::ResultStore = match &folder_store {
                Some(s) => s,
                None => &store::NoStore,
            };
            screen_sites_until(&sites, &inputs, st, &cache, &|_| {}, stop)
        })
    })?;
    rep.notes.extend(catalog.notes.iter().cloned());
    Ok(PyBytes::new(py, &wire::encode_report(&rep)))
}
