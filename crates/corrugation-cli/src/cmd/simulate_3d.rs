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
use corrugation::growth::WavelengthRange;
use corrugation::io::read_transverse_profile;
use corrugation::io::{read_profile, read_profile_from};
use corrugation::plot::{Chart, Series};
use corrugation::sim3d::diagnose::{steady_state_report, SteadyStateReport};
use corrugation::sim3d::geometry::{profile_geometry, ProfileGeometry};
use corrugation::sim3d::integrate::RailProfiles;
use corrugation::sim3d::linear::{small_amplitude_growth, SmallAmplitudeGrowth};
use corrugation::sim3d::montecarlo::{
    aggregate_with, band_bins, run_monte_carlo_resumable, validate_resume, windowed_spectrum,
    Estimator, MonteCarlo, MonteCarloResult, SetResult, SetState, DOMINANT_BAND_M,
};
use corrugation::sim3d::speed_average::{speed_grid, AveragedGrowth, SpeedGrid, Transfer};
use corrugation::sim3d::test_profile::{prepare_section, seeded_profile};
use corrugation::sim3d::vehicle::Vehicle;
use corrugation::sim3d::Sim3dParams;
use corrugation::site::Site;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Seed and rms of the seeded test profile used when no `--profile` is given.
pub const TEST_PROFILE_SEED: u64 = 3;
pub const TEST_PROFILE_RMS_M: f64 = 2e-6;
/// Band kept of a measured profile (m), see `prepare_section`.
pub const PROFILE_BAND_M: (f64, f64) = (0.02, 0.5);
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

/// 64-bit FNV-1a hash.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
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

/// Version of the checkpoint layout.
const CHECKPOINT_FORMAT: u64 = 2;

/// The checkpoint text: `{"checksum":"<FNV-1a of the payload text, 16 hex>","payload":P}`,
/// P = {format, fingerprint, sets, in_progress}. The sum is over P's exact bytes, so
/// the check does not depend on how a JSON parser reads numbers back.
fn checkpoint_text(fingerprint: &str, sets: &[SetResult], states: &[&SetState]) -> Result<String> {
    let payload = serde_json::to_string(&json!({
        "format": CHECKPOINT_FORMAT,
        "fingerprint": fingerprint,
        "sets": sets,
        "in_progress": states,
    }))?;
    Ok(format!(
        "{{\"checksum\":\"{:016x}\",\"payload\":{payload}}}",
        fnv1a(payload.as_bytes())
    ))
}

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
    let corrupt = || {
        anyhow::anyhow!(
            "{}: checkpoint is corrupt (checksum mismatch or truncated); rerun with --overwrite",
            path.display()
        )
    };
    let rest = text.strip_prefix("{\"checksum\":\"").ok_or_else(corrupt)?;
    let (sum, rest) = rest.split_at_checked(16).ok_or_else(corrupt)?;
    let payload = rest
        .strip_prefix("\",\"payload\":")
        .and_then(|p| p.strip_suffix('}'))
        .ok_or_else(corrupt)?;
    if format!("{:016x}", fnv1a(payload.as_bytes())) != sum {
        return Err(corrupt());
    }
    let v: serde_json::Value = serde_json::from_str(payload)
        .with_context(|| format!("{}: invalid checkpoint", path.display()))?;
    if v["format"] != json!(CHECKPOINT_FORMAT) {
        bail!("{}: checkpoint of another format version", path.display());
    }
    if v["fingerprint"] != json!(fingerprint) {
        bail!(
            "{}: checkpoint is of a different run (other options); resume with the same options or start afresh with --overwrite",
            path.display()
        );
    }
    let done: Vec<SetResult> = serde_json::from_value(v["sets"].clone())
        .with_context(|| format!("{}: invalid checkpoint sets", path.display()))?;
    let partial: Vec<SetState> = serde_json::from_value(v["in_progress"].clone())
        .with_context(|| format!("{}: invalid checkpoint set states", path.display()))?;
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
/// section shifted by half its length on the high rail (no high-rail measurement).
pub fn initial_rails(profile: Option<&Path>, length: f64) -> Result<(RailProfiles, String)> {
    let chosen = match profile {
        Some(p) => Some((p, None)),
        None => default_profile(),
    };
    let (spacing, low, source) = match chosen {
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
            let section = prepare_section(&prof.heights_m[..n], prof.spacing_m, PROFILE_BAND_M);
            (
                prof.spacing_m,
                section,
                format!(
                    "{} (first {:.1} m, detrended, 20-500 mm)",
                    p.display(),
                    n as f64 * prof.spacing_m
                ),
            )
        }
        None => {
            let n = (length / 1e-3).round() as usize;
            let prof = seeded_profile(n, 1e-3, TEST_PROFILE_RMS_M, TEST_PROFILE_SEED);
            (
                1e-3,
                prof.heights_m,
                format!("seeded test profile (seed {TEST_PROFILE_SEED}, rms 2 um)"),
            )
        }
    };
    if band_bins(low.len(), spacing, DOMINANT_BAND_M).is_empty() {
        bail!(
            "{source}: no wavelength of the {:.0}-{:.0} mm growth band in {} samples at {spacing} m spacing",
            DOMINANT_BAND_M.0 * 1e3,
            DOMINANT_BAND_M.1 * 1e3,
            low.len()
        );
    }
    let mut high = low.clone();
    high.rotate_left(low.len() / 2);
    Ok((
        RailProfiles {
            spacing,
            heights: [low, high],
        },
        source,
    ))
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
            let result = checkpoint_text(&fingerprint, &s.sets, &states).and_then(|text| {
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
        let h: f64 = self.initial.heights[0]
            .iter()
            .enumerate()
            .map(|(i, v)| v * (1.0 + (i % 97) as f64))
            .sum();
        // Every model parameter (a changed site file under the same path must not
        // resume): a fixed hash (FNV-1a, not std's, whose algorithm may change) of
        // their debug form.
        let params = fnv1a(format!("{:?}", self.params).as_bytes());
        format!(
            "sets={} passes={} accel={} seed={} dt={} cal={} sleepers={} sd_scale={} n={} dx={} h={:e} site={} params={params:x}",
            self.mc.sets,
            self.mc.passes,
            self.mc.accel,
            self.mc.seed,
            self.mc.dt,
            self.mc.wear_calibration,
            self.mc.sleeper_passing,
            self.sd_scale,
            self.initial.len(),
            self.initial.spacing,
            h,
            self.site.source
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

/// Peak friction of the "decoupled" small-amplitude case: small enough that the
/// saturated creep force μΔN no longer drives the lateral dynamics.
pub const DECOUPLED_FRICTION: f64 = 0.002;

/// Small-amplitude growth (3D and 2D from the same data) at the site's mean speed:
/// with the site's contact, and decoupled (friction 0.002, zero conicity), on the
/// test loop of `small_amplitude_loop`.
pub fn small_amplitude(site: &Site, params: &Sim3dParams) -> Result<[SmallAmplitudeGrowth; 2]> {
    let speed = site.speed()?.mean();
    let (low, dx, bins) = small_amplitude_loop();
    let run = |p: &Sim3dParams| -> Result<SmallAmplitudeGrowth> {
        let p = p.calibrated();
        let veh = Vehicle::new(&p, speed)?;
        Ok(small_amplitude_growth(
            &veh,
            &low,
            dx,
            &bins,
            p.model.time_step,
            p.model.run_in,
        )?)
    };
    let mut decoupled = params.clone();
    decoupled.model.peak_friction = DECOUPLED_FRICTION;
    decoupled.model.high_creep_friction = DECOUPLED_FRICTION / 2.0;
    decoupled.wheelset.conicity = 0.0;
    Ok([run(params)?, run(&decoupled)?])
}

/// The small-amplitude test loop: 6 m of 1 µm rms, 20-500 mm roughness at 1 mm
/// (linear: the Hertz penetration is ≈ 70 µm), and its 50-300 mm bins.
fn small_amplitude_loop() -> (Vec<f64>, f64, Vec<(usize, f64)>) {
    let l = corrugation::sim3d::linear::small_amplitude_loop();
    (l.heights_m, l.spacing_m, l.bins)
}

/// Speeds of the speed-averaged grid: over mean ± 4 sd of the doubled spread (the
/// hold beyond carries 6e-5 of its mass), 0.5 sd of the measured spread apart.
pub const SPEED_GRID_NODES: usize = 33;

/// Speed-averaged small-amplitude growth of one model at the measured and at twice
/// the measured spread.
pub struct SpeedAveraged {
    pub transfer: Transfer,
    pub at_sd: AveragedGrowth,
    pub at_2sd: AveragedGrowth,
}

impl SpeedAveraged {
    pub fn name(&self) -> &'static str {
        match self.transfer {
            Transfer::ThreeD => "3D",
            Transfer::Eq19 => "2D Eq. 19",
            Transfer::Eq18 => "2D Eq. 18",
        }
    }

    /// Gr(σ)/Gr(2σ): the paper's 1.63 (Section 5).
    pub fn ratio(&self) -> f64 {
        self.at_sd.growth_rate / self.at_2sd.growth_rate
    }
}

/// Above this probability of the doubled spread beyond the grid, the held end values
/// stand for enough of the distribution to be warned about.
pub const MASS_OUTSIDE_WARNING: f64 = 1e-3;

/// The three models' speed-averaged growth and the speed grid it came from.
pub struct SpeedAveragedRun {
    pub models: [SpeedAveraged; 3],
    /// Speeds of the grid (m/s); beyond them g is held at the end values.
    pub grid_m_s: (f64, f64),
    /// Grid speeds dropped (m/s) and why: no steady curving state there, or beyond
    /// such a speed.
    pub dropped: Vec<(f64, String)>,
    /// Probability of the doubled spread outside the grid.
    pub mass_outside_2sd: f64,
}

impl SpeedAveragedRun {
    /// The grid in one line: its speeds, what was dropped, the mass beyond it.
    pub fn grid_summary(&self) -> String {
        format!(
            "speed grid {:.1}-{:.1} km/h ({} speeds dropped: no steady curving state there or beyond); the doubled spread has {:.1e} of its mass beyond it (g held at the end values)",
            self.grid_m_s.0 * 3.6,
            self.grid_m_s.1 * 3.6,
            self.dropped.len(),
            self.mass_outside_2sd
        )
    }

    /// The summary as a warning when the grid was cut short enough to matter.
    pub fn warning(&self) -> Option<String> {
        (self.mass_outside_2sd > MASS_OUTSIDE_WARNING).then(|| self.grid_summary())
    }
}

/// Gr(σ) and Gr(2σ) of the linearised 3D model, Eq. 19 and Eq. 18: the small-amplitude
/// growth at each speed of a grid averaged over the site's distribution and over the
/// doubled one (Eq. 2 with each model's own transfer, `sim3d::speed_average`). The
/// deterministic counterpart of the Monte Carlo without sleeper passing.
pub fn speed_averaged(site: &Site, params: &Sim3dParams) -> Result<SpeedAveragedRun> {
    let existing = site.speed()?;
    let doubled = spread_scaled(existing, 2.0)?;
    let (mean, sd) = (doubled.mean(), doubled.sd().max(0.01 * doubled.mean()));
    let lo = (mean - 4.0 * sd).max(0.25 * mean);
    let speeds = speed_grid(lo, mean + 4.0 * sd, SPEED_GRID_NODES)?;
    let (low, dx, bins) = small_amplitude_loop();
    let p = params.calibrated();
    let (dt, run_in) = (p.model.time_step, p.model.run_in);
    let grid = SpeedGrid::compute(&p, &speeds, existing.mean(), &low, dx, &bins, dt, run_in)?;
    let models = [Transfer::ThreeD, Transfer::Eq19, Transfer::Eq18].map(|transfer| SpeedAveraged {
        transfer,
        at_sd: grid.average(existing, transfer),
        at_2sd: grid.average(&doubled, transfer),
    });
    let s = &grid.speeds_m_s;
    Ok(SpeedAveragedRun {
        models,
        grid_m_s: (s[0], s[s.len() - 1]),
        dropped: grid.dropped.clone(),
        mass_outside_2sd: grid.mass_outside(&doubled),
    })
}

/// Fig. 14 top from the linearised models: speed-averaged growth against wavelength
/// at σ and 2σ.
pub fn speed_averaged_chart(r: &[SpeedAveraged; 3]) -> Chart {
    let pts = |a: &AveragedGrowth| -> Vec<(f64, f64)> {
        a.wavelengths_m
            .iter()
            .zip(&a.growth)
            .map(|(l, g)| (l * 1e3, *g))
            .collect()
    };
    let mut series = Vec::new();
    for m in r.iter() {
        let style = |label: String, p| match m.transfer {
            Transfer::ThreeD => Series::line(label, p),
            _ => Series::dashed(label, p),
        };
        series.push(style(format!("{}, measured sd", m.name()), pts(&m.at_sd)));
        series.push(style(format!("{}, 2 x sd", m.name()), pts(&m.at_2sd)));
    }
    Chart {
        title: "Speed-averaged small-amplitude growth, 3D, Eq. 19 and Eq. 18 (Fig. 14 top, linear)"
            .into(),
        x_label: "wavelength (mm)".into(),
        y_label: "expected growth per wheelset pass (-)".into(),
        series,
        x_log: true,
        y_log: false,
    }
}

/// Growth against wavelength of the small-amplitude comparison, each case divided by
/// its 3D peak growth (the decoupled case wears ~300× less: low friction).
pub fn small_amplitude_chart(r: &[SmallAmplitudeGrowth; 2]) -> Chart {
    let pts = |g: &[f64], case: &SmallAmplitudeGrowth| -> Vec<(f64, f64)> {
        let peak = case.growth_3d[SmallAmplitudeGrowth::peak(&case.growth_3d)].abs();
        case.wavelengths_m
            .iter()
            .zip(g)
            .map(|(l, g)| (l * 1e3, g / peak))
            .collect()
    };
    let [full, dec] = r;
    Chart {
        title: format!(
            "Small-amplitude growth at {:.1} km/h: 3D vs 2D from the same modal data",
            full.speed_m_s * 3.6
        ),
        x_label: "wavelength (mm)".into(),
        y_label: "growth per wheelset pass / 3D peak growth (-)".into(),
        series: vec![
            Series::line("3D, site contact", pts(&full.growth_3d, full)),
            Series::dashed(
                "2D Eq. 19 (constant lateral force), site contact",
                pts(&full.growth_2d, full),
            ),
            Series::dashed(
                "2D frozen creepage, site contact",
                pts(&full.growth_2d_frozen, full),
            ),
            Series::dashed(
                "2D Eq. 18 (lateral path kept), site contact",
                pts(&full.growth_2d_lateral, full),
            ),
            Series::line(
                "3D, decoupled (mu 0.002, no conicity)",
                pts(&dec.growth_3d, dec),
            ),
            Series::dashed(
                "2D frozen creepage, decoupled",
                pts(&dec.growth_2d_frozen, dec),
            ),
        ],
        x_log: true,
        y_log: false,
    }
}

/// Fig. 16 at the 3D model's own leading low contact: lateral impedance (rail and
/// reduced wheelset, Eq. 16) over the contact damping, against frequency.
pub fn impedance_ratio_chart(r: &SmallAmplitudeGrowth) -> Chart {
    let pts: Vec<(f64, f64)> = r
        .wavelengths_m
        .iter()
        .zip(&r.impedance_ratio)
        .map(|(l, q)| (r.speed_m_s / l, *q))
        .collect();
    let (f0, f1) = pts.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    Chart {
        title: format!(
            "Fig. 16 at the 3D leading low contact (c = {:.3e} Ns/m), {:.1} km/h",
            r.contact_damping_ns_per_m,
            r.speed_m_s * 3.6
        ),
        x_label: "frequency (Hz)".into(),
        y_label: "|Z_l| / c (-)".into(),
        series: vec![
            Series::line("|Z_l|/c, Z_l = 1/(j w R_l)", pts),
            Series::dashed(
                "1 (the paper's Eq. 19 needs << 1)",
                vec![(f0, 1.0), (f1, 1.0)],
            ),
        ],
        x_log: false,
        y_log: false,
    }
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
    let summary = |g: &SmallAmplitudeGrowth| {
        let (i3, i2, i18, i_fr) = (
            SmallAmplitudeGrowth::peak(&g.growth_3d),
            SmallAmplitudeGrowth::peak(&g.growth_2d),
            SmallAmplitudeGrowth::peak(&g.growth_2d_lateral),
            SmallAmplitudeGrowth::peak(&g.growth_2d_frozen),
        );
        let corr = SmallAmplitudeGrowth::shape_correlation;
        json!({
            "peak_wavelength_3d_m": g.wavelengths_m[i3],
            "peak_growth_3d": g.growth_3d[i3],
            "peak_wavelength_2d_m": g.wavelengths_m[i2],
            "peak_growth_2d": g.growth_2d[i2],
            "peak_wavelength_2d_lateral_m": g.wavelengths_m[i18],
            "peak_growth_2d_lateral": g.growth_2d_lateral[i18],
            "shape_correlation_3d_2d": corr(&g.growth_3d, &g.growth_2d),
            "shape_correlation_3d_2d_lateral": corr(&g.growth_3d, &g.growth_2d_lateral),
            "peak_wavelength_2d_frozen_m": g.wavelengths_m[i_fr],
            "peak_growth_2d_frozen": g.growth_2d_frozen[i_fr],
            "shape_correlation_3d_2d_frozen": corr(&g.growth_3d, &g.growth_2d_frozen),
            "contact_damping_ns_per_m": g.contact_damping_ns_per_m,
            "wavelengths_m": g.wavelengths_m,
            "growth_3d": g.growth_3d,
            "growth_2d": g.growth_2d,
            "growth_2d_lateral": g.growth_2d_lateral,
            "growth_2d_frozen": g.growth_2d_frozen,
            "impedance_ratio": g.impedance_ratio,
            "load_sensitivity": g.load_sensitivity,
            "frozen_sensitivity": g.frozen_sensitivity,
            "steady_depth_m": g.steady_depth_m,
        })
    };
    let out = json!({
        "contact_geometry": geometry,
        "speed_m_s": r[0].speed_m_s,
        "site_contact": summary(&r[0]),
        "decoupled": summary(&r[1]),
        "speed_grid_kmh": [averaged.grid_m_s.0 * 3.6, averaged.grid_m_s.1 * 3.6],
        "speed_grid_dropped_kmh": averaged.dropped.iter().map(|d| d.0 * 3.6).collect::<Vec<_>>(),
        "speed_grid_dropped_reasons": averaged.dropped.iter().map(|d| d.1.clone()).collect::<Vec<_>>(),
        "speed_grid_mass_outside_2sd": averaged.mass_outside_2sd,
        "speed_averaged": averaged.models.iter().map(|m| json!({
            "model": m.name(),
            "growth_rate_sd": m.at_sd.growth_rate,
            "dominant_wavelength_sd_m": m.at_sd.dominant_wavelength_m,
            "growth_rate_2sd": m.at_2sd.growth_rate,
            "dominant_wavelength_2sd_m": m.at_2sd.dominant_wavelength_m,
            "ratio_sd_2sd": m.ratio(),
            "wavelengths_m": m.at_sd.wavelengths_m,
            "growth_sd": m.at_sd.growth,
            "growth_2sd": m.at_2sd.growth,
        })).collect::<Vec<_>>(),
    });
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
    Ok(steady_state_report(
        &veh,
        site.wheelset_passes_per_year.unwrap_or(f64::NAN),
    )?)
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
    let share = |r: &SteadyStateReport| r.contacts[0].lateral_share;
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
        r.pure_rolling_shift_m * 1e3,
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
                format!("{:.3}", c.lateral_share),
                sci(c.wear_mm_per_year),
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

/// The analytic (Eq. 23) growth rate of the site at the same speed distribution.
pub fn analytic_rate(site: &Site, sd_scale: f64) -> Option<f64> {
    let model = site.model().ok()?;
    let dist = spread_scaled(site.speed().ok()?, sd_scale).ok()?;
    model
        .growth_rate(&dist, WavelengthRange::default())
        .ok()
        .map(|g| g.growth_rate)
}

/// Mean and CI half-width over sets of ln|Z| at the dominant bin, per bogie pass.
pub fn growth_curve(sets: &[SetResult], bin: usize) -> Vec<(f64, f64)> {
    let n = sets.len() as f64;
    let passes = sets[0].log_amplitude.len();
    let t = if sets.len() > 1 {
        corrugation::sim3d::montecarlo::t975(sets.len() - 1)
    } else {
        0.0
    };
    (0..passes)
        .map(|k| {
            let v: Vec<f64> = sets
                .iter()
                .map(|s| (s.log_amplitude[k][bin] - s.log_amplitude[0][bin]).exp())
                .collect();
            let m = v.iter().sum::<f64>() / n;
            let sd = if sets.len() > 1 {
                (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            } else {
                0.0
            };
            (m, t * sd / n.sqrt())
        })
        .collect()
}

/// Fig. 11: growth of the dominant FFT peak (relative to its start) with CI, beside
/// the analytic model and the field fit.
pub fn growth_chart(
    title: &str,
    curves: &[(String, &[SetResult], &MonteCarloResult, Option<f64>)],
    field: Option<f64>,
) -> Chart {
    let mut series = Vec::new();
    let mut n_max: f64 = 0.0;
    // One colour per curve (mean, CI edges) and one per analytic line; two legend
    // entries per curve: the mean with its band, and the analytic rate.
    for (c_index, (label, sets, agg, analytic)) in curves.iter().enumerate() {
        let (mean_color, analytic_color) = (2 * c_index, 2 * c_index + 1);
        let per = agg.wheelset_passes_per_bogie_pass;
        let c = growth_curve(sets, agg.dominant_bin);
        let pts = |f: f64| -> Vec<(f64, f64)> {
            c.iter()
                .enumerate()
                .map(|(k, (m, ci))| (k as f64 * per, m + f * ci))
                .collect()
        };
        n_max = n_max.max((c.len() - 1) as f64 * per);
        let band = if sets.len() > 1 {
            ", dashed: 95 % CI"
        } else {
            ""
        };
        series.push(
            Series::line(
                format!("3D {label}, mean of {} sets{band}", sets.len()),
                pts(0.0),
            )
            .with_color(mean_color),
        );
        if sets.len() > 1 {
            for side in [1.0, -1.0] {
                series.push(Series::dashed("", pts(side)).with_color(mean_color));
            }
        }
        if let Some(g) = analytic {
            let pts: Vec<(f64, f64)> = (0..=50)
                .map(|i| {
                    let n = n_max * i as f64 / 50.0;
                    (n, (1.0 + g).powf(n))
                })
                .collect();
            series.push(
                Series::line(format!("analytic (Eq. 23) {label}, Gr = {}", sci(*g)), pts)
                    .with_color(analytic_color),
            );
        }
    }
    if let Some(g) = field {
        let pts: Vec<(f64, f64)> = (0..=50)
            .map(|i| {
                let n = n_max * i as f64 / 50.0;
                (n, (1.0 + g).powf(n))
            })
            .collect();
        series.push(
            Series::points(format!("field fit, Gr = {}", sci(g)), pts).with_color(2 * curves.len()),
        );
    }
    Chart {
        title: title.into(),
        x_label: "wheelset passes".into(),
        y_label: "dominant FFT peak / initial".into(),
        series,
        x_log: false,
        y_log: false,
    }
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

/// Fig. 10: spectrum of the simulated low-rail profile (mean over sets) and the initial one.
pub fn spectrum_chart(initial: &RailProfiles, sets: &[SetResult]) -> Chart {
    let n = initial.len();
    let length = initial.length();
    let s0 = windowed_spectrum(&initial.heights[0]);
    let mut mean = vec![0.0; s0.len()];
    for s in sets {
        for (m, v) in mean.iter_mut().zip(windowed_spectrum(&s.final_low)) {
            *m += v / sets.len() as f64;
        }
    }
    let pts = |s: &[f64]| -> Vec<(f64, f64)> {
        (1..n / 2)
            .map(|k| (length / k as f64 * 1e3, s[k] * 1e6))
            .filter(|p| p.0 >= 30.0 && p.0 <= 300.0)
            .collect()
    };
    Chart {
        title: "Spectrum of the simulated low-rail profile (Fig. 10)".into(),
        x_label: "wavelength (mm)".into(),
        y_label: "windowed FFT amplitude (µm)".into(),
        series: vec![
            Series::line("after the simulated passes (mean of sets)", pts(&mean)),
            Series::dashed("initial", pts(&s0)),
        ],
        x_log: true,
        y_log: false,
    }
}

/// Track length shown in Fig. 12: the last 4 m (about six sleeper bays), every
/// sample, so the sleeper period and the corrugation are both resolved.
const POWER_EXCERPT_M: f64 = 4.0;

/// Fig. 12: lateral and longitudinal frictional power of the leading low wheel.
pub fn power_chart(sets: &[SetResult], dx: f64) -> Chart {
    let s = &sets[0];
    let pts = |p: &[f64]| -> Vec<(f64, f64)> {
        let from = p
            .len()
            .saturating_sub((POWER_EXCERPT_M / dx).round() as usize);
        p.iter()
            .enumerate()
            .skip(from)
            .map(|(i, v)| (i as f64 * dx, v / 1e3))
            .collect()
    };
    Chart {
        title: format!(
            "Frictional power along the track, leading low wheel, last {POWER_EXCERPT_M} m (Fig. 12)"
        ),
        x_label: "track position (m)".into(),
        y_label: "frictional power (kW)".into(),
        series: vec![
            Series::line("lateral", pts(&s.power_lat_trace)),
            Series::line("longitudinal", pts(&s.power_long_trace)),
        ],
        x_log: false,
        y_log: false,
    }
}
