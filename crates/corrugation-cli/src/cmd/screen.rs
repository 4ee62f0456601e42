//! `screen NETWORK.csv [--strategies F] --out DIR`: many sites × strategies
//! (`corrugation::screen`), resumable; the files in DIR: docs/screen.md.

use crate::common::{emit, print_json, progress, write_text, OutputArg};
use anyhow::{Context, Result};
use corrugation::screen::{
    catalog::Catalog, network::Network, physical::NodeCache, report, store::FolderStore, strategy,
    Progress, ScreenInputs,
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
    #[arg(long, default_value_t = 5.0)]
    pub initial_amplitude_um: f64,
    /// Amplitude at which the rail is reground (µm).
    #[arg(long, default_value_t = 100.0)]
    pub limit_amplitude_um: f64,
    /// Price of grinding one metre of rail once: adds the annual_cost column.
    #[arg(long)]
    pub grind_cost_per_m: Option<f64>,
    /// Speed-node spacing of the physical model (km/h).
    #[arg(long, default_value_t = corrugation::screen::physical::NODE_STEP_KMH)]
    pub node_step_kmh: f64,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(a: Args) -> Result<()> {
    let settings = report::settings(
        a.initial_amplitude_um,
        a.limit_amplitude_um,
        a.grind_cost_per_m,
        a.node_step_kmh,
    )?;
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
    let (results, errors) = (a.out.join("results.csv"), a.out.join("errors.csv"));
    write_text(&results, &report::results_csv(&rep))?;
    write_text(&errors, &report::errors_csv(&rep.failures))?;
    let json = report::json(&rep);
    let pretty = serde_json::to_string_pretty(&json)?;
    write_text(&a.out.join("results.json"), &pretty)?;
    for (stem, chart) in report::charts(&rep) {
        chart.write(&a.out.join(stem))?;
    }
    let sites = a.out.join("sites").display().to_string();
    eprintln!(
        "{}",
        report::counts_line(&rep, &sites, &errors.display().to_string())
    );
    match a.output.json {
        true => print_json(&json),
        false => emit(report::text(&rep, &results.display().to_string()).as_str()),
    }
}
