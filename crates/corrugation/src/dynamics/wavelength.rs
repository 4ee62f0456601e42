//! Dominant corrugation frequency and wavelength from the vertical rail receptance
//! coupled with the unsprung mass and the Hertz contact stiffness (Appendix A,
//! Eq. 12, Fig. 17), and the ratio of the lateral rail impedance to the lateral
//! contact damping (Fig. 16): the workflow of the `wavelength` command.

use crate::dynamics::coupling::{
    lateral_contact_damping, lateral_impedance_ratio, vermeulen_johnson_gradient, ContactPoint,
    DominantFrequency, VerticalCoupling,
};
use crate::dynamics::{appendix_b, ModalReceptance, RailReceptance, RailSet, SdofTerm};
use crate::error::{Error, Result};
use crate::plot::{Chart, Series};

/// Inputs of the prediction; [`Default`] is the case study (Appendix B bay average,
/// 800 kg, Hertz stiffness, creepage wheelbase/(2R), μ = 0.3, 30–300 mm).
#[derive(Debug, Clone)]
pub struct WavelengthOptions {
    /// Vertical rail receptance; `None`: the Appendix B set at `position`.
    pub vertical: Option<RailReceptance>,
    /// Lateral rail receptance; `None`: the Appendix B set at `position`.
    pub lateral: Option<RailReceptance>,
    /// Position of the Appendix B sets: midspan | sleeper | average (bay average).
    pub position: String,
    pub unsprung_mass_kg: f64,
    /// Contact stiffness (N/m); `None`: Hertz at the case-study contact.
    pub contact_stiffness_n_per_m: Option<f64>,
    pub lateral_creepage: f64,
    pub friction: f64,
    pub min_wavelength_m: f64,
    pub max_wavelength_m: f64,
}

impl Default for WavelengthOptions {
    fn default() -> Self {
        WavelengthOptions {
            vertical: None,
            lateral: None,
            position: "average".into(),
            unsprung_mass_kg: 800.0,
            contact_stiffness_n_per_m: None,
            lateral_creepage: 2.5 / (2.0 * 242.0),
            friction: 0.3,
            min_wavelength_m: 0.030,
            max_wavelength_m: 0.300,
        }
    }
}

/// Everything the prediction computes.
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
        other => {
            return Err(Error::param(
                "position",
                format!("\"{other}\" (midspan | sleeper | average)"),
            ))
        }
    }))
}

/// Runs the prediction at the mean speed `mean_speed_m_s`.
pub fn predict(o: &WavelengthOptions, mean_speed_m_s: f64) -> Result<Prediction> {
    let contact = ContactPoint::case_study();
    let stiffness = match o.contact_stiffness_n_per_m {
        Some(k) => k,
        None => contact.hertz()?.stiffness_n_per_m,
    };
    let receptance = |given: &Option<RailReceptance>, vertical: bool| match given {
        Some(r) => Ok(r.clone()),
        None => modal_set(vertical, &o.position),
    };
    let vertical = receptance(&o.vertical, true)?;
    let lateral = receptance(&o.lateral, false)?;
    let coupling = VerticalCoupling::new(vertical, o.unsprung_mass_kg, stiffness)?;
    if !(o.min_wavelength_m > 0.0 && o.max_wavelength_m > o.min_wavelength_m) {
        return Err(Error::param(
            "min_wavelength_mm",
            "invalid wavelength band: need 0 < min < max wavelength",
        ));
    }
    let band_hz = (
        mean_speed_m_s / o.max_wavelength_m,
        mean_speed_m_s / o.min_wavelength_m,
    );
    let dominant = coupling.dominant_frequency(band_hz.0, band_hz.1)?;
    let k0 = contact.lateral_creep_coefficient_n()?;
    let saturated =
        vermeulen_johnson_gradient(k0, o.friction, contact.normal_force_n, o.lateral_creepage)?;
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

    /// Fig. 17 and Fig. 16 with the suffixes of their file names.
    pub fn charts(&self) -> Vec<(&'static str, Chart)> {
        let fig17 = Chart {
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
        };
        let fig16 = Chart {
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
        };
        vec![
            ("_fig17_normal_force", fig17),
            ("_fig16_impedance_ratio", fig16),
        ]
    }
}
