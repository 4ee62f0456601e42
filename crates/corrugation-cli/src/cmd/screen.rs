//! `screen NETWORK.csv [--strategies F] --out DIR`: many sites × strategies
//! (`corrugation::screen`), resumable; the files in DIR: docs/screen.md.

use crate::common::{emit, print_json, progress, OutputArg};
use anyhow::Result;
use corrugation::screen::folder::{screen_folder, FolderRequest};
use corrugation::screen::{report, Progress};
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
    let request = FolderRequest {
        network: &a.network,
        strategies: a.strategies.as_deref(),
        types: a.types.as_deref(),
        out: &a.out,
        settings,
    };
    let bar = progress(0, a.output.quiet, "screen");
    let on_progress = |p: Progress| match p {
        Progress::Start { total } => bar.set_length(total as u64),
        Progress::Step => bar.inc(1),
    };
    let rep = screen_folder(&request, &on_progress);
    bar.finish_and_clear();
    let rep = rep?;
    let (sites, errors) = (a.out.join("sites"), a.out.join("errors.csv"));
    let (sites, errors) = (sites.display().to_string(), errors.display().to_string());
    eprintln!("{}", report::counts_line(&rep, &sites, &errors));
    let results = a.out.join("results.csv").display().to_string();
    match a.output.json {
        true => print_json(&report::json(&rep)),
        false => emit(report::text(&rep, &results).as_str()),
    }
}
