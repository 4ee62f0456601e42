//! `simulate-3d`: the 3D bogie-curving model (Sections 2.2, 4.2, 5; Figs. 10-12).
//! With no arguments: the paper's case (6 sets × 48 bogie passes at A = 1150 from a
//! 24 m section of the profile).
//!
//! `--out DIR` is the command's folder: a new run removes the files it writes there
//! (and stale temporaries) before it starts, and refuses while a checkpoint of an
//! unfinished run is there unless `--resume` or `--overwrite` says what to do with it.
//! The checkpoint (`checkpoint_3d.json`, checksummed) is written 2 s after the start,
//! then every `--checkpoint-every-s`, after every finished set and on Ctrl-C, and
//! removed when the run completes. The workflows are `corrugation::sim3d::request`,
//! `::driver`, `::study::SmallAmplitudeStudy` and `::diagnose::Diagnosis`.

use crate::common::{choice, emit, print_json, progress, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::contact::wheel_rail::TrackLayout;
use corrugation::sim3d::compare::run_pair;
use corrugation::sim3d::diagnose::Diagnosis;
use corrugation::sim3d::driver::RunControl3d;
use corrugation::sim3d::montecarlo::Estimator;
use corrugation::sim3d::request::Request3d;
use corrugation::sim3d::study::SmallAmplitudeStudy;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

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
    /// `fastest` (fastest-growing bin), `smoothed` (fastest growth of the spectrum
    /// averaged over ±3 % in wavelength: robust to the bin-to-bin scatter that the
    /// other rail's roughness adds) or `band` (growth of the line's energy over
    /// --band-mm, by default the final peak ± 1.5 %).
    #[arg(long, default_value = "band", value_parser = choice::<Estimator>())]
    pub estimator: Estimator,
    /// Band of wavelengths (mm) for `--estimator band` and `--compare`, e.g.
    /// `--band-mm 99.6,102.1`; inside 50-300 mm.
    #[arg(long, value_name = "LO,HI", value_parser = band_mm)]
    pub band_mm: Option<(f64, f64)>,
    /// Run at the spread and at twice it (paired sets: same seeds and profile) and
    /// compare them over one band fixed before either is read (--band-mm, or the
    /// first run's dominant wavelength ± 1.5 %): Gr(sd), Gr(2 sd), their ratio with a
    /// paired 95 % CI, a second estimator at the same place, and the paper's 1.63.
    /// With --out DIR: each run in DIR/sd and DIR/two_sd.
    #[arg(long, conflicts_with_all = ["small_amplitude", "diagnose", "resume"])]
    pub compare: bool,
    /// Start from a seeded broadband roughness (ISO 3095 limit − 3 dB) instead of a
    /// profile: the wavelength that grows is the model's own (`fastest_growth_*`).
    #[arg(long, value_name = "SEED", num_args = 0..=1, default_missing_value = "1", conflicts_with = "profile")]
    pub broadband: Option<u64>,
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
    /// Wheel profile (SIMPACK .prw or CSV y_mm,z_mm: from the taping line toward
    /// the flange, radius increase), read and placed as `wheel-rail` does; with
    /// --rail-profile it replaces the site's conicity, contact radii, flange angle
    /// and clearance and rail crown radius.
    #[arg(long, value_name = "FILE", requires = "rail_profile")]
    pub wheel_profile: Option<PathBuf>,
    /// Rail profile (SIMPACK .prr or CSV y_mm,z_mm: from the rail centre toward the
    /// gauge side, height), used with --wheel-profile.
    #[arg(long, value_name = "FILE", requires = "wheel_profile")]
    pub rail_profile: Option<PathBuf>,
    /// With the profiles: track gauge (mm) between the gauge points.
    #[arg(long, default_value_t = 1435.0, requires = "wheel_profile")]
    pub gauge_mm: f64,
    /// With the profiles: depth of the gauge point below the top of the rail (mm).
    #[arg(long, default_value_t = 14.0, requires = "wheel_profile")]
    pub gauge_height_mm: f64,
    /// With the profiles: distance between the flange backs (mm).
    #[arg(long, default_value_t = 1360.0, requires = "wheel_profile")]
    pub flange_back_mm: f64,
    /// With the profiles: flange back to the wheel profile's origin (mm).
    #[arg(long, default_value_t = 70.0, requires = "wheel_profile")]
    pub flange_back_offset_mm: f64,
    /// With the profiles: rail inclination toward the track centre (0.025 = 1:40;
    /// 0 for a profile drawn already inclined).
    #[arg(long, default_value_t = 0.025, requires = "wheel_profile")]
    pub rail_inclination: f64,
    /// Instead of the Monte Carlo: the small-amplitude growth spectrum of one bogie
    /// pass at the mean speed, 3D against the 2D model built from the same modal
    /// data, with the full contact and with the tangential coupling removed.
    #[arg(long)]
    pub small_amplitude: bool,
    /// Instead of the Monte Carlo: the sensitivity study over the paper's unstated
    /// choices (`corrugation::sensitivity`; deterministic, about 1 min CPU): a
    /// Markdown table (docs/model-3d.md), or JSON with --json.
    #[arg(long, conflicts_with_all = ["small_amplitude", "diagnose", "compare"])]
    pub study: bool,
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

/// `--band-mm LO,HI`: two wavelengths in mm (range checked by the library).
fn band_mm(text: &str) -> std::result::Result<(f64, f64), String> {
    let parts: Vec<&str> = text.split(',').collect();
    let [lo, hi] = parts.as_slice() else {
        return Err(format!("{text:?}: expected LO,HI in mm, e.g. 99.6,102.1"));
    };
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|e| format!("{t:?}: {e} (expected LO,HI in mm)"))
    };
    Ok((num(lo)?, num(hi)?))
}

impl Args {
    fn request(&self) -> Request3d {
        Request3d {
            sets: self.sets,
            bogie_passes_per_set: self.passes,
            accelerated_wear_factor: self.accel,
            seed: self.seed,
            sd_scale: self.sd_scale,
            time_step_s: self.dt_s,
            profile: self.profile.clone(),
            wear_calibration: self.wear_calibration,
            estimator: self.estimator,
            sleeper_passing: !self.no_sleeper_passing,
            flange_longitudinal_friction: !self.no_flange_longitudinal_friction,
            wheel_profile: self.wheel_profile.clone(),
            rail_profile: self.rail_profile.clone(),
            track: TrackLayout {
                gauge_m: self.gauge_mm * 1e-3,
                gauge_height_m: self.gauge_height_mm * 1e-3,
                flange_back_m: self.flange_back_mm * 1e-3,
                flange_back_offset_m: self.flange_back_offset_mm * 1e-3,
                rail_inclination: self.rail_inclination,
                ..TrackLayout::STANDARD
            },
            checkpoint_every_s: self.checkpoint_every_s,
            band_m: self.band_mm.map(|(lo, hi)| (lo * 1e-3, hi * 1e-3)),
            broadband_seed: self.broadband,
        }
    }
}

pub fn run(a: Args) -> Result<()> {
    let site = a.site.load()?;
    let request = a.request();
    if a.small_amplitude {
        let study =
            SmallAmplitudeStudy::run(&site, &request, a.out.as_deref(), a.resume, a.overwrite)?;
        if let Some(w) = study.averaged.warning() {
            eprintln!("warning: {w}");
        }
        return match a.output.json {
            true => print_json(&study.to_json()),
            false => crate::common::emit_text(&study.to_text()),
        };
    }
    if a.study {
        let rows = corrugation::sensitivity::run_study(&site)?;
        return match a.output.json {
            true => print_json(&serde_json::json!({ "variants": rows })),
            false => emit(&corrugation::sensitivity::markdown_table(&rows)),
        };
    }
    if a.diagnose {
        let (params, _) = request.calibrated_params(&site)?;
        let d = Diagnosis::run(&site, &params)?;
        return match a.output.json {
            true => print_json(&d.to_json()),
            false => crate::common::emit_text(&d.to_text()),
        };
    }
    if a.compare {
        return compare(&a, request, site);
    }
    let run = request.prepare(site)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    // The first Ctrl-C stops after the current passes; a second one (or one after the
    // run, while the outputs are written) exits at once. A second handler cannot be
    // installed in one process; ignore that case.
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let bar = progress(
        run.total_passes() as u64,
        a.output.quiet || a.output.json,
        "3D bogie passes",
    );
    let control = RunControl3d {
        resume: a.resume,
        overwrite: a.overwrite,
        stop_after: a.stop_after,
        cancel: &cancel,
        progress: &|done, _| bar.set_position(done as u64),
    };
    let result = run.execute(a.out.as_deref(), &control);
    bar.finish_and_clear();
    let done = result?;
    match a.output.json {
        true => print_json(&done.to_json()?),
        false => crate::common::emit_text(&done.to_text()),
    }
}

/// `--compare`: the paired σ and 2σ runs (`sim3d::compare::run_pair`).
fn compare(a: &Args, request: Request3d, site: corrugation::site::Site) -> Result<()> {
    let runs = request.prepare_pair(site)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let total = runs.iter().map(|r| r.total_passes()).sum::<usize>();
    let bar = progress(
        total as u64,
        a.output.quiet || a.output.json,
        "3D bogie passes",
    );
    let control = RunControl3d {
        resume: false,
        overwrite: a.overwrite,
        stop_after: a.stop_after,
        cancel: &cancel,
        progress: &|done, _| bar.set_position(done as u64),
    };
    let result = run_pair(&runs, a.out.as_deref(), &control, request.band_m);
    bar.finish_and_clear();
    let done = result?;
    match a.output.json {
        true => print_json(&done.to_json()?),
        false => {
            let mut text = done.sd.to_text();
            text.line("\nat twice the spread:");
            text.text(&done.two_sd.to_text());
            text.line("");
            text.text(&done.comparison.to_text());
            crate::common::emit_text(&text)
        }
    }
}
