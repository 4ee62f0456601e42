//! Receptance reader and writer: CSV `frequency_hz,real_m_per_n,imag_m_per_n`
//! (DESIGN.md), strictly increasing positive frequencies, finite values.

use super::{column_index, csv_reader, csv_reader_from, parse_field};
use crate::dynamics::MeasuredReceptance;
use crate::error::{Error, Result};
use num_complex::Complex64;
use std::path::Path;

/// Reads a receptance CSV; errors name the file and line.
pub fn read_receptance(path: &Path) -> Result<MeasuredReceptance> {
    read_rows(csv_reader(path)?, path)
}

/// Reads receptance CSV text from any reader; `path` names it in errors.
pub fn read_receptance_from<R: std::io::Read>(
    reader: R,
    path: &Path,
) -> Result<MeasuredReceptance> {
    read_rows(csv_reader_from(reader), path)
}

fn read_rows<R: std::io::Read>(mut rdr: csv::Reader<R>, path: &Path) -> Result<MeasuredReceptance> {
    let cf = column_index(&mut rdr, path, "frequency_hz")?;
    let cr = column_index(&mut rdr, path, "real_m_per_n")?;
    let ci = column_index(&mut rdr, path, "imag_m_per_n")?;
    let (mut freq, mut values) = (Vec::new(), Vec::new());
    let mut record = csv::StringRecord::new();
    loop {
        if !super::next_record(&mut rdr, &mut record, path)? {
            break;
        }
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        let f = parse_field(&record, cf, "frequency_hz", path)?;
        if f <= 0.0 {
            return Err(Error::data(
                path,
                line,
                format!("frequency_hz must be > 0, got {f}"),
            ));
        }
        if let Some(&prev) = freq.last() {
            if f <= prev {
                return Err(Error::data(
                    path,
                    line,
                    format!("frequency_hz must increase strictly ({prev} then {f})"),
                ));
            }
        }
        let re = parse_field(&record, cr, "real_m_per_n", path)?;
        let im = parse_field(&record, ci, "imag_m_per_n", path)?;
        freq.push(f);
        values.push(Complex64::new(re, im));
    }
    if freq.len() < 2 {
        return Err(Error::data(
            path,
            1,
            format!("needs at least two rows, found {}", freq.len()),
        ));
    }
    MeasuredReceptance::new(freq, values, &path.display().to_string())
}

/// The receptance as CSV text, with `comment` lines (`# …`) first.
pub fn receptance_csv(data: &MeasuredReceptance, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        s.push_str(&format!("# {line}\n"));
    }
    s.push_str("frequency_hz,real_m_per_n,imag_m_per_n\n");
    for (f, r) in data.frequency_hz.iter().zip(&data.receptance_m_per_n) {
        s.push_str(&format!("{f},{:.9e},{:.9e}\n", r.re, r.im));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_file(name: &str, text: &str) -> std::path::PathBuf {
        crate::io::test_file("recept", name, text)
    }

    #[test]
    fn reads_round_trip_and_rejects() {
        let h = "frequency_hz,real_m_per_n,imag_m_per_n\n";
        let ok = with_file("ok.csv", &format!("# c\n{h}10,1e-9,-2e-9\n20,3e-9,-1e-9\n"));
        let r = read_receptance(&ok).unwrap();
        assert_eq!(r.receptance_m_per_n[1], Complex64::new(3e-9, -1e-9));
        let again = with_file("again.csv", &receptance_csv(&r, "x"));
        assert_eq!(read_receptance(&again).unwrap(), r);
        for (name, text, needle) in [
            ("zero.csv", format!("{h}0,1e-9,0\n10,1e-9,0\n"), ":2:"),
            (
                "neg.csv",
                format!("{h}10,1e-9,0\n-5,1e-9,0\n"),
                "must be > 0",
            ),
            ("nan.csv", format!("{h}10,1e-9,0\n20,NaN,0\n"), ":3:"),
            (
                "order.csv",
                format!("{h}10,1e-9,0\n10,1e-9,0\n"),
                "increase",
            ),
            (
                "col.csv",
                "frequency_hz,real\n1,2\n".to_string(),
                "real_m_per_n",
            ),
            ("one.csv", format!("{h}10,1e-9,0\n"), "at least two"),
        ] {
            let e = read_receptance(&with_file(name, &text))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle) && e.contains(name), "{name}: {e}");
        }
    }
}
