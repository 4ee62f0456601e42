//! Growth of a band-level campaign (third-octave levels per measurement, no
//! profile): a log-linear fit per band with its Student-t 95 % interval
//! ([`super::growth_fit`], Eq. 1), the fastest-growing band and the passes and
//! years until its fitted amplitude reaches the limit.
//!
//! A level L (dB re 1 µm) is the amplitude A = √2·1 µm·10^(L/20) of a sinusoid with
//! the band's mean square (the conversion of [`super::analysis`]); so
//! ln A = L·ln10/20 + ln(√2 µm) and the slope per pass in dB, b_dB, gives
//! Gr = exp(b_dB·ln10/20) − 1.

use super::growth_fit::{fit_log_linear, log_amplitude_from_db, GrowthFit};
use super::third_octave::{band, band_index_of, Band};
use crate::error::{short, Error, Result};
use crate::io::{BandCampaign, CivilDate};

/// One band's growth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandGrowth {
    pub band: Band,
    pub fit: GrowthFit,
    pub passes_to_limit: Option<f64>,
    pub years_to_limit: Option<f64>,
}

/// The campaign's growth per band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandGrowthAnalysis {
    pub bands: Vec<BandGrowth>,
    /// Index in `bands` of the largest growth rate.
    pub fastest: usize,
    pub limit_amplitude_m: f64,
    pub passes_per_year: Option<f64>,
    /// Per measurement: its passes (counted from the traffic for a campaign by date)
    /// and its date.
    pub measurements: Vec<(u64, Option<CivilDate>)>,
    /// For a campaign by date: the date the passes are counted from.
    pub start_date: Option<CivilDate>,
}

/// The bands a campaign names, each checked to be a nominal third-octave wavelength.
pub fn campaign_bands(c: &BandCampaign) -> Result<Vec<Band>> {
    c.band_wavelengths_mm
        .iter()
        .map(|&mm| {
            let b = band(band_index_of(1e3 / mm));
            // R10 nominal wavelengths lie within 1.5 % of their band's exact centre.
            if (b.nominal_wavelength_m * 1e3 / mm - 1.0).abs() > 0.02 {
                return Err(Error::data(
                    &c.source,
                    c.bands_line,
                    format!(
                        "{} mm is not a nominal third-octave wavelength (nearest {} mm)",
                        short(mm),
                        short(b.nominal_wavelength_m * 1e3)
                    ),
                ));
            }
            Ok(b)
        })
        .collect()
}

/// Fits every band of `c`; the limit is an amplitude (m).
pub fn analyse_band_campaign(
    c: &BandCampaign,
    limit_amplitude_m: f64,
    passes_per_year: Option<f64>,
) -> Result<BandGrowthAnalysis> {
    crate::error::require_positive("limit_amplitude_um", limit_amplitude_m)?;
    let c = &c.with_traffic(passes_per_year)?;
    let bands = campaign_bands(c)?;
    let passes: Vec<f64> = c
        .measurements
        .iter()
        .map(|m| m.wheelset_passes as f64)
        .collect();
    let ln_r = (std::f64::consts::SQRT_2 * 1e-6).ln();
    let mut out = Vec::with_capacity(bands.len());
    for (i, b) in bands.into_iter().enumerate() {
        let logs: Vec<f64> = c
            .measurements
            .iter()
            .map(|m| log_amplitude_from_db(m.levels_db[i]) + ln_r)
            .collect();
        let fit = fit_log_linear(&passes, &logs)?;
        let passes_to_limit = fit.passes_to(limit_amplitude_m);
        out.push(BandGrowth {
            band: b,
            fit,
            passes_to_limit,
            years_to_limit: passes_per_year.and_then(|n| passes_to_limit.map(|p| p / n)),
        });
    }
    let fastest = (0..out.len())
        .max_by(|&a, &b| out[a].fit.growth_rate.total_cmp(&out[b].fit.growth_rate))
        .expect("at least one band");
    Ok(BandGrowthAnalysis {
        bands: out,
        fastest,
        limit_amplitude_m,
        passes_per_year,
        measurements: c
            .measurements
            .iter()
            .map(|m| (m.wheelset_passes, m.date))
            .collect(),
        start_date: c.start_date,
    })
}

impl BandGrowthAnalysis {
    /// JSON of the analysis (rates per pass, amplitudes in µm).
    pub fn to_json(&self, name: &str) -> serde_json::Value {
        let bands: Vec<_> = self
            .bands
            .iter()
            .map(|g| {
                serde_json::json!({
                    "wavelength_mm": g.band.nominal_wavelength_m * 1e3,
                    "growth_rate": g.fit.growth_rate,
                    "growth_rate_ci95": g.fit.ci95.map(|(a, b)| vec![a, b]),
                    "initial_amplitude_um": g.fit.initial_amplitude * 1e6,
                    "r_squared": g.fit.r_squared,
                    "passes_to_limit": g.passes_to_limit,
                    "years_to_limit": g.years_to_limit,
                })
            })
            .collect();
        let f = &self.bands[self.fastest];
        let measurements: Vec<_> = self
            .measurements
            .iter()
            .map(|(n, d)| {
                let mut v = serde_json::json!({ "wheelset_passes": n });
                if let Some(d) = d {
                    v["date"] = serde_json::json!(d.to_string());
                }
                v
            })
            .collect();
        let mut v = serde_json::json!({
            "campaign": name,
            "kind": "band_levels",
            "limit_amplitude_um": self.limit_amplitude_m * 1e6,
            "passes_per_year": self.passes_per_year,
            "fastest_band_mm": f.band.nominal_wavelength_m * 1e3,
            "fastest_growth_rate": f.fit.growth_rate,
            "bands": bands,
            "measurements": measurements,
        });
        if let Some(d) = self.start_date {
            v["grinding_date"] = serde_json::json!(d.to_string());
        }
        v
    }

    /// The per-band table.
    pub fn to_text(&self, name: &str) -> crate::text::Text {
        use crate::text::sci;
        let mut t = crate::text::Text::new();
        t.line(format!(
            "band-level campaign {name}: log-linear growth per band (95 % CI, Student t)"
        ));
        if let Some(start) = self.start_date {
            t.line(super::report::dated_line(start, self.passes_per_year));
            let rows: Vec<Vec<String>> = self
                .measurements
                .iter()
                .map(|(n, d)| {
                    vec![
                        d.map(|d| d.to_string()).unwrap_or_default(),
                        crate::format::count(*n as f64),
                    ]
                })
                .collect();
            t.table(&["date", "wheelset passes"], &rows);
        }
        let opt =
            |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map(f).unwrap_or_else(|| "-".into());
        let rows: Vec<Vec<String>> = self
            .bands
            .iter()
            .map(|g| {
                vec![
                    short(g.band.nominal_wavelength_m * 1e3),
                    sci(g.fit.growth_rate),
                    opt(g.fit.ci95.map(|c| c.0), &|v| sci(v)),
                    opt(g.fit.ci95.map(|c| c.1), &|v| sci(v)),
                    format!("{:.2}", g.fit.initial_amplitude * 1e6),
                    opt(g.passes_to_limit, &|v| format!("{v:.0}")),
                    opt(g.years_to_limit, &|v| format!("{v:.2}")),
                ]
            })
            .collect();
        t.table(
            &[
                "band (mm)",
                "Gr per pass",
                "CI low",
                "CI high",
                "A0 (um)",
                "passes to limit",
                "years to limit",
            ],
            &rows,
        );
        let f = &self.bands[self.fastest];
        t.line(format!(
            "fastest-growing band: {} mm, Gr = {} per pass; limit {} um",
            short(f.band.nominal_wavelength_m * 1e3),
            sci(f.fit.growth_rate),
            short(self.limit_amplitude_m * 1e6)
        ));
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const CAMPAIGN: &str = "band_wavelengths_mm = [125, 100, 80]\n\
        [[measurement]]\nwheelset_passes = 0\nlevels_db = [2.0, 10.0, 1.0]\n\
        [[measurement]]\nwheelset_passes = 100000\nlevels_db = [2.3, 12.1, 0.8]\n\
        [[measurement]]\nwheelset_passes = 200000\nlevels_db = [2.5, 14.8, 1.1]\n\
        [[measurement]]\nwheelset_passes = 300000\nlevels_db = [2.9, 16.9, 0.9]\n";

    #[test]
    fn band_rates_match_a_log_linear_fit_done_by_hand() {
        // The 100 mm band by hand: n̄ = 1.5e5, L̄ = 13.45 dB; Sxx = 5e10, Sxy =
        // 1e5·(1.5·3.45 + 0.5·1.35)·2 = 1.17e6 → b_dB = 2.34e-5 dB per pass. Fitted
        // levels 9.94, 12.28, 14.62, 16.96: residuals 0.06, −0.18, 0.18, −0.06, SSR =
        // 0.072 dB², s² = 0.036, se_dB = √(0.036/5e10) = 8.485e-7; t(0.975, 2) =
        // 4.302653 (tables) → b_dB ∈ 2.34e-5 ± 3.6509e-6. In ln amplitude ×ln10/20.
        let c = BandCampaign::from_toml_str(CAMPAIGN, Path::new("bands.toml")).unwrap();
        let a = analyse_band_campaign(&c, 100e-6, Some(353_000.0)).unwrap();
        let db = std::f64::consts::LN_10 / 20.0;
        let g = &a.bands[1];
        let b_hand: f64 = 2.34e-5 * db;
        // Sums of 4 terms: rounding ~1e-15 relative; the hand values carry 4–5 digits.
        assert!((g.fit.growth_rate / b_hand.exp_m1() - 1.0).abs() < 1e-9);
        let (lo, hi) = g.fit.ci95.unwrap();
        let half = 4.302653 * 8.485e-7 * db;
        assert!((lo / (b_hand - half).exp_m1() - 1.0).abs() < 1e-4, "{lo}");
        assert!((hi / (b_hand + half).exp_m1() - 1.0).abs() < 1e-4, "{hi}");
        // Fitted start 9.94 dB → A0 = √2 µm·10^(9.94/20); to 100 µm: ln(100e-6/A0)/b.
        let a0 = 2f64.sqrt() * 1e-6 * 10f64.powf(9.94 / 20.0);
        assert!((g.fit.initial_amplitude / a0 - 1.0).abs() < 1e-9);
        let n = (100e-6 / a0).ln() / b_hand;
        assert!((g.passes_to_limit.unwrap() / n - 1.0).abs() < 1e-9);
        assert!((g.years_to_limit.unwrap() - n / 353_000.0).abs() < 1e-9);
        // The fastest band is the 100 mm one; the 80 mm band barely changes.
        assert_eq!(a.fastest, 1);
        assert!(a.bands[2].fit.growth_rate.abs() < 1e-6);
    }

    #[test]
    fn a_campaign_by_date_fits_as_the_passes_counted_by_hand() {
        // Grinding 2025-01-06; measured 2025-01-06, 04-07, 07-07, 10-06: 0, 91, 182
        // and 273 days (Jan 25 + Feb 28 + Mar 31 + 7, …). At 353,000 passes a year:
        // 91·353000/365.25 = 87,947.98 → 87,948; 175,895.96 → 175,896; 263,843.94 →
        // 263,844. The same levels by those passes: the same fit, to the last bit.
        let levels = [
            "[2.0, 10.0, 1.0]",
            "[2.3, 12.1, 0.8]",
            "[2.5, 14.8, 1.1]",
            "[2.9, 16.9, 0.9]",
        ];
        let entries = |key: &str, values: [&str; 4]| -> String {
            values
                .iter()
                .zip(levels)
                .map(|(v, l)| format!("[[measurement]]\n{key} = {v}\nlevels_db = {l}\n"))
                .collect()
        };
        let head = "band_wavelengths_mm = [125, 100, 80]\n";
        let by_date = format!(
            "{head}grinding_date = 2025-01-06\n{}",
            entries(
                "date",
                ["2025-01-06", "2025-04-07", "2025-07-07", "2025-10-06"]
            )
        );
        let by_hand = format!(
            "{head}{}",
            entries("wheelset_passes", ["0", "87948", "175896", "263844"])
        );
        let fit = |text: &str| {
            let c = BandCampaign::from_toml_str(text, Path::new("bands.toml")).unwrap();
            analyse_band_campaign(&c, 100e-6, Some(353_000.0)).unwrap()
        };
        let (d, h) = (fit(&by_date), fit(&by_hand));
        assert_eq!(d.bands, h.bands);
        let passes: Vec<u64> = d.measurements.iter().map(|m| m.0).collect();
        assert_eq!(passes, [0, 87_948, 175_896, 263_844]);
        let v = d.to_json("x");
        assert_eq!(v["grinding_date"], "2025-01-06");
        assert_eq!(v["measurements"][2]["date"], "2025-07-07");
        assert_eq!(v["measurements"][2]["wheelset_passes"], 175_896);
        eprintln!(
            "100 mm band: Gr by date {:e}, by hand {:e}",
            d.bands[1].fit.growth_rate, h.bands[1].fit.growth_rate
        );
        // Without the traffic a dated campaign cannot be fitted.
        let c = BandCampaign::from_toml_str(&by_date, Path::new("bands.toml")).unwrap();
        let e = analyse_band_campaign(&c, 100e-6, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bands.toml") && e.contains("wheelset_passes_per_year"),
            "{e}"
        );
    }

    #[test]
    fn a_band_that_is_not_a_third_octave_names_the_line() {
        let text = CAMPAIGN.replace("[125, 100, 80]", "[125, 110, 80]");
        let c = BandCampaign::from_toml_str(&text, Path::new("bands.toml")).unwrap();
        let e = analyse_band_campaign(&c, 100e-6, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bands.toml:1") && e.contains("110 mm"), "{e}");
    }
}
