//! Flexibilities of Kalker's simplified theory and CONTACT's large-creepage
//! correction.
//!
//! The simplified theory puts the surface displacement at u = L p with three
//! flexibilities chosen so that the small-creepage forces equal the linear theory
//! (Kalker 1982, "A fast algorithm for the simplified theory of rolling contact"):
//!
//! ```text
//!   L1 = 8a/(3 G C11),   L2 = 8a/(3 G C22),   L3 = π a √(a/b) / (4 G C23).
//! ```
//!
//! With L1 ≠ L2 the stick tractions grow along (ξ/L1, η/L2), i.e. along
//! (C11 ξ, C22 η), and in full sliding FASTSIM keeps that direction instead of the
//! direction of the slip. Vollebregt's CONTACT (module `m_hertz`, `simpflex`, for
//! prescribed creepages) blends the three flexibilities towards one combined
//! flexibility as the creepage grows:
//!
//! ```text
//!   L_crss = (ξ² + η² + (φ f)²) / (ξ²/L1 + η²/L2 + (φ f)²/L3),   f = (π a²/4)/(8a/3) = 3πa/32,
//!   ch_ξ = μN/(c² G C11),  ch_η = μN/(c² G C22),  ch_φ = μN/(c³ G C23),   c² = ab,
//!   f_crp = √((ξ² + η² + φ²)/(ch_ξ² + ch_η² + ch_φ²)),   w = min(1, f_crp/3),
//!   L_i ← (1 − w) L_i + w L_crss.
//! ```
//!
//! As in CONTACT, φ and ch_φ in f_crp are taken per millimetre (CONTACT's units: the
//! sum mixes a dimensionless and a 1/length creepage, so the unit is part of the
//! definition). With w = 1 all three flexibilities are equal and the traction points
//! along the rigid slip. For small creepage w → 0 and the linear theory is kept.

use super::kalker::KalkerCoefficients;
use super::ContactInput;
use std::f64::consts::PI;

/// The three flexibilities of the simplified theory (m/Pa: u = L p).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flexibilities {
    pub l1: f64,
    pub l2: f64,
    pub l3: f64,
}

impl Flexibilities {
    /// Kalker's flexibilities for the ellipse of `input` (see module docs).
    pub fn kalker(input: &ContactInput, k: &KalkerCoefficients) -> Self {
        let (a, b) = (input.a_m, input.b_m);
        let g = input.material.shear_modulus_pa;
        Flexibilities {
            l1: 8.0 * a / (3.0 * g * k.c11),
            l2: 8.0 * a / (3.0 * g * k.c22),
            l3: PI * a * (a / b).sqrt() / (4.0 * g * k.c23),
        }
    }

    /// CONTACT's combined flexibility L_crss for the creepage of `input`; `None` at
    /// zero creepage (no direction to weight).
    pub fn combined(&self, input: &ContactInput) -> Option<f64> {
        let c = &input.creepage;
        let spin = c.phi_per_m * 3.0 * PI * input.a_m / 32.0;
        let num = c.xi * c.xi + c.eta * c.eta + spin * spin;
        if num == 0.0 {
            return None;
        }
        let den = c.xi * c.xi / self.l1 + c.eta * c.eta / self.l2 + spin * spin / self.l3;
        Some(num / den)
    }

    /// Each flexibility moved a fraction `weight` ∈ [0, 1] towards `combined`.
    pub fn blended(&self, weight: f64, combined: f64) -> Self {
        let mix = |l: f64| (1.0 - weight) * l + weight * combined;
        Flexibilities {
            l1: mix(self.l1),
            l2: mix(self.l2),
            l3: mix(self.l3),
        }
    }

    /// CONTACT's large-creepage correction: the flexibilities blended with the weight
    /// [`large_creepage_weight`] (unchanged at zero creepage).
    pub fn corrected(input: &ContactInput, k: &KalkerCoefficients) -> Self {
        let base = Self::kalker(input, k);
        match base.combined(input) {
            Some(l) => base.blended(large_creepage_weight(input, k), l),
            None => base,
        }
    }
}

/// Spin creepage per millimetre (CONTACT's unit, see module docs).
const PER_MM: f64 = 1e-3;

/// CONTACT's blending weight min(1, f_crp/3) (see module docs).
pub fn large_creepage_weight(input: &ContactInput, k: &KalkerCoefficients) -> f64 {
    let limit = input.mu * input.normal_force_n;
    let c2 = input.ab();
    let gc2 = input.material.shear_modulus_pa * c2;
    let ch_xi = limit / (gc2 * k.c11);
    let ch_eta = limit / (gc2 * k.c22);
    let ch_phi = limit / (gc2 * c2.sqrt() * k.c23) * PER_MM;
    let c = &input.creepage;
    let phi = c.phi_per_m * PER_MM;
    let f_crp = ((c.xi * c.xi + c.eta * c.eta + phi * phi)
        / (ch_xi * ch_xi + ch_eta * ch_eta + ch_phi * ch_phi))
        .sqrt();
    (f_crp / 3.0).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::super::kalker::kalker_unchecked;
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn combined_flexibility_is_a_weighted_harmonic_mean() {
        // Pure ξ: L_crss = L1; pure η: L2; pure φ: L3; mixed: between min and max.
        let inp = reference_case();
        let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
        let l = Flexibilities::kalker(&inp, &k);
        let one = |xi, eta, phi| l.combined(&with_creepage(xi, eta, phi)).unwrap();
        assert!(rel(one(1e-3, 0.0, 0.0), l.l1) < 1e-14);
        assert!(rel(one(0.0, 1e-3, 0.0), l.l2) < 1e-14);
        assert!(rel(one(0.0, 0.0, 0.5), l.l3) < 1e-14);
        let m = one(1e-3, -2e-3, 0.4);
        let (lo, hi) = (l.l1.min(l.l2).min(l.l3), l.l1.max(l.l2).max(l.l3));
        assert!(m > lo && m < hi);
        assert!(l.combined(&with_creepage(0.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn weight_is_creepage_over_three_characteristic_creepages() {
        // Pure ξ = 3 ch_ξ · s: f_crp = 3 s ch_ξ/|ch|, so the weight is linear in the
        // creepage up to 1 and clamps there.
        let inp = reference_case();
        let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
        let limit = inp.mu * inp.normal_force_n;
        let gc2 = inp.material.shear_modulus_pa * inp.ab();
        let ch = [
            limit / (gc2 * k.c11),
            limit / (gc2 * k.c22),
            limit / (gc2 * inp.ab().sqrt() * k.c23) * 1e-3,
        ];
        let norm = (ch[0] * ch[0] + ch[1] * ch[1] + ch[2] * ch[2]).sqrt();
        let w = |xi: f64| large_creepage_weight(&with_creepage(xi, 0.0, 0.0), &k);
        assert!(rel(w(norm), 1.0 / 3.0) < 1e-12);
        assert!(rel(w(2.0 * norm), 2.0 / 3.0) < 1e-12);
        assert_eq!(w(3.0 * norm), 1.0);
        assert_eq!(w(30.0 * norm), 1.0);
        assert_eq!(w(0.0), 0.0);
    }
}
