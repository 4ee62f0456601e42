//! Expectations over pass-speed distributions.
//!
//! The integrands of Eq. (2), (5) and (23) are smooth except near a few speeds: a
//! modal resonance, whose width in speed is about ζ·V, or a kink such as |v² − u²| at
//! v = u. A fixed coarse rule misses a resonance of ζ = 0.005 under a wide spread, and
//! an adaptive rule makes the result a non-smooth function of the parameters (its
//! partition jumps), which spoils the refinement of a maximum. We therefore build a
//! *graded* partition: breakpoints at the distribution's own scale (every σ for a
//! normal) and, around each feature, at `at ± width·2^k`. On every panel the integrand
//! is analytic in a neighbourhood proportional to the panel, so an 8-point
//! Gauss–Legendre rule converges geometrically; the result moves smoothly with the
//! feature positions. [`adaptive_integrate`] (Gauss–Kronrod 7/15) is the independent
//! reference that the tests compare against.

use super::SpeedDistribution;
use gauss_quad::GaussLegendre;
use std::sync::OnceLock;

/// A place where the integrand changes quickly: a resonance at speed `at` (m/s) with
/// half-width `width` (m/s), or a kink if `width` is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feature {
    pub at: f64,
    pub width: f64,
}

/// Normal tails beyond 8σ are dropped: their mass is 1.2e-15, far below the 1e-6
/// relative target even where the integrand is 100× its mean.
const NORMAL_BREAKS_SD: [f64; 6] = [0.0, 1.5, 3.0, 4.5, 6.0, 8.0];
/// Gauss–Legendre points per panel. With the graded partition 8 points give about
/// 3e-10 relative on the resonance integrands of Eq. (23) (against scipy's QUADPACK in
/// validation/analytic_growth, and the adaptive reference down to ζ = 0.005 with
/// σ/V̄ = 0.2).
const POINTS_PER_PANEL: usize = 8;

/// Points per panel of the coarse rule used only to rank candidates (about 1e-4
/// relative).
const COARSE_POINTS_PER_PANEL: usize = 4;

/// A value an expectation can be taken of: a number, or several computed together
/// from one evaluation (such as a function with its derivatives), so that they share
/// the quadrature nodes and the density.
pub trait Additive:
    Copy + std::ops::Add<Output = Self> + std::ops::Mul<f64, Output = Self>
{
    const ZERO: Self;
}

impl Additive for f64 {
    const ZERO: f64 = 0.0;
}

/// Accuracy of an expectation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accuracy {
    /// About 1e-10 relative to E|f| (the default).
    Full,
    /// About 1e-4 relative; for scans that only rank candidates.
    Coarse,
}

fn rule(accuracy: Accuracy) -> &'static [(f64, f64)] {
    static FULL: OnceLock<GaussLegendre> = OnceLock::new();
    static COARSE: OnceLock<GaussLegendre> = OnceLock::new();
    let (cell, n) = match accuracy {
        Accuracy::Full => (&FULL, POINTS_PER_PANEL),
        Accuracy::Coarse => (&COARSE, COARSE_POINTS_PER_PANEL),
    };
    cell.get_or_init(|| GaussLegendre::new(n).expect("degree ≥ 2 is valid"))
        .as_node_weight_pairs()
}

/// E[f(V)] over `dist`, see the module documentation.
pub fn expect<F: Fn(f64) -> f64 + ?Sized>(
    dist: &SpeedDistribution,
    f: &F,
    features: &[Feature],
) -> f64 {
    expect_with(dist, f, features, Accuracy::Full)
}

/// E[f(V)] at a chosen accuracy.
///
/// Generic over `f` so that the integrand inlines into the quadrature loop (one
/// indirect call per point was a fifth of the growth-rate time).
pub fn expect_with<T: Additive, F: Fn(f64) -> T + ?Sized>(
    dist: &SpeedDistribution,
    f: &F,
    features: &[Feature],
    accuracy: Accuracy,
) -> T {
    let mut total = T::ZERO;
    let mut breaks = Vec::with_capacity(48);
    for (weight, leaf) in dist.leaves() {
        total = total + expect_leaf(leaf, f, features, &mut breaks, rule(accuracy)) * weight;
    }
    total
}

/// E[f(V)] over one leaf (not a mixture); `breaks` is scratch space.
fn expect_leaf<T: Additive, F: Fn(f64) -> T + ?Sized>(
    leaf: &SpeedDistribution,
    f: &F,
    features: &[Feature],
    breaks: &mut Vec<f64>,
    nodes: &[(f64, f64)],
) -> T {
    breaks.clear();
    let scale = match leaf {
        SpeedDistribution::Constant { speed } => return f(*speed),
        SpeedDistribution::Normal { mean, sd } => {
            let lo = (mean - NORMAL_BREAKS_SD[5] * sd).max(0.0);
            breaks.push(lo);
            for k in NORMAL_BREAKS_SD {
                for v in [mean - k * sd, mean + k * sd] {
                    if v > lo {
                        breaks.push(v);
                    }
                }
            }
            NORMAL_BREAKS_SD[1] * sd
        }
        SpeedDistribution::Uniform { min, max } => {
            let lo = min.max(0.0);
            breaks.extend((0..=4).map(|i| lo + (max - lo) * i as f64 / 4.0));
            0.25 * (max - lo)
        }
        SpeedDistribution::Empirical(e) => {
            e.breaks(breaks);
            0.5 * e.bandwidth()
        }
        SpeedDistribution::Mixture(_) => unreachable!("leaves() flattens mixtures"),
    };
    breaks.sort_unstable_by(f64::total_cmp);
    let (lo, hi) = (breaks[0], breaks[breaks.len() - 1]);
    add_feature_breaks(features, lo, hi, scale, breaks);
    breaks.sort_unstable_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-13 * hi.abs());
    match leaf {
        SpeedDistribution::Normal { mean, sd } => {
            // The truncated normal density with its constants hoisted out of the loop.
            let inv_sd = 1.0 / sd;
            let norm =
                inv_sd / ((2.0 * std::f64::consts::PI).sqrt() * super::normal_cdf(mean * inv_sd));
            integrate_panels(breaks, nodes, |v| {
                let z = (v - mean) * inv_sd;
                f(v) * norm * (-0.5 * z * z).exp()
            })
        }
        _ => integrate_panels(breaks, nodes, |v| f(v) * leaf.pdf(v)),
    }
}

/// Adds graded breakpoints `at ± width·2^k`, k = −1, 0, 1, …, until they reach the
/// leaf's own panel size `scale`, for every feature within reach of [lo, hi].
fn add_feature_breaks(features: &[Feature], lo: f64, hi: f64, scale: f64, out: &mut Vec<f64>) {
    let span = hi - lo;
    for feat in features {
        if !(feat.at.is_finite() && feat.width.is_finite()) {
            continue;
        }
        if feat.at < lo - span || feat.at > hi + span {
            continue;
        }
        if feat.at > lo && feat.at < hi {
            out.push(feat.at);
        }
        if feat.width <= 0.0 {
            continue;
        }
        // Beyond `scale` the leaf's own panels are already fine enough for a feature
        // of this width; the feature may be far outside, then start where it matters.
        let mut d = 0.5 * feat.width;
        let reach = scale + (feat.at - hi).max(lo - feat.at).max(0.0);
        while d < reach {
            for v in [feat.at - d, feat.at + d] {
                if v > lo && v < hi {
                    out.push(v);
                }
            }
            d *= 2.0;
        }
    }
}

/// Σ over panels of Gauss–Legendre.
fn integrate_panels<T: Additive>(breaks: &[f64], nodes: &[(f64, f64)], g: impl Fn(f64) -> T) -> T {
    breaks.windows(2).fold(T::ZERO, |total, w| {
        let (half, mid) = (0.5 * (w[1] - w[0]), 0.5 * (w[1] + w[0]));
        let panel = nodes
            .iter()
            .fold(T::ZERO, |acc, (x, wt)| acc + g(mid + half * x) * *wt);
        total + panel * half
    })
}

const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Gauss–Kronrod 7/15 on [a, b]: (Kronrod estimate, |Kronrod − Gauss|).
fn gk15(a: f64, b: f64, g: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let (half, mid) = (0.5 * (b - a), 0.5 * (a + b));
    let fc = g(mid);
    let mut k = WGK[7] * fc;
    let mut gauss = WG[3] * fc;
    for j in 0..7 {
        let d = half * XGK[j];
        let s = g(mid - d) + g(mid + d);
        k += WGK[j] * s;
        if j % 2 == 1 {
            gauss += WG[j / 2] * s;
        }
    }
    (k * half, ((k - gauss) * half).abs())
}

/// Globally adaptive Gauss–Kronrod integration of `g` over [a, b] to an absolute
/// error below `tol` (bisection of the panel of largest error estimate, at most
/// `max_panels` panels). Returns (integral, error estimate).
pub fn adaptive_integrate(
    g: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
    max_panels: usize,
) -> (f64, f64) {
    let (r, e) = gk15(a, b, g);
    let mut panels = vec![(a, b, r, e)];
    loop {
        let err: f64 = panels.iter().map(|p| p.3).sum();
        if err <= tol || panels.len() >= max_panels {
            return (panels.iter().map(|p| p.2).sum(), err);
        }
        let (i, _) = panels
            .iter()
            .enumerate()
            .max_by(|x, y| x.1 .3.total_cmp(&y.1 .3))
            .expect("at least one panel");
        let (pa, pb, _, _) = panels.swap_remove(i);
        let pm = 0.5 * (pa + pb);
        let (r1, e1) = gk15(pa, pm, g);
        let (r2, e2) = gk15(pm, pb, g);
        panels.push((pa, pm, r1, e1));
        panels.push((pm, pb, r2, e2));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_integrates_known_functions() {
        let (r, _) = adaptive_integrate(&|x: f64| x.sin(), 0.0, std::f64::consts::PI, 1e-14, 1000);
        assert!((r - 2.0).abs() < 1e-13);
        // Narrow Lorentzian: ∫ w/((x−c)²+w²) over R = π; over [−1, 1] with c=0.1, w=1e-4.
        let (w, c): (f64, f64) = (1e-4, 0.1);
        let exact = ((1.0 - c) / w).atan() + ((1.0 + c) / w).atan();
        let (r, _) = adaptive_integrate(
            &|x| w / ((x - c) * (x - c) + w * w),
            -1.0,
            1.0,
            1e-13,
            10000,
        );
        assert!((r - exact).abs() < 1e-11);
    }

    #[test]
    fn graded_partition_resolves_narrow_lorentzian_under_wide_normal() {
        // ζ = 0.005 resonance under σ/V̄ = 0.2: the case named in the issue.
        let d = SpeedDistribution::normal(15.0, 3.0).unwrap();
        let (c, w) = (16.3, 0.005 * 16.3);
        let f = |v: f64| w / ((v - c) * (v - c) + w * w);
        let got = d.expect(f, &[Feature { at: c, width: w }]);
        let g = |v: f64| f(v) * d.pdf(v);
        let (reference, err) = adaptive_integrate(&g, 0.0, 45.0, 1e-14, 100_000);
        assert!(err < 1e-12);
        assert!(
            (got - reference).abs() < 1e-9 * reference,
            "{got} vs {reference}"
        );
    }
}
