//! `field --campaign F`: measured spectra, dominant wavelength and field growth rate
//! (Section 3, Eq. 1, Figs. 2–5).

use crate::common::{count, print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::analysis::{FieldAnalysis, MethodResult};
use corrugation::field::{analyse_campaign, load_campaign, FieldOptions, ProfileOptions};
use corrugation::io::Campaign;
use corrugation::plot::Chart;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Campaign file (TOML: [[measurement]] file, wheelset_passes).
    #[arg(long, value_name = "FILE")]
    pub campaign: PathBuf,
    /// Site file for the traffic (annual rate, years to the limit); default: the
    /// embedded case-study site (353,000 wheelset passes a year).
    #[command(flatten)]
    pub site: SiteArg,
    /// Limiting corrugation amplitude (µm) for passes and time to the limit.
    #[arg(long, default_value_t = 100.0)]
    pub limit_um: f64,
    /// Band-pass: shortest wavelength kept (mm).
    #[arg(long, default_value_t = 30.0)]
    pub band_pass_short_mm: f64,
    /// Band-pass: longest wavelength kept (mm).
    #[arg(long, default_value_t = 300.0)]
    pub band_pass_long_mm: f64,
    /// Write Figs. 2–5 (SVG + PNG) into this directory.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let campaign = Campaign::from_file_in(&args.campaign, crate::common::data_root())
        .with_context(|| format!("cannot read campaign {}", args.campaign.display()))?;
    let measurements = load_campaign(&campaign)?;
    let options = FieldOptions {
        profile: ProfileOptions {
            short_wavelength_m: args.band_pass_short_mm * 1e-3,
            long_wavelength_m: args.band_pass_long_mm * 1e-3,
        },
        limit_amplitude_m: args.limit_um * 1e-6,
        passes_per_year: site.wheelset_passes_per_year,
    };
    let analysis = analyse_campaign(&measurements, options)
        .with_context(|| format!("cannot analyse campaign {}", args.campaign.display()))?;
    if let Some(dir) = &args.plot {
        write_figures(&analysis, dir)?;
    }
    if args.output.json {
        let mut v = to_json(&analysis);
        v["campaign"] = json!(args.campaign.display().to_string());
        v["campaign_name"] = json!(campaign.name);
        return print_json(&v);
    }
    print_summary(&analysis, &campaign.name);
    Ok(())
}

/// The JSON object of docs/json.md (`field`), with the details of both methods.
pub fn to_json(a: &FieldAnalysis) -> Value {
    corrugation::output::field_json(a)
}

fn opt(v: Option<f64>) -> String {
    v.map(sci).unwrap_or_else(|| "-".into())
}

fn print_summary(a: &FieldAnalysis, name: &str) {
    if !name.is_empty() {
        println!("{name}");
    }
    let rows: Vec<Vec<String>> = a
        .measurements
        .iter()
        .map(|m| {
            vec![
                m.name.clone(),
                m.wheelset_passes.to_string(),
                sci(m.fft_peak.amplitude_m * 1e6),
                sci(m.fft_peak.wavelength_m * 1e3),
                sci(m.dominant_band_level_db),
            ]
        })
        .collect();
    print_table(
        &[
            "measurement",
            "wheelset passes",
            "FFT peak (µm)",
            "at λ (mm)",
            &format!(
                "{} mm band (dB re 1 µm)",
                sci(a.dominant_band.nominal_wavelength_m * 1e3)
            ),
        ],
        &rows,
    );
    println!();
    let ci = |m: &MethodResult| {
        m.fit
            .ci95
            .map(|(l, h)| format!("[{}, {}]", sci(l), sci(h)))
            .unwrap_or_else(|| "- (needs 3 measurements)".into())
    };
    print_table(
        &["quantity", "FFT peak", "third octave"],
        &[
            vec![
                "growth rate Gr (per wheelset pass)".into(),
                sci(a.fft.fit.growth_rate),
                sci(a.third_octave.fit.growth_rate),
            ],
            vec!["95 % CI".into(), ci(&a.fft), ci(&a.third_octave)],
            vec![
                "annual rate Gr·n_year".into(),
                opt(a.fft.annual_rate),
                opt(a.third_octave.annual_rate),
            ],
            vec![
                "amplitude factor per year (1+Gr)^n_year".into(),
                opt(a.fft.annual_factor),
                opt(a.third_octave.annual_factor),
            ],
            vec![
                format!(
                    "passes since grinding to {} µm",
                    sci(a.options.limit_amplitude_m * 1e6)
                ),
                a.fft
                    .passes_to_limit
                    .map(count)
                    .unwrap_or_else(|| "-".into()),
                a.third_octave
                    .passes_to_limit
                    .map(count)
                    .unwrap_or_else(|| "-".into()),
            ],
            vec![
                "years since grinding to the limit".into(),
                opt(a.fft.years_to_limit),
                opt(a.third_octave.years_to_limit),
            ],
        ],
    );
    println!(
        "dominant wavelength: {} mm",
        sci(a.dominant_wavelength_m * 1e3)
    );
}

/// Figs. 2, 3, 4a, 4b and 5 of the campaign.
pub fn charts(a: &FieldAnalysis) -> Vec<(&'static str, Chart)> {
    corrugation::report::field_charts(a)
}

/// Writes the figures into `dir`.
pub fn write_figures(a: &FieldAnalysis, dir: &Path) -> Result<()> {
    corrugation::io::create_dir(dir)?;
    for (stem, chart) in charts(a) {
        chart
            .write(&dir.join(stem))
            .with_context(|| format!("cannot write figure {}", dir.join(stem).display()))?;
    }
    Ok(())
}
