//! Nonlinear option of the 2D model (`--contact hertz`): the physical parameters
//! behind Kb and Kc, a Hertz normal force with loss of contact, and wear from each
//! sample's frictional power.
//!
//! Mapping to the linear model (Appendix A):
//! - contact stiffness at the static load, k_c = dP/dδ = 3P₀/(2δ₀) for
//!   P = C_H δ^{3/2} with C_H = P₀/δ₀^{3/2};
//! - Eq. (24), Kcᵢ = k_c (1 − pᵢ)²/(mᵢ ωᵢ²): only the combination (1 − pᵢ)²/mᵢ enters
//!   the 2D dynamics (with uᵢ = (1 − pᵢ) y_vi), and it follows from the site's Kcᵢ as
//!   (1 − pᵢ)²/mᵢ = Kcᵢ ωᵢ²/k_c;
//! - Eq. (21), Kb = Δz₀ C_ξP k_c / P₀: the steady wear per pass follows from the site's
//!   Kb as Δz₀ = Kb P₀/(C_ξP k_c).
//!
//! The modal equations are Eq. (6) with the full contact force,
//!
//!   üᵢ + 2ζᵢωᵢu̇ᵢ + ωᵢ²uᵢ = −Kcᵢωᵢ² e,   e = (P(δ) − P₀)/k_c − Σⱼ uⱼ,
//!   δ = δ₀ + Σⱼ uⱼ + z,   P(δ) = C_H max(δ, 0)^{3/2}
//!
//! (ωᵢ is the coupled frequency, which already holds the linear contact stiffness,
//! hence the −Σuⱼ), and the wear of Eq. (13) with the frictional power taken as
//! Ẇ ∝ P^{C_ξP}, the form whose linearisation is Eq. (19) (ΔẆ/Ẇ = C_ξP ΔP/P₀) and
//! which vanishes without contact:
//!
//!   z ← z + A Δz₀ [(P/P₀)^{C_ξP} − 1].
//!
//! (The uniform mean wear Δz₀ is removed, as in the linear model.) For |e| ≪ δ₀,
//! P − P₀ ≈ k_c(Σu + z) and the model is Eq. (20) again (tested). The input e is
//! held piecewise linear as in the linear kernel; as e_{k+1} depends on u_{k+1},
//! each step solves that scalar dependence by fixed-point iteration (the
//! dependence is through Γb ~ (ωh)², so three iterations reach rounding).

use super::kernel::{Hold, StateStep};
use crate::error::{require_positive, Result};
use crate::growth::GrowthModel;

/// Physical contact parameters behind Kb and Kc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Static wheel load P₀ (N).
    pub static_load_n: f64,
    /// Static Hertz compression δ₀ (m).
    pub static_deflection_m: f64,
    /// Creep-force sensitivity C_ξP of Eq. (10) (here: exponent of the frictional
    /// power in P).
    pub creep_coefficient: f64,
}

impl Default for HertzContact {
    /// P₀ = 62.8 kN: (20 t wagon + 4 t bogie)/4 wheels + half an 800 kg wheelset
    /// (case-study data); δ₀ = 0.1 mm, the order of a wheel–rail Hertz compression at
    /// that load (k_c ≈ 0.94 GN/m); C_ξP = 1, frictional power ∝ normal load.
    fn default() -> Self {
        HertzContact {
            static_load_n: 6400.0 * 9.81,
            static_deflection_m: 1.0e-4,
            creep_coefficient: 1.0,
        }
    }
}

impl HertzContact {
    pub fn validate(&self) -> Result<()> {
        require_positive("static_load_kn", self.static_load_n)?;
        require_positive("static_deflection_um", self.static_deflection_m)?;
        require_positive("creep_coefficient", self.creep_coefficient)?;
        Ok(())
    }

    /// k_c = 3P₀/(2δ₀) (N/m).
    pub fn contact_stiffness(&self) -> f64 {
        1.5 * self.static_load_n / self.static_deflection_m
    }

    /// Δz₀ = Kb P₀/(C_ξP k_c) (m per wheelset pass), from Eq. (21).
    pub fn steady_wear_per_pass(&self, kb: f64) -> f64 {
        kb * self.static_load_n / (self.creep_coefficient * self.contact_stiffness())
    }

    /// (1 − pᵢ)²/mᵢ = Kcᵢ ωᵢ²/k_c (1/kg), from Eq. (24).
    pub fn modal_factor(&self, kc: f64, omega: f64) -> f64 {
        kc * omega * omega / self.contact_stiffness()
    }

    /// P(δ)/P₀ = (max(δ, 0)/δ₀)^{3/2}.
    fn load_ratio(&self, delta: f64) -> f64 {
        let r = delta.max(0.0) / self.static_deflection_m;
        r * r.sqrt()
    }

    /// One pass at time step `h` (s), in place, standing for `accel` passes.
    pub fn pass(&self, model: &GrowthModel, z: &mut [f64], h: f64, accel: f64) {
        let steps: Vec<StateStep> = model
            .modes
            .iter()
            .map(|m| StateStep::new(m.kc, m.omega, m.zeta, h, Hold::FirstOrder))
            .collect();
        let kc = self.contact_stiffness();
        let d0 = self.static_deflection_m;
        let p0_over_kc = self.static_load_n / kc;
        let wear = accel * self.steady_wear_per_pass(model.kb);
        // Equivalent input e(Σu, z) and the wear of one sample.
        let input =
            |sum_u: f64, zk: f64| p0_over_kc * (self.load_ratio(d0 + sum_u + zk) - 1.0) - sum_u;
        let mut x = vec![[0.0f64; 2]; steps.len()];
        let mut e_prev = input(0.0, z[0]);
        let mut sum_u = 0.0;
        for (k, zk) in z.iter_mut().enumerate() {
            if k > 0 {
                // Free part of the step (without the Γb e_{k+1} term).
                let free: Vec<[f64; 2]> = steps
                    .iter()
                    .zip(&x)
                    .map(|(s, xi)| {
                        [
                            s.phi[0][0] * xi[0] + s.phi[0][1] * xi[1] + s.ga[0] * e_prev,
                            s.phi[1][0] * xi[0] + s.phi[1][1] * xi[1] + s.ga[1] * e_prev,
                        ]
                    })
                    .collect();
                let gb_sum: f64 = steps.iter().map(|s| s.gb[0]).sum();
                let free_sum: f64 = free.iter().map(|f| f[0]).sum();
                let mut e = input(sum_u, *zk);
                for _ in 0..3 {
                    e = input(free_sum + gb_sum * e, *zk);
                }
                for ((xi, f), s) in x.iter_mut().zip(&free).zip(&steps) {
                    *xi = [f[0] + s.gb[0] * e, f[1] + s.gb[1] * e];
                }
                sum_u = x.iter().map(|xi| xi[0]).sum();
                e_prev = e;
            }
            let ratio = self.load_ratio(d0 + sum_u + *zk);
            *zk += wear * (ratio.powf(self.creep_coefficient) - 1.0);
        }
    }
}
