//! Case-study rows and figures of the 2D time-domain model (Sections 4.1, 5, Fig. 7,
//! 13, 14): 9 months of traffic on the example site's 0-month profile at the
//! measured and at twice the measured speed spread.

use super::{CaseStudy, Context, Figure, Observer, Row, Section};
use crate::control::spread_scaled;
use crate::error::{Error, Result};
use crate::field::{examples, filter::detrend};
use crate::growth::{GrowthModel, WavelengthRange};
use crate::io::Profile;
use crate::plot::{truncate_above, Chart, Series};
use crate::reference::paper_value;
use crate::sim2d::accel::accel_error;
use crate::sim2d::peak::BandSpectrum;
use crate::sim2d::{Method, Outcome, RunConfig, Simulation, SpeedSource};
use crate::speed::SpeedDistribution;
use std::sync::atomic::{AtomicU64, Ordering};

/// Passes of the four runs together, shared by the runs for the progress report.
struct Progress<'a> {
    observer: &'a dyn Observer,
    done: AtomicU64,
    total: u64,
}

impl Progress<'_> {
    /// Counts one pass; reports every 1000th; true when the observer cancels.
    fn pass(&self) -> bool {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(1000) || n == self.total {
            self.observer.progress(n, self.total);
        }
        self.observer.cancelled()
    }
}

/// Accelerated-wear factor of the case-study runs: its bias at the dominant
/// wavelength is ~2e-5 relative (reported as a row), and it keeps the section at a
/// few seconds. The unaccelerated run is the `nine_months_time_domain` benchmark.
const ACCEL: f64 = 10.0;
/// Months of traffic (Section 5: "after 9 months").
const MONTHS: f64 = 9.0;
/// Seed of the pass speeds.
const SEED: u64 = 2024;

/// One simulated scenario.
struct Scenario {
    outcome: Outcome,
    analytic: f64,
    /// Analytic G at the simulated dominant wavelength (Eq. 23 at that λ).
    analytic_at_dominant: f64,
    /// (wheelset passes, profile) at 90,000-pass intervals and at the end (Fig. 7a).
    profiles: Vec<(f64, Profile)>,
    /// (wheelset passes, dominant amplitude µm).
    history: Vec<(f64, f64)>,
    accel_bias: f64,
    sampling_sd: f64,
}

/// The example site's 0-month profile, detrended: the trolley's offset and slope are
/// not rail geometry, and an offset would start every pass with a step transient.
fn initial_profile() -> Result<(Profile, String)> {
    let m = examples::measurements()?;
    let first = m
        .iter()
        .min_by_key(|m| m.wheelset_passes)
        .ok_or_else(|| Error::Numerical("the example campaign has no measurement".into()))?;
    let p = &first.profile;
    Ok((
        Profile::new(p.start_m, p.spacing_m, detrend(&p.heights_m))?,
        first.name.clone(),
    ))
}

fn simulate(
    model: &GrowthModel,
    profile: &Profile,
    dist: &SpeedDistribution,
    passes: f64,
    progress: &Progress,
) -> Result<Scenario> {
    let simulated = (passes / ACCEL).ceil() as u64;
    let speeds = SpeedSource::Random {
        distribution: dist.clone(),
        seed: SEED,
    };
    let config = RunConfig {
        passes: simulated,
        accel: ACCEL,
        snapshot_every: 500,
        method: Method::TimeDomain,
        band_m: (0.03, 0.3),
    };
    let interval = (90_000.0 / ACCEL) as u64;
    let mut sim = Simulation::new(model, profile, speeds.clone(), config)?;
    let mut profiles = vec![(0.0, profile.clone())];
    let finished = sim.run(&|| progress.pass(), &mut |s, _| {
        if s.done() % interval == 0 || s.finished() {
            profiles.push((s.done() as f64 * ACCEL, s.profile()));
        }
    });
    if !finished {
        return Err(Error::Cancelled);
    }
    let outcome = sim.outcome()?;
    let j = sim
        .history()
        .last()
        .and_then(|s| {
            s.spectrum
                .wavelengths_m
                .iter()
                .position(|&l| l == outcome.dominant_wavelength_m)
        })
        .ok_or_else(|| Error::Numerical("2D run: no dominant component".into()))?;
    let history = sim
        .history()
        .iter()
        .map(|s| (s.wheelset_passes, s.spectrum.amplitudes_m[j] * 1e6))
        .collect();
    let err = accel_error(
        model,
        &speeds,
        outcome.dominant_wavelength_m,
        ACCEL,
        outcome.wheelset_passes,
    );
    Ok(Scenario {
        analytic: model
            .growth_rate(dist, WavelengthRange::default())?
            .growth_rate,
        analytic_at_dominant: model.growth_at(dist, outcome.dominant_wavelength_m),
        outcome,
        profiles,
        history,
        accel_bias: err.relative_bias,
        sampling_sd: err.relative_sampling_sd,
    })
}

/// Long-term growth (Fig. 14 bottom) with the periodic fast path: 3 years at A = 100.
fn long_term(
    model: &GrowthModel,
    profile: &Profile,
    dist: &SpeedDistribution,
    passes_per_year: f64,
    progress: &Progress,
) -> Result<Vec<(f64, f64)>> {
    let accel = 100.0;
    let speeds = SpeedSource::Random {
        distribution: dist.clone(),
        seed: SEED,
    };
    let config = RunConfig {
        passes: long_term_passes(passes_per_year),
        accel,
        snapshot_every: 200,
        method: Method::Periodic,
        band_m: (0.03, 0.3),
    };
    let mut sim = Simulation::new(model, profile, speeds, config)?;
    if !sim.run(&|| progress.pass(), &mut |_, _| {}) {
        return Err(Error::Cancelled);
    }
    Ok(sim
        .history()
        .iter()
        .map(|s| (s.wheelset_passes / passes_per_year, s.peak().1 * 1e6))
        .collect())
}

/// Simulated passes of the long-term run (3 years at A = 100).
fn long_term_passes(passes_per_year: f64) -> u64 {
    (3.0 * passes_per_year / 100.0).ceil() as u64
}

pub fn run(ctx: &Context, out: &mut CaseStudy) -> Result<()> {
    let model = ctx.site.model()?;
    let existing = ctx.site.speed()?;
    let doubled = spread_scaled(existing, 2.0)?;
    let per_year = ctx.site.passes_per_year()?;
    let passes = (per_year * MONTHS / 12.0).round();
    let (profile, source) = initial_profile()?;
    let progress = Progress {
        observer: ctx.observer,
        done: AtomicU64::new(0),
        total: 2 * ((passes / ACCEL).ceil() as u64 + long_term_passes(per_year)),
    };
    let p = &progress;
    let ((a, b), (la, lb)) = rayon::join(
        || {
            rayon::join(
                || simulate(model, &profile, existing, passes, p),
                || simulate(model, &profile, &doubled, passes, p),
            )
        },
        || {
            rayon::join(
                || long_term(model, &profile, existing, per_year, p),
                || long_term(model, &profile, &doubled, per_year, p),
            )
        },
    );
    let (a, b, la, lb) = (a?, b?, la?, lb?);
    let reduction = 1.0 - b.outcome.final_peak_m / a.outcome.final_peak_m;
    let note_run = format!(
        "time domain, {source} detrended, {passes} wheelset passes (9 months) at A = {ACCEL}, seed {SEED}; exponential fit of the dominant ({:.1} mm) FFT component",
        a.outcome.dominant_wavelength_m * 1e3
    );
    let last = |v: &[(f64, f64)]| v.last().map_or(f64::NAN, |p| p.1);
    out.figures.extend([
        Figure::new(
            "fig7a_2d_profiles",
            Section::TwoD,
            format!("2D model: a 0.5 m excerpt of the profile every 90,000 wheelset passes at the measured sd (Fig. 7a); initial FFT peak {:.2} um, final {:.2} um after {passes} passes.", a.outcome.initial_peak_m * 1e6, a.outcome.final_peak_m * 1e6),
            fig7a(&a),
        ),
        Figure::new(
            "fig7b_2d_peak_growth",
            Section::TwoD,
            format!("2D model: growth of the dominant ({:.1} mm) FFT component (Fig. 7b), fitted Gr = {:.4e} per wheelset pass, beside the example field measurements.", a.outcome.dominant_wavelength_m * 1e3, a.outcome.peak_growth_rate),
            fig7b(&a)?,
        ),
        Figure::new(
            "fig13_2d_existing_vs_controlled",
            Section::TwoD,
            format!("2D model after 9 months (Fig. 13): final FFT peak {:.2} um at the measured sd against {:.2} um at 2 x sd ({:.0} % lower).", a.outcome.final_peak_m * 1e6, b.outcome.final_peak_m * 1e6, 100.0 * reduction),
            fig13(&a, &b),
        ),
        Figure::new(
            "fig14_2d_long_term",
            Section::TwoD,
            format!("2D model, 3 years after grinding (Fig. 14 bottom, periodic fast path at A = 100): FFT peak {:.0} um at the measured sd, {:.0} um at 2 x sd.", last(&la), last(&lb)),
            fig14(&la, &lb),
        ),
    ]);
    let rows = vec![
        Row::new(
            "2D simulated Gr at measured sd",
            a.outcome.peak_growth_rate,
            paper_value("field.growth_rate_fft"),
            "per wheelset pass",
            &format!("{note_run}; paper: the 2D model reproduces the field growth (Fig. 7b)"),
        ),
        Row::new(
            "2D simulated / analytic Gr at measured sd",
            a.outcome.peak_growth_rate / a.analytic,
            Some(1.0),
            "-",
            &format!(
                "analytic Gr = {:.4e} (Eq. 23); expected spread: speed sampling sd {:.2} %, accelerated-wear bias {:+.4} %; target within 2 %",
                a.analytic,
                100.0 * a.sampling_sd,
                100.0 * a.accel_bias
            ),
        ),
        Row::new(
            "2D simulated Gr at 2 x sd",
            b.outcome.peak_growth_rate,
            paper_value("results.growth_rate_2x_sd_analytic"),
            "per wheelset pass",
            "as above with sd 9.2 km/h; paper column: the paper's analytic 2 x sd value (Section 5)",
        ),
        Row::new(
            "2D simulated / analytic Gr at 2 x sd",
            b.outcome.peak_growth_rate / b.analytic,
            Some(1.0),
            "-",
            &format!(
                "analytic Gr = {:.4e}; speed sampling sd {:.2} %, accelerated-wear bias {:+.4} %",
                b.analytic,
                100.0 * b.sampling_sd,
                100.0 * b.accel_bias
            ),
        ),
        Row::new(
            "2D simulated / analytic G at the simulated dominant wavelength, 2 x sd",
            b.outcome.peak_growth_rate / b.analytic_at_dominant,
            Some(1.0),
            "-",
            &format!(
                "at 2 x sd the analytic maximum moves to shorter wavelengths (Gr above), but the profile's {:.1} mm component, 6 um at grinding, stays dominant and grows at G({:.1} mm) = {:.4e}; this is the like-for-like comparison",
                b.outcome.dominant_wavelength_m * 1e3,
                b.outcome.dominant_wavelength_m * 1e3,
                b.analytic_at_dominant
            ),
        ),
        Row::new(
            "final corrugation height after 9 months, measured sd (2D)",
            a.outcome.final_peak_m * 1e6,
            None,
            "um",
            &format!("largest FFT peak 30-300 mm; initial {:.2} um", a.outcome.initial_peak_m * 1e6),
        ),
        Row::new(
            "reduction of final corrugation height after 9 months, 2 x sd (2D)",
            reduction,
            paper_value("results.final_height_reduction_9_months"),
            "fraction",
            &format!(
                "1 - peak(2 sd)/peak(sd) after 9 months, same initial profile and seed; expected 1 - exp(-n dG) = {:.3} from the analytic G at the dominant wavelength ({:.3} from the two Gr maxima); the paper's 54 % implies a smaller dG over 9 months",
                1.0 - (-(passes) * (a.analytic_at_dominant.ln_1p() - b.analytic_at_dominant.ln_1p())).exp(),
                1.0 - (-(passes) * (a.analytic.ln_1p() - b.analytic.ln_1p())).exp()
            ),
        ),
    ];
    out.rows
        .extend(rows.into_iter().map(|r| r.in_section(Section::TwoD)));
    Ok(())
}

fn excerpt(p: &Profile, from: f64, length: f64) -> Vec<(f64, f64)> {
    p.heights_m
        .iter()
        .enumerate()
        .map(|(i, h)| (p.distance_m(i), h * 1e6))
        .filter(|(x, _)| *x >= from && *x <= from + length)
        .collect()
}

fn fig7a(a: &Scenario) -> Chart {
    let from = a.profiles[0].1.start_m + 12.0;
    Chart {
        title: "2D model: profile at 90,000-pass intervals, measured sd (Fig. 7a)".into(),
        x_label: "distance (m)".into(),
        y_label: "height (µm)".into(),
        series: a
            .profiles
            .iter()
            .map(|(n, p)| Series::line(format!("{n:.0} passes"), excerpt(p, from, 0.5)))
            .collect(),
        x_log: false,
        y_log: false,
    }
}

fn fig7b(a: &Scenario) -> Result<Chart> {
    // The example campaign's measured (synthetic) FFT peaks for comparison, with the
    // same analysis (detrended, Hann, 30-300 mm).
    let field: Vec<(f64, f64)> = examples::measurements()?
        .iter()
        .map(|m| {
            let s = BandSpectrum::of(
                &detrend(&m.profile.heights_m),
                m.profile.spacing_m,
                0.03,
                0.3,
            );
            let peak = s.peak_index().map(|i| s.amplitudes_m[i]).unwrap_or(0.0);
            (m.wheelset_passes as f64, peak * 1e6)
        })
        .collect();
    let g = a.outcome.peak_growth_rate;
    let first = a.history[0];
    Ok(Chart {
        title: "2D model: growth of the FFT corrugation peak (Fig. 7b)".into(),
        x_label: "wheelset passes".into(),
        y_label: "FFT peak amplitude (µm)".into(),
        series: vec![
            Series::line("2D simulation, measured sd", a.history.clone()),
            Series::dashed(
                format!("exponential fit, Gr = {g:.3e}"),
                a.history
                    .iter()
                    .map(|(n, _)| (*n, first.1 * (n * g.ln_1p()).exp()))
                    .collect(),
            ),
            Series::points("example field measurements", field),
        ],
        x_log: false,
        y_log: true,
    })
}

fn fig13(a: &Scenario, b: &Scenario) -> Chart {
    let pa = &a.profiles.last().expect("final profile").1;
    let pb = &b.profiles.last().expect("final profile").1;
    let from = pa.start_m + 12.0;
    Chart {
        title: "2D model after 9 months: existing vs controlled speeds (Fig. 13)".into(),
        x_label: "distance (m)".into(),
        y_label: "height (µm)".into(),
        series: vec![
            Series::line("existing, sd 4.6 km/h", excerpt(pa, from, 0.5)),
            Series::dashed("controlled, sd 9.2 km/h", excerpt(pb, from, 0.5)),
        ],
        x_log: false,
        y_log: false,
    }
}

/// The limiting amplitude of Fig. 14 (bottom): `control`'s default, µm.
const FIG14_LIMIT_UM: f64 = 100.0;

/// Fig. 14 (bottom): growth up to a little beyond the limit (the curves stop at
/// twice it, not at 40,000 µm), with the limit drawn.
fn fig14(la: &[(f64, f64)], lb: &[(f64, f64)]) -> Chart {
    let cap = 2.0 * FIG14_LIMIT_UM;
    let years = la.iter().chain(lb).map(|p| p.0).fold(0.0, f64::max);
    Chart {
        title: "2D model: long-term corrugation growth (Fig. 14, bottom)".into(),
        x_label: "time after grinding (years)".into(),
        y_label: "FFT peak amplitude (µm)".into(),
        series: vec![
            Series::line("measured sd 4.6 km/h", truncate_above(la, cap, true)),
            Series::dashed("2 x sd 9.2 km/h", truncate_above(lb, cap, true)),
            Series::dashed(
                format!("limit {FIG14_LIMIT_UM} µm"),
                vec![(0.0, FIG14_LIMIT_UM), (years, FIG14_LIMIT_UM)],
            )
            .with_color(7),
        ],
        x_log: false,
        y_log: true,
    }
}

#[cfg(test)]
mod tests {
    /// Fig. 14 (bottom) stops at twice the limit and draws the limit (before: the
    /// curve ran to 40,000 µm with no line at the limit).
    #[test]
    fn fig14_stops_near_the_limit_and_draws_it() {
        let grow = |rate: f64| -> Vec<(f64, f64)> {
            (0..=30)
                .map(|i| (i as f64 * 0.1, 5.0 * (rate * i as f64).exp()))
                .collect()
        };
        let chart = super::fig14(&grow(0.3), &grow(0.1));
        let y_max = chart
            .series
            .iter()
            .flat_map(|s| &s.points)
            .map(|p| p.1)
            .fold(0.0, f64::max);
        assert!(y_max <= 2.0 * super::FIG14_LIMIT_UM, "{y_max}");
        assert!(chart.legend_entries().contains(&"limit 100 µm"));
    }
}
