//! The last guard before a CSV output reaches the disk: no cell of a number column
//! may hold NaN or an infinity. Every writer funnels through [`super::atomic_write`],
//! which calls [`first_non_finite`] for `.csv` paths, so a writer added later
//! cannot leak a NaN either (issue: "no NaN in outputs").
//!
//! A column is a number column when every non-empty cell in it parses as a float;
//! a column with any other text in it (site names, strategy labels) is text, so a
//! site called "nan" beside sites called "s1", "s2" is kept as it is.

/// Columns where `inf` is a documented value, "never": the limit is not reached
/// when Gr ≤ 0 (screen's results.csv, docs/screen.md). NaN and `-inf` are refused
/// there too.
pub const NEVER_COLUMNS: &[&str] = &["grind_interval_years", "time_to_limit_years"];

/// A non-finite number found in a CSV text: its 1-based line, the column's header
/// and the cell as written.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFiniteCell {
    pub line: u64,
    pub column: String,
    pub cell: String,
}

impl std::fmt::Display for NonFiniteCell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}, column `{}` is not a finite number ({})",
            self.line, self.column, self.cell
        )
    }
}

/// The first non-finite number in a number column of `bytes` (a CSV text with one
/// header row; `#` lines are comments), or `None`. Text that is not CSV (not UTF-8,
/// ragged) is left to its writer: the guard only looks for numbers.
pub fn first_non_finite(bytes: &[u8]) -> Option<NonFiniteCell> {
    // Written numbers are digits, signs, '.', 'e' and 'E': a NaN or an infinity
    // needs an 'n' or an 'N' ("NaN", "inf"). Most outputs (profiles, curves) have
    // none below the header, and are passed without parsing.
    if !body(bytes).iter().any(|&b| b == b'n' || b == b'N') {
        return None;
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    // Comments are skipped here, not by the reader, whose line count would then
    // leave them out; the first other row is the header.
    let mut rows = reader
        .records()
        .map_while(|r| r.ok())
        .filter(|r| !r.get(0).is_some_and(|c| c.starts_with('#')));
    let headers = rows.next()?;
    let mut text_column = vec![false; headers.len()];
    let mut first_bad: Vec<Option<(u64, String)>> = vec![None; headers.len()];
    for record in rows {
        let line = record.position().map_or(0, |p| p.line());
        for (i, cell) in record.iter().enumerate().take(headers.len()) {
            let cell = cell.trim();
            if cell.is_empty() || text_column[i] {
                continue;
            }
            let never = |v: f64| v == f64::INFINITY && NEVER_COLUMNS.contains(&&headers[i]);
            match cell.parse::<f64>() {
                Ok(v) if !v.is_finite() && !never(v) && first_bad[i].is_none() => {
                    first_bad[i] = Some((line, cell.to_string()))
                }
                Ok(_) => {}
                Err(_) => text_column[i] = true,
            }
        }
    }
    let (i, (line, cell)) = first_bad
        .into_iter()
        .enumerate()
        .filter(|(i, _)| !text_column[*i])
        .filter_map(|(i, bad)| bad.map(|b| (i, b)))
        .min_by_key(|(_, (line, _))| *line)?;
    Some(NonFiniteCell {
        line,
        column: headers[i].to_string(),
        cell,
    })
}

/// The bytes after the leading comment lines and the header line.
fn body(bytes: &[u8]) -> &[u8] {
    let mut rest = bytes;
    while let Some(end) = rest.iter().position(|&b| b == b'\n') {
        let line = &rest[..end];
        rest = &rest[end + 1..];
        if !line.starts_with(b"#") {
            return rest;
        }
    }
    &[]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_or_an_infinity_in_a_number_column_is_found_with_its_line_and_column() {
        let text =
            "# made by, a test\ndistance_m,height_um\n0.0,1.5\n# a comment\n0.001,NaN\n0.002,inf\n";
        let bad = first_non_finite(text.as_bytes()).unwrap();
        assert_eq!(
            bad,
            NonFiniteCell {
                line: 5,
                column: "height_um".into(),
                cell: "NaN".into()
            }
        );
        let neg = first_non_finite(b"a,b\n1,2\n-inf,3\n").unwrap();
        assert_eq!((neg.line, neg.column.as_str()), (3, "a"));
        assert!(first_non_finite(b"a\n1e308\n-2.5E-3\n").is_none());
    }

    #[test]
    fn text_columns_may_say_nan_and_number_columns_elsewhere_are_still_checked() {
        // "nan" and "inf" are site names here: the column holds other text.
        let text = "site_id,growth_rate\ns1,1e-5\nnan,2e-5\ninf,3e-5\n";
        assert!(first_non_finite(text.as_bytes()).is_none());
        let quoted = "label,value\n\"a, b\",1\nNaN,2\n";
        assert!(first_non_finite(quoted.as_bytes()).is_none());
        let mixed = "site_id,growth_rate\ns1,1e-5\nnan,NaN\n";
        let bad = first_non_finite(mixed.as_bytes()).unwrap();
        assert_eq!((bad.line, bad.column.as_str()), (3, "growth_rate"));
    }

    #[test]
    fn inf_means_never_in_the_documented_columns_only() {
        let ok = "site_id,time_to_limit_years,grind_interval_years\ns1,2.5,2.5\ns2,inf,inf\n";
        assert!(first_non_finite(ok.as_bytes()).is_none());
        let nan = "site_id,time_to_limit_years\ns1,NaN\n";
        assert_eq!(
            first_non_finite(nan.as_bytes()).unwrap().column,
            "time_to_limit_years"
        );
        let minus = "site_id,time_to_limit_years\ns1,-inf\n";
        assert!(first_non_finite(minus.as_bytes()).is_some());
        let other = "site_id,growth_rate\ns1,inf\n";
        assert!(first_non_finite(other.as_bytes()).is_some());
    }

    #[test]
    fn headers_alone_and_empty_cells_pass() {
        assert!(first_non_finite(b"").is_none());
        assert!(first_non_finite(b"nan,inf").is_none());
        assert!(first_non_finite(b"nan,inf\n").is_none());
        assert!(first_non_finite(b"a,b\n,1\n2,\n").is_none());
    }
}
