//! `simulate-2d`: the 2D time-domain corrugation model (Sections 2.1, 4.1,
//! Appendix A), the profile evolved pass by pass (`corrugation::sim2d::study`).
//! The output folder, its files and the checkpoint and resume rules: docs/formats.md.

use crate::common::{progress, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::sim2d::study::{Checkpoints2d, Options2d};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub sim: Options2d,
    #[command(flatten)]
    pub checkpoints: Checkpoints2d,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let run = args.sim.prepare(&site, &args.checkpoints)?;
    let stop = Arc::new(AtomicBool::new(false));
    let handler_stop = stop.clone();
    // A second handler cannot be installed in one process; ignore that case.
    let _ = ctrlc::set_handler(move || handler_stop.store(true, Ordering::SeqCst));
    let quiet = args.output.quiet || args.output.json;
    let bar = progress(run.config.passes, quiet, "simulate-2d");
    let stopped = || stop.load(Ordering::SeqCst);
    let advanced = |done| bar.set_position(done);
    let result = run.execute(&args.out, &args.checkpoints.control(&stopped, &advanced));
    bar.finish_and_clear();
    let done = result?;
    args.output
        .print(|| Ok(done.summary.clone()), || done.text.clone())
}
