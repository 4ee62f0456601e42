//! `simulate-3d`: the 3D bogie-curving model (Sections 2.2, 4.2, 5; Figs. 10-12).
//! With no arguments: the paper's case (6 sets × 48 bogie passes at A = 1150 from a
//! 24 m section of the profile).
//!
//! `--out DIR` is the command's folder: a new run removes the files it writes there
//! (and stale temporaries) before it starts, and refuses while a checkpoint of an
//! unfinished run is there unless `--resume` or `--overwrite` says what to do with it.
//! The checkpoint (`checkpoint_3d.json`, checksummed) is written 2 s after the start,
//! then every `--checkpoint-every-s`, after every finished set and on Ctrl-C, and
//! removed when the run completes.

use crate::common::{
    count, is_figure_of, print_json, print_table, progress, sci, write_text, CheckpointClock,
    OutputArg, OwnedOutputs, SiteArg,
};
use anyhow::{bail, Context, Result};
use corrugation::control::spread_scaled;
use corrugation::io::read_transverse_profile;
use corrugation::io::{read_profile, read_profile_from};
use corrugation::report::sim3d::{
    analytic_rate, growth_chart, impedance_ratio_chart, power_chart, small_amplitude_chart,
    small_amplitude_json, spectrum_chart, speed_averaged_chart,
};
use corrugation::sim3d::checkpoint::{checkpoint_text, fingerprint, parse_checkpoint};
use corrugation::sim3d::diagnose::{steady_state_report, SteadyStateReport};
use corrugation::sim3d::geometry::{profile_geometry, ProfileGeometry};
use corrugation::sim3d::integrate::RailProfiles;
use corrugation::sim3d::montecarlo::{
    aggregate_with, band_bins, run_monte_carlo_resumable, validate_resume, Estimator, MonteCarlo,
    MonteCarloResult, SetResult, SetState, DOMINANT_BAND_M,
};
use corrugation::sim3d::study::{
    rails_from_profile, seeded_rails, small_amplitude, speed_averaged, TEST_PROFILE_SEED,
};
use corrugation::sim3d::vehicle::Vehicle;
use corrugation::sim3d::Sim3dParams;
use corrugation::site::Site;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// The example 3-month profile (synthetic, examples/README.md), embedded in the
/// library: the default does not depend on the folder the tool runs in.
pub const EXAMPLE_PROFILE: &str = "profile_03_months.csv";

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Independent Monte Carlo sets (default: the site's `model_3d.sets`).
    #[arg(long, value_parser = crate::common::count_usize::<1, 100_000>)]
    pub sets: Option<usize>,
    /// Bogie passes per set (default: `model_3d.bogie_passes_per_set`).
    #[arg(long, value_parser = crate::common::count_usize::<2, 100_000_000>)]
    pub passes: Option<usize>,
    /// Accelerated wear factor (default: `model_3d.accelerated_wear_factor`).
    #[arg(long)]
    pub accel: Option<f64>,
    /// Seed of the pass speeds.
    #[arg(long, default_value_t = 1, value_parser = crate::common::count_u64::<0, { u64::MAX }>)]
    pub seed: u64,
    /// Scale of the speed distribution's spread about its mean (2 = Section 5).
    #[arg(long, default_value_t = 1.0)]
    pub sd_scale: f64,
    /// Integration step (s) (default: `model_3d.time_step_s`).
    #[arg(long)]
    pub dt_s: Option<f64>,
    /// Initial low-rail profile (CSV distance_m,height_um); the first
    /// `model_3d.profile_length_m` are used. Default: the synthetic 3-month example
    /// profile (examples/profile_03_months.csv, embedded in the binary).
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
    /// Multiplies the wear coefficient (tuning; the case study derives it, see there).
    /// Default: the site's `model_3d.wear_calibration_factor` (1 if absent).
    #[arg(long)]
    pub wear_calibration: Option<f64>,
    /// Output directory: figures, final profiles, per-set results, checkpoint.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Growth-rate bin: `peak` (final-spectrum peak, the paper's FFT-peak method),
    /// `fastest` (fastest-growing bin) or `smoothed` (fastest growth of the spectrum
    /// averaged over ±3 % in wavelength: robust to the bin-to-bin scatter that the
    /// other rail's roughness adds).
    #[arg(long, default_value = "peak", value_parser = ["peak", "fastest", "smoothed"])]
    pub estimator: String,
    /// Run on the bay-average track (no parametric sleeper-passing excitation), as the
    /// 2D model does.
    #[arg(long)]
    pub no_sleeper_passing: bool,
    /// Continue from DIR/checkpoint_3d.json (finished sets are not rerun, interrupted
    /// ones continue where they stopped).
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Start afresh although DIR holds the checkpoint of an unfinished run (it is
    /// discarded).
    #[arg(long)]
    pub overwrite: bool,
    /// Seconds between checkpoints (the first comes after 2 s, or this if shorter;
    /// one is also written after every finished set).
    #[arg(long, default_value_t = 30.0)]
    pub checkpoint_every_s: f64,
    /// Stop as if interrupted after this many bogie passes (for testing).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
    /// Transverse wheel profile (CSV y_mm,z_mm: from the taping line toward the
    /// flange, radius increase); with --rail-profile it replaces the site's conicity,
    /// contact radii, flange angle and clearance and rail crown radius.
    #[arg(long, value_name = "FILE", requires = "rail_profile")]
    pub wheel_profile: Option<PathBuf>,
    /// Transverse rail-head profile (CSV y_mm,z_mm: from the rail centre toward the
    /// gauge side, height), used with --wheel-profile.
    #[arg(long, value_name = "FILE", requires = "wheel_profile")]
    pub rail_profile: Option<PathBuf>,
    /// Instead of the Monte Carlo: the small-amplitude growth spectrum of one bogie
    /// pass at the mean speed, 3D against the 2D model built from the same modal
    /// data, with the full contact and with the tangential coupling removed.
    #[arg(long)]
    pub small_amplitude: bool,
    /// Instead of the Monte Carlo: the steady curving state at the mean speed, wheel
    /// by wheel (creepages, forces, contact damping, Fig. 16 ratio, frictional power
    /// split, steady wear per year), with the flange's longitudinal friction on and off.
    #[arg(long)]
    pub diagnose: bool,
    /// The flange contact slides laterally only (`model_3d.flange_longitudinal_friction
    /// = false`): no braking creep from the flange's larger rolling radius.
    #[arg(long)]
    pub no_flange_longitudinal_friction: bool,
    #[command(flatten)]
    pub output: OutputArg,
}

/// The site's 3D parameters, with the contact geometry from the transverse profiles
/// if they are given (and that geometry, for the outputs).
pub fn model_params(a: &Args, site: &Site) -> Result<(Sim3dParams, Option<ProfileGeometry>)> {
    let mut params = Sim3dParams::from_raw(&site.raw)
        .with_context(|| format!("{}: 3D model sections", site.source))?;
    if a.no_flange_longitudinal_friction {
        params.model.flange_longitudinal_friction = false;
    }
    let (Some(w), Some(r)) = (&a.wheel_profile, &a.rail_profile) else {
        return Ok((params, None));
    };
    let wheel = read_transverse_profile(w)
        .with_context(|| format!("cannot read wheel profile {}", w.display()))?;
    let rail = read_transverse_profile(r)
        .with_context(|| format!("cannot read rail profile {}", r.display()))?;
    let g = profile_geometry(&wheel, &rail)
        .with_context(|| format!("contact geometry of {} on {}", w.display(), r.display()))?;
    let params = params
        .with_profile_geometry(&g)
        .with_context(|| format!("contact geometry of {} on {}", w.display(), r.display()))?;
    Ok((params, Some(g)))
}

/// The files `simulate-3d` writes in `--out DIR` (Monte Carlo and small-amplitude).
fn outputs(dir: &Path) -> OwnedOutputs {
    OwnedOutputs {
        dir: dir.to_path_buf(),
        checkpoint: CHECKPOINT,
        owns: |name| {
            ["profile_final_set0.csv", "sets_3d.json"].contains(&name)
                || is_figure_of(
                    &[
                        "fig10_spectrum_3d",
                        "fig11_growth_3d",
                        "fig12_frictional_power",
                        "small_amplitude_3d_vs_2d",
                        "fig16_3d_contact_impedance_ratio",
                        "fig14_linear_growth_sd_2sd",
                    ],
                    name,
                )
        },
        sub: &[],
    }
}

/// Checkpoint file name in `--out DIR`.
const CHECKPOINT: &str = "checkpoint_3d.json";

/// Finished sets and unfinished set states of a checkpoint; refused if it is
/// damaged (checksum), of another run (fingerprint) or does not fit this run
/// (`validate_resume`).
fn read_checkpoint(
    path: &Path,
    fingerprint: &str,
    setup: &Setup,
    dist: &corrugation::speed::SpeedDistribution,
) -> Result<(Vec<SetResult>, Vec<SetState>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let (done, partial) = parse_checkpoint(&text, fingerprint)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    validate_resume(
        &setup.params,
        dist,
        &setup.initial,
        &setup.mc,
        &done,
        &partial,
    )
    .with_context(|| format!("{}: checkpoint does not fit this run", path.display()))?;
    Ok((done, partial))
}

/// Everything a run needs, resolved from the arguments and the site.
pub struct Setup {
    pub site: Site,
    pub params: Sim3dParams,
    pub geometry: Option<ProfileGeometry>,
    pub initial: RailProfiles,
    pub mc: MonteCarlo,
    pub sd_scale: f64,
    pub profile_source: String,
    pub estimator: Estimator,
}

/// The initial rails: the profile's first `length` metres on the low rail and the same
/// section shifted by half its length on the high rail (no high-rail measurement;
/// `corrugation::sim3d::study`).
pub fn initial_rails(profile: Option<&Path>, length: f64) -> Result<(RailProfiles, String)> {
    let chosen = match profile {
        Some(p) => Some((p, None)),
        None => default_profile(),
    };
    let (rails, source) = match chosen {
        Some((p, embedded)) => {
            let prof = match embedded {
                Some(text) => read_profile_from(text.as_bytes(), p),
                None => read_profile(p),
            }
            .with_context(|| format!("cannot read profile {}", p.display()))?;
            let n = ((length / prof.spacing_m).round() as usize).min(prof.heights_m.len());
            if (n as f64) * prof.spacing_m < 1.0 {
                bail!("{}: profile shorter than 1 m", p.display());
            }
            (
                rails_from_profile(&prof, length, &p.display().to_string())?,
                format!(
                    "{} (first {:.1} m, detrended, 20-500 mm)",
                    p.display(),
                    n as f64 * prof.spacing_m
                ),
            )
        }
        None => (
            seeded_rails(length),
            format!("seeded test profile (seed {TEST_PROFILE_SEED}, rms 2 um)"),
        ),
    };
    if band_bins(rails.len(), rails.spacing, DOMINANT_BAND_M).is_empty() {
        bail!(
            "{source}: no wavelength of the {:.0}-{:.0} mm growth band in {} samples at {} m spacing",
            DOMINANT_BAND_M.0 * 1e3,
            DOMINANT_BAND_M.1 * 1e3,
            rails.len(),
            rails.spacing
        );
    }
    Ok((rails, source))
}

/// The example 3-month profile embedded in the library: (name, text).
pub fn default_profile() -> Option<(&'static Path, Option<&'static str>)> {
    let text = corrugation::field::examples::file(EXAMPLE_PROFILE)?;
    Some((
        Path::new("examples/profile_03_months.csv (embedded)"),
        Some(text),
    ))
}

impl Setup {
    pub fn from_args(a: &Args) -> Result<Self> {
        let site = a.site.load()?;
        let (params, geometry) = model_params(a, &site)?;
        let m = &params.model;
        let mut mc = MonteCarlo {
            sets: a.sets.unwrap_or(m.sets),
            passes: a.passes.unwrap_or(m.bogie_passes_per_set),
            accel: a.accel.unwrap_or(m.accelerated_wear_factor),
            seed: a.seed,
            dt: a.dt_s.unwrap_or(m.time_step),
            run_in: m.run_in,
            wear_calibration: a.wear_calibration.unwrap_or(m.wear_calibration),
            sleeper_passing: !a.no_sleeper_passing,
        };
        if mc.sets == 0 || mc.passes < 2 {
            bail!("--sets must be ≥ 1 and --passes ≥ 2");
        }
        let ok = |v: f64, lo: f64, hi: f64| v.is_finite() && v > lo && v <= hi;
        if !ok(mc.accel, 0.0, f64::MAX) || !ok(mc.dt, 0.0, 1e-4) {
            bail!("--accel must be > 0 and --dt-s in (0, 1e-4]");
        }
        if !ok(mc.wear_calibration, 0.0, f64::MAX) {
            bail!("--wear-calibration must be > 0");
        }
        if !(a.sd_scale.is_finite() && a.sd_scale >= 0.0) {
            bail!("--sd-scale must be ≥ 0");
        }
        mc.dt = mc.dt.min(1e-4);
        spread_scaled(site.speed()?, a.sd_scale).context("--sd-scale")?;
        let (initial, profile_source) = initial_rails(a.profile.as_deref(), m.profile_length)?;
        let estimator = match a.estimator.as_str() {
            "fastest" => Estimator::FastestGrowth,
            "smoothed" => Estimator::SmoothedFastest,
            _ => Estimator::SpectralPeak,
        };
        Ok(Setup {
            geometry,
            estimator,
            site,
            params,
            initial,
            mc,
            sd_scale: a.sd_scale,
            profile_source,
        })
    }

    /// Runs (or resumes) the Monte Carlo; checkpoint in `out` if given (prepared by
    /// `OwnedOutputs::prepare`). Ctrl-C (or `stop_after` passes, for tests) stops
    /// every set after its current pass and writes the finished sets and the others'
    /// states; `--resume` continues them with the bits of an uninterrupted run.
    pub fn run(
        &self,
        out: Option<&Path>,
        resume: bool,
        quiet: bool,
        stop_after: Option<usize>,
        checkpoint_every_s: f64,
    ) -> Result<(Vec<SetResult>, MonteCarloResult)> {
        let dist = spread_scaled(self.site.speed()?, self.sd_scale)?;
        let fingerprint = self.fingerprint();
        let checkpoint = out.map(|d| d.join(CHECKPOINT));
        let (done, partial) = if resume {
            let path = checkpoint.as_ref().context("--resume needs --out DIR")?;
            read_checkpoint(path, &fingerprint, self, &dist)?
        } else {
            (vec![], vec![])
        };
        let total = (self.mc.sets * self.mc.passes) as u64;
        let bar = progress(total, quiet, "3D bogie passes");
        let already = done.len() * self.mc.passes + partial.iter().map(|p| p.done).sum::<usize>();
        let counter = AtomicUsize::new(already);
        // What a checkpoint holds, under one lock (one writer at a time).
        let saved = Mutex::new(Saved {
            sets: done.clone(),
            partial: partial.iter().map(|p| (p.set, p.clone())).collect(),
            clock: CheckpointClock::new(checkpoint_every_s, None)?,
            error: None,
        });
        let interrupted = std::sync::Arc::new(AtomicBool::new(false));
        {
            let flag = interrupted.clone();
            // The first Ctrl-C stops after the current passes; a second one (or one
            // after the run, while the outputs are written) exits at once. A second
            // handler cannot be installed in one process; ignore that case.
            let _ = ctrlc::set_handler(move || {
                if flag.swap(true, Ordering::SeqCst) {
                    std::process::exit(130);
                }
            });
        }
        let failed = AtomicBool::new(false);
        let stop_after = stop_after.unwrap_or(usize::MAX);
        let should_stop = || {
            interrupted.load(Ordering::SeqCst)
                || failed.load(Ordering::SeqCst)
                || counter.load(Ordering::SeqCst) >= stop_after
        };
        let write = |s: &mut Saved| {
            let Some(path) = &checkpoint else { return };
            let states: Vec<&SetState> = s.partial.values().collect();
            let result = checkpoint_text(&fingerprint, &s.sets, &states)
                .map_err(anyhow::Error::from)
                .and_then(|text| {
                    corrugation::io::atomic_write(path, text.as_bytes())
                        .with_context(|| format!("cannot write {}", path.display()))
                });
            if let Err(e) = result {
                s.error.get_or_insert(e);
                failed.store(true, Ordering::SeqCst);
            }
        };
        let lock = || saved.lock().unwrap_or_else(|e| e.into_inner());
        let ticking = AtomicBool::new(true);
        let (sets, unfinished) = std::thread::scope(|sc| -> Result<_> {
            let ticker = sc.spawn(|| {
                while ticking.load(Ordering::Relaxed) {
                    bar.set_position(counter.load(Ordering::Relaxed) as u64);
                    std::thread::sleep(std::time::Duration::from_millis(200));
                }
            });
            let res = run_monte_carlo_resumable(
                &self.params,
                &dist,
                &self.initial,
                &self.mc,
                (done, partial),
                &counter,
                |r| {
                    let mut s = lock();
                    s.sets.push(r.clone());
                    s.partial.remove(&r.set);
                    write(&mut s);
                },
                |state| {
                    let mut s = lock();
                    s.partial.insert(state.set, state.clone());
                    let passes = counter.load(Ordering::SeqCst) as u64;
                    if s.clock.due(passes) {
                        write(&mut s);
                    }
                },
                should_stop,
            );
            ticking.store(false, Ordering::Relaxed);
            let _ = ticker.join();
            Ok(res?)
        })?;
        bar.finish_and_clear();
        if let Some(e) = lock().error.take() {
            return Err(e);
        }
        if !unfinished.is_empty() {
            let passes = counter.load(Ordering::SeqCst);
            match &checkpoint {
                Some(path) => {
                    let text = checkpoint_text(
                        &fingerprint,
                        &sets,
                        &unfinished.iter().collect::<Vec<_>>(),
                    )?;
                    corrugation::io::atomic_write(path, text.as_bytes())
                        .with_context(|| format!("cannot write {}", path.display()))?;
                    bail!(
                        "interrupted after {passes} of {total} bogie passes; checkpoint written to {} — rerun with the same arguments and --resume",
                        path.display()
                    )
                }
                None => bail!(
                    "interrupted after {passes} of {total} bogie passes (no --out: nothing saved)"
                ),
            }
        }
        let agg = aggregate_with(&sets, &self.initial, self.mc.accel, self.estimator)?;
        Ok((sets, agg))
    }

    fn fingerprint(&self) -> String {
        fingerprint(
            &self.params,
            &self.mc,
            self.sd_scale,
            &self.initial,
            &self.site.source,
        )
    }
}

/// The checkpoint's contents while the sets run.
struct Saved {
    sets: Vec<SetResult>,
    partial: BTreeMap<usize, SetState>,
    clock: CheckpointClock,
    error: Option<anyhow::Error>,
}

fn run_small_amplitude(a: &Args) -> Result<()> {
    let site = a.site.load()?;
    let (mut params, geometry) = model_params(a, &site)?;
    if let Some(c) = a.wear_calibration {
        if !(c.is_finite() && c > 0.0) {
            bail!("--wear-calibration must be > 0");
        }
        params.model.wear_calibration = c;
    }
    if let Some(dt) = a.dt_s {
        if !(dt.is_finite() && dt > 0.0 && dt <= 1e-4) {
            bail!("--dt-s must be in (0, 1e-4]");
        }
        params.model.time_step = dt;
    }
    if a.resume {
        bail!("--resume continues a Monte Carlo run, not --small-amplitude");
    }
    if let Some(dir) = &a.out {
        outputs(dir).prepare(false, a.overwrite)?;
    }
    let r = small_amplitude(&site, &params)?;
    let averaged = speed_averaged(&site, &params)?;
    if let Some(dir) = &a.out {
        small_amplitude_chart(&r).write(&dir.join("small_amplitude_3d_vs_2d"))?;
        impedance_ratio_chart(&r[0]).write(&dir.join("fig16_3d_contact_impedance_ratio"))?;
        speed_averaged_chart(&averaged.models).write(&dir.join("fig14_linear_growth_sd_2sd"))?;
    }
    let out = small_amplitude_json(geometry.as_ref(), &r, &averaged);
    if let Some(w) = averaged.warning() {
        eprintln!("warning: {w}");
    }
    if a.output.json {
        return print_json(&out);
    }
    println!(
        "Small-amplitude growth per wheelset pass at {:.1} km/h (one bogie pass, bay-average track)",
        r[0].speed_m_s * 3.6
    );
    let row = |name: &str, k: &str| -> Vec<String> {
        let v = &out[k];
        vec![
            name.into(),
            format!(
                "{:.1}",
                v["peak_wavelength_3d_m"].as_f64().unwrap_or(f64::NAN) * 1e3
            ),
            sci(v["peak_growth_3d"].as_f64().unwrap_or(f64::NAN)),
            format!(
                "{:.1}",
                v["peak_wavelength_2d_m"].as_f64().unwrap_or(f64::NAN) * 1e3
            ),
            sci(v["peak_growth_2d"].as_f64().unwrap_or(f64::NAN)),
            format!(
                "{:.2}",
                v["shape_correlation_3d_2d"].as_f64().unwrap_or(f64::NAN)
            ),
            format!(
                "{:.1}",
                v["peak_wavelength_2d_lateral_m"]
                    .as_f64()
                    .unwrap_or(f64::NAN)
                    * 1e3
            ),
            sci(v["peak_growth_2d_lateral"].as_f64().unwrap_or(f64::NAN)),
            format!(
                "{:.2}",
                v["shape_correlation_3d_2d_lateral"]
                    .as_f64()
                    .unwrap_or(f64::NAN)
            ),
            format!(
                "{:.2}",
                v["shape_correlation_3d_2d_frozen"]
                    .as_f64()
                    .unwrap_or(f64::NAN)
            ),
        ]
    };
    print_table(
        &[
            "contact",
            "3D peak (mm)",
            "3D growth",
            "Eq.19 peak (mm)",
            "Eq.19 growth",
            "corr 3D",
            "Eq.18 peak (mm)",
            "Eq.18 growth",
            "corr 3D",
            "frozen corr 3D",
        ],
        &[row("site", "site_contact"), row("decoupled", "decoupled")],
    );
    println!("\nSpeed-averaged (Eq. 2 with each model's transfer)");
    let rows: Vec<Vec<String>> = averaged
        .models
        .iter()
        .map(|m| {
            vec![
                m.name().into(),
                sci(m.at_sd.growth_rate),
                format!("{:.1}", m.at_sd.dominant_wavelength_m * 1e3),
                sci(m.at_2sd.growth_rate),
                format!("{:.1}", m.at_2sd.dominant_wavelength_m * 1e3),
                format!("{:.2}", m.ratio()),
            ]
        })
        .collect();
    print_table(
        &["model", "Gr(sd)", "at (mm)", "Gr(2 sd)", "at (mm)", "ratio"],
        &rows,
    );
    println!("{}", averaged.grid_summary());
    Ok(())
}

/// The steady state at the site's mean speed (wear with the run's calibration).
pub fn steady_state(site: &Site, params: &Sim3dParams) -> Result<SteadyStateReport> {
    let veh = Vehicle::new(params, site.speed()?.mean())?;
    Ok(steady_state_report(&veh, site.wheelset_passes_per_year)?)
}

fn run_diagnose(a: &Args) -> Result<()> {
    let site = a.site.load()?;
    let (mut params, _) = model_params(a, &site)?;
    if let Some(c) = a.wear_calibration {
        if !(c.is_finite() && c > 0.0) {
            bail!("--wear-calibration must be > 0");
        }
        params.model.wear_calibration = c;
    }
    let r = steady_state(&site, &params)?;
    let mut other = params.clone();
    other.model.flange_longitudinal_friction = !params.model.flange_longitudinal_friction;
    let alt = steady_state(&site, &other)?;
    let share = |r: &SteadyStateReport| r.contacts[0].lateral_share.unwrap_or(f64::NAN);
    if a.output.json {
        return print_json(&json!({
            "steady_state": r,
            "flange_longitudinal_friction": params.model.flange_longitudinal_friction,
            "alternative_flange_treatment": {
                "flange_longitudinal_friction": other.model.flange_longitudinal_friction,
                "steady_state": alt,
            },
        }));
    }
    println!(
        "Steady curving at {:.1} km/h, R = {:.0} m ({}; flange longitudinal friction {})",
        r.speed_m_s * 3.6,
        r.curve_radius_m,
        site.name,
        if params.model.flange_longitudinal_friction {
            "on"
        } else {
            "off"
        }
    );
    println!(
        "angle of attack leading / trailing {:.2} / {:.2} mrad (rigid bogie: difference 2a/R = {:.2} mrad); lateral shift {:.2} / {:.2} mm (pure rolling needs {:.1} mm, flange clearance {:.1} mm)",
        r.attack_angle_rad[0] * 1e3,
        r.attack_angle_rad[1] * 1e3,
        r.rigid_bogie_attack_difference_rad * 1e3,
        r.lateral_shift_m[0] * 1e3,
        r.lateral_shift_m[1] * 1e3,
        r.pure_rolling_shift_m.unwrap_or(f64::INFINITY) * 1e3,
        r.flange_clearance_m * 1e3
    );
    let rows: Vec<Vec<String>> = r
        .contacts
        .iter()
        .map(|c| {
            vec![
                format!("{} {}", c.wheelset, c.rail),
                format!("{:.1}", c.normal_n * 1e-3),
                sci(c.creep_long),
                sci(c.creep_lat),
                format!("{:.2}", c.force_long_n * 1e-3),
                format!("{:.2}", c.force_lat_n * 1e-3),
                format!("{:.2}", c.friction_use),
                format!("{:.1}", c.flange_normal_n * 1e-3),
                sci(c.contact_damping_ns_per_m),
                sci(c.fig16_ratio_max),
                format!("{:.0}", c.power_long_w),
                format!("{:.0}", c.power_lat_w),
                format!("{:.0}", c.flange_power_w),
                c.lateral_share.map_or("-".into(), |x| format!("{x:.3}")),
                c.wear_mm_per_year.map_or("-".into(), sci),
            ]
        })
        .collect();
    print_table(
        &[
            "wheel",
            "N (kN)",
            "creep x",
            "creep y",
            "Fx (kN)",
            "Fy (kN)",
            "|F|/mu N",
            "flange N (kN)",
            "c_lat (Ns/m)",
            "max |Z_rail|/c",
            "P long (W)",
            "P lat (W)",
            "P flange (W)",
            "lat share",
            "wear (mm/yr)",
        ],
        &rows,
    );
    println!(
        "max lateral rail impedance in 30-300 mm: {} Ns/m (Eq. 19 needs the contact damping well above it)",
        sci(r.contacts[0].rail_impedance_max_ns_per_m)
    );
    println!(
        "leading low wheel lateral share: {:.3} with the flange's longitudinal friction {}, {:.3} with it {}",
        share(&r),
        if params.model.flange_longitudinal_friction { "on" } else { "off" },
        share(&alt),
        if other.model.flange_longitudinal_friction { "on" } else { "off" },
    );
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    if a.small_amplitude {
        return run_small_amplitude(&a);
    }
    if a.diagnose {
        return run_diagnose(&a);
    }
    let setup = Setup::from_args(&a)?;
    CheckpointClock::new(a.checkpoint_every_s, None)?;
    let owned = a.out.as_deref().map(outputs);
    match &owned {
        Some(o) => o.prepare(a.resume, a.overwrite)?,
        None if a.resume => bail!("--resume needs --out DIR"),
        None => {}
    }
    let quiet = a.output.quiet || a.output.json;
    let t0 = std::time::Instant::now();
    let (sets, agg) = setup
        .run(
            a.out.as_deref(),
            a.resume,
            quiet,
            a.stop_after,
            a.checkpoint_every_s,
        )
        .with_context(|| {
            format!(
                "simulate-3d of site {} on the profile {}",
                setup.site.source, setup.profile_source
            )
        })?;
    let seconds = t0.elapsed().as_secs_f64();
    let analytic = analytic_rate(&setup.site, setup.sd_scale);
    if let (Some(dir), Some(owned)) = (&a.out, &owned) {
        write_outputs(dir, &setup, &sets, &agg, analytic)?;
        let checkpoint = owned.checkpoint_path();
        if checkpoint.exists() {
            std::fs::remove_file(&checkpoint)
                .with_context(|| format!("cannot remove {}", checkpoint.display()))?;
        }
        owned.clear(false)?;
    }
    let passes = setup.mc.passes as f64;
    let wheelset_passes = passes * agg.wheelset_passes_per_bogie_pass;
    if a.output.json {
        let steady = steady_state(
            &setup.site,
            &setup
                .params
                .with_wear_calibration(setup.mc.wear_calibration),
        )?;
        return print_json(&json!({
            "steady_state": steady,
            "growth_rate": agg.growth_rate,
            "growth_rate_ci95": agg.growth_rate_ci95,
            "set_growth_rates": agg.set_growth_rates,
            "dominant_wavelength_m": agg.dominant_wavelength_m,
            "fastest_growth_wavelength_m": agg.fastest_growth_wavelength_m,
            "fastest_growth_rate": agg.fastest_growth_rate,
            "lateral_frictional_power_fraction": agg.lateral_frictional_power_fraction,
            "lateral_frictional_energy_fraction": agg.lateral_frictional_energy_fraction,
            "sets": setup.mc.sets,
            "bogie_passes_per_set": setup.mc.passes,
            "accelerated_wear_factor": setup.mc.accel,
            "wheelset_passes_represented": wheelset_passes,
            "sd_scale": setup.sd_scale,
            "time_step_s": setup.mc.dt,
            "wear_calibration": setup.mc.wear_calibration,
            "sleeper_passing": setup.mc.sleeper_passing,
            "estimator": a.estimator,
            "profile": setup.profile_source,
            "analytic_growth_rate": analytic,
            "contact_geometry": setup.geometry,
            "run_time_s": seconds,
        }));
    }
    println!("3D model, {} ({})", setup.site.name, setup.profile_source);
    if let Some(g) = &setup.geometry {
        println!(
            "contact geometry from the profiles: conicity {:.4}, tread radius {:+.2} mm, rail crown radius {:.1} mm, flange clearance {:.2} mm, flange angle {:.1} deg",
            g.conicity,
            g.rolling_radius_offset_m * 1e3,
            g.rail_crown_radius_m * 1e3,
            g.flange_clearance_m * 1e3,
            g.flange_angle_rad.to_degrees()
        );
    }
    print_table(
        &["quantity", "value"],
        &[
            vec![
                "growth rate Gr (per wheelset pass)".into(),
                sci(agg.growth_rate),
            ],
            vec![
                "95 % CI of the mean".into(),
                agg.growth_rate_ci95.map(sci).unwrap_or("-".into()),
            ],
            vec![
                "dominant wavelength (mm)".into(),
                sci(agg.dominant_wavelength_m * 1e3),
            ],
            vec![
                "lateral share of frictional power".into(),
                sci(agg.lateral_frictional_power_fraction),
            ],
            vec!["wheelset passes represented".into(), count(wheelset_passes)],
            vec![
                "analytic Gr, same distribution".into(),
                analytic.map(sci).unwrap_or("-".into()),
            ],
            vec!["run time (s)".into(), sci(seconds)],
        ],
    );
    Ok(())
}

fn write_outputs(
    dir: &Path,
    setup: &Setup,
    sets: &[SetResult],
    agg: &MonteCarloResult,
    analytic: Option<f64>,
) -> Result<()> {
    let dx = setup.initial.spacing;
    let mut csv = String::from("distance_m,low_height_um,high_height_um\n");
    for i in 0..sets[0].final_low.len() {
        csv.push_str(&format!(
            "{:.6},{:.6},{:.6}\n",
            i as f64 * dx,
            sets[0].final_low[i] * 1e6,
            sets[0].final_high[i] * 1e6
        ));
    }
    write_text(&dir.join("profile_final_set0.csv"), &csv)?;
    write_text(
        &dir.join("sets_3d.json"),
        &serde_json::to_string(
            &json!({"sets": sets.iter().map(|s| json!({"set": s.set, "speeds_kmh": s.speeds_kmh, "growth_rate": agg.set_growth_rates[s.set.min(agg.set_growth_rates.len()-1)], "steady_wear_low_m": s.steady_wear_low_m})).collect::<Vec<_>>()}),
        )?,
    )?;
    spectrum_chart(&setup.initial, sets).write(&dir.join("fig10_spectrum_3d"))?;
    let field = corrugation::reference::paper_value("field.growth_rate_fft");
    growth_chart(
        "Growth of the dominant wavelength (Fig. 11)",
        &[("measured sd".into(), sets, agg, analytic)],
        field,
    )
    .write(&dir.join("fig11_growth_3d"))?;
    power_chart(sets, dx).write(&dir.join("fig12_frictional_power"))?;
    Ok(())
}
