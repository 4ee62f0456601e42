//! `compliance`: growth rate against driver compliance (Section 6.2, Fig. 15).

use super::control::TargetArg;
use super::growth::{warn_if_on_range_edge, RangeArg};
use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::control::compliance_curve;
use corrugation::growth::GrowthRate;
use corrugation::plot::Chart;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub target: TargetArg,
    /// Number of compliance values from 0 to 1.
    #[arg(long, default_value_t = 11, value_parser = crate::common::count_usize::<2, 10_000>)]
    pub steps: usize,
    /// Write the figure (FILE.svg, FILE.png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub range: RangeArg,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    anyhow::ensure!(
        args.steps >= 2,
        "--steps must be at least 2, got {}",
        args.steps
    );
    let site = args.site.load()?;
    let model = site.model()?;
    let baseline = site.speed()?;
    let controlled = args.target.controlled(baseline)?;
    let range = args.range.range()?;
    let points = compliance_curve(model, baseline, &controlled, args.steps, range)?;
    for (c, g) in &points {
        warn_if_on_range_edge(&format!("compliance {:.0} %: ", 100.0 * c), g, range);
    }
    if let Some(stem) = &args.plot {
        chart(&points)
            .write(stem)
            .with_context(|| format!("cannot write figure {}", stem.display()))?;
    }
    if args.output.json {
        let pts: Vec<_> = points
            .iter()
            .map(|(c, g)| json!({"compliance": c, "growth_rate": g.growth_rate, "dominant_wavelength_m": g.dominant_wavelength_m, "peak_at_range_edge": g.peak_at_range_edge}))
            .collect();
        let on_edge = points.iter().any(|(_, g)| g.peak_at_range_edge);
        return print_json(
            &json!({"site": site.name, "points": pts, "peak_at_range_edge": on_edge}),
        );
    }
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|(c, g)| {
            vec![
                format!("{:.0} %", 100.0 * c),
                sci(g.growth_rate),
                sci(1e3 * g.dominant_wavelength_m),
            ]
        })
        .collect();
    print_table(&["compliance", "growth rate", "wavelength (mm)"], &rows);
    Ok(())
}

/// Fig. 15: growth rate against compliance.
pub fn chart(points: &[(f64, GrowthRate)]) -> Chart {
    corrugation::report::compliance_chart(points)
}
