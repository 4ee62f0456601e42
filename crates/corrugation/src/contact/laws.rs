//! Closed-form creep-force laws: linear Kalker, Shen–Hedrick–Elkins and Polach.
//!
//! **Linear** (Kalker 1967/1990), with c² = ab:
//! `Fx = −G c² C11 ξ`, `Fy = −G c² C22 η − G c³ C23 φ`, `Mz = G c³ C23 η − G c⁴ C33 φ`
//! (C33 of the exact theory, CONTACT's half-space solver, see [`super::kalker`]).
//!
//! **Shen–Hedrick–Elkins** (Shen, Hedrick & Elkins 1983, 8th IAVSD Symposium): the
//! linear resultant F_l = |(Fx, Fy)| is limited with Johnson–Vermeulen's cubic,
//! `F_r = μN [u − u²/3 + u³/27]` for u = F_l/(μN) < 3, else `F_r = μN`, and Mz is
//! scaled by F_r/F_l. The original law also scales Fx, Fy by F_r/F_l, so in full
//! sliding the force keeps the direction (C11 ξ, C22 η) instead of the slip's. Here
//! the direction is that of the linear forces with the coefficients rescaled as
//! CONTACT's large-creepage correction rescales FASTSIM's flexibilities
//! ([`super::flexibility`]), with weight min(1, u/3): linear Kalker at small creepage,
//! along the rigid slip from SHE's own full sliding (u = 3) on. For a creepage along
//! one axis u/3 equals CONTACT's weight f_crp/3, and the direction is unchanged.
//!
//! **Polach** (Polach 1999, Proc. IMechE F; Polach 2005, Wear 258, 992–1000), with
//! s = |(ξ, η)|, shear-stress gradient ε = G π a b C s / (4 μ N) where
//! C = √((C11 ξ/s)² + (C22 η/s)²):
//! `F = (2 μ N / π) [kA ε / (1 + (kA ε)²) + arctan(kS ε)]`, Fx = −F ξ/s, Fy = −F η/s,
//! with falling friction μ = μ0 [(1 − A) e^{−B w} + A], w = s V the slip velocity.
//! For kA = kS = 1 the initial slope is Kalker's; in general it is (kA + kS)/2 times
//! Kalker's (Polach's reduction). Spin adds the lateral force of Polach (2000,
//! Veh. Syst. Dyn. Suppl. 33):
//! `s_yC = η + φ a` if |η + φ a| > |η| else η, `s_C = |(ξ, s_yC)|`,
//! `ε_M = (8/3) G b √(ab) C23 s_C / (μ N (1 + 6.3 (1 − e^{−a/b})))`,
//! `δ = (ε_M² − 1)/(ε_M² + 1)`,
//! `K_M = |ε_M| (δ³/3 − δ²/2 + 1/6) − ⅓ (1 − δ²)^{3/2}`,
//! `Fy_S = (9/16) a μ N K_M (1 + 6.3 (1 − e^{−a/b})) φ / s_C`,
//! whose small-creep limit is Kalker's −G c³ C23 φ (checked by a test). Polach's model
//! gives no spin moment; Mz here is the linear moment scaled by |F|/|F_linear| like SHE.
//!
//! Published parameter sets (Polach 2005, Table 2, locomotive measurements):
//! dry kA = 1.00, kS = 0.40, A = 0.40, B = 0.60 s/m (μ0 = 0.55); wet kA = 0.30,
//! kS = 0.10, A = 0.40, B = 0.20 s/m (μ0 = 0.30). The μ0 of a set is informative: the
//! laws take μ0 from [`ContactInput::mu`]. These values are quoted from memory of the
//! paper and were not re-checked against the original in this project.

use super::flexibility::Flexibilities;
use super::kalker::{kalker_unchecked, KalkerCoefficients};
use super::{ContactForces, ContactInput};
use crate::error::{require_in_range, require_positive, Error, Result};
use std::f64::consts::PI;

/// Linear Kalker forces (N, N m) for coefficients `k`, without validation.
fn linear_forces(input: &ContactInput, k: &KalkerCoefficients) -> (f64, f64, f64) {
    let g = input.material.shear_modulus_pa;
    let c2 = input.ab();
    let c3 = c2 * c2.sqrt();
    let cr = &input.creepage;
    let fx = -g * c2 * k.c11 * cr.xi;
    let fy = -g * c2 * k.c22 * cr.eta - g * c3 * k.c23 * cr.phi_per_m;
    let mz = g * c3 * k.c23 * cr.eta - g * c2 * c2 * k.c33 * cr.phi_per_m;
    (fx, fy, mz)
}

fn coefficients(input: &ContactInput) -> KalkerCoefficients {
    kalker_unchecked(input.a_m, input.b_m, input.material.poisson_ratio)
}

/// Kalker's linear theory.
pub fn linear(input: &ContactInput) -> Result<ContactForces> {
    input.validate()?;
    let (fx, fy, mz) = linear_forces(input, &coefficients(input));
    Ok(ContactForces::new(fx, fy, mz, input))
}

/// [`linear`] with precomputed coefficients (input validated here too).
pub fn linear_with(input: &ContactInput, k: &KalkerCoefficients) -> Result<ContactForces> {
    input.validate()?;
    let (fx, fy, mz) = linear_forces(input, k);
    Ok(ContactForces::new(fx, fy, mz, input))
}

/// Johnson–Vermeulen saturation u − u²/3 + u³/27 (u < 3), 1 beyond.
fn johnson_vermeulen(u: f64) -> f64 {
    if u < 3.0 {
        u - u * u / 3.0 + u * u * u / 27.0
    } else {
        1.0
    }
}

/// Shen–Hedrick–Elkins (1983).
pub fn shen_hedrick_elkins(input: &ContactInput) -> Result<ContactForces> {
    input.validate()?;
    Ok(she_unchecked(input, &coefficients(input)))
}

/// [`shen_hedrick_elkins`] with precomputed coefficients.
pub fn shen_hedrick_elkins_with(
    input: &ContactInput,
    k: &KalkerCoefficients,
) -> Result<ContactForces> {
    input.validate()?;
    Ok(she_unchecked(input, k))
}

pub(crate) fn she_unchecked(input: &ContactInput, k: &KalkerCoefficients) -> ContactForces {
    let (fx, fy, mz) = linear_forces(input, k);
    let f_lin = (fx * fx + fy * fy).sqrt();
    let limit = input.mu * input.normal_force_n;
    if f_lin == 0.0 {
        return ContactForces::new(fx, fy, mz, input);
    }
    let u = f_lin / limit;
    let f_r = limit * johnson_vermeulen(u);
    let (dx, dy) = she_direction(input, k, (u / 3.0).min(1.0)).unwrap_or((fx, fy));
    let d = dx.hypot(dy);
    ContactForces::new(f_r * dx / d, f_r * dy / d, f_r / f_lin * mz, input)
}

/// Direction of SHE's tangential force: that of the linear forces with Kalker's
/// coefficients rescaled as CONTACT's large-creepage correction rescales FASTSIM's
/// flexibilities (C_i ∝ 1/L_i, [`super::flexibility`]), with weight `weight`:
/// (C11 ξ, C22 η + C23 c φ) at 0, the rigid slip's mean direction at 1. `None` at zero
/// creepage.
fn she_direction(input: &ContactInput, k: &KalkerCoefficients, weight: f64) -> Option<(f64, f64)> {
    let l = Flexibilities::kalker(input, k);
    let lb = l.blended(weight, l.combined(input)?);
    let scaled = KalkerCoefficients {
        c11: k.c11 * l.l1 / lb.l1,
        c22: k.c22 * l.l2 / lb.l2,
        c23: k.c23 * l.l3 / lb.l3,
        ..*k
    };
    let (fx, fy, _) = linear_forces(input, &scaled);
    (fx != 0.0 || fy != 0.0).then_some((fx, fy))
}

/// Parameters of Polach's law (2005): reduction factors kA (adhesion), kS (slip) and
/// falling friction μ = μ0 [(1 − A) e^{−B w} + A].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolachParams {
    pub k_a: f64,
    pub k_s: f64,
    /// A = μ∞/μ0 ∈ [0, 1]; 1 is constant friction.
    pub friction_ratio_a: f64,
    /// B (s/m), ≥ 0.
    pub friction_decay_b_s_per_m: f64,
}

impl PolachParams {
    /// Polach (2005) dry set (μ0 = 0.55 in the paper).
    pub const DRY: PolachParams = PolachParams {
        k_a: 1.0,
        k_s: 0.4,
        friction_ratio_a: 0.4,
        friction_decay_b_s_per_m: 0.6,
    };
    /// Polach (2005) wet set (μ0 = 0.30 in the paper).
    pub const WET: PolachParams = PolachParams {
        k_a: 0.3,
        k_s: 0.1,
        friction_ratio_a: 0.4,
        friction_decay_b_s_per_m: 0.2,
    };
    /// Polach (1999): no reduction, constant friction; initial slope = Kalker.
    pub const KALKER: PolachParams = PolachParams {
        k_a: 1.0,
        k_s: 1.0,
        friction_ratio_a: 1.0,
        friction_decay_b_s_per_m: 0.0,
    };

    pub fn validate(&self) -> Result<()> {
        require_positive("polach_k_a", self.k_a)?;
        require_positive("polach_k_s", self.k_s)?;
        require_in_range("polach_friction_ratio_a", self.friction_ratio_a, 0.0, 1.0)?;
        if !(self.friction_decay_b_s_per_m >= 0.0) || !self.friction_decay_b_s_per_m.is_finite() {
            return Err(Error::param(
                "polach_friction_decay_b_s_per_m",
                "must be finite and ≥ 0",
            ));
        }
        Ok(())
    }

    /// Friction coefficient at slip velocity `w_m_s` for μ0 = `mu0`.
    pub fn friction(&self, mu0: f64, w_m_s: f64) -> f64 {
        let a = self.friction_ratio_a;
        mu0 * ((1.0 - a) * (-self.friction_decay_b_s_per_m * w_m_s).exp() + a)
    }
}

/// Polach's translational force magnitude for gradient ε.
fn polach_magnitude(limit: f64, eps: f64, p: &PolachParams) -> f64 {
    let ka = p.k_a * eps;
    2.0 * limit / PI * (ka / (1.0 + ka * ka) + (p.k_s * eps).atan())
}

/// Polach (2000) lateral force of spin.
fn polach_spin_force(input: &ContactInput, k: &KalkerCoefficients, mu: f64) -> f64 {
    let cr = &input.creepage;
    let phi = cr.phi_per_m;
    if phi == 0.0 {
        return 0.0;
    }
    let (a, b) = (input.a_m, input.b_m);
    let with_spin = cr.eta + phi * a;
    let s_yc = if with_spin.abs() > cr.eta.abs() {
        with_spin
    } else {
        cr.eta
    };
    let s_c = (cr.xi * cr.xi + s_yc * s_yc).sqrt();
    let shape = 1.0 + 6.3 * (1.0 - (-a / b).exp());
    let q = mu * input.normal_force_n;
    let eps_m = 8.0 / 3.0 * input.material.shear_modulus_pa * b * input.ab().sqrt() * k.c23 * s_c
        / (q * shape);
    let e2 = eps_m * eps_m;
    let delta = (e2 - 1.0) / (e2 + 1.0);
    let one_minus_d2 = (1.0 - delta * delta).max(0.0);
    let k_m = eps_m.abs() * (delta.powi(3) / 3.0 - delta * delta / 2.0 + 1.0 / 6.0)
        - one_minus_d2 * one_minus_d2.sqrt() / 3.0;
    9.0 / 16.0 * a * q * k_m * shape * phi / s_c
}

/// Polach (2005) with falling friction, plus Polach's (2000) spin force.
pub fn polach(input: &ContactInput, params: &PolachParams) -> Result<ContactForces> {
    input.validate()?;
    params.validate()?;
    Ok(polach_unchecked(input, params, &coefficients(input)))
}

/// [`polach`] with precomputed coefficients.
pub fn polach_with(
    input: &ContactInput,
    params: &PolachParams,
    k: &KalkerCoefficients,
) -> Result<ContactForces> {
    input.validate()?;
    params.validate()?;
    Ok(polach_unchecked(input, params, k))
}

pub(crate) fn polach_unchecked(
    input: &ContactInput,
    params: &PolachParams,
    k: &KalkerCoefficients,
) -> ContactForces {
    let (fx, fy) = polach_tangential(input, params, k);
    let (lx, ly, lm) = linear_forces(input, k);
    let f_lin = (lx * lx + ly * ly).sqrt();
    let mz = if f_lin > 0.0 {
        lm * (fx * fx + fy * fy).sqrt() / f_lin
    } else {
        lm
    };
    ContactForces::new(fx, fy, mz, input)
}

/// Polach's tangential forces (Fx, Fy) alone, without the spin moment (for callers
/// that do not use Mz, such as the 3D model's time-stepping loop; inlined there, so
/// that the creepage magnitude its caller has computed is not computed again).
#[inline]
pub(crate) fn polach_tangential(
    input: &ContactInput,
    params: &PolachParams,
    k: &KalkerCoefficients,
) -> (f64, f64) {
    let cr = &input.creepage;
    let s = (cr.xi * cr.xi + cr.eta * cr.eta).sqrt();
    let mu = params.friction(input.mu, s * input.speed_m_s);
    let (mut fx, mut fy) = (0.0, 0.0);
    if s > 0.0 {
        let (ux, uy) = (cr.xi / s, cr.eta / s);
        let c = ((k.c11 * ux).powi(2) + (k.c22 * uy).powi(2)).sqrt();
        let limit = mu * input.normal_force_n;
        let eps = input.material.shear_modulus_pa * PI * input.ab() * c * s / (4.0 * limit);
        let f = polach_magnitude(limit, eps, params);
        fx = -f * ux;
        fy = -f * uy;
    }
    fy += polach_spin_force(input, k, mu);
    (fx, fy)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::Creepage;
    use super::*;

    #[test]
    fn small_creep_limit_is_linear_kalker() {
        // At creepages 1e-7 the saturated laws deviate from linear by O(F/μN) ≈ 4e-4
        // (SHE: u/3) — inside the 1e-3.
        for (xi, eta) in [(1e-7, 0.0), (0.0, -1e-7), (6e-8, 8e-8)] {
            let inp = with_creepage(xi, eta, 0.0);
            let lin = linear(&inp).unwrap();
            let she = shen_hedrick_elkins(&inp).unwrap();
            assert!((she.fx_n - lin.fx_n).abs() <= 1e-3 * lin.tangential_n());
            assert!((she.fy_n - lin.fy_n).abs() <= 1e-3 * lin.tangential_n());
            // Polach puts the force along the creepage with the magnitude of Kalker's
            // (C = √((C11 ξ/s)² + (C22 η/s)²)): magnitude always, components when pure.
            let p = polach(&inp, &PolachParams::KALKER).unwrap();
            assert!(rel(p.tangential_n(), lin.tangential_n()) < 1e-3);
            if xi == 0.0 || eta == 0.0 {
                assert!((p.fx_n - lin.fx_n).abs() <= 1e-3 * lin.tangential_n());
                assert!((p.fy_n - lin.fy_n).abs() <= 1e-3 * lin.tangential_n());
            }
            // Polach's published sets: initial slope (kA + kS)/2 × Kalker.
            for p in [PolachParams::DRY, PolachParams::WET] {
                let f = polach(&inp, &p).unwrap();
                let k0 = 0.5 * (p.k_a + p.k_s);
                assert!(rel(f.tangential_n(), k0 * lin.tangential_n()) < 1e-3);
            }
        }
    }

    #[test]
    fn polach_spin_force_small_creep_is_kalker() {
        // Pure small spin: Fy → −G c³ C23 φ.
        let inp = with_creepage(0.0, 0.0, 1e-5);
        let lin = linear(&inp).unwrap();
        let f = polach(&inp, &PolachParams::KALKER).unwrap();
        assert!(rel(f.fy_n, lin.fy_n) < 1e-3, "{} vs {}", f.fy_n, lin.fy_n);
        let s = shen_hedrick_elkins(&inp).unwrap();
        assert!(rel(s.fy_n, lin.fy_n) < 1e-3);
    }

    #[test]
    fn saturation_at_mu_n() {
        // Large creepage: |F| → μN (SHE exactly beyond u = 3; Polach with A = 1 as
        // (2/π)(kA/(kA ε) + π/2 − 1/(kS ε)) → 1, here within 1e-3 at s = 1).
        let inp = with_creepage(0.3, -0.4, 0.0);
        let limit = inp.mu * inp.normal_force_n;
        let f = shen_hedrick_elkins(&inp).unwrap();
        assert!(rel(f.tangential_n(), limit) < 1e-12);
        let p = polach(&inp, &PolachParams::KALKER).unwrap();
        assert!(rel(p.tangential_n(), limit) < 1e-3);
        // With falling friction it tends to A·μ0·N at high slip velocity.
        let fast = ContactInput {
            speed_m_s: 100.0,
            ..inp
        };
        let pd = polach(&fast, &PolachParams::DRY).unwrap();
        assert!(
            rel(
                pd.tangential_n(),
                PolachParams::DRY.friction_ratio_a * limit
            ) < 2e-2
        );
        // SHE is monotone and bounded for any creepage.
        let mut last = 0.0;
        for i in 1..200 {
            let eta = 1e-5 * i as f64;
            let f = shen_hedrick_elkins(&with_creepage(0.0, eta, 0.0)).unwrap();
            assert!(f.tangential_n() >= last && f.tangential_n() <= limit * (1.0 + 1e-12));
            last = f.tangential_n();
        }
    }

    #[test]
    fn polach_with_a_equal_one_is_constant_friction() {
        // A = 1: μ = μ0 at every slip velocity, so the speed has no effect on forces.
        let p = PolachParams {
            friction_ratio_a: 1.0,
            friction_decay_b_s_per_m: 5.0,
            ..PolachParams::DRY
        };
        for v in [0.0, 1.0, 30.0, 300.0] {
            assert_eq!(p.friction(0.6, v), 0.6);
        }
        let slow = with_creepage(2e-3, -3e-3, 0.4);
        let fast = ContactInput {
            speed_m_s: 80.0,
            ..slow
        };
        let (a, b) = (polach(&slow, &p).unwrap(), polach(&fast, &p).unwrap());
        assert_eq!((a.fx_n, a.fy_n, a.mz_nm), (b.fx_n, b.fy_n, b.mz_nm));
        // …and equals the no-falling-friction law with the same kA, kS.
        let c = PolachParams {
            friction_decay_b_s_per_m: 0.0,
            ..p
        };
        assert_eq!(polach(&fast, &c).unwrap().fx_n, b.fx_n);
    }

    #[test]
    fn falling_friction_formula() {
        // μ(0) = μ0, μ(∞) = A μ0, μ(1/B) = μ0 [(1 − A)/e + A].
        let p = PolachParams::DRY;
        assert_eq!(p.friction(0.6, 0.0), 0.6);
        assert!((p.friction(0.6, 1e6) - 0.6 * 0.4).abs() < 1e-15);
        let w = 1.0 / p.friction_decay_b_s_per_m;
        assert!((p.friction(0.6, w) - 0.6 * (0.6 / std::f64::consts::E + 0.4)).abs() < 1e-15);
        assert!(PolachParams {
            friction_ratio_a: 1.5,
            ..p
        }
        .validate()
        .is_err());
    }

    #[test]
    fn spin_moment_uses_the_exact_c33() {
        // The reference case: linear Mz = G c³ C23 η − G c⁴ C33 φ. With CONTACT's
        // exact C33 (0.788 in the issue) it is −66.0 N·m; the table interpolated in ν
        // gives C33 = 0.796, Mz = −66.42 (+0.64 %, see kalker.rs), hence 1 %. The
        // simplified theory's C33 gave −58.1.
        let inp = reference_case();
        let lin = linear(&inp).unwrap();
        assert!(rel(lin.mz_nm, -66.0) < 0.01, "{}", lin.mz_nm);
        // SHE and Polach inherit it: at small spin their Mz is the linear one
        // (saturation O(F/μN) ≈ 1e-5 at φ = 1e-5 /m; 1e-3 as in the other limits).
        let small = with_creepage(0.0, 0.0, 1e-5);
        let k = kalker_unchecked(small.a_m, small.b_m, 0.28);
        let want = -small.material.shear_modulus_pa * small.ab() * small.ab() * k.c33 * 1e-5;
        assert!(rel(linear(&small).unwrap().mz_nm, want) < 1e-12);
        assert!(rel(shen_hedrick_elkins(&small).unwrap().mz_nm, want) < 1e-3);
        assert!(rel(polach(&small, &PolachParams::KALKER).unwrap().mz_nm, want) < 1e-3);
    }

    #[test]
    fn she_full_sliding_follows_the_slip() {
        // a/b = 0.2, creepage 0.1 at 30° (full sliding, u ≈ 30 > 3): the original law
        // pushes along (C11 ξ, C22 η), 23.5°; with the correction the direction is the
        // slip's, 30° (all rescaled coefficients equal: exact to rounding), |F| = μN.
        let a = (32e-6_f64 * 0.2).sqrt();
        let angle = 30f64.to_radians();
        let inp = ContactInput {
            a_m: a,
            b_m: a / 0.2,
            ..with_creepage(0.1 * angle.cos(), 0.1 * angle.sin(), 0.0)
        };
        let f = shen_hedrick_elkins(&inp).unwrap();
        let deg = f.fy_n.atan2(f.fx_n).to_degrees() + 180.0;
        assert!((deg - 30.0).abs() < 1e-9, "{deg}");
        assert!(rel(f.tangential_n(), inp.mu * inp.normal_force_n) < 1e-12);
        // Below full sliding the direction lies between Kalker's and the slip's, and
        // the magnitude is SHE's unchanged: u = 1.5 → weight 0.5.
        let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
        let (lx, ly, _) = linear_forces(&inp, &k);
        let s = 1.5 * inp.mu * inp.normal_force_n / lx.hypot(ly);
        let part = ContactInput {
            creepage: Creepage {
                xi: s * inp.creepage.xi,
                eta: s * inp.creepage.eta,
                phi_per_m: 0.0,
            },
            ..inp
        };
        let f = shen_hedrick_elkins(&part).unwrap();
        let deg = f.fy_n.atan2(f.fx_n).to_degrees() + 180.0;
        let kalker_deg = (k.c22 / k.c11 * angle.tan()).atan().to_degrees();
        assert!(deg > kalker_deg + 1.0 && deg < 29.0, "{deg}");
        let limit = inp.mu * inp.normal_force_n;
        assert!(rel(f.tangential_n(), limit * johnson_vermeulen(1.5)) < 1e-12);
    }

    #[test]
    fn linear_signs_follow_kalker() {
        // Forces oppose the creepage; the η–Mz coupling is +G c³ C23 η.
        let inp = with_creepage(1e-3, 1e-3, 0.0);
        let f = linear(&inp).unwrap();
        assert!(f.fx_n < 0.0 && f.fy_n < 0.0 && f.mz_nm > 0.0);
        let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
        let g = 82e9;
        assert!(rel(f.fx_n, -g * inp.ab() * k.c11 * 1e-3) < 1e-14);
    }
}
