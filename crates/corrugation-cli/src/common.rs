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

/// Engineering format with 4 significant digits.
pub fn sci(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-2..1e5).contains(&a) {
        format!("{:.4}", v)
    } else {
        format!("{v:.4e}")
    }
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

/// The files a command writes into its output folder, by name: the folder is the
/// command's, so a new run removes every one of them (a reused folder must not show an
/// earlier run's results beside the new ones) and the temporaries an interrupted
/// write left behind.
pub struct OwnedOutputs {
    /// Output folder.
    pub dir: PathBuf,
    /// Checkpoint file name (in `dir`): a run's unfinished work, never removed
    /// without `--overwrite`.
    pub checkpoint: &'static str,
    /// Whether a file name in `dir` (not a temporary) is one the command writes.
    pub owns: OwnsName,
    /// Sub-folders of `dir` and which of their file names the command writes.
    pub sub: &'static [(&'static str, OwnsName)],
}

/// Whether a file name is one a command writes.
pub type OwnsName = fn(&str) -> bool;

/// Figure stems written as `.svg` and `.png`: whether `name` is one of them.
pub fn is_figure_of(stems: &[&str], name: &str) -> bool {
    name.rsplit_once('.')
        .is_some_and(|(stem, ext)| (ext == "svg" || ext == "png") && stems.contains(&stem))
}

/// The file name a temporary `.NAME.tmp.EXT` (see `io::temporary_sibling`) stands for.
fn temporary_target(name: &str) -> Option<String> {
    let rest = name.strip_prefix('.')?;
    if let Some(stem) = rest.strip_suffix(".tmp") {
        return Some(stem.to_string());
    }
    let (stem, ext) = rest.rsplit_once(".tmp.")?;
    (!ext.contains('.')).then(|| format!("{stem}.{ext}"))
}

impl OwnedOutputs {
    pub fn checkpoint_path(&self) -> PathBuf {
        self.dir.join(self.checkpoint)
    }

    /// Prepares the folder before a run writes into it. With `resume`: the
    /// checkpoint must exist (nothing to continue otherwise); only stale temporaries
    /// are removed. Without: an existing checkpoint is refused unless `overwrite`
    /// (it is the unfinished work of a run); then every file the command writes is
    /// removed. Call it after every input has been validated, so that a mistyped
    /// command leaves the folder as it was.
    pub fn prepare(&self, resume: bool, overwrite: bool) -> Result<()> {
        let checkpoint = self.checkpoint_path();
        if resume {
            if !checkpoint.is_file() {
                anyhow::bail!(
                    "--resume: no checkpoint {} (nothing to resume; run without --resume to start)",
                    checkpoint.display()
                );
            }
            return self.clear(false);
        }
        if checkpoint.exists() && !overwrite {
            anyhow::bail!(
                "{} holds the checkpoint of an unfinished run: continue it with --resume (same arguments) or discard it with --overwrite",
                checkpoint.display()
            );
        }
        corrugation::io::create_dir(&self.dir)?;
        self.clear(true)
    }

    /// Removes the temporaries of owned files, and with `outputs` the owned files
    /// (the checkpoint included).
    pub fn clear(&self, outputs: bool) -> Result<()> {
        let checkpoint = self.checkpoint;
        let top = move |name: &str| name == checkpoint || (self.owns)(name);
        clear_in(&self.dir, &top, outputs)?;
        for (sub, owns) in self.sub {
            clear_in(&self.dir.join(sub), owns, outputs)?;
        }
        Ok(())
    }
}

fn clear_in(dir: &Path, owns: &dyn Fn(&str) -> bool, outputs: bool) -> Result<()> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).with_context(|| format!("cannot list {}", dir.display())),
    };
    for entry in entries {
        let entry = entry.with_context(|| format!("cannot list {}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().to_string();
        let remove = match temporary_target(&name) {
            Some(target) => owns(&target),
            None => outputs && owns(&name),
        };
        if remove && entry.file_type().is_ok_and(|t| t.is_file()) {
            let path = entry.path();
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(())
}

/// When periodic checkpoints fall due: the first after `FIRST_CHECKPOINT_S` (or the
/// interval if shorter), so that an early kill leaves something to resume, then every
/// interval; and every `every_passes` passes if set.
pub struct CheckpointClock {
    every: std::time::Duration,
    next: std::time::Instant,
    every_passes: Option<u64>,
}

/// Seconds to the first checkpoint of a run.
pub const FIRST_CHECKPOINT_S: f64 = 2.0;

impl CheckpointClock {
    /// `every_s` must be finite and ≥ 0; `every_passes` ≥ 1.
    pub fn new(every_s: f64, every_passes: Option<u64>) -> Result<Self> {
        if !(every_s.is_finite() && every_s >= 0.0) {
            anyhow::bail!("--checkpoint-every-s must be a finite number ≥ 0, got {every_s}");
        }
        if every_passes == Some(0) {
            anyhow::bail!("--checkpoint-every-passes must be ≥ 1");
        }
        let every = std::time::Duration::from_secs_f64(every_s);
        let first = std::time::Duration::from_secs_f64(FIRST_CHECKPOINT_S.min(every_s));
        Ok(CheckpointClock {
            every,
            next: std::time::Instant::now() + first,
            every_passes,
        })
    }

    /// Whether a checkpoint is due after `passes` passes; if so, the next time-based
    /// one is due an interval from now.
    pub fn due(&mut self, passes: u64) -> bool {
        let now = std::time::Instant::now();
        let by_passes = self.every_passes.is_some_and(|k| passes.is_multiple_of(k));
        if by_passes || now >= self.next {
            self.next = now + self.every;
            return true;
        }
        false
    }
}
