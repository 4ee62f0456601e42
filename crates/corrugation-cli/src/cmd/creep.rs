//! `creep`: contact forces of one wheel–rail contact by a creep-force law
//! (`corrugation::contact::study`); optionally the creep curves of every law and
//! FASTSIM's grid convergence.

use crate::common::OutputArg;
use anyhow::Result;
use corrugation::contact::study::CreepOptions;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub creep: CreepOptions,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let study = args.creep.study()?;
    args.output.print(|| Ok(study.json()), || study.text())
}
