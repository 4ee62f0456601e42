//! `plan`: grinding plan with uncertainty: grind dates with 50 % and 90 % bands,
//! annual cost and saving per strategy, amplitude-against-time figure.

use super::growth::RangeArg;
use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{bail, Context, Result};
use corrugation::field::{analyse_campaign, load_campaign, FieldOptions};
use corrugation::io::Campaign;
use corrugation::plan::{
    amplitude_chart, model_rate, plan, strategy_effect, FieldRate, ModelUncertainty, Plan,
    PlanInputs, Quantiles, StrategyEffect,
};
use corrugation::site::Site;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Field campaign: its fitted growth rate and 95 % interval are the measured rate.
    #[arg(long, value_name = "FILE")]
    pub campaign: Option<PathBuf>,
    /// Measured growth rate per pass (instead of a campaign; with --growth-rate-ci95).
    #[arg(long)]
    pub growth_rate: Option<f64>,
    /// 95 % interval of --growth-rate: LOW,HIGH.
    #[arg(long, value_delimiter = ',')]
    pub growth_rate_ci95: Vec<f64>,
    /// A site whose [speed] section is the strategy (e.g. from `design --write-site`).
    #[arg(long, value_name = "FILE")]
    pub strategy_site: Option<PathBuf>,
    /// Amplitude just after grinding (µm); default the campaign's fitted start, else 5.
    #[arg(long)]
    pub initial_amplitude_um: Option<f64>,
    /// Amplitude at which the rail is reground (µm; the field pipeline's limit).
    #[arg(long, default_value_t = 100.0)]
    pub limit_amplitude_um: f64,
    /// Wheelset passes a year; default the site's traffic.
    #[arg(long)]
    pub passes_per_year: Option<f64>,
    /// Cost of one grinding intervention (any currency; 1 → costs in grinds).
    #[arg(long, default_value_t = 1.0)]
    pub cost_per_grind: f64,
    /// Planning horizon (years).
    #[arg(long, default_value_t = 10.0)]
    pub horizon_years: f64,
    /// Relative standard deviation of every tuned model parameter (Kb, Kc, ω, ζ):
    /// the tuning uncertainty of the strategy's predicted effect.
    #[arg(long, default_value_t = 0.1)]
    pub tuning_rel_sd: f64,
    /// Monte Carlo draws.
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the amplitude-against-time figure (STEM.svg and STEM.png).
    #[arg(long, value_name = "STEM")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub range: RangeArg,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let site = args.site.load()?;
    let model = site.model()?;
    let measured = site.speed()?;
    let range = args.range.range()?;
    if !(0.0..=1.0).contains(&args.tuning_rel_sd) {
        bail!(
            "--tuning-rel-sd must be in [0, 1], got {}",
            args.tuning_rel_sd
        );
    }
    let unc = ModelUncertainty::uniform(args.tuning_rel_sd);
    let passes_per_year = match args.passes_per_year {
        Some(n) => n,
        None => site
            .passes_per_year()
            .context("give --passes-per-year or a site with [traffic]")?,
    };
    let (field, source, fitted_a0) = field_rate(&args, &site, &unc)?;
    let mut strategies = vec![StrategyEffect::measured()];
    if let Some(p) = &args.strategy_site {
        let s = Site::from_file(p)
            .with_context(|| format!("cannot load strategy site {}", p.display()))?;
        let d = s
            .speed()
            .with_context(|| format!("strategy site {}", p.display()))?;
        strategies.push(strategy_effect(
            "strategy", model, measured, d, range, &unc,
        )?);
    }
    let inputs = PlanInputs {
        field,
        strategies,
        initial_amplitude: args
            .initial_amplitude_um
            .map(|a| a * 1e-6)
            .or(fitted_a0)
            .unwrap_or(5e-6),
        limit_amplitude: args.limit_amplitude_um * 1e-6,
        passes_per_year,
        cost_per_grind: args.cost_per_grind,
        horizon_years: args.horizon_years,
        samples: args.samples,
        seed: args.seed,
        band_points: 400,
    };
    let result = plan(&inputs)?;
    if let Some(stem) = &args.plot {
        amplitude_chart(&result, inputs.limit_amplitude)
            .write(stem)
            .with_context(|| format!("cannot write figure {}", stem.display()))?;
    }
    if args.output.json {
        let mut v = serde_json::to_value(&result)?;
        if let Some(arr) = v["strategies"].as_array_mut() {
            for (s, e) in arr.iter_mut().zip(&inputs.strategies) {
                // The figure data is long; the bands are in grind_dates_years.
                if let Some(o) = s.as_object_mut() {
                    o.remove("amplitude");
                }
                s["growth_log_ratio"] = json!(e.log_ratio);
                s["growth_log_ratio_sd"] = json!(e.log_ratio_sd);
            }
        }
        v["site"] = json!(site.name);
        v["growth_rate_source"] = json!(source);
        v["field"] = serde_json::to_value(inputs.field)?;
        v["initial_amplitude_um"] = json!(inputs.initial_amplitude * 1e6);
        v["limit_amplitude_um"] = json!(args.limit_amplitude_um);
        v["passes_per_year"] = json!(passes_per_year);
        v["tuning_rel_sd"] = json!(args.tuning_rel_sd);
        return print_json(&v);
    }
    print_summary(&result, &inputs, &source);
    Ok(())
}

/// The measured rate: a campaign fit, a given Gr with its interval, or the site
/// model's Gr with the tuning uncertainty. Also the campaign's fitted start amplitude.
fn field_rate(
    args: &Args,
    site: &Site,
    unc: &ModelUncertainty,
) -> Result<(FieldRate, String, Option<f64>)> {
    if let Some(path) = &args.campaign {
        let campaign = Campaign::from_file(path)
            .with_context(|| format!("cannot read campaign {}", path.display()))?;
        let measurements = load_campaign(&campaign)?;
        let options = FieldOptions {
            limit_amplitude_m: args.limit_amplitude_um * 1e-6,
            ..FieldOptions::default()
        };
        let a = analyse_campaign(&measurements, options)
            .with_context(|| format!("cannot analyse campaign {}", path.display()))?;
        let f = FieldRate::from_fit(&a.fft.fit)
            .with_context(|| format!("campaign {}", path.display()))?;
        return Ok((
            f,
            format!("campaign {} (FFT fit)", path.display()),
            Some(a.fft.fit.initial_amplitude),
        ));
    }
    if let Some(g) = args.growth_rate {
        if args.growth_rate_ci95.len() != 2 {
            bail!("--growth-rate needs --growth-rate-ci95 LOW,HIGH");
        }
        let f = FieldRate::from_ci95(g, args.growth_rate_ci95[0], args.growth_rate_ci95[1])?;
        return Ok((f, "given growth rate and 95 % interval".into(), None));
    }
    let f = model_rate(site.model()?, site.speed()?, args.range.range()?, unc)?;
    Ok((
        f,
        format!("site model, tuning sd {} per parameter", args.tuning_rel_sd),
        None,
    ))
}

fn q(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.2}"))
        .unwrap_or_else(|| "never".into())
}

fn band(x: &Quantiles) -> (String, String, String) {
    (
        q(x.p50),
        format!("{} – {}", q(x.p25), q(x.p75)),
        format!("{} – {}", q(x.p05), q(x.p95)),
    )
}

fn print_summary(p: &Plan, i: &PlanInputs, source: &str) {
    println!(
        "Grinding plan: {source}; A0 {} µm → limit {} µm, {} passes a year, horizon {} years",
        sci(i.initial_amplitude * 1e6),
        sci(i.limit_amplitude * 1e6),
        sci(i.passes_per_year),
        i.horizon_years
    );
    let rows: Vec<Vec<String>> = p
        .strategies
        .iter()
        .map(|s| {
            let (m, b50, b90) = band(&s.grind_interval_years);
            vec![
                s.name.clone(),
                m,
                b50,
                b90,
                sci(s.annual_cost),
                sci(s.annual_saving),
                format!("{:.1}", 100.0 * s.saving_fraction),
            ]
        })
        .collect();
    print_table(
        &[
            "strategy",
            "interval p50 (y)",
            "50 % band (y)",
            "90 % band (y)",
            "annual cost",
            "annual saving",
            "saving (%)",
        ],
        &rows,
    );
    for s in &p.strategies {
        println!("\n{}: grind dates (years from the last grind)", s.name);
        let rows: Vec<Vec<String>> = s
            .grind_dates_years
            .iter()
            .enumerate()
            .map(|(k, d)| {
                let (m, b50, b90) = band(d);
                vec![format!("grind {}", k + 1), m, b50, b90]
            })
            .collect();
        print_table(
            &["grind", "p50 (y)", "50 % band (y)", "90 % band (y)"],
            &rows,
        );
    }
    println!("\nAssumptions:");
    for a in &p.assumptions {
        println!("- {a}");
    }
}
