//! Modal fit of a measured receptance (Section 4.2, Fig. 8, 9): N single-degree-of-
//! freedom terms R(ω) = Σ 1/(kᵢ − mᵢω² + jcᵢω) by Levenberg–Marquardt.
//!
//! **Parameters.** Each mode is fitted as (ln ωₙ, ln ζ, ln m), k = mωₙ², c = 2ζmωₙ:
//! every returned m, k, c is positive by construction, and the three coordinates
//! separate what the data show (peak position, width, height).
//!
//! **Weighting.** The residual of point i is (R_fit(ωᵢ) − Rᵢ)/|Rᵢ|, real and imaginary
//! parts as two residuals: a relative error, so that the decades of a receptance count
//! alike (an unweighted fit would see only the largest peak). This is the maximum-
//! likelihood weighting for a relative measurement error of constant variance (the
//! noise model of [`crate::dynamics::synthetic`]). |Rᵢ| is floored at 10⁻⁶·max|R| so
//! that a near-zero sample cannot take all the weight.
//!
//! **Starting values** are found automatically by a greedy matching pursuit: with
//! n − 1 modes fitted, the residual is correlated with SDOF shapes on a grid of
//! natural frequencies across the band and of damping ratios 0.005 … 50; each shape's
//! best positive amplitude (1/m) is a one-parameter linear least-squares problem, and
//! the few shapes that reduce the weighted residual most seed LM fits of all n modes;
//! the best is kept. One backfitting pass then re-places each mode against the
//! residual of the others. The greedy steps use at most [`SUBSAMPLE`] points; the final fit
//! uses all of them.
//!
//! **Uncertainties** are the linearised standard errors of the coordinates,
//! Cov = s²(JᵀJ)⁻¹ with s² = ‖r‖²/(2M − P), so sd(ln ωₙ) is the relative standard
//! error of ωₙ.

use crate::dynamics::{MeasuredReceptance, ModalReceptance, SdofTerm};
use crate::error::{Error, Result};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Points used by the greedy start-value search (the final fit uses all).
pub const SUBSAMPLE: usize = 400;
/// Natural-frequency candidates of the start-value search, log-spaced over the band.
const CANDIDATE_FREQUENCIES: usize = 160;
/// Damping-ratio candidates of the start-value search.
const CANDIDATE_DAMPING: [f64; 12] = [
    0.005, 0.01, 0.02, 0.04, 0.08, 0.15, 0.3, 0.6, 1.0, 3.0, 10.0, 50.0,
];
/// Candidates refined by LM at each greedy step.
const STARTS_PER_STEP: usize = 3;
/// LM patience (evaluations per parameter + 1). Superfluous modes (more modes than
/// the data hold) drift without bound in ln m and would otherwise use the whole
/// budget; 50 is ample for the converging fits (they take 10–40 evaluations).
const PATIENCE: usize = 50;
/// Largest number of modes accepted.
pub const MAX_MODES: usize = 20;
/// A mode is reported as identified when the relative standard errors of its natural
/// frequency and damping ratio are below these (5 % and 50 %: beyond them the data
/// do not pin the mode down, see the Jacobian covariance above).
const IDENTIFIED_SD_FREQUENCY: f64 = 0.05;
const IDENTIFIED_SD_DAMPING: f64 = 0.5;

/// One fitted mode with its linearised uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FittedMode {
    #[serde(flatten)]
    pub term: SdofTerm,
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
    /// Relative standard error of the natural frequency (sd of ln ωₙ).
    pub natural_frequency_rel_sd: f64,
    /// Relative standard error of the damping ratio (sd of ln ζ).
    pub damping_ratio_rel_sd: f64,
    /// Relative standard error of the modal mass (sd of ln m).
    pub mass_rel_sd: f64,
    /// Relative standard errors of the stiffness and of the damping coefficient.
    pub stiffness_rel_sd: f64,
    pub damping_rel_sd: f64,
    /// Both relative errors below the thresholds (5 %, 50 %).
    pub identified: bool,
}

/// Result of [`fit_receptance`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReceptanceFit {
    /// Modes sorted by natural frequency.
    pub modes: Vec<FittedMode>,
    /// √(mean over points of |R_fit − R|²/|R|²): the RMS relative residual.
    pub rms_relative_residual: f64,
    /// Number of frequency points fitted.
    pub points: usize,
    /// Why the optimiser stopped, in words (`stopped: residual change below tolerance`).
    pub termination: String,
    pub converged: bool,
    /// Residual evaluations of the final LM fit.
    pub evaluations: usize,
}

impl ReceptanceFit {
    /// The fitted receptance.
    pub fn receptance(&self) -> ModalReceptance {
        ModalReceptance::new(self.modes.iter().map(|m| m.term).collect())
    }
}

/// Fits `n_modes` SDOF terms to `data` (see the module documentation).
pub fn fit_receptance(data: &MeasuredReceptance, n_modes: usize) -> Result<ReceptanceFit> {
    if n_modes == 0 || n_modes > MAX_MODES {
        return Err(Error::param(
            "modes",
            format!("must be 1 … {MAX_MODES}, got {n_modes}"),
        ));
    }
    let params = 3 * n_modes;
    if data.len() < params {
        return Err(Error::param(
            "modes",
            format!(
                "{n_modes} modes have {params} parameters but the receptance has only {} points",
                data.len()
            ),
        ));
    }
    let full = Problem::new(data);
    let coarse = Problem::new(&subsample(data, SUBSAMPLE));
    let mut params_now: Vec<f64> = Vec::new();
    for _ in 0..n_modes {
        params_now = greedy_step(&coarse, &params_now)?;
    }
    params_now = backfit(&coarse, params_now)?;
    let (p, report) = full.minimize(params_now);
    let termination = super::describe_termination(&report.termination);
    let converged = report.termination.was_successful();
    let evaluations = report.number_of_evaluations;
    let problem = full.with_params(p);
    let cov = problem.covariance();
    let mut modes: Vec<FittedMode> = (0..n_modes)
        .map(|i| {
            let (w, z, m) = problem.mode(i);
            let term = SdofTerm::from_modal(w, z, m);
            let [sw, sz, sm, sk, sc] = problem.mode_standard_errors(cov.as_ref(), i);
            FittedMode {
                term,
                natural_frequency_hz: w / (2.0 * PI),
                damping_ratio: z,
                natural_frequency_rel_sd: sw,
                damping_ratio_rel_sd: sz,
                mass_rel_sd: sm,
                stiffness_rel_sd: sk,
                damping_rel_sd: sc,
                identified: sw < IDENTIFIED_SD_FREQUENCY && sz < IDENTIFIED_SD_DAMPING,
            }
        })
        .collect();
    for m in &modes {
        let t = m.term;
        if ![t.mass_kg, t.stiffness_n_per_m, t.damping_ns_per_m]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
        {
            return Err(Error::Numerical(format!(
                "receptance fit diverged (mode at {:.1} Hz has m, k, c = {:e}, {:e}, {:e})",
                m.natural_frequency_hz, t.mass_kg, t.stiffness_n_per_m, t.damping_ns_per_m
            )));
        }
    }
    modes.sort_by(|a, b| a.natural_frequency_hz.total_cmp(&b.natural_frequency_hz));
    Ok(ReceptanceFit {
        modes,
        rms_relative_residual: problem.rms_relative_residual(),
        points: data.len(),
        termination,
        converged,
        evaluations,
    })
}

/// Every k-th point so that at most `max` remain (keeps both ends of the band).
fn subsample(data: &MeasuredReceptance, max: usize) -> MeasuredReceptance {
    if data.len() <= max {
        return data.clone();
    }
    let n = data.len();
    let idx: Vec<usize> = (0..max).map(|i| i * (n - 1) / (max - 1)).collect();
    MeasuredReceptance {
        frequency_hz: idx.iter().map(|&i| data.frequency_hz[i]).collect(),
        receptance_m_per_n: idx.iter().map(|&i| data.receptance_m_per_n[i]).collect(),
    }
}

/// Adds one mode to `params` (3 per mode) by matching pursuit and refits all modes.
fn greedy_step(problem: &Problem, params: &[f64]) -> Result<Vec<f64>> {
    let current = problem.with_params(params.to_vec());
    let residual: Vec<Complex64> = (0..problem.omega.len())
        .map(|i| (problem.target[i] - current.model(i)) * problem.weight[i])
        .collect();
    let candidates = start_candidates(problem, &residual);
    if candidates.is_empty() {
        return Err(Error::Numerical(
            "no start value found for another mode (the residual is already zero)".into(),
        ));
    }
    let mut best: Option<(f64, Vec<f64>)> = None;
    for (w, z, m) in candidates.into_iter().take(STARTS_PER_STEP) {
        let mut start = params.to_vec();
        start.extend([w.ln(), z.ln(), m.ln()]);
        let (p, _) = problem.minimize(start);
        let cost = problem.with_params(p.clone()).cost();
        if cost.is_finite() && best.as_ref().is_none_or(|(c, _)| cost < *c) {
            best = Some((cost, p));
        }
    }
    best.map(|(_, p)| p)
        .ok_or_else(|| Error::Numerical("receptance fit failed at every start value".into()))
}

/// One pass of backfitting: each mode in turn is removed and searched for again
/// against the residual of the others ([`greedy_step`]); the result is kept when it
/// lowers the cost. This escapes the local minima of the greedy order (a mode placed
/// early that a later one would have explained better).
fn backfit(problem: &Problem, mut params: Vec<f64>) -> Result<Vec<f64>> {
    let n = params.len() / 3;
    let mut cost = problem.with_params(params.clone()).cost();
    for i in 0..n {
        let mut others = params.clone();
        others.drain(3 * i..3 * i + 3);
        let candidate = greedy_step(problem, &others)?;
        let c = problem.with_params(candidate.clone()).cost();
        if c < cost {
            cost = c;
            params = candidate;
        }
    }
    // An overdamped term (ζ > 1) has a mass the band barely sees: LM can stop with a
    // mass far too large. Try the same k and c with the mass 100× smaller
    // (ωₙ and ζ ×10) as another start, keep it when it fits better.
    for i in 0..n {
        if params[3 * i + 1].exp() > 1.0 {
            let mut start = params.clone();
            start[3 * i] += 10f64.ln();
            start[3 * i + 1] += 10f64.ln();
            start[3 * i + 2] -= 100f64.ln();
            let (p, _) = problem.minimize(start);
            let c = problem.with_params(p.clone()).cost();
            if c < cost {
                cost = c;
                params = p;
            }
        }
    }
    Ok(params)
}

/// (ωₙ, ζ, m) of SDOF shapes that best explain the weighted residual, best first,
/// with distinct natural frequencies (> 3 % apart).
fn start_candidates(problem: &Problem, residual: &[Complex64]) -> Vec<(f64, f64, f64)> {
    let (w_lo, w_hi) = (problem.omega[0], problem.omega[problem.omega.len() - 1]);
    let mut scored: Vec<(f64, f64, f64, f64)> = Vec::new();
    for k in 0..CANDIDATE_FREQUENCIES {
        let wn = w_lo * (w_hi / w_lo).powf(k as f64 / (CANDIDATE_FREQUENCIES - 1) as f64);
        for &z in &CANDIDATE_DAMPING {
            // Best a ≥ 0 in min ‖r − a g‖² with g the weighted unit-mass SDOF shape.
            let (mut gr, mut gg) = (0.0, 0.0);
            for (i, r) in residual.iter().enumerate() {
                let w = problem.omega[i];
                let g = Complex64::new(wn * wn - w * w, 2.0 * z * wn * w).inv() * problem.weight[i];
                gr += (g.conj() * r).re;
                gg += g.norm_sqr();
            }
            if gr > 0.0 && gg > 0.0 {
                scored.push((gr * gr / gg, wn, z, gg / gr));
            }
        }
    }
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    for (_, wn, z, m) in scored {
        if out.iter().all(|(w, _, _)| (wn / w - 1.0).abs() > 0.03) {
            out.push((wn, z, m));
        }
        if out.len() == STARTS_PER_STEP {
            break;
        }
    }
    out
}

/// The weighted least-squares problem in the coordinates (ln ωₙ, ln ζ, ln m) per mode.
#[derive(Clone)]
struct Problem {
    omega: Vec<f64>,
    target: Vec<Complex64>,
    weight: Vec<f64>,
    params: DVector<f64>,
    /// (ωₙ, ζ, m) of each mode, cached from `params`.
    modal: Vec<(f64, f64, f64)>,
}

impl Problem {
    fn new(data: &MeasuredReceptance) -> Self {
        let max = data
            .receptance_m_per_n
            .iter()
            .map(|r| r.norm())
            .fold(0.0, f64::max);
        let floor = 1e-6 * max;
        Problem {
            omega: data.frequency_hz.iter().map(|f| 2.0 * PI * f).collect(),
            target: data.receptance_m_per_n.clone(),
            weight: data
                .receptance_m_per_n
                .iter()
                .map(|r| 1.0 / r.norm().max(floor))
                .collect(),
            params: DVector::zeros(0),
            modal: Vec::new(),
        }
    }

    fn with_params(&self, p: Vec<f64>) -> Self {
        let mut q = self.clone();
        q.set_params(&DVector::from_vec(p));
        q
    }

    fn modes(&self) -> usize {
        self.params.len() / 3
    }

    /// (ωₙ, ζ, m) of mode i.
    fn mode(&self, i: usize) -> (f64, f64, f64) {
        self.modal[i]
    }

    /// D = m(ωₙ² − ω² + 2jζωₙω) of mode `i` at point `k`.
    fn denominator(&self, i: usize, k: usize) -> Complex64 {
        let (wn, z, m) = self.mode(i);
        let w = self.omega[k];
        m * Complex64::new(wn * wn - w * w, 2.0 * z * wn * w)
    }

    fn model(&self, k: usize) -> Complex64 {
        (0..self.modes())
            .map(|i| self.denominator(i, k).inv())
            .sum()
    }

    fn cost(&self) -> f64 {
        (0..self.omega.len())
            .map(|k| ((self.model(k) - self.target[k]) * self.weight[k]).norm_sqr())
            .sum()
    }

    fn rms_relative_residual(&self) -> f64 {
        (self.cost() / self.omega.len() as f64).sqrt()
    }

    fn minimize(
        &self,
        start: Vec<f64>,
    ) -> (Vec<f64>, levenberg_marquardt::MinimizationReport<f64>) {
        let (done, report) = LevenbergMarquardt::new()
            .with_patience(PATIENCE)
            .minimize(self.with_params(start));
        (done.params.as_slice().to_vec(), report)
    }

    /// Covariance of the coordinates, s²(JᵀJ)⁻¹ (None where JᵀJ is singular).
    fn covariance(&self) -> Option<DMatrix<f64>> {
        let n = self.params.len();
        let dof = (2 * self.omega.len()).saturating_sub(n).max(1) as f64;
        let s2 = self.cost() / dof;
        let j = self.jacobian()?;
        // Column scaling first, so the inverse is of a unit-diagonal matrix.
        let jtj = j.transpose() * &j;
        let d: Vec<f64> = (0..n).map(|i| jtj[(i, i)].sqrt()).collect();
        if !d.iter().all(|x| *x > 0.0) {
            return None;
        }
        let scaled = DMatrix::from_fn(n, n, |a, b| jtj[(a, b)] / (d[a] * d[b]));
        let inv = scaled.try_inverse()?;
        Some(DMatrix::from_fn(n, n, |a, b| {
            s2 * inv[(a, b)] / (d[a] * d[b])
        }))
    }

    /// Standard errors of (ln ωₙ, ln ζ, ln m, ln k, ln c) of mode i (∞ if singular);
    /// ln k = ln m + 2 ln ωₙ and ln c = ln 2 + ln ζ + ln m + ln ωₙ.
    fn mode_standard_errors(&self, cov: Option<&DMatrix<f64>>, i: usize) -> [f64; 5] {
        let Some(cov) = cov else {
            return [f64::INFINITY; 5];
        };
        let var = |a: [f64; 3]| {
            let mut v = 0.0;
            for (x, ax) in a.iter().enumerate() {
                for (y, ay) in a.iter().enumerate() {
                    v += ax * ay * cov[(3 * i + x, 3 * i + y)];
                }
            }
            if v >= 0.0 {
                v.sqrt()
            } else {
                f64::INFINITY
            }
        };
        [
            var([1.0, 0.0, 0.0]),
            var([0.0, 1.0, 0.0]),
            var([0.0, 0.0, 1.0]),
            var([2.0, 0.0, 1.0]),
            var([1.0, 1.0, 1.0]),
        ]
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.params = x.clone();
        self.modal = x
            .as_slice()
            .chunks_exact(3)
            .map(|p| (p[0].exp(), p[1].exp(), p[2].exp()))
            .collect();
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let m = self.omega.len();
        let mut r = DVector::zeros(2 * m);
        for k in 0..m {
            let e = (self.model(k) - self.target[k]) * self.weight[k];
            r[2 * k] = e.re;
            r[2 * k + 1] = e.im;
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    /// dT/dp = −T² dD/dp with T = 1/D: dD/d ln ωₙ = m(2ωₙ² + 2jζωₙω),
    /// dD/d ln ζ = 2jmζωₙω, dD/d ln m = D.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let m = self.omega.len();
        let n = self.modes();
        let mut j = DMatrix::zeros(2 * m, 3 * n);
        for i in 0..n {
            let (wn, z, mass) = self.mode(i);
            for k in 0..m {
                let w = self.omega[k];
                let d = self.denominator(i, k);
                let t = d.inv();
                let t2 = -t * t * self.weight[k];
                let dd = [
                    mass * Complex64::new(2.0 * wn * wn, 2.0 * z * wn * w),
                    mass * Complex64::new(0.0, 2.0 * z * wn * w),
                    d,
                ];
                for (c, ddc) in dd.iter().enumerate() {
                    let v = t2 * ddc;
                    j[(2 * k, 3 * i + c)] = v.re;
                    j[(2 * k + 1, 3 * i + c)] = v.im;
                }
            }
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::synthetic::{linear_grid, noisy_receptance, Noise};
    use crate::dynamics::{appendix_b, RailSet};

    #[test]
    fn jacobian_matches_finite_differences() {
        let data =
            appendix_b(RailSet::LateralMidspan).sample(&linear_grid(50.0, 900.0, 40).unwrap());
        let p = Problem::new(&data).with_params(vec![
            (2.0 * PI * 230.0f64).ln(),
            0.05f64.ln(),
            100.0f64.ln(),
            (2.0 * PI * 400.0f64).ln(),
            0.3f64.ln(),
            300.0f64.ln(),
        ]);
        let j = p.jacobian().unwrap();
        let r0 = p.residuals().unwrap();
        for c in 0..6 {
            let h = 1e-6;
            let mut x = p.params.clone();
            x[c] += h;
            let q = p.with_params(x.as_slice().to_vec());
            let dr = (q.residuals().unwrap() - &r0) / h;
            let scale = j.column(c).norm();
            // Forward difference error O(h·r'') ~ 1e-6 relative.
            assert!((dr - j.column(c)).norm() < 1e-4 * scale, "column {c}");
        }
    }

    #[test]
    fn noise_free_single_mode_is_exact() {
        let truth = ModalReceptance::new(vec![SdofTerm::new(100.0, 4e8, 3e4).unwrap()]);
        let data = truth.sample(&linear_grid(20.0, 800.0, 300).unwrap());
        let fit = fit_receptance(&data, 1).unwrap();
        let t = fit.modes[0].term;
        // Noise-free data: LM converges to the generating parameters to ~ftol.
        assert!((t.mass_kg / 100.0 - 1.0).abs() < 1e-6, "{t:?}");
        assert!((t.stiffness_n_per_m / 4e8 - 1.0).abs() < 1e-6);
        assert!((t.damping_ns_per_m / 3e4 - 1.0).abs() < 1e-6);
        assert!(fit.rms_relative_residual < 1e-8);
    }

    #[test]
    fn rejects_too_few_points_and_bad_mode_counts() {
        let data =
            appendix_b(RailSet::VerticalMidspan).sample(&linear_grid(20.0, 800.0, 14).unwrap());
        let e = fit_receptance(&data, 5).unwrap_err().to_string();
        assert!(
            e.contains("15 parameters") && e.contains("14 points"),
            "{e}"
        );
        assert!(fit_receptance(&data, 0).is_err());
        assert!(fit_receptance(&data, MAX_MODES + 1).is_err());
    }

    /// The acceptance check on the four Appendix B sets with 1 % noise.
    /// Underdamped modes (ζ < 1, a resonance in the band) must come back with ωₙ
    /// within 1 % and ζ within 10 %. An overdamped term (vertical on-sleeper mode 1,
    /// ζ = 55) has no resonance: its mass is invisible below ω ~ c/m ≈ 16 kHz, so
    /// only k and c are checked for it (within 3 reported standard errors).
    #[test]
    fn recovers_appendix_b_sets_with_one_percent_noise() {
        // The grid of the example files (examples/receptance/): 10–2000 Hz, 1991 points.
        // Seeds 100–103 and the committed example files (seeds 20110400–03).
        let f = linear_grid(10.0, 2000.0, 1991).unwrap();
        let cases = RailSet::ALL
            .into_iter()
            .enumerate()
            .flat_map(|(seed, set)| {
                let noise = Noise {
                    relative_sd: 0.01,
                    seed: 100 + seed as u64,
                };
                let example = crate::io::read_receptance_from(
                    crate::dynamics::examples::file(set).as_bytes(),
                    std::path::Path::new(set.name()),
                )
                .unwrap();
                [
                    (set, noisy_receptance(&appendix_b(set), &f, noise).unwrap()),
                    (set, example),
                ]
            });
        for (set, data) in cases {
            let truth = appendix_b(set);
            let fit = fit_receptance(&data, 5).unwrap();
            // 1 % complex noise → RMS relative residual √2 · 1 %; 20 % slack for the
            // finite sample and the fitted degrees of freedom.
            assert!(
                fit.rms_relative_residual < 0.0142 * 1.2,
                "{set:?}: {}",
                fit.rms_relative_residual
            );
            // The optimiser's check: the fit is at least as good as the generating
            // parameters on the same data (1e-6 relative slack for LM's tolerance).
            let truth_rms = Problem::new(&data)
                .with_params(
                    truth
                        .terms
                        .iter()
                        .flat_map(|t| {
                            [
                                t.natural_frequency_rad_s().ln(),
                                t.damping_ratio().ln(),
                                t.mass_kg.ln(),
                            ]
                        })
                        .collect(),
                )
                .rms_relative_residual();
            assert!(
                fit.rms_relative_residual <= truth_rms * (1.0 + 1e-6),
                "{set:?} {} > {truth_rms}: {:?}",
                fit.rms_relative_residual,
                fit.modes
            );
            for t in &truth.terms {
                let near = fit
                    .modes
                    .iter()
                    .min_by(|a, b| {
                        let d = |m: &FittedMode| {
                            (m.term.stiffness_n_per_m / t.stiffness_n_per_m).ln().abs()
                                + (m.natural_frequency_hz / t.natural_frequency_hz())
                                    .ln()
                                    .abs()
                        };
                        d(a).total_cmp(&d(b))
                    })
                    .unwrap();
                if t.damping_ratio() < 1.0 {
                    let df = near.natural_frequency_hz / t.natural_frequency_hz() - 1.0;
                    let dz = near.damping_ratio / t.damping_ratio() - 1.0;
                    assert!(
                        df.abs() < 0.01 && dz.abs() < 0.10,
                        "{set:?} {t:?}: df {df:.4} dz {dz:.4} {near:?}"
                    );
                } else {
                    // k and c within 3 reported standard errors (a 0.3 % chance of a
                    // false failure per quantity if the linearised errors are right),
                    // Its mass is not determined: the fit may trade it against the
                    // low-frequency shape (one seed gives 25 t instead of 300 kg with a
                    // small *linearised* error), so no claim is made about m or ωₙ.
                    let dk = (near.term.stiffness_n_per_m / t.stiffness_n_per_m).ln();
                    let dc = (near.term.damping_ns_per_m / t.damping_ns_per_m).ln();
                    assert!(
                        dk.abs() < 3.0 * near.stiffness_rel_sd
                            && dc.abs() < 3.0 * near.damping_rel_sd,
                        "{set:?} {t:?}: dk {dk:.3} dc {dc:.3} {near:?}"
                    );
                }
            }
            for m in &fit.modes {
                assert!(
                    m.term.mass_kg > 0.0
                        && m.term.stiffness_n_per_m > 0.0
                        && m.term.damping_ns_per_m > 0.0
                );
            }
        }
    }

    #[test]
    fn three_mode_frf_fitted_with_five_modes() {
        let truth = ModalReceptance::from_rows(&[
            [380.0, 195.7e6, 186_230.0],
            [100.0, 1682e6, 26_000.0],
            [40.0, 1021e6, 29_000.0],
        ])
        .unwrap();
        let f = linear_grid(10.0, 2000.0, 300).unwrap();
        let data = noisy_receptance(
            &truth,
            &f,
            Noise {
                relative_sd: 0.01,
                seed: 3,
            },
        )
        .unwrap();
        let three = fit_receptance(&data, 3).unwrap();
        let five = fit_receptance(&data, 5).unwrap();
        assert!(
            five.converged && three.converged,
            "{} / {}",
            three.termination,
            five.termination
        );
        // Sensible: finite positive parameters, a residual no worse than the 3-mode fit
        // (nested models; 1e-3 slack for LM's tolerance), every true mode recovered.
        assert!(five.rms_relative_residual <= three.rms_relative_residual * 1.001);
        for t in &truth.terms {
            let ok = five.modes.iter().any(|m| {
                (m.natural_frequency_hz / t.natural_frequency_hz() - 1.0).abs() < 0.01
                    && (m.damping_ratio / t.damping_ratio() - 1.0).abs() < 0.10
            });
            assert!(ok, "{t:?} not in {:?}", five.modes);
        }
        for m in &five.modes {
            let t = m.term;
            assert!([t.mass_kg, t.stiffness_n_per_m, t.damping_ns_per_m]
                .iter()
                .all(|v| v.is_finite() && *v > 0.0));
        }
    }
}
