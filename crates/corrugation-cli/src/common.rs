//! Options and output helpers shared by the commands.

use anyhow::{Context, Result};
use corrugation::io::DataRoot;
use corrugation::site::Site;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The confinement of files named inside site and campaign files (`--data-root`),
/// set once by `main` before a command runs.
static DATA_ROOT: OnceLock<DataRoot> = OnceLock::new();

/// Sets the data root of this process (first call wins).
pub fn set_data_root(root: DataRoot) {
    let _ = DATA_ROOT.set(root);
}

/// The data root of this process (unconfined unless `--data-root` was given).
pub fn data_root() -> &'static DataRoot {
    DATA_ROOT.get_or_init(DataRoot::unconfined)
}

/// Loads a site file under the process's data root and prints its notes on stderr.
pub fn load_site(path: &Path) -> Result<Site> {
    let site = Site::from_file_in(path, data_root())?;
    for note in &site.notes {
        eprintln!("note: {note}");
    }
    Ok(site)
}

/// `--site FILE` (default: the embedded case-study site).
#[derive(clap::Args, Debug, Clone)]
pub struct SiteArg {
    /// Site file (TOML, see docs/site-file.md); the embedded case-study site if absent.
    #[arg(long, value_name = "FILE")]
    pub site: Option<PathBuf>,
}

impl SiteArg {
    pub fn load(&self) -> Result<Site> {
        match &self.site {
            Some(p) => {
                load_site(p).with_context(|| format!("cannot load site file {}", p.display()))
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

/// Prints `value` as pretty JSON, unless it holds a `null` where a number belongs.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    if let Some(path) = first_null(value, "") {
        anyhow::bail!(
            "internal error: `{path}` is not a finite number (NaN or infinite); \
             refusing to print it as JSON null. Please report the command and its inputs."
        );
    }
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

/// Keys whose value is legitimately absent (`null`) in some runs: optional results
/// (no traffic given, no confidence interval with two measurements, no analytic
/// reference for a replayed log, no sd of an unidentified parameter). Everywhere else serde_json's `null` stands for a
/// NaN or an infinity, which a command must reject or compute, never print.
const OPTIONAL_KEYS: &[&str] = &[
    "annual_rate",
    "ci95",
    "growth_rate_fft_ci95",
    "growth_rate_third_octave_ci95",
    "analytic_growth_rate",
    "analytic_growth_at_dominant_wavelength",
    "years_to_limit",
    "passes_to_limit",
    "annual_factor",
    "log_slope_se",
    "sd",
    // `simulate-3d`: no CI from one set; no transverse profiles given.
    "growth_rate_ci95",
    "contact_geometry",
    // `case-study`: a quantity the paper does not state.
    "paper",
    // `tune`: the sd of a parameter the field data do not identify.
    "kb_sd",
    "kc_sd",
    "natural_frequency_rad_s_sd",
    "damping_ratio_sd",
    // `screen`: no campaign for the site; Gr ≤ 0 (the limit is never reached, so no
    // interval, time or factor); no price per metre given.
    "field_growth_rate",
    "grind_interval_years",
    "time_to_limit_years",
    "grind_interval_factor",
    "annual_cost",
    // `design`: a limit not set; `plan`: an unbounded quantile (draws without
    // growth), a field rate known only by its 95 % interval (normal, no dof).
    "journey_time_budget_s",
    "max_traction_increase",
    "p05",
    "p25",
    "p50",
    "p75",
    "p95",
    "dof",
    // `wavelength`: measured or single-position rail sets (no bay interpolation);
    // `simulate-3d` steady state: no traffic given, an unloaded wheel, λ = 0.
    "bay_interpolation",
    "bay_positions",
    "wheelset_passes_per_year",
    "wear_mm_per_year",
    "lateral_share",
    "pure_rolling_shift_m",
];

/// Path (`a.b[2].c`) of the first `null` outside [`OPTIONAL_KEYS`].
fn first_null(value: &serde_json::Value, path: &str) -> Option<String> {
    use serde_json::Value;
    match value {
        Value::Null => Some(if path.is_empty() {
            "(value)".into()
        } else {
            path.into()
        }),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| first_null(v, &format!("{path}[{i}]"))),
        Value::Object(map) => map.iter().find_map(|(k, v)| {
            let key = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            if v.is_null() && OPTIONAL_KEYS.contains(&k.as_str()) {
                None
            } else {
                first_null(v, &key)
            }
        }),
        _ => None,
    }
}

/// Parses a whole number within `[MIN, MAX]`: integer text exactly, or any float
/// syntax (`2.65e5`, `1e3`) that denotes a whole number (below 2^53, where an f64
/// still holds every integer). The messages are the tool's own (`--points 0`,
/// `--points 1e9`, `--passes -5`), not the argument parser's.
pub fn count_u64<const MIN: u64, const MAX: u64>(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let value = match t.parse::<u64>() {
        Ok(v) => v,
        Err(_) => {
            let v: f64 = t
                .parse()
                .map_err(|_| format!("\"{}\" is not a number", corrugation::error::excerpt(t)))?;
            if !(v.is_finite() && v >= 0.0 && v.fract() == 0.0) {
                return Err(format!(
                    "must be a whole number in [{MIN}, {MAX}], got {}",
                    corrugation::error::excerpt(t)
                ));
            }
            if v >= 9_007_199_254_740_992.0 {
                return Err(format!(
                    "must be at most {MAX}, got {}",
                    corrugation::error::excerpt(t)
                ));
            }
            v as u64
        }
    };
    if !(MIN..=MAX).contains(&value) {
        return Err(format!("must be in [{MIN}, {MAX}], got {value}"));
    }
    Ok(value)
}

/// [`count_u64`] for `usize` options.
pub fn count_usize<const MIN: u64, const MAX: u64>(text: &str) -> Result<usize, String> {
    count_u64::<MIN, MAX>(text).and_then(|v| usize::try_from(v).map_err(|e| e.to_string()))
}

/// Lets every numeric option take values that start with `-` (`--eta -6.25e-4`,
/// `--sd-scale -1`, `--xi -inf`): clap's own negative-number test does not know the
/// exponent form, and the range checks with their messages belong to the tool.
pub fn numeric_args_take_hyphens(cmd: clap::Command) -> clap::Command {
    use std::any::TypeId;
    let numeric = [
        TypeId::of::<f64>(),
        TypeId::of::<u64>(),
        TypeId::of::<usize>(),
        TypeId::of::<u32>(),
        TypeId::of::<i64>(),
    ];
    cmd.mut_subcommands(numeric_args_take_hyphens)
        .mut_args(move |a| {
            let id = a.get_value_parser().type_id();
            if a.get_action().takes_values() && numeric.iter().any(|t| id == *t) {
                a.allow_hyphen_values(true)
            } else {
                a
            }
        })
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

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn non_finite_numbers_never_reach_json() {
        // serde_json turns NaN and ±inf into null: the guard finds it by its path.
        let v = json!({"a": 1.0, "b": [1.0, f64::NAN], "c": {"d": f64::INFINITY}});
        assert_eq!(first_null(&v, "").as_deref(), Some("b[1]"));
        assert!(print_json(&v).is_err());
        let v = json!({"c": {"d": f64::INFINITY}});
        assert_eq!(first_null(&v, "").as_deref(), Some("c.d"));
        // Optional results may be absent.
        let v = json!({"growth_rate": 1e-6, "annual_rate": null, "ci95": null});
        assert_eq!(first_null(&v, ""), None);
    }

    #[test]
    fn counts_accept_float_syntax_within_bounds() {
        assert_eq!(count_u64::<1, 1_000_000>("2.65e5"), Ok(265_000));
        assert_eq!(
            count_u64::<0, { u64::MAX }>("18446744073709551615"),
            Ok(u64::MAX)
        );
        assert_eq!(count_usize::<2, 100>(" 40 "), Ok(40));
        for bad in ["0", "1e9", "-5", "2.5", "nan", "inf", "x", "1e300"] {
            assert!(count_u64::<1, 1_000_000>(bad).is_err(), "{bad}");
        }
    }
}
