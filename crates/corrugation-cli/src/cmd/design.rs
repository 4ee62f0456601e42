//! `design`: the speed strategy that slows corrugation most within the line's limits
//! (the inverse problem), its Pareto front against the journey-time penalty, a ready
//! `[speed]` section and the figures (`corrugation::design::report`).

use crate::common::{OutputArg, SiteArg};
use anyhow::Result;
use corrugation::design::report::{design_study, DesignRequest};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub design: DesignRequest,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let study = design_study(&site, args.site.folder(), &args.design)?;
    study.write(&args.design)?;
    args.output
        .print(|| Ok(study.json().clone()), || study.text().clone())
}
