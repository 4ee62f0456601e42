//! Refinement of a sampled maximum of E[ln|H|] to the peak of the growth spectrum
//! (Eq. 3): Newton's method on the slope, with the slope and the curvature of
//! E[ln|H|] in u = ln λ computed in the same quadrature pass as the value; Brent's
//! methods as the safeguard.

use super::spectrum::Spectrum;
use super::{reciprocal, GrowthModel};
use crate::speed::quadrature::{self, Accuracy, Additive};
use crate::speed::SpeedDistribution;
use num_complex::Complex64;
use std::f64::consts::PI;

/// E[ln|H|] and its first two derivatives in u = ln λ, at one wavelength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LogGrowthDerivatives {
    pub value: f64,
    pub slope: f64,
    pub curvature: f64,
}

impl std::ops::Add for LogGrowthDerivatives {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        LogGrowthDerivatives {
            value: self.value + o.value,
            slope: self.slope + o.slope,
            curvature: self.curvature + o.curvature,
        }
    }
}

impl std::ops::Mul<f64> for LogGrowthDerivatives {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        LogGrowthDerivatives {
            value: self.value * k,
            slope: self.slope * k,
            curvature: self.curvature * k,
        }
    }
}

impl Additive for LogGrowthDerivatives {
    const ZERO: Self = LogGrowthDerivatives::ZERO;
}

impl LogGrowthDerivatives {
    pub const ZERO: Self = LogGrowthDerivatives {
        value: 0.0,
        slope: 0.0,
        curvature: 0.0,
    };

    /// A value without derivatives (for sums that need the value alone).
    pub(super) fn value_only(value: f64) -> Self {
        LogGrowthDerivatives {
            value,
            ..Self::ZERO
        }
    }
}

/// Newton's method stops when its step is below this fraction of the bracket (two
/// scan steps, ⅔ of the narrowest extremum separation `sep` there), and takes that
/// step. The error left is about c·step² with c = |E‴/2E″| ≈ 2/sep (measured 8 on the
/// case study, sep ≈ 0.25), so the peak is placed to ≈ 9e-9·sep in ln λ, no coarser
/// than the 1e-9 of the Brent fallback for sep ≤ 0.1 and at most 2e-9 at the widest
/// peaks; Gr itself moves by E″·err²/2, below 1e-15 relative.
const NEWTON_STEP_TOLERANCE: f64 = 1e-4;
/// Newton's iterations before the safeguard takes over. From the parabola's vertex
/// (a few per cent of a step off the peak) it converges in three.
const NEWTON_MAX_ITERATIONS: usize = 8;

impl GrowthModel {
    /// ln|H|, d ln|H|/dx and d² ln|H|/dx² in x = ln Ω at excitation Ω (the Eq. 23
    /// integrand and its derivatives).
    ///
    /// With Sᵢ = Ω/ωᵢ, Dᵢ = 1 − Sᵢ² + 2jζᵢSᵢ and H = 1 + Kb (1 − Σ Kcᵢ/Dᵢ), the
    /// derivatives in x are P = dH/dx = Kb Σ Kc S D′/D² and
    /// Q = d²H/dx² = Kb Σ Kc (S D′/D² + S² D″/D² − 2 S² D′²/D³), with D′ = −2S + 2jζ
    /// and D″ = −2 (derivatives in S); then d ln H/dx = P/H and
    /// d² ln H/dx² = Q/H − (P/H)², of which ln|H| takes the real parts.
    #[inline]
    pub(super) fn ln_abs_transfer_derivatives(&self, omega_exc: f64) -> [f64; 3] {
        let zero = Complex64::new(0.0, 0.0);
        let (mut sum, mut p, mut q) = (zero, zero, zero);
        for m in &self.modes {
            let s = omega_exc / m.omega;
            let inv = reciprocal(Complex64::new(1.0 - s * s, 2.0 * m.zeta * s));
            let d1 = Complex64::new(-2.0 * s, 2.0 * m.zeta);
            let inv2 = inv * inv;
            let first = s * d1 * inv2;
            sum += m.kc * inv;
            p += m.kc * first;
            q += m.kc * (first + s * s * inv2 * (-2.0 - 2.0 * d1 * d1 * inv));
        }
        let w = self.kb * (1.0 - sum);
        let inv_h = reciprocal(1.0 + w);
        let (p_h, q_h) = (self.kb * p * inv_h, self.kb * q * inv_h);
        let value = 0.5 * super::ln_1p(2.0 * w.re + w.norm_sqr());
        [value, p_h.re, (q_h - p_h * p_h).re]
    }

    /// E[ln|H|] with its slope and curvature in u = ln λ at wavelength e^u, from one
    /// quadrature pass at `accuracy`. Ω = 2πV/λ, so d/du = −d/d ln Ω.
    pub(super) fn log_growth_derivatives_with(
        &self,
        dist: &SpeedDistribution,
        u: f64,
        accuracy: Accuracy,
    ) -> LogGrowthDerivatives {
        let wavelength = u.exp();
        let k = 2.0 * PI / wavelength;
        quadrature::expect_with(
            dist,
            &|v| {
                let [value, dx, dxx] = self.ln_abs_transfer_derivatives(k * v);
                LogGrowthDerivatives {
                    value,
                    slope: -dx,
                    curvature: dxx,
                }
            },
            &self.features(wavelength),
            accuracy,
        )
    }
}

#[cfg(test)]
impl GrowthModel {
    /// The search's fused evaluation (closed form where it applies).
    pub(super) fn log_growth_derivatives(
        &self,
        dist: &SpeedDistribution,
        u: f64,
    ) -> LogGrowthDerivatives {
        Spectrum::new(self, dist).derivatives(u)
    }
}

impl Spectrum<'_> {
    /// The peak of E[ln|H|] by Newton's method on its slope from `guess`, if it
    /// converges inside (a, c) with negative curvature all the way; `None` hands over
    /// to the bracketing methods of [`Spectrum::climb`].
    ///
    /// The last step is taken without a new evaluation: the value there is the
    /// Taylor value E − E′²/(2E″), exact to O(step³). Its position is corrected by
    /// the step that would follow, c·step² with c = step/previous_step² (Newton's
    /// error contracts as e → c·e², the same c on successive steps near the root;
    /// the correction is used only while the steps contract by 10× or more).
    pub(super) fn newton_peak(&self, guess: f64, a: f64, c: f64) -> Option<Peak> {
        let tolerance = NEWTON_STEP_TOLERANCE * (c - a);
        let (mut u, mut previous_step) = (guess, f64::NAN);
        for _ in 0..NEWTON_MAX_ITERATIONS {
            let d = self.derivatives(u);
            if !(d.curvature < 0.0 && d.slope.is_finite()) {
                return None;
            }
            let step = -d.slope / d.curvature;
            let next = u + step;
            if !(next > a && next < c) {
                return None;
            }
            if step.abs() <= tolerance {
                let contraction = step / (previous_step * previous_step);
                let following = contraction * step * step;
                let correction = if following.abs() <= 0.1 * step.abs() {
                    following
                } else {
                    0.0
                };
                return Some(Peak::inside(
                    next + correction,
                    d.value + 0.5 * d.slope * step,
                ));
            }
            (u, previous_step) = (next, step);
        }
        None
    }

    /// The local maximum of E[ln|H|] next to scan node `i` (a local maximum of the
    /// coarse samples), at full accuracy.
    ///
    /// The grid puts at most one extremum between the neighbours of node `i`. Fast
    /// path: Newton's method on the slope from `guess` (the vertex of the parabola
    /// through the samples), see [`Spectrum::newton_peak`]. Next: the slope
    /// dE/d ln λ is positive at the left and negative at the right neighbour, and its
    /// root (Brent, 1e-9 in ln λ) is the peak. Otherwise (the coarse samples
    /// misplaced the maximum, or it is on an end of the range) E itself is maximised
    /// on the bracket by Brent's method; if the maximum is at an end of the bracket
    /// where E still rises outwards, the bracket moves one node that way and the
    /// search repeats, until the peak is inside or the range ends.
    pub(super) fn climb(&self, nodes: &[f64], i: usize, guess: Option<f64>) -> Peak {
        let e = |u: f64| self.value(u.exp());
        let slope = |u: f64| self.slope(u.exp());
        let last = nodes.len() - 1;
        let (mut lo, mut hi) = (i.saturating_sub(1), (i + 1).min(last));
        if let Some(peak) = guess.and_then(|g| self.newton_peak(g, nodes[lo], nodes[hi])) {
            return peak;
        }
        // −1 once the search moved left, +1 right: it never turns back.
        let mut moved = 0i8;
        loop {
            let (a, c) = (nodes[lo], nodes[hi]);
            let (slope_a, slope_c) = (slope(a), slope(c));
            if slope_a > 0.0 && slope_c < 0.0 {
                if let Some(u) = crate::roots::brent(slope, a, c, 1e-9) {
                    return Peak::inside(u, e(u));
                }
            }
            let (u, neg) = crate::roots::minimize(|u| -e(u), a, c, 1e-10);
            let (inner, ea, ec) = (-neg, e(a), e(c));
            if ea >= inner && slope_a <= 0.0 && moved <= 0 {
                if lo == 0 {
                    return Peak::on_edge(a, ea);
                }
                moved = -1;
                (lo, hi) = (lo - 1, lo + 1);
            } else if ec >= inner && slope_c >= 0.0 && moved >= 0 {
                if hi == last {
                    return Peak::on_edge(c, ec);
                }
                moved = 1;
                (lo, hi) = (hi - 1, hi + 1);
            } else {
                return Peak::inside(u, inner);
            }
        }
    }
}

/// The vertex of the parabola through the samples at `i − 1`, `i`, `i + 1`, if `i`
/// is an interior local maximum of the samples (then the vertex lies between).
pub(super) fn vertex(nodes: &[f64], values: &[f64], i: usize) -> Option<f64> {
    if i == 0 || i + 1 >= nodes.len() {
        return None;
    }
    let (x0, x1, x2) = (nodes[i - 1], nodes[i], nodes[i + 1]);
    let (y0, y1, y2) = (values[i - 1], values[i], values[i + 1]);
    let (d0, d2) = ((x1 - x0) * (y1 - y2), (x1 - x2) * (y1 - y0));
    let denominator = d0 - d2;
    if !(denominator.abs() > 0.0) {
        return None;
    }
    let v = x1 - 0.5 * ((x1 - x0) * d0 - (x1 - x2) * d2) / denominator;
    (v > x0 && v < x2).then_some(v)
}

/// A refined local maximum of E[ln|H|].
#[derive(Debug, Clone, Copy)]
pub(super) struct Peak {
    pub ln_wavelength: f64,
    pub log_growth: f64,
    pub at_range_edge: bool,
}

impl Peak {
    pub(super) fn inside(ln_wavelength: f64, log_growth: f64) -> Self {
        Peak {
            ln_wavelength,
            log_growth,
            at_range_edge: false,
        }
    }

    pub(super) fn on_edge(ln_wavelength: f64, log_growth: f64) -> Self {
        Peak {
            ln_wavelength,
            log_growth,
            at_range_edge: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::growth::Mode;

    fn two_modes() -> GrowthModel {
        GrowthModel::new(
            2.4e-6,
            vec![
                Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
                Mode::new(1, 0.5, 1400.0, 0.02).unwrap(),
            ],
        )
        .unwrap()
    }

    #[test]
    fn integrand_derivatives_match_finite_differences() {
        // Central differences in x = ln Ω with h = 1e-6: the truncation falls as h²
        // (checked: 6e-4, 6e-6, 6e-8 of the derivative at h = 1e-4, 1e-5, 1e-6 next
        // to the ζ = 0.014 resonance), rounding ε·f/h ~ 1e-9; 1e-6 bounds both.
        let m = two_modes();
        for omega in [300.0, 800.0, 850.0, 870.0, 1390.0, 1500.0, 4000.0] {
            let [value, dx, dxx] = m.ln_abs_transfer_derivatives(omega);
            assert_eq!(value, m.ln_abs_transfer(omega));
            // The independent first derivative already in the model.
            assert!((dx - m.ln_abs_transfer_log_slope(omega)).abs() <= 1e-12 * dx.abs().max(1e-12));
            let h = 1e-6;
            let at = |x: f64| m.ln_abs_transfer_derivatives(x.exp());
            let x = omega.ln();
            let (lo, hi) = (at(x - h), at(x + h));
            let fd1 = (hi[0] - lo[0]) / (2.0 * h);
            let fd2 = (hi[1] - lo[1]) / (2.0 * h);
            let scale1 = dx.abs().max(1e-3 * m.kb);
            let scale2 = dxx.abs().max(1e-3 * m.kb);
            assert!(
                (fd1 - dx).abs() < 1e-6 * scale1 + 1e-15,
                "{omega}: {fd1} vs {dx}"
            );
            assert!(
                (fd2 - dxx).abs() < 1e-6 * scale2 + 1e-13,
                "{omega}: {fd2} vs {dxx}"
            );
        }
    }

    #[test]
    fn expectation_derivatives_match_the_value_and_slope() {
        // The fused pass against the separate value and slope, and its curvature
        // against a central difference of the slope (h = 1e-5 in ln λ against the
        // speed-smeared peak's width ≈ 0.1: truncation ~1e-8; the quadrature's
        // partition moves smoothly with λ, so its 1e-10 error does not add noise/h).
        let m = two_modes();
        let d = SpeedDistribution::normal(54.7 / 3.6, 4.6 / 3.6).unwrap();
        for l in [0.05, 0.09, 0.1, 0.12, 0.3] {
            let u: f64 = f64::ln(l);
            let f = m.log_growth_derivatives(&d, u);
            assert!((f.value - m.expected_log_growth(&d, l)).abs() < 1e-12 * f.value.abs());
            let slope = m.log_growth_slope(&d, l);
            assert!((f.slope - slope).abs() < 1e-9 * slope.abs().max(1e-3 * m.kb));
            let h = 1e-5;
            let fd = (m.log_growth_slope(&d, (u + h).exp())
                - m.log_growth_slope(&d, (u - h).exp()))
                / (2.0 * h);
            assert!(
                (fd - f.curvature).abs() < 1e-5 * f.curvature.abs().max(m.kb),
                "{l}: {fd} vs {}",
                f.curvature
            );
        }
    }

    #[test]
    fn newton_peak_equals_the_root_of_the_slope() {
        // The growth rate's peak against an independent root of the slope (Brent to
        // 1e-13 in ln λ) on one-, two- and four-component sites: the corrected Newton
        // step leaves ~1e-13 (the step that would follow is ~1e-9 and is added), so
        // 1e-11 in ln λ is a bound with margin. Gr is flat there (E″·δ² ~ 1e-26), but
        // it is the Taylor value from the last evaluation point, whose quadrature
        // partition differs from the root's: they agree to the rule's 1e-10.
        let n = |m: f64, s: f64| SpeedDistribution::normal(m / 3.6, s / 3.6).unwrap();
        let table1 =
            GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap();
        let cases = [
            (table1.clone(), n(54.7, 4.6)),
            (
                table1,
                SpeedDistribution::mixture(vec![(0.5, n(48.0, 3.0)), (0.5, n(61.0, 3.5))]).unwrap(),
            ),
            (
                two_modes(),
                SpeedDistribution::mixture(vec![
                    (0.3, n(32.0, 3.0)),
                    (0.2, n(48.0, 2.5)),
                    (0.3, n(66.0, 4.0)),
                    (0.2, n(85.0, 3.0)),
                ])
                .unwrap(),
            ),
        ];
        for (m, d) in cases {
            let gr = m
                .growth_rate(&d, crate::growth::WavelengthRange::default())
                .unwrap();
            let u = gr.dominant_wavelength_m.ln();
            let slope = |x: f64| m.log_growth_slope(&d, x.exp());
            let root = crate::roots::brent(slope, u - 0.01, u + 0.01, 1e-13).unwrap();
            assert!((u - root).abs() < 1e-11, "{u} vs {root}");
            let g = m.expected_log_growth(&d, root.exp()).exp_m1();
            assert!(
                (gr.growth_rate / g - 1.0).abs() < 1e-10,
                "{} vs {g}",
                gr.growth_rate
            );
        }
    }
}
