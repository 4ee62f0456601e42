//! Benchmarks of the analytic model (issue 2 targets): one Gr evaluation of the case
//! study (≤ 50 µs), a 101-point compliance curve, a 10^4-point (σ, V̄) sweep (≤ 1 s
//! on 2 cores); and (issue 12) one Gr of multi-peaked distributions: a two-normal
//! mixture under the Table 1 mode and a four-component mixture under two modes.

use corrugation::control::{compliance_curve, spread_scaled};
use corrugation::growth::{GrowthModel, Mode, WavelengthRange};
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

/// The issue-12 two-peak case: 50/50 N(48, 3) + N(61, 3.5) km/h, Table 1 mode.
#[divan::bench]
fn growth_rate_two_normal_mixture(bencher: divan::Bencher) {
    let model = Site::case_study().model().unwrap().clone();
    let n = |m: f64, s: f64| SpeedDistribution::normal(m / 3.6, s / 3.6).unwrap();
    let dist = SpeedDistribution::mixture(vec![(0.5, n(48.0, 3.0)), (0.5, n(61.0, 3.5))]).unwrap();
    bencher.bench(|| {
        model
            .growth_rate(divan::black_box(&dist), WavelengthRange::default())
            .unwrap()
    });
}

/// Four components (stopping to fast trains) under two modes.
#[divan::bench]
fn growth_rate_four_components_two_modes(bencher: divan::Bencher) {
    let model = GrowthModel::new(
        2.4e-6,
        vec![
            Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
            Mode::new(1, 0.5, 1400.0, 0.02).unwrap(),
        ],
    )
    .unwrap();
    let n = |m: f64, s: f64| SpeedDistribution::normal(m / 3.6, s / 3.6).unwrap();
    let dist = SpeedDistribution::mixture(vec![
        (0.3, n(32.0, 3.0)),
        (0.2, n(48.0, 2.5)),
        (0.3, n(66.0, 4.0)),
        (0.2, n(85.0, 3.0)),
    ])
    .unwrap();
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
