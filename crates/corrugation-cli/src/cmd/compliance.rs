//! `compliance`: growth rate against driver compliance (Section 6.2, Fig. 15).

use super::control::TargetArg;
use crate::common::{warn_if_on_range_edge, write_chart, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::control::compliance_curve;
use corrugation::options::WavelengthRangeMm;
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
    pub range: WavelengthRangeMm,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let (model, baseline) = (site.model()?, site.speed()?);
    let controlled = args.target.controlled(baseline)?;
    let range = args.range.range()?;
    let points = compliance_curve(model, baseline, &controlled, args.steps, range)?;
    for (c, g) in &points {
        warn_if_on_range_edge(&format!("compliance {:.0} %: ", 100.0 * c), g, range);
    }
    if let Some(stem) = &args.plot {
        write_chart(&corrugation::report::compliance_chart(&points), stem)?;
    }
    let json = || Ok(compliance_json(&site.name, &points));
    args.output.print(json, || compliance_text(&points))
}
