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
            format!("must be finite and > 0, got {value}"),
        ))
    }
}

/// Checks that `value` is finite.
pub fn require_finite(key: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::param(key, format!("must be finite, got {value}")))
    }
}

/// Checks that `value` is finite and inside `[lo, hi]`.
pub fn require_in_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::param(
            key,
            format!("must be in [{lo}, {hi}], got {value}"),
        ))
    }
}
