//! Exponential fourth-order Runge–Kutta (ETDRK4, Cox & Matthews 2002, "Exponential
//! time differencing for stiff systems") for a state whose modal tail is linear and
//! time-invariant: y' = L y + N(t, y), with L zero on the first coordinates and, on
//! each modal coordinate q of the tail, the damped oscillator m q̈ + c q̇ + k q = m·n
//! (n the forcing acceleration, part of N).
//!
//! Each oscillator's 2×2 operator L_i = [[0, 1], [−k/m, −c/m]] is propagated exactly
//! over the step: the coefficients e^{hL}, e^{hL/2} and the φ-functions
//! φ_j(z) = Σ_k z^k/(k + j)! come from one matrix exponential of an augmented
//! matrix per mode and step (Al-Mohy & Higham 2011: the top block row of
//! exp([[A, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]) is
//! [e^A, φ1(A), φ2(A), φ3(A)]), so there is no cancellation for slow modes and no
//! stability limit from stiff ones. On the coordinates where L = 0, φ_j = 1/j! and
//! the scheme is the classical RK4, stage for stage (`step`), so the rest of the
//! model is integrated as before.
//!
//! Properties (tests below): exact for a free oscillator and for a constant forcing
//! (the quasi-static deflection of an overdamped mode is not disturbed), fourth
//! order for a smooth forcing, and stable for any h on the oscillators themselves.
//! The coupling through N (the contact) stays explicit: its own stability and
//! accuracy limits decide the step (see `integrate`).

use crate::sim3d::params::ModalTerm;
use nalgebra::{Matrix2, SMatrix, Vector2};

/// e^A, φ1(A), φ2(A), φ3(A) of a 2×2 matrix from the exponential of the 8×8
/// augmented matrix (module doc).
pub fn phi_functions(a: &Matrix2<f64>) -> [Matrix2<f64>; 4] {
    let mut m = SMatrix::<f64, 8, 8>::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(a);
    for j in 0..3 {
        m[(2 * j, 2 * j + 2)] = 1.0;
        m[(2 * j + 1, 2 * j + 3)] = 1.0;
    }
    let e = m.exp();
    [0, 1, 2, 3].map(|j| e.fixed_view::<2, 2>(0, 2 * j).into_owned())
}

/// Step coefficients of one modal coordinate (a forcing acceleration n enters the
/// velocity equation only, so only the φ's second columns are kept).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeStep {
    pub(crate) e_half: Matrix2<f64>,
    pub(crate) e_full: Matrix2<f64>,
    /// (h/2) φ1(hL/2) e₂: half-step response to a unit forcing acceleration.
    pub(crate) p_half: Vector2<f64>,
    /// h (φ1 − 3φ2 + 4φ3) e₂, h (2φ2 − 4φ3) e₂, h (4φ3 − φ2) e₂ at hL: the weights
    /// of the stage forcings in the final update.
    pub(crate) weights: [Vector2<f64>; 3],
}

impl ModeStep {
    /// Coefficients for step h (s) of m q̈ + c q̇ + k q = m n.
    pub fn new(t: &ModalTerm, h: f64) -> Self {
        let l = Matrix2::new(0.0, 1.0, -t.stiffness / t.mass, -t.damping / t.mass);
        let [e_full, p1, p2, p3] = phi_functions(&(l * h));
        let [e_half, q1, _, _] = phi_functions(&(l * (0.5 * h)));
        let col = |m: Matrix2<f64>| -> Vector2<f64> { m.column(1).into_owned() };
        ModeStep {
            e_half,
            e_full,
            p_half: col(q1) * (0.5 * h),
            weights: [
                col(p1 - p2 * 3.0 + p3 * 4.0) * h,
                col(p2 * 2.0 - p3 * 4.0) * h,
                col(p3 * 4.0 - p2) * h,
            ],
        }
    }
}

/// The step coefficients of each term; equal terms (every contact carries the same
/// sets) share one computation.
pub fn mode_steps(terms: &[ModalTerm], h: f64) -> Vec<ModeStep> {
    let mut cache: Vec<(ModalTerm, ModeStep)> = Vec::new();
    terms
        .iter()
        .map(|t| match cache.iter().find(|(u, _)| u == t) {
            Some((_, s)) => *s,
            None => {
                let s = ModeStep::new(t, h);
                cache.push((*t, s));
                s
            }
        })
        .collect()
}

/// The scheme's workspace for a state of `dofs` positions followed by `dofs`
/// velocities, whose positions `first_modal..dofs` are the oscillators.
#[derive(Debug, Clone)]
pub struct ExpRk4 {
    dofs: usize,
    first_modal: usize,
    h: f64,
    modes: Vec<ModeStep>,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    /// Per modal coordinate within a step: e^{hL/2} (q, v) of the step's start and
    /// the first stage's half step a (both used by two later stages).
    free_half: Vec<Vector2<f64>>,
    first_half: Vec<Vector2<f64>>,
}

impl ExpRk4 {
    /// `terms[i]` is the oscillator of position `first_modal + i`; h the step (s).
    pub fn new(dofs: usize, first_modal: usize, terms: &[ModalTerm], h: f64) -> Self {
        assert_eq!(
            first_modal + terms.len(),
            dofs,
            "one term per modal coordinate"
        );
        let modes = mode_steps(terms, h);
        let n = 2 * dofs;
        ExpRk4 {
            dofs,
            first_modal,
            h,
            modes,
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            stage: vec![0.0; n],
            free_half: vec![Vector2::zeros(); dofs - first_modal],
            first_half: vec![Vector2::zeros(); dofs - first_modal],
        }
    }

    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// One step of y. `nonlinear(stage, y, n)` writes N at the stage's state into n
    /// (stages 0: t, 1 and 2: t + h/2, 3: t + h); on the modal coordinates only the
    /// velocity entries (the forcing accelerations) are read.
    pub fn step<F: FnMut(usize, &[f64], &mut [f64])>(&mut self, y: &mut [f64], mut nonlinear: F) {
        let (n, r, h) = (self.dofs, self.first_modal, self.h);
        let [k0, k1, k2, k3] = &mut self.k;
        let tmp = &mut self.stage;
        let modes = &self.modes[..n - r];
        let (free, first) = (&mut self.free_half[..n - r], &mut self.first_half[..n - r]);
        // Classical RK4's stage state on the plain coordinates: y + c·k.
        let plain = |tmp: &mut [f64], k: &[f64], c: f64| {
            for i in (0..r).chain(n..n + r) {
                tmp[i] = y[i] + c * k[i];
            }
        };
        nonlinear(0, y, k0);
        plain(tmp, k0, 0.5 * h);
        // Modal half step from y with forcing f: e^{hL/2} (q, v) + p_half f, the
        // first term shared by the three stages.
        for (i, (c, (e, a))) in modes
            .iter()
            .zip(free.iter_mut().zip(first.iter_mut()))
            .enumerate()
        {
            let j = r + i;
            *e = mat_vec(&c.e_half, y[j], y[n + j]);
            *a = *e + c.p_half * k0[n + j];
            (tmp[j], tmp[n + j]) = (a.x, a.y);
        }
        nonlinear(1, tmp, k1);
        plain(tmp, k1, 0.5 * h);
        for (i, (c, e)) in modes.iter().zip(free.iter()).enumerate() {
            let j = r + i;
            let b = *e + c.p_half * k1[n + j];
            (tmp[j], tmp[n + j]) = (b.x, b.y);
        }
        nonlinear(2, tmp, k2);
        plain(tmp, k2, h);
        for (i, (c, a)) in modes.iter().zip(first.iter()).enumerate() {
            // c = e^{hL/2} a + p_half (2 N_b − N_y), a the first stage's half step.
            let j = r + i;
            let s = mat_vec(&c.e_half, a.x, a.y) + c.p_half * (2.0 * k2[n + j] - k0[n + j]);
            (tmp[j], tmp[n + j]) = (s.x, s.y);
        }
        nonlinear(3, tmp, k3);
        for i in (0..r).chain(n..n + r) {
            y[i] += h / 6.0 * (k0[i] + 2.0 * (k1[i] + k2[i]) + k3[i]);
        }
        for (i, c) in modes.iter().enumerate() {
            let j = r + i;
            let [w1, w2, w3] = &c.weights;
            let u = mat_vec(&c.e_full, y[j], y[n + j])
                + w1 * k0[n + j]
                + w2 * (k1[n + j] + k2[n + j])
                + w3 * k3[n + j];
            (y[j], y[n + j]) = (u.x, u.y);
        }
    }
}

/// m (x0, x1) written out (the same sum per row as nalgebra's product, without
/// its call).
#[inline(always)]
pub(crate) fn mat_vec(m: &Matrix2<f64>, x0: f64, x1: f64) -> Vector2<f64> {
    Vector2::new(
        m[(0, 0)] * x0 + m[(0, 1)] * x1,
        m[(1, 0)] * x0 + m[(1, 1)] * x1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Classical RK4 on the full derivative (the reference the old integrator used).
    fn rk4_step<F: FnMut(f64, &[f64], &mut [f64])>(y: &mut [f64], t: f64, h: f64, mut f: F) {
        let n = y.len();
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut tmp = vec![0.0; n];
        f(t, y, &mut k1);
        (0..n).for_each(|i| tmp[i] = y[i] + 0.5 * h * k1[i]);
        f(t + 0.5 * h, &tmp, &mut k2);
        (0..n).for_each(|i| tmp[i] = y[i] + 0.5 * h * k2[i]);
        f(t + 0.5 * h, &tmp, &mut k3);
        (0..n).for_each(|i| tmp[i] = y[i] + h * k3[i]);
        f(t + h, &tmp, &mut k4);
        (0..n).for_each(|i| y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    }

    /// The on-sleeper vertical mode 1 of Appendix B (ζ ≈ 55, c/m = 1e5 1/s) and the
    /// mid-span mode 2 (40 kg, 1148 Hz, ζ = 0.022).
    const OVERDAMPED: ModalTerm = ModalTerm {
        mass: 300.0,
        stiffness: 247e6,
        damping: 30.0e6,
    };
    const LIGHT: ModalTerm = ModalTerm {
        mass: 40.0,
        stiffness: 2075e6,
        damping: 400000.0,
    };

    fn stage_time(stage: usize) -> f64 {
        [0.0, 0.5, 0.5, 1.0][stage]
    }

    #[test]
    fn phi_functions_are_the_scalar_closed_forms_on_a_diagonal() {
        // φ1 = (e^z − 1)/z, φ2 = (e^z − 1 − z)/z², φ3 = (e^z − 1 − z − z²/2)/z³
        // at z = −2.5 and 0.7 (no cancellation there): round-off, 1e-13.
        let (z1, z2) = (-2.5_f64, 0.7_f64);
        let [e, p1, p2, p3] = phi_functions(&Matrix2::new(z1, 0.0, 0.0, z2));
        for (i, z) in [z1, z2].into_iter().enumerate() {
            let ez = z.exp();
            let want = [
                ez,
                (ez - 1.0) / z,
                (ez - 1.0 - z) / (z * z),
                (ez - 1.0 - z - z * z / 2.0) / (z * z * z),
            ];
            for (m, w) in [e, p1, p2, p3].iter().zip(want) {
                assert!(
                    (m[(i, i)] - w).abs() < 1e-13 * w.abs(),
                    "{z}: {} vs {w}",
                    m[(i, i)]
                );
            }
            assert!(e[(0, 1)].abs() < 1e-15 && p3[(1, 0)].abs() < 1e-15);
        }
    }

    /// Exact response of m q̈ + c q̇ + k q = F0 + F1 cos(Ω t) from (q0, v0): the
    /// particular solution plus the free response (complex eigenvalues or real).
    fn exact(
        t: &ModalTerm,
        (q0, v0): (f64, f64),
        f0: f64,
        f1: f64,
        big_omega: f64,
        time: f64,
    ) -> (f64, f64) {
        use num_complex::Complex64 as C;
        let (m, k, c) = (t.mass, t.stiffness, t.damping);
        // Particular: F0/k + Re(X e^{jΩt}), X = F1 / (k − mΩ² + jcΩ).
        let x = C::new(f1, 0.0) / C::new(k - m * big_omega * big_omega, c * big_omega);
        let jw = C::new(0.0, big_omega);
        let part = |s: f64| -> (f64, f64) {
            let e = (jw * s).exp();
            (f0 / k + (x * e).re, (x * jw * e).re)
        };
        let (p0, pv0) = part(0.0);
        let (a0, b0) = (q0 - p0, v0 - pv0);
        // Free response with roots λ± of mλ² + cλ + k = 0 (complex arithmetic works
        // for both the under- and overdamped case, distinct roots).
        let disc = C::new(c * c - 4.0 * m * k, 0.0).sqrt();
        let (l1, l2) = ((-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m));
        let a1 = (b0 - l2 * a0) / (l1 - l2);
        let a2 = C::new(a0, 0.0) - a1;
        let (e1, e2) = ((l1 * time).exp(), (l2 * time).exp());
        let (pq, pv) = part(time);
        (
            pq + (a1 * e1 + a2 * e2).re,
            pv + (a1 * l1 * e1 + a2 * l2 * e2).re,
        )
    }

    /// Integrates one mode under F0 + F1 cos(Ωt) (the forcing in N) to `time`.
    fn integrate_mode(
        t: &ModalTerm,
        y0: (f64, f64),
        f0: f64,
        f1: f64,
        om: f64,
        h: f64,
        time: f64,
    ) -> (f64, f64) {
        let mut s = ExpRk4::new(1, 0, &[*t], h);
        let mut y = [y0.0, y0.1];
        let steps = (time / h).round() as usize;
        for n in 0..steps {
            let t0 = n as f64 * h;
            s.step(&mut y, |stage, _, dy| {
                dy[0] = 0.0;
                dy[1] = (f0 + f1 * (om * (t0 + stage_time(stage) * h)).cos()) / t.mass;
            });
        }
        (y[0], y[1])
    }

    #[test]
    fn exact_for_a_free_mode_and_a_constant_force() {
        // The linear part is propagated exactly and a constant forcing is integrated
        // exactly (φ-weights sum to φ1): the closed form to round-off (1e-10 of the
        // scale) at any step, including h = 1e-4 s where λh = −10 for the overdamped
        // mode (classical RK4's limit is 2.78).
        for t in [OVERDAMPED, LIGHT] {
            let f0 = 5e4;
            let q_scale = f0 / t.stiffness;
            for h in [1e-5, 1e-4] {
                let time = 200.0 * h;
                let (q, v) = integrate_mode(&t, (0.0, 1e-3), f0, 0.0, 0.0, h, time);
                let (qe, ve) = exact(&t, (0.0, 1e-3), f0, 0.0, 0.0, time);
                assert!(
                    (q - qe).abs() < 1e-10 * q_scale,
                    "{t:?} {h}: q {q:e} vs {qe:e}"
                );
                assert!(
                    (v - ve).abs() < 1e-10 * 1e-3,
                    "{t:?} {h}: v {v:e} vs {ve:e}"
                );
            }
        }
    }

    #[test]
    fn fourth_order_under_a_harmonic_force() {
        // Harmonic forcing at 150 Hz, the corrugation band: the error against the
        // closed form falls by 2^4 = 16 per halving of h (within 14-18: the
        // asymptotic range), and is below 1e-6 of the forced amplitude at 1e-4 s.
        // The overdamped mode follows its forcing quasi-statically, so its error is
        // at round-off already (measured 4e-15 m at 2e-4 s, 1e-8 of the amplitude):
        // only the bound applies there.
        for (t, order_test) in [(OVERDAMPED, false), (LIGHT, true)] {
            let (f1, om) = (1e4, 2.0 * std::f64::consts::PI * 150.0);
            let amp = f1 / (t.stiffness - t.mass * om * om).hypot(t.damping * om);
            let time = 0.02;
            let (qe, _) = exact(&t, (0.0, 0.0), 0.0, f1, om, time);
            let err = |h| (integrate_mode(&t, (0.0, 0.0), 0.0, f1, om, h, time).0 - qe).abs();
            let (e1, e2) = (err(2e-4), err(1e-4));
            let ratio = e1 / e2;
            eprintln!("{t:?}: error {e1:e} -> {e2:e}, ratio {ratio:.2}");
            assert!(!order_test || (14.0..18.0).contains(&ratio), "{ratio}");
            assert!(e2 < 1e-6 * amp, "{e2:e} vs {amp:e}");
        }
    }

    #[test]
    fn stable_where_classical_rk4_diverges() {
        // The overdamped mode under a constant force at h = 4e-5 s (λh = −4): RK4
        // diverges (|R(−4)| = 1.67 per step), the exponential scheme settles on the
        // static deflection F/k.
        let (t, f0, h) = (OVERDAMPED, 5e4, 4e-5);
        let mut y = [0.0, 0.0];
        for _ in 0..2000 {
            rk4_step(&mut y, 0.0, h, |_, y, dy| {
                dy[0] = y[1];
                dy[1] = (f0 - t.damping * y[1] - t.stiffness * y[0]) / t.mass;
            });
        }
        assert!(!y[0].is_finite() || y[0].abs() > 1e3, "RK4 {y:?}");
        // After 0.4 s (3.3 slow time constants k/c) the closed form, to round-off
        // amplified by the 1/(1 − e^{λ_slow h}) ≈ 3000 of the quasi-static fixed
        // point (1e-9 of F/k).
        let (q, _) = integrate_mode(&t, (0.0, 0.0), f0, 0.0, 0.0, h, 0.4);
        let (qe, _) = exact(&t, (0.0, 0.0), f0, 0.0, 0.0, 0.4);
        assert!((q - qe).abs() < 1e-9 * f0 / t.stiffness, "{q:e} vs {qe:e}");
    }

    #[test]
    fn coupled_system_matches_classical_rk4_at_a_small_step() {
        // A 400 kg mass on a 1.2e9 N/m contact spring on the light mode, the spring
        // force in N (explicit, as the contact in the 3D model) with a 120 Hz
        // profile under the spring: the exponential scheme at 4e-5 s against
        // classical RK4 on the full system at 2.5e-6 s (an independent reference,
        // converged to ~1e-10). Agreement to 1e-4 of the force amplitude: the
        // explicit coupling's error at ω h ≈ 0.4.
        let (mw, kh, t) = (400.0, 1.2e9, LIGHT);
        let om = 2.0 * std::f64::consts::PI * 120.0;
        let hz = |time: f64| 1e-6 * (om * time).sin();
        // State: [z_wheel, q_rail, ż_wheel, q̇_rail]; force = kh (z − q − h(t)).
        let force = |time: f64, y: &[f64]| kh * (y[0] - y[1] - hz(time));
        let time: f64 = 0.05;
        let mut reference = [0.0; 4];
        let href: f64 = 2.5e-6;
        for n in 0..(time / href).round() as usize {
            rk4_step(&mut reference, n as f64 * href, href, |tt, y, dy| {
                let f = force(tt, y);
                dy[0] = y[2];
                dy[1] = y[3];
                dy[2] = -f / mw;
                dy[3] = (f - t.damping * y[3] - t.stiffness * y[1]) / t.mass;
            });
        }
        let h = 4e-5;
        let mut s = ExpRk4::new(2, 1, &[t], h);
        let mut y = [0.0; 4];
        for n in 0..(time / h).round() as usize {
            let t0 = n as f64 * h;
            s.step(&mut y, |stage, y, dy| {
                let f = force(t0 + stage_time(stage) * h, y);
                dy[0] = y[2];
                dy[1] = 0.0;
                dy[2] = -f / mw;
                dy[3] = f / t.mass;
            });
        }
        let (f_ref, f_got) = (force(time, &reference), force(time, &y));
        let amp = 1e-6 * kh;
        assert!(
            (f_ref - f_got).abs() < 1e-4 * amp,
            "{f_got} vs {f_ref} (amplitude {amp})"
        );
    }
}
