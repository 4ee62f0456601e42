//! Band-level campaign reader (TOML): per measurement the wheelset passes since
//! grinding and the third-octave levels (dB re 1 µm) a trolley report gives,
//! instead of a profile.
//!
//! ```toml
//! name = "optional"
//! band_wavelengths_mm = [125, 100, 80]   # nominal R10 wavelengths of the bands
//! [[measurement]]
//! wheelset_passes = 0                   # or: date = 2025-03-14
//! levels_db = [1.5, 8.2, -0.3]          # one level per band, same order
//! ```
//! Dates instead of passes as in a profile campaign ([`super::dated`]: an optional
//! `grinding_date`, passes from the site's traffic by [`BandCampaign::with_traffic`]).
//! Unknown keys are an error; measurements in strictly increasing passes, at least
//! two; every level finite and within ±100 dB; band wavelengths positive and
//! distinct (that they name third-octave bands is checked by `field::band_growth`).
//! Errors name the file and the line.

use super::campaign::line_of;
use super::dated::{
    check_dates, civil_date, count_passes, when_of, CivilDate, DatedMeasurement, When,
};
use crate::error::{short, Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::value::Datetime;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBandCampaign {
    #[serde(default)]
    name: String,
    band_wavelengths_mm: Spanned<Vec<f64>>,
    grinding_date: Option<Spanned<Datetime>>,
    #[serde(default)]
    measurement: Vec<Spanned<RawBandMeasurement>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBandMeasurement {
    wheelset_passes: Option<Spanned<i64>>,
    date: Option<Spanned<Datetime>>,
    levels_db: Spanned<Vec<f64>>,
}

/// One measurement: passes (or its date) and one level per band (dB re 1 µm).
#[derive(Debug, Clone, PartialEq)]
pub struct BandMeasurement {
    /// For a dated measurement: from the traffic, 0 until
    /// [`BandCampaign::with_traffic`].
    pub wheelset_passes: u64,
    pub date: Option<CivilDate>,
    pub levels_db: Vec<f64>,
    pub line: u64,
}

/// A parsed band-level campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct BandCampaign {
    pub name: String,
    pub source: PathBuf,
    /// Nominal wavelengths of the bands (mm), as written, and their line.
    pub band_wavelengths_mm: Vec<f64>,
    pub bands_line: u64,
    pub measurements: Vec<BandMeasurement>,
    /// For a campaign by date: `grinding_date` or the first measurement's date.
    pub start_date: Option<CivilDate>,
    pub passes_counted: bool,
}

/// True if campaign text is a band-level campaign (it names its bands).
pub fn is_band_campaign(text: &str) -> bool {
    toml::from_str::<toml::Table>(text)
        .map(|t| t.contains_key("band_wavelengths_mm"))
        .unwrap_or(false)
}

impl BandCampaign {
    /// Reads a band-level campaign file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::io::read_text(path)?;
        Self::from_toml_str(&text, path)
    }

    /// Parses band-level campaign text; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &Path) -> Result<Self> {
        let raw: RawBandCampaign = toml::from_str(text)
            .map_err(|e| super::toml_error(&source.display().to_string(), text, &e))?;
        let bands_line = line_of(text, raw.band_wavelengths_mm.span().start);
        let bands = raw.band_wavelengths_mm.get_ref().clone();
        for (i, &mm) in bands.iter().enumerate() {
            if !(mm.is_finite() && mm > 0.0) {
                return Err(Error::data(
                    source,
                    bands_line,
                    format!("band wavelength {} mm must be > 0", short(mm)),
                ));
            }
            if bands[..i].contains(&mm) {
                return Err(Error::data(
                    source,
                    bands_line,
                    format!("band {} mm listed twice", short(mm)),
                ));
            }
        }
        if bands.is_empty() {
            return Err(Error::data(
                source,
                bands_line,
                "band_wavelengths_mm is empty",
            ));
        }
        if raw.measurement.len() < 2 {
            return Err(Error::Parse {
                file: source.display().to_string(),
                message: format!(
                    "needs at least two [[measurement]] entries to fit a growth rate, found {}",
                    raw.measurement.len()
                ),
            });
        }
        let mut whens = Vec::with_capacity(raw.measurement.len());
        for entry in &raw.measurement {
            let m = entry.get_ref();
            let line = line_of(text, entry.span().start);
            whens.push(when_of(
                text,
                source,
                line,
                m.wheelset_passes.as_ref(),
                m.date.as_ref(),
            )?);
        }
        let grinding = raw
            .grinding_date
            .as_ref()
            .map(|g| {
                let l = line_of(text, g.span().start);
                civil_date(source, l, "grinding_date", g.get_ref()).map(|d| (d, l))
            })
            .transpose()?;
        let start_date = check_dates(source, &whens, grinding)?;
        let mut measurements: Vec<BandMeasurement> = Vec::new();
        for (entry, &(when, passes_line)) in raw.measurement.iter().zip(&whens) {
            let m = entry.get_ref();
            let line = line_of(text, entry.span().start);
            let (passes, date) = match when {
                When::Passes(n) => (n, None),
                When::Date(d) => (0, Some(d)),
            };
            if let (Some(prev), None) = (measurements.last(), date) {
                if passes <= prev.wheelset_passes {
                    return Err(Error::data(
                        source,
                        passes_line,
                        format!(
                            "measurements must be listed in strictly increasing wheelset_passes: {passes} after {} (line {})",
                            prev.wheelset_passes, prev.line
                        ),
                    ));
                }
            }
            let levels_line = line_of(text, m.levels_db.span().start);
            let levels = m.levels_db.get_ref();
            if levels.len() != bands.len() {
                return Err(Error::data(
                    source,
                    levels_line,
                    format!(
                        "levels_db has {} values for {} bands (line {bands_line})",
                        levels.len(),
                        bands.len()
                    ),
                ));
            }
            if let Some(l) = levels.iter().find(|l| !(l.is_finite() && l.abs() <= 100.0)) {
                return Err(Error::data(
                    source,
                    levels_line,
                    format!("level {} dB is outside ±100 dB re 1 um", short(*l)),
                ));
            }
            measurements.push(BandMeasurement {
                wheelset_passes: passes,
                date,
                levels_db: levels.clone(),
                line,
            });
        }
        Ok(BandCampaign {
            name: raw.name,
            source: source.to_path_buf(),
            band_wavelengths_mm: bands,
            bands_line,
            measurements,
            start_date,
            passes_counted: false,
        })
    }

    /// The campaign with a dated campaign's passes counted from the site's traffic;
    /// a campaign by passes is returned as is.
    pub fn with_traffic(&self, per_year: Option<f64>) -> Result<BandCampaign> {
        let mut c = self.clone();
        if let Some(start) = self.start_date {
            count_passes(&self.source, start, &mut c.measurements, per_year)?;
            c.passes_counted = true;
        }
        Ok(c)
    }
}

impl DatedMeasurement for BandMeasurement {
    fn date(&self) -> Option<CivilDate> {
        self.date
    }

    fn set_wheelset_passes(&mut self, passes: u64) {
        self.wheelset_passes = passes;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<BandCampaign> {
        BandCampaign::from_toml_str(text, Path::new("/site/bands.toml"))
    }

    const OK: &str = "band_wavelengths_mm = [125, 100]\n[[measurement]]\nwheelset_passes = 0\nlevels_db = [1.0, 2.0]\n[[measurement]]\nwheelset_passes = 10\nlevels_db = [1.5, 3.0]\n";

    #[test]
    fn reads_bands_and_levels() {
        assert!(is_band_campaign(OK));
        assert!(!is_band_campaign(
            "[[measurement]]\nfile = \"a.csv\"\nwheelset_passes = 0\n"
        ));
        let c = parse(OK).unwrap();
        assert_eq!(c.band_wavelengths_mm, vec![125.0, 100.0]);
        assert_eq!(c.measurements[1].levels_db, vec![1.5, 3.0]);
        assert_eq!(c.measurements[1].line, 5);
    }

    #[test]
    fn rejects_bad_campaigns_naming_file_and_line() {
        for (text, needle) in [
            (
                OK.replace("[1.5, 3.0]", "[1.5]"),
                "bands.toml:7: levels_db has 1 values for 2 bands",
            ),
            (
                OK.replace("= 10", "= 0"),
                "bands.toml:6: measurements must be listed",
            ),
            (OK.replace("[125, 100]", "[100, 100]"), "listed twice"),
            (
                OK.replace("[1.5, 3.0]", "[1.5, 300]"),
                "bands.toml:7: level 300 dB",
            ),
            (
                OK.replace("levels_db = [1.0, 2.0]", "levels = [1.0, 2.0]"),
                "levels",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.contains(needle), "expected `{needle}` in: {e}");
        }
    }
}
