//! `wavelength`: dominant corrugation frequency and wavelength from the vertical rail
//! receptance coupled with the unsprung mass and the Hertz contact stiffness
//! (Appendix A, Eq. 12, Fig. 17), and the ratio of the lateral rail impedance to the
//! lateral contact damping (Fig. 16). Without arguments: the case-study site's 3D
//! rail modes with the 3D model's own sleeper-bay interpolation (`model_3d.
//! bay_interpolation`) and unsprung mass per contact (`wheelset.
//! unsprung_mass_per_contact_kg`), the force spectrum as the rms over the bay.

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::dynamics::coupling::{
    lateral_contact_damping, lateral_impedance_ratio, vermeulen_johnson_gradient, BayCoupling,
    ContactPoint, DominantFrequency, VerticalCoupling,
};
use corrugation::dynamics::{ModalReceptance, RailReceptance, SdofTerm};
use corrugation::plot::{Chart, Series};
use corrugation::sim3d::params::Sim3dParams;
use corrugation::sim3d::track::ModalTrack;
use corrugation::sim3d::vehicle::Vehicle;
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

/// Everything the command computes.
pub struct Prediction {
    /// The one-wheel system at the chosen position (for `average`: at mid-bay).
    pub coupling: VerticalCoupling,
    /// For `average`: the system at positions along the bay (the spectrum is their rms).
    pub bay: Option<BayCoupling>,
    pub lateral: RailReceptance,
    pub band_hz: (f64, f64),
    pub dominant: DominantFrequency,
    pub dominant_wavelength_m: f64,
    /// The sleeper-bay interpolation used (none for measured or single-position sets).
    pub interpolation: Option<&'static str>,
    /// Contact damping from Kalker's linear coefficient (small creep) and from
    /// Vermeulen–Johnson at the steady creepage (Ns/m).
    pub damping_linear_ns_per_m: f64,
    pub damping_saturated_ns_per_m: f64,
}

/// Positions along one bay for the `average` spectrum (the bay weight sin²(πξ) is
/// smooth: 64 positions resolve its rms to round-off for 5-mode sets).
pub const BAY_POSITIONS: usize = 64;

/// The site's 3D rail tracks and unsprung mass per contact, or the embedded
/// Appendix B sets with the default interpolation when the site has no 3D sections.
fn site_tracks(site: &corrugation::site::Site) -> (ModalTrack, ModalTrack, f64) {
    let parsed = Sim3dParams::from_raw(&site.raw).ok();
    let p = parsed.clone().unwrap_or_else(Sim3dParams::case_study);
    let mass = match &parsed {
        // No 3D model: Appendix B's wheelset mass as the unsprung mass per wheel.
        None => p.wheelset.mass,
        Some(q) => q.wheelset.unsprung_mass_per_contact.unwrap_or_else(|| {
            // The rigid wheelset's point mass at one contact, as the 3D model has it.
            let b = q.curve.contact_half_spacing;
            Vehicle::new(q, 15.0)
                .map(|v| 1.0 / (1.0 / v.heave_mass + b * b / v.roll_inertia))
                .unwrap_or(q.wheelset.mass / 2.0)
        }),
    };
    let track = |mid: &[corrugation::sim3d::params::ModalTerm],
                 sl: &[corrugation::sim3d::params::ModalTerm]| {
        ModalTrack::with_interpolation(
            mid.to_vec(),
            sl.to_vec(),
            p.curve.sleeper_spacing,
            p.model.bay_interpolation,
        )
    };
    (
        track(&p.rail.vertical_midspan, &p.rail.vertical_sleeper),
        track(&p.rail.lateral_midspan, &p.rail.lateral_sleeper),
        mass,
    )
}

/// The rail receptance of `track` at `position` (midspan | sleeper | mid-bay, or
/// average: the mid-bay set, the spectrum then being the bay rms).
pub fn modal_set(track: &ModalTrack, position: &str) -> Result<RailReceptance> {
    let w = match position {
        "midspan" => 1.0,
        "sleeper" => 0.0,
        "mid-bay" | "average" => 0.5,
        other => anyhow::bail!(
            "invalid `--position`: \"{other}\" (average | mid-bay | midspan | sleeper)"
        ),
    };
    let terms = track
        .equivalent_terms(w)
        .iter()
        .map(|t| SdofTerm::new(t.mass, t.stiffness, t.damping))
        .collect::<corrugation::Result<Vec<_>>>()?;
    Ok(RailReceptance::Modal(ModalReceptance::new(terms)))
}

fn load(path: &Option<PathBuf>, track: &ModalTrack, position: &str) -> Result<RailReceptance> {
    match path {
        Some(p) => Ok(RailReceptance::Measured(
            corrugation::io::read_receptance(p)
                .with_context(|| format!("cannot read receptance {}", p.display()))?,
        )),
        None => modal_set(track, position),
    }
}

/// Runs the prediction for `args` and the site's mean speed.
pub fn predict(args: &Args, mean_speed_m_s: f64) -> Result<Prediction> {
    predict_for(args, &args.site.load()?, mean_speed_m_s)
}

/// As `predict`, for a loaded site.
pub fn predict_for(
    args: &Args,
    site: &corrugation::site::Site,
    mean_speed_m_s: f64,
) -> Result<Prediction> {
    let contact = ContactPoint::case_study();
    let stiffness = match args.contact_stiffness_n_per_m {
        Some(k) => k,
        None => contact.hertz()?.stiffness_n_per_m,
    };
    let (vertical_track, lateral_track, site_mass) = site_tracks(site);
    let mass = args.unsprung_mass_kg.unwrap_or(site_mass);
    let vertical = load(&args.vertical_receptance, &vertical_track, &args.position)?;
    let lateral = load(&args.lateral_receptance, &lateral_track, &args.position)?;
    let coupling = VerticalCoupling::new(vertical, mass, stiffness)?;
    let bay = (args.position == "average" && args.vertical_receptance.is_none())
        .then(|| vertical_track.bay_coupling(mass, stiffness, BAY_POSITIONS))
        .transpose()?;
    if !(args.min_wavelength_mm > 0.0 && args.max_wavelength_mm > args.min_wavelength_mm) {
        anyhow::bail!(
            "invalid wavelength band: need 0 < --min-wavelength-mm < --max-wavelength-mm"
        );
    }
    let band_hz = (
        mean_speed_m_s / (args.max_wavelength_mm * 1e-3),
        mean_speed_m_s / (args.min_wavelength_mm * 1e-3),
    );
    let dominant = match &bay {
        Some(b) => b.dominant_frequency(band_hz.0, band_hz.1)?,
        None => coupling.dominant_frequency(band_hz.0, band_hz.1)?,
    };
    let interpolation = (args.vertical_receptance.is_none()
        && matches!(args.position.as_str(), "average" | "mid-bay"))
    .then(|| vertical_track.interpolation.name());
    let k0 = contact.lateral_creep_coefficient_n()?;
    let saturated = vermeulen_johnson_gradient(
        k0,
        args.friction,
        contact.normal_force_n,
        args.lateral_creepage,
    )?;
    Ok(Prediction {
        dominant_wavelength_m: mean_speed_m_s / dominant.frequency_hz,
        coupling,
        bay,
        interpolation,
        lateral,
        band_hz,
        dominant,
        damping_linear_ns_per_m: lateral_contact_damping(k0, mean_speed_m_s)?,
        // A saturated contact has no creep stiffness left; keep c > 0 for the ratio.
        damping_saturated_ns_per_m: lateral_contact_damping(
            saturated.max(1e-9 * k0),
            mean_speed_m_s,
        )?,
    })
}

impl Prediction {
    /// (f, |P/z|) over the band (Fig. 17).
    pub fn force_spectrum(&self, n: usize) -> Vec<(f64, f64)> {
        let (lo, hi) = (self.band_hz.0 * 0.5, self.band_hz.1 * 1.5);
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .map(|f| (f, self.force_per_profile(f)))
            .collect()
    }

    /// |P/z| (N/m) at f: the bay rms for `average`, else the one position's.
    pub fn force_per_profile(&self, f: f64) -> f64 {
        match &self.bay {
            Some(b) => b.force_per_profile_rms(f),
            None => self.coupling.force_per_profile(f).norm(),
        }
    }

    /// (f, |Z_l|/c) over the band for contact damping `c` (Fig. 16).
    pub fn impedance_ratio(&self, c: f64, n: usize) -> Vec<(f64, f64)> {
        let (lo, hi) = self.band_hz;
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .map(|f| (f, lateral_impedance_ratio(&self.lateral, c, f)))
            .collect()
    }

    /// Largest |Z_l|/c in the band.
    pub fn max_ratio(&self, c: f64) -> f64 {
        self.impedance_ratio(c, 2000)
            .iter()
            .map(|p| p.1)
            .fold(0.0, f64::max)
    }

    pub fn write_figures(&self, stem: &Path) -> Result<()> {
        let with = |s: &str| crate::cmd::fit_receptance::with_suffix(stem, s);
        Chart {
            title: "Dynamic normal contact force per unit profile (Fig. 17)".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|P/z| (MN/m)".into(),
            series: vec![Series::line(
                format!(
                    "unsprung mass {:.0} kg, k_c {:.2} GN/m; peak {:.1} Hz",
                    self.coupling.unsprung_mass_kg,
                    self.coupling.contact_stiffness_n_per_m * 1e-9,
                    self.dominant.frequency_hz
                ),
                self.force_spectrum(1200)
                    .into_iter()
                    .map(|(f, p)| (f, p * 1e-6))
                    .collect(),
            )],
            x_log: false,
            y_log: false,
        }
        .write(&with("_fig17_normal_force"))?;
        Chart {
            title: "Lateral rail impedance / lateral contact damping (Fig. 16)".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|Z_rail| / c_contact (-)".into(),
            series: vec![
                Series::line(
                    "linear Kalker (small creep)",
                    self.impedance_ratio(self.damping_linear_ns_per_m, 800),
                ),
                Series::dashed(
                    "Vermeulen-Johnson at the steady creepage",
                    self.impedance_ratio(self.damping_saturated_ns_per_m, 800),
                ),
                Series::dashed(
                    "ratio = 1",
                    vec![(self.band_hz.0, 1.0), (self.band_hz.1, 1.0)],
                ),
            ],
            x_log: false,
            y_log: true,
        }
        .write(&with("_fig16_impedance_ratio"))?;
        Ok(())
    }
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let mean = site.speed()?.mean();
    let p = predict_for(&args, &site, mean)?;
    if let Some(stem) = &args.plot {
        p.write_figures(stem)?;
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
