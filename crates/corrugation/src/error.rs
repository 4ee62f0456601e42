//! Typed errors of the library. Every variant names what the user has to fix: the
//! file and line, or the key of the site file.

use std::path::Path;

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// Errors of the corrugation library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written. The OS error is part of the message
    /// (not a `source`, so that error chains do not print it twice).
    #[error("{path}: {cause}")]
    Io { path: String, cause: std::io::Error },
    /// A file could not be parsed (syntax, unknown or missing keys).
    #[error("{file}: {message}")]
    Parse { file: String, message: String },
    /// A row of a data file is invalid.
    #[error("{file}:{line}: {message}")]
    Data {
        file: String,
        line: u64,
        message: String,
    },
    /// A parameter is outside its physical range; `key` is its site-file or CLI name.
    #[error("invalid `{key}`: {message}")]
    InvalidParameter { key: String, message: String },
    /// A numerical procedure failed (no convergence, empty range).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A long computation was stopped by its caller (Ctrl-C, a progress hook).
    #[error("cancelled")]
    Cancelled,
    /// A request that cannot be carried out as given (an option combination, the
    /// state of an output folder, a result that is not a finite number); the message
    /// says what to change.
    #[error("{0}")]
    Request(String),
}

impl Error {
    /// An I/O error for `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.display().to_string(),
            cause: source,
        }
    }

    /// A parameter error for `key`.
    pub fn param(key: impl Into<String>, message: impl Into<String>) -> Self {
        Error::InvalidParameter {
            key: key.into(),
            message: message.into(),
        }
    }

    /// A data error at `file:line`.
    pub fn data(file: &Path, line: u64, message: impl Into<String>) -> Self {
        Error::Data {
            file: file.display().to_string(),
            line,
            message: message.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(key: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::param(
            key,
            format!("must be finite and > 0, got {}", short(value)),
        ))
    }
}

/// Checks that `value` is finite.
pub fn require_finite(key: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::param(
            key,
            format!("must be finite, got {}", short(value)),
        ))
    }
}

/// Checks that `value` is finite and inside `[lo, hi]`.
pub fn require_in_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::param(
            key,
            format!(
                "must be in [{}, {}], got {}",
                short(lo),
                short(hi),
                short(value)
            ),
        ))
    }
}

/// A number for a message: at most 5 significant digits, exponent form outside
/// [1e-4, 1e6) (Rust's `{}` prints 1e300 with 301 digits).
pub fn short(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let exp = v.abs().log10().floor();
    if (-4.0..6.0).contains(&exp) {
        let decimals = (4.0 - exp).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.4e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// At most `EXCERPT_CHARS` characters of file content for a message, with control
/// characters escaped: an error must not echo a whole line of an arbitrary file.
pub fn excerpt(text: &str) -> String {
    let mut out: String = text
        .chars()
        .take(EXCERPT_CHARS)
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect();
    if text.chars().count() > EXCERPT_CHARS {
        out.push('…');
    }
    out
}

/// Longest excerpt of file content quoted in an error message.
pub const EXCERPT_CHARS: usize = 24;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_have_few_digits() {
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(-6.25e-4), "-0.000625");
        assert_eq!(short(0.1 + 0.2), "0.3");
        assert_eq!(short(123456.0), "123456");
        assert_eq!(short(1234567.0), "1.2346e6");
        assert_eq!(short(62.784), "62.784");
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(f64::NAN), "NaN");
        assert!(short(f64::MAX).len() < 12);
    }

    #[test]
    fn excerpts_are_short_and_escaped() {
        let e = excerpt("root:x:0:0:root:/root:/bin/bash\tmore");
        assert!(
            e.chars().count() <= EXCERPT_CHARS + 1 && e.ends_with('…'),
            "{e}"
        );
        assert_eq!(excerpt("a\u{1b}[31m"), "a\\u{1b}[31m");
        assert_eq!(excerpt("60"), "60");
    }
}
