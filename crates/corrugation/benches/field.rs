//! Field pipeline targets (issue 3):
//! - 1 km of profile at 1 mm (10^6 samples) through detrend + 30–300 mm band-pass +
//!   Hann FFT (whole record and 50 %-overlap segments) + third octaves ≤ 0.5 s;
//! - statistics + Silverman KDE of a 10^6-pass speed log ≤ 1 s.

use corrugation::field::speed_stats::SpeedLogStats;
use corrugation::field::{process_profile, ProfileOptions};
use corrugation::io::Profile;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

fn main() {
    divan::main();
}

fn km_profile() -> Profile {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
    let heights = (0..1_000_000)
        .map(|i| {
            let x = i as f64 * 1e-3;
            20e-6 * (std::f64::consts::TAU * x / 0.101).sin()
                + 1e-6 * rng.sample::<f64, _>(StandardNormal)
                + 1e-5 * x
        })
        .collect();
    Profile::new(0.0, 1e-3, heights).unwrap()
}

#[divan::bench(sample_count = 10)]
fn profile_pipeline_1e6_samples(bencher: divan::Bencher) {
    let p = km_profile();
    bencher.bench(|| process_profile(divan::black_box(&p), ProfileOptions::default()).unwrap());
}

#[divan::bench(sample_count = 10)]
fn speed_log_stats_kde_1e6_passes(bencher: divan::Bencher) {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(2);
    let speeds: Vec<f64> = (0..1_000_000)
        .map(|_| {
            let m = if rng.random::<f64>() < 0.5 {
                51.5
            } else {
                57.9
            };
            m + 3.305 * rng.sample::<f64, _>(StandardNormal)
        })
        .collect();
    bencher.bench(|| SpeedLogStats::of(divan::black_box(&speeds)).unwrap());
}
