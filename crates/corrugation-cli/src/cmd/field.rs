//! `field --campaign F`: measured spectra, dominant wavelength and field growth rate
//! (Section 3, Eq. 1, Figs. 2–5).

use crate::common::{data_root, write_chart, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::report::{campaign_json, field_text, FieldUserOptions};
use corrugation::field::{analyse_campaign, load_campaign};
use corrugation::io::Campaign;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Campaign file (TOML: [[measurement]] file, wheelset_passes or date).
    #[arg(long, value_name = "FILE")]
    pub campaign: PathBuf,
    /// Site file for the traffic (annual rate, years to the limit); default: the
    /// embedded case-study site (353,000 wheelset passes a year).
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub analysis: FieldUserOptions,
    /// Write Figs. 2–5 (SVG + PNG) into this directory.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let file = &args.campaign;
    // A regular file only (a device or FIFO would be read forever).
    let text = corrugation::io::read_text(file)
        .with_context(|| format!("cannot read campaign {}", file.display()))?;
    if corrugation::io::is_band_campaign(&text) {
        return band_levels(&args, &text, site.wheelset_passes_per_year);
    }
    let campaign = Campaign::from_file_in(file, data_root())
        .with_context(|| format!("cannot read campaign {}", file.display()))?;
    let measurements = load_campaign(&campaign, site.wheelset_passes_per_year)?;
    let options = args.analysis.options(site.wheelset_passes_per_year);
    let analysis = analyse_campaign(&measurements, options)
        .with_context(|| format!("cannot analyse campaign {}", file.display()))?;
    if let Some(dir) = &args.plot {
        corrugation::io::create_dir(dir)?;
        for (stem, chart) in corrugation::report::field_charts(&analysis) {
            write_chart(&chart, &dir.join(stem))?;
        }
    }
    let json = || Ok(campaign_json(&analysis, file, &campaign));
    args.output.print(json, || field_text(&analysis, &campaign))
}

/// A band-level campaign (third-octave levels per measurement): growth per band.
fn band_levels(args: &Args, text: &str, passes_per_year: Option<f64>) -> Result<()> {
    let file = &args.campaign;
    if args.plot.is_some() {
        anyhow::bail!(
            "--plot: a band-level campaign ({}) has no profiles to draw",
            file.display()
        );
    }
    let c = corrugation::io::BandCampaign::from_toml_str(text, file)?;
    let a = corrugation::field::band_growth::analyse_band_campaign(
        &c,
        args.analysis.limit_um * 1e-6,
        passes_per_year,
    )
    .with_context(|| format!("cannot analyse campaign {}", file.display()))?;
    args.output
        .print(|| Ok(a.to_json(&c.name)), || a.to_text(&c.name))
}
