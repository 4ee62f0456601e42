//! Fast path of the linear model for a periodic profile: per pass, multiply the
//! profile's spectrum by the per-pass transfer (Eq. 20, 25)
//!
//!   Z_{n+1}(λ_j) = [1 + A (H(2πV_n/λ_j) − 1)] Z_n(λ_j),   λ_j = L/j,
//!
//! which is exact when the profile repeats with period L (the wheel then sees a
//! stationary excitation, no start transient). On a measured, non-periodic profile it
//! agrees with the time-domain path away from the ends. `A` is the accelerated-wear
//! factor (A = 1: one simulated pass is one wheelset pass).

use crate::growth::GrowthModel;
use num_complex::Complex64;
use rayon::prelude::*;
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// The spectrum of a periodic profile, evolved pass by pass.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSpectrum {
    /// rFFT bins 0..=N/2 of the profile (unnormalised forward transform).
    pub bins: Vec<Complex64>,
    /// Number of samples N.
    pub samples: usize,
    /// Sample spacing Δx (m).
    pub spacing_m: f64,
}

/// Bins per parallel task: large enough that scheduling costs nothing, and a fixed
/// split, so results do not depend on the thread count (each bin is independent).
const CHUNK: usize = 2048;

impl PeriodicSpectrum {
    /// Forward rFFT of `heights` (m) at spacing `spacing_m`.
    pub fn from_heights(heights: &[f64], spacing_m: f64) -> Self {
        let n = heights.len();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut input = heights.to_vec();
        let mut bins = fft.make_output_vec();
        fft.process(&mut input, &mut bins)
            .expect("buffer lengths come from the plan");
        PeriodicSpectrum {
            bins,
            samples: n,
            spacing_m,
        }
    }

    /// Heights (m) by the inverse rFFT.
    pub fn heights(&self) -> Vec<f64> {
        let n = self.samples;
        let mut planner = RealFftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let mut bins = self.bins.clone();
        // The imaginary parts of the DC and (even N) Nyquist bins must be zero for the
        // inverse; they are, up to rounding of the multiplications by H.
        bins[0].im = 0.0;
        if n.is_multiple_of(2) {
            bins[n / 2].im = 0.0;
        }
        let mut out = ifft.make_output_vec();
        ifft.process(&mut bins, &mut out)
            .expect("buffer lengths come from the plan");
        let scale = 1.0 / n as f64;
        out.iter_mut().for_each(|v| *v *= scale);
        out
    }

    /// Wavenumber 2π/λ_j of bin j (rad/m).
    pub fn wavenumber(&self, j: usize) -> f64 {
        2.0 * PI * j as f64 / (self.samples as f64 * self.spacing_m)
    }

    /// One simulated pass at `speed` (m/s) standing for `accel` wheelset passes:
    /// each bin is multiplied by 1 + A·w, w = H − 1 = Kb (1 − Σᵢ Kcᵢ/Dᵢ),
    /// Dᵢ = 1 − S² + 2jζᵢS, S = Ω/ωᵢ (the same expression as
    /// [`GrowthModel::transfer`], in real arithmetic: 1/D = (a − jb)/(a² + b²)).
    pub fn pass(&mut self, model: &GrowthModel, speed: f64, accel: f64) {
        let k1 = self.wavenumber(1) * speed;
        let kb = model.kb;
        let modes: Vec<(f64, f64, f64)> = model
            .modes
            .iter()
            .map(|m| (m.kc, 1.0 / m.omega, 2.0 * m.zeta))
            .collect();
        self.bins
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| {
                for (i, b) in chunk.iter_mut().enumerate() {
                    let om = k1 * (c * CHUNK + i) as f64;
                    let (mut re, mut im) = (0.0, 0.0);
                    for &(kc, inv_omega, two_zeta) in &modes {
                        let s = om * inv_omega;
                        let (a, d) = (1.0 - s * s, two_zeta * s);
                        let scale = kc / (a * a + d * d);
                        re += a * scale;
                        im -= d * scale;
                    }
                    let factor = Complex64::new(1.0 + accel * kb * (1.0 - re), -accel * kb * im);
                    *b *= factor;
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::growth::Mode;

    #[test]
    fn round_trip_and_single_bin_growth() {
        let model =
            GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap();
        let n = 1000;
        let dx = 0.001;
        let j = 10; // 100 mm in a 1 m period
        let z: Vec<f64> = (0..n)
            .map(|k| (2.0 * PI * (j * k) as f64 / n as f64).sin() * 1e-6)
            .collect();
        let mut s = PeriodicSpectrum::from_heights(&z, dx);
        let back = s.heights();
        for (a, b) in z.iter().zip(&back) {
            assert!((a - b).abs() < 1e-20);
        }
        let v = 15.0;
        let before = s.bins[j];
        s.pass(&model, v, 1.0);
        // The bin is multiplied by H itself (phase included), to rounding.
        let ratio = s.bins[j] / before;
        let h_exact = model.transfer(2.0 * PI * v / 0.1);
        assert!((ratio - h_exact).norm() < 1e-14, "{ratio} vs {h_exact}");
        let h = model.transfer(2.0 * PI * v / 0.1);
        let after = s.heights();
        // z_{n+1} = Re(H) z + Im(H)·(quadrature component): a sinusoid scaled by |H|.
        let amp = |x: &[f64]| {
            let (mut c, mut q) = (0.0, 0.0);
            for (k, v) in x.iter().enumerate() {
                let ph = 2.0 * PI * (j * k) as f64 / n as f64;
                c += v * ph.sin();
                q += v * ph.cos();
            }
            (c * c + q * q).sqrt() * 2.0 / n as f64
        };
        let g = amp(&after) / amp(&z) - 1.0;
        // Spectral multiplication is exact; error only from rounding (~1e-16/1e-5).
        assert!((g / (h.norm() - 1.0) - 1.0).abs() < 1e-8, "{g}");
    }
}
