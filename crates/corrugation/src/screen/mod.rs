//! Screening of a whole network: many sites × speed strategies.
//!
//! For each site of a network file (`network`) and each strategy of a strategies file
//! (`strategy`, the baseline always first) the screening gives the growth rate Gr and
//! its wavelength, the grind interval, the time to the limiting amplitude, the
//! metres ground a year and (with a price) the annual grinding cost.
//!
//! **Site models.** A site whose `site_file` has a tuned `[model]` uses the analytic
//! model (Eq. 2, 3, 23: `growth`), microseconds a strategy. Any other site is built
//! physically from its curve (radius, cant), its track and vehicle types
//! (`catalog`) and uses the linearised 3D model averaged over the speeds
//! (`physical`), seconds a configuration. The site file's `[speed]` takes precedence
//! over the row's speeds, its 3D sections over the types.
//!
//! **Times.** Grind interval: the passes for an amplitude to grow from the
//! post-grinding amplitude to the limit, n = ln(A_lim/A₀)/ln(1 + Gr), over the site's
//! traffic. Time to the limit: the same from the amplitude now, which a field
//! campaign of the site gives (the FFT fit's amplitude at its last measurement);
//! without a campaign it is the grind interval. A site whose Gr ≤ 0 never reaches the
//! limit (no time). Metres ground a year: the site length over the grind interval.
//!
//! **Runs.** Sites are independent: analytic sites are screened in parallel with
//! rayon; physical sites are grouped by configuration, and each group's speed nodes
//! are computed in parallel once. Every finished site is written atomically by the
//! result store under a key of the content of every input (`key`: never of
//! paths); a rerun skips the sites whose stored key matches and whose stored
//! result passes its checksum (resumable) and, with a node cache in a folder, reuses
//! every node already computed. Results do not depend on the thread count or on the
//! order of completion. A bad site is a failure of that site, reported, never of
//! the run; a strategy that fails on a site is a failure of that pair only.
//! A distributed run (`distributed`) plans on the client and sends each task its
//! rows.

pub mod catalog;
pub mod dashboard;
pub mod distributed;
pub mod folder;
pub mod generate;
pub mod key;
pub mod lock;
pub mod network;
pub mod physical;
mod prepare;
pub mod report;
pub mod store;
pub mod strategy;
pub mod wire;

use crate::control::{passes_to_limit, GrindAmplitudes};
use crate::error::{Error, Result};
use crate::field::InitialRoughness;
use crate::growth::{GrowthModel, WavelengthRange};
use crate::speed::SpeedDistribution;
use catalog::Catalog;
pub use distributed::{batches, merge_reports, sites_by_id};
use network::{Network, NetworkSite};
use physical::{NodeCache, NodeGrowth, PhysicalModel};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use store::ResultStore;
use strategy::Strategy;

/// 64-bit FNV-1a hash (fingerprints and cache keys; not cryptographic).
pub fn config_hash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Speed-node spacings the physical model accepts (km/h): below 0.1 the nodes
/// multiply for no gain in accuracy (linear interpolation at 2.5 km/h is within
/// 0.7 %), above 20 a node spans more than the spread of a typical site.
pub const NODE_STEP_RANGE_KMH: (f64, f64) = (0.1, 20.0);

/// Settings of a screening run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreenSettings {
    /// Amplitudes after grinding and at regrinding (m); the start is the one every
    /// site uses when `start_given`, else the default 5 µm.
    pub amplitudes: GrindAmplitudes,
    /// The start was given (`--initial-amplitude-um`): no roughness replaces it.
    pub start_given: bool,
    /// Roughness after grinding of the sites whose row and site file give none
    /// (`--initial-roughness`).
    pub initial_roughness: Option<InitialRoughness>,
    /// Price of grinding one metre of rail once (any currency); None: no cost column.
    pub grind_cost_per_m: Option<f64>,
    /// Wavelength range of the analytic maximum.
    pub wavelengths: WavelengthRange,
    /// Speed-node spacing of the physical model (km/h).
    pub node_step_kmh: f64,
}

impl Default for ScreenSettings {
    fn default() -> Self {
        ScreenSettings {
            amplitudes: GrindAmplitudes {
                initial: 5e-6,
                limit: 100e-6,
            },
            start_given: false,
            initial_roughness: None,
            grind_cost_per_m: None,
            wavelengths: WavelengthRange::default(),
            node_step_kmh: physical::NODE_STEP_KMH,
        }
    }
}

/// Which model a site was screened with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Analytic,
    Physical,
}

impl ModelKind {
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Analytic => "analytic",
            ModelKind::Physical => "physical",
        }
    }
}

/// One site under one strategy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyResult {
    pub strategy: String,
    /// Gr per wheelset pass.
    pub growth_rate: f64,
    pub dominant_wavelength_m: f64,
    /// Years from grinding to the limit; None: Gr ≤ 0, the limit is never reached.
    pub grind_interval_years: Option<f64>,
    /// Years from now to the limit (from a campaign's amplitude, else the interval).
    pub time_to_limit_years: Option<f64>,
    /// Grind interval over the baseline's (≥ 1: the strategy pays off).
    pub grind_interval_factor: Option<f64>,
    /// Rail length ground a year (m/year): length over the grind interval.
    pub ground_m_per_year: f64,
    /// Grinding cost a year (with a price per metre).
    pub annual_cost: Option<f64>,
    /// What the user should know about this number (empty if nothing).
    pub note: String,
    /// A physical site's calibration and the band it implies (`screen::physical`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<physical::CalibrationBand>,
}

/// One screened site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SiteResult {
    pub site_id: String,
    pub model: ModelKind,
    /// Hash of every input of this site's result (row, files, strategies, settings).
    pub fingerprint: String,
    /// Field growth rate of the site's campaign, if it has one.
    pub field_growth_rate: Option<f64>,
    pub strategies: Vec<StrategyResult>,
    /// The amplitude after grinding the site's times start from (µm) and its source
    /// (`given`, `initial_roughness` or `default`; [`crate::initial_amplitude`]).
    #[serde(default)]
    pub initial_amplitude_um: f64,
    #[serde(default)]
    pub initial_amplitude_source: String,
    /// The roughness of an `initial_roughness` start and where it was set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_roughness: Option<String>,
    /// Strategies that could not be screened on this site, and why (the others,
    /// the baseline first, are in `strategies`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failed_strategies: Vec<StrategyFailure>,
}

/// A strategy that could not be screened on one site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyFailure {
    pub strategy: String,
    pub message: String,
}

/// A site that could not be screened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SiteFailure {
    pub site_id: String,
    /// Line of the site in the network file.
    pub line: u64,
    pub message: String,
}

/// The outcome of a screening run, in network order.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreenReport {
    pub results: Vec<SiteResult>,
    pub failures: Vec<SiteFailure>,
    /// Sites computed in this run and sites reused from the store.
    pub computed: usize,
    pub reused: usize,
    /// Speed nodes of the physical model computed in this run.
    pub nodes_computed: usize,
    /// What the user should know that is not a failure (printed as notes).
    pub notes: Vec<String>,
}

/// Progress of a run, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// `total` units of work (sites plus physical nodes) to do.
    Start { total: usize },
    /// One unit done.
    Step,
}

/// The model of a prepared site.
#[derive(Debug, Clone)]
enum SiteModel {
    Analytic(GrowthModel),
    Physical(Box<PhysicalModel>),
}

/// A site ready to be evaluated: its distribution, model and amplitude now.
#[derive(Debug, Clone)]
struct PreparedSite {
    row: NetworkSite,
    speed: SpeedDistribution,
    model: SiteModel,
    passes_per_year: f64,
    /// Amplitude now (m) and the field Gr, from a campaign.
    field: Option<(f64, f64)>,
    /// Roughness after grinding and where it was set (row, site file, option).
    roughness: Option<(InitialRoughness, &'static str)>,
    fingerprint: String,
}

fn fail(row: &NetworkSite, e: impl std::fmt::Display) -> SiteFailure {
    SiteFailure {
        site_id: row.site_id.clone(),
        line: row.line,
        message: e.to_string(),
    }
}

/// The site's strategies: Gr, λ and the times of each, from the start the
/// baseline's wavelength gives.
fn evaluate(
    site: &PreparedSite,
    strategies: &[Strategy],
    settings: &ScreenSettings,
    nodes: Option<&HashMap<i64, Arc<NodeGrowth>>>,
) -> Result<SiteResult> {
    let mut rates = Vec::with_capacity(strategies.len());
    let mut failed = Vec::new();
    for (i, s) in strategies.iter().enumerate() {
        match strategy_rate(site, s, settings, nodes) {
            Ok(r) => rates.push((s, r)),
            // The baseline is the site itself: without it nothing is screened.
            Err(e) if i == 0 => return Err(e),
            Err(e) => failed.push(StrategyFailure {
                strategy: s.name.clone(),
                message: format!("strategy \"{}\": {e}", s.name),
            }),
        }
    }
    let baseline_wavelength = rates.first().map(|(_, r)| r.1);
    let given = settings.start_given.then_some(settings.amplitudes.initial);
    let start = crate::initial_amplitude::resolve(given, None, site.roughness, || {
        baseline_wavelength.ok_or_else(|| Error::Numerical("no baseline".into()))
    })?;
    let amplitudes = GrindAmplitudes {
        initial: start.amplitude_m,
        limit: settings.amplitudes.limit,
    };
    if !(amplitudes.limit > amplitudes.initial) {
        return Err(Error::param(
            "initial_roughness",
            format!(
                "the start {} is not below the limit {} µm",
                start.describe(),
                crate::error::short(amplitudes.limit * 1e6)
            ),
        ));
    }
    let mut out = Vec::with_capacity(rates.len());
    for (s, (gr, wavelength, note, calibration)) in rates {
        let mut r = times(site, s, gr, wavelength, note, settings, amplitudes)?;
        r.calibration = calibration;
        out.push(r);
    }
    let base_interval = out.first().and_then(|b| b.grind_interval_years);
    for r in &mut out {
        r.grind_interval_factor = match (base_interval, r.grind_interval_years) {
            (Some(b), Some(i)) => Some(i / b),
            _ => None,
        };
    }
    Ok(SiteResult {
        site_id: site.row.site_id.clone(),
        model: match site.model {
            SiteModel::Analytic(_) => ModelKind::Analytic,
            SiteModel::Physical(_) => ModelKind::Physical,
        },
        fingerprint: site.fingerprint.clone(),
        field_growth_rate: site.field.map(|f| f.1),
        strategies: out,
        initial_amplitude_um: start.amplitude_m * 1e6,
        initial_amplitude_source: start.source_name().to_string(),
        initial_roughness: match start.source {
            crate::initial_amplitude::StartSource::Roughness {
                roughness, origin, ..
            } => Some(format!("{} ({origin})", roughness.describe())),
            _ => None,
        },
        failed_strategies: failed,
    })
}

/// Gr, λ, a note and a physical site's calibration of one strategy on one site.
type Rate = (f64, f64, String, Option<physical::CalibrationBand>);

/// One strategy on one site: its distribution, Gr and λ.
fn strategy_rate(
    site: &PreparedSite,
    s: &Strategy,
    settings: &ScreenSettings,
    nodes: Option<&HashMap<i64, Arc<NodeGrowth>>>,
) -> Result<Rate> {
    let dist = s.apply(&site.speed)?;
    match &site.model {
        SiteModel::Analytic(m) => {
            let r = m.growth_rate(&dist, settings.wavelengths)?;
            Ok((r.growth_rate, r.dominant_wavelength_m, String::new(), None))
        }
        SiteModel::Physical(p) => {
            let nodes = nodes.ok_or_else(|| Error::Numerical("physical nodes missing".into()))?;
            let g = p.average(&dist, nodes, &physical::test_loop().wavelengths())?;
            let note = if g.mass_outside > physical::MASS_OUTSIDE_NOTE {
                format!(
                    "{:.1e} of the speeds lie beyond the model's speed grid {:.1}-{:.1} km/h (growth held at the end values there)",
                    g.mass_outside, g.grid_kmh.0, g.grid_kmh.1
                )
            } else {
                String::new()
            };
            Ok((
                g.growth_rate,
                g.dominant_wavelength_m,
                note,
                Some(g.calibration),
            ))
        }
    }
}

/// Grind interval, time to the limit, metres ground and cost of one strategy.
fn times(
    site: &PreparedSite,
    s: &Strategy,
    gr: f64,
    wavelength: f64,
    note: String,
    settings: &ScreenSettings,
    a: GrindAmplitudes,
) -> Result<StrategyResult> {
    let years = |from: f64| -> Result<Option<f64>> {
        if !(gr > 0.0) {
            return Ok(None);
        }
        if from >= a.limit {
            return Ok(Some(0.0));
        }
        Ok(Some(
            passes_to_limit(gr, from, a.limit)? / site.passes_per_year,
        ))
    };
    let interval = years(a.initial)?;
    let to_limit = match site.field {
        Some((now, _)) => years(now)?,
        None => interval,
    };
    let ground = interval.map_or(0.0, |y| site.row.length_m / y);
    Ok(StrategyResult {
        strategy: s.name.clone(),
        growth_rate: gr,
        dominant_wavelength_m: wavelength,
        grind_interval_years: interval,
        time_to_limit_years: to_limit,
        grind_interval_factor: None,
        ground_m_per_year: ground,
        annual_cost: settings.grind_cost_per_m.map(|c| c * ground),
        note,
        calibration: None,
    })
}

/// Everything a screening run needs besides the network.
pub struct ScreenInputs<'a> {
    pub strategies: &'a [Strategy],
    pub catalog: &'a Catalog,
    pub settings: &'a ScreenSettings,
    /// Where the files a network names may live (site files, speed logs,
    /// campaigns and the files they name).
    pub root: &'a crate::io::DataRoot,
}

/// Screens `sites` of a network (all of them, or a batch); finished sites go to
/// `store`, physical speed nodes to `cache`. Deterministic: the report depends on
/// the inputs only, not on threads, batches or what the store already held.
pub fn screen_sites(
    sites: &[NetworkSite],
    inputs: &ScreenInputs,
    store: &dyn ResultStore,
    cache: &NodeCache,
    progress: &(dyn Fn(Progress) + Sync),
) -> ScreenReport {
    let never = AtomicBool::new(false);
    match screen_sites_until(sites, inputs, store, cache, progress, &never) {
        Ok(report) => report,
        Err(_) => unreachable!("a run whose stop flag is never set is not cancelled"),
    }
}

/// [`screen_sites`] that stops early when `stop` is set (Ctrl-C in a caller): the
/// sites and speed nodes not yet started are skipped, what finished stays in
/// `store` and `cache` (a rerun resumes), and the result is [`Error::Cancelled`].
pub fn screen_sites_until(
    sites: &[NetworkSite],
    inputs: &ScreenInputs,
    store: &dyn ResultStore,
    cache: &NodeCache,
    progress: &(dyn Fn(Progress) + Sync),
    stop: &AtomicBool,
) -> Result<ScreenReport> {
    let stopped = || stop.load(Ordering::Relaxed);
    // Preparing reads each site's files: a stop skips the rest (the run then
    // ends as cancelled below).
    let prepared: Vec<std::result::Result<PreparedSite, SiteFailure>> = sites
        .par_iter()
        .map(|row| match stopped() {
            true => Err(fail(row, Error::Cancelled)),
            false => prepare::prepare(row, inputs).map_err(|e| fail(row, e)),
        })
        .collect();
    // Finished sites are reused; the rest are analytic or grouped by configuration.
    let mut done: Vec<Option<std::result::Result<SiteResult, SiteFailure>>> =
        vec![None; sites.len()];
    let mut analytic = Vec::new();
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    let mut reused = 0;
    for (i, p) in prepared.iter().enumerate() {
        match p {
            Err(f) => done[i] = Some(Err(f.clone())),
            Ok(site) => match store.load(&site.row.site_id, &site.fingerprint) {
                Some(r) => {
                    done[i] = Some(Ok(r));
                    reused += 1;
                }
                None => match &site.model {
                    SiteModel::Analytic(_) => analytic.push(i),
                    SiteModel::Physical(m) => match groups.iter_mut().find(|g| g.0 == m.key) {
                        Some(g) => g.1.push(i),
                        None => groups.push((m.key.clone(), vec![i])),
                    },
                },
            },
        }
    }
    let physical_nodes: Vec<(usize, Vec<i64>)> = groups
        .iter()
        .map(|(_, members)| {
            (
                members[0],
                group_nodes(members, &prepared, inputs.strategies),
            )
        })
        .collect();
    let node_work: usize = physical_nodes.iter().map(|(_, n)| n.len()).sum();
    progress(Progress::Start {
        total: analytic.len() + groups.iter().map(|g| g.1.len()).sum::<usize>() + node_work,
    });
    let finish = |i: usize, nodes: Option<&HashMap<i64, Arc<NodeGrowth>>>| {
        let site = prepared[i]
            .as_ref()
            .expect("only prepared sites are evaluated");
        if stopped() {
            return Err(fail(&site.row, Error::Cancelled));
        }
        let r = evaluate(site, inputs.strategies, inputs.settings, nodes)
            .and_then(|r| store.save(&r).map(|_| r))
            .map_err(|e| fail(&site.row, e));
        progress(Progress::Step);
        r
    };
    let analytic_results: Vec<_> = analytic.par_iter().map(|&i| (i, finish(i, None))).collect();
    for (i, r) in analytic_results {
        done[i] = Some(r);
    }
    let mut nodes_computed = 0;
    for ((_, members), (first, wanted)) in groups.iter().zip(&physical_nodes) {
        let Ok(site) = &prepared[*first] else {
            continue;
        };
        let SiteModel::Physical(model) = &site.model else {
            continue;
        };
        if stopped() {
            break;
        }
        match group_node_values(model, wanted, cache, progress, stop) {
            Ok((nodes, computed)) => {
                nodes_computed += computed;
                let results: Vec<_> = members
                    .par_iter()
                    .map(|&i| (i, finish(i, Some(&nodes))))
                    .collect();
                for (i, r) in results {
                    done[i] = Some(r);
                }
            }
            Err(e) => {
                for &i in members {
                    let row = &prepared[i]
                        .as_ref()
                        .expect("grouped sites are prepared")
                        .row;
                    done[i] = Some(Err(fail(row, &e)));
                }
            }
        }
    }
    let mut report = ScreenReport {
        results: Vec::new(),
        failures: Vec::new(),
        computed: 0,
        reused,
        nodes_computed,
        notes: Vec::new(),
    };
    for (i, r) in done.into_iter().enumerate() {
        match r {
            Some(Ok(r)) => {
                report
                    .failures
                    .extend(r.failed_strategies.iter().map(|f| SiteFailure {
                        site_id: r.site_id.clone(),
                        line: sites[i].line,
                        message: f.message.clone(),
                    }));
                report.results.push(r);
            }
            Some(Err(f)) => report.failures.push(f),
            None => {}
        }
    }
    report.computed = report.results.len() - reused;
    if stopped() {
        return Err(Error::Cancelled);
    }
    Ok(report)
}

/// Nodes a configuration group needs: for every member and strategy distribution.
fn group_nodes(
    members: &[usize],
    prepared: &[std::result::Result<PreparedSite, SiteFailure>],
    strategies: &[Strategy],
) -> Vec<i64> {
    let mut all = Vec::new();
    for &i in members {
        let Ok(site) = &prepared[i] else { continue };
        let SiteModel::Physical(m) = &site.model else {
            continue;
        };
        let dists: Vec<SpeedDistribution> = strategies
            .iter()
            .filter_map(|s| s.apply(&site.speed).ok())
            .collect();
        all.extend(m.nodes_for(&dists.iter().collect::<Vec<_>>()));
    }
    all.sort_unstable();
    all.dedup();
    all
}

/// The node values of a group: cached ones, and the missing ones computed in parallel.
fn group_node_values(
    model: &PhysicalModel,
    wanted: &[i64],
    cache: &NodeCache,
    progress: &(dyn Fn(Progress) + Sync),
    stop: &AtomicBool,
) -> Result<(HashMap<i64, Arc<NodeGrowth>>, usize)> {
    let test_loop = physical::test_loop();
    let values: Vec<Result<(i64, Arc<NodeGrowth>, bool)>> = wanted
        .par_iter()
        .map(|&n| {
            let r = match cache.get(&model.key, n) {
                Some(g) => Ok((n, g, false)),
                None if stop.load(Ordering::Relaxed) => Err(Error::Cancelled),
                None => model
                    .compute_node(n, test_loop)
                    .and_then(|g| cache.insert(&model.key, n, g))
                    .map(|g| (n, g, true)),
            };
            progress(Progress::Step);
            r
        })
        .collect();
    let mut nodes = HashMap::new();
    let mut computed = 0;
    for v in values {
        let (n, g, fresh) = v?;
        computed += usize::from(fresh);
        nodes.insert(n, g);
    }
    Ok((nodes, computed))
}

/// Screens a whole network (every site, the network's bad rows as failures).
pub fn screen_network(
    network: &Network,
    inputs: &ScreenInputs,
    store: &dyn ResultStore,
    cache: &NodeCache,
    progress: &(dyn Fn(Progress) + Sync),
) -> ScreenReport {
    let never = AtomicBool::new(false);
    match screen_network_until(network, inputs, store, cache, progress, &never) {
        Ok(report) => report,
        Err(_) => unreachable!("a run whose stop flag is never set is not cancelled"),
    }
}

/// [`screen_network`] that stops early when `stop` is set (see [`screen_sites_until`]).
pub fn screen_network_until(
    network: &Network,
    inputs: &ScreenInputs,
    store: &dyn ResultStore,
    cache: &NodeCache,
    progress: &(dyn Fn(Progress) + Sync),
    stop: &AtomicBool,
) -> Result<ScreenReport> {
    let mut report = screen_sites_until(&network.sites, inputs, store, cache, progress, stop)?;
    let mut failures: Vec<SiteFailure> = network
        .bad_rows
        .iter()
        .map(|b| SiteFailure {
            site_id: b.site_id.clone(),
            line: b.line,
            message: b.message.clone(),
        })
        .chain(report.failures)
        .collect();
    failures.sort_by_key(|f| f.line);
    report.failures = failures;
    Ok(report)
}

#[cfg(test)]
mod cache_tests;
#[cfg(test)]
mod tests;
