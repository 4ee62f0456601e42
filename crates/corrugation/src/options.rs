//! Option groups at the user boundary, in the units the user gives (units in every
//! name), converted to SI and validated here. With the feature `clap` they are clap
//! argument groups: the CLI flattens them, so a flag, its help and its default are
//! defined once, beside the workflow that uses them.

use crate::growth::WavelengthRange;
use crate::Result;

/// The wavelength range searched for the maximum of G(λ) (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct WavelengthRangeMm {
    /// Shortest wavelength searched (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 10.0))]
    pub min_wavelength_mm: f64,
    /// Longest wavelength searched (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1000.0))]
    pub max_wavelength_mm: f64,
}

impl Default for WavelengthRangeMm {
    fn default() -> Self {
        WavelengthRangeMm {
            min_wavelength_mm: 10.0,
            max_wavelength_mm: 1000.0,
        }
    }
}

impl WavelengthRangeMm {
    /// The range in metres, validated ([`WavelengthRange::new`]).
    pub fn range(&self) -> Result<WavelengthRange> {
        WavelengthRange::new(self.min_wavelength_mm * 1e-3, self.max_wavelength_mm * 1e-3)
    }
}

/// [`crate::format::parse_count`] as an argument parser: a whole number in
/// `[MIN, MAX]` (`--points 0`, `--points 1e9`, `--passes -5` get the tool's messages).
pub fn count_u64<const MIN: u64, const MAX: u64>(text: &str) -> std::result::Result<u64, String> {
    crate::format::parse_count(text, MIN, MAX)
}

/// [`count_u64`] for `usize` options.
pub fn count_usize<const MIN: u64, const MAX: u64>(
    text: &str,
) -> std::result::Result<usize, String> {
    count_u64::<MIN, MAX>(text).and_then(|v| usize::try_from(v).map_err(|e| e.to_string()))
}

/// A value among a library type's names ([`crate::named::Named`]), parsed by its
/// `FromStr`: the possible values show in `--help` and in the error for another one.
#[cfg(feature = "clap")]
pub fn choice<T>() -> impl clap::builder::TypedValueParser<Value = T>
where
    T: crate::named::Named + std::str::FromStr<Err = crate::Error>,
    T: Clone + Send + Sync + 'static,
{
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(T::NAMES).try_map(|s| s.parse::<T>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_range_in_mm_is_the_default_range_in_metres() {
        // The CLI's defaults (10 mm, 1000 mm) are the library's default search range,
        // to the one rounding of the product mm × 1e-3.
        let (mm, m) = (
            WavelengthRangeMm::default().range().unwrap(),
            WavelengthRange::default(),
        );
        assert!((mm.min_m - m.min_m).abs() <= 1e-15 * m.min_m);
        assert!((mm.max_m - m.max_m).abs() <= 1e-15 * m.max_m);
    }

    #[test]
    fn an_inverted_range_is_refused() {
        let r = WavelengthRangeMm {
            min_wavelength_mm: 100.0,
            max_wavelength_mm: 10.0,
        };
        assert!(r.range().is_err());
    }

    #[test]
    fn counts_take_float_syntax_and_refuse_out_of_range() {
        assert_eq!(count_usize::<2, 100>("1e1"), Ok(10));
        assert!(count_u64::<1, 10>("0").is_err());
        assert!(count_u64::<1, 10>("11").is_err());
    }
}
