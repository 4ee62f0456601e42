//! Numbers for people: the one formatter of tables, messages, tick labels and written
//! TOML. Significant digits, trailing zeros dropped, counts as integers, never `-0`,
//! and a value the user gave printed as the user wrote it (its shortest round-trip
//! text, so `100` stays `100`, `2.4e-6` stays `2.4e-6`).

/// Plain notation for 1e-3 ≤ |v| < 1e6, scientific (`2.4417e-6`) outside.
const PLAIN: std::ops::Range<i32> = -3..6;

/// `v` rounded to `digits` significant digits (≥ 1). Zero, infinities and NaN are
/// returned unchanged. Used before writing a computed value a person will read back
/// (a tuned `damping_ratio = 0.013999999999999993` becomes 0.014).
pub fn round_sig(v: f64, digits: usize) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    // The decimal text rounds correctly (no pow10 round-off); parsing it back gives
    // the nearest float to the rounded decimal.
    format!("{:.*e}", digits.max(1) - 1, v).parse().unwrap_or(v)
}

/// `v` with `digits` significant digits, trailing zeros dropped: `8.6348e-6`,
/// `100.08`, `54.7`, `0`. A negative value that rounds to zero, and `-0`, print `0`.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return non_finite(v);
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let e_form = format!("{:.*e}", digits - 1, v);
    let (mantissa, exponent) = e_form.split_once('e').unwrap_or((&e_form, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    if PLAIN.contains(&exponent) {
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        trim_zeros(&format!("{v:.decimals$}"))
    } else {
        format!("{}e{exponent}", trim_zeros(mantissa))
    }
}

/// A value the user gave, after a unit round trip (µm → m → µm gives
/// 99.99999999999999 for 100): rounded to 15 significant digits, more than a typed
/// value has and fewer than the 17 that show the last-bit artefact.
pub fn user_value(v: f64) -> f64 {
    round_sig(v, 15)
}

/// A count (passes, points, samples): the nearest integer, `25874`, `265000`.
pub fn count(v: f64) -> String {
    if !v.is_finite() {
        return non_finite(v);
    }
    let r = v.round();
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r:.0}")
    }
}

/// The shortest text that reads back as exactly `v`, as people write it: `100`,
/// `2.4e-6`, `0.014`, `353000`. For values a user gave, and for TOML (where it is a
/// float literal: see [`toml_float`]).
pub fn exact(v: f64) -> String {
    if !v.is_finite() {
        return non_finite(v);
    }
    if v == 0.0 {
        return "0".into();
    }
    let e_form = format!("{v:e}");
    let (mantissa, exponent) = e_form.split_once('e').unwrap_or((&e_form, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    // The same limits as `sig`: a 10-digit stiffness reads better as 2.739e9.
    if PLAIN.contains(&exponent) {
        format!("{v}")
    } else {
        format!("{mantissa}e{exponent}")
    }
}

/// A float as a TOML literal: [`exact`], with `.0` on integral plain values so the
/// literal stays a float (`242.0`, `2.4e-6`, `1.2131e10`).
pub fn toml_float(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let s = exact(v);
    if s.contains(['.', 'e']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// Rewrites every float literal of a TOML text (`key = 0.0000024416`, array elements
/// `380.0,`) with [`toml_float`]; strings, integers and everything else are kept.
pub fn tidy_toml_floats(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        out.push_str(&tidy_line(line));
        out.push('\n');
    }
    out
}

fn tidy_line(line: &str) -> String {
    // `key = value` or a bare array element; the value ends the line, maybe with ','.
    let (head, value) = match line.find(" = ") {
        Some(i) => line.split_at(i + 3),
        None => line.split_at(line.len() - line.trim_start().len()),
    };
    let (number, tail) = match value.strip_suffix(',') {
        Some(n) => (n, ","),
        None => (value, ""),
    };
    let is_float_literal = number.contains(['.', 'e', 'E'])
        && number
            .chars()
            .all(|c| c.is_ascii_digit() || "+-.eE_".contains(c));
    match number.replace('_', "").parse::<f64>() {
        Ok(v) if is_float_literal && v.is_finite() => format!("{head}{}{tail}", toml_float(v)),
        _ => line.to_string(),
    }
}

fn trim_zeros(s: &str) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

fn non_finite(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

/// Parses a whole number within `[min, max]` given on a command line: integer text
/// exactly, or any float syntax (`2.65e5`, `1e3`) that denotes a whole number (below
/// 2^53, where an f64 still holds every integer). The message names the value.
pub fn parse_count(text: &str, min: u64, max: u64) -> Result<u64, String> {
    use crate::error::excerpt;
    let t = text.trim();
    let value = match t.parse::<u64>() {
        Ok(v) => v,
        Err(_) => {
            let v: f64 = t
                .parse()
                .map_err(|_| format!("\"{}\" is not a number", excerpt(t)))?;
            if !(v.is_finite() && v >= 0.0 && v.fract() == 0.0) {
                return Err(format!(
                    "must be a whole number in [{min}, {max}], got {}",
                    excerpt(t)
                ));
            }
            if v >= 9_007_199_254_740_992.0 {
                return Err(format!("must be at most {max}, got {}", excerpt(t)));
            }
            v as u64
        }
    };
    if !(min..=max).contains(&value) {
        return Err(format!("must be in [{min}, {max}], got {value}"));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_without_artefacts() {
        assert_eq!(sig(8.634831028313972e-6, 5), "8.6348e-6");
        assert_eq!(sig(100.07643068426009, 5), "100.08");
        assert_eq!(sig(54.7, 5), "54.7");
        assert_eq!(sig(99.99999999999999, 5), "100");
        assert_eq!(sig(-0.0, 5), "0");
        assert_eq!(sig(-1e-17, 5), "-1e-17");
        assert_eq!(sig(-14780.339267, 5), "-14780");
        assert_eq!(sig(0.0013999999, 3), "0.0014");
        assert_eq!(sig(2.4e-6, 5), "2.4e-6");
        assert_eq!(sig(1.5e6, 4), "1.5e6");
        // 999999.6 rounds up into the next decade: scientific, not "1000000".
        assert_eq!(sig(999_999.6, 5), "1e6");
        assert_eq!(sig(f64::NAN, 5), "NaN");
    }

    #[test]
    fn counts_are_integers() {
        assert_eq!(count(25874.0), "25874");
        assert_eq!(count(265000.0), "265000");
        assert_eq!(count(320_690.4), "320690");
        assert_eq!(count(-0.2), "0");
    }

    #[test]
    fn rounding_keeps_what_people_wrote() {
        assert_eq!(round_sig(0.013999999999999993, 5), 0.014);
        assert_eq!(round_sig(2.4416640301134597e-6, 5), 2.4417e-6);
        assert_eq!(user_value(100.0 * 1e-6 * 1e6), 100.0);
        assert_eq!(user_value(0.3 * 1e-3 * 1e3), 0.3);
        assert_eq!(exact(0.014), "0.014");
        assert_eq!(exact(100.0), "100");
        assert_eq!(exact(2.4e-6), "2.4e-6");
        assert_eq!(toml_float(242.0), "242.0");
        assert_eq!(toml_float(2.4417e-6), "2.4417e-6");
        assert_eq!(toml_float(12131000000.0), "1.2131e10");
    }

    #[test]
    fn toml_floats_are_tidied_and_read_back() {
        let text = "name = \"a 0.5 b\"\n[model]\nkb = 0.0000024416\nn = 3\n\
                    damping_ratio = 0.014\nxs = [\n    2739000000.0,\n    -0.25,\n]\n";
        let tidy = tidy_toml_floats(text);
        assert!(tidy.contains("kb = 2.4416e-6"), "{tidy}");
        assert!(tidy.contains("n = 3\n"), "{tidy}");
        assert!(tidy.contains("    2.739e9,"), "{tidy}");
        assert!(tidy.contains("name = \"a 0.5 b\""), "{tidy}");
        let a: toml::Value = toml::from_str(text).unwrap();
        let b: toml::Value = toml::from_str(&tidy).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn counts_accept_float_syntax_within_bounds() {
        assert_eq!(parse_count("2.65e5", 1, 1_000_000), Ok(265_000));
        assert_eq!(
            parse_count("18446744073709551615", 0, u64::MAX),
            Ok(u64::MAX)
        );
        assert_eq!(parse_count(" 40 ", 2, 100), Ok(40));
        for bad in ["0", "1e9", "-5", "2.5", "nan", "inf", "x", "1e300"] {
            assert!(parse_count(bad, 1, 1_000_000).is_err(), "{bad}");
        }
    }
}
