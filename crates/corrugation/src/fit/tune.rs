//! Tuning of the 2D model (Kb and each mode's Kc, ω, ζ; Table 1) to field data
//! (Section 4.1): "using the known speed distribution, … corrugation growth rate and
//! the corrugation wavelength, the unknown parameters in Eq. (2) may be estimated".
//!
//! Weighted nonlinear least squares by Levenberg–Marquardt in the coordinates
//! (ln Kb, ln Kcᵢ, ln ωᵢ, ln ζᵢ) — positive by construction — with residuals
//!
//! - (Gr(θ) − Gr_field)/σ_Gr: the growth rate of Eq. (3) under the speed distribution;
//! - (λ*(θ) − λ_field)/σ_λ: the dominant wavelength;
//! - (G(λₖ; θ) − Gₖ)/σₖ for each measured point of the growth spectrum (Eq. 23);
//! - (ln ζᵢ − ln ζ_prior)/σ_ln ζ when a receptance fit supplies the damping (a prior).
//!
//! The Jacobian is by central differences. Uncertainties are the linearised
//! Cov = (JᵀJ)⁻¹ on the identifiable subspace (residuals are already divided by their
//! standard deviations, so no rescaling by s²). A parameter is reported as **not
//! identified** when a direction of parameter space with a singular value of J below
//! 10⁻⁴ of the largest — the null space — holds more than 0.1 of its unit vector
//! (projection norm): the data cannot fix it, LM moves it only along the directions
//! the data do fix, and its value depends on the start (the site's).

use crate::error::{Error, Result};
use crate::growth::{GrowthModel, Mode, WavelengthRange};
use crate::speed::SpeedDistribution;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// A measured point of the growth spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthPoint {
    pub wavelength_m: f64,
    pub growth_per_pass: f64,
    pub sd: f64,
}

/// What the field says.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldData {
    pub growth_rate: f64,
    pub growth_rate_sd: f64,
    pub dominant_wavelength_m: f64,
    pub dominant_wavelength_sd_m: f64,
    /// G(λ) where measurable (may be empty).
    pub spectrum: Vec<GrowthPoint>,
    /// Damping ratio of each mode from a receptance fit: (ζ, relative sd).
    pub damping_prior: Vec<Option<(f64, f64)>>,
}

/// One tuned parameter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    pub value: f64,
    /// Linearised standard error (absolute); None when not identified.
    pub sd: Option<f64>,
    pub identified: bool,
}

/// Tuned mode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TunedMode {
    pub kc: Estimate,
    pub natural_frequency_rad_s: Estimate,
    pub damping_ratio: Estimate,
}

/// Result of [`tune`].
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    pub model: GrowthModel,
    pub kb: Estimate,
    pub modes: Vec<TunedMode>,
    /// (name, normalised residual) of every observation.
    pub residuals: Vec<(String, f64)>,
    /// Gr and λ* of the tuned model.
    pub growth_rate: f64,
    pub dominant_wavelength_m: f64,
    /// Why the optimiser stopped, in words (not a verdict: see `quality`).
    pub termination: String,
    /// How well the tuned model meets the data.
    pub quality: FitQuality,
}

/// How well a tuning meets its data, from the normalised residuals
/// (model − observation)/σ.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FitQuality {
    /// Largest |normalised residual|.
    pub max_abs_normalised_residual: f64,
    /// Root mean square of the normalised residuals.
    pub rms_normalised_residual: f64,
    /// The optimiser stopped regularly (not on an iteration limit or a failure).
    pub optimiser_stopped_regularly: bool,
    /// Every observation met within its standard deviation (|r| ≤ 1) and the
    /// optimiser stopped regularly. The tune command's observations (Gr, λ* and
    /// optional damping priors) are fewer than the parameters, so a model that can
    /// reach the data meets them exactly; a residual beyond its σ means it cannot,
    /// or the search got stuck.
    pub acceptable: bool,
}

impl FitQuality {
    /// The quality of `residuals` (normalised) after a stop that was `regular`.
    pub fn of(residuals: &[f64], regular: bool) -> Self {
        let n = residuals.len().max(1) as f64;
        let max_abs = residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
        FitQuality {
            max_abs_normalised_residual: max_abs,
            rms_normalised_residual: rms,
            optimiser_stopped_regularly: regular,
            acceptable: regular && max_abs <= 1.0,
        }
    }
}

/// Tunes `start` (its Kb and modes are the start values) to `data` under `dist`.
pub fn tune(
    start: &GrowthModel,
    dist: &SpeedDistribution,
    data: &FieldData,
    range: WavelengthRange,
) -> Result<Tuning> {
    for (k, v) in [
        ("growth_rate_sd", data.growth_rate_sd),
        ("dominant_wavelength_sd_m", data.dominant_wavelength_sd_m),
        ("dominant_wavelength_m", data.dominant_wavelength_m),
    ] {
        crate::error::require_positive(k, v)?;
    }
    crate::error::require_finite("growth_rate", data.growth_rate)?;
    for p in &data.spectrum {
        crate::error::require_positive("spectrum.sd", p.sd)?;
        crate::error::require_positive("spectrum.wavelength_m", p.wavelength_m)?;
    }
    let mut params = vec![start.kb.ln()];
    for m in &start.modes {
        params.extend([m.kc.ln(), m.omega.ln(), m.zeta.ln()]);
    }
    let start_params = DVector::from_vec(params);
    let problem = TuneProblem {
        dist: dist.clone(),
        data: data.clone(),
        range,
        params: start_params.clone(),
        last_valid: start_params,
    };
    let (mut done, report) = LevenbergMarquardt::new()
        .with_patience(50)
        .minimize(problem);
    let mut termination = super::describe_termination(&report.termination);
    let mut regular = report.termination.was_successful();
    if done.model().is_none() || done.residuals().is_none() {
        // The search stepped out of the model's valid range (a datum it cannot
        // meet pulls a parameter to a bound): report the last valid point, as a
        // failed fit, rather than nothing.
        done.params = done.last_valid.clone();
        termination = "failed: the search left the model's valid range (kb ≤ 1, kc ≤ 1000, \
                       1e-6 ≤ damping_ratio ≤ 10); the last valid parameters are shown"
            .into();
        regular = false;
    }
    let model = done
        .model()
        .ok_or_else(|| Error::Numerical("tuning left the valid parameter range".into()))?;
    let n = done.params.len();
    // At the edge of the valid range the central differences may step outside:
    // then no uncertainty is known and nothing counts as identified.
    let (sd, identified) = match done.jacobian() {
        Some(j) => linearised_errors(&j),
        None => (vec![f64::NAN; n], vec![false; n]),
    };
    let est = |i: usize, value: f64| Estimate {
        value,
        // sd of ln p → absolute sd ≈ p · sd(ln p).
        sd: identified[i].then(|| value * sd[i]),
        identified: identified[i],
    };
    let modes = model
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| TunedMode {
            kc: est(1 + 3 * i, m.kc),
            natural_frequency_rad_s: est(2 + 3 * i, m.omega),
            damping_ratio: est(3 + 3 * i, m.zeta),
        })
        .collect();
    let rate = model.growth_rate(dist, range)?;
    let normalised = done
        .residuals()
        .map(|r| r.as_slice().to_vec())
        .unwrap_or_default();
    let quality = FitQuality::of(&normalised, regular);
    let residuals = done.residual_names().into_iter().zip(normalised).collect();
    Ok(Tuning {
        kb: est(0, model.kb),
        modes,
        residuals,
        growth_rate: rate.growth_rate,
        dominant_wavelength_m: rate.dominant_wavelength_m,
        termination,
        quality,
        model,
    })
}

/// Standard errors of the coordinates on the identifiable subspace and which
/// coordinates are identified (see the module documentation).
fn linearised_errors(j: &DMatrix<f64>) -> (Vec<f64>, Vec<bool>) {
    let n = j.ncols();
    let svd = j.clone().svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let s = &svd.singular_values;
    let s_max = s.iter().cloned().fold(0.0, f64::max);
    // Squared projection of each coordinate's unit vector on the row space of the
    // well-conditioned directions; the rest, 1 − that, lies in the null space (this
    // holds also when J has fewer rows than columns and the thin SVD omits null rows).
    let mut range_projection = vec![0.0; n];
    let mut var = vec![0.0; n];
    for (r, &sv) in s.iter().enumerate() {
        if sv > 1e-4 * s_max {
            for c in 0..n {
                range_projection[c] += v_t[(r, c)].powi(2);
                var[c] += (v_t[(r, c)] / sv).powi(2);
            }
        }
    }
    let identified: Vec<bool> = range_projection
        .iter()
        .map(|p| (1.0 - p).max(0.0).sqrt() <= 0.1)
        .collect();
    (var.into_iter().map(f64::sqrt).collect(), identified)
}

#[derive(Clone)]
struct TuneProblem {
    dist: SpeedDistribution,
    data: FieldData,
    range: WavelengthRange,
    params: DVector<f64>,
    /// The last parameters LM set that make a valid model.
    last_valid: DVector<f64>,
}

impl TuneProblem {
    fn model_at(&self, p: &DVector<f64>) -> Option<GrowthModel> {
        let modes = (0..(p.len() - 1) / 3)
            .map(|i| {
                Mode::new(
                    i,
                    p[1 + 3 * i].exp(),
                    p[2 + 3 * i].exp(),
                    p[3 + 3 * i].exp(),
                )
                .ok()
            })
            .collect::<Option<Vec<_>>>()?;
        GrowthModel::new(p[0].exp(), modes).ok()
    }

    fn model(&self) -> Option<GrowthModel> {
        self.model_at(&self.params)
    }

    fn residual_names(&self) -> Vec<String> {
        let mut names = vec![
            "growth_rate".to_string(),
            "dominant_wavelength_m".to_string(),
        ];
        for p in &self.data.spectrum {
            names.push(format!("growth_at_{:.1}_mm", p.wavelength_m * 1e3));
        }
        for (i, prior) in self.data.damping_prior.iter().enumerate() {
            if prior.is_some() {
                names.push(format!("damping_ratio_prior[{i}]"));
            }
        }
        names
    }

    fn residuals_at(&self, p: &DVector<f64>) -> Option<DVector<f64>> {
        let model = self.model_at(p)?;
        let d = &self.data;
        let rate = model.growth_rate(&self.dist, self.range).ok()?;
        let mut r = vec![
            (rate.growth_rate - d.growth_rate) / d.growth_rate_sd,
            (rate.dominant_wavelength_m - d.dominant_wavelength_m) / d.dominant_wavelength_sd_m,
        ];
        for g in &d.spectrum {
            r.push((model.growth_at(&self.dist, g.wavelength_m) - g.growth_per_pass) / g.sd);
        }
        for (i, prior) in d.damping_prior.iter().enumerate() {
            if let (Some((z, rel_sd)), Some(m)) = (prior, model.modes.get(i)) {
                r.push((m.zeta / z).ln() / rel_sd);
            }
        }
        let v = DVector::from_vec(r);
        v.iter().all(|x| x.is_finite()).then_some(v)
    }
}

/// Step of the central differences in the log coordinates. The growth rate is found
/// to 1e-9 in ln λ (growth.rs), so a step of 1e-4 keeps the rounding of the
/// derivative ~1e-5 relative.
const FD_STEP: f64 = 1e-4;

impl LeastSquaresProblem<f64, Dyn, Dyn> for TuneProblem {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.params = x.clone();
        if self.model_at(x).is_some() {
            self.last_valid = x.clone();
        }
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals_at(&self.params)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let n = self.params.len();
        let m = self.residuals()?.len();
        let mut j = DMatrix::zeros(m, n);
        for c in 0..n {
            let mut up = self.params.clone();
            let mut down = self.params.clone();
            up[c] += FD_STEP;
            down[c] -= FD_STEP;
            let d = (self.residuals_at(&up)? - self.residuals_at(&down)?) / (2.0 * FD_STEP);
            j.set_column(c, &d);
        }
        Some(j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::kmh_to_ms;

    fn table1() -> GrowthModel {
        GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap()
    }

    fn dist() -> SpeedDistribution {
        SpeedDistribution::normal(kmh_to_ms(54.7), kmh_to_ms(4.6)).unwrap()
    }

    fn perturbed() -> GrowthModel {
        GrowthModel::new(3.0e-6, vec![Mode::new(0, 0.6, 800.0, 0.02).unwrap()]).unwrap()
    }

    /// With a growth spectrum measured off the peak as well as Gr and λ*, every
    /// parameter of Table 1 is identified and recovered within 3 reported standard
    /// errors (noise-free data generated by the model itself: recovery must be to the
    /// LM tolerance, far inside 3σ; the σ are those of 1 % measurement errors).
    #[test]
    fn recovers_table1_from_a_growth_spectrum() {
        let truth = table1();
        let d = dist();
        let range = WavelengthRange::default();
        let rate = truth.growth_rate(&d, range).unwrap();
        let spectrum: Vec<GrowthPoint> = [0.04, 0.06, 0.08, 0.09, 0.1, 0.11, 0.12, 0.14, 0.2, 0.4]
            .iter()
            .map(|&l| {
                let g = truth.growth_at(&d, l);
                GrowthPoint {
                    wavelength_m: l,
                    growth_per_pass: g,
                    sd: 0.01 * rate.growth_rate,
                }
            })
            .collect();
        let data = FieldData {
            growth_rate: rate.growth_rate,
            growth_rate_sd: 0.01 * rate.growth_rate,
            dominant_wavelength_m: rate.dominant_wavelength_m,
            dominant_wavelength_sd_m: 0.001,
            spectrum,
            damping_prior: vec![None],
        };
        let t = tune(&perturbed(), &d, &data, range).unwrap();
        let check = |e: Estimate, truth: f64, what: &str| {
            assert!(e.identified, "{what} not identified: {e:?}");
            let sd = e.sd.unwrap();
            assert!(
                (e.value - truth).abs() < 3.0 * sd,
                "{what}: {} vs {truth} (sd {sd})",
                e.value
            );
        };
        assert!(t.quality.acceptable, "{:?}", t.quality);
        check(t.kb, 2.4e-6, "kb");
        check(t.modes[0].kc, 0.785, "kc");
        check(t.modes[0].natural_frequency_rad_s, 850.0, "omega");
        check(t.modes[0].damping_ratio, 0.014, "zeta");
    }

    /// From Gr and λ* alone (the campaign), Kb and Kc are identified only together:
    /// both must be flagged, and the tuned model must still reproduce Gr and λ*.
    #[test]
    fn growth_rate_and_wavelength_alone_leave_a_ridge() {
        let d = dist();
        let range = WavelengthRange::default();
        let data = FieldData {
            growth_rate: 8.77e-6,
            growth_rate_sd: 0.1e-6,
            dominant_wavelength_m: 0.101,
            dominant_wavelength_sd_m: 0.0004,
            spectrum: vec![],
            damping_prior: vec![Some((0.014, 0.1))],
        };
        let t = tune(&table1(), &d, &data, range).unwrap();
        assert!(
            !t.kb.identified && !t.modes[0].kc.identified,
            "{:?} {:?}",
            t.kb,
            t.modes[0]
        );
        // Reproduced within the data's sd (the LM optimum of a consistent system).
        assert!(
            (t.growth_rate - 8.77e-6).abs() < 0.1e-6,
            "{}",
            t.growth_rate
        );
        assert!(
            (t.dominant_wavelength_m - 0.101).abs() < 0.0004,
            "{}",
            t.dominant_wavelength_m
        );
    }

    /// A field growth rate the model cannot produce (negative: corrugation that
    /// shrinks) is a failed fit: reported, not acceptable (before: "Converged" or an
    /// error with no result).
    #[test]
    fn unreachable_data_is_a_poor_fit() {
        let d = dist();
        let data = FieldData {
            growth_rate: -8.77e-6,
            growth_rate_sd: 0.05e-6,
            dominant_wavelength_m: 0.101,
            dominant_wavelength_sd_m: 0.0004,
            spectrum: vec![],
            damping_prior: vec![None],
        };
        let t = tune(&table1(), &d, &data, WavelengthRange::default()).unwrap();
        assert!(!t.quality.acceptable, "{:?}", t.quality);
        assert!(
            t.quality.max_abs_normalised_residual > 1.0,
            "{:?}",
            t.quality
        );
        assert!(!t.termination.contains('{'), "{}", t.termination);
    }
}
