//! `creep`: contact forces of one wheel–rail contact by a creep-force law (linear
//! Kalker, Shen–Hedrick–Elkins, Polach, FASTSIM); optionally the creep curves of every
//! law (table, CSV, figure) and FASTSIM's grid convergence.

use crate::common::{print_json, print_table, sci, write_text, OutputArg};
use anyhow::{Context, Result};
use corrugation::contact::{
    creep_forces, kalker_coefficients, Bound, ContactForces, ContactInput, Creepage,
    FastsimOptions, FastsimVariant, Law, Material, PolachParams,
};
use corrugation::plot::{Chart, Series};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawArg {
    Linear,
    She,
    Polach,
    Fastsim,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundArg {
    Parabolic,
    Elliptic,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FastsimVariantArg {
    /// Vollebregt's CONTACT large-creepage correction: the three flexibilities blend
    /// into one as the creepage grows, so that full sliding follows the slip.
    Corrected,
    /// Kalker's original three flexibilities at every creepage.
    Classic,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolachSetArg {
    /// Polach (2005) dry: kA 1.0, kS 0.4, A 0.4, B 0.6 s/m.
    Dry,
    /// Polach (2005) wet: kA 0.3, kS 0.1, A 0.4, B 0.2 s/m.
    Wet,
    /// kA = kS = 1, constant friction (initial slope = Kalker).
    Kalker,
}

/// Defaults: the reference case of issue 5 (a = 8 mm, b = 4 mm, Fn = 82 kN, …).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Creep-force law.
    #[arg(long, value_enum)]
    pub law: LawArg,
    /// FASTSIM traction bound.
    #[arg(long, value_enum, default_value = "parabolic")]
    pub bound: BoundArg,
    /// FASTSIM flexibilities (also used by --convergence and --curves-out).
    #[arg(long, value_enum, default_value = "corrected")]
    pub fastsim_variant: FastsimVariantArg,
    /// Normal load (N).
    #[arg(long, default_value_t = 82e3, allow_negative_numbers = true)]
    pub fn_n: f64,
    /// Contact semi-axis in the rolling direction (mm).
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub a_mm: f64,
    /// Lateral contact semi-axis (mm).
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    pub b_mm: f64,
    /// Longitudinal creepage ξ (–).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub xi: f64,
    /// Lateral creepage η (–).
    #[arg(long, default_value_t = -6.25e-4, allow_negative_numbers = true)]
    pub eta: f64,
    /// Spin creepage φ (1/m).
    #[arg(long, default_value_t = 0.625, allow_negative_numbers = true)]
    pub phi_per_m: f64,
    /// Friction coefficient (Polach: μ0 at zero slip velocity).
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub mu: f64,
    /// Shear modulus G (Pa).
    #[arg(long, default_value_t = 82e9, allow_negative_numbers = true)]
    pub g_pa: f64,
    /// Poisson ratio ν ∈ [0, 0.5].
    #[arg(long, default_value_t = 0.28, allow_negative_numbers = true)]
    pub nu: f64,
    /// Rolling speed (m/s).
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub speed_m_s: f64,
    /// FASTSIM grid: N strips × N elements.
    #[arg(long, default_value_t = 40, value_parser = crate::common::count_usize::<2, 2_000>)]
    pub grid: usize,
    /// Parameter set of Polach's law.
    #[arg(long, value_enum, default_value = "dry")]
    pub polach_set: PolachSetArg,
    /// Also report FASTSIM's grid convergence (both bounds, N = 10 … 1280).
    #[arg(long)]
    pub convergence: bool,
    /// Write the creep curves of every law (pure lateral creepage, at the given load,
    /// ellipse, μ and speed) to DIR/creep_curves.{csv,svg,png} (η ≤ 20 ‰) and
    /// DIR/creep_curves_sliding.{csv,svg,png} (η ≤ 200 ‰, falling friction).
    #[arg(long, value_name = "DIR")]
    pub curves_out: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

/// The CLI flag of a library parameter key, for error messages.
fn flag_of(key: &str) -> &str {
    match key {
        "normal_force_n" => "--fn-n",
        "semi_axis_a_m" => "--a-mm",
        "semi_axis_b_m" => "--b-mm",
        "xi" => "--xi",
        "eta" => "--eta",
        "phi_per_m" => "--phi-per-m",
        "mu" => "--mu",
        "shear_modulus_pa" => "--g-pa",
        "poisson_ratio" => "--nu",
        "speed_m_s" => "--speed-m-s",
        "grid_nx" | "grid_ny" => "--grid",
        other => other,
    }
}

fn with_flag<T>(r: corrugation::Result<T>) -> Result<T> {
    r.map_err(|e| {
        let flag = match &e {
            corrugation::Error::InvalidParameter { key, .. } => flag_of(key).to_string(),
            _ => String::new(),
        };
        anyhow::Error::new(e).context(format!("creep: bad input {flag}"))
    })
}

fn polach_params(set: PolachSetArg) -> PolachParams {
    match set {
        PolachSetArg::Dry => PolachParams::DRY,
        PolachSetArg::Wet => PolachParams::WET,
        PolachSetArg::Kalker => PolachParams::KALKER,
    }
}

fn bound_of(b: BoundArg) -> Bound {
    match b {
        BoundArg::Parabolic => Bound::Parabolic,
        BoundArg::Elliptic => Bound::Elliptic,
    }
}

fn input_of(args: &Args) -> Result<ContactInput> {
    let material = with_flag(Material::new(args.g_pa, args.nu))?;
    let input = ContactInput {
        creepage: Creepage {
            xi: args.xi,
            eta: args.eta,
            phi_per_m: args.phi_per_m,
        },
        normal_force_n: args.fn_n,
        a_m: args.a_mm * 1e-3,
        b_m: args.b_mm * 1e-3,
        mu: args.mu,
        material,
        speed_m_s: args.speed_m_s,
    };
    with_flag(input.validate())?;
    Ok(input)
}

fn variant_of(v: FastsimVariantArg) -> FastsimVariant {
    match v {
        FastsimVariantArg::Corrected => FastsimVariant::Corrected,
        FastsimVariantArg::Classic => FastsimVariant::Classic,
    }
}

fn law_of(args: &Args) -> Law {
    match args.law {
        LawArg::Linear => Law::Linear,
        LawArg::She => Law::ShenHedrickElkins,
        LawArg::Polach => Law::Polach(polach_params(args.polach_set)),
        LawArg::Fastsim => Law::Fastsim(
            FastsimOptions::new(bound_of(args.bound), args.grid)
                .with_variant(variant_of(args.fastsim_variant)),
        ),
    }
}

pub fn run(args: Args) -> Result<()> {
    let input = input_of(&args)?;
    let law = law_of(&args);
    let f = with_flag(creep_forces(&law, &input))?;
    let k = with_flag(kalker_coefficients(
        input.a_m,
        input.b_m,
        input.material.poisson_ratio,
    ))?;
    let variant = variant_of(args.fastsim_variant);
    let convergence = if args.convergence {
        Some(convergence(&input, variant)?)
    } else {
        None
    };
    if let Some(dir) = &args.curves_out {
        corrugation::io::create_dir(dir)?;
        write_curves(dir, &input, args.grid, variant, args.output.json)?;
    }
    let limit = input.mu * input.normal_force_n;
    if args.output.json {
        let mut v = json!({
            "law": format!("{:?}", args.law).to_lowercase(),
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
        if args.law == LawArg::Fastsim || args.convergence {
            v["fastsim_variant"] = json!(format!("{:?}", args.fastsim_variant).to_lowercase());
        }
        if args.law == LawArg::Fastsim {
            v["bound"] = json!(format!("{:?}", args.bound).to_lowercase());
            v["grid"] = json!(args.grid);
        }
        if let Some(c) = &convergence {
            v["convergence"] = c.to_json();
        }
        return print_json(&v);
    }
    print_table(&["quantity", "value"], &result_rows(&f, limit));
    if let Some(c) = &convergence {
        println!();
        c.print();
    }
    Ok(())
}

fn result_rows(f: &ContactForces, limit: f64) -> Vec<Vec<String>> {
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
    rows
}

/// FASTSIM grid study of one input.
struct Convergence {
    /// (bound, N, Fy/(μFn), Mz).
    points: Vec<(Bound, usize, f64, f64)>,
    /// (bound, observed order of Fy, of Mz) from the three finest grids.
    orders: Vec<(Bound, f64, f64)>,
}

const GRIDS: [usize; 8] = [10, 20, 40, 80, 160, 320, 640, 1280];

fn observed_order(v: &[f64]) -> f64 {
    let n = v.len();
    let (d1, d2) = (v[n - 2] - v[n - 3], v[n - 1] - v[n - 2]);
    (d1 / d2).abs().log2()
}

fn convergence(input: &ContactInput, variant: FastsimVariant) -> Result<Convergence> {
    let limit = input.mu * input.normal_force_n;
    let mut c = Convergence {
        points: Vec::new(),
        orders: Vec::new(),
    };
    for bound in [Bound::Parabolic, Bound::Elliptic] {
        let (mut fy, mut mz) = (Vec::new(), Vec::new());
        for n in GRIDS {
            let f = with_flag(corrugation::contact::fastsim(
                input,
                &FastsimOptions::new(bound, n).with_variant(variant),
            ))?;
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
    fn to_json(&self) -> serde_json::Value {
        json!({
            "points": self.points.iter().map(|(b, n, fy, mz)| json!({
                "bound": format!("{b:?}").to_lowercase(), "grid": n,
                "fy_over_mu_fn": fy, "mz_nm": mz})).collect::<Vec<_>>(),
            "observed_order": self.orders.iter().map(|(b, o_fy, o_mz)| json!({
                "bound": format!("{b:?}").to_lowercase(), "fy": o_fy, "mz": o_mz}))
                .collect::<Vec<_>>(),
        })
    }

    fn print(&self) {
        println!("FASTSIM grid convergence (N strips × N elements)");
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .map(|(b, n, fy, mz)| {
                vec![
                    format!("{b:?}").to_lowercase(),
                    n.to_string(),
                    format!("{fy:.6}"),
                    format!("{mz:.5}"),
                ]
            })
            .collect();
        print_table(&["bound", "N", "Fy/(μ Fn)", "Mz (N m)"], &rows);
        for (b, o_fy, o_mz) in &self.orders {
            println!(
                "observed order ({:?}, N = 320/640/1280): Fy {o_fy:.2}, Mz {o_mz:.2}",
                b
            );
        }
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

/// Both figures: the adhesion range (η ≤ 20 ‰, every law) and the sliding range
/// (η ≤ 200 ‰) where Polach's falling friction shows.
fn write_curves(
    dir: &Path,
    base: &ContactInput,
    grid: usize,
    variant: FastsimVariant,
    quiet: bool,
) -> Result<()> {
    write_curve_set(
        dir,
        "creep_curves",
        2e-4,
        base,
        curve_laws(grid, variant),
        quiet,
    )?;
    let sliding: Vec<_> = curve_laws(grid, variant)
        .into_iter()
        .filter(|(name, _)| !name.starts_with("linear"))
        .collect();
    write_curve_set(dir, "creep_curves_sliding", 2e-3, base, sliding, true)
}

fn write_curve_set(
    dir: &Path,
    stem: &str,
    step: f64,
    base: &ContactInput,
    laws: Vec<(&'static str, Law)>,
    quiet: bool,
) -> Result<()> {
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
            table[i][j] = -with_flag(creep_forces(law, &input))?.fy_n / limit + 0.0;
        }
    }
    let mut csv = String::from("eta");
    for (name, _) in &laws {
        csv.push_str(&format!(",{}", name.replace(',', ";")));
    }
    csv.push('\n');
    for (i, eta) in etas.iter().enumerate() {
        csv.push_str(&format!("{eta:e}"));
        for v in &table[i] {
            csv.push_str(&format!(",{v:.6e}"));
        }
        csv.push('\n');
    }
    write_text(&dir.join(format!("{stem}.csv")), &csv)?;
    let series = laws
        .iter()
        .enumerate()
        .map(|(j, (name, _))| {
            let pts: Vec<(f64, f64)> = etas
                .iter()
                .zip(&table)
                .map(|(e, row)| (e * 1e3, row[j]))
                .filter(|(_, y)| *y <= 1.3)
                .collect();
            if j == 0 {
                Series::dashed(*name, pts)
            } else {
                Series::line(*name, pts)
            }
        })
        .collect();
    let chart = Chart {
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
    };
    chart
        .write(&dir.join(stem))
        .with_context(|| format!("cannot write figure in {}", dir.display()))?;
    if !quiet {
        println!("Creep curves −Fy/(μ0 Fn) versus η (every 2‰; full table in creep_curves.csv)");
        let mut header = vec!["η"];
        header.extend(laws.iter().map(|(n, _)| *n));
        let rows: Vec<Vec<String>> = etas
            .iter()
            .zip(&table)
            .enumerate()
            .filter(|(i, _)| i % 10 == 0)
            .map(|(_, (e, row))| {
                let mut r = vec![format!("{e:.4}")];
                r.extend(row.iter().map(|v| format!("{v:.4}")));
                r
            })
            .collect();
        print_table(&header, &rows);
        println!();
    }
    Ok(())
}
