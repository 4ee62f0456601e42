//! Exact discretisation of one mode of the 2D model for a sampled profile.
//!
//! Each pass at speed V drives every mode i from rest at the start of the profile:
//!
//!   üᵢ + 2ζᵢωᵢ u̇ᵢ + ωᵢ² uᵢ = −Kcᵢ ωᵢ² z(V t)                          (Eq. 6, 24)
//!
//! (uᵢ = (1 − pᵢ) y_vi, the mode's share of the contact deflection, in metres of
//! profile). The profile is known at samples x_k = kΔx, i.e. at times t_k = kh with
//! h = Δx/V. Between samples the input is taken as piecewise linear (first-order
//! hold), and the state is advanced exactly for that input:
//!
//!   x_{k+1} = Φ x_k + Γa z_k + Γb z_{k+1},   x = (u, u̇/ω),
//!
//! with Φ = e^{Aθ}, θ = ωh, and Γa, Γb from the exponential of the augmented matrix
//! [[Aθ, Bθ, 0], [0, 0, 1], [0, 0, 0]] (the input and its slope as extra states).
//! A zero-order hold (input constant over a sample) would delay the response by
//! half a sample, h/2; near resonance that phase error biases the growth by per cents
//! at 100 samples per wavelength (see the tests).
//!
//! For speed the state recursion is run in its equivalent direct form (by
//! Cayley–Hamilton, Φ² − tr Φ Φ + det Φ I = 0):
//!
//!   u_k = n₀ z_k + n₁ z_{k−1} + n₂ z_{k−2} + a₁ u_{k−1} − a₂ u_{k−2},   k ≥ 2,
//!
//! with u₀ = 0 (rest) and u₁ = Γa₁ z₀ + Γb₁ z₁ from the state form.

use nalgebra::Matrix4;

/// How the input is held between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// Piecewise-linear input: exact for a linearly interpolated profile.
    FirstOrder,
    /// Piecewise-constant input (only for comparison; biased by a half-sample delay).
    ZeroOrder,
}

/// Discrete coefficients of one mode at one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeStep {
    /// u₁ = g_a z₀ + g_b z₁ (first step from rest).
    pub g_a: f64,
    pub g_b: f64,
    /// Numerator n₀, n₁, n₂ of the direct form.
    pub n: [f64; 3],
    /// Denominator: u_k = … + a₁ u_{k−1} − a₂ u_{k−2}; a₁ = tr Φ, a₂ = det Φ.
    pub a1: f64,
    pub a2: f64,
}

/// The exact state-space step of one mode: x_{k+1} = Φ x_k + Γa z_k + Γb z_{k+1},
/// state x = (u, u̇/ω) (dimensionless time τ = ωt), input z scaled by Kc inside Γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateStep {
    pub phi: [[f64; 2]; 2],
    pub ga: [f64; 2],
    pub gb: [f64; 2],
}

impl StateStep {
    /// Φ, Γa, Γb for modal sensitivity `kc`, natural frequency `omega` (rad/s),
    /// damping ratio `zeta`, time step `h` (s) = Δx/V.
    pub fn new(kc: f64, omega: f64, zeta: f64, h: f64, hold: Hold) -> Self {
        if zeta < 1.0 && hold == Hold::FirstOrder {
            Self::closed_form(kc, omega * h, zeta)
        } else {
            Self::by_matrix_exponential(kc, omega * h, zeta, hold)
        }
    }

    /// The general route: exponential of the augmented matrix
    /// [[Aθ, Bθ, 0], [0, 0, 1], [0, 0, 0]] (input and its slope per step as states).
    pub fn by_matrix_exponential(kc: f64, theta: f64, zeta: f64, hold: Hold) -> Self {
        // A = [[0, 1], [−1, −2ζ]], B = [0, −Kc] (input z).
        let mut m = Matrix4::<f64>::zeros();
        m[(0, 1)] = theta;
        m[(1, 0)] = -theta;
        m[(1, 1)] = -2.0 * zeta * theta;
        m[(1, 2)] = -kc * theta;
        m[(2, 3)] = 1.0;
        let e = m.exp();
        let phi = [[e[(0, 0)], e[(0, 1)]], [e[(1, 0)], e[(1, 1)]]];
        // x(h) = Φx₀ + E₀₂ z₀ + E₀₃ (z₁ − z₀) for a linear input; E₀₂ z₀ for a held one.
        let (ga, gb) = match hold {
            Hold::FirstOrder => (
                [e[(0, 2)] - e[(0, 3)], e[(1, 2)] - e[(1, 3)]],
                [e[(0, 3)], e[(1, 3)]],
            ),
            Hold::ZeroOrder => ([e[(0, 2)], e[(1, 2)]], [0.0, 0.0]),
        };
        StateStep { phi, ga, gb }
    }

    /// Closed form for an underdamped mode (ζ < 1), first-order hold — the same
    /// quantities as [`StateStep::by_matrix_exponential`] without its cost
    /// (tens of µs a pass): with β = √(1 − ζ²), E = e^{−ζθ},
    /// Φ = E [[c + ζs/β, s/β], [−s/β, c − ζs/β]] (c = cos βθ, s = sin βθ),
    /// ∫₀^θ e^{Aτ}dτ = A⁻¹(Φ − I), ∫₀^θ e^{Aσ}(θ − σ)dσ = A⁻¹[A⁻¹(Φ − I) − θI],
    /// A⁻¹ = [[−2ζ, −1], [1, 0]]. The cancellation in A⁻¹(Φ − I) − θI costs
    /// ~ε/θ² relative (3e-14 at θ = 0.06), far below anything the model resolves.
    fn closed_form(kc: f64, theta: f64, zeta: f64) -> Self {
        let beta = (1.0 - zeta * zeta).sqrt();
        let e = (-zeta * theta).exp();
        let (s, c) = (beta * theta).sin_cos();
        let phi = [
            [e * (c + zeta / beta * s), e * s / beta],
            [-e * s / beta, e * (c - zeta / beta * s)],
        ];
        let inv_a = |v: [f64; 2]| [-2.0 * zeta * v[0] - v[1], v[0]];
        // (Φ − I) B with B = [0, −Kc]: −Kc times the second column of Φ − I;
        // Φ₂₂ − 1 formed without cancelling against 1.
        let half = (0.5 * beta * theta).sin();
        let phi22_m1 =
            (-zeta * theta).exp_m1() * (c - zeta / beta * s) - 2.0 * half * half - zeta / beta * s;
        let pb = [-kc * phi[0][1], -kc * phi22_m1];
        let m0 = inv_a(pb); // ∫ e^{Aτ}dτ B
        let theta_b = [0.0, -kc * theta];
        let inner = [m0[0] - theta_b[0], m0[1] - theta_b[1]];
        let m1 = inv_a(inner); // ∫ e^{Aσ}(θ − σ)dσ B
        let gb = [m1[0] / theta, m1[1] / theta];
        let ga = [m0[0] - gb[0], m0[1] - gb[1]];
        StateStep { phi, ga, gb }
    }
}

impl ModeStep {
    /// Direct-form coefficients of the mode (see [`StateStep::new`]).
    pub fn new(kc: f64, omega: f64, zeta: f64, h: f64, hold: Hold) -> Self {
        let StateStep { phi, ga, gb } = StateStep::new(kc, omega, zeta, h, hold);
        // U/Z = c adj(zI − Φ)(Γa + zΓb)/det(zI − Φ), c = [1, 0].
        let n0 = gb[0];
        let n1 = ga[0] - phi[1][1] * gb[0] + phi[0][1] * gb[1];
        let n2 = phi[0][1] * ga[1] - phi[1][1] * ga[0];
        ModeStep {
            g_a: ga[0],
            g_b: gb[0],
            n: [n0, n1, n2],
            a1: phi[0][0] + phi[1][1],
            a2: phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0],
        }
    }

    /// Response u of the mode to profile `z` from rest, written to `u`
    /// (same length as `z`, at least 2 samples).
    pub fn respond(&self, z: &[f64], u: &mut [f64]) {
        let n = z.len();
        debug_assert_eq!(u.len(), n);
        if n == 0 {
            return;
        }
        u[0] = 0.0;
        if n == 1 {
            return;
        }
        u[1] = self.g_a * z[0] + self.g_b * z[1];
        let [n0, n1, n2] = self.n;
        let (a1, a2) = (self.a1, self.a2);
        let (mut u1, mut u2) = (u[1], u[0]);
        // The loop is latency-bound on a₁u_{k−1}; the input part and a₂u_{k−2} are
        // formed off the critical path.
        for k in 2..n {
            let f = n0 * z[k] + n1 * z[k - 1] + n2 * z[k - 2] - a2 * u2;
            let uk = f + a1 * u1;
            u[k] = uk;
            u2 = u1;
            u1 = uk;
        }
    }

    /// One pass of a single-mode model fused with the wear update (Eq. 20, 22):
    /// z ← z + A·Kb·(z + u), i.e. α z + Kb u per represented pass for A = 1.
    /// In place; the previous inputs are kept in registers.
    pub fn pass_in_place(&self, z: &mut [f64], gain: f64) {
        let n = z.len();
        if n < 2 {
            return;
        }
        let [n0, n1, n2] = self.n;
        let (a1, a2) = (self.a1, self.a2);
        let (z0, z1) = (z[0], z[1]);
        let u1_first = self.g_a * z0 + self.g_b * z1;
        z[0] = z0 + gain * z0;
        z[1] = z1 + gain * (z1 + u1_first);
        let (mut zm1, mut zm2) = (z1, z0);
        let (mut u1, mut u2) = (u1_first, 0.0);
        for zk in z.iter_mut().skip(2) {
            let zc = *zk;
            let f = n0 * zc + n1 * zm1 + n2 * zm2 - a2 * u2;
            let uk = f + a1 * u1;
            *zk = zc + gain * (zc + uk);
            zm2 = zm1;
            zm1 = zc;
            u2 = u1;
            u1 = uk;
        }
    }
}

/// One pass of an M-mode model fused with the wear update, in place: the modes'
/// recursions (each [`ModeStep::respond`]'s, operation for operation) run side by
/// side in one sweep, so their latency chains overlap and no response vector is
/// written, and z ← z + gain·(z + Σ uᵢ) with the sum in mode order. Bit for bit the
/// result of `respond` per mode followed by that update (test
/// `fused_modes_equal_respond_then_update`).
pub fn pass_in_place_modes<const M: usize>(steps: &[ModeStep; M], z: &mut [f64], gain: f64) {
    let n = z.len();
    if n < 2 {
        let zero = [0.0; M];
        for zk in z.iter_mut() {
            *zk += gain * (*zk + zero.iter().sum::<f64>());
        }
        return;
    }
    let (z0, z1) = (z[0], z[1]);
    let mut u1 = [0.0; M];
    for (u, s) in u1.iter_mut().zip(steps) {
        *u = s.g_a * z0 + s.g_b * z1;
    }
    let mut u2 = [0.0; M];
    z[0] += gain * (z0 + u2.iter().sum::<f64>());
    z[1] += gain * (z1 + u1.iter().sum::<f64>());
    let n0: [f64; M] = std::array::from_fn(|i| steps[i].n[0]);
    let n1: [f64; M] = std::array::from_fn(|i| steps[i].n[1]);
    let n2: [f64; M] = std::array::from_fn(|i| steps[i].n[2]);
    let a1: [f64; M] = std::array::from_fn(|i| steps[i].a1);
    let a2: [f64; M] = std::array::from_fn(|i| steps[i].a2);
    let (mut zm1, mut zm2) = (z1, z0);
    for zk in z.iter_mut().skip(2) {
        let zc = *zk;
        let mut uk = [0.0; M];
        for i in 0..M {
            let f = n0[i] * zc + n1[i] * zm1 + n2[i] * zm2 - a2[i] * u2[i];
            uk[i] = f + a1[i] * u1[i];
        }
        *zk += gain * (zc + uk.iter().sum::<f64>());
        zm2 = zm1;
        zm1 = zc;
        u2 = u1;
        u1 = uk;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KC: f64 = 0.785;
    const OMEGA: f64 = 850.0;
    const ZETA: f64 = 0.014;

    #[test]
    fn step_response_matches_closed_form() {
        // z = 1 from t = 0 (a linear interpolant of constant samples is constant):
        // u(t) = −Kc [1 − e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t)], exact at samples.
        let h = 1e-4;
        let s = ModeStep::new(KC, OMEGA, ZETA, h, Hold::FirstOrder);
        let z = vec![1.0; 5000];
        let mut u = vec![0.0; z.len()];
        s.respond(&z, &mut u);
        let wd = OMEGA * (1.0 - ZETA * ZETA).sqrt();
        for (k, &uk) in u.iter().enumerate().step_by(97) {
            let t = k as f64 * h;
            let exact = -KC
                * (1.0
                    - (-ZETA * OMEGA * t).exp()
                        * ((wd * t).cos() + ZETA * OMEGA / wd * (wd * t).sin()));
            // Rounding only: 5000 steps of a recursion with |poles| < 1, ~1e-13.
            assert!((uk - exact).abs() < 1e-11, "k={k}: {uk} vs {exact}");
        }
    }

    #[test]
    fn ramp_response_matches_closed_form() {
        // z = t/T (exactly linear, so the first-order hold is exact): the particular
        // solution −Kc(t − 2ζ/ω)/T plus the homogeneous part from rest.
        let h = 7e-5;
        let big_t = 0.1;
        let s = ModeStep::new(KC, OMEGA, ZETA, h, Hold::FirstOrder);
        let z: Vec<f64> = (0..4000).map(|k| k as f64 * h / big_t).collect();
        let mut u = vec![0.0; z.len()];
        s.respond(&z, &mut u);
        let wd = OMEGA * (1.0 - ZETA * ZETA).sqrt();
        let c1 = -2.0 * ZETA / OMEGA * KC / big_t; // u_p(0) = −Kc(−2ζ/ω)/T = −c1
        for (k, &uk) in u.iter().enumerate().step_by(101) {
            let t = k as f64 * h;
            let up = -KC * (t - 2.0 * ZETA / OMEGA) / big_t;
            // Homogeneous part with u(0) = 0, u̇(0) = 0: A = −u_p(0), B from u̇.
            let a = c1;
            let dup = -KC / big_t;
            let b = (-dup + ZETA * OMEGA * a) / wd;
            let uh = (-ZETA * OMEGA * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
            let exact = up + uh;
            assert!((uk - exact).abs() < 1e-12, "k={k}: {uk} vs {exact}");
        }
    }

    #[test]
    fn closed_form_equals_matrix_exponential() {
        for theta in [1e-3, 0.02, 0.057, 0.3, 2.0] {
            for zeta in [0.001, 0.014, 0.3, 0.9] {
                let a = StateStep::closed_form(KC, theta, zeta);
                let b = StateStep::by_matrix_exponential(KC, theta, zeta, Hold::FirstOrder);
                let (fa, fb) = (
                    [
                        a.phi[0][0],
                        a.phi[0][1],
                        a.phi[1][0],
                        a.phi[1][1],
                        a.ga[0],
                        a.ga[1],
                        a.gb[0],
                        a.gb[1],
                    ],
                    [
                        b.phi[0][0],
                        b.phi[0][1],
                        b.phi[1][0],
                        b.phi[1][1],
                        b.ga[0],
                        b.ga[1],
                        b.gb[0],
                        b.gb[1],
                    ],
                );
                for (x, y) in fa.iter().zip(&fb) {
                    // The closed form cancels O(Kcθ) terms down to O(Kcθ²) in
                    // A⁻¹(Φ − I) − θI: relative error ~ε/θ² (2e-10 at θ = 1e-3,
                    // 7e-14 at the case study's θ = 0.057), plus ~ε of the O(1) norm.
                    let tol = (f64::EPSILON / (theta * theta)) * y.abs() + 1e-14;
                    assert!((x - y).abs() <= tol, "θ={theta} ζ={zeta}: {x} vs {y}");
                }
            }
        }
    }

    #[test]
    fn fused_pass_equals_respond_then_update() {
        let s = ModeStep::new(KC, OMEGA, ZETA, 6.6e-5, Hold::FirstOrder);
        let z: Vec<f64> = (0..500).map(|k| (k as f64 * 0.37).sin() * 1e-6).collect();
        let mut u = vec![0.0; z.len()];
        s.respond(&z, &mut u);
        let mut fused = z.clone();
        s.pass_in_place(&mut fused, 2.4e-6);
        for k in 0..z.len() {
            let expected = z[k] + 2.4e-6 * (z[k] + u[k]);
            assert_eq!(fused[k], expected, "k={k}");
        }
    }

    #[test]
    fn fused_modes_equal_respond_then_update() {
        // The fused M-mode sweep against the two-step route the run used before it
        // (respond per mode, then the summed update), bit for bit, for 1-4 modes
        // and a two-sample profile.
        let modes = [
            ModeStep::new(KC, OMEGA, ZETA, 6.6e-5, Hold::FirstOrder),
            ModeStep::new(0.4, 2900.0, 0.05, 6.6e-5, Hold::FirstOrder),
            ModeStep::new(0.2, 5200.0, 0.3, 6.6e-5, Hold::FirstOrder),
            ModeStep::new(0.1, 400.0, 1.5, 6.6e-5, Hold::FirstOrder),
        ];
        let gain = 2.4e-6;
        let reference = |steps: &[ModeStep], z: &[f64]| -> Vec<f64> {
            let responses: Vec<Vec<f64>> = steps
                .iter()
                .map(|s| {
                    let mut u = vec![0.0; z.len()];
                    s.respond(z, &mut u);
                    u
                })
                .collect();
            let mut out = z.to_vec();
            for (k, zk) in out.iter_mut().enumerate() {
                let sum: f64 = responses.iter().map(|u| u[k]).sum();
                *zk += gain * (*zk + sum);
            }
            out
        };
        for len in [2, 3, 777] {
            let z: Vec<f64> = (0..len).map(|k| (k as f64 * 0.37).sin() * 1e-6).collect();
            let mut two = z.clone();
            pass_in_place_modes::<2>(&[modes[0], modes[1]], &mut two, gain);
            assert_eq!(two, reference(&modes[..2], &z), "2 modes, {len}");
            let mut three = z.clone();
            pass_in_place_modes::<3>(&[modes[0], modes[1], modes[2]], &mut three, gain);
            assert_eq!(three, reference(&modes[..3], &z), "3 modes, {len}");
            let mut four = z.clone();
            pass_in_place_modes::<4>(&modes, &mut four, gain);
            assert_eq!(four, reference(&modes, &z), "4 modes, {len}");
        }
    }
}
