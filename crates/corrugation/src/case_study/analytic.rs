//! Case-study rows of the analytic model and the control study (Sections 5, 6).

use super::{CaseStudy, Context, Figure, Row, Section};
use crate::control::{
    compliance_curve, compliance_mixture, control_study, mean_abs_acceleration, spread_scaled,
    GrindAmplitudes, StationSpeeds,
};
use crate::error::Result;
use crate::growth::WavelengthRange;
use crate::reference::paper_value;
use crate::report::{compliance_chart, growth_spectrum_chart};
use crate::units::{kmh_to_ms, ms_to_kmh};

/// Approach distance of Section 6.1 (the paper's extreme value).
const APPROACH_DISTANCE_M: f64 = 70.0;

pub fn run(ctx: &Context, out: &mut CaseStudy) -> Result<()> {
    let model = ctx.site.model()?;
    let existing = ctx.site.speed()?;
    let range = WavelengthRange::default();
    let doubled = spread_scaled(existing, 2.0)?;
    let half = compliance_mixture(existing, &doubled, 0.5)?;
    let amplitudes = GrindAmplitudes {
        initial: 5e-6,
        limit: 100e-6,
    };
    let passes = ctx.site.wheelset_passes_per_year;
    let full = control_study(model, existing, &doubled, range, amplitudes, passes)?;
    let partial = control_study(model, existing, &half, range, amplitudes, passes)?;
    let station = StationSpeeds {
        stopping_fraction: 0.5,
        stopping_speed: 0.0,
        express_speed: kmh_to_ms(60.0),
        sd: existing.sd(),
    }
    .distribution()?;
    let a0 = mean_abs_acceleration(&station, existing, APPROACH_DISTANCE_M)?;
    let a1 = mean_abs_acceleration(&station, &doubled, APPROACH_DISTANCE_M)?;
    let b = &full.baseline;
    out.figures.push(Figure::new(
        "growth_spectrum",
        Section::Analytic,
        format!(
            "Expected growth per wheelset pass G(λ) (Eq. 23) at the measured sd {:.1} km/h (Gr = {:.4e} at {:.1} mm) and at 2 x sd (Gr = {:.4e} at {:.1} mm).",
            ms_to_kmh(existing.sd()),
            b.rate.growth_rate,
            b.rate.dominant_wavelength_m * 1e3,
            full.controlled.rate.growth_rate,
            full.controlled.rate.dominant_wavelength_m * 1e3
        ),
        growth_spectrum_chart(model, existing, &doubled, 2.0, range),
    ));
    let curve = compliance_curve(model, existing, &doubled, 101, range)?;
    out.figures.push(Figure::new(
        "fig15_compliance",
        Section::Control,
        format!(
            "Growth rate against driver compliance (Fig. 15): {:.4e} at 0 %, {:.4e} at 50 %, {:.4e} at 100 % (the 2 x sd distribution).",
            b.rate.growth_rate,
            partial.controlled.rate.growth_rate,
            full.controlled.rate.growth_rate
        ),
        compliance_chart(&curve),
    ));
    let control_from = 5;
    let rows = vec![
        Row::new(
            "Gr at measured sd (analytic, Eq. 23)",
            b.rate.growth_rate,
            paper_value("field.growth_rate_fft"),
            "per wheelset pass",
            "paper column: the field FFT rate to which Table 1 was tuned; Table 1's rounded values need not reproduce it (ERRATA.md)",
        ),
        Row::new(
            "Gr at 2 x sd (analytic)",
            full.controlled.rate.growth_rate,
            paper_value("results.growth_rate_2x_sd_analytic"),
            "per wheelset pass",
            "Section 5, normal 54.7 km/h, sd 9.2 km/h",
        ),
        Row::new(
            "Gr at 50 % compliance (analytic)",
            partial.controlled.rate.growth_rate,
            paper_value("results.growth_rate_50pct_compliance"),
            "per wheelset pass",
            "Section 6.2: 50/50 mixture of the measured and the 2 x sd distribution",
        ),
        Row::new(
            "dominant wavelength at measured sd (analytic)",
            b.rate.dominant_wavelength_m,
            Some(0.100),
            "m",
            "paper: field dominant wavelength about 100 mm (90-110 mm)",
        ),
        Row::new(
            "dominant frequency at mean speed (analytic)",
            b.rate.dominant_frequency_hz,
            None,
            "Hz",
            "mean speed / dominant wavelength",
        ),
        Row::new(
            "grind-interval factor, 2 x sd",
            full.grind_interval_factor,
            paper_value("results.grind_interval_factor_2x_sd"),
            "-",
            "ln(1+Gr_base)/ln(1+Gr_ctrl), the ratio of passes to the same limit",
        ),
        Row::new(
            "grind-interval factor, 50 % compliance",
            partial.grind_interval_factor,
            paper_value("results.grind_interval_factor_50pct_compliance"),
            "-",
            "as above with the 50 % compliance mixture",
        ),
        Row::new(
            "grinding cost saving, 2 x sd",
            full.grinding_cost_saving_fraction,
            Some(0.40),
            "fraction",
            "1 - 1/factor; paper quotes 35-45 % (centre 40 %)",
        ),
        Row::new(
            "grinding cost saving, 50 % compliance",
            partial.grinding_cost_saving_fraction,
            Some(0.225),
            "fraction",
            "1 - 1/factor; paper quotes 20-25 % (centre 22.5 %)",
        ),
        Row::new(
            "growth-rate reduction, 2 x sd",
            full.growth_rate_reduction_fraction,
            paper_value("results.growth_rate_reduction_2x_sd"),
            "fraction",
            "1 - Gr(2 sd)/Gr(sd)",
        ),
        Row::new(
            "annual rate Gr n_year at measured sd",
            b.annual_rate.unwrap_or(f64::NAN),
            paper_value("field.annual_compounding_rate"),
            "per year",
            "353,000 wheelset passes a year (ERRATA.md)",
        ),
        Row::new(
            "years from 5 to 100 um at measured sd",
            b.years_to_limit.unwrap_or(f64::NAN),
            None,
            "years",
            "ln(20)/ln(1+Gr) passes at the site's traffic",
        ),
        Row::new(
            "traction: increase of mean |a| at d = 70 m",
            a1 / a0 - 1.0,
            paper_value("results.traction_mean_abs_accel_increase_below"),
            "fraction",
            "Eq. (5); P1(u): half stopping (half-normal from 0 km/h), half express N(60, sd) km/h; paper: < 1 %",
        ),
    ];
    // Gr and the dominant wavelength and frequency belong to the analytic model;
    // grind interval, cost, compliance, years and traction to the control study.
    out.rows.extend(rows.into_iter().enumerate().map(|(i, r)| {
        r.in_section(if i < control_from && i != 2 {
            Section::Analytic
        } else {
            Section::Control
        })
    }));
    Ok(())
}
