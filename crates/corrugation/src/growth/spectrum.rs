//! E[ln|H|] as a function of u = ln λ for one model under one speed distribution
//! (Eq. 2, 23): the closed form of [`PoleExpansion`] on every normal leaf, the
//! graded quadrature of [`crate::speed::quadrature`] on the others.
//!
//! A normal leaf is a normal truncated at V = 0. The closed form averages over the
//! whole line; since ln|H| is even in V (H(−Ω) = conj H(Ω)), the part below 0 equals
//! the integral over V > 0 under the mirrored normal N(−μ, σ²), so
//!
//!   E_trunc = (E_line − Φ(−μ/σ) E[ · | V > 0, V ~ N(−μ, σ²)]) / Φ(μ/σ),
//!
//! whose correction is integrated numerically, where its mass Φ(−μ/σ) matters.

use super::poles::PoleExpansion;
use super::refine::LogGrowthDerivatives;
use super::GrowthModel;
use crate::speed::quadrature::Accuracy;
use crate::speed::{normal_cdf, SpeedDistribution};

/// Below this mass of the normal under V = 0 the truncation is dropped: it moves
/// E[ln|H|] by at most twice the mass times max|ln|H||, 2.6e-12 of the largest value.
const NEGLIGIBLE_TAIL: f64 = 1e-12;
/// Up to this mass the correction is integrated by the coarse rule (1e-4 relative),
/// so its error stays below 1e-10 of max|ln|H||, the full rule's accuracy.
const COARSE_TAIL: f64 = 1e-6;
/// For ranking the scan's nodes (1e-4 of the spectrum's variation is ample, see
/// [`super::GrowthModel::growth_rate`]) a tail below this mass is dropped and a
/// larger one integrated by the coarse rule.
const RANKING_TAIL: f64 = 1e-5;

/// A leaf of the speed distribution with its weight and, for a normal, its masses
/// below V = 0 (Φ(−μ/σ)) and 1/Φ(μ/σ).
struct Leaf<'a> {
    weight: f64,
    dist: &'a SpeedDistribution,
    tail: f64,
    inv_mass: f64,
}

/// One model under one speed distribution.
pub(super) struct Spectrum<'a> {
    pub model: &'a GrowthModel,
    leaves: Vec<Leaf<'a>>,
    poles: Option<PoleExpansion>,
    /// The scan may rank quadrature leaves with the first-order integrand.
    first_order: bool,
}

impl<'a> Spectrum<'a> {
    pub(super) fn new(model: &'a GrowthModel, dist: &'a SpeedDistribution) -> Self {
        let leaves: Vec<Leaf<'a>> = dist
            .leaves()
            .into_iter()
            .map(|(weight, dist)| {
                let (tail, inv_mass) = match dist {
                    SpeedDistribution::Normal { mean, sd } => {
                        (normal_cdf(-mean / sd), 1.0 / normal_cdf(mean / sd))
                    }
                    _ => (0.0, 1.0),
                };
                Leaf {
                    weight,
                    dist,
                    tail,
                    inv_mass,
                }
            })
            .collect();
        let any_normal = leaves
            .iter()
            .any(|l| matches!(l.dist, SpeedDistribution::Normal { .. }));
        Spectrum {
            model,
            leaves,
            poles: any_normal.then(|| PoleExpansion::of(model)).flatten(),
            first_order: model.max_deviation() <= super::FIRST_ORDER_DEVIATION,
        }
    }

    /// E[ln|H|] with its slope and curvature in u, at full accuracy.
    pub(super) fn derivatives(&self, u: f64) -> LogGrowthDerivatives {
        self.sum(u, Accuracy::Full, |leaf| {
            self.model
                .log_growth_derivatives_with(leaf, u, Accuracy::Full)
        })
    }

    /// E[ln|H|] at wavelength λ, full accuracy.
    pub(super) fn value(&self, wavelength: f64) -> f64 {
        self.sum(wavelength.ln(), Accuracy::Full, |leaf| {
            let value = self
                .model
                .expected_log_growth_with(leaf, wavelength, Accuracy::Full);
            LogGrowthDerivatives::value_only(value)
        })
        .value
    }

    /// dE[ln|H|]/d ln λ at wavelength λ, full accuracy.
    pub(super) fn slope(&self, wavelength: f64) -> f64 {
        self.sum(wavelength.ln(), Accuracy::Full, |leaf| {
            LogGrowthDerivatives {
                slope: self.model.log_growth_slope_of(leaf, wavelength),
                ..LogGrowthDerivatives::ZERO
            }
        })
        .slope
    }

    /// E[ln|H|] for ranking the scan's nodes: exact on normal leaves, the coarse
    /// rule on the others.
    pub(super) fn ranking_value(&self, u: f64) -> f64 {
        self.sum(u, Accuracy::Coarse, |leaf| {
            let value = self
                .model
                .coarse_log_growth(leaf, u.exp(), self.first_order);
            LogGrowthDerivatives::value_only(value)
        })
        .value
    }

    /// Σ over leaves of weight × E, the closed form where it applies, else `other`.
    fn sum(
        &self,
        u: f64,
        accuracy: Accuracy,
        other: impl Fn(&SpeedDistribution) -> LogGrowthDerivatives,
    ) -> LogGrowthDerivatives {
        let mut total = LogGrowthDerivatives::ZERO;
        for leaf in &self.leaves {
            let e = match (leaf.dist, &self.poles) {
                (SpeedDistribution::Normal { mean, sd }, Some(poles)) => {
                    self.truncated_normal(poles, leaf, (*mean, *sd), u, accuracy)
                }
                _ => other(leaf.dist),
            };
            total = total + e * leaf.weight;
        }
        total
    }

    /// The closed form over V > 0 (module doc), at full accuracy or for ranking.
    fn truncated_normal(
        &self,
        poles: &PoleExpansion,
        leaf: &Leaf,
        (mean, sd): (f64, f64),
        u: f64,
        accuracy: Accuracy,
    ) -> LogGrowthDerivatives {
        let (tail, mirrored) = (leaf.tail, SpeedDistribution::Normal { mean: -mean, sd });
        let (line, below) = match accuracy {
            Accuracy::Full => {
                let line = poles.normal(mean, sd, u);
                if tail <= NEGLIGIBLE_TAIL {
                    return line;
                }
                let rule = if tail <= COARSE_TAIL {
                    Accuracy::Coarse
                } else {
                    Accuracy::Full
                };
                let below = self.model.log_growth_derivatives_with(&mirrored, u, rule);
                (line, below)
            }
            Accuracy::Coarse => {
                let value_only = LogGrowthDerivatives::value_only;
                let line = value_only(poles.normal_value(mean, sd, u));
                if tail <= RANKING_TAIL {
                    return line;
                }
                // Ranking: the value by the coarse rule (first-order where it may be).
                let below = self
                    .model
                    .coarse_log_growth(&mirrored, u.exp(), self.first_order);
                (line, value_only(below))
            }
        };
        (line + below * -tail) * leaf.inv_mass
    }
}
