//! `traction`: the traction side effect of a broadened speed distribution before the
//! site (Section 6.1, Eq. 4, 5).

use super::control::TargetArg;
use crate::common::{OutputArg, SiteArg};
use anyhow::Result;
use corrugation::report::analytic::TractionOptions;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub target: TargetArg,
    #[command(flatten)]
    pub traction: TractionOptions,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let t = &args.traction;
    t.validate()?;
    let site = args.site.load()?;
    let existing = site.speed()?;
    let study = t.study(existing, &args.target.controlled(existing)?)?;
    let (stopping, express) = (t.stopping_speed_kmh, t.express_speed_kmh);
    let json = || Ok(study.json(&site.name, stopping, express));
    args.output.print(json, || study.text())
}
