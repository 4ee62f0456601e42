//! `screen NETWORK.csv [--strategies F] --out DIR`: many sites × strategies
//! (`corrugation::screen`). Writes `DIR/results.csv` (ranked), `DIR/errors.csv`,
//! `DIR/results.json` and the summary figures; finished sites are kept in
//! `DIR/sites/` and computed speed nodes of the physical model in `DIR/cache/`, so a
//! rerun resumes without recomputing them.

use crate::common::{print_json, print_table, progress, sci, write_text, OutputArg};
use anyhow::{Context, Result};
use corrugation::control::GrindAmplitudes;
use corrugation::screen::{
    catalog::Catalog, network::Network, physical::NodeCache, report, store::FolderStore, strategy,
    Progress, ScreenInputs, ScreenSettings,
};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Network file (CSV: site_id, radius_m, cant_mm, length_m, wheelset_passes_per_year,
    /// mean_kmh, sd_kmh, track_type, vehicle_type, site_file; see docs/formats.md).
    #[arg(value_name = "NETWORK")]
    pub network: PathBuf,
    /// Strategies file (TOML `[[strategy]]` entries); the baseline is always screened.
    #[arg(long, value_name = "FILE")]
    pub strategies: Option<PathBuf>,
    /// Output directory (results, errors, figures, per-site results, node cache).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Folder of user track and vehicle types (`track/NAME.toml`, `vehicle/NAME.toml`);
    /// default: `types/` beside the network file if it exists.
    #[arg(long, value_name = "DIR")]
    pub types: Option<PathBuf>,
    /// Corrugation amplitude just after grinding (µm).
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub initial_amplitude_um: f64,
    /// Amplitude at which the rail is reground (µm).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub limit_amplitude_um: f64,
    /// Price of grinding one metre of rail once: adds the annual_cost column.
    #[arg(long, allow_negative_numbers = true)]
    pub grind_cost_per_m: Option<f64>,
    /// Speed-node spacing of the physical model (km/h).
    #[arg(long, default_value_t = corrugation::screen::physical::NODE_STEP_KMH, allow_negative_numbers = true)]
    pub node_step_kmh: f64,
    #[command(flatten)]
    pub output: OutputArg,
}

fn settings(a: &Args) -> Result<ScreenSettings> {
    let um = |key: &str, v: f64| corrugation::error::require_positive(key, v).map(|v| v * 1e-6);
    let amplitudes = GrindAmplitudes {
        initial: um("initial_amplitude_um", a.initial_amplitude_um)?,
        limit: um("limit_amplitude_um", a.limit_amplitude_um)?,
    };
    anyhow::ensure!(
        amplitudes.limit > amplitudes.initial,
        "--limit-amplitude-um ({}) must exceed --initial-amplitude-um ({})",
        a.limit_amplitude_um,
        a.initial_amplitude_um
    );
    if let Some(c) = a.grind_cost_per_m {
        corrugation::error::require_in_range("grind_cost_per_m", c, 0.0, f64::MAX)?;
    }
    Ok(ScreenSettings {
        amplitudes,
        grind_cost_per_m: a.grind_cost_per_m,
        node_step_kmh: a.node_step_kmh,
        ..ScreenSettings::default()
    })
}

pub fn run(a: Args) -> Result<()> {
    let settings = settings(&a)?;
    let network = Network::from_file(&a.network)
        .with_context(|| format!("cannot read network {}", a.network.display()))?;
    let (strategies, strategies_text) = match &a.strategies {
        Some(p) => (
            strategy::read_strategies(p)
                .with_context(|| format!("cannot read strategies {}", p.display()))?,
            std::fs::read_to_string(p).unwrap_or_default(),
        ),
        None => (vec![strategy::Strategy::baseline()], String::new()),
    };
    let types = a.types.clone().or_else(|| {
        let d = a.network.parent()?.join("types");
        d.is_dir().then_some(d)
    });
    let catalog = match &types {
        Some(d) => Catalog::with_folder(d)
            .with_context(|| format!("cannot read the types in {}", d.display()))?,
        None => Catalog::shipped(),
    };
    corrugation::io::create_dir(&a.out)?;
    let store = FolderStore::new(&a.out.join("sites"))?;
    let cache = NodeCache::in_folder(a.out.join("cache").join("physical"));
    let bar = progress(0, a.output.quiet, "screen");
    let on_progress = |p: Progress| match p {
        Progress::Start { total } => bar.set_length(total as u64),
        Progress::Step => bar.inc(1),
    };
    let inputs = ScreenInputs {
        strategies: &strategies,
        strategies_text: &strategies_text,
        catalog: &catalog,
        settings: &settings,
    };
    let rep = corrugation::screen::screen_network(&network, &inputs, &store, &cache, &on_progress);
    bar.finish_and_clear();
    write_text(&a.out.join("results.csv"), &report::results_csv(&rep))?;
    write_text(
        &a.out.join("errors.csv"),
        &report::errors_csv(&rep.failures),
    )?;
    let json = report::json(&rep);
    write_text(
        &a.out.join("results.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    if !rep.results.is_empty() {
        report::growth_distribution_chart(&rep)
            .write(&a.out.join("fig_growth_rate_distribution"))?;
        report::top_sites_chart(&rep).write(&a.out.join("fig_top_sites"))?;
        report::benefit_chart(&rep).write(&a.out.join("fig_speed_control_benefit"))?;
    }
    eprintln!(
        "screened {} sites ({} computed, {} reused from {}), {} failed (see {}); {} physical speed nodes computed",
        rep.results.len(),
        rep.computed,
        rep.reused,
        a.out.join("sites").display(),
        rep.failures.len(),
        a.out.join("errors.csv").display(),
        rep.nodes_computed
    );
    if a.output.json {
        return print_json(&json);
    }
    let rows: Vec<Vec<String>> = report::ranked(&rep)
        .into_iter()
        .take(20)
        .flat_map(|s| {
            s.strategies.iter().map(move |r| {
                vec![
                    s.site_id.clone(),
                    r.strategy.clone(),
                    s.model.name().to_string(),
                    sci(r.growth_rate),
                    format!("{:.1}", r.dominant_wavelength_m * 1e3),
                    r.grind_interval_years
                        .map_or("never".into(), |y| format!("{y:.2}")),
                    r.grind_interval_factor
                        .map_or("-".into(), |f| format!("{f:.2}")),
                ]
            })
        })
        .collect();
    println!(
        "Fastest-growing sites (of {}; all in {}):",
        rep.results.len(),
        a.out.join("results.csv").display()
    );
    print_table(
        &[
            "site",
            "strategy",
            "model",
            "Gr",
            "λ (mm)",
            "grind interval (years)",
            "factor",
        ],
        &rows,
    );
    Ok(())
}
