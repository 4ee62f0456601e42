//! Campaign reader (TOML): the profile measurements of one site, each with the
//! wheelset passes since grinding.
//!
//! ```toml
//! name = "optional"
//! [[measurement]]
//! file = "profile_00_months.csv"   # relative to the campaign file, or absolute
//! wheelset_passes = 0                # or: date = 2025-03-14
//! ```
//! A measurement may give its `date` (TOML local date) instead of `wheelset_passes`;
//! the passes then follow from the site's traffic, counted from the campaign-level
//! `grinding_date = 2025-01-06` or, if absent, the first measurement's date
//! ([`super::dated`]; resolved by [`Campaign::with_traffic`]). Unknown keys are an
//! error. Measurements must be listed in strictly increasing
//! order of `wheelset_passes` (a duplicate count or an unordered list is almost
//! always a typo); every file must exist. Errors name the campaign file and the line
//! of the offending entry.

use super::dated::{
    check_dates, civil_date, count_passes, when_of, CivilDate, DatedMeasurement, When,
};
use super::DataRoot;
use crate::error::{Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::value::Datetime;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    #[serde(default)]
    name: String,
    grinding_date: Option<Spanned<Datetime>>,
    #[serde(default)]
    measurement: Vec<Spanned<RawMeasurement>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMeasurement {
    file: String,
    wheelset_passes: Option<Spanned<i64>>,
    date: Option<Spanned<Datetime>>,
}

/// One measurement of a campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Resolved path of the profile file.
    pub file: PathBuf,
    /// The file name as written in the campaign.
    pub file_as_written: String,
    /// Wheelset passes since grinding (for a dated measurement: from the traffic,
    /// 0 until [`Campaign::with_traffic`]).
    pub wheelset_passes: u64,
    /// The date the measurement gives instead of its passes.
    pub date: Option<CivilDate>,
    /// Line of the entry in the campaign file.
    pub line: u64,
}

/// A parsed campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    pub name: String,
    /// Where the campaign came from (its path).
    pub source: PathBuf,
    pub measurements: Vec<Measurement>,
    /// For a campaign by date: the date passes are counted from (`grinding_date`, or
    /// the first measurement's).
    pub start_date: Option<CivilDate>,
    /// Whether the passes of a dated campaign have been counted from the traffic.
    pub passes_counted: bool,
}

/// 1-based line of byte `offset` in `text`.
pub(super) fn line_of(text: &str, offset: usize) -> u64 {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u64
        + 1
}

impl Campaign {
    /// Reads a campaign file; relative profile paths are resolved against its
    /// directory and every profile file must exist.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_file_in(path, &DataRoot::unconfined())
    }

    /// [`Campaign::from_file`] with every profile file confined to `root`.
    pub fn from_file_in(path: &Path, root: &DataRoot) -> Result<Self> {
        let text = super::read_text(path)?;
        let mut c = Self::from_toml_str(&text, path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        for m in &mut c.measurements {
            m.file = root
                .resolve(
                    &m.file_as_written,
                    base,
                    &path.display().to_string(),
                    "measurement.file",
                )
                .map_err(|e| match e {
                    Error::Parse { message, .. } => Error::data(path, m.line, message),
                    other => other,
                })?;
        }
        for m in &c.measurements {
            if !m.file.is_file() {
                return Err(Error::data(
                    path,
                    m.line,
                    format!(
                        "profile file \"{}\" not found (looked for {})",
                        m.file_as_written,
                        m.file.display()
                    ),
                ));
            }
        }
        Ok(c)
    }

    /// Parses campaign text; `source` names it in errors and its directory resolves
    /// relative paths. Files are not opened.
    pub fn from_toml_str(text: &str, source: &Path) -> Result<Self> {
        let raw: RawCampaign = toml::from_str(text)
            .map_err(|e| super::toml_error(&source.display().to_string(), text, &e))?;
        let base = source.parent().unwrap_or(Path::new("."));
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
        let mut measurements: Vec<Measurement> = Vec::with_capacity(raw.measurement.len());
        for (entry, &(when, passes_line)) in raw.measurement.iter().zip(&whens) {
            let line = line_of(text, entry.span().start);
            let m = entry.get_ref();
            let (passes, date) = match when {
                When::Passes(n) => (n, None),
                When::Date(d) => (0, Some(d)),
            };
            if let (Some(prev), None) = (measurements.last(), date) {
                if passes == prev.wheelset_passes {
                    return Err(Error::data(
                        source,
                        passes_line,
                        format!(
                            "duplicate measurement: wheelset_passes = {passes} also at line {}",
                            prev.line
                        ),
                    ));
                }
                if passes < prev.wheelset_passes {
                    return Err(Error::data(
                        source,
                        passes_line,
                        format!(
                            "measurements must be listed in increasing wheelset_passes: {passes} after {} (line {})",
                            prev.wheelset_passes, prev.line
                        ),
                    ));
                }
            }
            if m.file.trim().is_empty() {
                return Err(Error::data(source, line, "empty file name"));
            }
            let file = if Path::new(&m.file).is_absolute() {
                PathBuf::from(&m.file)
            } else {
                base.join(&m.file)
            };
            if let Some(dup) = measurements.iter().find(|p| p.file == file) {
                return Err(Error::data(
                    source,
                    line,
                    format!(
                        "duplicate measurement: file \"{}\" also at line {}",
                        m.file, dup.line
                    ),
                ));
            }
            measurements.push(Measurement {
                file,
                file_as_written: m.file.clone(),
                wheelset_passes: passes,
                date,
                line,
            });
        }
        Ok(Campaign {
            name: raw.name,
            source: source.to_path_buf(),
            measurements,
            start_date,
            passes_counted: false,
        })
    }

    /// The campaign with a dated campaign's passes counted from the site's traffic
    /// (`per_year` wheelset passes a year); a campaign by passes is returned as is.
    pub fn with_traffic(&self, per_year: Option<f64>) -> Result<Campaign> {
        let mut c = self.clone();
        if let Some(start) = self.start_date {
            count_passes(&self.source, start, &mut c.measurements, per_year)?;
            c.passes_counted = true;
        }
        Ok(c)
    }
}

impl DatedMeasurement for Measurement {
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

    fn parse(text: &str) -> Result<Campaign> {
        Campaign::from_toml_str(text, Path::new("/data/site/campaign.toml"))
    }

    const OK: &str = "name = \"x\"\n[[measurement]]\nfile = \"a.csv\"\nwheelset_passes = 0\n\n[[measurement]]\nfile = \"/abs/b.csv\"\nwheelset_passes = 1000\n";

    #[test]
    fn resolves_paths_and_lines() {
        let c = parse(OK).unwrap();
        assert_eq!(c.measurements[0].file, PathBuf::from("/data/site/a.csv"));
        assert_eq!(c.measurements[1].file, PathBuf::from("/abs/b.csv"));
        assert_eq!(c.measurements[1].wheelset_passes, 1000);
        assert_eq!(c.measurements[0].line, 2);
        assert_eq!(c.measurements[1].line, 6);
    }

    #[test]
    fn rejects_bad_campaigns_naming_file_and_line() {
        let m =
            |f: &str, n: &str| format!("[[measurement]]\nfile = \"{f}\"\nwheelset_passes = {n}\n");
        for (text, needle) in [
            (
                format!("{}{}", m("a.csv", "0"), m("b.csv", "0")),
                "campaign.toml:6: duplicate",
            ),
            (
                format!("{}{}", m("a.csv", "10"), m("b.csv", "5")),
                "campaign.toml:6: measurements must be listed in increasing",
            ),
            (
                format!("{}{}", m("a.csv", "0"), m("a.csv", "5")),
                "campaign.toml:4: duplicate measurement: file",
            ),
            (
                format!("{}{}", m("a.csv", "-1"), m("b.csv", "5")),
                "campaign.toml:3: wheelset_passes must be",
            ),
            (m("a.csv", "0"), "at least two"),
            (
                format!(
                    "{}{}",
                    m("a.csv", "0"),
                    "[[measurement]]\nfile = \"b.csv\"\npasses = 4\n"
                ),
                "passes",
            ),
            (
                format!("{}{}", m("a.csv", "0"), m("b.csv", "\"many\"")),
                "campaign.toml",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.contains(needle), "expected `{needle}` in: {e}");
        }
    }

    #[test]
    fn dates_instead_of_passes() {
        let dated = |a: &str, b: &str| {
            format!("[[measurement]]\nfile = \"a.csv\"\ndate = {a}\n\n[[measurement]]\nfile = \"b.csv\"\ndate = {b}\n")
        };
        let c = parse(&dated("2025-01-06", "2025-04-07")).unwrap();
        assert_eq!(
            c.start_date.map(|d| d.to_string()).as_deref(),
            Some("2025-01-06")
        );
        assert_eq!(
            c.measurements[1].date.map(|d| d.to_string()).as_deref(),
            Some("2025-04-07")
        );
        // 91 days at 365.25 passes a year: 91 passes; 353,000 a year: 87,947.98 → 87,948.
        let n =
            |per_year: f64| c.with_traffic(Some(per_year)).unwrap().measurements[1].wheelset_passes;
        assert_eq!(n(365.25), 91);
        assert_eq!(n(353_000.0), 87_948);
        let with_grinding = format!(
            "grinding_date = 2025-01-01\n{}",
            dated("2025-01-06", "2025-04-07")
        );
        let g = parse(&with_grinding)
            .unwrap()
            .with_traffic(Some(365.25))
            .unwrap();
        assert_eq!(
            (
                g.measurements[0].wheelset_passes,
                g.measurements[1].wheelset_passes
            ),
            (5, 96)
        );
        let e = c.with_traffic(None).unwrap_err().to_string();
        assert!(e.contains("wheelset_passes_per_year"), "{e}");
        let mixed = "[[measurement]]\nfile = \"a.csv\"\ndate = 2025-01-06\n[[measurement]]\nfile = \"b.csv\"\nwheelset_passes = 5\n";
        for (text, needle) in [
            (mixed.to_string(), "campaign.toml:6: gives wheelset_passes where line 3 gives a date"),
            (dated("2025-04-07", "2025-04-07"), "campaign.toml:7: dates must be strictly increasing: 2025-04-07 after 2025-04-07 (line 3)"),
            (dated("2025-04-07", "2025-01-06"), "campaign.toml:7: dates must be strictly increasing"),
            (
                format!("grinding_date = 2025-02-01\n{}", dated("2025-01-06", "2025-04-07")),
                "campaign.toml:4: date 2025-01-06 is before the grinding date 2025-02-01 (line 1)",
            ),
            (
                format!("grinding_date = 2025-02-01\n{OK}"),
                "campaign.toml:1: grinding_date needs the measurements' dates",
            ),
            (dated("2025-01-06T10:00:00", "2025-04-07"), "campaign.toml:3: date = 2025-01-06T10:00:00: give a date only"),
            (
                "[[measurement]]\nfile = \"a.csv\"\ndate = 2025-01-06\nwheelset_passes = 0\n[[measurement]]\nfile = \"b.csv\"\ndate = 2025-02-06\n".into(),
                "campaign.toml:1: give wheelset_passes or date, not both",
            ),
            (
                "[[measurement]]\nfile = \"a.csv\"\n[[measurement]]\nfile = \"b.csv\"\ndate = 2025-02-06\n".into(),
                "campaign.toml:1: missing wheelset_passes (or date)",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.contains(needle), "expected `{needle}` in: {e}");
        }
    }

    #[test]
    fn missing_file_is_named() {
        let dir = std::env::temp_dir().join(format!("corr-campaign-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("campaign.toml");
        std::fs::write(&p, OK).unwrap();
        let e = Campaign::from_file(&p).unwrap_err().to_string();
        assert!(
            e.contains("campaign.toml:2") && e.contains("\"a.csv\" not found"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
