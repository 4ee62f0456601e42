//! The amplitude a time-to-limit starts from (`control`, `plan`, `screen`).
//!
//! In order of precedence: an amplitude the user gives (`--initial-amplitude-um`), a
//! campaign's fitted start, the roughness of a standard spectrum or a band level
//! (`initial_roughness`, [`crate::field::standard_spectra`]) at the site's dominant
//! wavelength, and otherwise the fixed [`DEFAULT_INITIAL_AMPLITUDE_M`]. Every report
//! says which one it used ([`InitialAmplitude::json_fields`]).

use crate::error::{short, Result};
use crate::field::InitialRoughness;
use serde_json::{json, Value};

/// The start without any other information: 5 µm after grinding.
pub const DEFAULT_INITIAL_AMPLITUDE_M: f64 = 5e-6;

/// Where a start amplitude came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartSource {
    /// Given by the user (`--initial-amplitude-um`).
    Given,
    /// A field campaign's fitted amplitude at its first measurement.
    Campaign,
    /// `initial_roughness` at `wavelength_m`; `origin` says where it was set.
    Roughness {
        roughness: InitialRoughness,
        wavelength_m: f64,
        origin: &'static str,
    },
    /// Nothing given: [`DEFAULT_INITIAL_AMPLITUDE_M`].
    Default,
}

/// A start amplitude (m) and its source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialAmplitude {
    pub amplitude_m: f64,
    pub source: StartSource,
}

/// The roughness a command uses and where it was set: the option `option` (from the
/// command line) before the site file's key `site`.
pub fn pick_roughness(
    option: Option<InitialRoughness>,
    site: Option<InitialRoughness>,
) -> Option<(InitialRoughness, &'static str)> {
    pick_roughness_named("--initial-roughness", option, site)
}

/// [`pick_roughness`] with the option's own name as its origin (the Python
/// argument `initial_roughness`).
pub fn pick_roughness_named(
    option_name: &'static str,
    option: Option<InitialRoughness>,
    site: Option<InitialRoughness>,
) -> Option<(InitialRoughness, &'static str)> {
    option
        .map(|r| (r, option_name))
        .or_else(|| site.map(|r| (r, "site file")))
}

/// The start: `given_m`, else `fitted_m`, else `roughness` at the wavelength
/// `wavelength_m()` gives (evaluated only then), else the default.
pub fn resolve(
    given_m: Option<f64>,
    fitted_m: Option<f64>,
    roughness: Option<(InitialRoughness, &'static str)>,
    wavelength_m: impl FnOnce() -> Result<f64>,
) -> Result<InitialAmplitude> {
    let (amplitude_m, source) = match (given_m, fitted_m, roughness) {
        (Some(a), _, _) => (a, StartSource::Given),
        (None, Some(a), _) => (a, StartSource::Campaign),
        (None, None, Some((roughness, origin))) => {
            let wavelength_m = wavelength_m()?;
            let a = roughness.amplitude_at(wavelength_m)?;
            let source = StartSource::Roughness {
                roughness,
                wavelength_m,
                origin,
            };
            (a, source)
        }
        (None, None, None) => (DEFAULT_INITIAL_AMPLITUDE_M, StartSource::Default),
    };
    Ok(InitialAmplitude {
        amplitude_m,
        source,
    })
}

impl InitialAmplitude {
    /// `given`, `campaign`, `initial_roughness` or `default` (JSON and CSV).
    pub fn source_name(&self) -> &'static str {
        match self.source {
            StartSource::Given => "given",
            StartSource::Campaign => "campaign",
            StartSource::Roughness { .. } => "initial_roughness",
            StartSource::Default => "default",
        }
    }

    /// The start in words: `3.2 µm (cnossos-average at 112 mm, site file)`.
    pub fn describe(&self) -> String {
        let what = match self.source {
            StartSource::Given => "given".to_string(),
            StartSource::Campaign => "campaign fit".to_string(),
            StartSource::Roughness {
                roughness,
                wavelength_m,
                origin,
            } => format!(
                "{} at {} mm, {origin}",
                roughness.describe(),
                short(wavelength_m * 1e3)
            ),
            StartSource::Default => "default".to_string(),
        };
        format!("{} µm ({what})", short(self.amplitude_m * 1e6))
    }

    /// Adds `initial_amplitude_um`, `initial_amplitude_source` and, for a roughness,
    /// `initial_roughness` and `initial_roughness_wavelength_m` to the object `v`.
    pub fn json_fields(&self, v: &mut Value) {
        v["initial_amplitude_um"] = json!(self.amplitude_m * 1e6);
        v["initial_amplitude_source"] = json!(self.source_name());
        if let StartSource::Roughness {
            roughness,
            wavelength_m,
            origin,
        } = self.source
        {
            v["initial_roughness"] = json!(roughness.describe());
            v["initial_roughness_origin"] = json!(origin);
            v["initial_roughness_wavelength_m"] = json!(wavelength_m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::StandardSpectrum;

    fn never() -> Result<f64> {
        panic!("the wavelength is needed only for a roughness")
    }

    #[test]
    fn a_given_amplitude_wins_then_the_campaign_then_the_roughness() {
        let r = Some((InitialRoughness::LevelDb(0.0), "site file"));
        let a = resolve(Some(7e-6), Some(6e-6), r, never).unwrap();
        assert_eq!((a.amplitude_m, a.source_name()), (7e-6, "given"));
        let a = resolve(None, Some(6e-6), r, never).unwrap();
        assert_eq!((a.amplitude_m, a.source_name()), (6e-6, "campaign"));
        let a = resolve(None, None, None, never).unwrap();
        assert_eq!((a.amplitude_m, a.source_name()), (5e-6, "default"));
    }

    #[test]
    fn a_level_gives_the_closed_form_amplitude() {
        // L dB re 1 µm is an rms of 10^(L/20) µm; the sinusoid carrying it has the
        // amplitude √2 times that. One pow and one product: 1e-15 relative.
        for level in [-20.0, -2.5, 0.0, 6.0, 30.0] {
            let r = Some((InitialRoughness::LevelDb(level), "--initial-roughness"));
            let a = resolve(None, None, r, || Ok(0.1)).unwrap();
            let expected = 2f64.sqrt() * 1e-6 * 10f64.powf(level / 20.0);
            assert!((a.amplitude_m / expected - 1.0).abs() < 1e-15, "{level}");
            assert_eq!(a.source_name(), "initial_roughness");
        }
    }

    #[test]
    fn a_spectrum_is_read_at_the_wavelength_and_reported() {
        // cnossos-average at 50 mm (band j = 13, the 17th of the Directive's row,
        // which starts at 2000 mm): -0.2 dB.
        let r = Some((
            InitialRoughness::Spectrum(StandardSpectrum::CnossosAverage),
            "site file",
        ));
        let a = resolve(None, None, r, || Ok(0.05)).unwrap();
        let expected = 2f64.sqrt() * 1e-6 * 10f64.powf(-0.2 / 20.0);
        assert!((a.amplitude_m / expected - 1.0).abs() < 1e-15);
        let mut v = json!({});
        a.json_fields(&mut v);
        assert_eq!(v["initial_amplitude_source"], "initial_roughness");
        assert_eq!(v["initial_roughness"], "cnossos-average");
        assert_eq!(v["initial_roughness_wavelength_m"], 0.05);
        assert!(a.describe().contains("cnossos-average at 50 mm, site file"));
        // Outside the table (ISO limit: 400 … 3.15 mm): an error, not a guess.
        let iso = Some((
            InitialRoughness::Spectrum(StandardSpectrum::Iso3095Limit),
            "site file",
        ));
        assert!(resolve(None, None, iso, || Ok(1.0)).is_err());
    }

    #[test]
    fn the_option_goes_before_the_site_file() {
        let (o, s) = (
            InitialRoughness::LevelDb(1.0),
            InitialRoughness::LevelDb(2.0),
        );
        assert_eq!(
            pick_roughness(Some(o), Some(s)),
            Some((o, "--initial-roughness"))
        );
        assert_eq!(pick_roughness(None, Some(s)), Some((s, "site file")));
        assert_eq!(pick_roughness(None, None), None);
    }
}
