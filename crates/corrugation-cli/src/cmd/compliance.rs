//! `compliance`: growth rate against driver compliance (Section 6.2, Fig. 15).

use super::control::TargetArg;
use super::growth::{warn_if_on_range_edge, RangeArg};
use crate::common::{emit, print_json, write_chart, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::control::compliance_curve;
use corrugation::report::analytic::{compliance_json, compliance_text};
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
    let steps = args.steps;
    anyhow::ensure!(steps >= 2, "--steps must be at least 2, got {steps}");
    let site = args.site.load()?;
    let (model, baseline) = (site.model()?, site.speed()?);
    let controlled = args.target.controlled(baseline)?;
    let range = args.range.range()?;
    let points = compliance_curve(model, baseline, &controlled, steps, range)?;
    for (c, g) in &points {
        warn_if_on_range_edge(&format!("compliance {:.0} %: ", 100.0 * c), g, range);
    }
    if let Some(stem) = &args.plot {
        write_chart(&corrugation::report::compliance_chart(&points), stem)?;
    }
    match args.output.json {
        true => print_json(&compliance_json(&site.name, &points)),
        false => emit(compliance_text(&points).as_str()),
    }
}
