//! Synthetic "measured" receptances: a modal receptance sampled on a frequency grid
//! with seeded, documented noise. Used for the example files in
//! `examples/receptance/` and for the tests of the modal fit. They are synthetic —
//! not field measurements.

use super::{MeasuredReceptance, ModalReceptance};
use crate::error::{require_positive, Error, Result};
use num_complex::Complex64;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

/// Noise model of a synthetic receptance.
///
/// Each sample is R(ωᵢ)·(1 + σ(n₁ + j n₂)) with n₁, n₂ independent standard normal
/// draws from a PCG64 stream seeded with `seed`: a relative (multiplicative) complex
/// error of standard deviation σ in each of the real and imaginary parts, the error
/// model of a hammer test whose transfer estimate has a constant relative variance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    pub relative_sd: f64,
    pub seed: u64,
}

/// `n` linearly spaced frequencies from `f_min` to `f_max` (Hz), as from an FFT
/// analyser.
pub fn linear_grid(f_min: f64, f_max: f64, n: usize) -> Result<Vec<f64>> {
    require_positive("f_min_hz", f_min)?;
    require_positive("f_max_hz", f_max)?;
    if f_max <= f_min || n < 2 {
        return Err(Error::param(
            "f_max_hz",
            "needs f_max > f_min and at least 2 points",
        ));
    }
    Ok((0..n)
        .map(|i| f_min + (f_max - f_min) * i as f64 / (n - 1) as f64)
        .collect())
}

/// `modes` sampled on `frequencies_hz` with `noise` (see [`Noise`]).
pub fn noisy_receptance(
    modes: &ModalReceptance,
    frequencies_hz: &[f64],
    noise: Noise,
) -> Result<MeasuredReceptance> {
    crate::error::require_in_range("relative_sd", noise.relative_sd, 0.0, 1.0)?;
    let mut rng = Pcg64::seed_from_u64(noise.seed);
    let clean = modes.sample(frequencies_hz);
    let values = clean
        .receptance_m_per_n
        .iter()
        .map(|&r| {
            let n1: f64 = StandardNormal.sample(&mut rng);
            let n2: f64 = StandardNormal.sample(&mut rng);
            r * Complex64::new(1.0 + noise.relative_sd * n1, noise.relative_sd * n2)
        })
        .collect();
    MeasuredReceptance::new(clean.frequency_hz, values, "synthetic receptance")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{appendix_b, RailSet};

    #[test]
    fn noise_is_seeded_and_of_the_stated_size() {
        let modes = appendix_b(RailSet::LateralMidspan);
        let f = linear_grid(10.0, 2000.0, 4000).unwrap();
        let noise = Noise {
            relative_sd: 0.01,
            seed: 7,
        };
        let a = noisy_receptance(&modes, &f, noise).unwrap();
        let b = noisy_receptance(&modes, &f, noise).unwrap();
        assert_eq!(a, b);
        // Sample sd of the relative error; 4000 complex draws → 8000 values, so the
        // estimate of σ has a relative standard error 1/√(2·8000) ≈ 0.8 %; 5 % is > 6σ.
        let clean = modes.sample(&f);
        let rel: Vec<f64> = a
            .receptance_m_per_n
            .iter()
            .zip(&clean.receptance_m_per_n)
            .flat_map(|(m, c)| {
                let e = m / c - 1.0;
                [e.re, e.im]
            })
            .collect();
        let sd = (rel.iter().map(|x| x * x).sum::<f64>() / rel.len() as f64).sqrt();
        assert!((sd / 0.01 - 1.0).abs() < 0.05, "sd {sd}");
    }
}
