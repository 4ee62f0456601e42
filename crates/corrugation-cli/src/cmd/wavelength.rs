//! `wavelength`: dominant corrugation frequency and wavelength from the vertical rail
//! receptance coupled with the unsprung mass and the Hertz contact stiffness
//! (Appendix A, Eq. 12, Fig. 17), and the ratio of the lateral rail impedance to the
//! lateral contact damping (Fig. 16). Without arguments: the case-study site's 3D
//! rail modes with the 3D model's own sleeper-bay interpolation (`model_3d.
//! bay_interpolation`) and unsprung mass per contact (`wheelset.
//! unsprung_mass_per_contact_kg`), the force spectrum as the rms over the bay.
//! The workflow is `corrugation::dynamics::wavelength`.

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::dynamics::wavelength::{WavelengthOptions, POSITIONS};
use corrugation::dynamics::RailReceptance;
use corrugation::sim3d::params::Sim3dParams;
use corrugation::units::ms_to_kmh;
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Measured vertical rail receptance CSV (default: the site's 3D modal set).
    #[arg(long, value_name = "FILE")]
    pub vertical_receptance: Option<PathBuf>,
    /// Measured lateral rail receptance CSV (default: the site's 3D modal set).
    #[arg(long, value_name = "FILE")]
    pub lateral_receptance: Option<PathBuf>,
    /// Rail position: average (rms of the force over the sleeper bay, the 3D model's
    /// interpolation) | mid-bay (the interpolated set halfway between sleeper and
    /// mid-span) | midspan | sleeper.
    #[arg(long, default_value = "average")]
    pub position: String,
    /// Unsprung mass per wheel (kg); default the site's 3D model: its
    /// `wheelset.unsprung_mass_per_contact_kg`, or the rigid wheelset's point mass
    /// 1/(1/M + b²/I) at one contact; Appendix B's 800 kg without 3D sections.
    #[arg(long)]
    pub unsprung_mass_kg: Option<f64>,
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

fn load(path: &Option<PathBuf>, band_hz: (f64, f64)) -> Result<Option<RailReceptance>> {
    path.as_ref()
        .map(|p| {
            let data = corrugation::io::read_receptance(p)
                .with_context(|| format!("cannot read receptance {}", p.display()))?;
            corrugation::io::require_rows(&data, p, Some(band_hz))?;
            Ok(RailReceptance::Measured(data))
        })
        .transpose()
}

/// Runs the prediction for `args`, the loaded site and its mean speed
/// (`corrugation::dynamics::wavelength::predict`).
pub fn predict_for(
    args: &Args,
    site: &corrugation::site::Site,
    mean_speed_m_s: f64,
) -> Result<Prediction> {
    if !POSITIONS.contains(&args.position.as_str()) {
        anyhow::bail!(
            "invalid `--position`: \"{}\" (average | mid-bay | midspan | sleeper)",
            args.position
        );
    }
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
        vertical: load(&args.vertical_receptance, band_hz)?,
        lateral: load(&args.lateral_receptance, band_hz)?,
        position: args.position.clone(),
        unsprung_mass_kg: args.unsprung_mass_kg,
        // A site without (valid) 3D sections: the embedded Appendix B sets.
        model_3d: Sim3dParams::from_raw(&site.raw).ok(),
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
    let p = predict_for(&args, &site, mean)?;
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
            "position": args.position,
            "bay_interpolation": p.interpolation,
            "bay_positions": p.bay.as_ref().map(|b| b.positions.len()),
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
                "unsprung mass per wheel (kg)".into(),
                sci(p.coupling.unsprung_mass_kg),
            ],
            vec![
                "rail position".into(),
                match (&p.bay, p.interpolation) {
                    (Some(_), Some(i)) => format!("rms over the sleeper bay ({i} interpolation)"),
                    (_, Some(i)) => format!("{} ({i} interpolation)", args.position),
                    _ => args.position.clone(),
                },
            ],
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
