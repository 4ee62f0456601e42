//! Options and output helpers shared by the commands.

use anyhow::{Context, Result};
use corrugation::site::Site;
use std::path::{Path, PathBuf};

/// `--site FILE` (default: the embedded case-study site).
#[derive(clap::Args, Debug, Clone)]
pub struct SiteArg {
    /// Site file (TOML, see DESIGN.md); the embedded case-study site if absent.
    #[arg(long, value_name = "FILE")]
    pub site: Option<PathBuf>,
}

impl SiteArg {
    pub fn load(&self) -> Result<Site> {
        match &self.site {
            Some(p) => {
                Site::from_file(p).with_context(|| format!("cannot load site file {}", p.display()))
            }
            None => Ok(Site::case_study()),
        }
    }
}

/// `--json`: print one JSON object on stdout instead of a table.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct OutputArg {
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// Prints `value` as pretty JSON.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

/// A plain text table with a header and right-aligned columns but the first.
pub fn print_table(header: &[&str], rows: &[Vec<String>]) {
    let n = header.len();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (i, c) in r.iter().enumerate().take(n) {
            width[i] = width[i].max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if i == 0 {
                    format!("{c:<w$}", w = width[i])
                } else {
                    format!("{c:>w$}", w = width[i])
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    println!("{}", line(header.iter().map(|s| s.to_string()).collect()));
    println!(
        "{}",
        width
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("  ")
    );
    for r in rows {
        println!("{}", line(r.clone()));
    }
}

/// A computed value for a table or message: 5 significant digits, trailing zeros
/// dropped, never `-0` (`corrugation::format::sig`).
pub fn sci(v: f64) -> String {
    corrugation::format::sig(v, 5)
}

/// A count (passes, points): an integer.
pub fn count(v: f64) -> String {
    corrugation::format::count(v)
}

/// Writes text atomically, with context.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    corrugation::io::atomic_write(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// A progress bar on stderr when it is a terminal and not `quiet`; hidden otherwise.
pub fn progress(len: u64, quiet: bool, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(what.to_string());
    bar
}
