//! Field growth rate, Eq. (1): Gr = ‖Z_n / Z_{n−1}‖_∞ − 1, estimated as the paper
//! does (Fig. 5) by fitting an exponential to the amplitude at the dominant
//! wavelength against wheelset passes.
//!
//! Model: A(n) = A0·(1 + Gr)^n, so ln A = ln A0 + n·b with b = ln(1 + Gr). b is the
//! ordinary least-squares slope of ln A on n (log-linear fit, each measurement with
//! equal weight in log amplitude, i.e. equal relative error); Gr = e^b − 1. The 95 %
//! confidence interval is b ± t_{0.975, m−2}·se(b) (Student t, m measurements),
//! mapped through e^b − 1; it needs m ≥ 3.

use crate::error::{Error, Result};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// Result of the exponential fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// Growth per wheelset pass, Eq. (1).
    pub growth_rate: f64,
    /// 95 % confidence interval of Gr (None with two measurements).
    pub ci95: Option<(f64, f64)>,
    /// Fitted amplitude at n = 0 (same unit as the input amplitudes).
    pub initial_amplitude: f64,
    /// Slope b = ln(1 + Gr) per pass and its standard error.
    pub log_slope: f64,
    pub log_slope_se: Option<f64>,
    /// Coefficient of determination of the log-linear fit.
    pub r_squared: f64,
    pub measurements: usize,
}

impl GrowthFit {
    /// Fitted amplitude after `passes`.
    pub fn amplitude_at(&self, passes: f64) -> f64 {
        self.initial_amplitude * (self.log_slope * passes).exp()
    }

    /// Wheelset passes from the fitted amplitude at n = 0 to `limit` (same unit);
    /// None if the corrugation does not grow.
    pub fn passes_to(&self, limit: f64) -> Option<f64> {
        (self.log_slope > 0.0 && limit > 0.0)
            .then(|| (limit / self.initial_amplitude).ln() / self.log_slope)
    }

    /// Annual rate as the paper states it, Gr·n_year (Section 3: "compounding annual
    /// interest rate G_r n_year").
    pub fn annual_rate(&self, passes_per_year: f64) -> f64 {
        self.growth_rate * passes_per_year
    }

    /// Amplitude factor over a year of traffic, (1 + Gr)^n_year.
    pub fn annual_factor(&self, passes_per_year: f64) -> f64 {
        (self.log_slope * passes_per_year).exp()
    }
}

/// Fits A = A0·(1 + Gr)^n to (passes, amplitude) by log-linear least squares.
/// Amplitudes must be > 0; passes distinct; at least two points.
pub fn fit_exponential(passes: &[f64], amplitudes: &[f64]) -> Result<GrowthFit> {
    if passes.len() != amplitudes.len() || passes.len() < 2 {
        return Err(Error::param(
            "measurements",
            format!(
                "an exponential fit needs at least two measurements, got {}",
                passes.len()
            ),
        ));
    }
    if let Some(a) = amplitudes.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
        return Err(Error::param(
            "amplitude",
            format!("must be finite and > 0, got {}", crate::error::short(*a)),
        ));
    }
    let logs: Vec<f64> = amplitudes.iter().map(|a| a.ln()).collect();
    fit_log_linear(passes, &logs)
}

/// Fits ln A = ln A0 + b·n given ln A directly (e.g. from a level in dB:
/// ln A = L·ln 10 / 20).
pub fn fit_log_linear(passes: &[f64], log_amplitudes: &[f64]) -> Result<GrowthFit> {
    let m = passes.len();
    if m != log_amplitudes.len() || m < 2 {
        return Err(Error::param(
            "measurements",
            "an exponential fit needs at least two measurements",
        ));
    }
    let mf = m as f64;
    let n_mean = passes.iter().sum::<f64>() / mf;
    let y_mean = log_amplitudes.iter().sum::<f64>() / mf;
    let sxx: f64 = passes.iter().map(|n| (n - n_mean).powi(2)).sum();
    if !(sxx > 0.0) {
        return Err(Error::param(
            "wheelset_passes",
            "all measurements have the same number of passes",
        ));
    }
    let sxy: f64 = passes
        .iter()
        .zip(log_amplitudes)
        .map(|(n, y)| (n - n_mean) * (y - y_mean))
        .sum();
    let b = sxy / sxx;
    let a = y_mean - b * n_mean;
    let ss_res: f64 = passes
        .iter()
        .zip(log_amplitudes)
        .map(|(n, y)| (y - a - b * n).powi(2))
        .sum();
    let ss_tot: f64 = log_amplitudes.iter().map(|y| (y - y_mean).powi(2)).sum();
    let (se, ci95) = if m >= 3 {
        let se = (ss_res / (mf - 2.0) / sxx).sqrt();
        let t = StudentsT::new(0.0, 1.0, mf - 2.0)
            .map_err(|e| Error::Numerical(format!("Student t: {e}")))?
            .inverse_cdf(0.975);
        (
            Some(se),
            Some(((b - t * se).exp_m1(), (b + t * se).exp_m1())),
        )
    } else {
        (None, None)
    };
    Ok(GrowthFit {
        growth_rate: b.exp_m1(),
        ci95,
        initial_amplitude: a.exp(),
        log_slope: b,
        log_slope_se: se,
        r_squared: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
        measurements: m,
    })
}

/// ln A from a band level L in dB re r0: A ∝ 10^(L/20).
pub fn log_amplitude_from_db(level_db: f64) -> f64 {
    level_db * std::f64::consts::LN_10 / 20.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    const GR: f64 = 8.77e-6;
    const PASSES: [f64; 4] = [0.0, 88_250.0, 176_500.0, 264_750.0];

    #[test]
    fn exact_exponential_is_recovered() {
        let amps: Vec<f64> = PASSES.iter().map(|n| 6.0 * (1.0 + GR).powf(*n)).collect();
        let f = fit_exponential(&PASSES, &amps).unwrap();
        // Noise-free: only rounding of ln and sums (~1e-15 of ln A ≈ 4) → ≪ 1 %.
        assert!((f.growth_rate / GR - 1.0).abs() < 1e-6, "{}", f.growth_rate);
        assert!((f.initial_amplitude / 6.0 - 1.0).abs() < 1e-9);
        // The interval collapses onto the estimate (residuals are rounding only).
        let (lo, hi) = f.ci95.unwrap();
        assert!(hi - lo < 1e-9 * GR && lo <= f.growth_rate && f.growth_rate <= hi);
        // Passes from 6 to 100: ln(100/6)/ln(1 + Gr).
        let n = f.passes_to(100.0).unwrap();
        assert!((n / ((100.0f64 / 6.0).ln() / GR.ln_1p()) - 1.0).abs() < 1e-6);
        // Annual figures at 353,000 passes a year: Gr·n = 3.10 (the paper's 310 %).
        assert!((f.annual_rate(353_000.0) - 3.0958).abs() < 1e-3);
        assert!((f.annual_factor(353_000.0) - (GR.ln_1p() * 353_000.0).exp()).abs() < 1e-6);
    }

    #[test]
    fn noisy_growth_is_inside_the_ci_about_95_percent_of_the_time() {
        // 5 % log-normal amplitude noise, 8 measurements; 400 repetitions. The
        // coverage of an exact t interval is 95 %; with 400 trials its binomial sd is
        // 1.1 %, so [0.91, 0.99] is a ±3.6 sd band — a wrong (e.g. normal instead of t,
        // or sd instead of se) interval falls outside it.
        let passes: Vec<f64> = (0..8).map(|i| i as f64 * 40_000.0).collect();
        let noise = Normal::new(0.0, 0.05).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let mut inside = 0;
        for _ in 0..400 {
            let amps: Vec<f64> = passes
                .iter()
                .map(|n| 6.0 * (1.0 + GR).powf(*n) * f64::exp(noise.sample(&mut rng)))
                .collect();
            let f = fit_exponential(&passes, &amps).unwrap();
            let (lo, hi) = f.ci95.unwrap();
            if lo <= GR && GR <= hi {
                inside += 1;
            }
        }
        let coverage = inside as f64 / 400.0;
        assert!((0.91..=0.99).contains(&coverage), "coverage {coverage}");
    }

    #[test]
    fn level_in_db_fits_the_same_rate() {
        // L = 20 lg(A / 1 µm): fitting L via ln A = L ln10/20 is the amplitude fit.
        let levels: Vec<f64> = PASSES
            .iter()
            .map(|n| 20.0 * (4.0 * (1.0 + GR).powf(*n)).log10())
            .collect();
        let logs: Vec<f64> = levels.iter().map(|l| log_amplitude_from_db(*l)).collect();
        let f = fit_log_linear(&PASSES, &logs).unwrap();
        assert!((f.growth_rate / GR - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(fit_exponential(&[0.0], &[1.0]).is_err());
        assert!(fit_exponential(&[0.0, 1.0], &[1.0, 0.0]).is_err());
        assert!(fit_exponential(&[5.0, 5.0], &[1.0, 2.0]).is_err());
        assert!(fit_exponential(&[0.0, 1.0], &[1.0, 2.0])
            .unwrap()
            .ci95
            .is_none());
    }
}
