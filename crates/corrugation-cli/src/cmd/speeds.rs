//! `speeds F`: speed-log statistics, KDE and normal fit (Section 3, Fig. 6).

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::speed_stats::{histogram, SpeedLogStats};
use corrugation::io::read_speed_log;
use corrugation::plot::{Chart, Series};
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

pub fn run(args: Args) -> Result<()> {
    let speeds = read_speed_log(&args.file)?;
    let stats =
        SpeedLogStats::of(&speeds).with_context(|| format!("speed log {}", args.file.display()))?;
    if let Some(stem) = &args.plot {
        corrugation::error::require_positive("bin_kmh", args.bin_kmh)?;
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

/// The JSON object of DESIGN.md (`speeds`).
pub fn to_json(s: &SpeedLogStats) -> Value {
    json!({
        "n": s.n,
        "mean_kmh": s.mean_kmh,
        "sd_kmh": s.sd_kmh,
        "min_kmh": s.min_kmh,
        "max_kmh": s.max_kmh,
        "quantiles_kmh": s.quantiles_kmh.iter().map(|(p, q)| json!({"p": p, "speed_kmh": q})).collect::<Vec<_>>(),
        "kde_bandwidth_kmh": s.kde_bandwidth_kmh,
        "kde_bandwidth_rule": "Silverman: 0.9 min(sd, IQR/1.34) n^-1/5",
        "normal_fit": {"mean_kmh": s.normal_mean_kmh, "sd_kmh": s.normal_sd_kmh},
    })
}

/// Fig. 6: histogram (density per km/h), KDE and normal fit.
pub fn chart(s: &SpeedLogStats, speeds_kmh: &[f64], bin_kmh: f64) -> Chart {
    let hist = histogram(speeds_kmh, bin_kmh);
    let mut steps = Vec::with_capacity(hist.len() * 2 + 2);
    for &(c, d) in &hist {
        steps.push((c - 0.5 * bin_kmh, d));
        steps.push((c + 0.5 * bin_kmh, d));
    }
    let (lo, hi) = (
        s.min_kmh - 3.0 * s.kde_bandwidth_kmh - 2.0,
        s.max_kmh + 3.0 * s.kde_bandwidth_kmh + 2.0,
    );
    let grid: Vec<f64> = (0..=400)
        .map(|i| lo + (hi - lo) * i as f64 / 400.0)
        .collect();
    Chart {
        title: format!("Fig. 6: pass-speed distribution ({} bogie passes)", s.n),
        x_label: "pass speed (km/h)".into(),
        y_label: "probability density (per km/h)".into(),
        series: vec![
            Series::line(format!("histogram, {bin_kmh} km/h bins"), steps),
            Series::line(
                format!("KDE, Silverman h = {:.2} km/h", s.kde_bandwidth_kmh),
                grid.iter()
                    .map(|&v| (v, s.kde_density_per_kmh(v)))
                    .collect(),
            ),
            Series::dashed(
                format!(
                    "normal fit N({:.1}, {:.1}) km/h",
                    s.normal_mean_kmh, s.normal_sd_kmh
                ),
                grid.iter()
                    .map(|&v| (v, s.normal_density_per_kmh(v)))
                    .collect(),
            ),
        ],
        x_log: false,
        y_log: false,
    }
}
