//! Benchmarks of the 2D time-domain model (issue targets in the comments).
//!
//! - `kernel_24m_1mm_one_mode`: one pass of the linear time-domain kernel, 24 m at
//!   1 mm, one mode; target ≥ 3e8 sample-mode updates per second on one core.
//! - `nine_months_time_domain`: an unaccelerated 9-month run at the case-study site
//!   (265,000 wheelset passes, 24 m at 1 mm); target ≤ 30 s on 2 cores.
//! - `nine_months_periodic`: the same with the periodic fast path.
//! - `replay_12m_two_modes_3000_passes`: the 2D replay of issue 13 (3000 passes of a
//!   12 m profile at 1 mm, two modes, speeds from the example log); target ≥ 3e8
//!   sample-mode updates per second (`benches/sim2d_replay_lfilter.py` is the same
//!   loop with scipy.signal.lfilter).
//!
//! Run: `cargo bench -p corrugation --bench sim2d`.

use corrugation::sim2d::kernel::{Hold, ModeStep};
use corrugation::sim2d::test_profile::SyntheticProfile;
use corrugation::sim2d::{Method, RunConfig, Simulation, SpeedSource};
use corrugation::site::Site;
use divan::counter::ItemsCount;
use divan::Bencher;

fn main() {
    divan::main();
}

const SAMPLES: usize = 24_000;
const NINE_MONTHS: u64 = 265_000;

#[divan::bench]
fn kernel_24m_1mm_one_mode(bencher: Bencher) {
    let profile = SyntheticProfile::case_study_like(1).generate().unwrap();
    let step = ModeStep::new(0.785, 850.0, 0.014, 0.001 / 15.19, Hold::FirstOrder);
    let mut z = profile.heights_m.clone();
    bencher
        .counter(ItemsCount::new(SAMPLES))
        .bench_local(|| step.pass_in_place(divan::black_box(&mut z), 2.4e-6));
}

fn nine_months(method: Method, passes: u64) -> f64 {
    let site = Site::case_study();
    let profile = SyntheticProfile::case_study_like(1).generate().unwrap();
    let speeds = SpeedSource::Random {
        distribution: site.speed().unwrap().clone(),
        seed: 1,
    };
    let config = RunConfig {
        passes,
        accel: 1.0,
        snapshot_every: 5_000,
        method,
        band_m: (0.03, 0.3),
    };
    let mut sim = Simulation::new(site.model().unwrap(), &profile, speeds, config).unwrap();
    sim.run(&|| false, &mut |_, _| {});
    sim.outcome().unwrap().peak_growth_rate
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn nine_months_time_domain() -> f64 {
    nine_months(Method::TimeDomain, NINE_MONTHS)
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn nine_months_periodic() -> f64 {
    nine_months(Method::Periodic, NINE_MONTHS)
}

/// The 2D replay of issue 13: 3000 passes of a 12 m profile at 1 mm with two modes
/// (the case-study mode and a second one, as the tests' two-mode model), speeds
/// replayed from a log (the example speed log's first 3000 speeds, in order). Counter:
/// sample-mode updates (12,000 samples × 2 modes × 3000 passes); target ≥ 3e8/s.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn replay_12m_two_modes_3000_passes(bencher: Bencher) {
    use corrugation::growth::{GrowthModel, Mode};
    let model = GrowthModel::new(
        2.4e-6,
        vec![
            Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
            Mode::new(1, 0.2, 1500.0, 0.03).unwrap(),
        ],
    )
    .unwrap();
    let profile = corrugation::sim2d::test_profile::SyntheticProfile {
        length_m: 12.0,
        ..SyntheticProfile::case_study_like(1)
    }
    .generate()
    .unwrap();
    let text = corrugation::field::examples::file("speeds.csv").unwrap();
    let log: Vec<f64> =
        corrugation::io::read_speed_log_from(text.as_bytes(), std::path::Path::new("speeds.csv"))
            .unwrap()
            .into_iter()
            .map(|kmh| kmh / 3.6)
            .collect();
    let config = RunConfig {
        passes: 3000,
        accel: 1.0,
        snapshot_every: 150,
        method: Method::TimeDomain,
        band_m: (0.03, 0.3),
    };
    let samples = profile.heights_m.len();
    bencher
        .counter(ItemsCount::new(samples * 2 * 3000))
        .bench_local(|| {
            let mut sim = Simulation::new(
                &model,
                &profile,
                SpeedSource::Log(log.clone()),
                config.clone(),
            )
            .unwrap();
            sim.run(&|| false, &mut |_, _| {});
            sim.done()
        });
}
