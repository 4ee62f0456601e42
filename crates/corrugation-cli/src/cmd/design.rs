//! `design`: the speed strategy that slows corrugation most within the line's limits
//! (the inverse problem), its Pareto front against the journey-time penalty, a ready
//! `[speed]` section and the figures.

use super::growth::RangeArg;
use crate::common::{choice, emit, print_json, write_chart, write_text, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::design::report::{design_study, DesignRequest, FamilyName};
use corrugation::report::with_suffix;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    /// Strategy family: spread scaling, k advisory speed classes, or a randomised band.
    #[arg(long, default_value = "classes", value_parser = choice::<FamilyName>())]
    pub family: FamilyName,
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
    let request = DesignRequest {
        family: args.family,
        classes: args.classes,
        line_speed_kmh: args.line_speed_kmh,
        min_speed_kmh: args.min_speed_kmh,
        site_length_m: args.site_length_m,
        journey_time_budget_s: args.journey_time_budget_s,
        max_traction_increase: args.max_traction_increase,
        compliance: args.compliance,
        driver_sd_kmh: args.driver_sd_kmh,
        seed: args.seed,
        starts: args.starts,
        pareto_points: args.pareto_points,
        budgets_s: args.budgets_s.clone(),
        approach_distance_m: args.approach_distance_m,
        stopping_fraction: args.stopping_fraction,
        express_speed_kmh: args.express_speed_kmh,
        range: args.range.range()?,
        charts: args.plot.is_some(),
    };
    let study = design_study(&site, args.site.folder(), &request)?;
    if let Some(path) = &args.write_site {
        write_text(path, &study.best_site_toml)?;
    }
    for (suffix, chart) in study.charts() {
        let stem = args.plot.as_deref().unwrap_or(Path::new("design"));
        write_chart(chart, &with_suffix(stem, suffix))?;
    }
    match args.output.json {
        true => print_json(study.json()),
        false => emit(study.text().as_str()),
    }
}
