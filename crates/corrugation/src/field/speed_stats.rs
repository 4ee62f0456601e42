//! Speed-log statistics (Section 3, Fig. 6): n, mean, sample sd (n − 1), quantiles,
//! the Gaussian KDE that the models use as `distribution = "empirical"`, and the
//! normal fit the paper adopts (mean 54.7 km/h, sd 4.6 km/h).
//!
//! KDE bandwidth: Silverman's rule, h = 0.9·min(s, IQR/1.34)·n^(−1/5) (reused from
//! `speed::kde`, see there). Normal fit: the maximum-likelihood mean and, as the
//! paper reports a sample sd, the n − 1 standard deviation (the MLE differs by the
//! factor √((n−1)/n), 2e-5 relative at n = 25,874).

use crate::error::Result;
use crate::speed::kde::{quantile, silverman_bandwidth, SampleStats};
use crate::speed::{Empirical, SpeedDistribution};
use crate::units::{kmh_to_ms, ms_to_kmh};

/// Probabilities of the reported quantiles.
pub const QUANTILE_PROBABILITIES: [f64; 7] = [0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99];

/// Summary of a speed log (km/h at the boundary).
#[derive(Debug, Clone)]
pub struct SpeedLogStats {
    pub n: usize,
    pub mean_kmh: f64,
    /// Sample standard deviation (n − 1).
    pub sd_kmh: f64,
    pub min_kmh: f64,
    pub max_kmh: f64,
    /// (probability, speed km/h), type-7 quantiles.
    pub quantiles_kmh: Vec<(f64, f64)>,
    pub kde_bandwidth_kmh: f64,
    /// The KDE as a distribution (m/s inside, like every distribution).
    pub kde: Empirical,
    /// Normal fit (km/h).
    pub normal_mean_kmh: f64,
    pub normal_sd_kmh: f64,
}

impl SpeedLogStats {
    /// Statistics of `speeds_kmh` (finite, > 0, at least two).
    pub fn of(speeds_kmh: &[f64]) -> Result<Self> {
        let ms: Vec<f64> = speeds_kmh.iter().map(|&v| kmh_to_ms(v)).collect();
        let kde = Empirical::from_speeds(&ms)?;
        let stats = SampleStats::of(speeds_kmh)?;
        let mut sorted = speeds_kmh.to_vec();
        sorted.sort_unstable_by(f64::total_cmp);
        let quantiles_kmh = QUANTILE_PROBABILITIES
            .iter()
            .map(|&p| (p, quantile(&sorted, p)))
            .collect();
        debug_assert!(
            (silverman_bandwidth(&sorted, stats.sd) - ms_to_kmh(kde.bandwidth())).abs()
                < 1e-9 * stats.sd
        );
        Ok(SpeedLogStats {
            n: stats.n,
            mean_kmh: stats.mean,
            sd_kmh: stats.sd,
            min_kmh: stats.min,
            max_kmh: stats.max,
            quantiles_kmh,
            kde_bandwidth_kmh: ms_to_kmh(kde.bandwidth()),
            kde,
            normal_mean_kmh: stats.mean,
            normal_sd_kmh: stats.sd,
        })
    }

    /// KDE density per km/h at `v_kmh`.
    pub fn kde_density_per_kmh(&self, v_kmh: f64) -> f64 {
        self.kde.pdf(kmh_to_ms(v_kmh)) / 3.6
    }

    /// Normal-fit density per km/h at `v_kmh`.
    pub fn normal_density_per_kmh(&self, v_kmh: f64) -> f64 {
        let z = (v_kmh - self.normal_mean_kmh) / self.normal_sd_kmh;
        (-0.5 * z * z).exp() / (self.normal_sd_kmh * (2.0 * std::f64::consts::PI).sqrt())
    }

    /// The normal fit as a distribution for the models.
    pub fn normal_fit(&self) -> Result<SpeedDistribution> {
        SpeedDistribution::normal(
            kmh_to_ms(self.normal_mean_kmh),
            kmh_to_ms(self.normal_sd_kmh),
        )
    }

    /// The KDE as a distribution for the models.
    pub fn empirical(&self) -> SpeedDistribution {
        SpeedDistribution::Empirical(self.kde.clone())
    }
}

/// Histogram as a density per km/h: (bin centre, count / (n · width)) on bins of
/// `width_kmh` aligned to multiples of the width.
pub fn histogram(speeds_kmh: &[f64], width_kmh: f64) -> Vec<(f64, f64)> {
    if speeds_kmh.is_empty() || !(width_kmh > 0.0) {
        return Vec::new();
    }
    let (lo, hi) = speeds_kmh
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let first = (lo / width_kmh).floor() as i64;
    let bins = ((hi / width_kmh).floor() as i64 - first + 1).max(1) as usize;
    let mut counts = vec![0usize; bins];
    for &v in speeds_kmh {
        let i = ((v / width_kmh).floor() as i64 - first).clamp(0, bins as i64 - 1) as usize;
        counts[i] += 1;
    }
    let scale = 1.0 / (speeds_kmh.len() as f64 * width_kmh);
    counts
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            (
                (first + i as i64) as f64 * width_kmh + 0.5 * width_kmh,
                c as f64 * scale,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_small_log() {
        // 41..=49 km/h: mean 45, sd (n−1) = √7.5, median 45, quartiles 43 and 47.
        let v: Vec<f64> = (41..=49).map(|i| i as f64).collect();
        let s = SpeedLogStats::of(&v).unwrap();
        assert_eq!(s.n, 9);
        assert!((s.mean_kmh - 45.0).abs() < 1e-12);
        assert!((s.sd_kmh - 7.5f64.sqrt()).abs() < 1e-12);
        let q = |p: f64| s.quantiles_kmh.iter().find(|(pp, _)| *pp == p).unwrap().1;
        assert_eq!((q(0.25), q(0.5), q(0.75)), (43.0, 45.0, 47.0));
        // Silverman: 0.9·min(2.7386, 4/1.34)·9^(−0.2) = 1.5934 km/h.
        let h = 0.9 * 7.5f64.sqrt().min(4.0 / 1.34) * 9f64.powf(-0.2);
        assert!((s.kde_bandwidth_kmh - h).abs() < 1e-9);
        // Densities integrate to one (trapezoid on a fine grid over ±8 sd).
        let integral = |f: &dyn Fn(f64) -> f64| -> f64 {
            let (a, b, m) = (25.0, 65.0, 4000);
            let d = (b - a) / m as f64;
            (0..=m)
                .map(|i| f(a + i as f64 * d) * if i == 0 || i == m { 0.5 } else { 1.0 })
                .sum::<f64>()
                * d
        };
        // The tabulated KDE integrates to one to its interpolation accuracy (~1e-3).
        let kde_mass = integral(&|v| s.kde_density_per_kmh(v));
        assert!((kde_mass - 1.0).abs() < 2e-3, "{kde_mass}");
        assert!((integral(&|v| s.normal_density_per_kmh(v)) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn histogram_is_a_density() {
        let v = [50.0, 50.5, 51.2, 53.9];
        let h = histogram(&v, 1.0);
        assert_eq!(h.len(), 4);
        assert_eq!(h[0], (50.5, 0.5));
        let total: f64 = h.iter().map(|(_, d)| d * 1.0).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_speeds() {
        assert!(SpeedLogStats::of(&[50.0]).is_err());
        assert!(SpeedLogStats::of(&[50.0, -1.0]).is_err());
        assert!(SpeedLogStats::of(&[50.0, f64::NAN]).is_err());
    }
}
