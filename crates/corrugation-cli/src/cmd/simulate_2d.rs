//! `simulate-2d`: the 2D time-domain corrugation model (Sections 2.1, 4.1,
//! Appendix A), the profile evolved pass by pass (`corrugation::sim2d::study`).
//! The output folder, its files and the checkpoint and resume rules: docs/formats.md.

use crate::common::{choice, emit, print_json, progress, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::sim2d::nonlinear::HertzContact;
use corrugation::sim2d::study::{prepare_files, Contact, Path2d, Request2d, RunControl};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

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
    /// Contact: linear (Eq. 20, Kb and Kc of the site) or hertz (Hertz force with loss
    /// of contact, wear from frictional power).
    #[arg(long, default_value = "linear", value_parser = choice::<Contact>())]
    pub contact: Contact,
    /// Linear model: time domain from rest at the profile start, or periodic (spectral
    /// multiplication by H(2πV/λ), exact for a periodic profile).
    #[arg(long, default_value = "time", value_parser = choice::<Path2d>())]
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

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let hertz = HertzContact {
        static_load_n: args.static_load_kn * 1e3,
        static_deflection_m: args.static_deflection_um * 1e-6,
        creep_coefficient: args.creep_coefficient,
    };
    let request = Request2d {
        passes: args.passes,
        accel: args.accel,
        seed: args.seed,
        sd_scale: args.sd_scale,
        snapshot_every: args.snapshot_every,
        contact: args.contact,
        path: args.path,
        hertz,
        band_m: (args.band_min_mm * 1e-3, args.band_max_mm * 1e-3),
        detrend: args.detrend,
        checkpoint_every_s: args.checkpoint_every_s,
        checkpoint_every_passes: args.checkpoint_every_passes,
    };
    let run = prepare_files(&site, &args.profile, args.speed_log.as_deref(), &request)?;
    let stop = Arc::new(AtomicBool::new(false));
    let handler_stop = stop.clone();
    // A second handler cannot be installed in one process; ignore that case.
    let _ = ctrlc::set_handler(move || handler_stop.store(true, Ordering::SeqCst));
    let quiet = args.output.quiet || args.output.json;
    let bar = progress(run.config.passes, quiet, "simulate-2d");
    let control = RunControl {
        resume: args.resume,
        overwrite: args.overwrite,
        stop_after: args.stop_after,
        stop: &|| stop.load(Ordering::SeqCst),
        progress: &|done| bar.set_position(done),
    };
    let result = run.execute(&args.out, &control);
    bar.finish_and_clear();
    let done = result?;
    match args.output.json {
        true => print_json(&done.summary),
        false => emit(done.text.as_str()),
    }
}
