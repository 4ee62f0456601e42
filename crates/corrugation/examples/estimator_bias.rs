//! Why the 3D Monte Carlo's single fastest bin misreads Gr(σ)/Gr(2σ), measured.
//!
//! Runs the case-study Monte Carlo (seeded 2 µm profile, high rail the low one
//! shifted by half its length, site calibration) at the measured and the doubled
//! speed spread, and sets beside it the linear speed-averaged growth of the same
//! 24 m profile (`sim3d::speed_average`, the same bins). Prints, per spread, the
//! single fastest bin, the smoothed estimator, the linear peak (raw and smoothed the
//! same way) and the rms bin-by-bin difference of the MC and linear spectra.
//!
//! cargo run --release -p corrugation --example estimator_bias -- [--flat-high] [--sleeper] [--sets N]
//!
//! `--flat-high` removes the high rail's roughness (the cross term), `--sleeper`
//! turns the sleeper-passing excitation on. About 1 min per run on 2 cores.

use corrugation::sim3d::integrate::RailProfiles;
use corrugation::sim3d::montecarlo::{
    aggregate_with, band_bins, run_monte_carlo, smooth_relative, three_bin_mean, Estimator,
    MonteCarlo, DOMINANT_BAND_M, SMOOTHING_HALF_WIDTH,
};
use corrugation::sim3d::params::Sim3dParams;
use corrugation::sim3d::speed_average::{speed_grid, SpeedGrid, Transfer};
use corrugation::sim3d::test_profile::seeded_profile;
use corrugation::speed::SpeedDistribution;
use std::sync::atomic::AtomicUsize;

/// Seed and rms of the case study's seeded profile (`sim3d::study::TEST_PROFILE_SEED`).
const SEED: u64 = 3;
const RMS_M: f64 = 2e-6;

fn peak(g: &[f64], wavelengths: &[f64]) -> (f64, f64) {
    let i = (0..g.len())
        .max_by(|&a, &b| g[a].total_cmp(&g[b]))
        .unwrap_or(0);
    (g[i], wavelengths[i] * 1e3)
}

fn main() -> corrugation::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let flat_high = args.iter().any(|a| a == "--flat-high");
    let sleeper = args.iter().any(|a| a == "--sleeper");
    let sets = args
        .iter()
        .position(|a| a == "--sets")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let p = Sim3dParams::case_study();
    let dx = 1e-3;
    let n = (p.model.profile_length / dx).round() as usize;
    let low = seeded_profile(n, dx, RMS_M, SEED).heights_m;
    let mut high = low.clone();
    high.rotate_left(n / 2);
    if flat_high {
        high.fill(0.0);
    }
    let initial = RailProfiles {
        spacing: dx,
        heights: [low.clone(), high],
    };
    let bins = band_bins(n, dx, DOMINANT_BAND_M);
    let wavelengths: Vec<f64> = bins.iter().map(|b| b.1).collect();
    let (mean, sd) = (54.7 / 3.6, 4.6 / 3.6);
    let speeds = speed_grid(mean - 8.0 * sd, mean + 8.0 * sd, 17)?;
    let calibrated = p.calibrated();
    let (dt, run_in) = (p.model.time_step, p.model.run_in);
    let grid = SpeedGrid::compute(&calibrated, &speeds, mean, &low, dx, &bins, dt, run_in)?;
    println!(
        "calibration {}, {sets} sets x 48 passes at A = 1150, flat high rail: {flat_high}, sleeper passing: {sleeper}",
        p.model.wear_calibration
    );
    for (name, scale) in [("sd", 1.0), ("2 sd", 2.0)] {
        let dist = SpeedDistribution::normal(mean, scale * sd)?;
        let mc = MonteCarlo {
            sets,
            passes: 48,
            accel: 1150.0,
            seed: 1,
            dt,
            run_in,
            wear_calibration: p.model.wear_calibration,
            sleeper_passing: sleeper,
        };
        let runs = run_monte_carlo(
            &p,
            &dist,
            &initial,
            &mc,
            vec![],
            &AtomicUsize::new(0),
            |_| {},
        )?;
        let fastest = aggregate_with(&runs, &initial, mc.accel, Estimator::FastestGrowth)?;
        let smoothed = aggregate_with(&runs, &initial, mc.accel, Estimator::SmoothedFastest)?;
        let linear = grid.average(&dist, Transfer::ThreeD).growth;
        let linear_3bin = three_bin_mean(&linear);
        let linear_smoothed = smooth_relative(&linear, &bins, SMOOTHING_HALF_WIDTH);
        let mc_3bin: Vec<f64> = fastest
            .mean_growth_spectrum
            .iter()
            .map(|g| g.exp_m1())
            .collect();
        let rms = (mc_3bin
            .iter()
            .zip(&linear_3bin)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / bins.len() as f64)
            .sqrt();
        let (lin, lin_at) = peak(&linear_3bin, &wavelengths);
        let (lin_s, lin_s_at) = peak(&linear_smoothed, &wavelengths);
        println!(
            "{name:>4}: fastest bin {:.3e} at {:.1} mm | smoothed {:.3e} +/- {:.2e} at {:.1} mm | linear {lin:.3e} at {lin_at:.1} mm, smoothed {lin_s:.3e} at {lin_s_at:.1} mm | MC - linear rms {rms:.2e}",
            fastest.growth_rate,
            fastest.dominant_wavelength_m * 1e3,
            smoothed.growth_rate,
            smoothed.growth_rate_ci95.unwrap_or(f64::NAN),
            smoothed.dominant_wavelength_m * 1e3,
        );
    }
    Ok(())
}
