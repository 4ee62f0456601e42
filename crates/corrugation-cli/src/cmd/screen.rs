//! `screen NETWORK.csv [--strategies F] --out DIR`: many sites × strategies
//! (`corrugation::screen`), resumable; the files in DIR: docs/screen.md.

use crate::common::{progress, OutputArg};
use anyhow::Result;
use corrugation::screen::folder::{screen_folder, FolderRequest};
use corrugation::screen::{report, Progress};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub screen: FolderRequest,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(a: Args) -> Result<()> {
    let bar = progress(0, a.output.quiet, "screen");
    let on_progress = |p: Progress| match p {
        Progress::Start { total } => bar.set_length(total as u64),
        Progress::Step => bar.inc(1),
    };
    let rep = screen_folder(&a.screen, &on_progress);
    bar.finish_and_clear();
    let rep = rep?;
    eprintln!("{}", a.screen.counts_line(&rep));
    a.output
        .print(|| Ok(report::json(&rep)), || a.screen.text(&rep))
}
