//! `speeds F`: speed-log statistics, KDE and normal fit (Section 3, Fig. 6).

use crate::common::{write_chart, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::report::{check_bin_width, speeds_json, speeds_text};
use corrugation::field::speed_stats::SpeedLogStats;
use corrugation::io::read_speed_log;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Speed log (CSV with a `speed_kmh` column, one row per bogie pass).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write Fig. 6 (FILE.svg and FILE.png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Histogram bin width of the figure (km/h).
    #[arg(long, default_value_t = 1.0)]
    pub bin_kmh: f64,
    /// With `--site`: the site's speed distribution beside the log (does the site
    /// file describe this traffic?).
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let speeds = read_speed_log(&args.file)?;
    let stats =
        SpeedLogStats::of(&speeds).with_context(|| format!("speed log {}", args.file.display()))?;
    if let Some(stem) = &args.plot {
        check_bin_width(&stats, args.bin_kmh)?;
        write_chart(
            &corrugation::report::speeds_chart(&stats, &speeds, args.bin_kmh),
            stem,
        )?;
    }
    let site = match &args.site.site {
        Some(_) => Some(args.site.load()?),
        None => None,
    };
    let site_speed = match &site {
        Some(s) => Some((s.name.as_str(), s.speed()?)),
        None => None,
    };
    let file = args.file.display().to_string();
    let json = || Ok(speeds_json(&stats, &file, site_speed));
    args.output.print(json, || speeds_text(&stats, site_speed))
}
