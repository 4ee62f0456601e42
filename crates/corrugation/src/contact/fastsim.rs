//! FASTSIM: Kalker's simplified theory of rolling contact (Kalker, "A fast algorithm
//! for the simplified theory of rolling contact", Veh. Syst. Dyn. 11, 1982) on a strip
//! grid, with a parabolic or an elliptic (Hertzian) traction bound.
//!
//! The surface displacement is u = L p with flexibilities chosen so that the
//! small-creepage forces equal Kalker's linear theory:
//!
//! ```text
//!   L1 = 8a/(3 G C11),   L2 = 8a/(3 G C22),   L3 = π a √(a/b) / (4 G C23).
//! ```
//!
//! Two variants ([`FastsimVariant`]): `Corrected` (the default) applies CONTACT's
//! large-creepage correction, which blends L1, L2, L3 towards one combined flexibility
//! with weight min(1, creepage/(3 × characteristic creepage)) so that in full sliding
//! the force points along the slip (see [`super::flexibility`]); `Classic` is Kalker's
//! original with the three flexibilities above at every creepage, whose full-sliding
//! force points along (C11 ξ, C22 η).
//!
//! The patch is cut into `ny` strips of equal width 2b/ny (strip centres y_j); strip j
//! has half-length a_j = a √(1 − y_j²/b²) and `nx` elements dx = 2a_j/nx. Marching
//! from the leading edge x = a_j (zero traction) to the trailing edge, the traction at
//! node x_k = a_j − k dx is first the stick value
//!
//! ```text
//!   p_H = p(x_{k−1}) − dx (ξ/L1 − φ y/L3,  η/L2 + φ x̄/L3),   x̄ = x_k + dx/2,
//! ```
//!
//! then limited to the traction bound g(x, y) = μ p_n(x, y):
//! parabolic p_n = (2N/(πab))(1 − x²/a² − y²/b²) (Kalker's original choice, consistent
//! with the simplified theory's own pressure), elliptic p_n = (3N/(2πab))√(1 − x²/a² − y²/b²)
//! (Hertz). Where |p_H| > g the node slips: p = g p_H/|p_H| and the local slip
//! (per rolled distance) is s_i = L_i (p_i − p_H,i)/dx, so the frictional power density
//! is D = −V (p̄_x s_x + p̄_y s_y) ≥ 0 (W/m²), p̄ the mean of the element's end
//! tractions. Forces are sums of p dx dy (the trapezoid
//! rule on the nodes, p = 0 at both ends of a strip), Mz = Σ (x p_y − y p_x) dx dy.
//! With φ = 0 the discrete energy balance ∫ D dA = −V (Fx ξ + Fy η) holds exactly on
//! any grid (summation by parts with p = 0 at both strip ends), which the tests check.
//! The force quadrature loses the traction drop in the last element of each strip, so
//! the small-creep forces converge as O(1/nx) (first order, Kalker's FASTSIM too).

use super::flexibility::Flexibilities;
use super::kalker::kalker_unchecked;
use super::{ContactForces, ContactInput};
use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Flexibilities used by FASTSIM (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FastsimVariant {
    /// Kalker's three flexibilities at every creepage.
    Classic,
    /// CONTACT's large-creepage correction (the default).
    #[default]
    Corrected,
}

/// Traction bound of FASTSIM.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// μ (2N/πab)(1 − x²/a² − y²/b²).
    Parabolic,
    /// μ (3N/2πab)√(1 − x²/a² − y²/b²) (Hertz pressure).
    Elliptic,
}

/// FASTSIM grid, bound and variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimOptions {
    pub bound: Bound,
    /// Elements per strip (rolling direction).
    pub nx: usize,
    /// Number of strips (lateral direction).
    pub ny: usize,
    pub variant: FastsimVariant,
}

impl FastsimOptions {
    /// An `n × n` grid, the default (corrected) variant.
    pub fn new(bound: Bound, n: usize) -> Self {
        FastsimOptions {
            bound,
            nx: n,
            ny: n,
            variant: FastsimVariant::default(),
        }
    }

    /// The same options with another variant.
    pub fn with_variant(self, variant: FastsimVariant) -> Self {
        FastsimOptions { variant, ..self }
    }

    pub fn validate(&self) -> Result<()> {
        const MAX: usize = 100_000;
        for (key, n) in [("grid_nx", self.nx), ("grid_ny", self.ny)] {
            if n == 0 || n > MAX {
                return Err(Error::param(key, format!("must be in 1..={MAX}, got {n}")));
            }
        }
        if self.nx.saturating_mul(self.ny) > 100_000_000 {
            return Err(Error::param("grid_nx", "grid larger than 1e8 elements"));
        }
        Ok(())
    }
}

/// Frictional power density on the FASTSIM nodes (W/m²), strip by strip.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PowerDensity {
    /// Strip centres y_j (m), length ny.
    pub y_m: Vec<f64>,
    /// Node x (m) per strip, row-major ny × nx (node k = 1..nx of each strip).
    pub x_m: Vec<f64>,
    /// Density at those nodes (W/m²), row-major ny × nx.
    pub density_w_per_m2: Vec<f64>,
    pub nx: usize,
}

/// FASTSIM forces, spin moment and frictional power (also its patch integral).
pub fn fastsim(input: &ContactInput, options: &FastsimOptions) -> Result<ContactForces> {
    run(input, options, None)
}

/// As [`fastsim`], also returning the frictional power density over the patch.
pub fn fastsim_with_density(
    input: &ContactInput,
    options: &FastsimOptions,
) -> Result<(ContactForces, PowerDensity)> {
    let mut d = PowerDensity::default();
    let f = run(input, options, Some(&mut d))?;
    Ok((f, d))
}

fn run(
    input: &ContactInput,
    options: &FastsimOptions,
    mut density: Option<&mut PowerDensity>,
) -> Result<ContactForces> {
    input.validate()?;
    options.validate()?;
    let (a, b) = (input.a_m, input.b_m);
    let k = kalker_unchecked(a, b, input.material.poisson_ratio);
    let Flexibilities { l1, l2, l3 } = match options.variant {
        FastsimVariant::Classic => Flexibilities::kalker(input, &k),
        FastsimVariant::Corrected => Flexibilities::corrected(input, &k),
    };
    let cr = input.creepage;
    let (wx, wy, wphi) = (cr.xi / l1, cr.eta / l2, cr.phi_per_m / l3);
    let n = input.normal_force_n;
    let (p0, elliptic) = match options.bound {
        Bound::Parabolic => (2.0 * n / (PI * a * b), false),
        Bound::Elliptic => (1.5 * n / (PI * a * b), true),
    };
    let g0 = input.mu * p0;
    let (inv_a2, inv_b2) = (1.0 / (a * a), 1.0 / (b * b));
    let dy = 2.0 * b / options.ny as f64;
    let v = input.speed_m_s;
    let (mut fx, mut fy, mut mz, mut power) = (0.0, 0.0, 0.0, 0.0);
    if let Some(d) = density.as_deref_mut() {
        d.nx = options.nx;
        d.y_m.clear();
        d.x_m.clear();
        d.density_w_per_m2.clear();
    }
    for j in 0..options.ny {
        let y = -b + (j as f64 + 0.5) * dy;
        let ry = 1.0 - y * y * inv_b2;
        let aj = a * ry.max(0.0).sqrt();
        let dx = 2.0 * aj / options.nx as f64;
        let dpx = (wx - wphi * y) * dx;
        let (mut px, mut py) = (0.0_f64, 0.0_f64);
        let (mut sx, mut sy, mut sm, mut sp) = (0.0, 0.0, 0.0, 0.0);
        if let Some(d) = density.as_deref_mut() {
            d.y_m.push(y);
        }
        for kk in 1..=options.nx {
            let x = aj - kk as f64 * dx;
            let pxh = px - dpx;
            let pyh = py - (wy + wphi * (x + 0.5 * dx)) * dx;
            let r = (ry - x * x * inv_a2).max(0.0);
            let bound = if elliptic { g0 * r.sqrt() } else { g0 * r };
            let mag2 = pxh * pxh + pyh * pyh;
            let mut local = 0.0;
            if mag2 > bound * bound {
                let c = bound / mag2.sqrt();
                let (prev_x, prev_y) = (px, py);
                px = c * pxh;
                py = c * pyh;
                // −V p̄·s dA with s_i = L_i (p_i − p_H,i)/dx, dA = dx dy and p̄ the
                // element-mean traction (makes the discrete energy balance exact).
                local =
                    -0.5 * v * (l1 * (px + prev_x) * (px - pxh) + l2 * (py + prev_y) * (py - pyh));
                sp += local;
            } else {
                px = pxh;
                py = pyh;
            }
            sx += px;
            sy += py;
            sm += x * py - y * px;
            if let Some(d) = density.as_deref_mut() {
                d.x_m.push(x);
                d.density_w_per_m2
                    .push(if dx > 0.0 { local / dx } else { 0.0 });
            }
        }
        fx += sx * dx;
        fy += sy * dx;
        mz += sm * dx;
        power += sp;
    }
    let mut out = ContactForces::new(fx * dy, fy * dy, mz * dy, input);
    out.patch_power_w = Some(power * dy);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::laws::linear;
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn small_creep_limit_is_linear_kalker() {
        // Creepages 1e-8: the slip zone is the last element of each strip, whose
        // traction drop is lost: relative error ≈ 1/nx = 5e-4 < 1e-3 for nx = 2000.
        for bound in [Bound::Parabolic, Bound::Elliptic] {
            let o = FastsimOptions {
                nx: 2000,
                ny: 60,
                ..FastsimOptions::new(bound, 1)
            };
            for (xi, eta, phi) in [(1e-8, 0.0, 0.0), (0.0, -1e-8, 0.0), (0.0, 0.0, 1e-6)] {
                let inp = with_creepage(xi, eta, phi);
                let f = fastsim(&inp, &o).unwrap();
                let l = linear(&inp).unwrap();
                let scale = l.tangential_n();
                assert!((f.fx_n - l.fx_n).abs() < 1e-3 * scale, "{bound:?} fx");
                assert!((f.fy_n - l.fy_n).abs() < 1e-3 * scale, "{bound:?} fy");
                if phi != 0.0 {
                    // Spin moment of the simplified theory: C33_simplified (the
                    // linear law uses the exact C33, 25 % larger here).
                    let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
                    let mz = -inp.material.shear_modulus_pa
                        * inp.ab()
                        * inp.ab()
                        * k.c33_simplified
                        * phi;
                    assert!(rel(f.mz_nm, mz) < 1e-3, "{} {}", f.mz_nm, mz);
                }
            }
        }
    }

    #[test]
    fn saturation_at_mu_n() {
        // Full sliding: |F| = μ Σ p_n dA → μN; the quadrature of the bound converges as
        // O(h^{3/2}) for the elliptic bound (square-root edge), so 2e-3 at 200×200.
        for bound in [Bound::Parabolic, Bound::Elliptic] {
            let inp = with_creepage(0.3, 0.4, 0.0);
            let f = fastsim(&inp, &FastsimOptions::new(bound, 200)).unwrap();
            let limit = inp.mu * inp.normal_force_n;
            assert!(
                rel(f.tangential_n(), limit) < 2e-3,
                "{bound:?} {}",
                f.tangential_n()
            );
            // Direction of the resultant: that of the rigid slip (same L1 ≈ L2 scale).
            assert!(f.fx_n < 0.0 && f.fy_n < 0.0);
        }
    }

    #[test]
    fn energy_balance_without_spin() {
        // ∫ D dA = −V (Fx ξ + Fy η) exactly on any grid (see module docs); 1e-10
        // allows for rounding in the sums.
        for bound in [Bound::Parabolic, Bound::Elliptic] {
            for (xi, eta) in [(2e-4, -6e-4), (1e-3, 1e-3), (-2e-2, 1e-4)] {
                let inp = with_creepage(xi, eta, 0.0);
                let f = fastsim(&inp, &FastsimOptions::new(bound, 17)).unwrap();
                let patch = f.patch_power_w.unwrap();
                let global = f.power.total_w();
                assert!(rel(patch, global) < 1e-10, "{bound:?} {patch} {global}");
            }
        }
    }

    #[test]
    fn density_integrates_to_patch_power() {
        let inp = reference_case();
        let o = FastsimOptions::new(Bound::Elliptic, 30);
        let (f, d) = fastsim_with_density(&inp, &o).unwrap();
        assert_eq!(d.density_w_per_m2.len(), 900);
        let dy = 2.0 * inp.b_m / 30.0;
        let mut sum = 0.0;
        for (j, y) in d.y_m.iter().enumerate() {
            let aj = inp.a_m * (1.0 - (y / inp.b_m).powi(2)).sqrt();
            let dx = 2.0 * aj / 30.0;
            sum += d.density_w_per_m2[j * 30..(j + 1) * 30].iter().sum::<f64>() * dx * dy;
        }
        assert!(rel(sum, f.patch_power_w.unwrap()) < 1e-12);
        assert!(d.density_w_per_m2.iter().all(|p| *p >= 0.0));
    }

    #[test]
    fn reference_case_converges_at_first_order() {
        // Successive differences on N = 80, 160, 320 fall by ≈ 2 (order 1, see module
        // docs); [0.8, 1.3] brackets it. The saturated force stays below μN and below
        // the linear (unsaturated) value in magnitude.
        let inp = reference_case();
        let limit = inp.mu * inp.normal_force_n;
        let lin = linear(&inp).unwrap();
        for bound in [Bound::Parabolic, Bound::Elliptic] {
            let fy: Vec<f64> = [80, 160, 320]
                .iter()
                .map(|n| fastsim(&inp, &FastsimOptions::new(bound, *n)).unwrap().fy_n)
                .collect();
            let order = ((fy[1] - fy[0]) / (fy[2] - fy[1])).abs().log2();
            assert!((0.8..1.3).contains(&order), "{bound:?} order {order}");
            assert!(fy[2].abs() < limit && fy[2].abs() < lin.fy_n.abs());
            assert!(fy[2] < 0.0, "spin-dominated: Fy has the sign of −φ");
        }
    }

    /// The issue's full-sliding case: a/b = 0.2 (ab = 32 mm², as the reference case),
    /// ν = 0.28, creepage 0.1 at 30° from the rolling direction (≈ 19 characteristic
    /// creepages: weight 1, full sliding).
    fn slender_sliding_case() -> ContactInput {
        let a = (32e-6_f64 * 0.2).sqrt();
        let angle = 30f64.to_radians();
        ContactInput {
            a_m: a,
            b_m: a / 0.2,
            ..with_creepage(0.1 * angle.cos(), 0.1 * angle.sin(), 0.0)
        }
    }

    #[test]
    fn full_sliding_follows_the_slip_with_the_correction() {
        // CONTACT (exact half-space solver): 29.9° and Fy = 0.498 μFn; classic FASTSIM
        // pushes along (C11 ξ, C22 η): atan(C22/C11 · tan 30°) = 23.5°, Fy = 0.399 μFn.
        // Corrected: all flexibilities equal, so exactly 30° (0.2° is CONTACT's
        // distance plus rounding); |F| = μFn within the bound's quadrature on 200×200
        // (2e-3, see saturation_at_mu_n), so Fy/μFn within 0.003 of 0.498.
        let inp = slender_sliding_case();
        let limit = inp.mu * inp.normal_force_n;
        let k = kalker_unchecked(inp.a_m, inp.b_m, 0.28);
        let classic_deg = (k.c22 / k.c11 * 30f64.to_radians().tan())
            .atan()
            .to_degrees();
        assert!((classic_deg - 23.5).abs() < 0.05, "{classic_deg}");
        for bound in [Bound::Parabolic, Bound::Elliptic] {
            let o = FastsimOptions::new(bound, 200);
            let f = fastsim(&inp, &o).unwrap();
            let deg = f.fy_n.atan2(f.fx_n).to_degrees() + 180.0;
            assert!((deg - 29.9).abs() < 0.2, "{bound:?} corrected {deg}°");
            assert!(
                (-f.fy_n / limit - 0.498).abs() < 3e-3,
                "{bound:?} {}",
                f.fy_n / limit
            );
            let c = fastsim(&inp, &o.with_variant(FastsimVariant::Classic)).unwrap();
            let deg = c.fy_n.atan2(c.fx_n).to_degrees() + 180.0;
            assert!((deg - classic_deg).abs() < 0.2, "{bound:?} classic {deg}°");
            assert!(
                (-c.fy_n / limit - 0.399).abs() < 3e-3,
                "{bound:?} {}",
                c.fy_n / limit
            );
        }
    }

    #[test]
    fn correction_vanishes_at_small_creepage() {
        // Creepage 1e-8 ≈ 4e-6 characteristic creepages: weight ≈ 1e-6, so the
        // corrected and classic forces agree to < 1e-6 relative (both are linear
        // Kalker, see small_creep_limit_is_linear_kalker).
        for (xi, eta, phi) in [(1e-8, 0.0, 0.0), (6e-9, -8e-9, 0.0), (0.0, -1e-8, 1e-5)] {
            let inp = with_creepage(xi, eta, phi);
            let o = FastsimOptions::new(Bound::Elliptic, 40);
            let a = fastsim(&inp, &o).unwrap();
            let b = fastsim(&inp, &o.with_variant(FastsimVariant::Classic)).unwrap();
            let scale = b.tangential_n();
            assert!((a.fx_n - b.fx_n).abs() < 1e-6 * scale);
            assert!((a.fy_n - b.fy_n).abs() < 1e-6 * scale);
            assert!(rel(a.mz_nm, b.mz_nm) < 1e-6 || b.mz_nm == 0.0);
        }
    }

    #[test]
    fn reference_case_approaches_contacts_converged_fastsim() {
        // CONTACT's FASTSIM (with its correction) converged on the reference case:
        // Fy/μFn = −0.6417 (parabolic), −0.5940 (elliptic). Ours, Richardson (order 1)
        // from N = 320, 640: −0.63959 and −0.59317 (+0.33 %, +0.14 %; the remaining
        // difference is not explained: grids differ, CONTACT's is rectangular). Classic
        // gives −0.64722 (−0.86 %), so 0.5 % separates the two for the parabolic bound.
        let inp = reference_case();
        let limit = inp.mu * inp.normal_force_n;
        for (bound, contact) in [(Bound::Parabolic, -0.6417), (Bound::Elliptic, -0.5940)] {
            let fy = |n| fastsim(&inp, &FastsimOptions::new(bound, n)).unwrap().fy_n / limit;
            let extrapolated = 2.0 * fy(640) - fy(320);
            assert!(
                rel(extrapolated, contact) < 5e-3,
                "{bound:?} {extrapolated}"
            );
        }
        let classic = |n| {
            let o = FastsimOptions::new(Bound::Parabolic, n).with_variant(FastsimVariant::Classic);
            fastsim(&inp, &o).unwrap().fy_n / limit
        };
        assert!(rel(2.0 * classic(640) - classic(320), -0.6417) > 5e-3);
    }

    #[test]
    fn bad_grid_is_an_error() {
        let inp = reference_case();
        assert!(fastsim(&inp, &FastsimOptions::new(Bound::Parabolic, 0)).is_err());
    }
}
