//! The scan grid of the growth-rate search: nodes in u = ln λ dense enough that every
//! local maximum of G(λ) shows up as a local maximum of the samples.
//!
//! Why this grid finds every peak. To first order in the per-pass deviation
//! w = H − 1 (|w| ~ 1e-5, so ln|1 + w| = Re w to 1e-5 relative),
//!
//!   E[ln|H|](u) ≈ Kb + Kb Σᵢ Σₖ pₖ Kcᵢ Tᵢₖ(u),  Tᵢₖ(u) = Eₖ[−Re 1/Dᵢ(2πV e^(−u)/ωᵢ)],
//!
//! a sum over modes i and over the leaves k of the speed distribution (weights pₖ).
//! The per-mode kernel −Re 1/D as a function of y = ln S (S = Ω/ωᵢ, decreasing in u)
//! has exactly one maximum, at S² = 1 + 2ζ, and for ζ < ½ one minimum, at
//! S² = 1 − 2ζ; it decreases with y above the maximum and below the minimum. Hence
//! Tᵢₖ is increasing in u wherever the resonance sits outside the speed range that
//! holds the leaf's mass: at shorter wavelengths every speed excites above the peak,
//! at longer ones below the trough. So a local maximum of G
//! lies (a) in one of the *bands* Bᵢₖ = the leaf's speed range mapped to u for mode i,
//! widened by the resonance's own width, or (b) on the right end of the range.
//!
//! Inside a band the scan step is a third of the narrowest distance between two
//! extrema of G there. For one resonance under one speed the maximum and minimum are
//! 2ζ apart in u; a spread in speed of local log-scale s (sd of ln V) smears them to
//! ±1.31 s (the extrema of the Dawson function, the Hilbert transform of a Gaussian),
//! 2.6 s apart; the separation is the larger of the two. With three nodes per
//! separation a bracket of two steps around a sampled maximum holds exactly one
//! extremum of G, which the refinement then finds. Between bands the step grows with
//! the distance to the nearest band (G is monotone there; the nodes are insurance for
//! the second-order terms and for heavily damped modes, ζ ≥ ½, which have no trough).
//! Next to a band the gap's nodes have the band's spacing, so that a band's edge is
//! resolved from both sides.

use super::GrowthModel;
use crate::speed::SpeedDistribution;
use std::f64::consts::PI;

/// Nodes per narrowest extremum separation inside a band (see the module doc).
const NODES_PER_SEPARATION: f64 = 3.0;
/// Half-width of a normal leaf's band in standard deviations. The extrema of the
/// smeared resonance lie within ±1.31σ of the speeds that excite it; beyond 3σ lies
/// 0.3 % of the mass, too little to make an extremum of its own. The graded nodes
/// outside the band still sample that region.
const NORMAL_BAND_SD: f64 = 3.0;
/// Distance between the extrema of the Gaussian-smeared resonance, in sd of ln V:
/// 2 × 0.9241 × √2 (the Dawson function's extrema at ±0.9241).
const SPREAD_SEPARATION_PER_SD: f64 = 2.614;
/// Outside a band the step grows by this multiple of the distance to the band (G is
/// monotone there to first order, see the module doc): leaving a band the spacing
/// grows fourfold per node, approaching one it shrinks fourfold, and a node never
/// lands more than the band's own step inside it (so no band is stepped over).
const GAP_GROWTH: f64 = 3.0;
/// Largest step anywhere (ln λ; a factor e in λ), reached only between bands. A
/// heavily damped mode (ζ ≥ ½, kernel features ≳ 1 wide in ln S) has its own band of
/// steps ≤ ⅓.
const MAX_STEP: f64 = 1.0;
/// Upper bound on the number of nodes, so that a pathological site (ζ = 1e-6 under a
/// wide speed log) costs bounded time; the step is floored at span / MAX_NODES.
const MAX_NODES: usize = 20_000;

/// How the speed density of one leaf varies: its local scale in ln V at speed V.
#[derive(Debug, Clone, Copy)]
enum Spread {
    /// Normal of standard deviation `sd` (m/s): s = sd / V.
    Normal { sd: f64 },
    /// Flat on [lo, hi] with jumps at the ends: s = distance to the nearer end / V.
    Flat { lo: f64, hi: f64 },
    /// Gaussian kernel estimate of bandwidth `h` (m/s): s = h / V.
    Kernel { h: f64 },
    /// A point mass: s = 0.
    Point,
}

impl Spread {
    fn ln_scale(self, v: f64) -> f64 {
        match self {
            Spread::Normal { sd } => sd / v,
            Spread::Flat { lo, hi } => (v - lo).min(hi - v).max(0.0) / v,
            Spread::Kernel { h } => h / v,
            Spread::Point => 0.0,
        }
    }
}

/// One band: mode i against leaf k, in u = ln λ.
#[derive(Debug, Clone, Copy)]
struct Band {
    lo: f64,
    hi: f64,
    /// ln(2π/Ω*ᵢ): u = ln V + this at the mode's single-speed optimum Ω*ᵢ.
    offset: f64,
    /// The leaf's speed range (m/s) holding its mass.
    v_lo: f64,
    v_hi: f64,
    /// Extremum separation of the resonance alone, 2ζ (capped at 1, the scale of a
    /// heavily damped kernel).
    resonance: f64,
    spread: Spread,
}

impl Band {
    /// The step inside the band at `u`.
    fn step_inside(&self, u: f64) -> f64 {
        let v = (u - self.offset).exp().clamp(self.v_lo, self.v_hi);
        let separation = self
            .resonance
            .max(SPREAD_SEPARATION_PER_SD * self.spread.ln_scale(v));
        separation / NODES_PER_SEPARATION
    }

    /// The step at `u`: inside, or graded with the distance outside.
    fn step(&self, u: f64) -> f64 {
        if u < self.lo {
            // Lands at distance d/(1 + GAP_GROWTH) − step before the band.
            self.step_inside(self.lo) + GAP_GROWTH / (1.0 + GAP_GROWTH) * (self.lo - u)
        } else if u > self.hi {
            self.step_inside(self.hi) + GAP_GROWTH * (u - self.hi)
        } else {
            self.step_inside(u)
        }
    }
}

/// The speed range holding a leaf's mass and how its density varies.
fn leaf_support(leaf: &SpeedDistribution) -> Option<(f64, f64, Spread)> {
    match leaf {
        SpeedDistribution::Normal { mean, sd } => Some((
            (mean - NORMAL_BAND_SD * sd).max(0.0),
            mean + NORMAL_BAND_SD * sd,
            Spread::Normal { sd: *sd },
        )),
        SpeedDistribution::Uniform { min, max } => {
            let lo = min.max(0.0);
            Some((lo, *max, Spread::Flat { lo, hi: *max }))
        }
        SpeedDistribution::Constant { speed } => Some((*speed, *speed, Spread::Point)),
        SpeedDistribution::Empirical(e) => {
            let mut breaks = Vec::new();
            e.breaks(&mut breaks);
            let (lo, hi) = (*breaks.first()?, *breaks.last()?);
            Some((lo, hi, Spread::Kernel { h: e.bandwidth() }))
        }
        SpeedDistribution::Mixture(_) => None,
    }
}

fn bands(model: &GrowthModel, dist: &SpeedDistribution) -> Vec<Band> {
    let mut out = Vec::new();
    for (_, leaf) in dist.leaves() {
        let Some((v_lo, v_hi, spread)) = leaf_support(leaf) else {
            continue;
        };
        for m in &model.modes {
            let offset = (2.0 * PI / m.peak_excitation()).ln();
            let resonance = (2.0 * m.zeta).min(1.0);
            // The trough lies 2ζ to the right of the peak (longer wavelength, lower
            // excitation); one more separation either side covers the shoulders.
            let lo = if v_lo > 0.0 {
                v_lo.ln() + offset - resonance
            } else {
                f64::NEG_INFINITY
            };
            let hi = v_hi.ln() + offset + 2.0 * resonance;
            out.push(Band {
                lo,
                hi,
                offset,
                v_lo: v_lo.max(f64::MIN_POSITIVE),
                v_hi,
                resonance,
                spread,
            });
        }
    }
    out
}

/// Scan nodes in u = ln λ over [ln λ_min, ln λ_max], ascending, both ends included.
pub(super) fn grid(model: &GrowthModel, dist: &SpeedDistribution, lo: f64, hi: f64) -> Vec<f64> {
    let bands = bands(model, dist);
    let floor = (hi - lo) / MAX_NODES as f64;
    let mut nodes = vec![lo];
    let mut u = lo;
    while u < hi {
        let step = bands
            .iter()
            .map(|b| b.step(u))
            .fold(MAX_STEP, f64::min)
            .max(floor);
        u = (u + step).min(hi);
        nodes.push(u);
    }
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::growth::Mode;

    #[test]
    fn case_study_grid_resolves_the_peak_and_stays_small() {
        // Table 1 under N(54.7, 4.6) km/h: the peak is at about 98 mm, its extrema
        // ≈ 2.6 · 4.6/54.7 = 0.22 apart in ln λ; the step there must be ≤ a third.
        let m = GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap();
        let d = SpeedDistribution::normal(54.7 / 3.6, 4.6 / 3.6).unwrap();
        let g = grid(&m, &d, 0.01f64.ln(), 1f64.ln());
        assert_eq!(g[0], 0.01f64.ln());
        assert_eq!(*g.last().unwrap(), 0.0);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
        let near = g
            .windows(2)
            .find(|w| w[0] <= 0.098f64.ln() && w[1] > 0.098f64.ln())
            .unwrap();
        // The speed whose optimum excitation Ω* = ω√(1+2ζ) falls on the step's start.
        let v = near[0].exp() * m.modes[0].peak_excitation() / (2.0 * PI);
        let allowed = 2.614 * (4.6 / 3.6) / v / 3.0;
        assert!(
            near[1] - near[0] <= allowed * (1.0 + 1e-9),
            "{near:?} vs {allowed}"
        );
        assert!(g.len() < 20, "{} nodes", g.len());
    }

    #[test]
    fn point_mass_grid_resolves_the_resonance_width() {
        // Constant speed, ζ = 0.002: extrema 0.004 apart → step ≤ 0.0013 at the peak.
        let m = GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.002).unwrap()]).unwrap();
        let d = SpeedDistribution::constant(15.0).unwrap();
        let g = grid(&m, &d, 0.01f64.ln(), 1f64.ln());
        let peak = (2.0 * PI * 15.0 / m.modes[0].peak_excitation()).ln();
        let near = g.windows(2).find(|w| w[0] <= peak && w[1] > peak).unwrap();
        assert!(near[1] - near[0] <= 0.004 / 3.0 * 1.0001, "{near:?}");
    }
}
