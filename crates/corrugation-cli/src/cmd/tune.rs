//! `tune`: estimate Kb and each mode's Kc, ω, ζ (Table 1) from field data — the
//! campaign's growth rate and dominant wavelength (Section 3, Eq. 1), the site's
//! speed distribution and, optionally, the damping ratio from a receptance fit —
//! by Levenberg–Marquardt (`corrugation::fit::tune`). Without arguments it tunes the
//! case-study site to the embedded synthetic example campaign.

use crate::common::{print_json, print_table, sci, write_text, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::field::analysis::FieldAnalysis;
use corrugation::fit::tune::{Estimate, FieldData, Tuning};
use corrugation::growth::WavelengthRange;
use corrugation::site::Site;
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

/// The field data of a campaign analysis (`corrugation::fit::workflow::field_data`).
pub fn field_data(analysis: &FieldAnalysis, modes: usize) -> Result<FieldData> {
    Ok(corrugation::fit::workflow::field_data(analysis, modes)?)
}

/// Analyses the campaign (`None`: embedded examples).
pub fn analyse(campaign: &Option<PathBuf>, site: &Site) -> Result<FieldAnalysis> {
    corrugation::fit::workflow::analyse_in(campaign.as_deref(), site, crate::common::data_root())
        .with_context(|| match campaign {
            Some(p) => format!("cannot read campaign {}", p.display()),
            None => "embedded example campaign".to_string(),
        })
}

/// The site with its [model] replaced by the tuned one
/// (`corrugation::fit::workflow::tuned_site`); `base` resolves its relative paths.
pub fn tuned_site(site: &Site, t: &Tuning, base: &Path) -> Result<Site> {
    Ok(corrugation::fit::workflow::tuned_site(site, t, base)?)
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
        corrugation::io::require_rows(&r, p, None)?;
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

pub use corrugation::output::tune_json;
