//! `case-study`: the whole paper on the embedded site, each quantity beside the
//! paper's value (`corrugation::case_study`), with its stages and progress on stderr.

use crate::common::{print_json, print_table, sci, write_text, OutputArg};
use anyhow::{Context, Result};
use corrugation::case_study::{self, html::report_html, Observer, Stage};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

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
    start: Instant,
    state: Mutex<StageState>,
}

struct StageState {
    started: Instant,
    /// Quarter of the current stage last reported (non-terminal).
    quarter: u64,
    bar: Option<indicatif::ProgressBar>,
}

impl StderrProgress {
    fn new(quiet: bool) -> Self {
        StderrProgress {
            quiet,
            terminal: std::io::stderr().is_terminal(),
            start: Instant::now(),
            state: Mutex::new(StageState {
                started: Instant::now(),
                quarter: 0,
                bar: None,
            }),
        }
    }

    fn end_stage(&self, s: &mut StageState) {
        if let Some(bar) = s.bar.take() {
            bar.finish_and_clear();
        }
    }

    fn finish(&self) {
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        self.end_stage(&mut s);
        if !self.quiet {
            eprintln!(
                "case-study: done in {:.0} s",
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

impl Observer for StderrProgress {
    fn stage(&self, stage: Stage) {
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        self.end_stage(&mut s);
        if self.quiet {
            return;
        }
        if stage.index > 1 {
            eprintln!(
                "case-study:   stage {} took {:.1} s",
                stage.index - 1,
                s.started.elapsed().as_secs_f64()
            );
        }
        eprintln!(
            "case-study: [{}/{}] {}",
            stage.index, stage.total, stage.name
        );
        s.started = Instant::now();
        s.quarter = 0;
    }

    fn progress(&self, done: u64, total: u64) {
        if self.quiet || total == 0 {
            return;
        }
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if self.terminal {
            let bar = s
                .bar
                .get_or_insert_with(|| crate::common::progress(total, false, "  simulated passes"));
            bar.set_position(done);
        } else {
            let quarter = 4 * done / total;
            if quarter > s.quarter {
                s.quarter = quarter;
                eprintln!(
                    "case-study:   {:.0} % of {total} simulated passes ({:.0} s)",
                    100.0 * done as f64 / total as f64,
                    s.started.elapsed().as_secs_f64()
                );
            }
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    if let Some(dir) = &args.out {
        corrugation::io::create_dir(dir)?;
    }
    let observer = StderrProgress::new(args.output.quiet);
    let cs = case_study::run(&observer)?;
    observer.finish();
    for w in &cs.warnings {
        eprintln!("warning: {w}");
    }
    let rows = &cs.rows;
    if let Some(dir) = &args.out {
        for f in &cs.figures {
            f.chart
                .write(&dir.join(&f.name))
                .with_context(|| format!("cannot write figure {}", dir.join(&f.name).display()))?;
        }
        write_text(&dir.join("case_study.csv"), &case_study::csv(rows))?;
        write_text(
            &dir.join("case_study.json"),
            &serde_json::to_string_pretty(&case_study::json(rows))?,
        )?;
        write_text(&dir.join("report.html"), &report_html(&cs))?;
    }
    if args.output.json {
        return print_json(&case_study::json(rows));
    }
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                format!("{} ({})", r.quantity, r.unit),
                sci(r.this_tool),
                r.paper.map(sci).unwrap_or_else(|| "-".into()),
                r.relative_difference()
                    .map(|d| format!("{:+.1} %", 100.0 * d))
                    .unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    println!("Case study: {}", cs.site_name);
    print_table(&["quantity", "this tool", "paper", "difference"], &table);
    println!();
    for r in rows {
        println!("- {}: {}", r.quantity, r.note);
    }
    Ok(())
}
