//! `simulate-2d`: the 2D time-domain corrugation model (Sections 2.1, 4.1,
//! Appendix A), the profile evolved pass by pass.
//!
//! Files in `--out DIR`: `profile_final.csv` (`distance_m,height_um`),
//! `snapshots/profile_<wheelset passes>.csv` every K simulated passes,
//! `peak_history.csv`, `summary.json`, figures `fig7a_profiles` and
//! `fig7b_peak_growth` (SVG + PNG), and while running `checkpoint.bin` (written
//! atomically 2 s after the start, then every `--checkpoint-every-s` seconds and
//! every `--checkpoint-every-passes` passes, and on Ctrl-C / SIGTERM; checksummed;
//! removed when the run completes). `--resume` continues from it with the same
//! arguments and finishes with exactly the bits of an uninterrupted run.
//!
//! The folder is the command's: a new run removes the files listed above (and stale
//! temporaries) before it starts, and refuses while a checkpoint is there unless
//! `--resume` or `--overwrite` says what to do with it. Every input is checked before
//! the folder is touched.

use crate::common::{
    count, is_figure_of, print_json, print_table, progress, sci, write_text, CheckpointClock,
    OutputArg, OwnedOutputs, SiteArg,
};
use anyhow::{bail, Context, Result};
use corrugation::control::spread_scaled;
use corrugation::growth::{GrowthModel, WavelengthRange};
use corrugation::io::{read_profile, read_speed_log, Profile};
use corrugation::plot::{Chart, Series};
use corrugation::sim2d::accel::accel_error;
use corrugation::sim2d::nonlinear::HertzContact;
use corrugation::sim2d::{Method, RunConfig, Simulation, SpeedSource};
use corrugation::units::kmh_to_ms;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Contact model.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// Linearised contact and wear (Eq. 20): Kb, Kc of the site.
    Linear,
    /// Hertz force with loss of contact, wear from frictional power.
    Hertz,
}

/// How the linear model is computed.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path2d {
    /// Time domain, every pass from rest at the profile start (exact for the
    /// linearly interpolated profile).
    Time,
    /// Spectral multiplication by H(2πV/λ) (exact for a periodic profile).
    Periodic,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Initial profile CSV (`distance_m,height_um`, uniform spacing).
    #[arg(long, value_name = "FILE")]
    pub profile: PathBuf,
    /// Wheelset passes to simulate (with --accel A, N/A simulated passes, rounded up).
    #[arg(long, value_parser = crate::common::count_u64::<1, 1_000_000_000_000>)]
    pub passes: u64,
    /// Replay pass speeds from this log (`speed_kmh`), in file order, cycling.
    #[arg(long, value_name = "FILE")]
    pub speed_log: Option<PathBuf>,
    /// Accelerated wear: each simulated pass stands for A wheelset passes (A ≥ 1).
    #[arg(long, default_value_t = 1.0)]
    pub accel: f64,
    /// Seed of the pass speeds drawn from the site's distribution.
    #[arg(long, default_value_t = 0, value_parser = crate::common::count_u64::<0, { u64::MAX }>)]
    pub seed: u64,
    /// Scale the spread of the site's speed distribution about its mean (Section 5).
    #[arg(long, default_value_t = 1.0)]
    pub sd_scale: f64,
    /// Snapshot (profile file and peak history) every K simulated passes
    /// (default: 20 snapshots over the run).
    #[arg(long, value_name = "K", value_parser = crate::common::count_u64::<1, 1_000_000_000_000>)]
    pub snapshot_every: Option<u64>,
    #[arg(long, value_enum, default_value_t = Contact::Linear)]
    pub contact: Contact,
    /// Computation of the linear model.
    #[arg(long = "path", value_enum, default_value_t = Path2d::Time)]
    pub path: Path2d,
    /// Hertz option: static wheel load (kN).
    #[arg(long, default_value_t = 62.784)]
    pub static_load_kn: f64,
    /// Hertz option: static contact compression (µm).
    #[arg(long, default_value_t = 100.0)]
    pub static_deflection_um: f64,
    /// Hertz option: creep coefficient C_ξP (frictional power ∝ P^C).
    #[arg(long, default_value_t = 1.0)]
    pub creep_coefficient: f64,
    /// Band of the dominant-peak analysis (mm).
    #[arg(long, default_value_t = 30.0)]
    pub band_min_mm: f64,
    #[arg(long, default_value_t = 300.0)]
    pub band_max_mm: f64,
    /// Remove the least-squares line (a trolley's offset and tilt) from the profile
    /// before simulating.
    #[arg(long)]
    pub detrend: bool,
    /// Continue from DIR/checkpoint.bin (same arguments as the interrupted run).
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Start afresh although DIR holds the checkpoint of an unfinished run (it is
    /// discarded).
    #[arg(long)]
    pub overwrite: bool,
    /// Seconds between checkpoints (the first comes after 2 s, or this if shorter).
    #[arg(long, default_value_t = 30.0)]
    pub checkpoint_every_s: f64,
    /// Also checkpoint every K simulated passes.
    #[arg(long, value_name = "K")]
    pub checkpoint_every_passes: Option<u64>,
    /// Stop as if interrupted after this many simulated passes (for testing).
    #[arg(long, hide = true)]
    pub stop_after: Option<u64>,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub output: OutputArg,
}

/// Everything a run needs, validated.
pub struct Inputs {
    pub model: GrowthModel,
    pub profile: Profile,
    pub speeds: SpeedSource,
    pub config: RunConfig,
}

fn inputs(args: &Args) -> Result<Inputs> {
    let site = args.site.load()?;
    let model = site.model()?.clone();
    let mut profile = read_profile(&args.profile)
        .with_context(|| format!("cannot read profile {}", args.profile.display()))?;
    if args.detrend {
        profile.heights_m = corrugation::field::filter::detrend(&profile.heights_m);
    }
    // A flat profile has no amplitude to grow: its growth rate is 0/0.
    let (lo, hi) = profile
        .heights_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h), b.max(h))
        });
    if hi <= lo {
        bail!(
            "profile {} is flat (every height equal{}): it has no roughness to grow, so its growth rate is undefined",
            args.profile.display(),
            if args.detrend { " after --detrend" } else { "" }
        );
    }
    if !(args.checkpoint_every_s.is_finite() && args.checkpoint_every_s > 0.0) {
        bail!(
            "--checkpoint-every-s must be finite and > 0, got {}",
            corrugation::error::short(args.checkpoint_every_s)
        );
    }
    let speeds = match &args.speed_log {
        Some(p) => {
            let kmh = read_speed_log(p)
                .with_context(|| format!("cannot read speed log {}", p.display()))?;
            SpeedSource::log(kmh.into_iter().map(kmh_to_ms).collect())?
        }
        None => SpeedSource::Random {
            distribution: spread_scaled(site.speed()?, args.sd_scale).context("--sd-scale")?,
            seed: args.seed,
        },
    };
    if args.passes == 0 {
        bail!("--passes must be ≥ 1");
    }
    if !(args.accel >= 1.0 && args.accel.is_finite()) {
        bail!(
            "--accel must be finite and ≥ 1 (each simulated pass stands for A wheelset passes), got {}",
            corrugation::error::short(args.accel)
        );
    }
    let simulated = (args.passes as f64 / args.accel).ceil().max(1.0) as u64;
    let method = match (args.contact, args.path) {
        (Contact::Hertz, Path2d::Periodic) => {
            bail!(
                "--contact hertz is nonlinear: it has no periodic spectral path (use --path time)"
            )
        }
        (Contact::Hertz, Path2d::Time) => Method::Hertz(HertzContact {
            static_load_n: args.static_load_kn * 1e3,
            static_deflection_m: args.static_deflection_um * 1e-6,
            creep_coefficient: args.creep_coefficient,
        }),
        (Contact::Linear, Path2d::Time) => Method::TimeDomain,
        (Contact::Linear, Path2d::Periodic) => Method::Periodic,
    };
    let config = RunConfig {
        passes: simulated,
        accel: args.accel,
        snapshot_every: args.snapshot_every.unwrap_or(simulated.div_ceil(20).max(1)),
        method,
        band_m: (args.band_min_mm * 1e-3, args.band_max_mm * 1e-3),
    };
    config.validate().context("invalid option")?;
    Ok(Inputs {
        model,
        profile,
        speeds,
        config,
    })
}

/// The files `simulate-2d` writes in `--out DIR`.
fn outputs(dir: &Path) -> OwnedOutputs {
    OwnedOutputs {
        dir: dir.to_path_buf(),
        checkpoint: "checkpoint.bin",
        owns: |name| {
            ["profile_final.csv", "peak_history.csv", "summary.json"].contains(&name)
                || is_figure_of(&["fig7a_profiles", "fig7b_peak_growth"], name)
        },
        sub: &[("snapshots", |name| {
            name.starts_with("profile_") && name.ends_with(".csv")
        })],
    }
}

pub fn run(args: Args) -> Result<()> {
    let inp = inputs(&args)?;
    let mut clock = CheckpointClock::new(args.checkpoint_every_s, args.checkpoint_every_passes)?;
    let owned = outputs(&args.out);
    let checkpoint = owned.checkpoint_path();
    let mut sim = if args.resume {
        owned.prepare(true, false)?;
        let bytes = std::fs::read(&checkpoint)
            .with_context(|| format!("--resume: cannot read {}", checkpoint.display()))?;
        Simulation::resume(
            &inp.model,
            &inp.profile,
            inp.speeds.clone(),
            inp.config.clone(),
            &bytes,
        )
        .with_context(|| format!("--resume from {}", checkpoint.display()))?
    } else {
        let sim = Simulation::new(
            &inp.model,
            &inp.profile,
            inp.speeds.clone(),
            inp.config.clone(),
        )
        .with_context(|| format!("profile {}", args.profile.display()))?;
        owned.prepare(false, args.overwrite)?;
        sim
    };
    let analytic = analytic_growth(&inp)?;
    let snap_dir = args.out.join("snapshots");
    corrugation::io::create_dir(&snap_dir)?;
    if sim.done() == 0 {
        write_snapshot(&snap_dir, &sim)?;
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second handler cannot be installed in one process; ignore that case.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let bar = progress(
        inp.config.passes,
        args.output.quiet || args.output.json,
        "simulate-2d",
    );
    bar.set_position(sim.done());
    let mut io_error: Option<anyhow::Error> = None;
    let stop_after = args.stop_after.unwrap_or(u64::MAX);
    let finished = sim.run(&|| stop.load(Ordering::SeqCst), &mut |s, snap| {
        if s.done() >= stop_after {
            stop.store(true, Ordering::SeqCst);
        }
        if s.done() % 256 == 0 {
            bar.set_position(s.done());
        }
        let result = (|| -> Result<()> {
            if snap {
                write_snapshot(&snap_dir, s)?;
            }
            if !s.finished() && clock.due(s.done()) {
                write_bytes(&checkpoint, &s.checkpoint_bytes())?;
            }
            Ok(())
        })();
        if let Err(e) = result {
            io_error.get_or_insert(e);
            stop.store(true, Ordering::SeqCst); // end the run; the error is reported
        }
    });
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(e);
    }
    if !finished {
        write_bytes(&checkpoint, &sim.checkpoint_bytes())?;
        bail!(
            "interrupted after {} of {} simulated passes; checkpoint written to {} — rerun with the same arguments and --resume",
            sim.done(),
            inp.config.passes,
            checkpoint.display()
        );
    }
    finish(&args, &inp, &sim, analytic)?;
    if checkpoint.exists() {
        std::fs::remove_file(&checkpoint)
            .with_context(|| format!("cannot remove {}", checkpoint.display()))?;
    }
    owned.clear(false)
}

/// The analytic growth rate (Eq. 23) of a drawn-speed run, computed before the run
/// so that it cannot fail after the passes.
fn analytic_growth(inp: &Inputs) -> Result<Option<corrugation::growth::GrowthRate>> {
    match &inp.speeds {
        SpeedSource::Random { distribution, .. } => Ok(Some(
            inp.model
                .growth_rate(distribution, WavelengthRange::default())
                .context("analytic growth rate of the site")?,
        )),
        SpeedSource::Log(_) => Ok(None),
    }
}

fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    corrugation::io::atomic_write(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

fn snapshot_path(dir: &Path, wheelset_passes: f64) -> PathBuf {
    dir.join(format!("profile_{:010.0}.csv", wheelset_passes))
}

fn write_snapshot(dir: &Path, sim: &Simulation) -> Result<()> {
    let passes = sim.done() as f64 * sim.config().accel;
    write_text(&snapshot_path(dir, passes), &sim.profile().to_csv())
}

/// Outputs of a finished run.
fn finish(
    args: &Args,
    inp: &Inputs,
    sim: &Simulation,
    analytic: Option<corrugation::growth::GrowthRate>,
) -> Result<()> {
    let out = sim.outcome()?;
    write_text(&args.out.join("profile_final.csv"), &sim.profile().to_csv())?;
    let mut hist = String::from("wheelset_passes,peak_wavelength_m,peak_um,dominant_um\n");
    let j = sim.history().last().and_then(|s| {
        s.spectrum
            .wavelengths_m
            .iter()
            .position(|&l| l == out.dominant_wavelength_m)
    });
    for s in sim.history() {
        let (l, a) = s.peak();
        let dom = j.map(|j| s.spectrum.amplitudes_m[j]).unwrap_or(f64::NAN);
        hist.push_str(&format!(
            "{},{l:.6e},{:.6e},{:.6e}\n",
            s.wheelset_passes,
            a * 1e6,
            dom * 1e6
        ));
    }
    write_text(&args.out.join("peak_history.csv"), &hist)?;
    let err = accel_error(
        &inp.model,
        &inp.speeds,
        out.dominant_wavelength_m,
        inp.config.accel,
        out.wheelset_passes,
    );
    profiles_chart(&args.out.join("snapshots"), sim, &inp.profile)?
        .write(&args.out.join("fig7a_profiles"))?;
    peak_chart(sim, out.dominant_wavelength_m).write(&args.out.join("fig7b_peak_growth"))?;
    let summary = json!({
        "passes": out.wheelset_passes,
        "simulated_passes": out.simulated_passes,
        "accel": inp.config.accel,
        "peak_growth_rate": out.peak_growth_rate,
        "endpoint_growth_rate": out.endpoint_growth_rate,
        "dominant_wavelength_m": out.dominant_wavelength_m,
        "initial_peak_um": out.initial_peak_m * 1e6,
        "final_peak_um": out.final_peak_m * 1e6,
        "analytic_growth_rate": analytic.map(|a| a.growth_rate),
        "analytic_growth_at_dominant_wavelength": match &inp.speeds {
            SpeedSource::Random { distribution, .. } => Some(inp.model.growth_at(distribution, out.dominant_wavelength_m)),
            SpeedSource::Log(_) => None,
        },
        "accel_relative_bias": err.relative_bias,
        "speed_sampling_relative_sd": err.relative_sampling_sd,
        "analysis_start_m": sim.analysis_start_m(),
        "contact": format!("{:?}", args.contact).to_lowercase(),
        "path": format!("{:?}", args.path).to_lowercase(),
        "speeds": inp.speeds.summary(),
        "profile_final": args.out.join("profile_final.csv"),
    });
    write_text(
        &args.out.join("summary.json"),
        &serde_json::to_string_pretty(&summary)?,
    )?;
    if args.output.json {
        return print_json(&summary);
    }
    print_table(
        &["quantity", "value"],
        &[
            vec!["wheelset passes".into(), count(out.wheelset_passes)],
            vec!["simulated passes".into(), out.simulated_passes.to_string()],
            vec![
                "peak growth rate (fit, per pass)".into(),
                sci(out.peak_growth_rate),
            ],
            vec![
                "analytic Gr (per pass)".into(),
                analytic.map(|a| sci(a.growth_rate)).unwrap_or("-".into()),
            ],
            vec![
                "dominant wavelength (mm)".into(),
                sci(out.dominant_wavelength_m * 1e3),
            ],
            vec!["initial peak (µm)".into(), sci(out.initial_peak_m * 1e6)],
            vec!["final peak (µm)".into(), sci(out.final_peak_m * 1e6)],
            vec!["accel bias (relative)".into(), sci(err.relative_bias)],
        ],
    );
    Ok(())
}

/// Fig. 7a: the initial profile and profiles at intervals (from this run's snapshot
/// files, named by its own history, never by what else the folder holds), offset
/// vertically for legibility, over a 1 m excerpt after the analysis start.
fn profiles_chart(dir: &Path, sim: &Simulation, initial: &Profile) -> Result<Chart> {
    let files: Vec<PathBuf> = sim
        .history()
        .iter()
        .map(|s| snapshot_path(dir, s.wheelset_passes))
        .collect();
    let pick: Vec<PathBuf> = if files.len() <= 5 {
        files
    } else {
        (0..5)
            .map(|i| files[i * (files.len() - 1) / 4].clone())
            .collect()
    };
    let x0 = sim.analysis_start_m();
    let mut series = Vec::new();
    for (i, f) in pick.iter().enumerate() {
        let p = read_profile(f).with_context(|| format!("snapshot {}", f.display()))?;
        let label = f
            .file_stem()
            .map(|s| {
                s.to_string_lossy()
                    .trim_start_matches("profile_")
                    .trim_start_matches('0')
                    .to_string()
            })
            .unwrap_or_default();
        let label = if label.is_empty() { "0".into() } else { label };
        let pts = excerpt(&p, x0, 1.0, i as f64 * 0.0);
        series.push(Series::line(format!("{label} passes"), pts));
    }
    if series.is_empty() {
        series.push(Series::line("initial", excerpt(initial, x0, 1.0, 0.0)));
    }
    Ok(Chart {
        title: "Simulated profile evolution (Fig. 7a)".into(),
        x_label: "distance (m)".into(),
        y_label: "height (µm)".into(),
        series,
        x_log: false,
        y_log: false,
    })
}

fn excerpt(p: &Profile, from: f64, length: f64, offset_um: f64) -> Vec<(f64, f64)> {
    p.heights_m
        .iter()
        .enumerate()
        .map(|(i, h)| (p.distance_m(i), h * 1e6 + offset_um))
        .filter(|(x, _)| *x >= from && *x <= from + length)
        .collect()
}

/// Fig. 7b: peak amplitude against passes, with the exponential fit.
fn peak_chart(sim: &Simulation, dominant: f64) -> Chart {
    let hist = sim.history();
    let j = hist
        .last()
        .and_then(|s| s.spectrum.wavelengths_m.iter().position(|&l| l == dominant));
    let dom: Vec<(f64, f64)> = hist
        .iter()
        .filter_map(|s| j.map(|j| (s.wheelset_passes, s.spectrum.amplitudes_m[j] * 1e6)))
        .collect();
    let peak: Vec<(f64, f64)> = hist
        .iter()
        .map(|s| (s.wheelset_passes, s.peak().1 * 1e6))
        .collect();
    let mut series = vec![
        Series::points("largest FFT peak (30–300 mm)", peak),
        Series::line(
            format!("component at {:.1} mm", dominant * 1e3),
            dom.clone(),
        ),
    ];
    if let (Some(first), Some(g)) = (dom.first(), sim.outcome().ok().map(|o| o.peak_growth_rate)) {
        let fit: Vec<(f64, f64)> = dom
            .iter()
            .map(|(n, _)| (*n, first.1 * ((n - first.0) * g.ln_1p()).exp()))
            .collect();
        series.push(Series::dashed(format!("exponential, Gr = {g:.3e}"), fit));
    }
    Chart {
        title: "Corrugation peak growth (Fig. 7b)".into(),
        x_label: "wheelset passes".into(),
        y_label: "FFT peak amplitude (µm)".into(),
        series,
        x_log: false,
        y_log: true,
    }
}
