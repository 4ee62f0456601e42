//! Case-study rows of the field step (Section 3): the field growth rate by FFT peak
//! and by third octave, the dominant wavelength and the speed statistics, computed
//! from the embedded **synthetic** example data (examples/, see its README), with
//! Figs. 2–6 when an output directory is given.

use super::{CaseStudy, Context, Figure, Row, Section};
use crate::error::Result;
use crate::field::examples;
use crate::field::speed_stats::SpeedLogStats;
use crate::field::synthetic::SyntheticCampaign;
use crate::field::{analyse_campaign, FieldOptions};
use crate::reference::paper_value;
use crate::report::{field_charts, speeds_chart};

pub fn run(ctx: &Context, out: &mut CaseStudy) -> Result<()> {
    let measurements = examples::measurements()?;
    let analysis = analyse_campaign(
        &measurements,
        FieldOptions {
            passes_per_year: ctx.site.wheelset_passes_per_year,
            ..FieldOptions::default()
        },
    )?;
    let speeds_kmh = examples::speeds_kmh()?;
    let stats = SpeedLogStats::of(&speeds_kmh)?;
    let generator = SyntheticCampaign::default();
    let ci = |c: Option<(f64, f64)>| {
        c.map(|(l, h)| format!("95 % CI [{l:.3e}, {h:.3e}]"))
            .unwrap_or_default()
    };
    let fft = &analysis.fft;
    let oct = &analysis.third_octave;
    let fft_ci = ci(fft.fit.ci95);
    for (name, chart) in field_charts(&analysis) {
        let caption = match name {
            "fig2_profile" => format!("Synthetic example profile before regrinding, band-passed (Fig. 2); dominant wavelength {:.1} mm.", analysis.dominant_wavelength_m * 1e3),
            "fig3_profiles" => "Profiles shortly after grinding and before regrinding (Fig. 3).".to_string(),
            "fig4a_fft_spectra" => format!("Hann-windowed FFT amplitude spectra of every measurement (Fig. 4a); the peak at {:.1} mm grows.", analysis.dominant_wavelength_m * 1e3),
            "fig4b_third_octave" => format!("Third-octave roughness levels against the ISO 3095 limit (Fig. 4b); dominant band {:.0} mm.", analysis.dominant_band.nominal_wavelength_m * 1e3),
            _ => format!("Growth of the corrugation amplitude (Fig. 5): FFT peak Gr = {:.3e} per wheelset pass ({fft_ci}), third-octave band Gr = {:.3e}.", fft.fit.growth_rate, oct.fit.growth_rate),
        };
        out.figures
            .push(Figure::new(name, Section::Field, caption, chart));
    }
    out.figures.push(Figure::new(
        "fig6_speeds",
        Section::Field,
        format!(
            "Pass-speed distribution of the synthetic log (Fig. 6): {} bogie passes, mean {:.1} km/h, sd {:.2} km/h, KDE bandwidth {:.2} km/h.",
            stats.n, stats.mean_kmh, stats.sd_kmh, stats.kde_bandwidth_kmh
        ),
        speeds_chart(&stats, &speeds_kmh, 1.0),
    ));
    let rows = vec![
        Row::new(
            "field Gr, FFT peak (Eq. 1, Fig. 5)",
            fft.fit.growth_rate,
            paper_value("field.growth_rate_fft"),
            "per wheelset pass",
            &format!(
                "synthetic example data, generator Gr = {:.3e}; {}; log-linear fit of the Hann FFT peak at the dominant wavelength vs passes",
                generator.growth_rate,
                ci(fft.fit.ci95)
            ),
        ),
        Row::new(
            "field Gr, third octave",
            oct.fit.growth_rate,
            paper_value("field.growth_rate_third_octave"),
            "per wheelset pass",
            &format!(
                "level of the {} mm band vs passes; {}; below the FFT rate because the band's roughness does not grow (generator {:.3e})",
                analysis.dominant_band.nominal_wavelength_m * 1e3,
                ci(oct.fit.ci95),
                generator.growth_rate
            ),
        ),
        Row::new(
            "field dominant wavelength",
            analysis.dominant_wavelength_m,
            Some(0.100),
            "m",
            &format!(
                "refined FFT peak of the last measurement; generator {} mm; paper: about 100 mm (90-110 mm)",
                generator.corrugation_wavelength_m * 1e3
            ),
        ),
        Row::new(
            "field annual rate Gr n_year (FFT)",
            fft.annual_rate.unwrap_or(f64::NAN),
            paper_value("field.annual_compounding_rate"),
            "per year",
            "Gr x 353,000 wheelset passes a year (ERRATA.md)",
        ),
        Row::new(
            "passes from grinding to 100 um (FFT fit)",
            fft.passes_to_limit.unwrap_or(f64::NAN),
            paper_value("field.regrind_after_wheelset_passes"),
            "wheelset passes",
            "fitted curve reaches 100 um; paper regrinds after about 300,000 passes",
        ),
        Row::new(
            "speed log: bogie passes",
            stats.n as f64,
            paper_value("field.bogie_passes_logged"),
            "passes",
            "synthetic log (examples/speeds.csv)",
        ),
        Row::new(
            "speed log: mean",
            stats.mean_kmh,
            paper_value("field.speed_mean_kmh"),
            "km/h",
            "synthetic stopping/express mixture calibrated to the paper's mean and sd, rounded to 0.1 km/h",
        ),
        Row::new(
            "speed log: sd (n-1)",
            stats.sd_kmh,
            paper_value("field.speed_sd_kmh"),
            "km/h",
            "as above",
        ),
        Row::new(
            "speed log: KDE bandwidth",
            stats.kde_bandwidth_kmh,
            None,
            "km/h",
            "Silverman's rule 0.9 min(sd, IQR/1.34) n^-1/5 (Fig. 6)",
        ),
    ];
    out.rows
        .extend(rows.into_iter().map(|r| r.in_section(Section::Field)));
    Ok(())
}
