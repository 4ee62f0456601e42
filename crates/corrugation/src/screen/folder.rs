//! A screening run in an output folder (the `screen` command): network, strategies
//! and user types read from their files, finished sites kept in `DIR/sites/`, the
//! physical model's speed nodes in `DIR/cache/physical/` (a rerun resumes), the
//! results written as `results.csv`, `errors.csv`, `results.json` and the figures.

use super::catalog::Catalog;
use super::network::Network;
use super::physical::NodeCache;
use super::store::FolderStore;
use super::{report, strategy, Progress, ScreenInputs, ScreenReport, ScreenSettings};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The files of a screening run.
pub struct FolderRequest<'a> {
    pub network: &'a Path,
    /// Strategies file; the baseline alone without one.
    pub strategies: Option<&'a Path>,
    /// Folder of user track and vehicle types; default `types/` beside the network.
    pub types: Option<&'a Path>,
    pub out: &'a Path,
    pub settings: ScreenSettings,
}

/// `what: cause`, the wording of the CLI's context.
fn context(what: String) -> impl FnOnce(Error) -> Error {
    move |e| Error::Request(format!("{what}: {e}"))
}

/// Writes a file whole; the error reads "cannot write PATH: …".
fn write(path: &Path, text: &str) -> Result<()> {
    crate::io::atomic_write(path, text.as_bytes())
        .map_err(context(format!("cannot write {}", path.display())))
}

/// Screens the network into `r.out` and returns the report.
pub fn screen_folder(
    r: &FolderRequest<'_>,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<ScreenReport> {
    let network = Network::from_file(r.network).map_err(context(format!(
        "cannot read network {}",
        r.network.display()
    )))?;
    let (strategies, strategies_text) = match r.strategies {
        Some(p) => (
            strategy::read_strategies(p)
                .map_err(context(format!("cannot read strategies {}", p.display())))?,
            std::fs::read_to_string(p).unwrap_or_default(),
        ),
        None => (vec![strategy::Strategy::baseline()], String::new()),
    };
    let beside: Option<PathBuf> = r.network.parent().map(|d| d.join("types"));
    let types = r
        .types
        .map(Path::to_path_buf)
        .or(beside.filter(|d| d.is_dir()));
    let catalog = match &types {
        Some(d) => Catalog::with_folder(d)
            .map_err(context(format!("cannot read the types in {}", d.display())))?,
        None => Catalog::shipped(),
    };
    crate::io::create_dir(r.out)?;
    let store = FolderStore::new(&r.out.join("sites"))?;
    let cache = NodeCache::in_folder(r.out.join("cache").join("physical"));
    let inputs = ScreenInputs {
        strategies: &strategies,
        strategies_text: &strategies_text,
        catalog: &catalog,
        settings: &r.settings,
    };
    let rep = super::screen_network(&network, &inputs, &store, &cache, progress);
    write(&r.out.join("results.csv"), &report::results_csv(&rep))?;
    write(
        &r.out.join("errors.csv"),
        &report::errors_csv(&rep.failures),
    )?;
    let json = serde_json::to_string_pretty(&report::json(&rep))
        .map_err(|e| Error::Numerical(e.to_string()))?;
    write(&r.out.join("results.json"), &json)?;
    for (stem, chart) in report::charts(&rep) {
        chart.write(&r.out.join(stem))?;
    }
    Ok(rep)
}
