//! Modal track under a moving contact point (Appendix B, Section 4.2).
//!
//! Each rail and direction has two measured modal sets, mid-span and on-sleeper, each
//! a sum of single-degree-of-freedom terms R(ω) = Σ 1/(k_i − m_i ω² + j c_i ω) at the
//! rail head (ERRATA.md). Along the sleeper bay the contact point's mid-span weight is
//! w(ξ) = sin²(π ξ) (0 on a sleeper, 1 at mid-span, smooth, period one bay). How the
//! two sets are blended at w (the paper's own method, Ref. [28], is not given) is a
//! site choice, [`BayInterpolation`]:
//!
//! - `Receptance` (default): both sets are driven by the contact force and the rail
//!   displacement is w·y_mid + (1 − w)·y_sleeper, so at a frozen position the
//!   receptance is exactly w R_mid + (1 − w) R_sleeper: linear in w, hence a pure
//!   first bay harmonic (test `receptance_interpolation_has_no_higher_bay_harmonics`).
//! - `ModeShape`: the moving-load modal formulation with fixed modes whose shapes at
//!   the contact are √w (mid-span set) and √(1 − w) (sleeper set): force in and
//!   displacement out through the same gain (reciprocal; the same frozen-position
//!   receptance as `Receptance`, different only through the rate of change of w).
//! - `TermByTerm`: one set whose m, k, c are interpolated linearly in w (the model
//!   before issue 13). It is not a blend of the receptances: the on-sleeper vertical
//!   mode 1 (c = 30e6 Ns/m, ζ ≈ 55) stays overdamped over most of the bay, |R| at
//!   mid-bay is 1.05e-9 m/N at 100 Hz against 4.94e-9 for the blend, and |R(138 Hz)|
//!   along the bay carries higher harmonics of 9-20 % (n = 5 ... 8), which force
//!   685/n mm wear patterns.
//!
//! Every wheel carries its own copy of the rail modes at its contact point; coupling
//! between the two wheelsets through the rail (2.5 m apart) is neglected.

use crate::sim3d::params::ModalTerm;
use num_complex::Complex64;

pub use crate::site::params_3d::BayInterpolation;

/// Force-in and displacement-out gains of every modal coordinate at one bay weight
/// (up to 2 × 8 coordinates; the site reader limits the sets' size).
#[derive(Debug, Clone, Copy)]
pub struct Gains {
    pub mid_in: f64,
    pub mid_out: f64,
    pub sleeper_in: f64,
    pub sleeper_out: f64,
}

/// A set of modal terms for one rail and direction, interpolated along the bay.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTrack {
    pub midspan: Vec<ModalTerm>,
    pub sleeper: Vec<ModalTerm>,
    pub sleeper_spacing: f64,
    /// `Some(w)`: a fixed interpolation weight everywhere (no sleeper passing).
    pub fixed_weight: Option<f64>,
    pub interpolation: BayInterpolation,
    /// 1/m of the mid-span then the on-sleeper terms, from the constructor (the
    /// sets are not changed after it): the time-stepping loop multiplies by them
    /// instead of dividing (`forcing_accelerations`).
    inverse_mass: Vec<f64>,
}

impl ModalTrack {
    pub fn new(midspan: Vec<ModalTerm>, sleeper: Vec<ModalTerm>, sleeper_spacing: f64) -> Self {
        Self::with_interpolation(
            midspan,
            sleeper,
            sleeper_spacing,
            BayInterpolation::default(),
        )
    }

    pub fn with_interpolation(
        midspan: Vec<ModalTerm>,
        sleeper: Vec<ModalTerm>,
        sleeper_spacing: f64,
        interpolation: BayInterpolation,
    ) -> Self {
        let inverse_mass = midspan
            .iter()
            .chain(&sleeper)
            .map(|t| 1.0 / t.mass)
            .collect();
        ModalTrack {
            midspan,
            sleeper,
            sleeper_spacing,
            fixed_weight: None,
            interpolation,
            inverse_mass,
        }
    }

    /// Number of modal coordinates of the rail at one contact (one per term for
    /// term-by-term interpolation, both sets' terms otherwise).
    pub fn len(&self) -> usize {
        match self.interpolation {
            BayInterpolation::TermByTerm => self.midspan.len(),
            _ => self.midspan.len() + self.sleeper.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.midspan.is_empty()
    }

    /// Number of the coordinates that belong to the mid-span set: the first ones,
    /// the rest the on-sleeper set's (none for term-by-term interpolation, whose one
    /// set they all are).
    pub fn mid_count(&self) -> usize {
        self.midspan.len()
    }

    /// Whether every modal coordinate has fixed m, k, c (only the gains move along
    /// the bay): true for `Receptance` and `ModeShape`, false for `TermByTerm`.
    pub fn is_time_invariant(&self) -> bool {
        self.interpolation != BayInterpolation::TermByTerm || self.fixed_weight.is_some()
    }

    /// m, k, c of every coordinate, in coordinate order (for `TermByTerm` at the
    /// fixed weight, or mid-span if there is none: only meaningful when
    /// [`ModalTrack::is_time_invariant`]).
    pub fn coordinate_terms(&self) -> Vec<ModalTerm> {
        let w = self.fixed_weight.unwrap_or(1.0);
        let g = self.gains(w);
        (0..self.len())
            .map(|i| self.coordinate(i, w, &g).0)
            .collect()
    }

    /// Mid-span weight at track position x (m); sleepers at x = k·spacing.
    pub fn weight(&self, x: f64) -> f64 {
        if let Some(w) = self.fixed_weight {
            return w;
        }
        let s = (std::f64::consts::PI * x / self.sleeper_spacing).sin();
        s * s
    }

    /// Gains of the two sets at weight w (term-by-term: 1, its one set being
    /// the "mid-span" coordinates).
    #[inline]
    pub fn gains(&self, w: f64) -> Gains {
        let w = w.clamp(0.0, 1.0);
        match self.interpolation {
            BayInterpolation::Receptance => Gains {
                mid_in: 1.0,
                mid_out: w,
                sleeper_in: 1.0,
                sleeper_out: 1.0 - w,
            },
            BayInterpolation::ModeShape => {
                let (a, b) = (w.sqrt(), (1.0 - w).sqrt());
                Gains {
                    mid_in: a,
                    mid_out: a,
                    sleeper_in: b,
                    sleeper_out: b,
                }
            }
            BayInterpolation::TermByTerm => Gains {
                mid_in: 1.0,
                mid_out: 1.0,
                sleeper_in: 0.0,
                sleeper_out: 0.0,
            },
        }
    }

    /// Term i of the term-by-term interpolation at mid-span weight w.
    pub fn term(&self, i: usize, w: f64) -> ModalTerm {
        let (a, b) = (&self.sleeper[i], &self.midspan[i]);
        ModalTerm {
            mass: a.mass + w * (b.mass - a.mass),
            stiffness: a.stiffness + w * (b.stiffness - a.stiffness),
            damping: a.damping + w * (b.damping - a.damping),
        }
    }

    /// m, k, c of modal coordinate i at weight w, with its (input, output) gains.
    #[inline]
    pub fn coordinate(&self, i: usize, w: f64, g: &Gains) -> (ModalTerm, f64, f64) {
        let n = self.midspan.len();
        match self.interpolation {
            BayInterpolation::TermByTerm => (self.term(i, w), 1.0, 1.0),
            _ if i < n => (self.midspan[i], g.mid_in, g.mid_out),
            _ => (self.sleeper[i - n], g.sleeper_in, g.sleeper_out),
        }
    }

    /// Receptance (m/N) at angular frequency ω for mid-span weight w.
    pub fn receptance(&self, omega: f64, w: f64) -> Complex64 {
        let g = self.gains(w);
        (0..self.len())
            .map(|i| {
                let (t, a, b) = self.coordinate(i, w, &g);
                a * b * receptance_term(&t, omega)
            })
            .sum()
    }

    /// Static compliance (m/N) at weight w.
    pub fn static_compliance(&self, w: f64) -> f64 {
        let g = self.gains(w);
        (0..self.len())
            .map(|i| {
                let (t, a, b) = self.coordinate(i, w, &g);
                a * b / t.stiffness
            })
            .sum()
    }

    /// Static modal coordinates under a constant force f (N) at weight w.
    pub fn static_coordinates(&self, w: f64, f: f64) -> Vec<f64> {
        let g = self.gains(w);
        (0..self.len())
            .map(|i| {
                let (t, a, _) = self.coordinate(i, w, &g);
                a * f / t.stiffness
            })
            .collect()
    }

    /// Time-invariant SDOF terms whose receptance sum is this track's at the frozen
    /// weight w (a term of gain product g becomes m/g, k/g, c/g; terms of zero gain
    /// are left out): for 2D models built from the 3D track.
    pub fn equivalent_terms(&self, w: f64) -> Vec<ModalTerm> {
        let g = self.gains(w);
        (0..self.len())
            .filter_map(|i| {
                let (t, a, b) = self.coordinate(i, w, &g);
                let s = a * b;
                if s > 0.0 {
                    Some(ModalTerm {
                        mass: t.mass / s,
                        stiffness: t.stiffness / s,
                        damping: t.damping / s,
                    })
                } else {
                    None
                }
            })
            .collect()
    }

    /// The rail receptance at `n` equally spaced positions over one bay (this
    /// track's interpolation), each as a 2D modal receptance.
    pub fn bay_receptances(&self, n: usize) -> crate::Result<Vec<crate::dynamics::RailReceptance>> {
        use crate::dynamics::{ModalReceptance, RailReceptance, SdofTerm};
        (0..n)
            .map(|j| {
                let w = self.weight((j as f64 + 0.5) / n as f64 * self.sleeper_spacing);
                let terms = self
                    .equivalent_terms(w)
                    .iter()
                    .map(|t| SdofTerm::new(t.mass, t.stiffness, t.damping))
                    .collect::<crate::Result<Vec<_>>>()?;
                Ok(RailReceptance::Modal(ModalReceptance::new(terms)))
            })
            .collect()
    }

    /// Fig. 17 along the bay: the one-wheel system (mass `mass_kg` on the contact
    /// stiffness) on this track at `n` positions of one bay (`BayCoupling`).
    pub fn bay_coupling(
        &self,
        mass_kg: f64,
        contact_stiffness_n_per_m: f64,
        n: usize,
    ) -> crate::Result<crate::dynamics::coupling::BayCoupling> {
        let positions = self
            .bay_receptances(n)?
            .into_iter()
            .map(|r| {
                crate::dynamics::coupling::VerticalCoupling::new(
                    r,
                    mass_kg,
                    contact_stiffness_n_per_m,
                )
            })
            .collect::<crate::Result<Vec<_>>>()?;
        Ok(crate::dynamics::coupling::BayCoupling { positions })
    }

    /// Rail-head displacement (or velocity) from the modal coordinates `u` at weight w.
    #[inline]
    pub fn displacement(&self, w: f64, u: &[f64]) -> f64 {
        let n = self.midspan.len();
        match self.interpolation {
            BayInterpolation::TermByTerm => u.iter().sum(),
            _ => {
                let g = self.gains(w);
                g.mid_out * u[..n].iter().sum::<f64>() + g.sleeper_out * u[n..].iter().sum::<f64>()
            }
        }
    }
}

/// 1/(k − mω² + jcω) of one term.
pub fn receptance_term(t: &ModalTerm, omega: f64) -> Complex64 {
    1.0 / Complex64::new(t.stiffness - t.mass * omega * omega, t.damping * omega)
}

/// Time derivative of the modal coordinates of one set under force `f` (positive in
/// the direction of the displacement), at mid-span weight w: m_i ü_i + c_i u̇_i +
/// k_i u_i = g_i f with g_i the coordinate's input gain. `u`, `v` are positions and
/// velocities; writes accelerations into `acc`.
#[inline]
pub fn accelerations(track: &ModalTrack, w: f64, u: &[f64], v: &[f64], f: f64, acc: &mut [f64]) {
    // The same arithmetic as `coordinate` term by term, with the set's loop hoisted
    // out of the per-coordinate match (the time-stepping loop's hottest lines).
    let one =
        |t: &ModalTerm, a: f64, u: f64, v: f64| (a * f - t.damping * v - t.stiffness * u) / t.mass;
    let n = track.midspan.len();
    match track.interpolation {
        BayInterpolation::TermByTerm => {
            for i in 0..n {
                acc[i] = one(&track.term(i, w), 1.0, u[i], v[i]);
            }
        }
        _ => {
            let g = track.gains(w);
            let (acc_mid, acc_sleeper) = acc[..track.len()].split_at_mut(n);
            for (i, (a, t)) in acc_mid.iter_mut().zip(&track.midspan).enumerate() {
                *a = one(t, g.mid_in, u[i], v[i]);
            }
            for (i, (a, t)) in acc_sleeper.iter_mut().zip(&track.sleeper).enumerate() {
                *a = one(t, g.sleeper_in, u[n + i], v[n + i]);
            }
        }
    }
}

/// The forcing part of [`accelerations`]: g_i f / m_i on every coordinate (the
/// exponential integrator propagates −(c_i u̇_i + k_i u_i)/m_i itself), as
/// (g_i f)·(1/m_i) with the reciprocal from the constructor (within an ulp of the
/// quotient; the 80 divisions of the default track were 6 % of a pass). For
/// `TermByTerm` at a fixed weight, its one set with gain 1.
#[inline]
pub fn forcing_accelerations(track: &ModalTrack, w: f64, f: f64, acc: &mut [f64]) {
    let n = track.midspan.len();
    match track.interpolation {
        BayInterpolation::TermByTerm => {
            let w = track.fixed_weight.unwrap_or(w);
            for (i, a) in acc[..n].iter_mut().enumerate() {
                *a = f / track.term(i, w).mass;
            }
        }
        _ => {
            let g = track.gains(w);
            let (acc_mid, acc_sleeper) = acc[..track.len()].split_at_mut(n);
            let (inv_mid, inv_sleeper) = track.inverse_mass.split_at(n);
            let (f_mid, f_sleeper) = (g.mid_in * f, g.sleeper_in * f);
            for (a, inv_m) in acc_mid.iter_mut().zip(inv_mid) {
                *a = f_mid * inv_m;
            }
            for (a, inv_m) in acc_sleeper.iter_mut().zip(inv_sleeper) {
                *a = f_sleeper * inv_m;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim3d::params::Sim3dParams;

    fn vertical() -> ModalTrack {
        interpolated(BayInterpolation::TermByTerm)
    }

    fn interpolated(kind: BayInterpolation) -> ModalTrack {
        let p = Sim3dParams::case_study();
        ModalTrack::with_interpolation(
            p.rail.vertical_midspan,
            p.rail.vertical_sleeper,
            0.685,
            kind,
        )
    }

    fn lateral(kind: BayInterpolation) -> ModalTrack {
        let p = Sim3dParams::case_study();
        ModalTrack::with_interpolation(p.rail.lateral_midspan, p.rail.lateral_sleeper, 0.685, kind)
    }

    const KINDS: [BayInterpolation; 3] = [
        BayInterpolation::Receptance,
        BayInterpolation::ModeShape,
        BayInterpolation::TermByTerm,
    ];

    /// Direct sum of one set (independent of the interpolation code).
    fn direct(set: &[ModalTerm], omega: f64) -> Complex64 {
        set.iter()
            .map(|t| 1.0 / Complex64::new(t.stiffness - t.mass * omega * omega, t.damping * omega))
            .sum()
    }

    #[test]
    fn every_interpolation_is_the_measured_set_on_a_sleeper_and_at_mid_span() {
        // Round-off only (sums of five terms): 1e-12 relative.
        for kind in KINDS {
            for t in [interpolated(kind), lateral(kind)] {
                for f in [30.0, 130.0, 415.0, 800.0, 2000.0] {
                    let w = 2.0 * std::f64::consts::PI * f;
                    for (weight, set) in [(0.0, &t.sleeper), (1.0, &t.midspan)] {
                        let (got, want) = (t.receptance(w, weight), direct(set, w));
                        assert!(
                            (got - want).norm() < 1e-12 * want.norm(),
                            "{kind:?} w = {weight} {f} Hz"
                        );
                        let eq: Complex64 = t
                            .equivalent_terms(weight)
                            .iter()
                            .map(|x| receptance_term(x, w))
                            .sum();
                        assert!((eq - want).norm() < 1e-12 * want.norm(), "{kind:?}");
                    }
                }
                for (weight, set) in [(0.0, &t.sleeper), (1.0, &t.midspan)] {
                    let want: f64 = set.iter().map(|x| 1.0 / x.stiffness).sum();
                    assert!((t.static_compliance(weight) - want).abs() < 1e-12 * want);
                    let u = t.static_coordinates(weight, 1e5);
                    assert!((t.displacement(weight, &u) - 1e5 * want).abs() < 1e-12 * 1e5 * want);
                }
            }
        }
    }

    #[test]
    fn the_time_domain_coordinates_have_the_frozen_receptance() {
        // Harmonic balance of `accelerations` at a frozen weight: u_i = U_i e^{jωt}
        // with (−ω² U_i) = (g_in F − jωc U_i − k U_i)/m, displacement Σ g_out U_i,
        // must be `receptance` (which is built from `coordinate` with the gains, so
        // this checks that the two routes use the gains the same way).
        for kind in KINDS {
            let t = interpolated(kind);
            let w = 0.37;
            let omega = 2.0 * std::f64::consts::PI * 140.0;
            let n = t.len();
            // acc(u, v) is linear: get the coefficients by probing unit inputs.
            let mut acc = vec![0.0; n];
            let zero = vec![0.0; n];
            accelerations(&t, w, &zero, &zero, 1.0, &mut acc);
            let force_gain = acc.clone();
            let mut disp = Complex64::new(0.0, 0.0);
            for i in 0..n {
                let mut e = zero.clone();
                e[i] = 1.0;
                accelerations(&t, w, &e, &zero, 0.0, &mut acc);
                let k_over_m = -acc[i];
                accelerations(&t, w, &zero, &e, 0.0, &mut acc);
                let c_over_m = -acc[i];
                let u = force_gain[i] / Complex64::new(k_over_m - omega * omega, c_over_m * omega);
                let mut out = zero.clone();
                out[i] = 1.0;
                disp += u * t.displacement(w, &out);
            }
            let r = t.receptance(omega, w);
            assert!(
                (disp - r).norm() < 1e-12 * r.norm(),
                "{kind:?}: {disp} vs {r}"
            );
        }
    }

    /// Largest bay harmonic n ≥ 2 of the complex receptance along one bay, relative
    /// to |mean|, over 50-500 Hz (256 positions: exact for the harmonics of interest).
    fn largest_higher_harmonic(t: &ModalTrack) -> (f64, f64, usize) {
        let m = 256;
        let mut worst = (0.0, 0.0, 0);
        for f in (50..=500).step_by(10).map(|f| f as f64) {
            let omega = 2.0 * std::f64::consts::PI * f;
            let r: Vec<Complex64> = (0..m)
                .map(|j| t.receptance(omega, t.weight(j as f64 / m as f64 * t.sleeper_spacing)))
                .collect();
            let mean: Complex64 = r.iter().sum::<Complex64>() / m as f64;
            for n in 2..=24 {
                let c: Complex64 = r
                    .iter()
                    .enumerate()
                    .map(|(j, x)| {
                        x * Complex64::from_polar(
                            1.0,
                            -2.0 * std::f64::consts::PI * (n * j) as f64 / m as f64,
                        )
                    })
                    .sum::<Complex64>()
                    / m as f64;
                let rel = c.norm() / mean.norm();
                if rel > worst.0 {
                    worst = (rel, f, n);
                }
            }
        }
        worst
    }

    #[test]
    fn receptance_interpolation_has_no_higher_bay_harmonics() {
        // w = sin²(πξ) is a pure first harmonic of the bay and the blended receptance
        // is linear in w: its harmonics n ≥ 2 are round-off. Issue 13 asks < 1 %.
        // Term-by-term interpolation must fail the same bound (measured 16 % and 9 %
        // at n = 5, 8 for |R(138 Hz)|), or the test could not tell them apart.
        for kind in [BayInterpolation::Receptance, BayInterpolation::ModeShape] {
            for t in [interpolated(kind), lateral(kind)] {
                let (rel, f, n) = largest_higher_harmonic(&t);
                assert!(rel < 0.01, "{kind:?}: {rel} at {f} Hz, n = {n}");
            }
        }
        let (rel, f, n) = largest_higher_harmonic(&interpolated(BayInterpolation::TermByTerm));
        eprintln!("term by term: largest higher harmonic {rel:.3} at {f} Hz, n = {n}");
        assert!(rel > 0.05, "{rel}");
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
