//! Network screening (`corrugation::screen`): the whole network in this process
//! (rayon), or its batches one by one for a distributed run (`screen_plan` on the
//! client, `screen_batch` on the workers, `screen_assemble` on the client again).
//! Every function returns the JSON text of its result; the Python layer
//! (`corrugation._screen`) turns it into rows.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use corrugation::control::GrindAmplitudes;
use corrugation::screen::{
    batches, catalog::Catalog, merge_reports, network::Network, physical::NodeCache, report,
    screen_network_until, screen_sites_until, sites_by_id, store, strategy, ScreenInputs,
    ScreenReport, ScreenSettings, SiteFailure, SiteResult,
};
use pyo3::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// The settings of `screen` as the command line takes them (µm, km/h).
fn settings(
    initial_amplitude_um: f64,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
) -> PyResult<ScreenSettings> {
    let um = |key: &str, v: f64| {
        corrugation::error::require_positive(key, v)
            .map(|v| v * 1e-6)
            .py()
    };
    let amplitudes = GrindAmplitudes {
        initial: um("initial_amplitude_um", initial_amplitude_um)?,
        limit: um("limit_amplitude_um", limit_amplitude_um)?,
    };
    if !(amplitudes.limit > amplitudes.initial) {
        return Err(value_error(format!(
            "invalid `limit_amplitude_um`: ({limit_amplitude_um}) must exceed `initial_amplitude_um` ({initial_amplitude_um})"
        )));
    }
    if let Some(c) = grind_cost_per_m {
        corrugation::error::require_in_range("grind_cost_per_m", c, 0.0, f64::MAX).py()?;
    }
    Ok(ScreenSettings {
        amplitudes,
        grind_cost_per_m,
        node_step_kmh,
        ..ScreenSettings::default()
    })
}

/// The strategies (baseline first) and the file's text (part of the fingerprints),
/// as `screen --strategies` reads them.
fn strategies(path: Option<&Path>) -> PyResult<(Vec<strategy::Strategy>, String)> {
    match path {
        Some(p) => {
            let list = strategy::read_strategies(p).py()?;
            Ok((list, std::fs::read_to_string(p).unwrap_or_default()))
        }
        None => Ok((vec![strategy::Strategy::baseline()], String::new())),
    }
}

/// The track and vehicle types: `types`, else `types/` beside the network if it
/// exists, else the shipped ones (as `screen --types`).
fn catalog(network_csv: &Path, types: Option<&Path>) -> PyResult<Catalog> {
    let dir = types.map(Path::to_path_buf).or_else(|| {
        let d = network_csv.parent()?.join("types");
        d.is_dir().then_some(d)
    });
    match dir {
        Some(d) => Catalog::with_folder(&d).py(),
        None => Ok(Catalog::shipped()),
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
    }
    let p: Part = serde_json::from_str(text)
        .map_err(|e| value_error(format!("invalid batch result: {e}")))?;
    Ok(ScreenReport {
        results: p.results,
        failures: p.failures,
        computed: p.computed,
        reused: p.reused,
        nodes_computed: p.nodes_computed,
    })
}

/// What `screen` writes and returns: results.csv, errors.csv and results.json as
/// text; with `out_dir`, the files and the summary figures as the CLI writes them.
fn outputs(rep: &ScreenReport, out_dir: Option<&Path>) -> PyResult<String> {
    let results_csv = report::results_csv(rep);
    let errors_csv = report::errors_csv(&rep.failures);
    let summary = report::json(rep);
    if let Some(dir) = out_dir {
        let write = |name: &str, text: &str| {
            corrugation::io::atomic_write(&dir.join(name), text.as_bytes()).py()
        };
        corrugation::io::create_dir(dir).py()?;
        write("results.csv", &results_csv)?;
        write("errors.csv", &errors_csv)?;
        write(
            "results.json",
            &serde_json::to_string_pretty(&summary).map_err(|e| value_error(e.to_string()))?,
        )?;
        if !rep.results.is_empty() {
            report::growth_distribution_chart(rep)
                .write(&dir.join("fig_growth_rate_distribution"))
                .py()?;
            report::top_sites_chart(rep)
                .write(&dir.join("fig_top_sites"))
                .py()?;
            report::benefit_chart(rep)
                .write(&dir.join("fig_speed_control_benefit"))
                .py()?;
        }
    }
    json_text(&json!({
        "results_csv": results_csv,
        "errors_csv": errors_csv,
        "summary": summary,
    }))
}

/// Screens a whole network in this process (rayon, without the GIL), as `screen`
/// does; with `out_dir`, finished sites and physical nodes are kept there and a
/// rerun resumes, and the CLI's output files are written.
#[pyfunction]
#[pyo3(signature = (network_csv, strategies_toml = None, types = None,
    initial_amplitude_um = 5.0, limit_amplitude_um = 100.0, grind_cost_per_m = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, out_dir = None,
    threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn screen_network_local(
    py: Python<'_>,
    network_csv: PathBuf,
    strategies_toml: Option<PathBuf>,
    types: Option<PathBuf>,
    initial_amplitude_um: f64,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
    out_dir: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<String> {
    let settings = settings(
        initial_amplitude_um,
        limit_amplitude_um,
        grind_cost_per_m,
        node_step_kmh,
    )?;
    let network = Network::from_file(&network_csv).py()?;
    let (strategies, strategies_text) = strategies(strategies_toml.as_deref())?;
    let catalog = catalog(&network_csv, types.as_deref())?;
    let (folder_store, cache) = match &out_dir {
        Some(d) => {
            corrugation::io::create_dir(d).py()?;
            (
                Some(store::FolderStore::new(&d.join("sites")).py()?),
                NodeCache::in_folder(d.join("cache").join("physical")),
            )
        }
        None => (None, NodeCache::in_memory()),
    };
    let inputs = ScreenInputs {
        strategies: &strategies,
        strategies_text: &strategies_text,
        catalog: &catalog,
        settings: &settings,
    };
    let pool = pool(threads)?;
    // Ctrl-C stops the run; the sites finished so far stay in `out_dir`.
    let rep = interruptible(py, |stop| {
        run_in(&pool, || {
            let st: &dyn store::ResultStore = match &folder_store {
                Some(s) => s,
                None => &store::NoStore,
            };
            screen_network_until(&network, &inputs, st, &cache, &|_| {}, stop)
        })
    })?;
    outputs(&rep, out_dir.as_deref())
}

/// The batches of a distributed run: lists of site ids (`screen::batches`: the sites
/// of one physical configuration together, analytic sites in chunks of
/// `analytic_chunk`).
#[pyfunction]
#[pyo3(signature = (network_csv, types = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, analytic_chunk = 256))]
pub fn screen_plan(
    py: Python<'_>,
    network_csv: PathBuf,
    types: Option<PathBuf>,
    node_step_kmh: f64,
    analytic_chunk: usize,
) -> PyResult<Vec<Vec<String>>> {
    let network = Network::from_file(&network_csv).py()?;
    let catalog = catalog(&network_csv, types.as_deref())?;
    let settings = ScreenSettings {
        node_step_kmh,
        ..ScreenSettings::default()
    };
    let b = py.detach(|| batches(&network, &catalog, &settings, analytic_chunk));
    Ok(b.into_iter()
        .map(|ids| {
            ids.into_iter()
                .map(|i| network.sites[i].site_id.clone())
                .collect()
        })
        .collect())
}

/// Screens the sites `site_ids` of a network (one task of a distributed run) in a
/// rayon pool of `threads` threads, without the GIL; returns the batch's report as
/// JSON for `screen_assemble`. Physical nodes are computed in memory, or kept in
/// `cache_dir` (a folder every worker can reach) and reused.
#[pyfunction]
#[pyo3(signature = (network_csv, strategies_toml, site_ids, types = None,
    initial_amplitude_um = 5.0, limit_amplitude_um = 100.0, grind_cost_per_m = None,
    node_step_kmh = corrugation::screen::physical::NODE_STEP_KMH, threads = Some(1),
    cache_dir = None))]
#[allow(clippy::too_many_arguments)]
pub fn screen_batch(
    py: Python<'_>,
    network_csv: PathBuf,
    strategies_toml: Option<PathBuf>,
    site_ids: Vec<String>,
    types: Option<PathBuf>,
    initial_amplitude_um: f64,
    limit_amplitude_um: f64,
    grind_cost_per_m: Option<f64>,
    node_step_kmh: f64,
    threads: Option<usize>,
    cache_dir: Option<PathBuf>,
) -> PyResult<String> {
    let settings = settings(
        initial_amplitude_um,
        limit_amplitude_um,
        grind_cost_per_m,
        node_step_kmh,
    )?;
    let network = Network::from_file(&network_csv).py()?;
    let sites = sites_by_id(&network, &site_ids).py()?;
    let (strategies, strategies_text) = strategies(strategies_toml.as_deref())?;
    let catalog = catalog(&network_csv, types.as_deref())?;
    let cache = match cache_dir {
        Some(d) => NodeCache::in_folder(d),
        None => NodeCache::in_memory(),
    };
    let inputs = ScreenInputs {
        strategies: &strategies,
        strategies_text: &strategies_text,
        catalog: &catalog,
        settings: &settings,
    };
    let pool = pool(threads)?;
    let rep = interruptible(py, |stop| {
        run_in(&pool, || {
            screen_sites_until(&sites, &inputs, &store::NoStore, &cache, &|_| {}, stop)
        })
    })?;
    json_text(&report_json(&rep))
}

/// Merges the batch reports (`screen_batch`'s JSON) into the whole network's
/// (`screen::merge_reports`) and returns what `screen_network_local` returns.
#[pyfunction]
#[pyo3(signature = (network_csv, parts, out_dir = None))]
pub fn screen_assemble(
    network_csv: PathBuf,
    parts: Vec<String>,
    out_dir: Option<PathBuf>,
) -> PyResult<String> {
    let network = Network::from_file(&network_csv).py()?;
    let parts = parts
        .iter()
        .map(|p| report_of(p))
        .collect::<PyResult<Vec<_>>>()?;
    let rep = merge_reports(&network, parts);
    outputs(&rep, out_dir.as_deref())
}
