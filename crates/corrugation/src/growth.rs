//! Analytic expected corrugation growth under a pass-speed distribution
//! (Eq. 2, 3, 23, 25 and Appendix A, in the corrected form of ERRATA.md).
//!
//! Per pass at speed V, a profile component of wavelength λ is excited at
//! Ω = 2πV/λ and multiplied by the per-pass transfer
//!
//!   H(Ω) = α − Kb Σᵢ Kcᵢ ωᵢ² / (ωᵢ² − Ω² + 2jζᵢωᵢΩ),   α = 1 + Kb   (Eq. 20, 22, 25).
//!
//! With independent pass speeds the expected log-amplitude grows by E[ln|H|] per pass,
//! so the growth spectrum is G(λ) = exp(E_V[ln|H(2πV/λ)|]) − 1 (Eq. 2, 23) and the
//! growth rate is its maximum Gr = max_λ G(λ) (Eq. 1, 3).

use crate::error::{require_in_range, require_positive, Error, Result};
use crate::speed::quadrature::{self, Accuracy};
use crate::speed::{Feature, SpeedDistribution};
use num_complex::Complex64;
use std::f64::consts::PI;

mod poles;
mod refine;
mod scan;
mod spectrum;

use refine::{vertex, Peak};
use spectrum::Spectrum;

/// One mode of the combined wheel/rail system (Table 1, Eq. 24).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Modal sensitivity of contact deflection to profile, Kc = k_c (1 − p)² / (m ω²).
    pub kc: f64,
    /// Natural frequency ωᵢ (rad/s).
    pub omega: f64,
    /// Damping ratio ζᵢ.
    pub zeta: f64,
}

/// The 2D growth model: wear sensitivity Kb and the modes.
#[derive(Debug, Clone, PartialEq)]
pub struct GrowthModel {
    /// Kb = Δz₀ C_ξP k_c / P₀ (Eq. 21).
    pub kb: f64,
    pub modes: Vec<Mode>,
}

impl Mode {
    /// A validated mode; `index` names it in errors (`model.modes[i].…`).
    pub fn new(index: usize, kc: f64, omega: f64, zeta: f64) -> Result<Self> {
        let key = |k: &str| format!("model.modes[{index}].{k}");
        require_in_range(&key("kc"), kc, 0.0, 1e3)?;
        require_positive(&key("natural_frequency_rad_s"), omega)?;
        require_in_range(&key("damping_ratio"), zeta, 1e-6, 10.0)?;
        Ok(Mode { kc, omega, zeta })
    }

    /// 1/Dᵢ where Dᵢ = 1 − S² + 2jζS, S = Ω/ωᵢ.
    fn inv_d(&self, omega_exc: f64) -> Complex64 {
        let s = omega_exc / self.omega;
        reciprocal(Complex64::new(1.0 - s * s, 2.0 * self.zeta * s))
    }

    /// Excitation frequency of the maximum per-pass growth of this mode alone at one
    /// speed, Ω* = ω√(1 + 2ζ) (from maximising −Re(1/D), see ERRATA.md).
    pub fn peak_excitation(&self) -> f64 {
        self.omega * (1.0 + 2.0 * self.zeta).sqrt()
    }
}

impl GrowthModel {
    /// A validated model (Kb in (0, 1), at least one mode).
    pub fn new(kb: f64, modes: Vec<Mode>) -> Result<Self> {
        require_in_range("model.kb", kb, f64::MIN_POSITIVE, 1.0)?;
        if modes.is_empty() {
            return Err(Error::param("model.modes", "at least one mode is needed"));
        }
        Ok(GrowthModel { kb, modes })
    }

    /// α = 1 + Kb (Eq. 22).
    pub fn alpha(&self) -> f64 {
        1.0 + self.kb
    }

    /// Per-pass transfer H(Ω) at excitation frequency Ω = 2πV/λ (Eq. 20, 23, 25).
    pub fn transfer(&self, omega_exc: f64) -> Complex64 {
        1.0 + self.deviation(omega_exc)
    }

    /// w = H − 1 = Kb (1 − Σ Kcᵢ/Dᵢ), kept separate because |w| ~ 1e-5 and
    /// ln|1 + w| must not lose it to rounding.
    fn deviation(&self, omega_exc: f64) -> Complex64 {
        let sum: Complex64 = self.modes.iter().map(|m| m.kc * m.inv_d(omega_exc)).sum();
        self.kb * (1.0 - sum)
    }

    /// ln|H(Ω)|, accurate to rounding of w (Eq. 23 integrand).
    pub fn ln_abs_transfer(&self, omega_exc: f64) -> f64 {
        let w = self.deviation(omega_exc);
        0.5 * ln_1p(2.0 * w.re + w.norm_sqr())
    }

    /// Ω · d ln|H| / dΩ: the sensitivity of the integrand to the wavelength, since
    /// d ln|H(2πV/λ)| / d ln λ = −Ω ∂ ln|H|/∂Ω.
    pub fn ln_abs_transfer_log_slope(&self, omega_exc: f64) -> f64 {
        // H = 1 + Kb(1 − Σ Kc/D), dH/dΩ = Kb Σ Kc D'/D², D' = (−2S + 2jζ)/ω.
        let (mut sum, mut dsum) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        for m in &self.modes {
            let inv = m.inv_d(omega_exc);
            let s = omega_exc / m.omega;
            sum += m.kc * inv;
            dsum += m.kc * Complex64::new(-2.0 * s, 2.0 * m.zeta) / m.omega * inv * inv;
        }
        let h = 1.0 + self.kb * (1.0 - sum);
        omega_exc * (self.kb * dsum * h.conj()).re / h.norm_sqr()
    }

    /// Resonance features in speed for wavelength λ: Vᵢ = λωᵢ/(2π), width ζᵢVᵢ.
    fn features(&self, wavelength: f64) -> Vec<Feature> {
        self.modes
            .iter()
            .map(|m| {
                let at = wavelength * m.omega / (2.0 * PI);
                Feature {
                    at,
                    width: m.zeta * at,
                }
            })
            .collect()
    }

    /// E_V[ln|H(2πV/λ)|]: the expected log growth per pass at wavelength λ.
    pub fn expected_log_growth(&self, dist: &SpeedDistribution, wavelength: f64) -> f64 {
        Spectrum::new(self, dist).value(wavelength)
    }

    fn expected_log_growth_with(
        &self,
        dist: &SpeedDistribution,
        wavelength: f64,
        accuracy: Accuracy,
    ) -> f64 {
        let k = 2.0 * PI / wavelength;
        quadrature::expect_with(
            dist,
            &|v| self.ln_abs_transfer(k * v),
            &self.features(wavelength),
            accuracy,
        )
    }

    /// E[ln|H|] for ranking the scan nodes: the coarse rule, and where |w| is small
    /// the first-order integrand ln|1 + w| ≈ Re w = Kb (1 − Σ Kcᵢ Re 1/Dᵢ), which
    /// needs no logarithm and no complex division. Its error, below ½|w|² per point,
    /// is ≤ ½ max|w| of the spectrum's variation (which is itself of order |w|).
    fn coarse_log_growth(
        &self,
        dist: &SpeedDistribution,
        wavelength: f64,
        first_order: bool,
    ) -> f64 {
        if !first_order {
            return self.expected_log_growth_with(dist, wavelength, Accuracy::Coarse);
        }
        let k = 2.0 * PI / wavelength;
        let re_w = |v: f64| {
            let sum: f64 = self
                .modes
                .iter()
                .map(|m| {
                    let s = k * v / m.omega;
                    let (re, im) = (1.0 - s * s, 2.0 * m.zeta * s);
                    m.kc * re / (re * re + im * im)
                })
                .sum();
            self.kb * (1.0 - sum)
        };
        quadrature::expect_with(dist, &re_w, &self.features(wavelength), Accuracy::Coarse)
    }

    /// An upper bound on |w| = |H − 1| over all excitations:
    /// Kb (1 + Σ Kcᵢ max|1/Dᵢ|), max|1/D| = 1/(2ζ√(1 − ζ²)) for ζ < 1/√2, else 1.
    fn max_deviation(&self) -> f64 {
        let peaks: f64 = self
            .modes
            .iter()
            .map(|m| {
                let z = m.zeta;
                let max_inv = if z < std::f64::consts::FRAC_1_SQRT_2 {
                    1.0 / (2.0 * z * (1.0 - z * z).sqrt())
                } else {
                    1.0
                };
                m.kc * max_inv
            })
            .sum();
        self.kb * (1.0 + peaks)
    }

    /// G(λ) = exp(E_V[ln|H(2πV/λ)|]) − 1 (Eq. 2, 23); for one speed |H| − 1 (Eq. 25).
    pub fn growth_at(&self, dist: &SpeedDistribution, wavelength: f64) -> f64 {
        self.expected_log_growth(dist, wavelength).exp_m1()
    }

    /// dE[ln|H|]/d ln λ, used to refine the maximum of G.
    #[cfg(test)]
    fn log_growth_slope(&self, dist: &SpeedDistribution, wavelength: f64) -> f64 {
        Spectrum::new(self, dist).slope(wavelength)
    }

    /// dE[ln|H|]/d ln λ by quadrature.
    fn log_growth_slope_of(&self, dist: &SpeedDistribution, wavelength: f64) -> f64 {
        let k = 2.0 * PI / wavelength;
        -dist.expect(
            |v| self.ln_abs_transfer_log_slope(k * v),
            &self.features(wavelength),
        )
    }

    /// G(λ) on `wavelengths` (m).
    pub fn growth_spectrum(&self, dist: &SpeedDistribution, wavelengths: &[f64]) -> Vec<f64> {
        let spectrum = Spectrum::new(self, dist);
        wavelengths
            .iter()
            .map(|&l| spectrum.value(l).exp_m1())
            .collect()
    }

    /// Gr = max_λ G(λ) over [λ_min, λ_max] (Eq. 3), with the dominant wavelength and
    /// its frequency at the mean speed.
    ///
    /// E[ln|H|] is sampled (coarse rule) on the grid of [`scan::grid`], dense enough
    /// that every local maximum of G appears as a local maximum of the samples. Each
    /// sampled maximum that could be the global one is refined at full accuracy by
    /// [`Spectrum::climb`]; the best is Gr. If it lies on an end of the range,
    /// `peak_at_range_edge` says so: the true maximum is then outside the range.
    pub fn growth_rate(
        &self,
        dist: &SpeedDistribution,
        range: WavelengthRange,
    ) -> Result<GrowthRate> {
        let nodes = scan::grid(self, dist, range.min_m.ln(), range.max_m.ln());
        let spectrum = Spectrum::new(self, dist);
        let coarse: Vec<f64> = nodes.iter().map(|&u| spectrum.ranking_value(u)).collect();
        let top = coarse.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let bottom = coarse.iter().copied().fold(f64::INFINITY, f64::min);
        if !(top.is_finite() && bottom.is_finite()) {
            return Err(Error::Numerical("growth spectrum is not finite".into()));
        }
        // A sampled maximum lies within a third of a peak's extremum separation of the
        // peak, so its value is well above half the peak's height over the spectrum's
        // minimum; a quarter of the spectrum's total variation is ample margin (the
        // coarse rule's 1e-4 relative error is far smaller).
        let threshold = top - CANDIDATE_FRACTION * (top - bottom);
        let mut best: Option<Peak> = None;
        for i in 0..nodes.len() {
            let left = i == 0 || coarse[i] >= coarse[i - 1];
            let right = i == nodes.len() - 1 || coarse[i] >= coarse[i + 1];
            if !(left && right && coarse[i] >= threshold) {
                continue;
            }
            let peak = spectrum.climb(&nodes, i, vertex(&nodes, &coarse, i));
            if best.is_none_or(|b| peak.log_growth > b.log_growth) {
                best = Some(peak);
            }
        }
        let mut peak =
            best.ok_or_else(|| Error::Numerical("no maximum of the growth spectrum".into()))?;
        let mut wavelength = peak.ln_wavelength.exp();
        if peak.at_range_edge {
            // The end itself, not its round trip through ln and exp.
            wavelength = if peak.ln_wavelength == nodes[0] {
                range.min_m
            } else {
                range.max_m
            };
            peak.log_growth = spectrum.value(wavelength);
        }
        Ok(GrowthRate {
            growth_rate: peak.log_growth.exp_m1(),
            dominant_wavelength_m: wavelength,
            dominant_frequency_hz: dist.mean() / wavelength,
            peak_at_range_edge: peak.at_range_edge,
        })
    }
}

/// 1/z with one real division (`Complex64::inv` and `/` divide twice); the same
/// bits wherever the model needs 1/D.
#[inline]
fn reciprocal(z: Complex64) -> Complex64 {
    let r = 1.0 / z.norm_sqr();
    Complex64::new(z.re * r, -z.im * r)
}

/// ln(1 + t). For |t| ≤ 2⁻⁹ (every site: |t| ≈ 2|w| ~ 1e-5) the series to t⁶,
/// whose remainder t⁷/7 is below 1.1e-17·|t| (under the rounding of the sum), three
/// times cheaper than the library's `ln_1p`; beyond, the library.
#[inline]
pub(crate) fn ln_1p(t: f64) -> f64 {
    if t.abs() > 1.0 / 512.0 {
        return t.ln_1p();
    }
    let p = 1.0 / 5.0 - t / 6.0;
    let p = -1.0 / 4.0 + t * p;
    let p = 1.0 / 3.0 + t * p;
    let p = -0.5 + t * p;
    t + t * t * p
}

/// Largest |w| for which the scan ranks nodes with the first-order integrand: the
/// ranking error is then ≤ 5e-4 of the spectrum's variation, far inside the
/// candidate margin below (the refinement itself is exact).
const FIRST_ORDER_DEVIATION: f64 = 1e-3;

/// Sampled maxima below `top − CANDIDATE_FRACTION·(top − bottom)` are not refined
/// (see [`GrowthModel::growth_rate`]).
const CANDIDATE_FRACTION: f64 = 0.25;

/// Wavelength range of the search (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavelengthRange {
    pub min_m: f64,
    pub max_m: f64,
}

impl Default for WavelengthRange {
    /// 10–1000 mm, the range of wear-type corrugation and more.
    fn default() -> Self {
        WavelengthRange {
            min_m: 0.010,
            max_m: 1.0,
        }
    }
}

impl WavelengthRange {
    /// A validated range (0 < min < max).
    pub fn new(min_m: f64, max_m: f64) -> Result<Self> {
        require_positive("min_wavelength_m", min_m)?;
        require_positive("max_wavelength_m", max_m)?;
        if min_m >= max_m {
            return Err(Error::param(
                "min_wavelength_m",
                "must be < max_wavelength_m",
            ));
        }
        Ok(WavelengthRange { min_m, max_m })
    }

    /// `n` log-spaced wavelengths.
    pub fn log_grid(&self, n: usize) -> Vec<f64> {
        let n = n.max(2);
        (0..n)
            .map(|i| self.min_m * (self.max_m / self.min_m).powf(i as f64 / (n - 1) as f64))
            .collect()
    }
}

/// Growth rate and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GrowthRate {
    /// Gr = max_λ G(λ) per wheelset pass (Eq. 3).
    pub growth_rate: f64,
    pub dominant_wavelength_m: f64,
    /// Frequency of the dominant wavelength at the mean speed.
    pub dominant_frequency_hz: f64,
    /// The maximum lies on an end of the wavelength range, so the true maximum of
    /// G(λ) is outside it (and Gr is only the largest value inside).
    pub peak_at_range_edge: bool,
}

#[cfg(test)]
mod peak_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::quadrature::adaptive_integrate;

    fn table1() -> GrowthModel {
        GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap()
    }

    #[test]
    fn constant_speed_equals_eq25() {
        // σ → 0: G(λ) = |H(2πV/λ)| − 1 with H from Eq. (25), S = jΩ/ω.
        let m = table1();
        let v = 54.7 / 3.6;
        let d = SpeedDistribution::constant(v).unwrap();
        for l in [0.05, 0.1, 0.11, 0.2] {
            let om = 2.0 * PI * v / l;
            let s = Complex64::new(0.0, om / 850.0);
            let h25 = 1.0 + 2.4e-6 * (1.0 - 0.785 / (s * s + 2.0 * 0.014 * s + 1.0));
            let g = m.growth_at(&d, l);
            assert!(
                (g - (h25.norm() - 1.0)).abs() < 1e-9 * g.abs(),
                "{g} vs {}",
                h25.norm() - 1.0
            );
        }
    }

    #[test]
    fn narrow_normal_tends_to_constant_speed() {
        let m = table1();
        let v = 15.0;
        let g0 = m
            .growth_rate(
                &SpeedDistribution::constant(v).unwrap(),
                WavelengthRange::default(),
            )
            .unwrap();
        let gs = m
            .growth_rate(
                &SpeedDistribution::normal(v, 1e-5 * v).unwrap(),
                WavelengthRange::default(),
            )
            .unwrap();
        // σ/V = 1e-5 ≪ ζ: the resonance is not smeared; relative change O((σ/ζV)²) ~ 1e-6.
        assert!((gs.growth_rate - g0.growth_rate).abs() < 1e-5 * g0.growth_rate);
    }

    #[test]
    fn small_zeta_peak_matches_closed_form() {
        // Gr ≈ Kb (1 + Kc/(4ζ)) for small ζ (ERRATA.md), to O(ζ) relative.
        for zeta in [0.002, 0.005, 0.014] {
            let m =
                GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, zeta).unwrap()]).unwrap();
            let g = m
                .growth_rate(
                    &SpeedDistribution::constant(15.0).unwrap(),
                    WavelengthRange::default(),
                )
                .unwrap();
            let closed = 2.4e-6 * (1.0 + 0.785 / (4.0 * zeta));
            assert!(
                (g.growth_rate / closed - 1.0).abs() < 3.0 * zeta,
                "ζ={zeta}: {} vs {closed}",
                g.growth_rate
            );
            // Dominant excitation at ω√(1+2ζ).
            let om = 2.0 * PI * 15.0 / g.dominant_wavelength_m;
            assert!((om / (850.0 * (1.0 + 2.0 * zeta).sqrt()) - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn expectation_matches_adaptive_reference_for_narrow_resonance_wide_spread() {
        // ζ = 0.005, σ/V̄ = 0.2: the hardest case the issue names; 1e-6 relative.
        let m = GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.005).unwrap()]).unwrap();
        let (mean, sd) = (15.0, 3.0);
        let d = SpeedDistribution::normal(mean, sd).unwrap();
        for l in [0.08, 0.111, 0.15] {
            let got = m.expected_log_growth(&d, l);
            let k = 2.0 * PI / l;
            let g = |v: f64| m.ln_abs_transfer(k * v) * d.pdf(v);
            let (reference, err) = adaptive_integrate(&g, 0.0, mean + 10.0 * sd, 1e-19, 200_000);
            assert!(err < 1e-17);
            assert!(
                (got - reference).abs() < 1e-6 * reference.abs(),
                "λ={l}: {got} vs {reference}"
            );
        }
    }

    #[test]
    fn refined_maximum_is_stationary() {
        let m = table1();
        let d = SpeedDistribution::normal(54.7 / 3.6, 4.6 / 3.6).unwrap();
        let gr = m.growth_rate(&d, WavelengthRange::default()).unwrap();
        let l = gr.dominant_wavelength_m;
        for f in [1.0 - 1e-3, 1.0 + 1e-3] {
            assert!(m.growth_at(&d, l * f) < gr.growth_rate);
        }
        assert!(m.log_growth_slope(&d, l).abs() < 1e-12);
    }

    #[test]
    fn series_ln_1p_equals_the_library() {
        // The series' remainder is below 1.1e-17·|t| and Horner's rounding a few
        // ulp: 4 ulp (8.9e-16 relative) bounds both; beyond 2⁻⁹ the library itself.
        let mut t = 1e-300;
        while t < 1.0 {
            for x in [t, -t, 1.0 / 512.0, -1.0 / 512.0] {
                let (a, b) = (ln_1p(x), x.ln_1p());
                assert!((a - b).abs() <= 8.9e-16 * b.abs(), "{x}: {a} vs {b}");
            }
            t *= 1.37;
        }
        assert_eq!(ln_1p(0.0), 0.0);
        assert_eq!(ln_1p(0.5), 0.5f64.ln_1p());
    }

    #[test]
    fn mode_and_model_validation() {
        assert!(Mode::new(0, 0.785, -1.0, 0.01).is_err());
        assert!(Mode::new(0, 0.785, 850.0, 0.0).is_err());
        assert!(Mode::new(0, f64::NAN, 850.0, 0.01).is_err());
        assert!(GrowthModel::new(0.0, vec![Mode::new(0, 0.5, 850.0, 0.01).unwrap()]).is_err());
        assert!(GrowthModel::new(1e-6, vec![]).is_err());
    }

    fn one_mode(kb: f64, kc: f64, omega: f64, zeta: f64) -> GrowthModel {
        GrowthModel::new(kb, vec![Mode::new(0, kc, omega, zeta).unwrap()]).unwrap()
    }

    #[test]
    fn maximum_agrees_with_golden_section_search() {
        // Independent optimiser on G itself (no derivative): λ to 1e-6, Gr to 1e-9.
        for (m, d) in [
            (
                table1(),
                SpeedDistribution::normal(54.7 / 3.6, 4.6 / 3.6).unwrap(),
            ),
            (
                table1(),
                SpeedDistribution::normal(54.7 / 3.6, 9.2 / 3.6).unwrap(),
            ),
            (
                one_mode(2.4e-6, 0.785, 850.0, 0.005),
                SpeedDistribution::normal(15.0, 3.0).unwrap(),
            ),
        ] {
            let gr = m.growth_rate(&d, WavelengthRange::default()).unwrap();
            let (mut a, mut b) = (
                (0.8 * gr.dominant_wavelength_m).ln(),
                (1.25 * gr.dominant_wavelength_m).ln(),
            );
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            let e = |u: f64| m.expected_log_growth(&d, u.exp());
            for _ in 0..80 {
                let (c, dd) = (b - phi * (b - a), a + phi * (b - a));
                if e(c) > e(dd) {
                    b = dd
                } else {
                    a = c
                }
            }
            let l = (0.5 * (a + b)).exp();
            assert!(
                (l / gr.dominant_wavelength_m - 1.0).abs() < 1e-6,
                "{l} vs {}",
                gr.dominant_wavelength_m
            );
            let g = e(l.ln()).exp_m1();
            assert!(
                (g / gr.growth_rate - 1.0).abs() < 1e-9,
                "{g} vs {} at {l} vs {}",
                gr.growth_rate,
                gr.dominant_wavelength_m
            );
        }
    }

    #[test]
    fn mixture_of_identical_components_equals_component() {
        let m = table1();
        let d = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let mix = SpeedDistribution::mixture(vec![(0.3, d.clone()), (0.7, d.clone())]).unwrap();
        for l in [0.09, 0.1, 0.12] {
            let (a, b) = (m.growth_at(&d, l), m.growth_at(&mix, l));
            // Same nodes, weights summing to one: equal to rounding.
            assert!((a - b).abs() < 1e-12 * a.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn scaling_speeds_and_frequencies_leaves_g_unchanged() {
        // Ω/ωᵢ = 2πV/(λωᵢ) is invariant under V → cV, ωᵢ → cωᵢ.
        let c = 1.7;
        let m = table1();
        let mc = one_mode(2.4e-6, 0.785, 850.0 * c, 0.014);
        let d = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let dc = SpeedDistribution::normal(15.2 * c, 1.28 * c).unwrap();
        for l in [0.05, 0.1, 0.2] {
            let (a, b) = (m.growth_at(&d, l), mc.growth_at(&dc, l));
            // The partition scales with the speeds too: equal to ~1e-10 (quadrature).
            assert!((a - b).abs() < 1e-9 * a.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn two_modes_reduce_to_one_when_second_has_zero_kc() {
        let m1 = table1();
        let m2 = GrowthModel::new(
            2.4e-6,
            vec![
                Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
                Mode::new(1, 0.0, 2000.0, 0.02).unwrap(),
            ],
        )
        .unwrap();
        let d = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let (a, b) = (
            m1.growth_rate(&d, WavelengthRange::default()).unwrap(),
            m2.growth_rate(&d, WavelengthRange::default()).unwrap(),
        );
        assert!((a.growth_rate - b.growth_rate).abs() < 1e-9 * a.growth_rate);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// Jensen: E[ln|H|] ≤ max ln|H| at one speed, so G_σ(λ) ≤ max_λ G_0(λ).
        #[test]
        fn jensen_bound(kb in 1e-7f64..1e-4, kc in 0.05f64..2.0, omega in 200.0f64..3000.0,
                        zeta in 0.003f64..0.2, mean in 5.0f64..40.0, cv in 0.01f64..0.3,
                        lfrac in 0.3f64..3.0) {
            let m = one_mode(kb, kc, omega, zeta);
            let g0 = m.growth_rate(&SpeedDistribution::constant(mean).unwrap(), WavelengthRange::new(1e-4, 1e3).unwrap()).unwrap();
            let d = SpeedDistribution::normal(mean, cv * mean).unwrap();
            let l = lfrac * 2.0 * PI * mean / omega;
            let gs = m.growth_at(&d, l);
            proptest::prop_assert!(gs <= g0.growth_rate * (1.0 + 1e-9), "{} > {}", gs, g0.growth_rate);
        }

        /// The graded quadrature agrees with the adaptive Gauss–Kronrod reference to
        /// 1e-6 relative (the target) over the parameter ranges of real sites.
        #[test]
        fn expectation_accuracy(zeta in 0.005f64..0.1, cv in 0.005f64..0.25, lfrac in 0.5f64..2.0,
                                kc in 0.1f64..1.5) {
            let m = one_mode(2.4e-6, kc, 850.0, zeta);
            let (mean, sd) = (15.2, 15.2 * cv);
            let d = SpeedDistribution::normal(mean, sd).unwrap();
            let l = lfrac * 2.0 * PI * mean / 850.0;
            let got = m.expected_log_growth(&d, l);
            let k = 2.0 * PI / l;
            let g = |v: f64| m.ln_abs_transfer(k * v) * d.pdf(v);
            let l1 = |v: f64| m.ln_abs_transfer(k * v).abs() * d.pdf(v);
            let lo = (mean - 9.0 * sd).max(0.0);
            let scale = adaptive_integrate(&l1, lo, mean + 9.0 * sd, 1e-16, 100_000).0;
            let (reference, _) = adaptive_integrate(&g, lo, mean + 9.0 * sd, 1e-14 * scale, 200_000);
            proptest::prop_assert!((got - reference).abs() < 1e-6 * reference.abs().max(1e-3 * scale),
                "{} vs {}", got, reference);
        }
    }
}
