//! Case-study rows of the field step (Section 3): the field growth rate by FFT peak
//! and by third octave, the dominant wavelength and the speed statistics, computed
//! from the embedded **synthetic** example data (examples/, see its README), with
//! Figs. 2–6 when an output directory is given.

use super::{Context, Row};
use crate::cmd::{field, speeds};
use anyhow::{Context as _, Result};
use corrugation::field::examples;
use corrugation::field::speed_stats::SpeedLogStats;
use corrugation::field::synthetic::SyntheticCampaign;
use corrugation::field::{analyse_campaign, FieldOptions};
use corrugation::reference::paper_value;

pub fn rows(ctx: &Context) -> Result<Vec<Row>> {
    let measurements = examples::measurements().context("embedded example campaign")?;
    let analysis = analyse_campaign(
        &measurements,
        FieldOptions {
            passes_per_year: ctx.site.wheelset_passes_per_year,
            ..FieldOptions::default()
        },
    )?;
    let speeds_kmh = examples::speeds_kmh().context("embedded example speed log")?;
    let stats = SpeedLogStats::of(&speeds_kmh)?;
    if let Some(dir) = &ctx.figures {
        field::write_figures(&analysis, dir)?;
        speeds::chart(&stats, &speeds_kmh, 1.0).write(&dir.join("fig6_speeds"))?;
    }
    let generator = SyntheticCampaign::default();
    let ci = |c: Option<(f64, f64)>| {
        c.map(|(l, h)| format!("95 % CI [{l:.3e}, {h:.3e}]"))
            .unwrap_or_default()
    };
    let fft = &analysis.fft;
    let oct = &analysis.third_octave;
    Ok(vec![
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
    ])
}
