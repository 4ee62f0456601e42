//! The profile pipeline and the campaign analysis of Section 3:
//! detrend → band-pass 30–300 mm → Hann FFT (single record and Welch segments) →
//! dominant wavelength; detrended profile → third-octave roughness spectrum;
//! amplitude at the dominant wavelength and the level of the dominant band against
//! wheelset passes → Gr by two methods (Eq. 1, Fig. 5).

use super::en15610::{En15610Options, En15610Result};
use super::filter::{detrend, BandPass};
use super::growth_fit::{fit_exponential, fit_log_linear, log_amplitude_from_db, GrowthFit};
use super::spectrum::{amplitude_spectrum, averaged_spectrum, Peak, Spectrum};
use super::third_octave::{third_octave, Band, BandLevel};
use crate::error::{Error, Result};
use crate::io::{CivilDate, Profile};

/// Target length of a Welch segment (m): 4 m resolves the 400 mm band (λ ≤ L/4)
/// with about 2.4 lines and the 100 mm band with about 9.
pub const SEGMENT_TARGET_M: f64 = 4.0;

/// Options of the profile pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileOptions {
    /// Band-pass corners (m), the paper's 30 and 300 mm by default.
    pub short_wavelength_m: f64,
    pub long_wavelength_m: f64,
    /// EN 15610 processing of the raw record before the spectra (spike removal,
    /// curvature processing, each switchable) and the standard's method A spectrum
    /// beside the tool's; `None`: neither.
    pub en15610: Option<En15610Options>,
}

impl Default for ProfileOptions {
    fn default() -> Self {
        ProfileOptions {
            short_wavelength_m: 0.030,
            long_wavelength_m: 0.300,
            en15610: None,
        }
    }
}

/// One profile through the pipeline.
#[derive(Debug, Clone)]
pub struct ProcessedProfile {
    pub spacing_m: f64,
    pub start_m: f64,
    /// Band-passed heights (m), Fig. 2/3.
    pub filtered_m: Vec<f64>,
    /// Hann amplitude spectrum of the whole band-passed record, Fig. 4a.
    pub fft: Spectrum,
    /// Welch average (50 % overlap) of the band-passed record.
    pub averaged: Spectrum,
    /// Third-octave levels of the detrended (not band-passed) record, Fig. 4b.
    pub third_octave: Vec<BandLevel>,
    /// Largest peak of `fft` between the band-pass corners.
    pub dominant: Peak,
    /// The EN 15610 processing (what it changed, the standard's spectrum), if asked.
    pub en15610: Option<En15610Result>,
}

/// Welch segment length: the power of two nearest above SEGMENT_TARGET_M, but no
/// longer than the largest power of two within the record.
pub fn segment_len(samples: usize, spacing_m: f64) -> usize {
    let target = ((SEGMENT_TARGET_M / spacing_m).ceil() as usize).next_power_of_two();
    let within = if samples.is_power_of_two() {
        samples
    } else {
        samples.next_power_of_two() / 2
    };
    target.min(within).max(8)
}

/// Runs the pipeline on one profile.
pub fn process_profile(profile: &Profile, options: ProfileOptions) -> Result<ProcessedProfile> {
    let bp = BandPass::new(
        options.short_wavelength_m,
        options.long_wavelength_m,
        profile.spacing_m,
    )?;
    let en15610 = options
        .en15610
        .map(|o| super::en15610::process(&profile.heights_m, profile.spacing_m, o))
        .transpose()?;
    let raw = en15610
        .as_ref()
        .map_or(&profile.heights_m, |r| &r.processed_m);
    let detrended = detrend(raw);
    let filtered = bp.apply(&detrended)?;
    let dx = profile.spacing_m;
    let fft = amplitude_spectrum(&filtered, dx)?;
    let seg = segment_len(filtered.len(), dx);
    let averaged = averaged_spectrum(&filtered, dx, seg)?;
    let third_octave = third_octave(&averaged_spectrum(&detrended, dx, seg)?);
    let dominant = fft.dominant(options.short_wavelength_m, options.long_wavelength_m)?;
    Ok(ProcessedProfile {
        spacing_m: dx,
        start_m: profile.start_m,
        filtered_m: filtered,
        fft,
        averaged,
        third_octave,
        dominant,
        en15610,
    })
}

/// A measurement of a campaign: where it came from, its passes, its profile.
#[derive(Debug, Clone)]
pub struct FieldMeasurement {
    /// Name used in errors (the file).
    pub name: String,
    pub wheelset_passes: u64,
    /// The date the campaign gives instead of the passes (these then counted from
    /// the traffic).
    pub date: Option<CivilDate>,
    pub profile: Profile,
}

/// Reads every profile of a campaign (errors name the profile file and line); a
/// campaign by date has its passes counted from `passes_per_year`, the site's
/// traffic ([`crate::io::Campaign::with_traffic`]).
pub fn load_campaign(
    campaign: &crate::io::Campaign,
    passes_per_year: Option<f64>,
) -> Result<Vec<FieldMeasurement>> {
    let campaign = campaign.with_traffic(passes_per_year)?;
    campaign
        .measurements
        .iter()
        .map(|m| {
            Ok(FieldMeasurement {
                name: m.file.display().to_string(),
                wheelset_passes: m.wheelset_passes,
                date: m.date,
                profile: crate::io::read_profile(&m.file)?,
            })
        })
        .collect()
}

/// Options of the campaign analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldOptions {
    pub profile: ProfileOptions,
    /// Limiting corrugation amplitude (m), 100 µm by default (Section 3).
    pub limit_amplitude_m: f64,
    /// Site traffic for annual compounding and times (wheelset passes a year).
    pub passes_per_year: Option<f64>,
}

impl Default for FieldOptions {
    fn default() -> Self {
        FieldOptions {
            profile: ProfileOptions::default(),
            limit_amplitude_m: 100e-6,
            passes_per_year: None,
        }
    }
}

/// Per-measurement results.
#[derive(Debug, Clone)]
pub struct MeasurementResult {
    pub name: String,
    pub wheelset_passes: u64,
    pub date: Option<CivilDate>,
    pub processed: ProcessedProfile,
    /// FFT peak at the campaign's dominant wavelength (refined).
    pub fft_peak: Peak,
    /// Level of the dominant band (dB re 1 µm).
    pub dominant_band_level_db: f64,
}

/// The growth rate of one method with what follows from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodResult {
    pub fit: GrowthFit,
    /// Passes since grinding until the fitted amplitude reaches the limit.
    pub passes_to_limit: Option<f64>,
    /// Gr·n_year and (1 + Gr)^n_year (with the site's traffic).
    pub annual_rate: Option<f64>,
    pub annual_factor: Option<f64>,
    /// Years since grinding until the limit.
    pub years_to_limit: Option<f64>,
}

/// The campaign analysis.
#[derive(Debug, Clone)]
pub struct FieldAnalysis {
    /// Dominant wavelength: the refined FFT peak of the last (most grown) measurement.
    pub dominant_wavelength_m: f64,
    /// The third-octave band containing it.
    pub dominant_band: Band,
    pub fft: MethodResult,
    pub third_octave: MethodResult,
    pub measurements: Vec<MeasurementResult>,
    pub options: FieldOptions,
}

fn in_file(name: &str) -> impl Fn(Error) -> Error + '_ {
    move |e| match e {
        Error::InvalidParameter { key, message } => Error::Parse {
            file: name.to_string(),
            message: format!("{key}: {message}"),
        },
        other => other,
    }
}

/// Analyses a campaign (measurements in increasing passes, at least two).
pub fn analyse_campaign(
    measurements: &[FieldMeasurement],
    options: FieldOptions,
) -> Result<FieldAnalysis> {
    crate::error::require_positive("limit_amplitude_um", options.limit_amplitude_m * 1e6)?;
    if measurements.len() < 2 {
        return Err(Error::param(
            "measurements",
            "a campaign needs at least two measurements",
        ));
    }
    if measurements
        .windows(2)
        .any(|w| w[1].wheelset_passes <= w[0].wheelset_passes)
    {
        return Err(Error::param(
            "wheelset_passes",
            "measurements must be in strictly increasing order",
        ));
    }
    let processed = measurements
        .iter()
        .map(|m| process_profile(&m.profile, options.profile).map_err(in_file(&m.name)))
        .collect::<Result<Vec<_>>>()?;
    let last = processed.last().expect("at least two");
    let dominant_wavelength_m = last.dominant.wavelength_m;
    let k = 1.0 / dominant_wavelength_m;
    let dominant_band = super::third_octave::bands()
        .into_iter()
        .find(|b| k >= b.lower_wavenumber && k < b.upper_wavenumber)
        .ok_or_else(|| {
            Error::Numerical(format!(
                "no third-octave band holds {dominant_wavelength_m} m"
            ))
        })?;
    let mut results = Vec::with_capacity(measurements.len());
    for (m, p) in measurements.iter().zip(processed) {
        let fft_peak = p.fft.peak_near(dominant_wavelength_m);
        let level = p
            .third_octave
            .iter()
            .find(|l| l.band.centre_wavenumber == dominant_band.centre_wavenumber)
            .map(|l| l.level_db)
            .ok_or_else(|| Error::Parse {
                file: m.name.clone(),
                message: format!(
                    "record too short to resolve the {} mm band",
                    dominant_band.nominal_wavelength_m * 1e3
                ),
            })?;
        if let Some(r) = &p.en15610 {
            r.level_at(dominant_band.nominal_wavelength_m)
                .map_err(in_file(&m.name))?;
        }
        // A flat record (or one without roughness near the dominant wavelength) has
        // no amplitude whose logarithm the growth fit could take.
        if !(fft_peak.amplitude_m.is_finite() && fft_peak.amplitude_m > 0.0 && level.is_finite()) {
            return Err(Error::Parse {
                file: m.name.clone(),
                message: format!(
                    "no roughness at the dominant wavelength {} mm (amplitude {} um): the growth rate cannot be fitted",
                    crate::error::short(dominant_wavelength_m * 1e3),
                    crate::error::short(fft_peak.amplitude_m * 1e6)
                ),
            });
        }
        results.push(MeasurementResult {
            name: m.name.clone(),
            wheelset_passes: m.wheelset_passes,
            date: m.date,
            processed: p,
            fft_peak,
            dominant_band_level_db: level,
        });
    }
    let passes: Vec<f64> = results.iter().map(|r| r.wheelset_passes as f64).collect();
    let peaks: Vec<f64> = results.iter().map(|r| r.fft_peak.amplitude_m).collect();
    let fft_fit = fit_exponential(&passes, &peaks)?;
    // Band level → amplitude of a sinusoid carrying the band's mean square:
    // A = √2·r_rms = √2·r0·10^(L/20).
    let logs: Vec<f64> = results
        .iter()
        .map(|r| log_amplitude_from_db(r.dominant_band_level_db) + (2f64.sqrt() * 1e-6).ln())
        .collect();
    let octave_fit = fit_log_linear(&passes, &logs)?;
    let method = |fit: GrowthFit| {
        let passes_to_limit = fit.passes_to(options.limit_amplitude_m);
        MethodResult {
            fit,
            passes_to_limit,
            annual_rate: options.passes_per_year.map(|n| fit.annual_rate(n)),
            annual_factor: options.passes_per_year.map(|n| fit.annual_factor(n)),
            years_to_limit: options
                .passes_per_year
                .and_then(|n| passes_to_limit.map(|p| p / n)),
        }
    };
    Ok(FieldAnalysis {
        dominant_wavelength_m,
        dominant_band,
        fft: method(fft_fit),
        third_octave: method(octave_fit),
        measurements: results,
        options,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::synthetic::SyntheticCampaign;

    #[test]
    fn segment_length_rule() {
        assert_eq!(segment_len(25_600, 0.001), 4096);
        assert_eq!(segment_len(3_000, 0.001), 2048);
        assert_eq!(segment_len(1_000_000, 0.001), 4096);
        assert_eq!(segment_len(8192, 0.0005), 8192);
    }

    #[test]
    fn synthetic_campaign_recovers_the_generator() {
        // A shorter, differently seeded campaign than the examples (10.24 m, 5
        // measurements) so that this test is independent of the committed files.
        let g = SyntheticCampaign {
            seed: 99,
            length_m: 10.24,
            months: vec![0, 2, 4, 6, 8],
            ..SyntheticCampaign::default()
        };
        let ms: Vec<FieldMeasurement> = g
            .generate()
            .unwrap()
            .into_iter()
            .map(|m| FieldMeasurement {
                name: format!("{} months", m.months),
                wheelset_passes: m.wheelset_passes,
                date: None,
                profile: m.profile,
            })
            .collect();
        let a = analyse_campaign(
            &ms,
            FieldOptions {
                passes_per_year: Some(g.wheelset_passes_per_year),
                ..FieldOptions::default()
            },
        )
        .unwrap();
        // Wavelength: sub-bin refinement of a sinusoid over roughness; 0.5 %.
        assert!(
            (a.dominant_wavelength_m / g.corrugation_wavelength_m - 1.0).abs() < 5e-3,
            "{}",
            a.dominant_wavelength_m
        );
        assert_eq!(a.dominant_band.nominal_wavelength_m, 0.1);
        // FFT rate: the fixed roughness in the peak's lines adds to the early, small
        // amplitudes (here +0.3 µm on 6 µm at n = 0: 10.24 m records put 2.5× more
        // roughness per line than the 25.6 m examples) → a few per cent low on Gr.
        // That error is systematic (the same roughness every time), so the 95 % CI,
        // which reflects only the scatter about the fitted line, need not cover it.
        let fft = a.fft.fit;
        eprintln!("fft {fft:?}\noctave {:?}", a.third_octave.fit);
        assert!(
            (fft.growth_rate / g.growth_rate - 1.0).abs() < 0.05,
            "{fft:?}"
        );
        // Third octave: the whole band's roughness adds a non-growing floor → biased
        // low, by < 10 % here.
        let oct = a.third_octave.fit;
        assert!(
            oct.growth_rate < fft.growth_rate * 1.02 && oct.growth_rate > 0.9 * g.growth_rate,
            "{oct:?}"
        );
        // Initial amplitude ≈ 6 µm; the limit reached after ln(100/6)/ln(1+Gr) passes.
        assert!((fft.initial_amplitude / 6e-6 - 1.0).abs() < 0.1);
        let years = a.fft.years_to_limit.unwrap();
        assert!(
            (years - (100.0f64 / 6.0).ln() / g.growth_rate.ln_1p() / 353_000.0).abs() < 0.1,
            "{years}"
        );
    }

    #[test]
    fn too_short_a_profile_names_its_file() {
        let p = Profile::new(0.0, 0.001, vec![0.0; 800]).unwrap();
        let ms = vec![
            FieldMeasurement {
                name: "short.csv".into(),
                wheelset_passes: 0,
                date: None,
                profile: p.clone(),
            },
            FieldMeasurement {
                name: "b.csv".into(),
                wheelset_passes: 5,
                date: None,
                profile: p,
            },
        ];
        let e = analyse_campaign(&ms, FieldOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("short.csv") && e.contains("too short"), "{e}");
    }
}
