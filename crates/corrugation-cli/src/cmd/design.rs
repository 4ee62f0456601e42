//! `design`: the speed strategy that slows corrugation most within the line's limits
//! (the inverse problem), its Pareto front against the journey-time penalty, a ready
//! `[speed]` section and the figures.

use super::growth::{spectrum, RangeArg};
use crate::common::{print_json, print_table, sci, write_text, OutputArg, SiteArg};
use anyhow::{bail, Context, Result};
use corrugation::control::StationSpeeds;
use corrugation::design::strategy::absolute_files;
use corrugation::design::{
    design, design_for_budgets, Baseline, DesignOptions, DesignProblem, DesignResult, Evaluation,
    Family, Limits, SearchOptions, Strategy, TractionSetup,
};
use corrugation::plot::{Chart, Series};
use corrugation::site::speed_from_raw;
use corrugation::units::{kmh_to_ms, ms_to_kmh};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FamilyArg {
    Spread,
    Classes,
    Band,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Strategy family: spread scaling, k advisory speed classes, or a randomised band.
    #[arg(long, value_enum, default_value_t = FamilyArg::Classes)]
    pub family: FamilyArg,
    /// Number of advisory classes (family classes).
    #[arg(long, default_value_t = 2)]
    pub classes: usize,
    /// Line speed: upper bound on every target (km/h); default the measured mean + 3 sd.
    #[arg(long)]
    pub line_speed_kmh: Option<f64>,
    /// Minimum speed: lower bound on every target (km/h); default the measured mean − 3 sd.
    #[arg(long)]
    pub min_speed_kmh: Option<f64>,
    /// Length of the site over which the journey time is counted (m).
    #[arg(long, default_value_t = 500.0)]
    pub site_length_m: f64,
    /// Largest mean journey-time penalty per train against the measured speeds (s);
    /// none by default.
    #[arg(long, allow_negative_numbers = true)]
    pub journey_time_budget_s: Option<f64>,
    /// Largest relative increase of the mean absolute acceleration before the site
    /// (Eq. 4–5, as `traction` computes it; 0.01 = 1 %); none by default.
    #[arg(long)]
    pub max_traction_increase: Option<f64>,
    /// Share of trains that follow the advice (the rest keep the measured speeds).
    #[arg(long, default_value_t = 1.0)]
    pub compliance: f64,
    /// Driver scatter about an advised target (km/h); default the measured sd.
    #[arg(long)]
    pub driver_sd_kmh: Option<f64>,
    /// Seed of the global search (same seed, same result).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Independent swarms of the global search.
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Points of the Pareto front (0: none).
    #[arg(long, default_value_t = 6)]
    pub pareto_points: usize,
    /// Also solve for each of these journey-time budgets (s, comma separated) and
    /// print one row per budget, beside the paper's sd ×2 and 50 %-compliance
    /// scenarios.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub budgets_s: Vec<f64>,
    /// Write the site with the best `[speed]` section to this file.
    #[arg(long, value_name = "FILE")]
    pub write_site: Option<PathBuf>,
    /// Write the figures STEM_pareto and STEM_spectrum (SVG and PNG).
    #[arg(long, value_name = "STEM")]
    pub plot: Option<PathBuf>,
    /// Distance d between the station and the site (m), Eq. (4)–(5).
    #[arg(long, default_value_t = 70.0)]
    pub approach_distance_m: f64,
    /// Fraction of trains stopping at the station.
    #[arg(long, default_value_t = 0.5)]
    pub stopping_fraction: f64,
    /// Centre of the express trains' speed at the station (km/h).
    #[arg(long, default_value_t = 60.0)]
    pub express_speed_kmh: f64,
    #[command(flatten)]
    pub range: RangeArg,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let model = site.model()?;
    let dist = site.speed()?;
    let base_dir = args
        .site
        .site
        .as_deref()
        .and_then(Path::parent)
        .unwrap_or(Path::new("."));
    let raw = absolute_files(
        site.raw
            .speed
            .as_ref()
            .context("the site has no [speed] section")?,
        base_dir,
    );
    let family = match args.family {
        FamilyArg::Spread => Family::Spread,
        FamilyArg::Classes => {
            if !(1..=8).contains(&args.classes) {
                bail!("--classes must be in 1..=8, got {}", args.classes);
            }
            Family::Classes(args.classes)
        }
        FamilyArg::Band => Family::Band,
    };
    let defaults = Limits::around(dist);
    let limits = Limits {
        line_speed: args
            .line_speed_kmh
            .map(kmh_to_ms)
            .unwrap_or(defaults.line_speed),
        min_speed: args
            .min_speed_kmh
            .map(kmh_to_ms)
            .unwrap_or(defaults.min_speed),
        site_length: args.site_length_m,
        journey_time_budget: args.journey_time_budget_s,
        max_traction_increase: args.max_traction_increase,
        compliance: args.compliance,
    };
    let problem = DesignProblem {
        model,
        baseline: Baseline { dist, raw: &raw },
        range: args.range.range()?,
        family,
        driver_sd: args
            .driver_sd_kmh
            .map(kmh_to_ms)
            .unwrap_or_else(|| dist.sd()),
        limits,
        traction: TractionSetup {
            station: StationSpeeds {
                stopping_fraction: args.stopping_fraction,
                stopping_speed: 0.0,
                express_speed: kmh_to_ms(args.express_speed_kmh),
                sd: dist.sd(),
            },
            approach_distance: args.approach_distance_m,
        },
    };
    let search = SearchOptions {
        starts: args.starts.clamp(1, 64),
        seed: args.seed,
        ..SearchOptions::default()
    };
    let result = design(
        &problem,
        DesignOptions {
            search,
            pareto_points: args.pareto_points.min(50),
        },
    )
    .context("design")?;
    let budgets = if args.budgets_s.is_empty() {
        Vec::new()
    } else {
        budget_rows(&problem, &args.budgets_s, search)?
    };
    if let Some(path) = &args.write_site {
        let mut out = site.clone();
        out.raw.speed = Some(result.best.speed.clone());
        let text = out.to_toml().context("cannot format the site")?;
        let header = format!(
            "# Written by `corrugation design` ({}): best strategy {}\n# Gr {} per pass against {} measured.\n",
            family_name(family),
            result.best.strategy.describe(),
            sci(result.best.growth.growth_rate),
            sci(result.baseline.growth_rate)
        );
        write_text(path, &(header + &text))?;
    }
    if let Some(stem) = &args.plot {
        write_figures(&problem, &result, stem)?;
    }
    if args.output.json {
        return print_json(&to_json(&site.name, family, &limits, &result, &budgets)?);
    }
    print_summary(&site.name, family, &limits, &result, &budgets);
    Ok(())
}

fn family_name(f: Family) -> String {
    match f {
        Family::Spread => "spread".into(),
        Family::Classes(k) => format!("{k} classes"),
        Family::Band => "band".into(),
    }
}

/// One row of the table per budget, or a reference scenario.
struct BudgetRow {
    label: String,
    budget_s: Option<f64>,
    eval: std::result::Result<Evaluation, String>,
}

fn budget_rows(
    problem: &DesignProblem<'_>,
    budgets: &[f64],
    search: SearchOptions,
) -> Result<Vec<BudgetRow>> {
    let mut rows: Vec<BudgetRow> = design_for_budgets(problem, budgets, search)?
        .into_iter()
        .map(|(b, e)| BudgetRow {
            label: format!("budget {b} s"),
            budget_s: Some(b),
            eval: e.map_err(|e| e.to_string()),
        })
        .collect();
    // The paper's scenarios evaluated under the same site length and traction setup.
    for (label, c) in [
        ("paper: sd ×2 (Section 5)", 1.0),
        ("paper: sd ×2, 50 % compliance (Section 6.2)", 0.5),
    ] {
        rows.push(BudgetRow {
            label: label.into(),
            budget_s: None,
            eval: problem
                .evaluate_at_compliance(&Strategy::Spread { sd_scale: 2.0 }, c)
                .map_err(|e| e.to_string()),
        });
    }
    Ok(rows)
}

fn evaluation_json(e: &Evaluation) -> Result<Value> {
    Ok(json!({
        "growth_rate": e.growth.growth_rate,
        "dominant_wavelength_m": e.growth.dominant_wavelength_m,
        "dominant_frequency_hz": e.growth.dominant_frequency_hz,
        "journey_time_penalty_s": e.journey_time_penalty_s,
        "traction_relative_increase": e.traction_relative_increase,
        "grind_interval_factor": e.grind_interval_factor,
        "grinding_cost_saving_fraction": e.grinding_cost_saving_fraction,
        "compliance": e.compliance,
        "within_limits": e.feasible,
        "strategy": e.strategy.to_json(),
        "speed": serde_json::to_value(&e.speed)?,
    }))
}

fn to_json(
    name: &str,
    family: Family,
    limits: &Limits,
    r: &DesignResult,
    budgets: &[BudgetRow],
) -> Result<Value> {
    Ok(json!({
        "site": name,
        "family": family_name(family),
        "limits": {
            "line_speed_kmh": ms_to_kmh(limits.line_speed),
            "min_speed_kmh": ms_to_kmh(limits.min_speed),
            "site_length_m": limits.site_length,
            "journey_time_budget_s": limits.journey_time_budget,
            "max_traction_increase": limits.max_traction_increase,
            "compliance": limits.compliance,
        },
        "baseline": {
            "growth_rate": r.baseline.growth_rate,
            "dominant_wavelength_m": r.baseline.dominant_wavelength_m,
            "journey_time_s": r.baseline_journey_time_s,
            "mean_abs_accel_m_s2": r.baseline_mean_abs_accel_m_s2,
        },
        "best": evaluation_json(&r.best)?,
        "pareto": r.pareto,
        "budgets": budgets.iter().map(|b| Ok(json!({
            "label": b.label,
            "journey_time_budget_s": b.budget_s,
            "result": match &b.eval { Ok(e) => evaluation_json(e)?, Err(m) => json!({"error": m}) },
        }))).collect::<Result<Vec<_>>>()?,
        "evaluations": r.evaluations,
    }))
}

fn print_summary(name: &str, family: Family, l: &Limits, r: &DesignResult, budgets: &[BudgetRow]) {
    println!(
        "{name}: {} within targets [{:.1}, {:.1}] km/h, site {} m, compliance {}",
        family_name(family),
        ms_to_kmh(l.min_speed),
        ms_to_kmh(l.line_speed),
        l.site_length,
        l.compliance
    );
    println!("best strategy: {}", r.best.strategy.describe());
    let b = &r.best;
    print_table(
        &["quantity", "measured", "best"],
        &[
            vec![
                "growth rate Gr (per pass)".into(),
                sci(r.baseline.growth_rate),
                sci(b.growth.growth_rate),
            ],
            vec![
                "dominant wavelength (mm)".into(),
                sci(1e3 * r.baseline.dominant_wavelength_m),
                sci(1e3 * b.growth.dominant_wavelength_m),
            ],
            vec![
                "mean journey time over the site (s)".into(),
                format!("{:.2}", r.baseline_journey_time_s),
                format!(
                    "{:.2}",
                    r.baseline_journey_time_s + b.journey_time_penalty_s
                ),
            ],
            vec![
                "grind-interval factor".into(),
                "1".into(),
                format!("{:.3}", b.grind_interval_factor),
            ],
            vec![
                "grinding cost saving (%)".into(),
                "0".into(),
                format!("{:.1}", 100.0 * b.grinding_cost_saving_fraction),
            ],
            vec![
                "traction ⟨|a|⟩ change (%)".into(),
                "0".into(),
                format!("{:+.2}", 100.0 * b.traction_relative_increase),
            ],
        ],
    );
    if !r.pareto.is_empty() {
        println!("\nPareto front (Gr against journey-time penalty):");
        print_table(
            &["journey-time penalty (s)", "Gr (per pass)"],
            &r.pareto
                .iter()
                .map(|p| {
                    vec![
                        format!("{:.2}", p.journey_time_penalty_s),
                        sci(p.growth_rate),
                    ]
                })
                .collect::<Vec<_>>(),
        );
    }
    if !budgets.is_empty() {
        println!(
            "\nBest strategy per journey-time budget (site {} m):",
            l.site_length
        );
        let rows: Vec<Vec<String>> = budgets
            .iter()
            .map(|b| match &b.eval {
                Ok(e) => vec![
                    b.label.clone(),
                    sci(e.growth.growth_rate),
                    format!("{:.3}", e.grind_interval_factor),
                    format!("{:.1}", 100.0 * e.grinding_cost_saving_fraction),
                    format!("{:+.2}", e.journey_time_penalty_s),
                    format!("{:+.2}", 100.0 * e.traction_relative_increase),
                    if e.feasible { "yes" } else { "no" }.into(),
                    e.strategy.describe(),
                ],
                Err(m) => vec![b.label.clone(), format!("infeasible: {m}")],
            })
            .collect();
        print_table(
            &[
                "case",
                "Gr",
                "interval factor",
                "saving (%)",
                "penalty (s)",
                "traction (%)",
                "within limits",
                "strategy",
            ],
            &rows,
        );
    }
}

fn write_figures(problem: &DesignProblem<'_>, r: &DesignResult, stem: &Path) -> Result<()> {
    let with_suffix = |s: &str| {
        let mut name = stem
            .file_name()
            .map(|n| n.to_os_string())
            .unwrap_or_default();
        name.push(s);
        stem.with_file_name(name)
    };
    let pareto = Chart {
        title: "Pareto front: growth rate against journey-time penalty".into(),
        x_label: format!(
            "mean journey-time penalty over {} m (s per train)",
            problem.limits.site_length
        ),
        y_label: "growth rate Gr (×10⁻⁶ per pass)".into(),
        series: vec![
            Series::line(
                "minimum Gr for the penalty",
                r.pareto
                    .iter()
                    .map(|p| (p.journey_time_penalty_s, p.growth_rate * 1e6))
                    .collect(),
            ),
            Series::points(
                "best under the limits",
                vec![(
                    r.best.journey_time_penalty_s,
                    r.best.growth.growth_rate * 1e6,
                )],
            ),
            Series::points("measured", vec![(0.0, r.baseline.growth_rate * 1e6)]),
        ],
        x_log: false,
        y_log: false,
    };
    let p = with_suffix("_pareto");
    pareto
        .write(&p)
        .with_context(|| format!("cannot write figure {}", p.display()))?;
    let best = speed_from_raw(&r.best.speed, "speed", Path::new("."))?;
    let to_plot = |d| -> Vec<(f64, f64)> {
        spectrum(problem.model, d, problem.range, 600)
            .into_iter()
            .map(|(l, g)| (l * 1e3, g * 1e6))
            .collect()
    };
    let spec = Chart {
        title: "Expected growth spectrum G(λ) before and after (Eq. 23)".into(),
        x_label: "wavelength λ (mm)".into(),
        y_label: "growth per pass G (×10⁻⁶)".into(),
        series: vec![
            Series::line("measured speeds", to_plot(problem.baseline.dist)),
            Series::dashed(
                format!("best: {}", r.best.strategy.describe()),
                to_plot(&best),
            ),
        ],
        x_log: true,
        y_log: false,
    };
    let s = with_suffix("_spectrum");
    spec.write(&s)
        .with_context(|| format!("cannot write figure {}", s.display()))?;
    Ok(())
}
