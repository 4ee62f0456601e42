//! Empirical pass-speed distribution: a Gaussian kernel density estimate (KDE) of a
//! speed log (Section 3, Fig. 6: "non-parametric density estimation").
//!
//! Bandwidth: Silverman's rule of thumb, h = 0.9 · min(s, IQR/1.34) · n^(−1/5)
//! (Silverman 1986, Eq. 3.31), robust to the two-peaked stopping/express mixture.
//! The density is tabulated on a uniform grid of spacing h/8 by linear binning and
//! discrete convolution with the Gaussian kernel (cut at ±6h, 2e-9 of its mass), then
//! evaluated by cubic Hermite interpolation. Against the exact KDE this is accurate to
//! about (Δ/h)²/24 ≈ 7e-4 relative in the density; it is a smoothing of the log, not
//! the log itself, so this is well inside the estimator's own uncertainty. Mass at
//! V ≤ 0 is removed and the rest renormalised, like every distribution here.

use super::quadrature;
use super::SpeedDistribution;
use crate::error::{Error, Result};
use rand::Rng;

/// Grid cells per bandwidth.
const CELLS_PER_BANDWIDTH: f64 = 8.0;
/// Kernel cut-off in bandwidths.
const KERNEL_HALF_WIDTH: f64 = 6.0;
/// Upper limit on the table size (memory and time stay bounded for odd logs).
const MAX_GRID: usize = 1 << 16;

/// Tabulated KDE of a speed log (m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Empirical {
    lo: f64,
    dx: f64,
    density: Vec<f64>,
    cdf: Vec<f64>,
    bandwidth: f64,
    moments: (f64, f64),
}

/// Sample statistics of a speed log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleStats {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub sd: f64,
    pub min: f64,
    pub max: f64,
}

impl SampleStats {
    /// Mean and sd by Welford's one-pass update (stable for 10^7 passes).
    pub fn of(data: &[f64]) -> Result<Self> {
        if data.len() < 2 {
            return Err(Error::param("speeds", "need at least two speeds"));
        }
        let (mut mean, mut m2) = (0.0, 0.0);
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, &v) in data.iter().enumerate() {
            let d = v - mean;
            mean += d / (i + 1) as f64;
            m2 += d * (v - mean);
            min = min.min(v);
            max = max.max(v);
        }
        Ok(SampleStats {
            n: data.len(),
            mean,
            sd: (m2 / (data.len() - 1) as f64).sqrt(),
            min,
            max,
        })
    }
}

/// Quantile by linear interpolation between order statistics (type 7, as R and numpy).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let i = h.floor() as usize;
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (h - i as f64) * (sorted[j] - sorted[i])
}

/// Silverman's rule-of-thumb bandwidth, h = 0.9·min(s, IQR/1.34)·n^(−1/5).
pub fn silverman_bandwidth(sorted: &[f64], sd: f64) -> f64 {
    let iqr = quantile(sorted, 0.75) - quantile(sorted, 0.25);
    let spread = if iqr > 0.0 { sd.min(iqr / 1.34) } else { sd };
    0.9 * spread * (sorted.len() as f64).powf(-0.2)
}

impl Empirical {
    /// KDE of `speeds` (m/s, all > 0 and finite) with Silverman's bandwidth.
    pub fn from_speeds(speeds: &[f64]) -> Result<Self> {
        if let Some(bad) = speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(Error::param(
                "speed_kmh",
                format!("speeds must be finite and > 0, found {bad}"),
            ));
        }
        let stats = SampleStats::of(speeds)?;
        let mut sorted = speeds.to_vec();
        sorted.sort_by(f64::total_cmp);
        let h = silverman_bandwidth(&sorted, stats.sd);
        if !(h > 0.0) {
            return Err(Error::param(
                "speed_kmh",
                "all speeds are equal: use distribution = \"constant\"",
            ));
        }
        Self::from_speeds_with_bandwidth(speeds, stats.min, stats.max, h)
    }

    /// KDE with a given bandwidth `h` (m/s).
    pub fn from_speeds_with_bandwidth(speeds: &[f64], min: f64, max: f64, h: f64) -> Result<Self> {
        let mut dx = h / CELLS_PER_BANDWIDTH;
        let span = max - min + 2.0 * KERNEL_HALF_WIDTH * h;
        if span / dx > MAX_GRID as f64 {
            dx = span / MAX_GRID as f64;
        }
        let lo = min - KERNEL_HALF_WIDTH * h;
        let n = (span / dx).ceil() as usize + 1;
        let mut counts = vec![0.0; n];
        for &v in speeds {
            let t = (v - lo) / dx;
            let i = (t.floor() as usize).min(n - 2);
            let frac = t - i as f64;
            counts[i] += 1.0 - frac;
            counts[i + 1] += frac;
        }
        let half = (KERNEL_HALF_WIDTH * h / dx).ceil() as isize;
        let kernel: Vec<f64> = (-half..=half)
            .map(|k| super::normal_pdf(k as f64 * dx / h) / h)
            .collect();
        let mut density = vec![0.0; n];
        for (i, &c) in counts.iter().enumerate() {
            if c == 0.0 {
                continue;
            }
            for (k, kv) in kernel.iter().enumerate() {
                let j = i as isize + k as isize - half;
                if j >= 0 && (j as usize) < n {
                    density[j as usize] += c * kv;
                }
            }
        }
        Self::from_table(lo, dx, density, h)
    }

    /// A distribution from a tabulated density (any normalisation) on the grid
    /// lo + i·dx; values at V ≤ 0 are dropped and the rest renormalised.
    pub fn from_table(lo: f64, dx: f64, mut density: Vec<f64>, bandwidth: f64) -> Result<Self> {
        for (i, d) in density.iter_mut().enumerate() {
            if lo + i as f64 * dx <= 0.0 || !d.is_finite() || *d < 0.0 {
                *d = 0.0;
            }
        }
        let mut e = Empirical {
            lo,
            dx,
            density,
            cdf: Vec::new(),
            bandwidth,
            moments: (0.0, 0.0),
        };
        let dist = SpeedDistribution::Empirical(e.clone());
        let total = quadrature::expect(&dist, &|_| 1.0, &[]);
        if !(total > 0.0) {
            return Err(Error::param(
                "speed_kmh",
                "empirical distribution has no mass at V > 0",
            ));
        }
        e.density.iter_mut().for_each(|d| *d /= total);
        let dist = SpeedDistribution::Empirical(e.clone());
        e.moments = (
            quadrature::expect(&dist, &|v| v, &[]),
            quadrature::expect(&dist, &|v| v * v, &[]),
        );
        let mut acc = 0.0;
        e.cdf = std::iter::once(0.0)
            .chain(e.density.windows(2).map(|w| {
                acc += 0.5 * (w[0] + w[1]) * dx;
                acc
            }))
            .collect();
        Ok(e)
    }

    /// Kernel bandwidth (m/s).
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }

    pub(crate) fn moments(&self) -> (f64, f64) {
        self.moments
    }

    /// Density at `v` by cubic Hermite (Catmull–Rom) interpolation of the table.
    pub fn pdf(&self, v: f64) -> f64 {
        let t = (v - self.lo) / self.dx;
        let n = self.density.len();
        if !(t >= 0.0) || t > (n - 1) as f64 {
            return 0.0;
        }
        let i = (t.floor() as usize).min(n - 2);
        let s = t - i as f64;
        let y = |k: isize| -> f64 {
            let j = i as isize + k;
            if j < 0 || j >= n as isize {
                0.0
            } else {
                self.density[j as usize]
            }
        };
        let (p0, p1, p2, p3) = (y(-1), y(0), y(1), y(2));
        let m1 = 0.5 * (p2 - p0);
        let m2 = 0.5 * (p3 - p1);
        let (s2, s3) = (s * s, s * s * s);
        let val = (2.0 * s3 - 3.0 * s2 + 1.0) * p1
            + (s3 - 2.0 * s2 + s) * m1
            + (-2.0 * s3 + 3.0 * s2) * p2
            + (s3 - s2) * m2;
        val.max(0.0)
    }

    /// Quadrature breakpoints: the support, every half bandwidth.
    pub(crate) fn breaks(&self, out: &mut Vec<f64>) {
        let hi = self.lo + (self.density.len() - 1) as f64 * self.dx;
        let lo = self.lo.max(0.0);
        let step = (0.5 * self.bandwidth).max(self.dx);
        let panels = ((hi - lo) / step).ceil().max(1.0) as usize;
        out.extend((0..=panels).map(|i| lo + (hi - lo) * i as f64 / panels as f64));
    }

    /// The table mapped by v ↦ c + s·(v − c).
    /// An error if no mass is left at V > 0.
    pub(crate) fn scaled_about(&self, centre: f64, scale: f64) -> Result<Self> {
        let lo = centre + scale * (self.lo - centre);
        Self::from_table(
            lo,
            self.dx * scale,
            self.density.clone(),
            self.bandwidth * scale,
        )
    }

    /// Inverse-cdf sampling on the table (linear interpolation of the cdf).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let total = *self.cdf.last().unwrap_or(&1.0);
        let u = rng.random::<f64>() * total;
        let i = self
            .cdf
            .partition_point(|&c| c <= u)
            .clamp(1, self.cdf.len() - 1);
        let (c0, c1) = (self.cdf[i - 1], self.cdf[i]);
        let frac = if c1 > c0 { (u - c0) / (c1 - c0) } else { 0.5 };
        (self.lo + (i as f64 - 1.0 + frac) * self.dx).max(f64::MIN_POSITIVE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn kde_of_normal_sample_matches_moments() {
        let d = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
        let xs: Vec<f64> = (0..20_000).map(|_| d.sample(&mut rng)).collect();
        let stats = SampleStats::of(&xs).unwrap();
        let e = Empirical::from_speeds(&xs).unwrap();
        let ed = SpeedDistribution::Empirical(e.clone());
        // KDE mean equals the sample mean (symmetric kernel, linear binning keeps it).
        assert!((ed.mean() - stats.mean).abs() < 1e-6 * stats.mean);
        // KDE variance = s²·(n−1)/n + h² exactly for a Gaussian kernel.
        let n = xs.len() as f64;
        let var = stats.sd.powi(2) * (n - 1.0) / n + e.bandwidth().powi(2);
        assert!(
            (ed.sd().powi(2) - var).abs() < 1e-4 * var,
            "{} vs {var}",
            ed.sd().powi(2)
        );
    }

    #[test]
    fn scaling_a_kde_about_its_mean_scales_its_sd() {
        let d = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let xs: Vec<f64> = (0..5_000).map(|_| d.sample(&mut rng)).collect();
        let e = SpeedDistribution::Empirical(Empirical::from_speeds(&xs).unwrap());
        let s = e.scaled_about(e.mean(), 2.0).unwrap();
        // An affine map of the table: mean kept, sd doubled (to quadrature accuracy).
        assert!((s.mean() - e.mean()).abs() < 1e-9 * e.mean());
        assert!((s.sd() / e.sd() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn silverman_rule_value() {
        // n = 32, sd = 1, IQR large → h = 0.9 · 32^(−0.2) = 0.45.
        let sorted: Vec<f64> = (0..32).map(|i| i as f64).collect();
        let h = silverman_bandwidth(&sorted, 1.0);
        assert!((h - 0.45).abs() < 1e-12);
    }

    #[test]
    fn quantile_type7() {
        let s = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&s, 0.5), 2.5);
        assert_eq!(quantile(&s, 0.0), 1.0);
        assert_eq!(quantile(&s, 1.0), 4.0);
    }
}
