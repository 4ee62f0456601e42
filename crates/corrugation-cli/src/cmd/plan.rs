//! `plan`: grinding plan with uncertainty (`corrugation::plan::report`): grind dates
//! with 50 % and 90 % bands, annual cost and saving per strategy, amplitude figure.

use super::growth::RangeArg;
use crate::common::{emit, print_json, write_chart, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::plan::report::{plan_report, MeasuredRate, PlanRequest};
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
    let range = args.range.range()?;
    let rate = match (&args.campaign, args.growth_rate) {
        (Some(path), _) => MeasuredRate::Campaign(path),
        (None, Some(growth_rate)) => MeasuredRate::Given {
            growth_rate,
            ci95: &args.growth_rate_ci95,
        },
        (None, None) => MeasuredRate::SiteModel,
    };
    let report = plan_report(&PlanRequest {
        site: &site,
        rate,
        strategy_site: args.strategy_site.as_deref(),
        initial_amplitude_um: args.initial_amplitude_um,
        limit_amplitude_um: args.limit_amplitude_um,
        passes_per_year: args.passes_per_year,
        cost_per_grind: args.cost_per_grind,
        horizon_years: args.horizon_years,
        tuning_rel_sd: args.tuning_rel_sd,
        samples: args.samples,
        seed: args.seed,
        range,
    })?;
    if let Some(stem) = &args.plot {
        write_chart(&report.chart(), stem)?;
    }
    match args.output.json {
        true => print_json(&report.json()?),
        false => emit(report.text().as_str()),
    }
}
