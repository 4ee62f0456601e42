//! Monte Carlo of bogie passes (Section 4.2, Fig. 11): several independent, seeded
//! sets; in each, pass speeds are drawn from the site's distribution, every bogie
//! pass is simulated from its steady-curving state, and the worn low and high rail
//! profiles (scaled by the accelerated wear factor) are the input of the next pass.
//!
//! Pass-count convention (ERRATA.md: 48 × 1150 ≠ 73,600): one simulated bogie pass
//! has two wheelsets, each of whose wear is scaled by A, so it represents 2·A wheelset
//! passes; 48 bogie passes at A = 1150 are 110,400 wheelset passes. Growth rates are
//! per wheelset pass (as the field rate, Eq. 1).
//!
//! Growth rate of a set: at every wavelength bin of the windowed FFT of the low-rail
//! profile, the least-squares slope of ln|Z| against wheelset passes, averaged over 3
//! neighbouring bins; Gr = e^slope − 1 at the dominant bin (the peak of the mean
//! final spectrum in 50–300 mm, the paper's FFT-peak method). The 95 % CI is
//! t(0.975, n−1)·s/√n over sets.

use super::curving::{steady_curving_from, SETTLE_BAY_WEIGHT};
use super::integrate::{run_pass, RailProfiles};
use super::params::Sim3dParams;
use super::vehicle::Vehicle;
use super::wear::{apply_wear, worn_depth};
use crate::error::{Error, Result};
use crate::speed::SpeedDistribution;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Wavelength band searched for the dominant growth (m).
pub const DOMINANT_BAND_M: (f64, f64) = (0.05, 0.3);

/// Monte Carlo settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    pub sets: usize,
    pub passes: usize,
    pub accel: f64,
    pub seed: u64,
    pub dt: f64,
    pub run_in: f64,
    /// Multiplies the wear coefficient (1 = the site's value). The documented tuning
    /// of the case study (see `cmd/case_study/sim3d.rs`).
    pub wear_calibration: f64,
    /// Whether the track stiffness varies over the sleeper bay (the parametric
    /// excitation); `false` runs on the bay-average track, as the 2D model does.
    pub sleeper_passing: bool,
}

/// Result of one set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetResult {
    pub set: usize,
    pub speeds_kmh: Vec<f64>,
    /// ln|Z| of the low rail at the band's bins after 0..=passes bogie passes.
    pub log_amplitude: Vec<Vec<f64>>,
    /// Final profiles (m), [low, high].
    pub final_low: Vec<f64>,
    pub final_high: Vec<f64>,
    /// Lateral and longitudinal tread frictional energy of all passes, low+high (J).
    pub energy_lat: f64,
    pub energy_long: f64,
    /// rms of the leading low wheel's lateral / longitudinal power (last pass, W).
    pub rms_power_lat: f64,
    pub rms_power_long: f64,
    /// Leading low wheel's powers along the track, last pass (W), for Fig. 12.
    pub power_lat_trace: Vec<f64>,
    pub power_long_trace: Vec<f64>,
    /// Mean steady worn depth per bogie pass on the low rail (m, already × A).
    pub steady_wear_low_m: f64,
    pub steps: usize,
}

/// Aggregate of all sets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloResult {
    pub growth_rate: f64,
    pub growth_rate_ci95: Option<f64>,
    pub set_growth_rates: Vec<f64>,
    pub dominant_wavelength_m: f64,
    pub fastest_growth_wavelength_m: f64,
    pub fastest_growth_rate: f64,
    pub lateral_frictional_power_fraction: f64,
    pub lateral_frictional_energy_fraction: f64,
    pub wheelset_passes_per_bogie_pass: f64,
    /// Wavelengths of the band bins (m) and the mean growth per wheelset pass there.
    pub wavelengths_m: Vec<f64>,
    pub mean_growth_spectrum: Vec<f64>,
    pub dominant_bin: usize,
}

/// Bins of a record of n samples at spacing dx in the band: (bin index, wavelength).
pub fn band_bins(n: usize, dx: f64, band: (f64, f64)) -> Vec<(usize, f64)> {
    let length = n as f64 * dx;
    (1..n / 2)
        .map(|k| (k, length / k as f64))
        .filter(|&(_, l)| l >= band.0 && l <= band.1)
        .collect()
}

/// |FFT| of the Hann-windowed, mean-removed record at all bins (amplitude-normalised:
/// a sinusoid of amplitude A on a bin reads A).
pub fn windowed_spectrum(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos();
            (v - mean) * w
        })
        .collect();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut out = fft.make_output_vec();
    fft.process(&mut buf, &mut out)
        .expect("lengths from the planner");
    out.iter().map(|c| c.norm() * 4.0 / n as f64).collect()
}

/// Runs one set from the initial profiles.
pub fn run_set(
    params: &Sim3dParams,
    dist: &SpeedDistribution,
    initial: &RailProfiles,
    mc: &MonteCarlo,
    set: usize,
    progress: &AtomicUsize,
) -> Result<SetResult> {
    let mut rng =
        Pcg64Mcg::seed_from_u64(mc.seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(set as u64 + 1)));
    let speeds: Vec<f64> = (0..mc.passes)
        .map(|_| dist.sample(&mut rng).max(1.0))
        .collect();
    let bins = band_bins(initial.len(), initial.spacing, DOMINANT_BAND_M);
    let log_amp = |h: &[f64]| -> Vec<f64> {
        let s = windowed_spectrum(h);
        bins.iter().map(|&(k, _)| s[k].max(1e-300).ln()).collect()
    };
    let mut rails = initial.clone();
    let mut history = vec![log_amp(&rails.heights[0])];
    let (mut e_lat, mut e_long, mut wear_low, mut steps) = (0.0, 0.0, 0.0, 0);
    let mut last = None;
    let mut warm: Option<Vec<f64>> = None;
    for &v in &speeds {
        let mut p = params.clone();
        p.model.wear_coefficient *= mc.wear_calibration;
        let mut veh = Vehicle::new(&p, v)?;
        if !mc.sleeper_passing {
            veh.vertical.fixed_weight = Some(SETTLE_BAY_WEIGHT);
            veh.lateral.fixed_weight = Some(SETTLE_BAY_WEIGHT);
        }
        let steady = steady_curving_from(&veh, mc.dt, warm.as_deref())?;
        warm = Some(steady.state.clone());
        let pass = run_pass(&veh, &steady.state, &rails, mc.dt, mc.run_in)?;
        for s in 0..2 {
            let d = worn_depth(
                &pass.energy[s],
                rails.spacing,
                pass.semi_axes[s],
                p.model.wear_coefficient,
                params.model.rail_density,
                mc.accel,
            );
            let m = apply_wear(&mut rails.heights[s], &d);
            if s == 0 {
                wear_low += m;
            }
            e_lat += pass.energy_lat[s];
            e_long += pass.energy_long[s];
        }
        if rails
            .heights
            .iter()
            .flatten()
            .any(|h| !h.is_finite() || h.abs() > 0.05)
        {
            return Err(Error::Numerical(format!(
                "set {set}: the profile left the physical range (|h| > 50 mm); reduce --accel"
            )));
        }
        history.push(log_amp(&rails.heights[0]));
        steps += pass.steps;
        last = Some(pass);
        progress.fetch_add(1, Ordering::Relaxed);
    }
    let last = last.expect("passes ≥ 2");
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    Ok(SetResult {
        set,
        speeds_kmh: speeds.iter().map(|v| v * 3.6).collect(),
        log_amplitude: history,
        final_low: rails.heights[0].clone(),
        final_high: rails.heights[1].clone(),
        energy_lat: e_lat,
        energy_long: e_long,
        rms_power_lat: rms(&last.power_lat_lead_low),
        rms_power_long: rms(&last.power_long_lead_low),
        power_lat_trace: last.power_lat_lead_low,
        power_long_trace: last.power_long_lead_low,
        steady_wear_low_m: wear_low / mc.passes as f64,
        steps,
    })
}

/// Least-squares slope of y against x.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Per-bin growth per wheelset pass of a set (3-bin average of the log slopes).
pub fn set_growth_spectrum(r: &SetResult, wheelset_passes_per_pass: f64) -> Vec<f64> {
    let nb = r.log_amplitude[0].len();
    let x: Vec<f64> = (0..r.log_amplitude.len())
        .map(|k| k as f64 * wheelset_passes_per_pass)
        .collect();
    let raw: Vec<f64> = (0..nb)
        .map(|b| {
            let y: Vec<f64> = r.log_amplitude.iter().map(|h| h[b]).collect();
            slope(&x, &y)
        })
        .collect();
    (0..nb)
        .map(|b| {
            let lo = b.saturating_sub(1);
            let hi = (b + 1).min(nb - 1);
            raw[lo..=hi].iter().sum::<f64>() / (hi - lo + 1) as f64
        })
        .collect()
}

/// Student-t 97.5 % quantile for n − 1 degrees of freedom.
pub fn t975(dof: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    StudentsT::new(0.0, 1.0, dof as f64)
        .map(|t| t.inverse_cdf(0.975))
        .unwrap_or(f64::NAN)
}

/// Which bin's growth is the growth rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimator {
    /// The peak of the final spectrum (the paper's FFT-peak method; for a profile
    /// with an established corrugation).
    SpectralPeak,
    /// The fastest-growing bin (the model's own selection; for a featureless start).
    FastestGrowth,
}

/// Aggregates sets (in set order) with the spectral-peak estimator.
pub fn aggregate(
    sets: &[SetResult],
    initial: &RailProfiles,
    accel: f64,
) -> Result<MonteCarloResult> {
    aggregate_with(sets, initial, accel, Estimator::SpectralPeak)
}

/// Aggregates sets (in set order) with a chosen estimator.
pub fn aggregate_with(
    sets: &[SetResult],
    initial: &RailProfiles,
    accel: f64,
    estimator: Estimator,
) -> Result<MonteCarloResult> {
    if sets.is_empty() {
        return Err(Error::Numerical("no Monte Carlo sets".into()));
    }
    let per = 2.0 * accel;
    let bins = band_bins(initial.len(), initial.spacing, DOMINANT_BAND_M);
    let spectra: Vec<Vec<f64>> = sets.iter().map(|s| set_growth_spectrum(s, per)).collect();
    let nb = bins.len();
    let mean: Vec<f64> = (0..nb)
        .map(|b| spectra.iter().map(|s| s[b]).sum::<f64>() / sets.len() as f64)
        .collect();
    // Final-profile spectrum (mean amplitude over sets) in the band: its peak is the
    // dominant wavelength, whose growth is the growth rate (the paper's FFT-peak
    // method, Figs. 5 and 11). The fastest-growing bin is reported beside it: it can
    // be a bin of small initial amplitude where forced wear (e.g. sleeper-passing
    // harmonics, 685 mm / k) looks like fast growth.
    let n = sets.len() as f64;
    let mut amp = vec![0.0; nb];
    for s in sets {
        let sp = windowed_spectrum(&s.final_low);
        for (j, &(k, _)) in bins.iter().enumerate() {
            amp[j] += sp[k] / n;
        }
    }
    let dominant = (0..nb)
        .max_by(|&a, &b| amp[a].total_cmp(&amp[b]))
        .ok_or_else(|| Error::Numerical("profile too short for the 50-300 mm band".into()))?;
    let fastest = (0..nb)
        .max_by(|&a, &b| mean[a].total_cmp(&mean[b]))
        .unwrap_or(dominant);
    let dominant = match estimator {
        Estimator::SpectralPeak => dominant,
        Estimator::FastestGrowth => fastest,
    };
    let rates: Vec<f64> = spectra.iter().map(|s| s[dominant].exp_m1()).collect();
    let m = rates.iter().sum::<f64>() / n;
    let ci = if rates.len() > 1 {
        let var = rates.iter().map(|r| (r - m).powi(2)).sum::<f64>() / (n - 1.0);
        Some(t975(rates.len() - 1) * (var / n).sqrt())
    } else {
        None
    };
    let (pl, pg): (f64, f64) = sets.iter().fold((0.0, 0.0), |a, s| {
        (a.0 + s.rms_power_lat, a.1 + s.rms_power_long)
    });
    let (el, eg): (f64, f64) = sets
        .iter()
        .fold((0.0, 0.0), |a, s| (a.0 + s.energy_lat, a.1 + s.energy_long));
    Ok(MonteCarloResult {
        growth_rate: m,
        growth_rate_ci95: ci,
        set_growth_rates: rates,
        dominant_wavelength_m: bins[dominant].1,
        fastest_growth_wavelength_m: bins[fastest].1,
        fastest_growth_rate: mean[fastest].exp_m1(),
        lateral_frictional_power_fraction: pl / (pl + pg),
        lateral_frictional_energy_fraction: el / (el + eg),
        wheelset_passes_per_bogie_pass: per,
        wavelengths_m: bins.iter().map(|b| b.1).collect(),
        mean_growth_spectrum: mean,
        dominant_bin: dominant,
    })
}

/// Runs all sets not in `done` in parallel (each set is seeded by its index, so the
/// result does not depend on the thread count); `on_set` sees each finished set.
pub fn run_monte_carlo<F: Fn(&SetResult) + Sync>(
    params: &Sim3dParams,
    dist: &SpeedDistribution,
    initial: &RailProfiles,
    mc: &MonteCarlo,
    done: Vec<SetResult>,
    progress: &AtomicUsize,
    on_set: F,
) -> Result<Vec<SetResult>> {
    use rayon::prelude::*;
    let todo: Vec<usize> = (0..mc.sets)
        .filter(|s| !done.iter().any(|d| d.set == *s))
        .collect();
    let new: Vec<SetResult> = todo
        .par_iter()
        .map(|&s| {
            let r = run_set(params, dist, initial, mc, s, progress)?;
            on_set(&r);
            Ok(r)
        })
        .collect::<Result<Vec<_>>>()?;
    let mut all = done;
    all.extend(new);
    all.sort_by_key(|r| r.set);
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_slope_recovers_a_known_rate() {
        // Synthetic history: ln|Z| rising by ln(1+g) per wheelset pass.
        let g: f64 = 8.8e-6;
        let per = 2300.0;
        let r = SetResult {
            set: 0,
            speeds_kmh: vec![],
            log_amplitude: (0..10)
                .map(|k| vec![(k as f64 * per) * g.ln_1p(); 3])
                .collect(),
            final_low: vec![],
            final_high: vec![],
            energy_lat: 0.0,
            energy_long: 0.0,
            rms_power_lat: 0.0,
            rms_power_long: 0.0,
            power_lat_trace: vec![],
            power_long_trace: vec![],
            steady_wear_low_m: 0.0,
            steps: 0,
        };
        let s = set_growth_spectrum(&r, per);
        assert!((s[1].exp_m1() / g - 1.0).abs() < 1e-9);
    }

    #[test]
    fn windowed_spectrum_reads_the_amplitude_of_a_bin_sinusoid() {
        let n = 4096;
        let x: Vec<f64> = (0..n)
            .map(|i| 3e-6 * (std::f64::consts::TAU * 40.0 * i as f64 / n as f64).sin())
            .collect();
        let s = windowed_spectrum(&x);
        assert!((s[40] / 3e-6 - 1.0).abs() < 1e-9, "{}", s[40]);
        // t quantile for 5 dof (tables: 2.571).
        assert!((t975(5) - 2.5706).abs() < 1e-3);
    }
}
