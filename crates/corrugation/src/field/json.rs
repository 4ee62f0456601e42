//! The JSON of `field` and `speeds` (DESIGN.md keys), shared by the CLI and the
//! Python package.

use super::analysis::{FieldAnalysis, MethodResult};
use super::speed_stats::SpeedLogStats;
use serde_json::{json, Value};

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
pub fn field_json(a: &FieldAnalysis) -> Value {
    let measurements: Vec<Value> = a
        .measurements
        .iter()
        .map(|m| {
            let mut v = json!({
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
            });
            if let Some(d) = m.date {
                v["date"] = json!(d.to_string());
            }
            if let Some(e) = super::en15610_report::measurement_json(&m.processed) {
                v["en15610"] = e;
            }
            v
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
        "limit_amplitude_um": crate::format::user_value(a.options.limit_amplitude_m * 1e6),
        "wheelset_passes_per_year": a.options.passes_per_year,
        "band_pass_mm": [crate::format::user_value(a.options.profile.short_wavelength_m * 1e3), crate::format::user_value(a.options.profile.long_wavelength_m * 1e3)],
        "fft": method_json(&a.fft),
        "third_octave": method_json(&a.third_octave),
        "measurements": measurements,
    })
}

/// The JSON object of DESIGN.md (`speeds`).
pub fn speeds_json(s: &SpeedLogStats) -> Value {
    json!({
        "n": s.n,
        "mean_kmh": s.mean_kmh,
        "sd_kmh": s.sd_kmh,
        "min_kmh": s.min_kmh,
        "max_kmh": s.max_kmh,
        "quantiles_kmh": s.quantiles_kmh.iter().map(|(p, q)| json!({"p": p, "speed_kmh": q})).collect::<Vec<_>>(),
        "kde_bandwidth_kmh": s.kde_bandwidth_kmh,
        "kde_bandwidth_rule": "Silverman: 0.9 min(sd, IQR/1.34) n^-1/5",
        "normal_fit": {"mean_kmh": s.normal_mean_kmh, "sd_kmh": s.normal_sd_kmh},
    })
}
