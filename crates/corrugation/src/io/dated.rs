//! When a campaign's measurement was taken: the wheelset passes since grinding, or a
//! calendar date (TOML local date, `date = 2025-03-14`) from which the passes follow
//! with the site's traffic: n = round(n_year · days / 365.25), the days counted from
//! the campaign's `grinding_date` (or, if absent, the first measurement's date).
//!
//! One campaign gives either dates or passes, never both: mixing is an error naming
//! the line; dates must be strictly increasing and none before the grinding date.

use crate::error::{short, Error, Result};
use std::path::Path;
use toml::value::Datetime;
use toml::Spanned;

/// Days of a mean Gregorian year (the passes' time base).
pub const DAYS_PER_YEAR: f64 = 365.25;

/// A calendar date (proleptic Gregorian).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct CivilDate {
    pub year: i32,
    pub month: u32,
    pub day: u32,
}

impl CivilDate {
    /// Days since 1970-01-01 (H. Hinnant's days_from_civil).
    pub fn days(&self) -> i64 {
        let y = i64::from(self.year) - i64::from(self.month <= 2);
        let era = y.div_euclid(400);
        let yoe = y - era * 400;
        let m = i64::from(self.month);
        let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(self.day) - 1;
        let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
        era * 146_097 + doe - 719_468
    }
}

impl std::fmt::Display for CivilDate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:04}-{:02}-{:02}", self.year, self.month, self.day)
    }
}

/// A TOML value that must be a plain local date (no time, no offset).
pub fn civil_date(source: &Path, line: u64, key: &str, v: &Datetime) -> Result<CivilDate> {
    match (v.date, v.time, v.offset) {
        (Some(d), None, None) => Ok(CivilDate {
            year: i32::from(d.year),
            month: u32::from(d.month),
            day: u32::from(d.day),
        }),
        _ => Err(Error::data(
            source,
            line,
            format!("{key} = {v}: give a date only, e.g. {key} = 2025-03-14"),
        )),
    }
}

/// The passes or the date of one measurement, and the line it is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum When {
    Passes(u64),
    Date(CivilDate),
}

/// Reads one entry's `wheelset_passes` or `date` (exactly one of them).
pub fn when_of(
    text: &str,
    source: &Path,
    entry_line: u64,
    passes: Option<&Spanned<i64>>,
    date: Option<&Spanned<Datetime>>,
) -> Result<(When, u64)> {
    let line = |span: std::ops::Range<usize>| super::campaign::line_of(text, span.start);
    match (passes, date) {
        (Some(p), None) => {
            let l = line(p.span());
            let n = *p.get_ref();
            if n < 0 {
                return Err(Error::data(
                    source,
                    l,
                    format!("wheelset_passes must be ≥ 0, got {n}"),
                ));
            }
            Ok((When::Passes(n as u64), l))
        }
        (None, Some(d)) => {
            let l = line(d.span());
            Ok((When::Date(civil_date(source, l, "date", d.get_ref())?), l))
        }
        (Some(_), Some(_)) => Err(Error::data(
            source,
            entry_line,
            "give wheelset_passes or date, not both",
        )),
        (None, None) => Err(Error::data(
            source,
            entry_line,
            "missing wheelset_passes (or date)",
        )),
    }
}

/// Checks that the entries do not mix dates and passes, that dates are strictly
/// increasing and none lies before `grinding` (the ordering of passes is the
/// readers' own check). Returns the dates' start: the grinding date or the first.
pub fn check_dates(
    source: &Path,
    entries: &[(When, u64)],
    grinding: Option<(CivilDate, u64)>,
) -> Result<Option<CivilDate>> {
    let Some(&(first, first_line)) = entries.first() else {
        return Ok(None);
    };
    let dated = matches!(first, When::Date(_));
    let mut prev: Option<(CivilDate, u64)> = None;
    for &(w, l) in entries {
        match (w, dated) {
            (When::Date(d), true) => {
                if let Some((p, pl)) = prev {
                    if d <= p {
                        return Err(Error::data(
                            source,
                            l,
                            format!("dates must be strictly increasing: {d} after {p} (line {pl})"),
                        ));
                    }
                }
                if let Some((g, gl)) = grinding {
                    if d < g {
                        return Err(Error::data(
                            source,
                            l,
                            format!("date {d} is before the grinding date {g} (line {gl})"),
                        ));
                    }
                }
                prev = Some((d, l));
            }
            (When::Passes(_), true) | (When::Date(_), false) => {
                let (this, other) = if dated {
                    ("wheelset_passes", "a date")
                } else {
                    ("a date", "wheelset_passes")
                };
                return Err(Error::data(
                    source,
                    l,
                    format!(
                        "gives {this} where line {first_line} gives {other}: a campaign gives dates or passes, not both"
                    ),
                ));
            }
            (When::Passes(_), false) => {}
        }
    }
    if !dated {
        if let Some((_, gl)) = grinding {
            return Err(Error::data(
                source,
                gl,
                "grinding_date needs the measurements' dates (they give wheelset_passes)",
            ));
        }
        return Ok(None);
    }
    Ok(grinding.map(|g| g.0).or(match first {
        When::Date(d) => Some(d),
        When::Passes(_) => None,
    }))
}

/// Wheelset passes from `start` to `date` at `per_year` passes a year (rounded to
/// the nearest pass).
pub fn passes_at(start: CivilDate, date: CivilDate, per_year: f64) -> u64 {
    let days = (date.days() - start.days()) as f64;
    (per_year * days / DAYS_PER_YEAR).round().max(0.0) as u64
}

/// A campaign's measurement that may give its date instead of its passes.
pub trait DatedMeasurement {
    fn date(&self) -> Option<CivilDate>;
    fn set_wheelset_passes(&mut self, passes: u64);
}

/// Sets the passes of a campaign by date's `measurements` (every one dated: mixing
/// is refused when the file is read), counted from `start` at `per_year`.
pub fn count_passes<M: DatedMeasurement>(
    source: &Path,
    start: CivilDate,
    measurements: &mut [M],
    per_year: Option<f64>,
) -> Result<()> {
    let dates: Vec<CivilDate> = measurements.iter().filter_map(M::date).collect();
    let passes = passes_from_dates(source, start, &dates, per_year)?;
    for (m, n) in measurements.iter_mut().zip(passes) {
        m.set_wheelset_passes(n);
    }
    Ok(())
}

/// The passes of dated measurements with the site's traffic; errors name `source`.
pub fn passes_from_dates(
    source: &Path,
    start: CivilDate,
    dates: &[CivilDate],
    per_year: Option<f64>,
) -> Result<Vec<u64>> {
    let file = source.display().to_string();
    let n = per_year.ok_or_else(|| Error::Parse {
        file: file.clone(),
        message: "measurements by date need the site's traffic.wheelset_passes_per_year to count the passes".into(),
    })?;
    if !(n.is_finite() && n > 0.0) {
        return Err(Error::Parse {
            file,
            message: format!("wheelset_passes_per_year {} must be > 0", short(n)),
        });
    }
    let passes: Vec<u64> = dates.iter().map(|&d| passes_at(start, d, n)).collect();
    if let Some(w) = passes.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::Parse {
            file,
            message: format!(
                "{} and {} give the same number of passes ({}) at {} passes a year",
                dates[w],
                dates[w + 1],
                passes[w],
                short(n)
            ),
        });
    }
    Ok(passes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(year: i32, month: u32, day: u32) -> CivilDate {
        CivilDate { year, month, day }
    }

    #[test]
    fn days_from_civil_against_known_dates() {
        // 1970-01-01 is day 0; 2000-03-01 is day 11017 (2000 a leap year: 30 years
        // of 365 days + 7 leap days, + Jan 31 + Feb 29); a leap day counts.
        assert_eq!(d(1970, 1, 1).days(), 0);
        assert_eq!(d(2000, 3, 1).days(), 30 * 365 + 7 + 31 + 29);
        assert_eq!(d(2024, 3, 1).days() - d(2024, 2, 28).days(), 2);
        assert_eq!(d(2023, 3, 1).days() - d(2023, 2, 28).days(), 1);
        assert_eq!(d(1969, 12, 31).days(), -1);
        // 400 Gregorian years are 146,097 days.
        assert_eq!(d(2400, 1, 1).days() - d(2000, 1, 1).days(), 146_097);
    }

    #[test]
    fn passes_count_days_over_the_mean_year() {
        // 365.25 days at 353,000 a year: exactly 353,000 passes.
        let g = d(2024, 1, 1);
        assert_eq!(passes_at(g, d(2024, 12, 31), 365.25), 365);
        assert_eq!(passes_at(g, g, 353_000.0), 0);
        assert_eq!(
            passes_at(d(2023, 1, 1), d(2027, 1, 1), 353_000.0),
            4 * 353_000
        );
    }
}
