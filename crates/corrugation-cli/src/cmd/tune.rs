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
use std::path::PathBuf;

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
    /// Write the tuned site file.
    #[arg(long, value_name = "FILE")]
    pub write_site: Option<PathBuf>,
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

/// The site with its [model] replaced by the tuned one.
pub fn tuned_site(site: &Site, t: &Tuning) -> Result<Site> {
    Ok(corrugation::fit::workflow::tuned_site(site, t)?)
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
    let tuned = tuned_site(&site, &t)?;
    if let Some(path) = &args.write_site {
        write_text(path, &tuned.to_toml()?)?;
    }
    if args.output.json {
        return print_json(&tune_json(&t, &data));
    }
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
        "field Gr {} ± {}, λ {} mm; tuned Gr {}, λ {} mm ({})",
        sci(data.growth_rate),
        sci(data.growth_rate_sd),
        sci(data.dominant_wavelength_m * 1e3),
        sci(t.growth_rate),
        sci(t.dominant_wavelength_m * 1e3),
        t.termination
    );
    Ok(())
}

pub use corrugation::output::tune_json;
