//! `case-study`: the whole paper on the embedded site, each quantity beside the
//! paper's value (`corrugation::case_study`), with its stages and progress on stderr.

use crate::common::{progress, OutputArg};
use anyhow::Result;
use corrugation::case_study::text::StageLog;
use corrugation::case_study::{self, Observer, Stage};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Write the table (CSV, JSON), the figures (SVG, PNG) and report.html to this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

/// Stages as lines on stderr with their times; progress as a bar on a terminal, as
/// a line at each quarter of a stage otherwise (logs, CI).
struct StderrProgress {
    quiet: bool,
    terminal: bool,
    state: Mutex<(StageLog, Option<indicatif::ProgressBar>)>,
}

impl StderrProgress {
    fn end_bar(&self) -> std::sync::MutexGuard<'_, (StageLog, Option<indicatif::ProgressBar>)> {
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(bar) = s.1.take() {
            bar.finish_and_clear();
        }
        s
    }
}

impl Observer for StderrProgress {
    fn stage(&self, stage: Stage) {
        let mut s = self.end_bar();
        for line in s.0.stage(stage).iter().filter(|_| !self.quiet) {
            eprintln!("{line}");
        }
    }

    fn progress(&self, done: u64, total: u64) {
        if self.quiet || total == 0 {
            return;
        }
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if self.terminal {
            let bar =
                s.1.get_or_insert_with(|| progress(total, false, "  simulated passes"));
            bar.set_position(done);
        } else if let Some(line) = s.0.progress(done, total) {
            eprintln!("{line}");
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    if let Some(dir) = &args.out {
        corrugation::io::create_dir(dir)?;
    }
    let observer = StderrProgress {
        quiet: args.output.quiet,
        terminal: std::io::stderr().is_terminal(),
        state: Mutex::new((StageLog::default(), None)),
    };
    let cs = case_study::run(&observer)?;
    let log = observer.end_bar();
    if !args.output.quiet {
        eprintln!("{}", log.0.done());
    }
    drop(log);
    for w in &cs.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &args.out {
        cs.write(dir)?;
    }
    let json = || Ok(case_study::json(&cs.rows));
    args.output.print(json, || case_study::text::text(&cs))
}
