//! Field measurements (Section 3): rail profiles → band-pass, windowed FFT and
//! third-octave spectra, dominant wavelength, field growth rate (Eq. 1); speed logs →
//! sample statistics, KDE and normal fit. Also the seeded generator of the synthetic
//! example data in examples/ and those data embedded.

pub mod analysis;
pub mod band_growth;
pub mod en15610;
pub mod en15610_report;
pub mod examples;
pub mod filter;
pub mod growth_fit;
pub mod json;
pub mod random_profile;
pub mod report;
pub mod spectrum;
pub mod speed_stats;
pub mod standard_spectra;
pub mod synthetic;
pub mod third_octave;

pub use analysis::{
    analyse_campaign, load_campaign, process_profile, FieldAnalysis, FieldMeasurement,
    FieldOptions, ProfileOptions,
};
pub use filter::{detrend, BandPass};
pub use random_profile::{random_profile, RandomProfile};
pub use spectrum::{amplitude_spectrum, averaged_spectrum, Peak, Spectrum};
pub use standard_spectra::{InitialRoughness, StandardSpectrum};
pub use third_octave::{third_octave, BandLevel};
