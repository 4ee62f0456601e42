//! `growth`: expected growth spectrum G(λ) and growth rate Gr (Eq. 2, 3, 23).

use crate::common::{print_json, print_table, sci, write_text, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::control::spread_scaled;
use corrugation::growth::{GrowthModel, GrowthRate, WavelengthRange};
use corrugation::plot::Chart;
use corrugation::speed::SpeedDistribution;
use corrugation::units::ms_to_kmh;
use serde_json::json;
use std::path::PathBuf;

/// Wavelength range options shared by the growth commands.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct RangeArg {
    /// Shortest wavelength searched (mm).
    #[arg(long, default_value_t = 10.0)]
    pub min_wavelength_mm: f64,
    /// Longest wavelength searched (mm).
    #[arg(long, default_value_t = 1000.0)]
    pub max_wavelength_mm: f64,
}

impl RangeArg {
    pub fn range(&self) -> Result<WavelengthRange> {
        Ok(WavelengthRange::new(
            self.min_wavelength_mm * 1e-3,
            self.max_wavelength_mm * 1e-3,
        )?)
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub range: RangeArg,
    #[command(flatten)]
    pub output: OutputArg,
    /// Write G(λ) as CSV (`wavelength_m,growth_per_pass`).
    #[arg(long, value_name = "FILE")]
    pub spectrum_csv: Option<PathBuf>,
    /// Points of the written spectrum (log-spaced).
    #[arg(long, default_value_t = 400, value_parser = crate::common::count_usize::<2, 100_000>)]
    pub points: usize,
    /// Write the figure of G(λ) for the existing and the controlled distribution
    /// (FILE.svg and FILE.png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Spread scale of the controlled distribution in the figure.
    #[arg(long, default_value_t = 2.0)]
    pub sd_scale: f64,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let model = site.model()?;
    let dist = site.speed()?;
    let range = args.range.range()?;
    let gr = model.growth_rate(dist, range)?;
    warn_if_on_range_edge("", &gr, range);
    if let Some(path) = &args.spectrum_csv {
        let mut text = String::from("wavelength_m,growth_per_pass\n");
        for (l, g) in spectrum(model, dist, range, args.points) {
            text.push_str(&format!("{l:.9e},{g:.9e}\n"));
        }
        write_text(path, &text)?;
    }
    if let Some(stem) = &args.plot {
        let controlled = spread_scaled(dist, args.sd_scale)?;
        spectrum_chart(model, dist, &controlled, args.sd_scale, range)?
            .write(stem)
            .with_context(|| format!("cannot write figure {}", stem.display()))?;
    }
    if args.output.json {
        return print_json(&json!({
            "site": site.name,
            "growth_rate": gr.growth_rate,
            "dominant_wavelength_m": gr.dominant_wavelength_m,
            "dominant_frequency_hz": gr.dominant_frequency_hz,
            "peak_at_range_edge": gr.peak_at_range_edge,
            "mean_speed_kmh": ms_to_kmh(dist.mean()),
            "sd_speed_kmh": ms_to_kmh(dist.sd()),
            "annual_rate": site.wheelset_passes_per_year.map(|n| gr.growth_rate * n),
        }));
    }
    println!("{} ({})", site.name, site.source);
    print_table(
        &["quantity", "value"],
        &[
            vec!["mean speed (km/h)".into(), sci(ms_to_kmh(dist.mean()))],
            vec!["speed sd (km/h)".into(), sci(ms_to_kmh(dist.sd()))],
            vec!["growth rate Gr (per pass)".into(), sci(gr.growth_rate)],
            vec![
                "dominant wavelength (mm)".into(),
                sci(gr.dominant_wavelength_m * 1e3),
            ],
            vec![
                "dominant frequency (Hz)".into(),
                sci(gr.dominant_frequency_hz),
            ],
        ],
    );
    Ok(())
}

/// A warning on stderr when the maximum of G(λ) lies on an end of the searched range
/// (the true maximum is then outside it); `what` names the distribution if several.
pub fn warn_if_on_range_edge(what: &str, gr: &GrowthRate, range: WavelengthRange) {
    if !gr.peak_at_range_edge {
        return;
    }
    let (end, option) = if gr.dominant_wavelength_m <= range.min_m {
        ("lower", "--min-wavelength-mm")
    } else {
        ("upper", "--max-wavelength-mm")
    };
    eprintln!(
        "warning: {what}the maximum of G(λ) lies on the {end} end of the wavelength range \
         ({} mm): the true maximum is outside the range and Gr is only the largest value \
         inside it; widen {option}",
        sci(1e3 * gr.dominant_wavelength_m)
    );
}

pub use corrugation::report::spectrum;

/// The G(λ) figure for the existing and a controlled distribution.
pub fn spectrum_chart(
    model: &GrowthModel,
    existing: &SpeedDistribution,
    controlled: &SpeedDistribution,
    sd_scale: f64,
    range: WavelengthRange,
) -> Result<Chart> {
    Ok(corrugation::report::growth_spectrum_chart(
        model, existing, controlled, sd_scale, range,
    ))
}
