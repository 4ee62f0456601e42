//! Hertz normal contact of two elastic bodies of the same material with an elliptic
//! contact area (Johnson, *Contact Mechanics*, 1985, §4.2, Eq. 4.39–4.41).
//!
//! With relative curvatures A (along x, the rolling direction) and B (along y),
//! semi-axes a ≥ b of the major/minor axis, eccentricity e² = 1 − (b/a)² and the
//! complete elliptic integrals K(e), E(e):
//!
//! ```text
//!   B/A   = ((a/b)² E − K) / (K − E)                (a along the smaller curvature)
//!   a³    = 3 P (K − E) / (2π E* A e²)               p0 = 3P / (2π a b)
//!   δ     = p0 b K / E*                              (approach)
//!   k_c   = dP/dδ = 3P / (2δ)                        (P ∝ δ^{3/2}, shape independent of P)
//! ```
//!
//! with E* = E / (2(1 − ν²)) = G / (1 − ν) for identical materials. K and E are computed
//! exactly by the arithmetic–geometric mean; K − E is summed directly from the AGM
//! terms, so there is no cancellation for nearly circular contacts. The classical
//! coefficients m, n (a = m·(3P(1−ν²)/(2E(A+B)))^{1/3}, cos β = |B − A|/(A + B)) are
//! returned for checking against the table in `data/hertz_m_n.csv`.

use super::Material;
use crate::error::{require_positive, Error, Result};
use std::f64::consts::PI;

/// Principal relative curvatures of the two surfaces (1/m), aligned with the rolling
/// direction x and the lateral direction y: A = ½(1/R1x + 1/R2x), B = ½(1/R1y + 1/R2y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curvatures {
    pub a_per_m: f64,
    pub b_per_m: f64,
}

impl Curvatures {
    /// From the principal radii of wheel and rail (m). A concave surface has a negative
    /// radius; a straight generator (rail longitudinally) is `f64::INFINITY`.
    pub fn from_radii(
        wheel_rolling_radius_m: f64,
        wheel_transverse_radius_m: f64,
        rail_longitudinal_radius_m: f64,
        rail_transverse_radius_m: f64,
    ) -> Result<Self> {
        let inv = |key: &str, r: f64| {
            if r.is_nan() || r == 0.0 {
                Err(Error::param(key, format!("must be non-zero, got {r}")))
            } else {
                Ok(1.0 / r)
            }
        };
        let c = Curvatures {
            a_per_m: 0.5
                * (inv("wheel_rolling_radius_m", wheel_rolling_radius_m)?
                    + inv("rail_longitudinal_radius_m", rail_longitudinal_radius_m)?),
            b_per_m: 0.5
                * (inv("wheel_transverse_radius_m", wheel_transverse_radius_m)?
                    + inv("rail_transverse_radius_m", rail_transverse_radius_m)?),
        };
        c.validate()?;
        Ok(c)
    }

    fn validate(&self) -> Result<()> {
        require_positive("curvature_a_per_m", self.a_per_m)?;
        require_positive("curvature_b_per_m", self.b_per_m)?;
        Ok(())
    }
}

/// Result of the Hertz problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Semi-axis in the rolling direction x (m).
    pub a_m: f64,
    /// Semi-axis in the lateral direction y (m).
    pub b_m: f64,
    /// Mutual approach of distant points (m).
    pub approach_m: f64,
    /// Maximum pressure p0 = 3P/(2πab) (Pa).
    pub max_pressure_pa: f64,
    /// Linearised normal contact stiffness dP/dδ = 3P/(2δ) at this load (N/m);
    /// the contact stiffness k_c of Eq. (12) and (24).
    pub stiffness_n_per_m: f64,
    /// Classical coefficient m (major semi-axis / reference length).
    pub m: f64,
    /// Classical coefficient n (minor semi-axis / reference length).
    pub n: f64,
    /// Auxiliary angle β (rad), cos β = |B − A|/(A + B).
    pub beta_rad: f64,
}

/// Complete elliptic integrals K and K − E from the complementary modulus
/// k' = √(1 − k²) ∈ (0, 1] by the AGM: K = π/(2·AGM(1, k')), K − E = K·Σ 2^{n−1} c_n²
/// with c_0² = k² = (1 − k')(1 + k'). Taking k' avoids the rounding of 1 − k² for
/// slender ellipses.
pub fn elliptic_from_complementary(kp: f64) -> (f64, f64) {
    let mut a = 1.0_f64;
    let mut b = kp;
    let mut sum = 0.5 * (1.0 - kp) * (1.0 + kp);
    let mut weight = 0.5;
    for _ in 0..64 {
        let c = 0.5 * (a - b);
        weight *= 2.0;
        sum += weight * c * c;
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        // The terms fall quadratically: once c < 1e-9 the next is < 1e-18 relative.
        if c.abs() < 1e-9 * a {
            break;
        }
    }
    let kk = PI / (2.0 * a);
    (kk, kk * sum)
}

/// Complete elliptic integrals K(k) and K(k) − E(k) of modulus k ∈ [0, 1).
pub fn elliptic_k_and_k_minus_e(k: f64) -> (f64, f64) {
    elliptic_from_complementary((1.0 - k * k).sqrt())
}

/// Complete elliptic integrals K(k), E(k).
pub fn elliptic_k_e(k: f64) -> (f64, f64) {
    let (kk, d) = elliptic_k_and_k_minus_e(k);
    (kk, kk - d)
}

/// Curvature ratio (larger/smaller) of an ellipse with axis ratio r = b/a ≤ 1.
fn curvature_ratio(r: f64) -> f64 {
    let (kk, k_minus_e) = elliptic_from_complementary(r);
    let ee = kk - k_minus_e;
    (ee / (r * r) - kk) / k_minus_e
}

/// Axis ratio b/a ≤ 1 for a curvature ratio ≥ 1 (bisection in ln r, monotone).
fn axis_ratio_for(curv_ratio: f64) -> Result<f64> {
    if curv_ratio <= 1.0 + 1e-14 {
        return Ok(1.0);
    }
    let (mut lo, mut hi) = (1e-8_f64.ln(), 0.0_f64);
    if curvature_ratio(lo.exp()) < curv_ratio {
        return Err(Error::Numerical(format!(
            "Hertz: curvature ratio {curv_ratio:e} beyond the supported range"
        )));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if curvature_ratio(mid.exp()) > curv_ratio {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    Ok((0.5 * (lo + hi)).exp())
}

/// Solves the Hertz problem for a normal load `normal_force_n` (N).
pub fn hertz(curv: Curvatures, normal_force_n: f64, material: &Material) -> Result<HertzContact> {
    curv.validate()?;
    require_positive("normal_force_n", normal_force_n)?;
    material.validate()?;
    let e_star = material.contact_modulus_pa();
    let (small, large) = if curv.a_per_m <= curv.b_per_m {
        (curv.a_per_m, curv.b_per_m)
    } else {
        (curv.b_per_m, curv.a_per_m)
    };
    let r = axis_ratio_for(large / small)?;
    let e2 = (1.0 - r) * (1.0 + r);
    let (kk, k_minus_e) = elliptic_from_complementary(r);
    // a³ = 3P(K − E)/(2π E* A e²); for e → 0, (K − E)/e² → π/4 (computed without loss).
    let ratio = if e2 > 1e-12 {
        k_minus_e / e2
    } else {
        PI / 4.0 * (1.0 + 0.5 * e2)
    };
    let major = (3.0 * normal_force_n * ratio / (2.0 * PI * e_star * small)).cbrt();
    let minor = major * r;
    let p0 = 3.0 * normal_force_n / (2.0 * PI * major * minor);
    let approach = p0 * minor * kk / e_star;
    let reference = (3.0 * normal_force_n / (4.0 * e_star * (small + large))).cbrt();
    let (a_m, b_m) = if curv.a_per_m <= curv.b_per_m {
        (major, minor)
    } else {
        (minor, major)
    };
    Ok(HertzContact {
        a_m,
        b_m,
        approach_m: approach,
        max_pressure_pa: p0,
        stiffness_n_per_m: 1.5 * normal_force_n / approach,
        m: major / reference,
        n: minor / reference,
        beta_rad: ((large - small) / (large + small)).clamp(-1.0, 1.0).acos(),
    })
}

/// Linearised normal contact stiffness k_c = dP/dδ = 3P0/(2δ0) at the static load
/// `static_load_n` (N/m): the k_c of Eq. (12) and Eq. (24).
pub fn contact_stiffness(curv: Curvatures, static_load_n: f64, material: &Material) -> Result<f64> {
    Ok(hertz(curv, static_load_n, material)?.stiffness_n_per_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> Material {
        Material::new(82e9, 0.28).unwrap()
    }

    #[test]
    fn elliptic_integrals_known_values() {
        // K(0) = E(0) = π/2; K(1/√2) = Γ(1/4)²/(4√π) = 1.854074677301372 (A&S 17.3).
        let (k0, e0) = elliptic_k_e(0.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        let (k, e) = elliptic_k_e(0.5_f64.sqrt());
        assert!((k - 1.854_074_677_301_372).abs() < 1e-14);
        // Legendre relation at k = k' = 1/√2: 2EK − K² = π/2.
        assert!((2.0 * e * k - k * k - PI / 2.0).abs() < 1e-14);
    }

    #[test]
    fn sphere_on_plane_closed_form() {
        // a = (3PR/(4E*))^{1/3}, δ = a²/R, p0 = 3P/(2πa²), k = 2E*a (Johnson Eq. 4.22–4.23).
        let mat = steel();
        let radius = 0.46;
        let p = 82e3;
        let c = Curvatures::from_radii(radius, radius, f64::INFINITY, f64::INFINITY).unwrap();
        let h = hertz(c, p, &mat).unwrap();
        let es = mat.contact_modulus_pa();
        let a = (3.0 * p * radius / (4.0 * es)).cbrt();
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        // 1e-6 is the issue's tolerance; the AGM is exact to rounding, so it is loose.
        assert!(rel(h.a_m, a) < 1e-6 && rel(h.b_m, a) < 1e-6);
        assert!(rel(h.approach_m, a * a / radius) < 1e-6);
        assert!(rel(h.max_pressure_pa, 3.0 * p / (2.0 * PI * a * a)) < 1e-6);
        assert!(rel(h.stiffness_n_per_m, 2.0 * es * a) < 1e-6);
        // A tiny ellipticity must tend to the same limit (continuity of the solver).
        let c2 = Curvatures {
            a_per_m: 0.5 / radius,
            b_per_m: 0.5 / radius * (1.0 + 1e-9),
        };
        let h2 = hertz(c2, p, &mat).unwrap();
        assert!(rel(h2.a_m, a) < 1e-6 && rel(h2.b_m, a) < 1e-6);
    }

    fn rows(text: &str) -> Vec<[f64; 3]> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| {
                let f: Vec<f64> = l.split(',').map(|s| s.trim().parse().unwrap()).collect();
                [f[0], f[1], f[2]]
            })
            .collect()
    }

    fn solve_beta(beta_deg: f64) -> HertzContact {
        // cos β = (B − A)/(A + B) with A + B = 1 → A = (1 − cos β)/2.
        let beta = beta_deg.to_radians();
        let c = Curvatures {
            a_per_m: 0.5 * (1.0 - beta.cos()),
            b_per_m: 0.5 * (1.0 + beta.cos()),
        };
        let h = hertz(c, 1e4, &steel()).unwrap();
        assert!((h.beta_rad - beta).abs() < 1e-9);
        h
    }

    #[test]
    fn m_n_against_independent_exact_values() {
        // SciPy's elliptic integrals + Brent (validation/hertz_m_n/exact_scipy.py),
        // printed to 12 decimals: agreement to 1e-9 relative.
        let exact = rows(include_str!("../../data/hertz_m_n_exact.csv"));
        assert_eq!(exact.len(), 8);
        for [beta, m, n] in exact {
            let h = solve_beta(beta);
            assert!((h.m / m - 1.0).abs() < 1e-9, "β={beta} m={} vs {m}", h.m);
            assert!((h.n / n - 1.0).abs() < 1e-9, "β={beta} n={} vs {n}", h.n);
        }
    }

    #[test]
    fn m_n_table_within_half_percent() {
        // 0.5 % (the issue's tolerance) holds for every entry but three, where the
        // classical table itself is off (validation/hertz_m_n/README.md): β = 10° n
        // (+2.6 %) and β = 20° m, n (−1.0 %); those are held to 3 %.
        let table = rows(include_str!("../../data/hertz_m_n.csv"));
        assert_eq!(table.len(), 9);
        for [beta, m, n] in table {
            let h = solve_beta(beta);
            let tol = |which: &str| match (beta as i64, which) {
                (10, "n") | (20, _) => 3e-2,
                _ => 5e-3,
            };
            assert!(
                (h.m / m - 1.0).abs() < tol("m"),
                "β={beta} m={} vs {m}",
                h.m
            );
            assert!(
                (h.n / n - 1.0).abs() < tol("n"),
                "β={beta} n={} vs {n}",
                h.n
            );
        }
    }

    #[test]
    fn stiffness_is_derivative_of_load_approach() {
        // Central difference of δ(P) against 3P/(2δ); 1e-6 bounds the O(h²) error.
        let mat = steel();
        let c = Curvatures::from_radii(0.421, -0.5, f64::INFINITY, 0.3).unwrap();
        let p = 60e3;
        let h = 1e-3 * p;
        let d = |p| hertz(c, p, &mat).unwrap().approach_m;
        let k_num = 2.0 * h / (d(p + h) - d(p - h));
        let k = hertz(c, p, &mat).unwrap().stiffness_n_per_m;
        assert!((k_num / k - 1.0).abs() < 1e-6);
    }

    #[test]
    fn orientation_follows_curvature() {
        // The major axis lies along the direction of smaller relative curvature.
        let mat = steel();
        let c = Curvatures {
            a_per_m: 1.0,
            b_per_m: 3.0,
        };
        let h = hertz(c, 1e4, &mat).unwrap();
        let cs = Curvatures {
            a_per_m: 3.0,
            b_per_m: 1.0,
        };
        let hs = hertz(cs, 1e4, &mat).unwrap();
        assert!(h.a_m > h.b_m);
        assert!((h.a_m - hs.b_m).abs() < 1e-15 && (h.b_m - hs.a_m).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_an_error() {
        let mat = steel();
        let c = Curvatures {
            a_per_m: 1.0,
            b_per_m: 2.0,
        };
        assert!(hertz(c, -1.0, &mat).is_err());
        assert!(hertz(c, f64::NAN, &mat).is_err());
        assert!(hertz(
            Curvatures {
                a_per_m: 0.0,
                b_per_m: 1.0
            },
            1.0,
            &mat
        )
        .is_err());
        assert!(Curvatures::from_radii(0.4, 0.3, 1.0, -0.2).is_err());
    }
}
