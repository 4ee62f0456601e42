//! The `creep` workflow: the forces of one contact by one law, Kalker's coefficients,
//! optionally FASTSIM's grid convergence and the creep curves of every law, as JSON,
//! text, CSV and figures.

use super::{
    creep_forces, fastsim, kalker_coefficients, Bound, ContactForces, ContactInput, Creepage,
    FastsimOptions, FastsimVariant, KalkerCoefficients, Law, Material, PolachParams,
};
use crate::error::{Error, Result};
#[cfg(feature = "clap")]
use crate::options::{choice, count_usize};
use crate::plot::{Chart, Series};
use crate::text::{sci, Text};
use serde_json::{json, Value};
use std::path::PathBuf;

/// What `creep` computes.
#[derive(Debug, Clone, Copy)]
pub struct CreepRequest {
    pub law: Law,
    pub input: ContactInput,
    /// FASTSIM grid (N × N) and flexibilities of the convergence study and the curves.
    pub grid: usize,
    pub variant: FastsimVariant,
    /// Whether to add FASTSIM's grid convergence (both bounds, N = 10 … 1280).
    pub convergence: bool,
    /// Whether to compute the creep curves of every law.
    pub curves: bool,
}

/// `creep`'s options in the user's units (mm, N, Pa); [`CreepOptions::request`]
/// makes the SI request. Defaults: the reference case of issue 5 (a = 8 mm,
/// b = 4 mm, Fn = 82 kN, …).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct CreepOptions {
    /// Creep-force law: linear Kalker, Shen–Hedrick–Elkins, Polach, FASTSIM.
    #[cfg_attr(feature = "clap", arg(long, value_parser = choice::<LawName>()))]
    pub law: LawName,
    /// FASTSIM traction bound.
    #[cfg_attr(feature = "clap", arg(long, default_value = "parabolic", value_parser = choice::<Bound>()))]
    pub bound: Bound,
    /// FASTSIM flexibilities: CONTACT's large-creepage correction or Kalker's
    /// (also used by --convergence and --curves-out).
    #[cfg_attr(feature = "clap", arg(long, default_value = "corrected", value_parser = choice::<FastsimVariant>()))]
    pub fastsim_variant: FastsimVariant,
    /// Normal load (N).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 82e3))]
    pub fn_n: f64,
    /// Contact semi-axis in the rolling direction (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 8.0))]
    pub a_mm: f64,
    /// Lateral contact semi-axis (mm).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 4.0))]
    pub b_mm: f64,
    /// Longitudinal creepage ξ (–).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub xi: f64,
    /// Lateral creepage η (–).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = -6.25e-4))]
    pub eta: f64,
    /// Spin creepage φ (1/m).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.625))]
    pub phi_per_m: f64,
    /// Friction coefficient (Polach: μ0 at zero slip velocity).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.3))]
    pub mu: f64,
    /// Shear modulus G (Pa).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 82e9))]
    pub g_pa: f64,
    /// Poisson ratio ν ∈ [0, 0.5].
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.28))]
    pub nu: f64,
    /// Rolling speed (m/s).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 15.0))]
    pub speed_m_s: f64,
    /// FASTSIM grid: N strips × N elements.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 40, value_parser = count_usize::<2, 2_000>))]
    pub grid: usize,
    /// Parameter set of Polach's law: Polach (2005) dry or wet, or kA = kS = 1 with
    /// constant friction (docs/models.md).
    #[cfg_attr(feature = "clap", arg(long, default_value = "dry", value_parser = choice::<PolachParams>()))]
    pub polach_set: PolachParams,
    /// Also report FASTSIM's grid convergence (both bounds, N = 10 … 1280).
    #[cfg_attr(feature = "clap", arg(long))]
    pub convergence: bool,
    /// Write the creep curves of every law to DIR/creep_curves{,_sliding}.{csv,svg,png}
    /// (see docs/formats.md).
    #[cfg_attr(feature = "clap", arg(long, value_name = "DIR"))]
    pub curves_out: Option<PathBuf>,
}

/// The option of [`CreepOptions`] behind a library parameter key, for messages.
fn flag_of(key: &str) -> &str {
    match key {
        "normal_force_n" => "--fn-n",
        "semi_axis_a_m" => "--a-mm",
        "semi_axis_b_m" => "--b-mm",
        "shear_modulus_pa" => "--g-pa",
        "poisson_ratio" => "--nu",
        "speed_m_s" => "--speed-m-s",
        "grid_nx" | "grid_ny" => "--grid",
        "xi" => "--xi",
        "eta" => "--eta",
        "phi_per_m" => "--phi-per-m",
        "mu" => "--mu",
        other => other,
    }
}

/// An error as "creep: bad input --FLAG: …", naming the option to change.
fn with_flag<T>(r: Result<T>) -> Result<T> {
    r.map_err(|e| {
        let flag = match &e {
            Error::InvalidParameter { key, .. } => flag_of(key),
            _ => "",
        };
        Error::Request(format!("creep: bad input {flag}: {e}"))
    })
}

/// Semi-axis ratios a/b the coefficients cover: Kalker's table spans g = 0.1 … 1 in
/// both orientations; below a/b = 0.1 the strip-theory asymptote of C33 holds (to
/// 0.05 here: an ellipse 20 times wider than long is no wheel–rail contact any more),
/// above a/b = 10 C33 would only be held at its table end (kalker.rs).
pub const ELLIPSE_RATIO_RANGE: (f64, f64) = (0.05, 10.0);

/// The contact ellipse's semi-axes (mm) with a ratio the coefficients cover.
fn check_ellipse(a_mm: f64, b_mm: f64) -> Result<()> {
    let (lo, hi) = ELLIPSE_RATIO_RANGE;
    let g = a_mm / b_mm;
    // A semi-axis that is not finite and positive gets the contact's own message.
    let checked_there = !(a_mm.is_finite() && b_mm.is_finite() && a_mm > 0.0 && b_mm > 0.0);
    if checked_there || (lo..=hi).contains(&g) {
        return Ok(());
    }
    Err(crate::Error::param(
        "semi_axis_a_m",
        format!(
            "a/b = {} (a {} mm, b {} mm) is outside [{lo}, {hi}], the ellipses Kalker's coefficients cover",
            crate::format::sig(g, 5),
            crate::format::sig(a_mm, 5),
            crate::format::sig(b_mm, 5)
        ),
    ))
}

impl CreepOptions {
    /// The SI request (mm → m); the error names the option.
    pub fn request(&self) -> Result<CreepRequest> {
        with_flag(check_ellipse(self.a_mm, self.b_mm))?;
        let law = self
            .law
            .law(self.polach_set, self.bound, self.grid, self.fastsim_variant);
        let creepage = Creepage {
            xi: self.xi,
            eta: self.eta,
            phi_per_m: self.phi_per_m,
        };
        let input = ContactInput {
            creepage,
            normal_force_n: self.fn_n,
            a_m: self.a_mm * 1e-3,
            b_m: self.b_mm * 1e-3,
            mu: self.mu,
            material: with_flag(Material::new(self.g_pa, self.nu))?,
            speed_m_s: self.speed_m_s,
        };
        Ok(CreepRequest {
            law,
            input,
            grid: self.grid,
            variant: self.fastsim_variant,
            convergence: self.convergence,
            curves: self.curves_out.is_some(),
        })
    }

    /// [`creep_study`] of [`CreepOptions::request`], its curves written to
    /// `--curves-out` (CSV, SVG and PNG); errors name the option or the file.
    pub fn study(&self) -> Result<CreepStudy> {
        let study = with_flag(creep_study(&self.request()?))?;
        if let Some(dir) = &self.curves_out {
            crate::io::create_dir(dir)?;
            for c in &study.curves {
                let csv = dir.join(format!("{}.csv", c.stem));
                crate::io::atomic_write(&csv, c.csv().as_bytes())
                    .map_err(|e| Error::Request(format!("cannot write {}: {e}", csv.display())))?;
                c.chart(&study.request.input)
                    .write(&dir.join(c.stem))
                    .map_err(|e| {
                        Error::Request(format!("cannot write figure in {}: {e}", dir.display()))
                    })?;
            }
        }
        Ok(study)
    }
}

/// The results of a [`CreepRequest`].
#[derive(Debug, Clone)]
pub struct CreepStudy {
    pub request: CreepRequest,
    pub forces: ContactForces,
    pub kalker: KalkerCoefficients,
    pub convergence: Option<Convergence>,
    /// The adhesion range (η ≤ 20 ‰, every law) and the sliding range (η ≤ 200 ‰).
    pub curves: Vec<CreepCurves>,
}

named!(Bound, "bound", ["parabolic" => Bound::Parabolic, "elliptic" => Bound::Elliptic]);
named!(FastsimVariant, "fastsim_variant", [
    "corrected" => FastsimVariant::Corrected,
    "classic" => FastsimVariant::Classic,
]);
named!(PolachParams, "polach_set", [
    "dry" => PolachParams::DRY,
    "wet" => PolachParams::WET,
    "kalker" => PolachParams::KALKER,
]);

/// A creep-force law by name; [`LawName::law`] adds its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawName {
    Linear,
    She,
    Polach,
    Fastsim,
}

named!(LawName, "law", [
    "linear" => LawName::Linear,
    "she" => LawName::She,
    "polach" => LawName::Polach,
    "fastsim" => LawName::Fastsim,
]);

impl LawName {
    /// The law with Polach's parameters, or FASTSIM's bound, N × N grid and variant.
    pub fn law(self, polach: PolachParams, bound: Bound, grid: usize, v: FastsimVariant) -> Law {
        match self {
            LawName::Linear => Law::Linear,
            LawName::She => Law::ShenHedrickElkins,
            LawName::Polach => Law::Polach(polach),
            LawName::Fastsim => Law::Fastsim(FastsimOptions::new(bound, grid).with_variant(v)),
        }
    }
}

/// The name of a law on the command line and in JSON.
pub fn law_key(law: &Law) -> &'static str {
    match law {
        Law::Linear => "linear",
        Law::ShenHedrickElkins => "she",
        Law::Polach(_) => "polach",
        Law::Fastsim(_) => "fastsim",
    }
}

fn lower(v: impl std::fmt::Debug) -> String {
    format!("{v:?}").to_lowercase()
}

/// Runs the request (validates the input first).
pub fn creep_study(request: &CreepRequest) -> Result<CreepStudy> {
    let input = &request.input;
    input.validate()?;
    let forces = creep_forces(&request.law, input)?;
    let kalker = kalker_coefficients(input.a_m, input.b_m, input.material.poisson_ratio)?;
    let convergence = match request.convergence {
        true => Some(convergence(input, request.variant)?),
        false => None,
    };
    let curves = match request.curves {
        true => {
            let laws = curve_laws(request.grid, request.variant);
            let sliding = laws.iter().filter(|(n, _)| !n.starts_with("linear"));
            vec![
                CreepCurves::of("creep_curves", 2e-4, input, laws.clone())?,
                CreepCurves::of(
                    "creep_curves_sliding",
                    2e-3,
                    input,
                    sliding.cloned().collect(),
                )?,
            ]
        }
        false => Vec::new(),
    };
    Ok(CreepStudy {
        request: *request,
        forces,
        kalker,
        convergence,
        curves,
    })
}

impl CreepStudy {
    /// μ Fn, the saturation force.
    fn limit(&self) -> f64 {
        self.request.input.mu * self.request.input.normal_force_n
    }

    /// The JSON object of docs/json.md (`creep`).
    pub fn json(&self) -> Value {
        let (f, k, limit) = (&self.forces, &self.kalker, self.limit());
        let mut v = json!({
            "law": law_key(&self.request.law),
            "fx_n": f.fx_n,
            "fy_n": f.fy_n,
            "mz_nm": f.mz_nm,
            "frictional_power_w": f.power.total_w(),
            "longitudinal_power_w": f.power.longitudinal_w,
            "lateral_power_w": f.power.lateral_w,
            "spin_power_w": f.power.spin_w,
            "fx_over_mu_fn": f.fx_n / limit,
            "fy_over_mu_fn": f.fy_n / limit,
            "kalker": {"c11": k.c11, "c22": k.c22, "c23": k.c23, "c33": k.c33,
                "c33_simplified": k.c33_simplified},
        });
        // Only FASTSIM integrates the power density over the patch: absent, not null.
        if let Some(p) = f.patch_power_w {
            v["patch_power_w"] = json!(p);
        }
        let fastsim = match self.request.law {
            Law::Fastsim(o) => Some(o),
            _ => None,
        };
        if fastsim.is_some() || self.convergence.is_some() {
            v["fastsim_variant"] = json!(lower(self.request.variant));
        }
        if let Some(o) = fastsim {
            v["bound"] = json!(lower(o.bound));
            v["grid"] = json!(self.request.grid);
        }
        if let Some(c) = &self.convergence {
            v["convergence"] = c.json();
        }
        v
    }

    /// The printed report: the adhesion-range curves (if computed), the forces and
    /// the convergence study (if computed).
    pub fn text(&self) -> Text {
        let mut t = Text::new();
        if let Some(c) = self.curves.first() {
            t.text(&c.text()).line("");
        }
        let (f, limit) = (&self.forces, self.limit());
        let mut rows = vec![
            vec!["Fx (N)".into(), sci(f.fx_n)],
            vec!["Fy (N)".into(), sci(f.fy_n)],
            vec!["Mz (N m)".into(), sci(f.mz_nm)],
            vec!["Fx/(μ Fn)".into(), sci(f.fx_n / limit)],
            vec!["Fy/(μ Fn)".into(), sci(f.fy_n / limit)],
            vec!["frictional power (W)".into(), sci(f.power.total_w())],
            vec![
                "  longitudinal −Fx ξ V (W)".into(),
                sci(f.power.longitudinal_w),
            ],
            vec!["  lateral −Fy η V (W)".into(), sci(f.power.lateral_w)],
            vec!["  spin −Mz φ V (W)".into(), sci(f.power.spin_w)],
        ];
        if let Some(p) = f.patch_power_w {
            rows.push(vec!["∫ power density dA (W)".into(), sci(p)]);
        }
        t.table(&["quantity", "value"], &rows);
        if let Some(c) = &self.convergence {
            t.line("").text(&c.text());
        }
        t
    }
}

/// FASTSIM grid study of one input.
#[derive(Debug, Clone)]
pub struct Convergence {
    /// (bound, N, Fy/(μFn), Mz).
    pub points: Vec<(Bound, usize, f64, f64)>,
    /// (bound, observed order of Fy, of Mz) from the three finest grids.
    pub orders: Vec<(Bound, f64, f64)>,
}

/// Grids of the convergence study.
pub const GRIDS: [usize; 8] = [10, 20, 40, 80, 160, 320, 640, 1280];

/// Observed order of convergence from the last three values of a grid sequence that
/// halves the step each time: log2 of the ratio of successive differences.
fn observed_order(v: &[f64]) -> f64 {
    let n = v.len();
    let (d1, d2) = (v[n - 2] - v[n - 3], v[n - 1] - v[n - 2]);
    (d1 / d2).abs().log2()
}

/// FASTSIM on every grid of [`GRIDS`] for both bounds.
pub fn convergence(input: &ContactInput, variant: FastsimVariant) -> Result<Convergence> {
    let limit = input.mu * input.normal_force_n;
    let mut c = Convergence {
        points: Vec::new(),
        orders: Vec::new(),
    };
    for bound in [Bound::Parabolic, Bound::Elliptic] {
        let (mut fy, mut mz) = (Vec::new(), Vec::new());
        for n in GRIDS {
            let f = fastsim(input, &FastsimOptions::new(bound, n).with_variant(variant))?;
            c.points.push((bound, n, f.fy_n / limit, f.mz_nm));
            fy.push(f.fy_n / limit);
            mz.push(f.mz_nm);
        }
        c.orders
            .push((bound, observed_order(&fy), observed_order(&mz)));
    }
    Ok(c)
}

impl Convergence {
    pub fn json(&self) -> Value {
        json!({
            "points": self.points.iter().map(|(b, n, fy, mz)| json!({
                "bound": lower(b), "grid": n,
                "fy_over_mu_fn": fy, "mz_nm": mz})).collect::<Vec<_>>(),
            "observed_order": self.orders.iter().map(|(b, o_fy, o_mz)| json!({
                "bound": lower(b), "fy": o_fy, "mz": o_mz}))
                .collect::<Vec<_>>(),
        })
    }

    pub fn text(&self) -> Text {
        let mut t = Text::new();
        t.line("FASTSIM grid convergence (N strips × N elements)");
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .map(|(b, n, fy, mz)| {
                vec![
                    lower(b),
                    n.to_string(),
                    format!("{fy:.6}"),
                    format!("{mz:.5}"),
                ]
            })
            .collect();
        t.table(&["bound", "N", "Fy/(μ Fn)", "Mz (N m)"], &rows);
        for (b, o_fy, o_mz) in &self.orders {
            t.line(format!(
                "observed order ({b:?}, N = 320/640/1280): Fy {o_fy:.2}, Mz {o_mz:.2}"
            ));
        }
        t
    }
}

/// The laws drawn in the creep-curve figure.
fn curve_laws(grid: usize, variant: FastsimVariant) -> Vec<(&'static str, Law)> {
    let fastsim = |bound| Law::Fastsim(FastsimOptions::new(bound, grid).with_variant(variant));
    vec![
        ("linear Kalker", Law::Linear),
        ("Shen–Hedrick–Elkins", Law::ShenHedrickElkins),
        ("Polach kA=kS=1, A=1", Law::Polach(PolachParams::KALKER)),
        ("Polach dry", Law::Polach(PolachParams::DRY)),
        ("Polach wet", Law::Polach(PolachParams::WET)),
        ("FASTSIM parabolic", fastsim(Bound::Parabolic)),
        ("FASTSIM elliptic", fastsim(Bound::Elliptic)),
    ]
}

/// −Fy/(μ0 Fn) of several laws against pure lateral creepage η = 0, step, … 100 step.
#[derive(Debug, Clone)]
pub struct CreepCurves {
    /// File stem (`creep_curves`, `creep_curves_sliding`).
    pub stem: &'static str,
    pub laws: Vec<&'static str>,
    pub etas: Vec<f64>,
    /// `table[i][j]`: law j at η i.
    pub table: Vec<Vec<f64>>,
}

impl CreepCurves {
    fn of(
        stem: &'static str,
        step: f64,
        base: &ContactInput,
        laws: Vec<(&'static str, Law)>,
    ) -> Result<Self> {
        let limit = base.mu * base.normal_force_n;
        let etas: Vec<f64> = (0..=100).map(|i| step * i as f64).collect();
        let mut table = vec![vec![0.0; laws.len()]; etas.len()];
        for (i, eta) in etas.iter().enumerate() {
            let input = ContactInput {
                creepage: Creepage {
                    xi: 0.0,
                    eta: *eta,
                    phi_per_m: 0.0,
                },
                ..*base
            };
            for (j, (_, law)) in laws.iter().enumerate() {
                // + 0.0 turns −0 into 0 for printing.
                table[i][j] = -creep_forces(law, &input)?.fy_n / limit + 0.0;
            }
        }
        Ok(CreepCurves {
            stem,
            laws: laws.iter().map(|(n, _)| *n).collect(),
            etas,
            table,
        })
    }

    /// `eta,<law>,…` with every η.
    pub fn csv(&self) -> String {
        let mut csv = String::from("eta");
        for name in &self.laws {
            csv.push_str(&format!(
                ",{}",
                crate::io::csv_text(&name.replace(',', ";"))
            ));
        }
        csv.push('\n');
        for (eta, row) in self.etas.iter().zip(&self.table) {
            csv.push_str(&format!("{eta:e}"));
            for v in row {
                csv.push_str(&format!(",{v:.6e}"));
            }
            csv.push('\n');
        }
        csv
    }

    /// The figure (curves cut above 1.3 μ0 Fn; the linear law dashed).
    pub fn chart(&self, base: &ContactInput) -> Chart {
        let series = self
            .laws
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let pts: Vec<(f64, f64)> = self
                    .etas
                    .iter()
                    .zip(&self.table)
                    .map(|(e, row)| (e * 1e3, row[j]))
                    .filter(|(_, y)| *y <= 1.3)
                    .collect();
                match j {
                    0 => Series::dashed(*name, pts),
                    _ => Series::line(*name, pts),
                }
            })
            .collect();
        Chart {
            title: format!(
                "Creep curves: a = {:.1} mm, b = {:.1} mm, Fn = {:.0} kN, μ0 = {}, V = {} m/s",
                base.a_m * 1e3,
                base.b_m * 1e3,
                base.normal_force_n * 1e-3,
                base.mu,
                base.speed_m_s
            ),
            x_label: "lateral creepage η (‰), ξ = φ = 0".into(),
            y_label: "−Fy / (μ0 Fn) (–)".into(),
            series,
            x_log: false,
            y_log: false,
        }
    }

    /// Every tenth η of the table.
    pub fn text(&self) -> Text {
        let mut t = Text::new();
        t.line("Creep curves −Fy/(μ0 Fn) versus η (every 2‰; full table in creep_curves.csv)");
        let mut header = vec!["η"];
        header.extend(self.laws.iter().copied());
        let rows: Vec<Vec<String>> = self
            .etas
            .iter()
            .zip(&self.table)
            .step_by(10)
            .map(|(e, row)| {
                let mut r = vec![format!("{e:.4}")];
                r.extend(row.iter().map(|v| format!("{v:.4}")));
                r
            })
            .collect();
        t.table(&header, &rows);
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_creep_curve_that_is_not_finite_is_not_written() {
        let curves = CreepCurves {
            stem: "creep_curves",
            laws: vec!["Polach"],
            etas: vec![0.0, 1.0],
            table: vec![vec![0.0], vec![f64::INFINITY]],
        };
        let dir = std::env::temp_dir().join(format!("corr-creep-inf-{}", std::process::id()));
        let path = dir.join("creep_curves.csv");
        let e = crate::io::atomic_write(&path, curves.csv().as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3") && e.contains("`Polach`") && e.contains("inf"),
            "{e}"
        );
        assert!(!path.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The CLI's defaults (the reference case of issue 5).
    fn reference() -> CreepOptions {
        CreepOptions {
            law: LawName::Fastsim,
            bound: Bound::Parabolic,
            fastsim_variant: FastsimVariant::Corrected,
            fn_n: 82e3,
            a_mm: 8.0,
            b_mm: 4.0,
            xi: 0.0,
            eta: -6.25e-4,
            phi_per_m: 0.625,
            mu: 0.3,
            g_pa: 82e9,
            nu: 0.28,
            speed_m_s: 15.0,
            grid: 40,
            polach_set: PolachParams::DRY,
            convergence: false,
            curves_out: None,
        }
    }

    #[test]
    fn the_request_has_the_semi_axes_in_metres() {
        let r = reference().request().unwrap();
        // mm × 1e-3: one rounding of the product.
        assert!((r.input.a_m - 0.008).abs() <= 1e-18);
        assert!((r.input.b_m - 0.004).abs() <= 1e-18);
        assert!(!r.curves && !r.convergence);
    }

    #[test]
    fn a_bad_input_names_its_option() {
        let bad_nu = CreepOptions {
            nu: 0.7,
            ..reference()
        };
        let e = bad_nu.request().unwrap_err().to_string();
        assert!(e.starts_with("creep: bad input --nu: "), "{e}");
        let bad_a = CreepOptions {
            a_mm: -1.0,
            ..reference()
        };
        let e = bad_a.study().unwrap_err().to_string();
        assert!(e.starts_with("creep: bad input --a-mm: "), "{e}");
        // A 1e-6 by 1000 mm ellipse (a/b = 1e-9): C33 of the asymptote would be 8.6e8.
        let needle = CreepOptions {
            a_mm: 1e-6,
            b_mm: 1000.0,
            ..reference()
        };
        let e = needle.request().unwrap_err().to_string();
        assert!(e.contains("a/b = 1e-9") && e.contains("[0.05, 10]"), "{e}");
    }
}
