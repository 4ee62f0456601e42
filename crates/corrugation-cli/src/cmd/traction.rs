//! `traction`: the traction side effect of a broadened speed distribution before the
//! site (Section 6.1, Eq. 4, 5).

use super::control::TargetArg;
use crate::common::{print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::Result;
use corrugation::control::{mean_abs_acceleration, StationSpeeds};
use corrugation::units::{kmh_to_ms, ms_to_kmh};
use serde_json::json;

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
    require_positive("--approach-distance-m", args.approach_distance_m)?;
    require_in_range("--stopping-fraction", args.stopping_fraction, 0.0, 1.0)?;
    // A station speed is ≥ 0 (0: stopping trains, half-normal) and below any train's.
    require_in_range("--stopping-speed-kmh", args.stopping_speed_kmh, 0.0, 1000.0)?;
    require_in_range("--express-speed-kmh", args.express_speed_kmh, 0.0, 1000.0)?;
    if let Some(sd) = args.station_sd_kmh {
        require_in_range("--station-sd-kmh", sd, 1e-6, 500.0)?;
    }
    let site = args.site.load()?;
    let existing = site.speed()?;
    let controlled = args.target.controlled(existing)?;
    let station = StationSpeeds {
        stopping_fraction: args.stopping_fraction,
        stopping_speed: kmh_to_ms(args.stopping_speed_kmh),
        express_speed: kmh_to_ms(args.express_speed_kmh),
        sd: args
            .station_sd_kmh
            .map(kmh_to_ms)
            .unwrap_or_else(|| existing.sd()),
    };
    let p1 = station.distribution()?;
    let before = mean_abs_acceleration(&p1, existing, args.approach_distance_m)?;
    let after = mean_abs_acceleration(&p1, &controlled, args.approach_distance_m)?;
    let increase = after / before - 1.0;
    if args.output.json {
        return print_json(&json!({
            "site": site.name,
            "approach_distance_m": args.approach_distance_m,
            "station": {
                "stopping_fraction": station.stopping_fraction,
                "stopping_speed_kmh": args.stopping_speed_kmh,
                "express_speed_kmh": args.express_speed_kmh,
                "sd_kmh": ms_to_kmh(station.sd),
            },
            "uncontrolled_mean_abs_accel_m_s2": before,
            "controlled_mean_abs_accel_m_s2": after,
            "relative_increase": increase,
        }));
    }
    print_table(
        &["quantity", "value"],
        &[
            vec!["mean |a| uncontrolled (m/s²)".into(), sci(before)],
            vec!["mean |a| controlled (m/s²)".into(), sci(after)],
            vec![
                "relative increase (%)".into(),
                format!("{:.3}", 100.0 * increase),
            ],
        ],
    );
    Ok(())
}
