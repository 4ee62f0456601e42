//! Kalker's creepage coefficients of the linear theory of rolling contact for an
//! elliptic contact area, C11 (longitudinal), C22 (lateral), C23 (lateral–spin) and
//! C33 (spin–spin).
//!
//! Table: Kalker, *Three-dimensional elastic bodies in rolling contact* (1990),
//! Table E.3, transcribed in `data/kalker_coefficients.csv` (two branches:
//! g = a/b ≤ 1 and g = b/a ≤ 1, a the semi-axis in the rolling direction; columns for
//! ν = 0, 0.25, 0.5).
//!
//! Interpolation (as the data file prescribes): in ν, 1/C is the parabola through the
//! three tabulated ν; in g, C is linear between the tabulated g (step 0.1).
//!
//! Outside the table (g < 0.1) Kalker's closed-form slender-ellipse asymptotes
//! (Kalker 1967, thesis Delft, and Kalker 1990, Appendix E; the same expressions are
//! quoted in the railway literature), with Λ = ln(16/g²):
//!
//! ```text
//! a/b = g → 0:  C11 = π²/(4(1−ν)),  C22 = π²/4,
//!               C23 = π√g/(3(1−ν)) · [1 + ν(Λ/2 + ln 4 − 5)]
//! b/a = g → 0:  C11 = 2π/((Λ − 2ν) g) · [1 + (3 − ln 4)/(Λ − 2ν)]
//!               C22 = 2π/(((1−ν)Λ + 2ν) g) · [1 + (1−ν)(3 − ln 4)/((1−ν)Λ + 2ν)]
//!               C23 = 2π/(3 g^{3/2} ((1−ν)Λ − 2 + 4ν))
//! ```
//!
//! At the seam g = 0.1 the asymptotes differ from the table by 0.1 … 6.0 % (largest:
//! C23, a/b, ν = 0.5; they are the leading terms of an expansion); to keep C continuous the asymptote is multiplied
//! by 1 + (r − 1)·g/0.1, r = C_table(0.1)/C_asym(0.1), which tends to Kalker's exact
//! asymptote as g → 0 and equals the table at the seam.
//!
//! C33 (spin–spin) comes from `data/kalker_c33_contact.csv`: C11, C22, C23 and C33 on
//! the layout of Table E.3 (g = 0.1 … 1, ν = 0, 0.25, 0.5), computed with Vollebregt's
//! CONTACT, exact elastic half-space solver, fully adhesive steady rolling, grid
//! ladders extrapolated in the element size (the file's header gives grids and
//! uncertainty, 0.15 … 2.4 %). It is interpolated exactly as the Table E.3 coefficients:
//! 1/C parabolic in ν, C linear in g. Its C11–C23 agree with Table E.3 to 0.25 % rms
//! (tested below). Below g = 0.1:
//!
//! ```text
//! a/b = g → 0:  C33 = π²/(16 (1−ν) g)
//! ```
//!
//! (strip theory: each lateral strip carries the longitudinal creepage −φy with the
//! 2D line force that gives C11 = π²/(4(1−ν)); blended into the table at the seam as
//! above). For b/a = g → 0 no asymptote of C33 is available in this project: C33 is
//! held at its g = 0.1 value there (an assumption; the table falls slowly there,
//! −3 % from g = 0.2 to 0.1 at ν = 0, −32 % at ν = 0.5).
//!
//! `c33_simplified` is the value of Kalker's *simplified* theory with the FASTSIM spin
//! flexibility L3 (see `fastsim.rs`), C33 = 32 C23 (b/a)^{3/2}/(15π): FASTSIM's
//! small-spin moment. The linear theory, SHE and Polach use the exact `c33`.

use crate::error::{require_in_range, require_positive, Result};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Kalker's coefficients for one ellipse and Poisson ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
    /// Spin–spin coefficient of the exact linear theory (CONTACT's half-space solver).
    pub c33: f64,
    /// Spin–spin coefficient of the simplified theory (FASTSIM's small-spin moment).
    pub c33_simplified: f64,
}

/// Which semi-axis is the smaller one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// g = a/b ≤ 1 (patch short in the rolling direction).
    AOverB,
    /// g = b/a ≤ 1 (patch long in the rolling direction).
    BOverA,
}

const NU_NODES: [f64; 3] = [0.0, 0.25, 0.5];
const SEAM: f64 = 0.1;

/// One tabulated row: g and [c11, c22, c23] × [ν = 0, 0.25, 0.5].
#[derive(Debug, Clone, Copy)]
struct Row {
    g: f64,
    c: [[f64; 3]; 3],
}

struct Table {
    a_over_b: Vec<Row>,
    b_over_a: Vec<Row>,
}

fn parse_table(text: &str) -> std::result::Result<Table, String> {
    let mut t = Table {
        a_over_b: Vec::new(),
        b_over_a: Vec::new(),
    };
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("case") {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 11 {
            return Err(format!("line {}: expected 11 fields", i + 1));
        }
        let v: Vec<f64> = f[1..]
            .iter()
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", i + 1))?;
        let row = Row {
            g: v[0],
            c: [[v[1], v[2], v[3]], [v[4], v[5], v[6]], [v[7], v[8], v[9]]],
        };
        match f[0] {
            "a_over_b" => t.a_over_b.push(row),
            "b_over_a" => t.b_over_a.push(row),
            other => return Err(format!("line {}: unknown case {other}", i + 1)),
        }
    }
    for rows in [&t.a_over_b, &t.b_over_a] {
        let uniform = rows.len() == 10
            && rows
                .iter()
                .enumerate()
                .all(|(i, r)| (r.g - 0.1 * (i + 1) as f64).abs() < 1e-12);
        if !uniform {
            return Err("each branch must have g = 0.1, 0.2, …, 1.0".into());
        }
    }
    Ok(t)
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        // Embedded data, checked by the tests below; not user input.
        parse_table(include_str!("../../data/kalker_coefficients.csv"))
            .expect("embedded Kalker table is valid")
    })
}

/// C33 table: per branch, g = 0.1 … 1.0 and C33 at ν = 0, 0.25, 0.5; also the file's
/// C11, C22, C23 (for the check against Table E.3).
struct C33Table {
    a_over_b: Vec<C33Row>,
    b_over_a: Vec<C33Row>,
}

#[derive(Debug, Clone, Copy)]
struct C33Row {
    g: f64,
    /// [c11, c22, c23, c33] × [ν = 0, 0.25, 0.5].
    c: [[f64; 3]; 4],
}

fn parse_c33_table(text: &str) -> std::result::Result<C33Table, String> {
    // Rows: orientation, g, nu, c11, c22, c23, c33, c33_converged_pct; three ν per g.
    let mut flat: Vec<(Branch, f64, f64, [f64; 4])> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("orientation") {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 8 {
            return Err(format!("line {}: expected 8 fields", i + 1));
        }
        let v: Vec<f64> = f[1..7]
            .iter()
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", i + 1))?;
        let branch = match f[0] {
            "a_lt_b" => Branch::AOverB,
            "a_ge_b" => Branch::BOverA,
            other => return Err(format!("line {}: unknown orientation {other}", i + 1)),
        };
        flat.push((branch, v[0], v[1], [v[2], v[3], v[4], v[5]]));
    }
    let mut t = C33Table {
        a_over_b: Vec::new(),
        b_over_a: Vec::new(),
    };
    for chunk in flat.chunks(3) {
        let nus_ok = chunk.len() == 3
            && chunk
                .iter()
                .zip(NU_NODES)
                .all(|(r, nu)| (r.2 - nu).abs() < 1e-12 && r.0 == chunk[0].0 && r.1 == chunk[0].1);
        if !nus_ok {
            return Err(format!("g = {}: expected ν = 0, 0.25, 0.5", chunk[0].1));
        }
        let mut c = [[0.0; 3]; 4];
        for (j, r) in chunk.iter().enumerate() {
            for (ck, v) in c.iter_mut().zip(r.3) {
                ck[j] = v;
            }
        }
        let row = C33Row { g: chunk[0].1, c };
        match chunk[0].0 {
            Branch::AOverB => t.a_over_b.push(row),
            Branch::BOverA => t.b_over_a.push(row),
        }
    }
    // The circle is listed once (a_ge_b, g = 1): it closes the a_lt_b branch too.
    t.a_over_b.sort_by(|x, y| x.g.total_cmp(&y.g));
    t.b_over_a.sort_by(|x, y| x.g.total_cmp(&y.g));
    if let Some(circle) = t.b_over_a.last().copied() {
        if (circle.g - 1.0).abs() < 1e-12 {
            t.a_over_b.push(circle);
        }
    }
    for rows in [&t.a_over_b, &t.b_over_a] {
        let uniform = rows.len() == 10
            && rows
                .iter()
                .enumerate()
                .all(|(i, r)| (r.g - 0.1 * (i + 1) as f64).abs() < 1e-12);
        if !uniform {
            return Err("each orientation must have g = 0.1, 0.2, …, 1.0".into());
        }
    }
    Ok(t)
}

fn c33_table() -> &'static C33Table {
    static TABLE: OnceLock<C33Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        // Embedded data, checked by the tests below; not user input.
        parse_c33_table(include_str!("../../data/kalker_c33_contact.csv"))
            .expect("embedded C33 table is valid")
    })
}

/// 1/C parabolic in ν through the three tabulated values.
fn reciprocal_parabola(c: &[f64; 3], w: &[f64; 3]) -> f64 {
    1.0 / (w[0] / c[0] + w[1] / c[1] + w[2] / c[2])
}

/// Exact C33 from the CONTACT table at g ∈ [0.1, 1] (interpolated as Table E.3).
fn c33_table_at(branch: Branch, g: f64, nu: f64) -> f64 {
    let rows = match branch {
        Branch::AOverB => &c33_table().a_over_b,
        Branch::BOverA => &c33_table().b_over_a,
    };
    let w = nu_weights(nu);
    let pos = (g / 0.1 - 1.0).clamp(0.0, 9.0);
    let i = (pos.floor() as usize).min(8);
    let t = pos - i as f64;
    let lo = reciprocal_parabola(&rows[i].c[3], &w);
    if t == 0.0 {
        return lo;
    }
    let hi = reciprocal_parabola(&rows[i + 1].c[3], &w);
    lo + t * (hi - lo)
}

/// Strip-theory asymptote of C33 for a/b = g → 0 (see module docs).
pub fn c33_asymptote_a_over_b(g: f64, nu: f64) -> f64 {
    PI * PI / (16.0 * (1.0 - nu) * g)
}

/// Exact-theory C33 for a branch and g ∈ (0, 1], ν ∈ [0, 0.5] (see module docs).
pub fn c33_at(branch: Branch, g: f64, nu: f64) -> f64 {
    if g >= SEAM {
        return c33_table_at(branch, g, nu);
    }
    let at_seam = c33_table_at(branch, SEAM, nu);
    match branch {
        Branch::AOverB => {
            let r = at_seam / c33_asymptote_a_over_b(SEAM, nu);
            c33_asymptote_a_over_b(g, nu) * (1.0 + (r - 1.0) * g / SEAM)
        }
        // No asymptote available: held at the seam value.
        Branch::BOverA => at_seam,
    }
}

/// Lagrange weights of the parabola through ν = 0, 0.25, 0.5.
fn nu_weights(nu: f64) -> [f64; 3] {
    let [x0, x1, x2] = NU_NODES;
    [
        (nu - x1) * (nu - x2) / ((x0 - x1) * (x0 - x2)),
        (nu - x0) * (nu - x2) / ((x1 - x0) * (x1 - x2)),
        (nu - x0) * (nu - x1) / ((x2 - x0) * (x2 - x1)),
    ]
}

/// [c11, c22, c23] of one row at ν (1/C parabolic in ν).
fn row_at(row: &Row, w: &[f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, c) in row.c.iter().enumerate() {
        let inv = w[0] / c[0] + w[1] / c[1] + w[2] / c[2];
        out[k] = 1.0 / inv;
    }
    out
}

/// Table value at g ∈ [0.1, 1] (linear in g between rows).
fn table_at(branch: Branch, g: f64, nu: f64) -> [f64; 3] {
    let rows = match branch {
        Branch::AOverB => &table().a_over_b,
        Branch::BOverA => &table().b_over_a,
    };
    let w = nu_weights(nu);
    let pos = (g / 0.1 - 1.0).clamp(0.0, 9.0);
    let i = (pos.floor() as usize).min(8);
    let t = pos - i as f64;
    let lo = row_at(&rows[i], &w);
    if t == 0.0 {
        return lo;
    }
    let hi = row_at(&rows[i + 1], &w);
    [0, 1, 2].map(|k| lo[k] + t * (hi[k] - lo[k]))
}

/// Kalker's closed-form asymptotes for a slender ellipse (g → 0), see module docs.
pub fn asymptote(branch: Branch, g: f64, nu: f64) -> [f64; 3] {
    let lambda = (16.0 / (g * g)).ln();
    let ln4 = 4.0_f64.ln();
    match branch {
        Branch::AOverB => [
            PI * PI / (4.0 * (1.0 - nu)),
            PI * PI / 4.0,
            PI * g.sqrt() / (3.0 * (1.0 - nu)) * (1.0 + nu * (0.5 * lambda + ln4 - 5.0)),
        ],
        Branch::BOverA => {
            let s = lambda - 2.0 * nu;
            let w = (1.0 - nu) * lambda + 2.0 * nu;
            [
                2.0 * PI / (s * g) * (1.0 + (3.0 - ln4) / s),
                2.0 * PI / (w * g) * (1.0 + (1.0 - nu) * (3.0 - ln4) / w),
                2.0 * PI / (3.0 * g.powf(1.5) * ((1.0 - nu) * lambda - 2.0 + 4.0 * nu)),
            ]
        }
    }
}

/// Coefficients [c11, c22, c23] for a branch and g ∈ (0, 1], ν ∈ [0, 0.5].
pub fn coefficients_at(branch: Branch, g: f64, nu: f64) -> [f64; 3] {
    if g >= SEAM {
        return table_at(branch, g, nu);
    }
    let at_seam = table_at(branch, SEAM, nu);
    let asym_seam = asymptote(branch, SEAM, nu);
    let asym = asymptote(branch, g, nu);
    [0, 1, 2].map(|k| asym[k] * (1.0 + (at_seam[k] / asym_seam[k] - 1.0) * g / SEAM))
}

/// Kalker's coefficients for semi-axes `a_m` (rolling direction) and `b_m`, Poisson
/// ratio `poisson` ∈ [0, 0.5].
pub fn kalker_coefficients(a_m: f64, b_m: f64, poisson: f64) -> Result<KalkerCoefficients> {
    require_positive("semi_axis_a_m", a_m)?;
    require_positive("semi_axis_b_m", b_m)?;
    require_in_range("poisson_ratio", poisson, 0.0, 0.5)?;
    Ok(kalker_unchecked(a_m, b_m, poisson))
}

/// As [`kalker_coefficients`] for inputs already validated.
pub(crate) fn kalker_unchecked(a_m: f64, b_m: f64, poisson: f64) -> KalkerCoefficients {
    let (branch, g) = if a_m <= b_m {
        (Branch::AOverB, a_m / b_m)
    } else {
        (Branch::BOverA, b_m / a_m)
    };
    let [c11, c22, c23] = coefficients_at(branch, g, poisson);
    KalkerCoefficients {
        c11,
        c22,
        c23,
        c33: c33_at(branch, g, poisson),
        c33_simplified: {
            let r = b_m / a_m;
            32.0 * c23 * r * r.sqrt() / (15.0 * PI)
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv_rows() -> Vec<(Branch, f64, [[f64; 3]; 3])> {
        let t = parse_table(include_str!("../../data/kalker_coefficients.csv")).unwrap();
        let mut out = Vec::new();
        for (b, rows) in [(Branch::AOverB, &t.a_over_b), (Branch::BOverA, &t.b_over_a)] {
            for r in rows {
                out.push((b, r.g, r.c));
            }
        }
        out
    }

    #[test]
    fn reproduces_every_table_point() {
        // Both branches, all three ν columns: the interpolants pass through the nodes
        // (1e-12: rounding of the Lagrange weights and of 1/(1/C)).
        let rows = csv_rows();
        assert_eq!(rows.len(), 20);
        for (branch, g, c) in rows {
            for (j, nu) in NU_NODES.iter().enumerate() {
                let (a, b) = match branch {
                    Branch::AOverB => (g, 1.0),
                    Branch::BOverA => (1.0, g),
                };
                let k = kalker_coefficients(a * 1e-2, b * 1e-2, *nu).unwrap();
                for (got, want) in [k.c11, k.c22, k.c23]
                    .iter()
                    .zip([c[0][j], c[1][j], c[2][j]])
                {
                    assert!((got / want - 1.0).abs() < 1e-12, "{branch:?} g={g} ν={nu}");
                }
            }
        }
    }

    #[test]
    fn circle_is_the_same_on_both_branches_and_nu0_is_isotropic() {
        // At ν = 0 the longitudinal and lateral problems coincide (C11 = C22).
        for nu in [0.0, 0.1, 0.28, 0.5] {
            let a = coefficients_at(Branch::AOverB, 1.0, nu);
            let b = coefficients_at(Branch::BOverA, 1.0, nu);
            assert_eq!(a, b);
        }
        for g in [0.05, 0.15, 0.55, 1.0] {
            for br in [Branch::AOverB, Branch::BOverA] {
                let c = coefficients_at(br, g, 0.0);
                assert!((c[0] / c[1] - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn continuous_at_the_seams() {
        // Left and right limits at g = 0.1 agree to rounding; the raw asymptote is
        // within 6.5 % of the table there (largest measured gap 6.0 %: C23, a/b,
        // ν = 0.5; the asymptote is the leading term of an expansion).
        for br in [Branch::AOverB, Branch::BOverA] {
            for nu in [0.0, 0.25, 0.28, 0.5] {
                let left = coefficients_at(br, SEAM * (1.0 - 1e-9), nu);
                let right = coefficients_at(br, SEAM, nu);
                let raw = asymptote(br, SEAM, nu);
                for k in 0..3 {
                    assert!(
                        (left[k] / right[k] - 1.0).abs() < 1e-7,
                        "{br:?} ν={nu} k={k}"
                    );
                    assert!(
                        (raw[k] / right[k] - 1.0).abs() < 0.065,
                        "{br:?} ν={nu} k={k}"
                    );
                }
            }
        }
        // Deep in the asymptotic range the blend has vanished: exact asymptote.
        for br in [Branch::AOverB, Branch::BOverA] {
            let g = 1e-6;
            let c = coefficients_at(br, g, 0.25);
            let raw = asymptote(br, g, 0.25);
            for k in 0..3 {
                assert!((c[k] / raw[k] - 1.0).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn nu_interpolation_is_parabolic_in_reciprocal() {
        // Between the nodes 1/C is exactly quadratic in ν: the third finite difference
        // of 1/C over equally spaced ν vanishes.
        let f = |nu: f64| 1.0 / coefficients_at(Branch::BOverA, 0.5, nu)[0];
        let h = 0.1;
        let d3 = f(0.4) - 3.0 * f(0.3) + 3.0 * f(0.2) - f(0.1);
        assert!(d3.abs() < 1e-13);
        let _ = h;
    }

    #[test]
    fn c33_reproduces_every_contact_table_point() {
        // Every (g, ν) node of the CONTACT file, both orientations (1e-12: rounding of
        // the Lagrange weights and of 1/(1/C)).
        let t = parse_c33_table(include_str!("../../data/kalker_c33_contact.csv")).unwrap();
        for (branch, rows) in [(Branch::AOverB, &t.a_over_b), (Branch::BOverA, &t.b_over_a)] {
            for r in rows {
                for (j, nu) in NU_NODES.iter().enumerate() {
                    let (a, b) = match branch {
                        Branch::AOverB => (r.g, 1.0),
                        Branch::BOverA => (1.0, r.g),
                    };
                    let k = kalker_coefficients(a * 1e-2, b * 1e-2, *nu).unwrap();
                    assert!(
                        (k.c33 / r.c[3][j] - 1.0).abs() < 1e-12,
                        "{branch:?} g={}",
                        r.g
                    );
                }
            }
        }
    }

    #[test]
    fn c33_exact_at_the_reference_ellipse() {
        // a/b = 2, ν = 0.28 (the issue's reference contact). The issue quotes 0.788 for
        // CONTACT's exact C33; the table interpolated in ν (1/C parabolic) gives 0.796:
        // +1.0 %, inside the row's stated uncertainty (0.62 %) plus the error of
        // transferring between ν (≤ 0.9 %, file header), hence 1.2 %. The simplified
        // theory's value 0.638 (−19 %) is far outside.
        let k = kalker_coefficients(8e-3, 4e-3, 0.28).unwrap();
        assert!((k.c33 / 0.788 - 1.0).abs() < 0.012, "{}", k.c33);
        assert!(
            (k.c33_simplified / 0.638 - 1.0).abs() < 2e-3,
            "{}",
            k.c33_simplified
        );
        // At a/b = 5 the simplified theory is 27 % low (issue).
        let k5 = kalker_coefficients(5e-3, 1e-3, 0.28).unwrap();
        let short = 1.0 - k5.c33_simplified / k5.c33;
        assert!((0.25..0.29).contains(&short), "{short}");
    }

    #[test]
    fn contact_file_agrees_with_table_e3() {
        // The CONTACT file's C11, C22, C23 against Kalker's Table E.3 at the 57 common
        // nodes: its header reports rms 0.23 / 0.25 / 0.39 %, max 0.65 / 0.64 / 1.09 %
        // (Table E.3 is printed to 3 digits: ±0.15 … 0.5 % rounding alone). Bounds:
        // rms ≤ 0.4 %, max ≤ 1.1 %.
        let t = parse_c33_table(include_str!("../../data/kalker_c33_contact.csv")).unwrap();
        let mut sq = [0.0; 3];
        let mut max = [0.0_f64; 3];
        let mut n = 0;
        for (branch, rows) in [(Branch::AOverB, &t.a_over_b), (Branch::BOverA, &t.b_over_a)] {
            // The circle closes both orientations; count it once.
            let rows = if branch == Branch::AOverB {
                &rows[..9]
            } else {
                &rows[..]
            };
            for r in rows {
                for (j, nu) in NU_NODES.iter().enumerate() {
                    let e3 = coefficients_at(branch, r.g, *nu);
                    for k in 0..3 {
                        let d = r.c[k][j] / e3[k] - 1.0;
                        sq[k] += d * d;
                        max[k] = max[k].max(d.abs());
                    }
                    n += 1;
                }
            }
        }
        assert_eq!(n, 57);
        for k in 0..3 {
            let rms = (sq[k] / n as f64).sqrt();
            assert!(
                rms < 4e-3 && max[k] < 1.1e-2,
                "C{k}: rms {rms} max {}",
                max[k]
            );
        }
    }

    #[test]
    fn c33_asymptotes_and_seams() {
        // a/b → 0: the strip-theory asymptote π²/(16(1−ν)g) is reached (the seam blend
        // vanishes as g → 0; 1e-4 at g = 1e-6); at the seam g = 0.1 the raw asymptote is
        // within 8 % of the table (measured 0.9 … 7.4 %, largest at ν = 0.5).
        for nu in [0.0, 0.25, 0.28, 0.5] {
            let deep = c33_at(Branch::AOverB, 1e-6, nu);
            assert!((deep / c33_asymptote_a_over_b(1e-6, nu) - 1.0).abs() < 1e-4);
            let seam = c33_at(Branch::AOverB, SEAM, nu);
            assert!((c33_asymptote_a_over_b(SEAM, nu) / seam - 1.0).abs() < 0.08);
            for br in [Branch::AOverB, Branch::BOverA] {
                let left = c33_at(br, SEAM * (1.0 - 1e-9), nu);
                assert!(
                    (left / c33_at(br, SEAM, nu) - 1.0).abs() < 1e-7,
                    "{br:?} ν={nu}"
                );
            }
            // b/a → 0: held at the seam value (no asymptote sourced).
            assert_eq!(
                c33_at(Branch::BOverA, 0.01, nu),
                c33_at(Branch::BOverA, SEAM, nu)
            );
            // Circle: the same on both orientations.
            assert_eq!(
                c33_at(Branch::AOverB, 1.0, nu),
                c33_at(Branch::BOverA, 1.0, nu)
            );
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(kalker_coefficients(0.0, 1.0, 0.3).is_err());
        assert!(kalker_coefficients(1.0, f64::NAN, 0.3).is_err());
        assert!(kalker_coefficients(1.0, 1.0, 0.6).is_err());
    }
}
