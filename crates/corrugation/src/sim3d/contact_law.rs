//! Thin contact adapter of the 3D model (Hertz normal contact, Polach creep forces
//! with falling friction, frictional power).
//!
//! The project's contact module (`crate::contact`, branch `contact`) was not available
//! when this was written; this adapter implements what the 3D model needs with the
//! same published ingredients, and is the single place to switch over:
//! - Hertz: constants from `crate::contact::hertz` (exact elliptic integrals; merged
//!   from branch `contact`), scaled with the load exactly (a, b ∝ N^{1/3}, δ ∝ N^{2/3}).
//! - Kalker c11, c22 from `crate::contact::kalker` (ν = 0.25, Kalker 1990 Table E.3).
//! - Polach (2005): F = (2 N μ/π)(k_A ε/(1+(k_A ε)²) + arctan(k_S ε)),
//!   ε = (2/3) C π a² b s /(N μ), C = 3 G c/(8 a), falling friction
//!   μ = μ0 ((1−A) e^{−B w} + A), w the slip velocity, A = μ∞/μ0.
//!   Spin creepage is neglected on the tread (conicity 0.05: spin ≈ 0.1 1/m).

/// Steel.
pub const YOUNG_PA: f64 = 210e9;
pub const POISSON: f64 = 0.3;
pub const SHEAR_PA: f64 = YOUNG_PA / (2.0 * (1.0 + POISSON));
/// Polach's reduction factors for dry contact (Polach 2005).
pub const POLACH_KA: f64 = 1.0;
pub const POLACH_KS: f64 = 0.4;

/// Poisson ratio of Kalker's coefficient column used by the 3D model (Kalker 1990,
/// Table E.3, ν = 0.25; the project's `contact::kalker` table).
const KALKER_POISSON: f64 = 0.25;

/// Load of the reference Hertz solution (N); any positive value gives the same constants.
pub const HERTZ_REFERENCE_LOAD_N: f64 = 6e4;

fn exact_hertz(g: ContactGeometry, n: f64) -> crate::Result<crate::contact::hertz::HertzContact> {
    use crate::contact::hertz::{hertz, Curvatures};
    let curv = Curvatures::from_radii(
        g.wheel_radius,
        f64::INFINITY,
        f64::INFINITY,
        g.rail_transverse_radius,
    )?;
    hertz(curv, n, &crate::contact::Material::new(SHEAR_PA, POISSON)?)
}

/// Geometry of one contact: principal radii (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Wheel rolling radius (curvature in the rolling direction).
    pub wheel_radius: f64,
    /// Rail head transverse radius (curvature across the rail).
    pub rail_transverse_radius: f64,
}

/// Hertz constants of a contact, fixed for a geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// N = c_h δ^{3/2}.
    pub c_h: f64,
    /// a = a_coef N^{1/3} (rolling direction), b = b_coef N^{1/3}.
    pub a_coef: f64,
    pub b_coef: f64,
    /// Kalker coefficients for this ellipse.
    pub c11: f64,
    pub c22: f64,
}

impl Hertz {
    /// Exact constants from the project's contact module (elliptic integrals): Hertz
    /// scales exactly as a, b ∝ N^{1/3}, δ ∝ N^{2/3}, so one solution at a reference
    /// load fixes them for every load. Kalker's c11, c22 from `contact::kalker`.
    pub fn new(g: ContactGeometry) -> crate::Result<Self> {
        let exact = exact_hertz(g, HERTZ_REFERENCE_LOAD_N)?;
        let c = HERTZ_REFERENCE_LOAD_N.cbrt();
        let kalker =
            crate::contact::kalker::kalker_coefficients(exact.a_m, exact.b_m, KALKER_POISSON)?;
        Ok(Hertz {
            c_h: HERTZ_REFERENCE_LOAD_N / exact.approach_m.powf(1.5),
            a_coef: exact.a_m / c,
            b_coef: exact.b_m / c,
            c11: kalker.c11,
            c22: kalker.c22,
        })
    }

    /// Normal force (N) for penetration δ (m); zero without contact.
    #[inline]
    pub fn normal_force(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            self.c_h * delta * delta.sqrt()
        } else {
            0.0
        }
    }

    /// Penetration (m) carrying N.
    pub fn penetration(&self, n: f64) -> f64 {
        (n.max(0.0) / self.c_h).powf(2.0 / 3.0)
    }

    /// Linearised contact stiffness dN/dδ = 1.5 N/δ (N/m).
    pub fn stiffness(&self, n: f64) -> f64 {
        1.5 * self.c_h.powf(2.0 / 3.0) * n.max(0.0).cbrt()
    }

    /// Semi-axes (a rolling, b lateral) at N.
    pub fn semi_axes(&self, n: f64) -> (f64, f64) {
        let c = n.max(0.0).cbrt();
        (self.a_coef * c, self.b_coef * c)
    }
}

/// Friction law: falling friction between peak μ0 and high-creep μ∞.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    pub peak: f64,
    pub high_creep: f64,
    /// B (s/m).
    pub decay: f64,
}

impl Friction {
    /// μ at slip velocity w (m/s).
    #[inline]
    pub fn mu(&self, w: f64) -> f64 {
        let a = self.high_creep / self.peak;
        self.peak * ((1.0 - a) * (-self.decay * w).exp() + a)
    }
}

/// Tangential forces on the wheel (opposing the creepage) and frictional power.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CreepForces {
    pub fx: f64,
    pub fy: f64,
    /// Frictional power of the longitudinal and lateral parts (W, ≥ 0).
    pub power_long: f64,
    pub power_lat: f64,
    /// Contact semi-axes (m).
    pub a: f64,
    pub b: f64,
}

/// Polach creep forces for creepages (νx, νy) at normal force N and speed V.
#[inline]
pub fn creep_forces(h: &Hertz, fr: &Friction, n: f64, nu_x: f64, nu_y: f64, v: f64) -> CreepForces {
    if n <= 0.0 {
        return CreepForces::default();
    }
    let (a, b) = h.semi_axes(n);
    let s = (nu_x * nu_x + nu_y * nu_y).sqrt();
    if s < 1e-14 {
        return CreepForces {
            a,
            b,
            ..Default::default()
        };
    }
    let mu = fr.mu(s * v);
    let c_dir = ((h.c11 * nu_x / s).powi(2) + (h.c22 * nu_y / s).powi(2)).sqrt();
    let c = 3.0 * SHEAR_PA * c_dir / (8.0 * a);
    let eps = 2.0 / 3.0 * c * std::f64::consts::PI * a * a * b * s / (n * mu);
    let ka = POLACH_KA * eps;
    let f = 2.0 * n * mu / std::f64::consts::PI * (ka / (1.0 + ka * ka) + (POLACH_KS * eps).atan());
    let fx = -f * nu_x / s;
    let fy = -f * nu_y / s;
    CreepForces {
        fx,
        fy,
        power_long: -fx * nu_x * v,
        power_lat: -fy * nu_y * v,
        a,
        b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hertz() -> Hertz {
        Hertz::new(ContactGeometry {
            wheel_radius: 0.421,
            rail_transverse_radius: 0.3,
        })
        .unwrap()
    }

    #[test]
    fn circular_contact_is_the_sphere_solution() {
        // Crossed cylinders of equal radius R: a circle, as a sphere of radius R on a
        // plane, a = (3NR/(4E*))^{1/3}, δ = a²/R (Johnson 1985, Eq. 4.22-4.23).
        let h = Hertz::new(ContactGeometry {
            wheel_radius: 0.5,
            rail_transverse_radius: 0.5,
        })
        .unwrap();
        let n = 5e4;
        let e_star = YOUNG_PA / (2.0 * (1.0 - POISSON * POISSON));
        let r_e = 0.5;
        let a = (3.0 * n * r_e / (4.0 * e_star)).cbrt();
        let (aa, bb) = h.semi_axes(n);
        assert!((aa / a - 1.0).abs() < 1e-9 && (bb / a - 1.0).abs() < 1e-9);
        // δ = a²/R_e.
        assert!((h.penetration(n) / (a * a / r_e) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn adapter_hertz_agrees_with_the_contact_module() {
        // crate::contact::hertz at other loads: the adapter scales one reference
        // solution with N^{1/3}, N^{2/3}; Hertz theory makes that exact, so agreement
        // to rounding (1e-9) at 3 loads checks the scaling and the wiring.
        use crate::contact::hertz::{hertz, Curvatures};
        use crate::contact::Material;
        let mat = Material::new(SHEAR_PA, POISSON).unwrap();
        for (rw, rr) in [(0.421, 0.3), (0.428, GAUGE_CORNER_TEST_M), (0.5, 0.5)] {
            let ours = Hertz::new(ContactGeometry {
                wheel_radius: rw,
                rail_transverse_radius: rr,
            })
            .unwrap();
            let curv = Curvatures::from_radii(rw, f64::INFINITY, f64::INFINITY, rr).unwrap();
            for n in [1e4, 4.5e4, 9e4] {
                let exact = hertz(curv, n, &mat).unwrap();
                let (a, b) = ours.semi_axes(n);
                assert!((a / exact.a_m - 1.0).abs() < 1e-9, "a {a} vs {}", exact.a_m);
                assert!((b / exact.b_m - 1.0).abs() < 1e-9, "b {b} vs {}", exact.b_m);
                let d = ours.penetration(n);
                assert!(
                    (d / exact.approach_m - 1.0).abs() < 1e-9,
                    "δ {d} vs {}",
                    exact.approach_m
                );
            }
        }
    }

    /// Gauge-corner radius of the flange contact in the vehicle model (slender ellipse:
    /// the equivalent sphere is within 5 % there).
    const GAUGE_CORNER_TEST_M: f64 = 0.013;

    #[test]
    fn small_creep_slope_and_saturation() {
        let h = hertz();
        let fr = Friction {
            peak: 0.6,
            high_creep: 0.3,
            decay: 0.6,
        };
        let n = 6e4;
        let (a, b) = h.semi_axes(n);
        // Polach's initial slope = (k_A + k_S)/2 · Kalker's G a b c22 (from the series
        // of the formula at ε → 0).
        let nu = 1e-7;
        let f = creep_forces(&h, &fr, n, 0.0, nu, 15.0);
        let kalker = SHEAR_PA * a * b * h.c22 * nu;
        let expect = 0.5 * (POLACH_KA + POLACH_KS) * kalker;
        assert!((-f.fy / expect - 1.0).abs() < 1e-4, "{} {}", f.fy, expect);
        // Full sliding: |F| → μ(w) N as ε → ∞ (arctan → π/2); the adhesion term and
        // arctan's remainder 1/(k_S ε) make it at most 2 % lower at ν = 0.5.
        let f = creep_forces(&h, &fr, n, 0.0, 0.5, 15.0);
        let mu_n = fr.mu(0.5 * 15.0) * n;
        assert!(-f.fy <= mu_n && -f.fy > 0.98 * mu_n, "{} {}", f.fy, mu_n);
        assert!(fr.mu(0.0) == 0.6 && (fr.mu(1e3) - 0.3).abs() < 1e-12);
        // Power = −F·ν V ≥ 0.
        assert!(f.power_lat > 0.0 && f.power_long == 0.0);
    }
}
