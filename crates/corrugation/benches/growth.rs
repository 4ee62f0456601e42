//! Benchmarks of the analytic model (issue 2 targets): one Gr evaluation of the case
//! study (≤ 50 µs), a 101-point compliance curve, a 10^4-point (σ, V̄) sweep (≤ 1 s
//! on 2 cores).

use corrugation::control::{compliance_curve, spread_scaled};
use corrugation::growth::WavelengthRange;
use corrugation::site::Site;
use corrugation::speed::SpeedDistribution;
use rayon::prelude::*;

fn main() {
    divan::main();
}

#[divan::bench]
fn growth_rate_case_study(bencher: divan::Bencher) {
    let site = Site::case_study();
    let (model, dist) = (site.model().unwrap().clone(), site.speed().unwrap().clone());
    bencher.bench(|| {
        model
            .growth_rate(divan::black_box(&dist), WavelengthRange::default())
            .unwrap()
    });
}

#[divan::bench]
fn growth_at_one_wavelength(bencher: divan::Bencher) {
    let site = Site::case_study();
    let (model, dist) = (site.model().unwrap().clone(), site.speed().unwrap().clone());
    bencher.bench(|| model.growth_at(divan::black_box(&dist), 0.1));
}

#[divan::bench(sample_count = 10)]
fn compliance_curve_101(bencher: divan::Bencher) {
    let site = Site::case_study();
    let (model, dist) = (site.model().unwrap().clone(), site.speed().unwrap().clone());
    let ctrl = spread_scaled(&dist, 2.0).unwrap();
    bencher
        .bench(|| compliance_curve(&model, &dist, &ctrl, 101, WavelengthRange::default()).unwrap());
}

#[divan::bench(sample_count = 5)]
fn sweep_sigma_mean_10k(bencher: divan::Bencher) {
    let site = Site::case_study();
    let model = site.model().unwrap().clone();
    bencher.bench(|| {
        (0..10_000)
            .into_par_iter()
            .map(|i| {
                let mean = (40.0 + 30.0 * (i / 100) as f64 / 99.0) / 3.6;
                let sd = (0.5 + 12.0 * (i % 100) as f64 / 99.0) / 3.6;
                let d = SpeedDistribution::normal(mean, sd).unwrap();
                model
                    .growth_rate(&d, WavelengthRange::default())
                    .unwrap()
                    .growth_rate
            })
            .sum::<f64>()
    });
}
