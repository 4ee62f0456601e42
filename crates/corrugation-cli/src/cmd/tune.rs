//! `tune`: estimate Kb and each mode's Kc, ω, ζ (Table 1) from field data — the
//! campaign's growth rate and dominant wavelength (Section 3, Eq. 1), the site's
//! speed distribution and, optionally, the damping ratio from a receptance fit —
//! by Levenberg–Marquardt (`corrugation::fit::tune`). Without arguments it tunes the
//! case-study site to the embedded synthetic example campaign.

use crate::common::{print_json, print_table, sci, write_text, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::analysis::FieldAnalysis;
use corrugation::field::{analyse_campaign, examples, load_campaign, FieldOptions};
use corrugation::fit::tune::{Estimate, FieldData, Tuning};
use corrugation::growth::WavelengthRange;
use corrugation::io::Campaign;
use corrugation::site::{RawMode, RawModel, Site};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Campaign file (default: the embedded synthetic example campaign).
    #[arg(long, value_name = "FILE")]
    pub campaign: Option<PathBuf>,
    /// Site: speed distribution and start values of [model].
    #[command(flatten)]
    pub site: SiteArg,
    /// Receptance CSV whose 5-mode fit gives a damping prior: the fitted mode nearest
    /// in frequency to each model mode (only meaningful for a receptance of the
    /// coupled wheel–rail system; a rail receptance's modes are not the 2D model's).
    #[arg(long, value_name = "FILE")]
    pub receptance: Option<PathBuf>,
    /// Damping-ratio prior of the first mode (overrides --receptance).
    #[arg(long)]
    pub damping_ratio: Option<f64>,
    /// Relative standard deviation of the damping prior.
    #[arg(long, default_value_t = 0.1)]
    pub damping_ratio_rel_sd: f64,
    /// Write the tuned site file (relative data paths are rewritten for its folder).
    #[arg(long, value_name = "FILE")]
    pub write_site: Option<PathBuf>,
    /// Accept a poor fit (a normalised residual beyond 1, or an optimiser that did
    /// not stop regularly): exit 0 and write the site anyway.
    #[arg(long)]
    pub accept_poor_fit: bool,
    #[command(flatten)]
    pub output: OutputArg,
}

/// The field data of a campaign analysis: FFT growth rate with its standard error
/// (sd of ln(1 + Gr) from the log-linear fit, times 1 + Gr), and the dominant
/// wavelength with sd = Δλ/√12, Δλ = λ²Δk the FFT bin width at λ (a peak known to
/// within one bin, uniformly).
pub fn field_data(analysis: &FieldAnalysis, modes: usize) -> Result<FieldData> {
    let fit = &analysis.fft.fit;
    let se = fit
        .log_slope_se
        .context("the campaign needs at least three measurements for a growth-rate uncertainty")?;
    let last = analysis.measurements.last().context("empty campaign")?;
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

/// Analyses the campaign (`None`: embedded examples).
pub fn analyse(campaign: &Option<PathBuf>, site: &Site) -> Result<FieldAnalysis> {
    let measurements = match campaign {
        Some(p) => {
            let c = Campaign::from_file(p)
                .with_context(|| format!("cannot read campaign {}", p.display()))?;
            load_campaign(&c)?
        }
        None => examples::measurements().context("embedded example campaign")?,
    };
    let options = FieldOptions {
        passes_per_year: site.wheelset_passes_per_year,
        ..FieldOptions::default()
    };
    Ok(analyse_campaign(&measurements, options)?)
}

/// Significant digits of the tuned parameters in a written site: far below their
/// uncertainty (≥ 1e-3 relative), so the rounding does not change the model.
const TUNED_DIGITS: usize = 5;

/// The site with its [model] replaced by the tuned one (to [`TUNED_DIGITS`]);
/// `base` is the folder that resolves the site's relative paths.
pub fn tuned_site(site: &Site, t: &Tuning, base: &Path) -> Result<Site> {
    let r = |v: f64| corrugation::format::round_sig(v, TUNED_DIGITS);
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
    Ok(Site::from_raw(raw, &site.source, base)?)
}

/// Folder of a file path (`.` for a bare name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let start = site.model()?;
    let dist = site.speed()?;
    let analysis = analyse(&args.campaign, &site)?;
    let mut data = field_data(&analysis, start.modes.len())?;
    if let Some(p) = &args.receptance {
        let r = corrugation::io::read_receptance(p)
            .with_context(|| format!("cannot read receptance {}", p.display()))?;
        let fit = corrugation::fit::fit_receptance(&r, 5.min(r.len() / 3).max(1))?;
        for (i, m) in start.modes.iter().enumerate() {
            let nearest = fit
                .modes
                .iter()
                .min_by(|a, b| {
                    let d = |x: &corrugation::fit::FittedMode| {
                        (x.term.natural_frequency_rad_s() / m.omega).ln().abs()
                    };
                    d(a).total_cmp(&d(b))
                })
                .context("empty fit")?;
            data.damping_prior[i] = Some((nearest.damping_ratio, args.damping_ratio_rel_sd));
        }
    }
    if let Some(z) = args.damping_ratio {
        corrugation::error::require_positive("damping_ratio", z)?;
        corrugation::error::require_positive("damping_ratio_rel_sd", args.damping_ratio_rel_sd)?;
        data.damping_prior[0] = Some((z, args.damping_ratio_rel_sd));
    }
    let t = corrugation::fit::tune(start, dist, &data, WavelengthRange::default())?;
    let site_dir = args
        .site
        .site
        .as_deref()
        .map(folder)
        .unwrap_or(Path::new("."));
    let tuned = tuned_site(&site, &t, site_dir)?;
    let accepted = t.quality.acceptable || args.accept_poor_fit;
    if let Some(path) = args.write_site.as_ref().filter(|_| accepted) {
        let relocated = Site {
            raw: tuned.raw.relocated(site_dir, folder(path)),
            ..tuned.clone()
        };
        write_text(path, &relocated.to_toml()?)?;
    }
    if args.output.json {
        print_json(&tune_json(&t, &data))?;
    } else {
        print_tuning(&t, &data);
    }
    if !accepted {
        anyhow::bail!(
            "poor fit: the tuned model misses the field data by up to {} standard \
             deviations ({}){}; --accept-poor-fit to accept it",
            sci(t.quality.max_abs_normalised_residual),
            t.termination,
            if args.write_site.is_some() {
                "; the site was not written"
            } else {
                ""
            }
        );
    }
    if !t.quality.acceptable {
        eprintln!(
            "warning: poor fit accepted (largest normalised residual {})",
            sci(t.quality.max_abs_normalised_residual)
        );
    }
    Ok(())
}

fn print_tuning(t: &Tuning, data: &FieldData) {
    let row = |name: &str, e: &Estimate| {
        vec![
            name.to_string(),
            sci(e.value),
            e.sd.map(sci).unwrap_or_else(|| "-".into()),
            if e.identified {
                "yes".into()
            } else {
                "no (depends on start)".into()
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
    print_table(&["parameter", "value", "sd", "identified"], &rows);
    println!(
        "field Gr {} ± {}, λ {} mm; tuned Gr {}, λ {} mm",
        sci(data.growth_rate),
        sci(data.growth_rate_sd),
        sci(data.dominant_wavelength_m * 1e3),
        sci(t.growth_rate),
        sci(t.dominant_wavelength_m * 1e3),
    );
    let residuals: Vec<String> = t
        .residuals
        .iter()
        .map(|(name, r)| format!("{name} {}", sci(*r)))
        .collect();
    println!(
        "fit quality: {} (normalised residuals, model − field in standard deviations: {}); optimiser {}",
        if t.quality.acceptable {
            "good, every observation met within its standard deviation"
        } else {
            "POOR"
        },
        residuals.join(", "),
        t.termination
    );
}

pub fn tune_json(t: &Tuning, data: &FieldData) -> serde_json::Value {
    let sd = |e: &Estimate| e.sd;
    json!({
        "kb": t.kb.value,
        "kb_sd": t.kb.sd,
        "kb_identified": t.kb.identified,
        "modes": t.modes.iter().map(|m| json!({
            "kc": m.kc.value,
            "natural_frequency_rad_s": m.natural_frequency_rad_s.value,
            "damping_ratio": m.damping_ratio.value,
            "kc_sd": sd(&m.kc),
            "natural_frequency_rad_s_sd": sd(&m.natural_frequency_rad_s),
            "damping_ratio_sd": sd(&m.damping_ratio),
            "kc_identified": m.kc.identified,
            "natural_frequency_identified": m.natural_frequency_rad_s.identified,
            "damping_ratio_identified": m.damping_ratio.identified,
        })).collect::<Vec<_>>(),
        "not_identified": not_identified(t),
        "residuals": t.residuals.iter().map(|(n, r)| json!({"observation": n, "normalised_residual": r})).collect::<Vec<_>>(),
        "growth_rate": t.growth_rate,
        "dominant_wavelength_m": t.dominant_wavelength_m,
        "field": {
            "growth_rate": data.growth_rate,
            "growth_rate_sd": data.growth_rate_sd,
            "dominant_wavelength_m": data.dominant_wavelength_m,
            "dominant_wavelength_sd_m": data.dominant_wavelength_sd_m,
        },
        "termination": t.termination,
        "fit_quality": t.quality,
    })
}

/// Names of the parameters the data cannot identify.
pub fn not_identified(t: &Tuning) -> Vec<String> {
    let mut v = Vec::new();
    if !t.kb.identified {
        v.push("kb".to_string());
    }
    for (i, m) in t.modes.iter().enumerate() {
        for (name, e) in [
            ("kc", &m.kc),
            ("natural_frequency_rad_s", &m.natural_frequency_rad_s),
            ("damping_ratio", &m.damping_ratio),
        ] {
            if !e.identified {
                v.push(format!("modes[{i}].{name}"));
            }
        }
    }
    v
}
