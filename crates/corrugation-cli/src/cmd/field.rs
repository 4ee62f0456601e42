//! `field --campaign F`: measured spectra, dominant wavelength and field growth rate
//! (Section 3, Eq. 1, Figs. 2–5).

use crate::common::{count, print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::analysis::{FieldAnalysis, MethodResult};
use corrugation::field::third_octave::bands;
use corrugation::field::{analyse_campaign, load_campaign, FieldOptions, ProfileOptions};
use corrugation::format::user_value;
use corrugation::io::Campaign;
use corrugation::plot::{Chart, Series};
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
    let campaign = Campaign::from_file(&args.campaign)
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

fn method_json(m: &MethodResult) -> Value {
    json!({
        "growth_rate": m.fit.growth_rate,
        "ci95": m.fit.ci95.map(|(a, b)| vec![a, b]),
        "initial_amplitude_um": m.fit.initial_amplitude * 1e6,
        "r_squared": m.fit.r_squared,
        "annual_rate": m.annual_rate,
        "annual_factor": m.annual_factor,
        "passes_to_limit": m.passes_to_limit,
        "years_to_limit": m.years_to_limit,
    })
}

/// The JSON object of DESIGN.md (`field`), with the details of both methods.
pub fn to_json(a: &FieldAnalysis) -> Value {
    let measurements: Vec<Value> = a
        .measurements
        .iter()
        .map(|m| {
            json!({
                "file": m.name,
                "wheelset_passes": m.wheelset_passes,
                "fft_peak_um": m.fft_peak.amplitude_m * 1e6,
                "fft_peak_wavelength_m": m.fft_peak.wavelength_m,
                "dominant_wavelength_m": m.processed.dominant.wavelength_m,
                "dominant_band_level_db": m.dominant_band_level_db,
                "third_octave": m.processed.third_octave.iter().map(|l| json!({
                    "centre_wavelength_m": l.band.nominal_wavelength_m,
                    "level_db": l.level_db,
                    "iso_3095_limit_db": l.band.iso_3095_limit_db,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "dominant_wavelength_m": a.dominant_wavelength_m,
        "dominant_band_centre_wavelength_m": a.dominant_band.nominal_wavelength_m,
        "growth_rate_fft": a.fft.fit.growth_rate,
        "growth_rate_fft_ci95": a.fft.fit.ci95.map(|(x, y)| vec![x, y]),
        "growth_rate_third_octave": a.third_octave.fit.growth_rate,
        "growth_rate_third_octave_ci95": a.third_octave.fit.ci95.map(|(x, y)| vec![x, y]),
        "annual_rate_fft": a.fft.annual_rate,
        "passes_to_limit_fft": a.fft.passes_to_limit,
        "years_to_limit_fft": a.fft.years_to_limit,
        "limit_amplitude_um": user_value(a.options.limit_amplitude_m * 1e6),
        "wheelset_passes_per_year": a.options.passes_per_year,
        "band_pass_mm": [user_value(a.options.profile.short_wavelength_m * 1e3), user_value(a.options.profile.long_wavelength_m * 1e3)],
        "fft": method_json(&a.fft),
        "third_octave": method_json(&a.third_octave),
        "measurements": measurements,
    })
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

fn months_label(passes: u64, per_year: Option<f64>) -> String {
    match per_year {
        Some(n) => format!("{passes} passes ({:.1} months)", passes as f64 / n * 12.0),
        None => format!("{passes} passes"),
    }
}

/// Profile window (m) for the profile figures.
fn window(a: &FieldAnalysis, index: usize, length_m: f64) -> Vec<(f64, f64)> {
    let p = &a.measurements[index].processed;
    let n = ((length_m / p.spacing_m) as usize).min(p.filtered_m.len());
    // Start a quarter in, away from the filter's end transients.
    let start = (p.filtered_m.len() / 4).min(p.filtered_m.len() - n);
    (start..start + n)
        .map(|i| (p.start_m + i as f64 * p.spacing_m, p.filtered_m[i] * 1e6))
        .collect()
}

/// Figs. 2, 3, 4a, 4b and 5 of the campaign.
pub fn charts(a: &FieldAnalysis) -> Vec<(&'static str, Chart)> {
    let per_year = a.options.passes_per_year;
    let last = a.measurements.len() - 1;
    let bp = format!(
        "band-pass {}–{} mm",
        a.options.profile.short_wavelength_m * 1e3,
        a.options.profile.long_wavelength_m * 1e3
    );
    let fig2 = Chart {
        title: format!("Fig. 2: profile before regrinding ({bp})"),
        x_label: "distance (m)".into(),
        y_label: "height (µm)".into(),
        series: vec![Series::line(
            months_label(a.measurements[last].wheelset_passes, per_year),
            window(a, last, 2.0),
        )],
        ..Chart::default()
    };
    let early = 1.min(last);
    let fig3 = Chart {
        title: format!("Fig. 3: profiles after grinding ({bp})"),
        x_label: "distance (m)".into(),
        y_label: "height (µm)".into(),
        series: vec![
            Series::line(
                months_label(a.measurements[early].wheelset_passes, per_year),
                window(a, early, 1.0),
            ),
            Series::line(
                months_label(a.measurements[last].wheelset_passes, per_year),
                window(a, last, 1.0),
            ),
        ],
        ..Chart::default()
    };
    let fig4a = Chart {
        title: "Fig. 4a: Hann-windowed FFT amplitude spectrum (50 % overlap segments)".into(),
        x_label: "wavelength (mm)".into(),
        y_label: "amplitude (µm)".into(),
        series: a
            .measurements
            .iter()
            .map(|m| {
                let pts = m
                    .processed
                    .averaged
                    .amplitude_between(0.025, 0.4)
                    .into_iter()
                    .map(|(l, amp)| (l * 1e3, amp * 1e6))
                    .filter(|(_, amp)| *amp > 1e-3)
                    .collect();
                Series::line(months_label(m.wheelset_passes, per_year), pts)
            })
            .collect(),
        x_log: true,
        y_log: true,
    };
    let mut octave_series: Vec<Series> = a
        .measurements
        .iter()
        .map(|m| {
            Series::line(
                months_label(m.wheelset_passes, per_year),
                m.processed
                    .third_octave
                    .iter()
                    .map(|l| (l.band.nominal_wavelength_m * 1e3, l.level_db))
                    .collect(),
            )
        })
        .collect();
    octave_series.push(Series::dashed(
        "ISO 3095 limit",
        bands()
            .iter()
            .map(|b| (b.nominal_wavelength_m * 1e3, b.iso_3095_limit_db))
            .collect(),
    ));
    let fig4b = Chart {
        title: "Fig. 4b: third-octave roughness spectrum".into(),
        x_label: "wavelength (mm)".into(),
        y_label: "roughness level (dB re 1 µm)".into(),
        series: octave_series,
        x_log: true,
        y_log: false,
    };
    let n_max = a.measurements[last].wheelset_passes as f64;
    let fit_curve = |m: &MethodResult| -> Vec<(f64, f64)> {
        (0..=50)
            .map(|i| {
                let n = n_max * i as f64 / 50.0;
                (n, m.fit.amplitude_at(n) * 1e6)
            })
            .collect()
    };
    let fig5 = Chart {
        title: "Fig. 5: growth of the corrugation amplitude".into(),
        x_label: "wheelset passes since grinding".into(),
        y_label: "amplitude (µm)".into(),
        series: vec![
            Series::points(
                format!("FFT peak at {:.0} mm", a.dominant_wavelength_m * 1e3),
                a.measurements
                    .iter()
                    .map(|m| (m.wheelset_passes as f64, m.fft_peak.amplitude_m * 1e6))
                    .collect(),
            ),
            Series::line(
                format!("fit, Gr = {:.3e} per pass", a.fft.fit.growth_rate),
                fit_curve(&a.fft),
            ),
            Series::points(
                format!(
                    "{} mm band, √2·r_rms",
                    a.dominant_band.nominal_wavelength_m * 1e3
                ),
                a.measurements
                    .iter()
                    .map(|m| {
                        (
                            m.wheelset_passes as f64,
                            2f64.sqrt() * 10f64.powf(m.dominant_band_level_db / 20.0),
                        )
                    })
                    .collect(),
            ),
            Series::dashed(
                format!("fit, Gr = {:.3e} per pass", a.third_octave.fit.growth_rate),
                fit_curve(&a.third_octave),
            ),
        ],
        x_log: false,
        y_log: true,
    };
    vec![
        ("fig2_profile", fig2),
        ("fig3_profiles", fig3),
        ("fig4a_fft_spectra", fig4a),
        ("fig4b_third_octave", fig4b),
        ("fig5_growth", fig5),
    ]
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
