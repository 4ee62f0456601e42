//! `field --campaign F`: measured spectra, dominant wavelength and field growth rate
//! (Section 3, Eq. 1, Figs. 2–5).

use crate::common::{data_root, emit, print_json, write_chart, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::{analyse_campaign, load_campaign, FieldOptions, ProfileOptions};
use corrugation::io::Campaign;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Campaign file (TOML: [[measurement]] file, wheelset_passes).
    #[arg(long, value_name = "FILE")]
    pub campaign: PathBuf,
    /// Site file for the traffic (annual rate, years to the limit); default: the
    /// embedded case-study site (353,000 wheelset passes a year).
    #[command(flatten)]
    pub site: SiteArg,
    /// Limiting corrugation amplitude (µm) for passes and time to the limit.
    #[arg(long, default_value_t = 100.0)]
    pub limit_um: f64,
    /// Band-pass: shortest wavelength kept (mm).
    #[arg(long, default_value_t = 30.0)]
    pub band_pass_short_mm: f64,
    /// Band-pass: longest wavelength kept (mm).
    #[arg(long, default_value_t = 300.0)]
    pub band_pass_long_mm: f64,
    /// Write Figs. 2–5 (SVG + PNG) into this directory.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let campaign = Campaign::from_file_in(&args.campaign, data_root())
        .with_context(|| format!("cannot read campaign {}", args.campaign.display()))?;
    let measurements = load_campaign(&campaign)?;
    let options = FieldOptions {
        profile: ProfileOptions {
            short_wavelength_m: args.band_pass_short_mm * 1e-3,
            long_wavelength_m: args.band_pass_long_mm * 1e-3,
        },
        limit_amplitude_m: args.limit_um * 1e-6,
        passes_per_year: site.wheelset_passes_per_year,
    };
    let analysis = analyse_campaign(&measurements, options)
        .with_context(|| format!("cannot analyse campaign {}", args.campaign.display()))?;
    if let Some(dir) = &args.plot {
        corrugation::io::create_dir(dir)?;
        for (stem, chart) in corrugation::report::field_charts(&analysis) {
            write_chart(&chart, &dir.join(stem))?;
        }
    }
    if args.output.json {
        let mut v = corrugation::output::field_json(&analysis);
        v["campaign"] = json!(args.campaign.display().to_string());
        v["campaign_name"] = json!(campaign.name);
        return print_json(&v);
    }
    emit(corrugation::field::report::field_text(&analysis, &campaign.name).as_str())
}
