//! `design`: the speed strategy that slows corrugation most within the line's limits
//! (the inverse problem), its Pareto front against the journey-time penalty, a ready
//! `[speed]` section and the figures.

use super::growth::RangeArg;
use crate::common::{emit, print_json, write_chart, write_text, OutputArg, SiteArg};
use anyhow::{bail, Context, Result};
use corrugation::control::StationSpeeds;
use corrugation::design::report::{self, budget_rows};
use corrugation::design::strategy::absolute_files;
use corrugation::design::{design, Baseline, DesignOptions, DesignProblem, Family, Limits};
use corrugation::design::{SearchOptions, TractionSetup};
use corrugation::report::with_suffix;
use corrugation::units::kmh_to_ms;
use std::path::PathBuf;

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
    #[arg(long)]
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
    /// Also solve for each of these journey-time budgets (s, comma separated), beside
    /// the paper's sd ×2 and 50 %-compliance scenarios.
    #[arg(long, value_delimiter = ',')]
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
    let (model, dist) = (site.model()?, site.speed()?);
    let raw = site.raw.speed.as_ref();
    let raw = absolute_files(
        raw.context("the site has no [speed] section")?,
        args.site.folder(),
    );
    let family = match args.family {
        FamilyArg::Spread => Family::Spread,
        FamilyArg::Classes if !(1..=8).contains(&args.classes) => {
            bail!("--classes must be in 1..=8, got {}", args.classes)
        }
        FamilyArg::Classes => Family::Classes(args.classes),
        FamilyArg::Band => Family::Band,
    };
    let defaults = Limits::around(dist);
    let limits = Limits {
        line_speed: args.line_speed_kmh.map_or(defaults.line_speed, kmh_to_ms),
        min_speed: args.min_speed_kmh.map_or(defaults.min_speed, kmh_to_ms),
        site_length: args.site_length_m,
        journey_time_budget: args.journey_time_budget_s,
        max_traction_increase: args.max_traction_increase,
        compliance: args.compliance,
    };
    let station = StationSpeeds {
        stopping_fraction: args.stopping_fraction,
        stopping_speed: 0.0,
        express_speed: kmh_to_ms(args.express_speed_kmh),
        sd: dist.sd(),
    };
    let problem = DesignProblem {
        model,
        baseline: Baseline { dist, raw: &raw },
        range: args.range.range()?,
        family,
        driver_sd: args.driver_sd_kmh.map_or(dist.sd(), kmh_to_ms),
        limits,
        traction: TractionSetup {
            station,
            approach_distance: args.approach_distance_m,
        },
    };
    let (starts, seed) = (args.starts.clamp(1, 64), args.seed);
    let search = SearchOptions {
        starts,
        seed,
        ..SearchOptions::default()
    };
    let pareto_points = args.pareto_points.min(50);
    let result = design(
        &problem,
        DesignOptions {
            search,
            pareto_points,
        },
    )
    .context("design")?;
    let budgets = budget_rows(&problem, &args.budgets_s, search)?;
    if let Some(path) = &args.write_site {
        let mut out = site.clone();
        out.raw.speed = Some(result.best.speed.clone());
        let text = out.to_toml().context("cannot format the site")?;
        write_text(path, &(report::site_header(&problem, &result) + &text))?;
    }
    if let Some(stem) = &args.plot {
        for (suffix, chart) in report::charts(&problem, &result)? {
            write_chart(&chart, &with_suffix(stem, suffix))?;
        }
    }
    if args.output.json {
        return print_json(&report::json(&site.name, &problem, &result, &budgets)?);
    }
    emit(report::text(&site.name, &problem, &result, &budgets).as_str())
}
