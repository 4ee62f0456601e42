//! `speeds F`: speed-log statistics, KDE and normal fit (Section 3, Fig. 6).

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::speed_stats::SpeedLogStats;
use corrugation::io::read_speed_log;
use corrugation::plot::Chart;
use serde_json::{json, Value};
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

/// Most histogram bins of the figure (far more than a figure can show).
const MAX_BINS: u64 = 100_000;

pub fn run(args: Args) -> Result<()> {
    let speeds = read_speed_log(&args.file)?;
    let stats =
        SpeedLogStats::of(&speeds).with_context(|| format!("speed log {}", args.file.display()))?;
    if let Some(stem) = &args.plot {
        corrugation::error::require_positive("--bin-kmh", args.bin_kmh)?;
        // The histogram allocates one bin per width over the speed range.
        let bins = (stats.max_kmh - stats.min_kmh) / args.bin_kmh;
        anyhow::ensure!(
            bins <= MAX_BINS as f64,
            "--bin-kmh {} gives {} bins over {}–{} km/h; at most {MAX_BINS}",
            corrugation::error::short(args.bin_kmh),
            corrugation::error::short(bins.ceil()),
            corrugation::error::short(stats.min_kmh),
            corrugation::error::short(stats.max_kmh)
        );
        chart(&stats, &speeds, args.bin_kmh)
            .write(stem)
            .with_context(|| format!("cannot write figure {}", stem.display()))?;
    }
    let site = match &args.site.site {
        Some(_) => Some(args.site.load()?),
        None => None,
    };
    let site_speed = match &site {
        Some(s) => Some((s.name.clone(), s.speed()?.clone())),
        None => None,
    };
    if args.output.json {
        let mut v = to_json(&stats);
        v["file"] = json!(args.file.display().to_string());
        if let Some((name, d)) = &site_speed {
            v["site"] = json!({
                "name": name,
                "speed_distribution": d.describe_kmh(),
                "mean_kmh": corrugation::units::ms_to_kmh(d.mean()),
                "sd_kmh": corrugation::units::ms_to_kmh(d.sd()),
            });
        }
        return print_json(&v);
    }
    let mut rows = vec![
        vec!["passes n".into(), stats.n.to_string()],
        vec!["mean (km/h)".into(), sci(stats.mean_kmh)],
        vec!["sd, n−1 (km/h)".into(), sci(stats.sd_kmh)],
        vec![
            "min / max (km/h)".into(),
            format!("{} / {}", sci(stats.min_kmh), sci(stats.max_kmh)),
        ],
    ];
    for (p, q) in &stats.quantiles_kmh {
        rows.push(vec![format!("quantile {:.0} % (km/h)", 100.0 * p), sci(*q)]);
    }
    rows.push(vec![
        "KDE bandwidth, Silverman (km/h)".into(),
        sci(stats.kde_bandwidth_kmh),
    ]);
    rows.push(vec![
        "normal fit (km/h)".into(),
        format!(
            "N({}, {})",
            sci(stats.normal_mean_kmh),
            sci(stats.normal_sd_kmh)
        ),
    ]);
    if let Some((name, d)) = &site_speed {
        let kmh = |v: f64| sci(corrugation::units::ms_to_kmh(v));
        rows.push(vec![format!("site \"{name}\": mean (km/h)"), kmh(d.mean())]);
        rows.push(vec!["site: sd (km/h)".into(), kmh(d.sd())]);
    }
    print_table(&["quantity", "value"], &rows);
    if let Some((_, d)) = &site_speed {
        println!("site speed distribution: {}", d.describe_kmh());
    }
    Ok(())
}

/// The JSON object of docs/json.md (`speeds`).
pub fn to_json(s: &SpeedLogStats) -> Value {
    corrugation::output::speeds_json(s)
}

/// Fig. 6: histogram (density per km/h), KDE and normal fit.
pub fn chart(s: &SpeedLogStats, speeds_kmh: &[f64], bin_kmh: f64) -> Chart {
    corrugation::report::speeds_chart(s, speeds_kmh, bin_kmh)
}
