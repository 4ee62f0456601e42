//! `wavelength`: dominant corrugation frequency and wavelength from the vertical rail
//! receptance coupled with the unsprung mass and the Hertz contact stiffness
//! (Appendix A, Eq. 12, Fig. 17), and the ratio of the lateral rail impedance to the
//! lateral contact damping (Fig. 16). Without arguments: the case-study site
//! (Appendix B modes, bay average of mid-span and on-sleeper receptances).

use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::dynamics::coupling::{
    lateral_contact_damping, lateral_impedance_ratio, vermeulen_johnson_gradient, ContactPoint,
    DominantFrequency, VerticalCoupling,
};
use corrugation::dynamics::{appendix_b, ModalReceptance, RailReceptance, RailSet, SdofTerm};
use corrugation::plot::{Chart, Series};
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

/// Everything the command computes.
pub struct Prediction {
    pub coupling: VerticalCoupling,
    pub lateral: RailReceptance,
    pub band_hz: (f64, f64),
    pub dominant: DominantFrequency,
    pub dominant_wavelength_m: f64,
    /// Contact damping from Kalker's linear coefficient (small creep) and from
    /// Vermeulen–Johnson at the steady creepage (Ns/m).
    pub damping_linear_ns_per_m: f64,
    pub damping_saturated_ns_per_m: f64,
}

/// The Appendix B receptance at `position` (midspan | sleeper | average).
pub fn modal_set(vertical: bool, position: &str) -> Result<RailReceptance> {
    let (mid, sl) = if vertical {
        (RailSet::VerticalMidspan, RailSet::VerticalSleeper)
    } else {
        (RailSet::LateralMidspan, RailSet::LateralSleeper)
    };
    let halve = |r: ModalReceptance| {
        ModalReceptance::new(
            r.terms
                .iter()
                .map(|t| SdofTerm {
                    mass_kg: 2.0 * t.mass_kg,
                    stiffness_n_per_m: 2.0 * t.stiffness_n_per_m,
                    damping_ns_per_m: 2.0 * t.damping_ns_per_m,
                })
                .collect(),
        )
    };
    Ok(RailReceptance::Modal(match position {
        "midspan" => appendix_b(mid),
        "sleeper" => appendix_b(sl),
        // ½(R_mid + R_sleeper): each term scaled by ½, i.e. m, k, c doubled.
        "average" => {
            let mut terms = halve(appendix_b(mid)).terms;
            terms.extend(halve(appendix_b(sl)).terms);
            ModalReceptance::new(terms)
        }
        other => anyhow::bail!("invalid `--position`: \"{other}\" (midspan | sleeper | average)"),
    }))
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

/// Runs the prediction for `args` and the site's mean speed.
pub fn predict(args: &Args, mean_speed_m_s: f64) -> Result<Prediction> {
    let contact = ContactPoint::case_study();
    let stiffness = match args.contact_stiffness_n_per_m {
        Some(k) => k,
        None => contact.hertz()?.stiffness_n_per_m,
    };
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
    let vertical = load(&args.vertical_receptance, true, &args.position, band_hz)?;
    let lateral = load(&args.lateral_receptance, false, &args.position, band_hz)?;
    let coupling = VerticalCoupling::new(vertical, args.unsprung_mass_kg, stiffness)?;
    let dominant = coupling.dominant_frequency(band_hz.0, band_hz.1)?;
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
            .map(|f| (f, self.coupling.force_per_profile(f).norm()))
            .collect()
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
    let p = predict(&args, mean)?;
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
