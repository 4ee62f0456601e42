//! Error estimate of accelerated wear (`--accel A`): one simulated pass stands for A
//! wheelset passes, z ← z + A (H − 1) z instead of z ← H^A z.
//!
//! For one component of wavelength λ the exact expected log growth per wheelset pass
//! is E[ln|H|]; the accelerated run gives E[ln|1 + A(H − 1)|]/A. Their difference is
//! the bias (≈ −(A − 1)/2 · E[Re((H − 1)²)] to second order). Independently, only
//! N/A speeds are drawn for N wheelset passes, so the sampling spread of the growth
//! estimate grows by √A: sd ≈ √(A Var[ln|H|] / N).

use super::SpeedSource;
use crate::growth::GrowthModel;
use crate::speed::Feature;
use std::f64::consts::PI;

/// Relative errors of the growth rate at one wavelength.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AccelError {
    /// (accelerated − exact)/exact expected growth per wheelset pass.
    pub relative_bias: f64,
    /// Standard deviation of the endpoint growth estimate over N wheelset passes,
    /// relative to the expected growth.
    pub relative_sampling_sd: f64,
}

/// E[f(V)] over the speed source (quadrature for a distribution, the log mean for a
/// log).
pub fn expect_over(
    model: &GrowthModel,
    speeds: &SpeedSource,
    wavelength: f64,
    f: &dyn Fn(f64) -> f64,
) -> f64 {
    match speeds {
        SpeedSource::Random { distribution, .. } => {
            let features: Vec<Feature> = model
                .modes
                .iter()
                .map(|m| {
                    let at = wavelength * m.omega / (2.0 * PI);
                    Feature {
                        at,
                        width: m.zeta * at,
                    }
                })
                .collect();
            distribution.expect(f, &features)
        }
        SpeedSource::Log(v) => v.iter().map(|&s| f(s)).sum::<f64>() / v.len() as f64,
    }
}

/// The estimate for `accel` at `wavelength` over `wheelset_passes`.
pub fn accel_error(
    model: &GrowthModel,
    speeds: &SpeedSource,
    wavelength: f64,
    accel: f64,
    wheelset_passes: f64,
) -> AccelError {
    let k = 2.0 * PI / wavelength;
    let ln_h = |v: f64| model.ln_abs_transfer(k * v);
    let ln_acc = |v: f64| {
        let w = model.transfer(k * v) - 1.0;
        0.5 * (2.0 * accel * w.re + accel * accel * w.norm_sqr()).ln_1p() / accel
    };
    let exact = expect_over(model, speeds, wavelength, &ln_h);
    let accelerated = expect_over(model, speeds, wavelength, &ln_acc);
    let second = expect_over(model, speeds, wavelength, &|v| ln_h(v).powi(2));
    let var = (second - exact * exact).max(0.0);
    AccelError {
        relative_bias: accelerated.exp_m1() / exact.exp_m1() - 1.0,
        relative_sampling_sd: (accel * var / wheelset_passes).sqrt() / exact.abs(),
    }
}
