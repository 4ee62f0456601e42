//! The `tune` workflow around [`crate::fit::tune`]: field data from a campaign
//! analysis, and the site with its `[model]` replaced by the tuned one.

use crate::error::{Error, Result};
use crate::field::analysis::FieldAnalysis;
use crate::field::{analyse_campaign, examples, load_campaign, FieldOptions};
use crate::fit::tune::{FieldData, Tuning};
use crate::io::Campaign;
use crate::site::{RawMode, RawModel, Site};
use std::path::Path;

/// The field data of a campaign analysis: FFT growth rate with its standard error
/// (sd of ln(1 + Gr) from the log-linear fit, times 1 + Gr), and the dominant
/// wavelength with sd = Δλ/√12, Δλ = λ²Δk the FFT bin width at λ (a peak known to
/// within one bin, uniformly).
pub fn field_data(analysis: &FieldAnalysis, modes: usize) -> Result<FieldData> {
    let fit = &analysis.fft.fit;
    let se = fit.log_slope_se.ok_or_else(|| {
        Error::Numerical(
            "the campaign needs at least three measurements for a growth-rate uncertainty".into(),
        )
    })?;
    let last = analysis
        .measurements
        .last()
        .ok_or_else(|| Error::Numerical("empty campaign".into()))?;
    let l = analysis.dominant_wavelength_m;
    Ok(FieldData {
        growth_rate: fit.growth_rate,
        growth_rate_sd: (1.0 + fit.growth_rate) * se,
        dominant_wavelength_m: l,
        dominant_wavelength_sd_m: l * l * last.processed.fft.dk_per_m / 12f64.sqrt(),
        spectrum: vec![],
        damping_prior: vec![None; modes],
    })
}

/// Analyses the campaign file (`None`: the embedded synthetic example campaign) with
/// the site's traffic.
pub fn analyse(campaign: Option<&Path>, site: &Site) -> Result<FieldAnalysis> {
    analyse_in(campaign, site, &crate::io::DataRoot::unconfined())
}

/// [`analyse`] with the campaign's files confined to `root`.
pub fn analyse_in(
    campaign: Option<&Path>,
    site: &Site,
    root: &crate::io::DataRoot,
) -> Result<FieldAnalysis> {
    let measurements = match campaign {
        Some(p) => load_campaign(&Campaign::from_file_in(p, root)?)?,
        None => examples::measurements()?,
    };
    let options = FieldOptions {
        passes_per_year: site.wheelset_passes_per_year,
        ..FieldOptions::default()
    };
    analyse_campaign(&measurements, options)
}

/// Significant digits of the tuned parameters in a written site: far below their
/// uncertainty (≥ 1e-3 relative), so the rounding does not change the model.
pub const TUNED_DIGITS: usize = 5;

/// The site with its `[model]` replaced by the tuned one (to [`TUNED_DIGITS`]);
/// `base` is the folder that resolves the site's relative paths.
pub fn tuned_site(site: &Site, t: &Tuning, base: &Path) -> Result<Site> {
    let r = |v: f64| crate::format::round_sig(v, TUNED_DIGITS);
    let mut raw = site.raw.clone();
    raw.model = Some(RawModel {
        kb: r(t.model.kb),
        modes: t
            .model
            .modes
            .iter()
            .map(|m| RawMode {
                kc: r(m.kc),
                natural_frequency_rad_s: r(m.omega),
                damping_ratio: r(m.zeta),
            })
            .collect(),
    });
    if !raw.name.contains("tuned") {
        raw.name = format!("{} (tuned)", raw.name);
    }
    Site::from_raw(raw, &site.source, base)
}
