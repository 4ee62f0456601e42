//! `wavelength`: dominant corrugation frequency and wavelength from the vertical rail
//! receptance coupled with the unsprung mass and the Hertz contact stiffness
//! (Appendix A, Eq. 12, Fig. 17), and the ratio of the lateral rail impedance to the
//! lateral contact damping (Fig. 16). Without arguments: the case-study site
//! (Appendix B modes, bay average of mid-span and on-sleeper receptances).

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::dynamics::wavelength::WavelengthOptions;
use corrugation::dynamics::RailReceptance;
use corrugation::units::ms_to_kmh;
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Measured vertical rail receptance CSV (default: Appendix B modal set).
    #[arg(long, value_name = "FILE")]
    pub vertical_receptance: Option<PathBuf>,
    /// Measured lateral rail receptance CSV (default: Appendix B modal set).
    #[arg(long, value_name = "FILE")]
    pub lateral_receptance: Option<PathBuf>,
    /// Position of the Appendix B sets: midspan | sleeper | average (bay average).
    #[arg(long, default_value = "average")]
    pub position: String,
    /// Unsprung mass per wheel (kg); default the Appendix B wheelset mass.
    #[arg(long, default_value_t = 800.0)]
    pub unsprung_mass_kg: f64,
    /// Contact stiffness (N/m); default Hertz at the case-study contact.
    #[arg(long)]
    pub contact_stiffness_n_per_m: Option<f64>,
    /// Steady lateral creepage for the contact damping (default wheelbase/(2R) =
    /// 2.5/(2·242), the angle of attack of a bogie in the case-study curve).
    #[arg(long, default_value_t = 2.5 / (2.0 * 242.0))]
    pub lateral_creepage: f64,
    /// Friction coefficient of the saturated creep law (high-creep value, Section 2.2).
    #[arg(long, default_value_t = 0.3)]
    pub friction: f64,
    /// Shortest corrugation wavelength searched (mm); the field band-pass is 30–300 mm.
    #[arg(long, default_value_t = 30.0)]
    pub min_wavelength_mm: f64,
    /// Longest corrugation wavelength searched (mm).
    #[arg(long, default_value_t = 300.0)]
    pub max_wavelength_mm: f64,
    /// Write Fig. 17 (STEM_fig17_normal_force) and Fig. 16 (STEM_fig16_impedance_ratio).
    #[arg(long, value_name = "STEM")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub use corrugation::dynamics::wavelength::Prediction;

/// The Appendix B receptance at `position` (midspan | sleeper | average).
pub fn modal_set(vertical: bool, position: &str) -> Result<RailReceptance> {
    if !["midspan", "sleeper", "average"].contains(&position) {
        anyhow::bail!("invalid `--position`: \"{position}\" (midspan | sleeper | average)");
    }
    Ok(corrugation::dynamics::wavelength::modal_set(
        vertical, position,
    )?)
}

fn load(
    path: &Option<PathBuf>,
    vertical: bool,
    position: &str,
    band_hz: (f64, f64),
) -> Result<RailReceptance> {
    match path {
        Some(p) => {
            let data = corrugation::io::read_receptance(p)
                .with_context(|| format!("cannot read receptance {}", p.display()))?;
            corrugation::io::require_rows(&data, p, Some(band_hz))?;
            Ok(RailReceptance::Measured(data))
        }
        None => modal_set(vertical, position),
    }
}

/// Runs the prediction for `args` and the site's mean speed
/// (`corrugation::dynamics::wavelength::predict`).
pub fn predict(args: &Args, mean_speed_m_s: f64) -> Result<Prediction> {
    if !(args.min_wavelength_mm > 0.0
        && args.max_wavelength_mm > args.min_wavelength_mm
        && args.max_wavelength_mm.is_finite())
    {
        anyhow::bail!(
            "invalid wavelength band: need 0 < --min-wavelength-mm < --max-wavelength-mm"
        );
    }
    let band_hz = (
        mean_speed_m_s / (args.max_wavelength_mm * 1e-3),
        mean_speed_m_s / (args.min_wavelength_mm * 1e-3),
    );
    let options = WavelengthOptions {
        vertical: Some(load(
            &args.vertical_receptance,
            true,
            &args.position,
            band_hz,
        )?),
        lateral: Some(load(
            &args.lateral_receptance,
            false,
            &args.position,
            band_hz,
        )?),
        position: args.position.clone(),
        unsprung_mass_kg: args.unsprung_mass_kg,
        contact_stiffness_n_per_m: args.contact_stiffness_n_per_m,
        lateral_creepage: args.lateral_creepage,
        friction: args.friction,
        min_wavelength_m: args.min_wavelength_mm * 1e-3,
        max_wavelength_m: args.max_wavelength_mm * 1e-3,
    };
    Ok(corrugation::dynamics::wavelength::predict(
        &options,
        mean_speed_m_s,
    )?)
}

/// Writes Fig. 17 (STEM_fig17_normal_force) and Fig. 16 (STEM_fig16_impedance_ratio).
pub fn write_figures(p: &Prediction, stem: &Path) -> Result<()> {
    for (suffix, chart) in p.charts() {
        chart.write(&crate::cmd::fit_receptance::with_suffix(stem, suffix))?;
    }
    Ok(())
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let mean = site.speed()?.mean();
    let p = predict(&args, mean)?;
    if let Some(stem) = &args.plot {
        write_figures(&p, stem)?;
    }
    let max_lin = p.max_ratio(p.damping_linear_ns_per_m);
    let max_sat = p.max_ratio(p.damping_saturated_ns_per_m);
    if args.output.json {
        return print_json(&json!({
            "dominant_frequency_hz": p.dominant.frequency_hz,
            "dominant_wavelength_m": p.dominant_wavelength_m,
            "peak_at_band_edge": p.dominant.at_band_edge,
            "mean_speed_kmh": ms_to_kmh(mean),
            "unsprung_mass_kg": p.coupling.unsprung_mass_kg,
            "contact_stiffness_n_per_m": p.coupling.contact_stiffness_n_per_m,
            "band_hz": [p.band_hz.0, p.band_hz.1],
            "lateral_contact_damping_linear_ns_per_m": p.damping_linear_ns_per_m,
            "lateral_contact_damping_saturated_ns_per_m": p.damping_saturated_ns_per_m,
            "max_impedance_ratio_linear": max_lin,
            "max_impedance_ratio_saturated": max_sat,
        }));
    }
    print_table(
        &["quantity", "value"],
        &[
            vec![
                "dominant frequency (Hz)".into(),
                sci(p.dominant.frequency_hz),
            ],
            vec![
                "dominant wavelength (mm)".into(),
                sci(p.dominant_wavelength_m * 1e3),
            ],
            vec!["mean speed (km/h)".into(), sci(ms_to_kmh(mean))],
            vec![
                "contact stiffness (N/m)".into(),
                sci(p.coupling.contact_stiffness_n_per_m),
            ],
            vec!["max |Z|/c, linear Kalker".into(), sci(max_lin)],
            vec!["max |Z|/c, Vermeulen-Johnson".into(), sci(max_sat)],
        ],
    );
    if p.dominant.at_band_edge {
        println!("note: the maximum is at an edge of the band (no interior peak)");
    }
    Ok(())
}
