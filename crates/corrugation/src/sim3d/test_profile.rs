//! A seeded test profile for when no measured profile is given: random phases, an
//! amplitude spectrum ∝ λ (roughness rising with wavelength) between 20 and 500 mm,
//! scaled to a given rms. Stands in for the 3-month profile until `examples/` has it.

use crate::io::Profile;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use realfft::RealFftPlanner;

/// Heights (m) of n samples at spacing dx, rms `rms_m`, periodic over n·dx.
pub fn seeded_profile(n: usize, dx: f64, rms_m: f64, seed: u64) -> Profile {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let length = n as f64 * dx;
    let mut planner = RealFftPlanner::<f64>::new();
    let ifft = planner.plan_fft_inverse(n);
    let mut spec = ifft.make_input_vec();
    for (k, c) in spec.iter_mut().enumerate() {
        let l = if k == 0 {
            f64::INFINITY
        } else {
            length / k as f64
        };
        let phase: f64 = rng.random::<f64>() * std::f64::consts::TAU;
        if (0.02..=0.5).contains(&l) && k < n / 2 {
            *c = num_complex::Complex64::from_polar(l, phase);
        } else {
            *c = num_complex::Complex64::new(0.0, 0.0);
        }
    }
    let mut h = ifft.make_output_vec();
    ifft.process(&mut spec, &mut h).expect("planner lengths");
    let rms = (h.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    let scale = if rms > 0.0 { rms_m / rms } else { 0.0 };
    Profile::new(0.0, dx, h.into_iter().map(|v| v * scale).collect()).expect("finite heights")
}
