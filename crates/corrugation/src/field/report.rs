//! The printed reports of `field` and `speeds`, and the `speeds` JSON with the site
//! beside the log.

use super::analysis::{FieldAnalysis, FieldOptions, MethodResult, ProfileOptions};
use super::en15610::En15610Options;
use super::speed_stats::SpeedLogStats;
use crate::format::count;
use crate::io::{Campaign, CivilDate};
use crate::speed::SpeedDistribution;
use crate::text::{sci, sci_or_dash, Text};
use crate::units::ms_to_kmh;
use serde_json::{json, Value};
use std::path::Path;

/// `field`'s analysis options as the user gives them (µm, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct FieldUserOptions {
    /// Limiting corrugation amplitude (µm) for passes and time to the limit.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 100.0))]
    pub limit_um: f64,
    /// Band-pass: shortest wavelength kept (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 30.0))]
    pub band_pass_short_mm: f64,
    /// Band-pass: longest wavelength kept (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 300.0))]
    pub band_pass_long_mm: f64,
    /// EN 15610 before the spectra: spike removal (7.2) and curvature processing
    /// (7.3, wheel radius 0.375 m) of every profile, and the standard's method A
    /// third-octave spectrum (1 m segments) beside the tool's.
    #[cfg_attr(feature = "clap", arg(long))]
    pub en15610: bool,
    /// EN 15610 7.2 spike removal only (with the standard's spectrum).
    #[cfg_attr(feature = "clap", arg(long))]
    pub remove_spikes: bool,
    /// EN 15610 7.3 curvature processing only (with the standard's spectrum).
    #[cfg_attr(feature = "clap", arg(long))]
    pub curvature_filter: bool,
    /// The standard's method A spectrum beside the tool's, without processing.
    #[cfg_attr(feature = "clap", arg(long))]
    pub en15610_spectrum: bool,
}

impl FieldUserOptions {
    /// The EN 15610 processing the switches ask for (`--en15610` is both steps).
    pub fn en15610_options(&self) -> Option<En15610Options> {
        let spikes = self.en15610 || self.remove_spikes;
        let curvature = self.en15610 || self.curvature_filter;
        (spikes || curvature || self.en15610_spectrum).then(|| En15610Options {
            spike_removal: spikes,
            curvature_processing: curvature,
            ..En15610Options::default()
        })
    }

    /// The options in SI for a site with `passes_per_year` (wheelset passes a year).
    pub fn options(&self, passes_per_year: Option<f64>) -> FieldOptions {
        FieldOptions {
            profile: ProfileOptions {
                short_wavelength_m: self.band_pass_short_mm * 1e-3,
                long_wavelength_m: self.band_pass_long_mm * 1e-3,
                en15610: self.en15610_options(),
            },
            limit_amplitude_m: self.limit_um * 1e-6,
            passes_per_year,
        }
    }
}

/// The `field` JSON ([`super::json::field_json`]) with the campaign file and name,
/// and for a campaign by date the date its passes are counted from.
pub fn campaign_json(a: &FieldAnalysis, campaign_file: &Path, campaign: &Campaign) -> Value {
    let mut v = super::json::field_json(a);
    v["campaign"] = json!(campaign_file.display().to_string());
    v["campaign_name"] = json!(campaign.name);
    if let Some(d) = campaign.start_date {
        v["grinding_date"] = json!(d.to_string());
    }
    v
}

/// How a campaign by date counts its passes.
pub fn dated_line(start: CivilDate, passes_per_year: Option<f64>) -> String {
    format!(
        "wheelset passes counted from {start} at {} a year (days / {})",
        passes_per_year.map_or_else(|| "-".into(), count),
        crate::io::dated::DAYS_PER_YEAR
    )
}

/// The printed `field` report: one row per measurement, then both methods' rates.
pub fn field_text(a: &FieldAnalysis, campaign: &Campaign) -> Text {
    let mut t = Text::new();
    if !campaign.name.is_empty() {
        t.line(&campaign.name);
    }
    if let Some(start) = campaign.start_date {
        t.line(dated_line(start, a.options.passes_per_year));
    }
    let dated = campaign.start_date.is_some();
    let rows: Vec<Vec<String>> = a
        .measurements
        .iter()
        .map(|m| {
            let mut row = vec![m.name.clone()];
            if dated {
                row.push(m.date.map(|d| d.to_string()).unwrap_or_default());
            }
            row.extend([
                m.wheelset_passes.to_string(),
                sci(m.fft_peak.amplitude_m * 1e6),
                sci(m.fft_peak.wavelength_m * 1e3),
                sci(m.dominant_band_level_db),
            ]);
            row
        })
        .collect();
    let band = format!(
        "{} mm band (dB re 1 µm)",
        sci(a.dominant_band.nominal_wavelength_m * 1e3)
    );
    let mut header = vec!["measurement"];
    if dated {
        header.push("date");
    }
    header.extend(["wheelset passes", "FFT peak (µm)", "at λ (mm)", &band]);
    t.table(&header, &rows).line("");
    for m in &a.measurements {
        super::en15610_report::measurement_text(&mut t, &m.name, &m.processed);
    }
    let ci = |m: &MethodResult| {
        m.fit
            .ci95
            .map(|(l, h)| format!("[{}, {}]", sci(l), sci(h)))
            .unwrap_or_else(|| "- (needs 3 measurements)".into())
    };
    let passes = |m: &MethodResult| m.passes_to_limit.map(count).unwrap_or_else(|| "-".into());
    let (f, o) = (&a.fft, &a.third_octave);
    let limit_um = sci(a.options.limit_amplitude_m * 1e6);
    let rows = [
        [
            "growth rate Gr (per wheelset pass)".into(),
            sci(f.fit.growth_rate),
            sci(o.fit.growth_rate),
        ],
        ["95 % CI".into(), ci(f), ci(o)],
        [
            "annual rate Gr·n_year".into(),
            sci_or_dash(f.annual_rate),
            sci_or_dash(o.annual_rate),
        ],
        [
            "amplitude factor per year (1+Gr)^n_year".into(),
            sci_or_dash(f.annual_factor),
            sci_or_dash(o.annual_factor),
        ],
        [
            format!("passes since grinding to {limit_um} µm"),
            passes(f),
            passes(o),
        ],
        [
            "years since grinding to the limit".into(),
            sci_or_dash(f.years_to_limit),
            sci_or_dash(o.years_to_limit),
        ],
    ];
    let rows: Vec<Vec<String>> = rows.into_iter().map(Vec::from).collect();
    t.table(&["quantity", "FFT peak", "third octave"], &rows);
    t.line(format!(
        "dominant wavelength: {} mm",
        sci(a.dominant_wavelength_m * 1e3)
    ));
    t
}

/// The `speeds` JSON of a log (`file`), with a site's distribution beside it.
pub fn speeds_json(
    s: &SpeedLogStats,
    file: &str,
    site: Option<(&str, &SpeedDistribution)>,
) -> Value {
    let mut v = super::json::speeds_json(s);
    v["file"] = json!(file);
    if let Some((name, d)) = site {
        v["site"] = json!({
            "name": name,
            "speed_distribution": d.describe_kmh(),
            "mean_kmh": ms_to_kmh(d.mean()),
            "sd_kmh": ms_to_kmh(d.sd()),
        });
    }
    v
}

/// The printed `speeds` report.
pub fn speeds_text(s: &SpeedLogStats, site: Option<(&str, &SpeedDistribution)>) -> Text {
    let mut rows = vec![
        vec!["passes n".into(), s.n.to_string()],
        vec!["mean (km/h)".into(), sci(s.mean_kmh)],
        vec!["sd, n−1 (km/h)".into(), sci(s.sd_kmh)],
        vec![
            "min / max (km/h)".into(),
            format!("{} / {}", sci(s.min_kmh), sci(s.max_kmh)),
        ],
    ];
    for (p, q) in &s.quantiles_kmh {
        rows.push(vec![format!("quantile {:.0} % (km/h)", 100.0 * p), sci(*q)]);
    }
    rows.push(vec![
        "KDE bandwidth, Silverman (km/h)".into(),
        sci(s.kde_bandwidth_kmh),
    ]);
    rows.push(vec![
        "normal fit (km/h)".into(),
        format!("N({}, {})", sci(s.normal_mean_kmh), sci(s.normal_sd_kmh)),
    ]);
    let kmh = |v: f64| sci(ms_to_kmh(v));
    if let Some((name, d)) = site {
        rows.push(vec![format!("site \"{name}\": mean (km/h)"), kmh(d.mean())]);
        rows.push(vec!["site: sd (km/h)".into(), kmh(d.sd())]);
    }
    let mut t = Text::new();
    t.table(&["quantity", "value"], &rows);
    if let Some((_, d)) = site {
        t.line(format!("site speed distribution: {}", d.describe_kmh()));
    }
    t
}

/// Most histogram bins of the speed figure (far more than a figure can show).
pub const MAX_BINS: u64 = 100_000;

/// Checks the histogram bin width of the speed figure: > 0 and at most
/// [`MAX_BINS`] bins over the logged range (one bin is allocated per width).
pub fn check_bin_width(s: &SpeedLogStats, bin_kmh: f64) -> crate::Result<()> {
    use crate::error::short;
    crate::error::require_positive("--bin-kmh", bin_kmh)?;
    let bins = (s.max_kmh - s.min_kmh) / bin_kmh;
    if !(bins <= MAX_BINS as f64) {
        return Err(crate::Error::Request(format!(
            "--bin-kmh {} gives {} bins over {}–{} km/h; at most {MAX_BINS}",
            short(bin_kmh),
            short(bins.ceil()),
            short(s.min_kmh),
            short(s.max_kmh)
        )));
    }
    Ok(())
}
