//! The exact expectation of ln|H| under a normal pass speed: the pole expansion.
//!
//! H is rational in Ω (Eq. 20, 22, 25): H(Ω) = α − Kb Σᵢ Kcᵢ ωᵢ²/Qᵢ(Ω) with
//! Qᵢ = ωᵢ² − Ω² + 2jζᵢωᵢΩ = −(Ω − pᵢ)(Ω − pᵢ′), poles pᵢ, pᵢ′ = ωᵢ(±√(1 − ζᵢ²) + jζᵢ).
//! Numerator and denominator have the same degree and leading coefficient ratio α,
//! so H = α Πⱼ (Ω − rⱼ)/(Ω − pⱼ) over the 2n poles and the 2n zeros of H. Each zero
//! sits a small shift δⱼ = rⱼ − pⱼ from its pole (|δ| ≈ Kb Kc ω/2 ≪ ζω), hence
//!
//!   ln|H(Ω)| = ln α + Σⱼ Re ln(1 − δⱼ/(Ω − pⱼ)) = ln α − Σⱼ Re Σₙ (δⱼⁿ/n) (Ω − pⱼ)⁻ⁿ,
//!
//! convergent on the real line at the rate ρ = maxⱼ |δⱼ|/Im pⱼ (≈ Kb Kc/2ζ ~ 1e-4).
//! Under V ~ N(μ, σ²) and Ω = kV, E[(V − q)⁻ⁿ] has a closed form in the Faddeeva
//! function w: E[1/(V − q)] = i√(π/2)/σ · w(z), z = (q − μ)/(√2σ) for Im q > 0, and
//! each further power is a derivative in q. The poles come in mirror pairs p, −p̄
//! with zeros r, −r̄ (H(−Ω̄) = conj H(Ω)), and the term of −p̄ at Ω equals that of p
//! at −Ω; so only the poles with Re p > 0 are kept, each averaged under N(μ, σ²)
//! and N(−μ, σ²). The result is E over the whole line; the truncation at V = 0 is
//! the caller's (see [`super::spectrum`]).

use super::refine::LogGrowthDerivatives;
use super::GrowthModel;
use errorfunctions::ComplexErrorFunctions;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Most terms of the series in δ/(Ω − p).
const MAX_TERMS: usize = 8;
/// Largest convergence ratio ρ the expansion is used for: 6 terms then leave a
/// remainder below 1.5e-13 of the first (see [`terms_for`]); beyond (a resonance
/// so sharp that Kb·Kc/2ζ > 1 %) the caller integrates numerically.
const MAX_RATIO: f64 = 0.01;
/// The series stops when its remainder bound, relative to the first term's bound ρ
/// (which is of the order of max|ln|H||), is below this: a hundredth of the 1e-10
/// of the quadrature it replaces. Three terms for ρ ≤ 1.7e-4 (Table 1: 6.7e-5).
const SERIES_TOLERANCE: f64 = 1e-12;
/// From |z| = 25 the moments come from their asymptotic series in σ/(μ − q), which
/// then needs ≲ 8 terms. Below, from w and the upward recurrence, whose j-th step
/// cancels a factor |z|²: G₁ (the value) is exact to rounding, G₂ (the slope) loses
/// ≤ 625ε, G₃ (the curvature, which only steers Newton's steps) ≤ 25⁴ε = 4e-11,
/// and the higher moments enter with weights ρⁿ⁻¹ ≲ 1e-4ⁿ⁻¹.
const ASYMPTOTIC_Z: f64 = 25.0;
/// Iterations allowed for a zero's shift; it contracts by ≈ ρ per step.
const ZERO_ITERATIONS: usize = 50;

/// ln|H| as a sum over poles, ready to be averaged over normal speeds.
#[derive(Debug, Clone)]
pub(super) struct PoleExpansion {
    ln_alpha: f64,
    poles: Vec<Pole>,
    terms: usize,
}

/// A pole p (rad/s, Re p > 0, Im p > 0) with its series coefficients δⁿ/n.
#[derive(Debug, Clone, Copy)]
struct Pole {
    at: Complex64,
    coefficients: [Complex64; MAX_TERMS],
}

impl PoleExpansion {
    /// The expansion of `model`'s ln|H|, or `None` where it does not apply: a mode
    /// with ζ ≥ 1 (no mirror pair), ρ > [`MAX_RATIO`], a zero that does not
    /// converge, or a factorisation that does not reproduce H.
    pub(super) fn of(model: &GrowthModel) -> Option<Self> {
        let mut found = Vec::with_capacity(model.modes.len());
        let mut ratio = 0.0f64;
        for (i, m) in model.modes.iter().enumerate() {
            if m.zeta >= 1.0 {
                return None;
            }
            let re = m.omega * (1.0 - m.zeta * m.zeta).sqrt();
            let pole = Complex64::new(re, m.zeta * m.omega);
            let delta = zero_shift(model, i, pole)?;
            ratio = ratio.max(delta.norm() / pole.im);
            found.push((pole, delta));
        }
        if !(ratio <= MAX_RATIO) {
            return None;
        }
        let terms = terms_for(ratio);
        let poles = found
            .into_iter()
            .map(|(at, delta)| {
                let mut coefficients = [Complex64::new(0.0, 0.0); MAX_TERMS];
                let mut power = Complex64::new(1.0, 0.0);
                for (n, c) in coefficients.iter_mut().enumerate().take(terms) {
                    power *= delta;
                    *c = power / (n + 1) as f64;
                }
                Pole { at, coefficients }
            })
            .collect();
        let expansion = PoleExpansion {
            ln_alpha: model.alpha().ln(),
            poles,
            terms,
        };
        expansion.reproduces(model).then_some(expansion)
    }

    /// E[ln|H(2πV e^(−u))|] and its first two derivatives in u = ln λ, for
    /// V ~ N(mean, sd²) over the whole real line.
    pub(super) fn normal(&self, mean: f64, sd: f64, u: f64) -> LogGrowthDerivatives {
        self.normal_with(mean, sd, u, true)
    }

    /// The value of [`PoleExpansion::normal`] alone (two moments fewer per pole).
    pub(super) fn normal_value(&self, mean: f64, sd: f64, u: f64) -> f64 {
        self.normal_with(mean, sd, u, false).value
    }

    fn normal_with(&self, mean: f64, sd: f64, u: f64, derivatives: bool) -> LogGrowthDerivatives {
        // Ω = kV with k = 2π/λ; the pole in speed is q = p/k.
        let inv_k = u.exp() / (2.0 * PI);
        let zero = Complex64::new(0.0, 0.0);
        let (mut value, mut slope, mut curvature) = (zero, zero, zero);
        let mut g = [zero; MAX_TERMS + 2];
        let count = self.terms + if derivatives { 2 } else { 0 };
        for pole in &self.poles {
            let q = pole.at * inv_k;
            for centre in [mean, -mean] {
                moments(q, centre, sd, &mut g[..count]);
                // Tₙ = k⁻ⁿ Gₙ(q(u)) with dq/du = q and dGₙ/dq = n Gₙ₊₁:
                // Tₙ′ = n k⁻ⁿ (Gₙ + q Gₙ₊₁),
                // Tₙ″ = n k⁻ⁿ (n Gₙ + (2n + 1) q Gₙ₊₁ + (n + 1) q² Gₙ₊₂).
                let mut k_power = 1.0;
                for n in 1..=self.terms {
                    k_power *= inv_k;
                    let c = pole.coefficients[n - 1] * k_power;
                    if !derivatives {
                        value += c * g[n - 1];
                        continue;
                    }
                    let nf = n as f64;
                    let (g0, g1, g2) = (g[n - 1], q * g[n], q * q * g[n + 1]);
                    value += c * g0;
                    slope += c * nf * (g0 + g1);
                    curvature += c * nf * (nf * g0 + (2.0 * nf + 1.0) * g1 + (nf + 1.0) * g2);
                }
            }
        }
        LogGrowthDerivatives {
            value: self.ln_alpha - value.re,
            slope: -slope.re,
            curvature: -curvature.re,
        }
    }

    /// H from the factors against H from the modes, at two excitations per mode on
    /// either side of its resonance: both are α times a ratio of monic polynomials of
    /// degree 2n over the same denominator, so agreeing at 2n points they are equal.
    /// The tolerance is rounding of a product of factors 1 + O(ρ) against |H − 1|.
    fn reproduces(&self, model: &GrowthModel) -> bool {
        model.modes.iter().all(|m| {
            [1.0 - m.zeta, 1.0 + m.zeta].iter().all(|&f| {
                let omega = m.omega * f;
                let direct = model.transfer(omega);
                let mut product = Complex64::new(model.alpha(), 0.0);
                for p in &self.poles {
                    let delta = p.coefficients[0];
                    let mirror_pole = -p.at.conj();
                    let mirror_delta = -delta.conj();
                    product *= (1.0 - delta / (omega - p.at))
                        * (1.0 - mirror_delta / (omega - mirror_pole));
                }
                let scale = (direct - 1.0).norm().max(model.kb);
                (product - direct).norm() <= 1e-8 * scale
            })
        })
    }
}

/// The shift δ = r − p of the zero of H next to the pole p of mode i, by the fixed
/// point δ = −Kb Kcᵢ ωᵢ² / (R(p + δ) (p + δ − pᵢ′)) with
/// R(Ω) = α − Kb Σⱼ≠ᵢ Kcⱼ ωⱼ²/Qⱼ(Ω) (from Kb Kcᵢ ωᵢ²/Qᵢ = R at a zero), which
/// contracts by about ρ per step. Computed directly, δ keeps its full precision
/// (r − p would lose the digits of |p|/|δ| ~ 1e6).
fn zero_shift(model: &GrowthModel, i: usize, pole: Complex64) -> Option<Complex64> {
    let mode = &model.modes[i];
    let mirror = -pole.conj();
    let strength = model.kb * mode.kc * mode.omega * mode.omega;
    let mut delta = Complex64::new(0.0, 0.0);
    for _ in 0..ZERO_ITERATIONS {
        let omega = pole + delta;
        let others: Complex64 = model
            .modes
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, m)| {
                let q = m.omega * m.omega - omega * omega
                    + Complex64::new(0.0, 2.0 * m.zeta * m.omega) * omega;
                m.kc * m.omega * m.omega / q
            })
            .sum();
        let r = model.alpha() - model.kb * others;
        let next = -strength / (r * (omega - mirror));
        if !(next.re.is_finite() && next.im.is_finite()) {
            return None;
        }
        let change = (next - delta).norm();
        delta = next;
        if change <= 4.0 * f64::EPSILON * delta.norm() {
            return Some(delta);
        }
    }
    None
}

/// Terms N of the series so that its remainder, ≤ ρᴺ⁺¹/((N + 1)(1 − ρ)) on the real
/// line, is below [`SERIES_TOLERANCE`] of the first term's bound ρ.
fn terms_for(ratio: f64) -> usize {
    (1..MAX_TERMS)
        .find(|&n| ratio.powi(n as i32) / ((n + 1) as f64 * (1.0 - ratio)) <= SERIES_TOLERANCE)
        .unwrap_or(MAX_TERMS)
}

/// Gₙ = E[(V − q)⁻ⁿ], n = 1..=out.len(), for V ~ N(mean, sd²) and Im q > 0.
pub(super) fn moments(q: Complex64, mean: f64, sd: f64, out: &mut [Complex64]) {
    let z = (q - mean) / (std::f64::consts::SQRT_2 * sd);
    if z.norm_sqr() >= ASYMPTOTIC_Z * ASYMPTOTIC_Z {
        asymptotic_moments(q, mean, sd, out);
        return;
    }
    // aⱼ = w⁽ʲ⁾(z)/j!: a₁ = −2z a₀ + 2i/√π, aⱼ₊₁ = (−2z aⱼ − 2aⱼ₋₁)/(j + 1), and
    // Gₙ = i√(π/2)/σ · (√2σ)^−(n−1) aₙ₋₁.
    let two_i_over_sqrt_pi = Complex64::new(0.0, 2.0 / PI.sqrt());
    let scale = 1.0 / (std::f64::consts::SQRT_2 * sd);
    let mut factor = Complex64::new(0.0, (PI / 2.0).sqrt() / sd);
    let (mut previous, mut current) = (Complex64::new(0.0, 0.0), z.w());
    for (j, g) in out.iter_mut().enumerate() {
        *g = factor * current;
        factor *= scale;
        let next = if j == 0 {
            -2.0 * z * current + two_i_over_sqrt_pi
        } else {
            (-2.0 * z * current - 2.0 * previous) / (j + 1) as f64
        };
        (previous, current) = (current, next);
    }
}

/// The moments for |z| ≥ [`ASYMPTOTIC_Z`]: the two highest from their series, the
/// others by Stein's identity E[(V − μ) g(V)] = σ² E[g′(V)] with g = (V − q)⁻ⁿ,
///
///   Gₙ₋₁ = −(q − μ) Gₙ − n σ² Gₙ₊₁,
///
/// run downwards, where its first term dominates (the second is n/2|z|² of it) and
/// nothing cancels.
fn asymptotic_moments(q: Complex64, mean: f64, sd: f64, out: &mut [Complex64]) {
    let top = out.len();
    out[top - 1] = asymptotic_moment(q, mean, sd, top);
    if top == 1 {
        return;
    }
    out[top - 2] = asymptotic_moment(q, mean, sd, top - 1);
    let (shift, variance) = (q - mean, sd * sd);
    for n in (2..top).rev() {
        // out[n − 1] = Gₙ, out[n] = Gₙ₊₁ → out[n − 2] = Gₙ₋₁.
        out[n - 2] = -shift * out[n - 1] - (n as f64 * variance) * out[n];
    }
}

/// Gₙ = (μ − q)⁻ⁿ Σₖ (n)₂ₖ ε²ᵏ/(2ᵏ k!), ε = σ/(μ − q) (the binomial series of
/// (1 + εZ)⁻ⁿ with E Z²ᵏ = (2k − 1)!!), summed until a term is below 1e-17 of the
/// sum; for |z| ≥ 25 that takes ≲ 8 terms, far before the series turns.
fn asymptotic_moment(q: Complex64, mean: f64, sd: f64, n: usize) -> Complex64 {
    let base = 1.0 / (mean - q);
    let eps2 = (sd * base) * (sd * base);
    // The terms fall at least as fast as their ratio's bound allows: stop when the
    // running term is below 1e-17 of the sum, checked every fourth term (a check
    // costs as much as a term; four more terms are always harmless).
    let nf = n as f64;
    let (mut term, mut sum) = (Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0));
    for k in (0..200).step_by(4) {
        for (j, half_reciprocal) in HALF_RECIPROCALS[k..k + 4].iter().enumerate() {
            let a = nf + 2.0 * (k + j) as f64;
            term *= eps2 * (a * (a + 1.0) * half_reciprocal);
            sum += term;
        }
        if term.norm_sqr() <= 1e-34 * sum.norm_sqr() {
            break;
        }
    }
    base.powi(n as i32) * sum
}

/// 1/(2(k + 1)) for k < 204, so that the series' loop does not divide.
static HALF_RECIPROCALS: [f64; 204] = {
    let mut t = [0.0; 204];
    let mut k = 0;
    while k < 204 {
        t[k] = 1.0 / (2.0 * (k as f64 + 1.0));
        k += 1;
    }
    t
};

#[cfg(test)]
mod tests;
