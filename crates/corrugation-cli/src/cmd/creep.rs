//! `creep`: contact forces of one wheel–rail contact by a creep-force law
//! (`corrugation::contact::study`); optionally the creep curves of every law and
//! FASTSIM's grid convergence.

use crate::common::{choice, emit, print_json, write_text, OutputArg};
use anyhow::{Context, Result};
use corrugation::contact::study::{creep_study, CreepRequest, LawName};
use corrugation::contact::{Bound, ContactInput, Creepage, FastsimVariant, Material, PolachParams};
use std::path::PathBuf;

/// Defaults: the reference case of issue 5 (a = 8 mm, b = 4 mm, Fn = 82 kN, …).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Creep-force law: linear Kalker, Shen–Hedrick–Elkins, Polach, FASTSIM.
    #[arg(long, value_parser = choice::<LawName>())]
    pub law: LawName,
    /// FASTSIM traction bound.
    #[arg(long, default_value = "parabolic", value_parser = choice::<Bound>())]
    pub bound: Bound,
    /// FASTSIM flexibilities: CONTACT's large-creepage correction or Kalker's
    /// (also used by --convergence and --curves-out).
    #[arg(long, default_value = "corrected", value_parser = choice::<FastsimVariant>())]
    pub fastsim_variant: FastsimVariant,
    /// Normal load (N).
    #[arg(long, default_value_t = 82e3)]
    pub fn_n: f64,
    /// Contact semi-axis in the rolling direction (mm).
    #[arg(long, default_value_t = 8.0)]
    pub a_mm: f64,
    /// Lateral contact semi-axis (mm).
    #[arg(long, default_value_t = 4.0)]
    pub b_mm: f64,
    /// Longitudinal creepage ξ (–).
    #[arg(long, default_value_t = 0.0)]
    pub xi: f64,
    /// Lateral creepage η (–).
    #[arg(long, default_value_t = -6.25e-4)]
    pub eta: f64,
    /// Spin creepage φ (1/m).
    #[arg(long, default_value_t = 0.625)]
    pub phi_per_m: f64,
    /// Friction coefficient (Polach: μ0 at zero slip velocity).
    #[arg(long, default_value_t = 0.3)]
    pub mu: f64,
    /// Shear modulus G (Pa).
    #[arg(long, default_value_t = 82e9)]
    pub g_pa: f64,
    /// Poisson ratio ν ∈ [0, 0.5].
    #[arg(long, default_value_t = 0.28)]
    pub nu: f64,
    /// Rolling speed (m/s).
    #[arg(long, default_value_t = 15.0)]
    pub speed_m_s: f64,
    /// FASTSIM grid: N strips × N elements.
    #[arg(long, default_value_t = 40, value_parser = crate::common::count_usize::<2, 2_000>)]
    pub grid: usize,
    /// Parameter set of Polach's law: Polach (2005) dry or wet, or kA = kS = 1 with
    /// constant friction (docs/models.md).
    #[arg(long, default_value = "dry", value_parser = choice::<PolachParams>())]
    pub polach_set: PolachParams,
    /// Also report FASTSIM's grid convergence (both bounds, N = 10 … 1280).
    #[arg(long)]
    pub convergence: bool,
    /// Write the creep curves of every law to DIR/creep_curves{,_sliding}.{csv,svg,png}
    /// (see docs/formats.md).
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

fn with_flag<T>(r: corrugation::Result<T>) -> Result<T> {
    r.map_err(|e| {
        let flag = match &e {
            corrugation::Error::InvalidParameter { key, .. } => flag_of(key).to_string(),
            _ => String::new(),
        };
        anyhow::Error::new(e).context(format!("creep: bad input {flag}"))
    })
}

fn request(a: &Args) -> Result<CreepRequest> {
    let law = a.law.law(a.polach_set, a.bound, a.grid, a.fastsim_variant);
    let creepage = Creepage {
        xi: a.xi,
        eta: a.eta,
        phi_per_m: a.phi_per_m,
    };
    let input = ContactInput {
        creepage,
        normal_force_n: a.fn_n,
        a_m: a.a_mm * 1e-3,
        b_m: a.b_mm * 1e-3,
        mu: a.mu,
        material: with_flag(Material::new(a.g_pa, a.nu))?,
        speed_m_s: a.speed_m_s,
    };
    let (grid, convergence, curves) = (a.grid, a.convergence, a.curves_out.is_some());
    Ok(CreepRequest {
        law,
        input,
        grid,
        variant: a.fastsim_variant,
        convergence,
        curves,
    })
}

pub fn run(args: Args) -> Result<()> {
    let study = with_flag(creep_study(&request(&args)?))?;
    if let Some(dir) = &args.curves_out {
        corrugation::io::create_dir(dir)?;
        for c in &study.curves {
            write_text(&dir.join(format!("{}.csv", c.stem)), &c.csv())?;
            c.chart(&study.request.input)
                .write(&dir.join(c.stem))
                .with_context(|| format!("cannot write figure in {}", dir.display()))?;
        }
    }
    match args.output.json {
        true => print_json(&study.json()),
        false => emit(study.text().as_str()),
    }
}
