//! The dominant corrugation component of a profile and its growth over passes
//! (Eq. 1: the growth of the spectral peak, as in Fig. 5 and Fig. 7b).

use realfft::RealFftPlanner;

/// Amplitude spectrum of a profile in a wavelength band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSpectrum {
    /// Wavelengths of the bins (m), decreasing.
    pub wavelengths_m: Vec<f64>,
    /// Sinusoid amplitude of each bin (m), Hann-window corrected.
    pub amplitudes_m: Vec<f64>,
}

impl BandSpectrum {
    /// Hann-windowed amplitude spectrum of `heights` (spacing `dx`) in
    /// [`min_m`, `max_m`]; a sinusoid on a bin has its amplitude as the bin value.
    pub fn of(heights: &[f64], dx: f64, min_m: f64, max_m: f64) -> Self {
        let n = heights.len();
        let mean = heights.iter().sum::<f64>() / n as f64;
        let w = |k: usize| {
            let s = (std::f64::consts::PI * (k as f64 + 0.5) / n as f64).sin();
            s * s
        };
        let mut input: Vec<f64> = heights
            .iter()
            .enumerate()
            .map(|(k, h)| (h - mean) * w(k))
            .collect();
        let wsum: f64 = (0..n).map(w).sum();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out)
            .expect("buffer lengths come from the plan");
        let length = n as f64 * dx;
        let (mut wavelengths_m, mut amplitudes_m) = (Vec::new(), Vec::new());
        for (j, c) in out.iter().enumerate().skip(1) {
            let l = length / j as f64;
            if l >= min_m && l <= max_m {
                wavelengths_m.push(l);
                amplitudes_m.push(2.0 * c.norm() / wsum);
            }
        }
        BandSpectrum {
            wavelengths_m,
            amplitudes_m,
        }
    }

    /// Index of the largest amplitude (None for an empty band).
    pub fn peak_index(&self) -> Option<usize> {
        self.amplitudes_m
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i)
    }
}

/// Least-squares slope of ln(amplitude) against passes, as a growth per pass
/// e^slope − 1 (the exponential fit of Fig. 5 / Eq. 1). None with < 2 points.
pub fn fitted_growth_rate(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(_, a)| *a > 0.0)
        .map(|&(n, a)| (n, a.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let m = pts.len() as f64;
    let xm = pts.iter().map(|p| p.0).sum::<f64>() / m;
    let ym = pts.iter().map(|p| p.1).sum::<f64>() / m;
    let sxx: f64 = pts.iter().map(|p| (p.0 - xm).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - xm) * (p.1 - ym)).sum();
    if sxx <= 0.0 {
        return None;
    }
    Some((sxy / sxx).exp_m1())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sinusoid_on_a_bin_has_its_amplitude() {
        let (n, dx) = (4000, 0.001);
        let z: Vec<f64> = (0..n)
            .map(|k| 3e-6 * (2.0 * PI * k as f64 * dx / 0.1 + 0.3).sin() + 1e-5)
            .collect();
        let s = BandSpectrum::of(&z, dx, 0.03, 0.3);
        let i = s.peak_index().unwrap();
        assert!((s.wavelengths_m[i] - 0.1).abs() < 1e-12);
        // Hann leakage of an on-bin sinusoid is only to the two neighbours; the peak
        // bin keeps the amplitude to rounding.
        assert!((s.amplitudes_m[i] / 3e-6 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn fit_recovers_exponential() {
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|i| {
                (
                    i as f64 * 1000.0,
                    2e-6 * (1.0f64 + 9e-6).powf(i as f64 * 1000.0),
                )
            })
            .collect();
        let g = fitted_growth_rate(&pts).unwrap();
        assert!((g / 9e-6 - 1.0).abs() < 1e-9);
        assert!(fitted_growth_rate(&pts[..1]).is_none());
    }
}
