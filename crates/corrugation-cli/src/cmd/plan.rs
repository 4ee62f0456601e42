//! `plan`: grinding plan with uncertainty (`corrugation::plan::report`): grind dates
//! with 50 % and 90 % bands, annual cost and saving per strategy, amplitude figure.

use crate::common::{write_chart, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::plan::report::{plan_report, PlanRequest};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub plan: PlanRequest,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let report = plan_report(&site, &args.plan)?;
    if let Some(stem) = &args.plan.plot {
        write_chart(&report.chart(), stem)?;
    }
    args.output.print(|| Ok(report.json()?), || report.text())
}
