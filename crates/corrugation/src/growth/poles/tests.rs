//! The pole expansion against independent numerical integration.

use super::*;
use crate::growth::Mode;
use crate::speed::quadrature::{adaptive_integrate, Accuracy};
use crate::speed::SpeedDistribution;

/// ∫ f over [a, b] by the adaptive Gauss–Kronrod reference, complex.
fn integrate(f: &dyn Fn(f64) -> Complex64, a: f64, b: f64, tol: f64) -> Complex64 {
    let (re, e_re) = adaptive_integrate(&|v| f(v).re, a, b, tol, 100_000);
    let (im, e_im) = adaptive_integrate(&|v| f(v).im, a, b, tol, 100_000);
    assert!(e_re <= tol && e_im <= tol, "reference did not converge");
    Complex64::new(re, im)
}

fn model(modes: &[(f64, f64, f64)]) -> GrowthModel {
    let modes = modes
        .iter()
        .enumerate()
        .map(|(i, &(kc, omega, zeta))| Mode::new(i, kc, omega, zeta).unwrap())
        .collect();
    GrowthModel::new(2.4e-6, modes).unwrap()
}

#[test]
fn moments_equal_direct_integration_on_both_branches() {
    // Gₙ = E[(V − q)⁻ⁿ] for V ~ N(μ, σ²) by adaptive integration over μ ± 12σ (the
    // Gaussian beyond holds 4e-33). Cases put z = (q − μ)/(√2σ) near the resonance
    // (|z| < 1), mid-way, either side of the switch to the asymptotic series at
    // |z| = 25, and far out; the reference is asked for 1e-13 of the moment's size,
    // so 1e-11 leaves room for it; the recurrence's cancellation is bounded apart.
    let (mean, sd) = (15.0, 2.0);
    let s2 = std::f64::consts::SQRT_2 * sd;
    let zs = [
        Complex64::new(0.3, 0.05),
        Complex64::new(-1.2, 0.4),
        Complex64::new(3.0, 1.0),
        Complex64::new(7.9, 0.5),
        Complex64::new(-8.1, 0.5),
        Complex64::new(20.0, 2.0),
        Complex64::new(-24.9, 1.0),
        Complex64::new(25.1, 0.3),
        Complex64::new(80.0, 5.0),
    ];
    for z in zs {
        let q = mean + s2 * z;
        let mut g = [Complex64::new(0.0, 0.0); 5];
        moments(q, mean, sd, &mut g);
        let density = |v: f64| {
            let x = (v - mean) / sd;
            (-0.5 * x * x).exp() / (sd * (2.0 * PI).sqrt())
        };
        for (i, got) in g.iter().enumerate() {
            let n = (i + 1) as i32;
            let f = |v: f64| density(v) * (Complex64::new(v, 0.0) - q).powi(-n);
            let tol = 1e-13 * got.norm();
            let reference = integrate(&f, mean - 12.0 * sd, mean + 12.0 * sd, tol);
            // The recurrence's j-th step cancels |z|², so Gₙ carries ~ε|z|²⁽ⁿ⁻¹⁾
            // below |z| = 25 (the module's ASYMPTOTIC_Z says where each order enters).
            let recurrence = if z.norm() < ASYMPTOTIC_Z {
                20.0 * f64::EPSILON * z.norm().powi(2 * (n - 1))
            } else {
                0.0
            };
            let bound = recurrence.max(1e-11);
            assert!(
                (got - reference).norm() <= bound * reference.norm(),
                "z = {z}, n = {n}: {got} vs {reference}"
            );
        }
    }
}

#[test]
fn the_shifted_zeros_are_zeros_of_h() {
    // H evaluated directly at r = p + δ (complex Ω), where its terms are of order α
    // = 1: a zero leaves their rounding, ε·ω²/|Q| ≈ 1e-16 · 7e5/1.7 ≈ 4e-11 (Q =
    // ω² − r² + … cancels to |δ||p − p′|). A point δ away from the zero has |H| ≈ 1.
    let m = model(&[
        (0.785, 850.0, 0.014),
        (0.5, 900.0, 0.02),
        (0.3, 1400.0, 0.05),
    ]);
    let e = PoleExpansion::of(&m).expect("ρ ≈ 7e-5");
    for p in &e.poles {
        let (r, pole) = (p.at + p.coefficients[0], p.at);
        let h: Complex64 = m.alpha()
            - m.kb
                * m.modes
                    .iter()
                    .map(|mo| {
                        let q = mo.omega * mo.omega - r * r
                            + Complex64::new(0.0, 2.0 * mo.zeta * mo.omega) * r;
                        mo.kc * mo.omega * mo.omega / q
                    })
                    .sum::<Complex64>();
        assert!(h.norm() < 1e-9, "zero near {pole}: |H| = {}", h.norm());
    }
}

#[test]
fn sharp_or_overdamped_modes_are_left_to_quadrature() {
    // ζ = 1e-6: ρ = Kb Kc/2ζ ≈ 1 > 1 %; ζ ≥ 1: the poles are not mirror pairs.
    assert!(PoleExpansion::of(&model(&[(0.785, 850.0, 1e-6)])).is_none());
    assert!(PoleExpansion::of(&model(&[(0.785, 850.0, 1.5)])).is_none());
    assert!(PoleExpansion::of(&model(&[(0.785, 850.0, 0.3)])).is_some());
}

/// E[ln|H|] under the normal truncated at 0, by adaptive integration of the
/// integrand itself (independent of both the expansion and the graded rule).
fn reference(m: &GrowthModel, mean: f64, sd: f64, wavelength: f64) -> f64 {
    let k = 2.0 * PI / wavelength;
    let mass = crate::speed::normal_cdf(mean / sd);
    let f = |v: f64| {
        let x = (v - mean) / sd;
        m.ln_abs_transfer(k * v) * (-0.5 * x * x).exp() / (sd * (2.0 * PI).sqrt() * mass)
    };
    let scale = m.max_deviation();
    let (value, err) = adaptive_integrate(&f, 0.0, mean + 12.0 * sd, 1e-15 * scale, 200_000);
    assert!(err <= 1e-15 * scale);
    value
}

#[test]
fn the_closed_form_equals_integration_on_any_normal() {
    // One to three modes, ζ 0.005–0.3, and normals from nearly constant speed to a
    // spread with 7 % of its mass below 0 (μ/σ = 1.5, truncated as the model
    // defines it), across the wavelength range. Against the adaptive reference,
    // relative to max|ln|H|| (the scale the quadrature's 1e-10 refers to): 1e-10.
    let models = [
        model(&[(0.785, 850.0, 0.014)]),
        model(&[(0.785, 850.0, 0.005)]),
        model(&[(0.785, 850.0, 0.014), (0.5, 1400.0, 0.02)]),
        model(&[(0.6, 700.0, 0.03), (0.4, 1100.0, 0.3), (0.9, 1300.0, 0.01)]),
    ];
    let speeds = [
        (15.2, 0.05),
        (15.2, 1.3),
        (15.2, 2.5),
        (15.2, 4.0),
        (8.0, 5.3),
    ];
    for m in &models {
        for &(mean, sd) in &speeds {
            let d = SpeedDistribution::normal(mean, sd).unwrap();
            for l in [0.02, 0.06, 0.09, 0.1, 0.11, 0.13, 0.2, 0.6] {
                let got = m.expected_log_growth(&d, l);
                let want = reference(m, mean, sd, l);
                let scale = m.max_deviation();
                assert!(
                    (got - want).abs() <= 1e-10 * scale,
                    "μ = {mean}, σ = {sd}, λ = {l}: {got} vs {want} ({} of scale)",
                    (got - want).abs() / scale
                );
            }
        }
    }
}

#[test]
fn the_closed_form_derivatives_equal_the_graded_quadratures() {
    // Slope and curvature in ln λ from the expansion against the graded rule's fused
    // pass (a second method, 8 points a panel, ~3e-10 of the scale) on a normal with
    // and without mass below 0: 1e-8 of the scale for the derivatives, which the
    // rule resolves less well than values.
    let m = model(&[(0.785, 850.0, 0.014), (0.5, 1400.0, 0.02)]);
    for (mean, sd) in [(15.2, 1.3), (8.0, 4.0)] {
        let d = SpeedDistribution::normal(mean, sd).unwrap();
        let spectrum = crate::growth::spectrum::Spectrum::new(&m, &d);
        for l in [0.03, 0.09, 0.1, 0.12, 0.4] {
            let u = f64::ln(l);
            let got = spectrum.derivatives(u);
            let want = m.log_growth_derivatives_with(&d, u, Accuracy::Full);
            let scale = m.max_deviation();
            for (a, b, what) in [
                (got.value, want.value, "value"),
                (got.slope, want.slope, "slope"),
                (got.curvature, want.curvature, "curvature"),
            ] {
                assert!(
                    (a - b).abs() <= 1e-8 * scale,
                    "{what} at λ = {l}, μ = {mean}: {a} vs {b}"
                );
            }
        }
    }
}
