//! The synthetic example data of the case-study site (examples/ at the repository
//! root), embedded in the library so that the case study runs from any directory.
//! See examples/README.md: these are **synthetic**, produced by
//! [`super::synthetic`] with its default seeds.

/// (file name, contents) of the example files, as committed in examples/.
pub const FILES: [(&str, &str); 6] = [
    (
        "campaign.toml",
        include_str!("../../../../examples/campaign.toml"),
    ),
    (
        "profile_00_months.csv",
        include_str!("../../../../examples/profile_00_months.csv"),
    ),
    (
        "profile_03_months.csv",
        include_str!("../../../../examples/profile_03_months.csv"),
    ),
    (
        "profile_06_months.csv",
        include_str!("../../../../examples/profile_06_months.csv"),
    ),
    (
        "profile_09_months.csv",
        include_str!("../../../../examples/profile_09_months.csv"),
    ),
    (
        "speeds.csv",
        include_str!("../../../../examples/speeds.csv"),
    ),
];

/// Contents of an embedded example file by name.
pub fn file(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

use super::analysis::FieldMeasurement;
use crate::error::{Error, Result};
use crate::io::{read_profile_from, read_speed_log_from, Campaign};
use std::path::Path;

/// Where the embedded files are named in errors (as in the repository).
const DIR: &str = "examples";

/// The embedded campaign (examples/campaign.toml), parsed.
pub fn campaign() -> Result<Campaign> {
    let text = file("campaign.toml").unwrap_or_default();
    Campaign::from_toml_str(text, &Path::new(DIR).join("campaign.toml"))
}

/// The embedded campaign's measurements with their profiles.
pub fn measurements() -> Result<Vec<FieldMeasurement>> {
    campaign()?
        .measurements
        .iter()
        .map(|m| {
            let text = file(&m.file_as_written).ok_or_else(|| {
                Error::data(
                    Path::new(DIR).join("campaign.toml").as_path(),
                    m.line,
                    format!("\"{}\" is not embedded", m.file_as_written),
                )
            })?;
            Ok(FieldMeasurement {
                name: m.file.display().to_string(),
                wheelset_passes: m.wheelset_passes,
                date: m.date,
                profile: read_profile_from(text.as_bytes(), &m.file)?,
            })
        })
        .collect()
}

/// The embedded speed log (km/h).
pub fn speeds_kmh() -> Result<Vec<f64>> {
    let text = file("speeds.csv").unwrap_or_default();
    read_speed_log_from(text.as_bytes(), &Path::new(DIR).join("speeds.csv"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::synthetic::{SyntheticCampaign, SyntheticSpeedLog};

    /// The committed files are what the generator writes (to their printed
    /// precision: 1 nm in height, 0.1 km/h in speed); regenerate with
    /// `corrugation generate-examples --out examples` if this fails after a
    /// deliberate change of the generator.
    #[test]
    fn committed_examples_match_the_generator() {
        let generated = SyntheticCampaign::default().generate().unwrap();
        let embedded = measurements().unwrap();
        assert_eq!(generated.len(), embedded.len());
        for (g, e) in generated.iter().zip(&embedded) {
            assert_eq!(g.wheelset_passes, e.wheelset_passes);
            assert_eq!(g.profile.heights_m.len(), e.profile.heights_m.len());
            // 1 nm print resolution, plus a last-digit rounding difference.
            let worst = g
                .profile
                .heights_m
                .iter()
                .zip(&e.profile.heights_m)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1.01e-9, "{}: {worst}", e.name);
        }
        let log = SyntheticSpeedLog::default().generate().unwrap();
        let file_log = speeds_kmh().unwrap();
        assert_eq!(log.len(), 25_874);
        assert!(log
            .iter()
            .zip(&file_log)
            .all(|(a, b)| (a - b).abs() < 0.051));
    }

    #[test]
    fn validation_field_synthetic() {
        use crate::field::{analyse_campaign, speed_stats::SpeedLogStats, FieldOptions};
        let case: toml::Table =
            include_str!("../../../../validation/field_synthetic/expected.toml")
                .parse()
                .unwrap();
        let num = |t: &str, k: &str| {
            case[t][k]
                .as_float()
                .or_else(|| case[t][k].as_integer().map(|i| i as f64))
                .unwrap()
        };
        let a = analyse_campaign(&measurements().unwrap(), FieldOptions::default()).unwrap();
        let gr = num("expected", "growth_rate");
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        assert!(rel(a.fft.fit.growth_rate, gr) < num("tolerance", "growth_rate_fft_relative"));
        assert!(
            rel(a.third_octave.fit.growth_rate, gr)
                < num("tolerance", "growth_rate_third_octave_relative")
        );
        assert!(
            rel(
                a.dominant_wavelength_m,
                num("expected", "dominant_wavelength_m")
            ) < num("tolerance", "dominant_wavelength_relative")
        );
        let amp = num("tolerance", "amplitude_relative");
        assert!(
            rel(
                a.measurements[3].fft_peak.amplitude_m * 1e6,
                num("expected", "amplitude_9_months_um")
            ) < amp
        );
        assert!(
            rel(
                a.fft.fit.initial_amplitude * 1e6,
                num("expected", "initial_amplitude_um")
            ) < amp
        );
        let s = SpeedLogStats::of(&speeds_kmh().unwrap()).unwrap();
        assert_eq!(s.n as f64, num("expected", "speed_n"));
        let tol = num("tolerance", "speed_kmh_absolute");
        assert!((s.mean_kmh - num("expected", "speed_mean_kmh")).abs() < tol);
        assert!((s.sd_kmh - num("expected", "speed_sd_kmh")).abs() < tol);
    }
}
