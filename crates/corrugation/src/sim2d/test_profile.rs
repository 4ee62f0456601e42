//! A synthetic initial rail profile for tests, benchmarks and the case study until a
//! measured one is supplied: seeded broadband roughness plus one sinusoidal
//! component (e.g. the 100 mm corrugation seed of the case-study site).

use crate::error::{require_positive, Result};
use crate::io::Profile;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;
use realfft::RealFftPlanner;

/// Parameters of the synthetic profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticProfile {
    pub length_m: f64,
    pub spacing_m: f64,
    /// RMS of the broadband roughness (m) in 20–500 mm wavelengths, whose amplitude
    /// spectrum grows ∝ λ (longer waves are rougher, as on ground rail).
    pub roughness_rms_m: f64,
    /// Wavelength (m) and amplitude (m) of the added sinusoid.
    pub component_wavelength_m: f64,
    pub component_amplitude_m: f64,
    pub seed: u64,
}

impl SyntheticProfile {
    /// 24 m at 1 mm, 0.5 µm rms roughness, a 1 µm component at 100 mm.
    pub fn case_study_like(seed: u64) -> Self {
        SyntheticProfile {
            length_m: 24.0,
            spacing_m: 0.001,
            roughness_rms_m: 0.5e-6,
            component_wavelength_m: 0.1,
            component_amplitude_m: 1.0e-6,
            seed,
        }
    }

    pub fn generate(&self) -> Result<Profile> {
        require_positive("length_m", self.length_m)?;
        require_positive("spacing_m", self.spacing_m)?;
        let n = (self.length_m / self.spacing_m).round() as usize;
        let length = n as f64 * self.spacing_m;
        let mut rng = Pcg64::seed_from_u64(self.seed);
        let mut planner = RealFftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let mut bins = ifft.make_input_vec();
        for (j, b) in bins.iter_mut().enumerate().skip(1) {
            let l = length / j as f64;
            if (0.02..=0.5).contains(&l) && j < n / 2 {
                let (re, im): (f64, f64) = (
                    StandardNormal.sample(&mut rng),
                    StandardNormal.sample(&mut rng),
                );
                *b = num_complex::Complex64::new(re, im) * l;
            }
        }
        let mut rough = ifft.make_output_vec();
        ifft.process(&mut bins, &mut rough)
            .expect("buffer lengths come from the plan");
        let rms = (rough.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        let scale = if rms > 0.0 {
            self.roughness_rms_m / rms
        } else {
            0.0
        };
        let k = 2.0 * std::f64::consts::PI / self.component_wavelength_m;
        let heights = rough
            .iter()
            .enumerate()
            .map(|(i, r)| {
                r * scale + self.component_amplitude_m * (k * i as f64 * self.spacing_m).sin()
            })
            .collect();
        Profile::new(0.0, self.spacing_m, heights)
    }
}
