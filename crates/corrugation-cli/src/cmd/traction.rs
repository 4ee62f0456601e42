//! `traction`: the traction side effect of a broadened speed distribution before the
//! site (Section 6.1, Eq. 4, 5).

use super::control::TargetArg;
use crate::common::{emit, print_json, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::control::StationSpeeds;
use corrugation::report::analytic::TractionStudy;
use corrugation::units::kmh_to_ms;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub target: TargetArg,
    /// Distance d between the station and the site over which speed changes (m).
    #[arg(long, default_value_t = 70.0)]
    pub approach_distance_m: f64,
    /// Fraction of trains stopping at the station (Section 3: half).
    #[arg(long, default_value_t = 0.5)]
    pub stopping_fraction: f64,
    /// Centre of the stopping trains' speed at the station (km/h); 0 → half-normal.
    #[arg(long, default_value_t = 0.0)]
    pub stopping_speed_kmh: f64,
    /// Centre of the express trains' speed at the station (km/h; Section 3: 60).
    #[arg(long, default_value_t = 60.0)]
    pub express_speed_kmh: f64,
    /// Spread of each station group (km/h); default: the site's measured sd.
    #[arg(long)]
    pub station_sd_kmh: Option<f64>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    use corrugation::error::{require_in_range, require_positive};
    let (stopping_kmh, express_kmh) = (args.stopping_speed_kmh, args.express_speed_kmh);
    require_positive("--approach-distance-m", args.approach_distance_m)?;
    require_in_range("--stopping-fraction", args.stopping_fraction, 0.0, 1.0)?;
    // A station speed is ≥ 0 (0: stopping trains, half-normal) and below any train's.
    require_in_range("--stopping-speed-kmh", stopping_kmh, 0.0, 1000.0)?;
    require_in_range("--express-speed-kmh", express_kmh, 0.0, 1000.0)?;
    if let Some(sd) = args.station_sd_kmh {
        require_in_range("--station-sd-kmh", sd, 1e-6, 500.0)?;
    }
    let site = args.site.load()?;
    let existing = site.speed()?;
    let controlled = args.target.controlled(existing)?;
    let station = StationSpeeds {
        stopping_fraction: args.stopping_fraction,
        stopping_speed: kmh_to_ms(stopping_kmh),
        express_speed: kmh_to_ms(express_kmh),
        sd: args.station_sd_kmh.map_or(existing.sd(), kmh_to_ms),
    };
    let study = TractionStudy::new(station, existing, &controlled, args.approach_distance_m)?;
    match args.output.json {
        true => print_json(&study.json(&site.name, stopping_kmh, express_kmh)),
        false => emit(study.text().as_str()),
    }
}
