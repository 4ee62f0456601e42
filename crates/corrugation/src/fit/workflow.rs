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
        Some(p) => load_campaign(
            &Campaign::from_file_in(p, root)?,
            site.wheelset_passes_per_year,
        )?,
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

/// Damping priors from a receptance: its 5-mode fit (fewer for a short file), the
/// fitted mode nearest in frequency (log ratio) to each model mode of `start`, with
/// relative sd `rel_sd`.
pub fn damping_priors_from_receptance(
    data: &mut FieldData,
    start: &crate::growth::GrowthModel,
    receptance: &crate::dynamics::MeasuredReceptance,
    rel_sd: f64,
) -> Result<()> {
    let fit = crate::fit::fit_receptance(receptance, 5.min(receptance.len() / 3).max(1))?;
    for (i, m) in start.modes.iter().enumerate() {
        let distance =
            |x: &crate::fit::FittedMode| (x.term.natural_frequency_rad_s() / m.omega).ln().abs();
        let nearest = fit
            .modes
            .iter()
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
            .ok_or_else(|| Error::Numerical("empty fit".into()))?;
        data.damping_prior[i] = Some((nearest.damping_ratio, rel_sd));
    }
    Ok(())
}

/// The printed tuning: parameters with sds, field against tuned, fit quality.
pub fn tuning_text(t: &Tuning, data: &FieldData) -> crate::text::Text {
    use crate::text::sci;
    let row = |name: &str, e: &crate::fit::tune::Estimate| {
        vec![
            name.to_string(),
            sci(e.value),
            e.sd.map(sci).unwrap_or_else(|| "-".into()),
            match e.identified {
                true => "yes".into(),
                false => "no (depends on start)".into(),
            },
        ]
    };
    let mut rows = vec![row("Kb", &t.kb)];
    for (i, m) in t.modes.iter().enumerate() {
        rows.push(row(&format!("Kc[{i}]"), &m.kc));
        rows.push(row(
            &format!("omega[{i}] (rad/s)"),
            &m.natural_frequency_rad_s,
        ));
        rows.push(row(&format!("zeta[{i}]"), &m.damping_ratio));
    }
    let mut text = crate::text::Text::new();
    text.table(&["parameter", "value", "sd", "identified"], &rows);
    text.line(format!(
        "field Gr {} ± {}, λ {} mm; tuned Gr {}, λ {} mm",
        sci(data.growth_rate),
        sci(data.growth_rate_sd),
        sci(data.dominant_wavelength_m * 1e3),
        sci(t.growth_rate),
        sci(t.dominant_wavelength_m * 1e3),
    ));
    let residuals: Vec<String> = t
        .residuals
        .iter()
        .map(|(name, r)| format!("{name} {}", sci(*r)))
        .collect();
    let quality = match t.quality.acceptable {
        true => "good, every observation met within its standard deviation",
        false => "POOR",
    };
    text.line(format!(
        "fit quality: {quality} (normalised residuals, model − field in standard deviations: {}); optimiser {}",
        residuals.join(", "),
        t.termination
    ));
    text
}

/// The refusal of a poor fit (`site_requested`: a tuned site was to be written).
pub fn poor_fit_message(t: &Tuning, site_requested: bool) -> String {
    format!(
        "poor fit: the tuned model misses the field data by up to {} standard \
         deviations ({}){}; --accept-poor-fit to accept it",
        crate::text::sci(t.quality.max_abs_normalised_residual),
        t.termination,
        if site_requested {
            "; the site was not written"
        } else {
            ""
        }
    )
}

/// What `tune` fits: the campaign (`None`: the embedded examples), an optional
/// receptance for damping priors, an optional damping prior of the first mode.
#[derive(Debug, Clone, Copy)]
pub struct TuneRequest<'a> {
    pub campaign: Option<&'a Path>,
    pub receptance: Option<&'a Path>,
    pub damping_ratio: Option<f64>,
    pub damping_ratio_rel_sd: f64,
}

/// A tuning with its field data and the tuned site.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    pub tuning: Tuning,
    pub data: FieldData,
    pub site: Site,
}

impl TuneOutcome {
    /// The tuned site as the TOML of the file `path`: its relative data paths, given
    /// from `site_dir`, rewritten for `path`'s folder.
    pub fn site_toml_at(&self, site_dir: &Path, path: &Path) -> Result<String> {
        let to = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let raw = self.site.raw.relocated(site_dir, to);
        Site {
            raw,
            ..self.site.clone()
        }
        .to_toml()
    }
}

/// Tunes `site`'s model to the field data of `r` (files confined to `root`;
/// `site_dir` resolves the site's relative paths).
pub fn tune_site(
    site: &Site,
    site_dir: &Path,
    root: &crate::io::DataRoot,
    r: &TuneRequest<'_>,
) -> Result<TuneOutcome> {
    let in_context = |what: String| move |e: Error| Error::Request(format!("{what}: {e}"));
    let (start, dist) = (site.model()?, site.speed()?);
    let analysis = analyse_in(r.campaign, site, root).map_err(in_context(match r.campaign {
        Some(p) => format!("cannot read campaign {}", p.display()),
        None => "embedded example campaign".to_string(),
    }))?;
    let mut data = field_data(&analysis, start.modes.len())?;
    let rel_sd = r.damping_ratio_rel_sd;
    if let Some(p) = r.receptance {
        let receptance = crate::io::read_receptance(p).map_err(in_context(format!(
            "cannot read receptance {}",
            p.display()
        )))?;
        crate::io::require_rows(&receptance, p, None)?;
        damping_priors_from_receptance(&mut data, start, &receptance, rel_sd)?;
    }
    if let Some(z) = r.damping_ratio {
        crate::error::require_positive("damping_ratio", z)?;
        crate::error::require_positive("damping_ratio_rel_sd", rel_sd)?;
        data.damping_prior[0] = Some((z, rel_sd));
    }
    let range = crate::growth::WavelengthRange::default();
    let tuning = crate::fit::tune(start, dist, &data, range)?;
    let site = tuned_site(site, &tuning, site_dir)?;
    Ok(TuneOutcome { tuning, data, site })
}
