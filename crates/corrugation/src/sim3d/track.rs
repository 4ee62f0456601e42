//! Modal track under a moving contact point (Appendix B, Section 4.2).
//!
//! Each rail and direction is a set of single-degree-of-freedom terms driven by the
//! same contact force, whose displacements add: the rail-head receptance is
//! R(ω) = Σ 1/(k_i − m_i ω² + j c_i ω) (ERRATA.md). The mid-span and on-sleeper sets are
//! interpolated term by term with the contact point's position in the sleeper bay,
//! w(ξ) = sin²(π ξ) (0 on a sleeper, 1 at mid-span, smooth, period one bay): this gives
//! the parametric sleeper-passing excitation. (The paper's own interpolation, Ref. [28],
//! is not given; this one is smooth and exact at both measured positions.)
//! Every wheel carries its own copy of the rail modes at its contact point; coupling
//! between the two wheelsets through the rail (2.5 m apart) is neglected.

use super::params::ModalTerm;
use num_complex::Complex64;

/// A set of modal terms for one rail and direction, interpolated along the bay.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTrack {
    pub midspan: Vec<ModalTerm>,
    pub sleeper: Vec<ModalTerm>,
    pub sleeper_spacing: f64,
    /// `Some(w)`: a fixed interpolation weight everywhere (no sleeper passing).
    pub fixed_weight: Option<f64>,
}

impl ModalTrack {
    pub fn new(midspan: Vec<ModalTerm>, sleeper: Vec<ModalTerm>, sleeper_spacing: f64) -> Self {
        ModalTrack {
            midspan,
            sleeper,
            sleeper_spacing,
            fixed_weight: None,
        }
    }

    pub fn len(&self) -> usize {
        self.midspan.len()
    }

    pub fn is_empty(&self) -> bool {
        self.midspan.is_empty()
    }

    /// Mid-span weight at track position x (m); sleepers at x = k·spacing.
    pub fn weight(&self, x: f64) -> f64 {
        if let Some(w) = self.fixed_weight {
            return w;
        }
        let s = (std::f64::consts::PI * x / self.sleeper_spacing).sin();
        s * s
    }

    /// Term i interpolated with mid-span weight w.
    pub fn term(&self, i: usize, w: f64) -> ModalTerm {
        let (a, b) = (&self.sleeper[i], &self.midspan[i]);
        ModalTerm {
            mass: a.mass + w * (b.mass - a.mass),
            stiffness: a.stiffness + w * (b.stiffness - a.stiffness),
            damping: a.damping + w * (b.damping - a.damping),
        }
    }

    /// Receptance (m/N) at angular frequency ω for mid-span weight w.
    pub fn receptance(&self, omega: f64, w: f64) -> Complex64 {
        (0..self.len())
            .map(|i| receptance_term(&self.term(i, w), omega))
            .sum()
    }

    /// Static compliance Σ 1/k (m/N) at weight w.
    pub fn static_compliance(&self, w: f64) -> f64 {
        (0..self.len())
            .map(|i| 1.0 / self.term(i, w).stiffness)
            .sum()
    }
}

/// 1/(k − mω² + jcω) of one term.
pub fn receptance_term(t: &ModalTerm, omega: f64) -> Complex64 {
    1.0 / Complex64::new(t.stiffness - t.mass * omega * omega, t.damping * omega)
}

/// Time derivative of the modal coordinates of one set under force `f` (positive in
/// the direction of the displacement), at mid-span weight w: m_i ü_i + c_i u̇_i + k_i u_i = f.
/// `u`, `v` are positions and velocities; writes accelerations into `acc`.
#[inline]
pub fn accelerations(track: &ModalTrack, w: f64, u: &[f64], v: &[f64], f: f64, acc: &mut [f64]) {
    for i in 0..track.len() {
        let t = track.term(i, w);
        acc[i] = (f - t.damping * v[i] - t.stiffness * u[i]) / t.mass;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim3d::params::Sim3dParams;

    fn vertical() -> ModalTrack {
        let p = Sim3dParams::case_study();
        ModalTrack::new(p.rail.vertical_midspan, p.rail.vertical_sleeper, 0.685)
    }

    #[test]
    fn interpolation_is_exact_at_the_measured_positions() {
        let t = vertical();
        assert!(t.weight(0.0).abs() < 1e-15);
        assert!((t.weight(0.685 / 2.0) - 1.0).abs() < 1e-12);
        assert!((t.weight(3.0 * 0.685) - 0.0).abs() < 1e-12);
        assert_eq!(t.term(0, 1.0), t.midspan[0]);
        assert_eq!(t.term(4, 0.0), t.sleeper[4]);
    }

    #[test]
    fn receptance_is_the_appendix_b_sum() {
        // Direct sum over Appendix B's mid-span rows at 130 Hz (independent arithmetic).
        let rows = [
            (380.0, 195.7e6, 186230.0),
            (40.0, 2075e6, 400000.0),
            (260.0, 2739e6, 300000.0),
            (100.0, 1682e6, 26000.0),
            (40.0, 1021e6, 29000.0),
        ];
        let w = 2.0 * std::f64::consts::PI * 130.0;
        let direct: Complex64 = rows
            .iter()
            .map(|&(m, k, c)| 1.0 / Complex64::new(k - m * w * w, c * w))
            .sum();
        let r = vertical().receptance(w, 1.0);
        assert!((r - direct).norm() < 1e-12 * direct.norm());
    }

    #[test]
    fn pinned_pinned_peak_near_800_hz() {
        // ERRATA.md: the vertical mid-span set has its pinned-pinned peak near 800 Hz
        // (mode 5, sqrt(k/m) = 804 Hz); the 650 Hz peak (mode 4) is the rail out of
        // phase with the sleeper, so the search starts above it.
        let t = vertical();
        let (mut best, mut f_best) = (0.0, 0.0);
        for f in (720..1000).map(|f| f as f64) {
            let r = t.receptance(2.0 * std::f64::consts::PI * f, 1.0).norm();
            if r > best {
                best = r;
                f_best = f;
            }
        }
        assert!((f_best - 800.0).abs() < 30.0, "{f_best}");
    }
}
