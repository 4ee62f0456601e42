//! Rail-profile reader: CSV `distance_m,height_um`, uniformly spaced, increasing.
//!
//! Spacing check: every step must equal the mean step within 1 % of it (trolley
//! encoders quantise position; a larger jitter means a dropped or duplicated sample,
//! which would smear the spectrum). Streaming: one pass, values only.

use super::{column_index, csv_reader, csv_reader_from, fixed, parse_field_in, Source};
use crate::error::{short, Error, Result};
use std::path::Path;

/// Plausible `height_um` (µm): ±1 m. Corrugation is tens of µm and a trolley's
/// baseline offset some mm; 1e200 µm would overflow the squares of the spectrum.
pub const HEIGHT_RANGE_UM: (f64, f64) = (-1e6, 1e6);
/// Plausible `distance_m` (m): ±10,000 km.
pub const DISTANCE_RANGE_M: (f64, f64) = (-1e7, 1e7);

/// Relative tolerance on the sample spacing.
pub const SPACING_TOLERANCE: f64 = 0.01;

/// A uniformly sampled rail profile (SI: metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Position of the first sample (m).
    pub start_m: f64,
    /// Sample spacing (m).
    pub spacing_m: f64,
    /// Heights (m).
    pub heights_m: Vec<f64>,
}

impl Profile {
    /// A profile from heights in metres at uniform spacing.
    pub fn new(start_m: f64, spacing_m: f64, heights_m: Vec<f64>) -> Result<Self> {
        crate::error::require_positive("spacing_m", spacing_m)?;
        if heights_m.len() < 2 {
            return Err(Error::param("profile", "needs at least two samples"));
        }
        if let Some(i) = heights_m.iter().position(|h| !h.is_finite()) {
            return Err(Error::param("profile", format!("sample {i} is not finite")));
        }
        Ok(Profile {
            start_m,
            spacing_m,
            heights_m,
        })
    }

    /// Record length (m), n·Δx.
    pub fn length_m(&self) -> f64 {
        self.heights_m.len() as f64 * self.spacing_m
    }

    /// Distance of sample `i` (m).
    pub fn distance_m(&self, i: usize) -> f64 {
        self.start_m + i as f64 * self.spacing_m
    }

    /// CSV text `distance_m,height_um`.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.heights_m.len() * 24 + 32);
        s.push_str("distance_m,height_um\n");
        for (i, h) in self.heights_m.iter().enumerate() {
            fixed::push_fixed(&mut s, self.distance_m(i), 6);
            s.push(',');
            fixed::push_fixed(&mut s, h * 1e6, 6);
            s.push('\n');
        }
        s
    }
}

/// Reads a profile CSV; errors name the file and line.
pub fn read_profile(path: &Path) -> Result<Profile> {
    read_rows(csv_reader(path)?, &Source::file(path))
}

/// Reads profile CSV text from any reader; `path` names it in errors.
pub fn read_profile_from(bytes: &[u8], path: &Path) -> Result<Profile> {
    read_rows(csv_reader_from(bytes), &Source::bytes(path, bytes))
}

/// One streaming pass over the rows: values only, checks as they come.
fn read_rows<R: std::io::Read>(mut rdr: csv::Reader<R>, src: &Source) -> Result<Profile> {
    let dcol = column_index(&mut rdr, src, "distance_m")?;
    let hcol = column_index(&mut rdr, src, "height_um")?;
    let mut record = csv::StringRecord::new();
    let mut heights = Vec::new();
    let (mut first, mut prev) = (f64::NAN, f64::NAN);
    let mut first_step = f64::NAN;
    loop {
        if !super::next_record(&mut rdr, &mut record, src)? {
            break;
        }
        let d = parse_field_in(&record, dcol, "distance_m", src, DISTANCE_RANGE_M)?;
        let h = parse_field_in(&record, hcol, "height_um", src, HEIGHT_RANGE_UM)?;
        if heights.is_empty() {
            first = d;
        } else {
            if d <= prev {
                return Err(src.error_at(
                    &record,
                    format!(
                        "distance_m must increase: {} after {}",
                        short(d),
                        short(prev)
                    ),
                ));
            }
            let step = d - prev;
            if first_step.is_nan() {
                first_step = step;
            }
            // Compare to the spacing implied by the first and current sample, which
            // is robust to rounding of individual distances in the file.
            let mean_step = (d - first) / heights.len() as f64;
            if (step - mean_step).abs() > SPACING_TOLERANCE * mean_step
                || (step - first_step).abs() > SPACING_TOLERANCE * first_step + 1e-9
            {
                return Err(src.error_at(
                    &record,
                    format!(
                        "non-uniform spacing: step {} m, expected {} m (±{} %)",
                        short(step),
                        short(mean_step),
                        SPACING_TOLERANCE * 100.0
                    ),
                ));
            }
        }
        prev = d;
        heights.push(h * 1e-6);
    }
    if heights.len() < 2 {
        return Err(src.header_error(format!(
            "needs at least two samples, found {}",
            heights.len()
        )));
    }
    let spacing = (prev - first) / (heights.len() - 1) as f64;
    Profile::new(first, spacing, heights)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_file(name: &str, text: &str) -> std::path::PathBuf {
        crate::io::test_file("profile", name, text)
    }

    #[test]
    fn round_trip_and_errors() {
        let p = Profile::new(0.0, 0.001, vec![1e-6, -2e-6, 3e-6]).unwrap();
        let f = with_file("rt.csv", &p.to_csv());
        let q = read_profile(&f).unwrap();
        assert_eq!(q.heights_m.len(), 3);
        assert!((q.spacing_m - 0.001).abs() < 1e-12);
        assert!((q.heights_m[1] + 2e-6).abs() < 1e-15);
        for (name, text, needle) in [
            ("empty.csv", "", "missing column"),
            ("header.csv", "distance_m,height_um\n", "at least two"),
            (
                "col.csv",
                "distance_m,h\n0,1\n",
                "missing column `height_um`",
            ),
            ("nan.csv", "distance_m,height_um\n0,1\n0.001,nan\n", ":3:"),
            (
                "text.csv",
                "distance_m,height_um\n0,1\n0.001,abc\n",
                "not a number",
            ),
            (
                "dec.csv",
                "distance_m,height_um\n0,1\n0.001,1\n0.0005,1\n",
                "must increase",
            ),
            (
                "huge.csv",
                "distance_m,height_um\n0,1\n0.001,1e200\n",
                "huge.csv:3: `height_um` = 1e200 is outside the plausible range",
            ),
            (
                "gap.csv",
                "distance_m,height_um\n0,1\n0.001,1\n0.002,1\n0.004,1\n",
                "non-uniform",
            ),
        ] {
            let e = read_profile(&with_file(name, text))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle) && e.contains(name), "{name}: {e}");
        }
    }
}
