//! `control`: growth under a changed speed distribution (Section 5): grind interval,
//! cost saving, time to the limiting amplitude.

use super::growth::{warn_if_on_range_edge, RangeArg};
use crate::common::{count, print_json, print_table, sci, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::control::{
    compliance_mixture, control_study, spread_scaled, ControlStudy, GrindAmplitudes,
};
use corrugation::speed::SpeedDistribution;
use std::path::PathBuf;

/// How the controlled distribution is made.
#[derive(clap::Args, Debug, Clone)]
pub struct TargetArg {
    /// Scale of the speed spread about the mean (Section 5: 2).
    #[arg(long, default_value_t = 2.0)]
    pub sd_scale: f64,
    /// Explicit target distribution: the [speed] section of this site file
    /// (replaces --sd-scale).
    #[arg(long, value_name = "FILE")]
    pub target_site: Option<PathBuf>,
}

impl TargetArg {
    /// The controlled distribution for `baseline`.
    pub fn controlled(&self, baseline: &SpeedDistribution) -> Result<SpeedDistribution> {
        match &self.target_site {
            Some(p) => {
                let s = crate::common::load_site(p)
                    .with_context(|| format!("cannot load target site {}", p.display()))?;
                Ok(s.speed()
                    .with_context(|| format!("target site {}", p.display()))?
                    .clone())
            }
            None => Ok(spread_scaled(baseline, self.sd_scale).context("--sd-scale")?),
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub site: SiteArg,
    #[command(flatten)]
    pub target: TargetArg,
    /// Fraction of drivers that follow the controlled distribution (Section 6.2).
    #[arg(long, default_value_t = 1.0)]
    pub compliance: f64,
    /// Corrugation amplitude just after grinding (µm).
    #[arg(long, default_value_t = 5.0)]
    pub initial_amplitude_um: f64,
    /// Amplitude at which the rail is reground (µm; Section 3: growth is exponential up to about 100 µm).
    #[arg(long, default_value_t = 100.0)]
    pub limit_amplitude_um: f64,
    #[command(flatten)]
    pub range: RangeArg,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    corrugation::error::require_positive("--initial-amplitude-um", args.initial_amplitude_um)?;
    corrugation::error::require_positive("--limit-amplitude-um", args.limit_amplitude_um)?;
    anyhow::ensure!(
        args.limit_amplitude_um > args.initial_amplitude_um,
        "--limit-amplitude-um {} must exceed --initial-amplitude-um {}: a grind interval is the time to grow from the one to the other",
        corrugation::error::short(args.limit_amplitude_um),
        corrugation::error::short(args.initial_amplitude_um)
    );
    let site = args.site.load()?;
    let model = site.model()?;
    let baseline = site.speed()?;
    let target = args.target.controlled(baseline)?;
    let controlled =
        compliance_mixture(baseline, &target, args.compliance).context("--compliance")?;
    let amplitudes = GrindAmplitudes {
        initial: args.initial_amplitude_um * 1e-6,
        limit: args.limit_amplitude_um * 1e-6,
    };
    let range = args.range.range()?;
    let study = control_study(
        model,
        baseline,
        &controlled,
        range,
        amplitudes,
        site.wheelset_passes_per_year,
    )?;
    warn_if_on_range_edge("baseline: ", &study.baseline.rate, range);
    warn_if_on_range_edge("controlled: ", &study.controlled.rate, range);
    if args.output.json {
        let mut v = serde_json::to_value(study)?;
        v["peak_at_range_edge"] = (study.baseline.rate.peak_at_range_edge
            || study.controlled.rate.peak_at_range_edge)
            .into();
        v["site"] = site.name.clone().into();
        v["compliance"] = args.compliance.into();
        return print_json(&v);
    }
    println!(
        "{} ({}), compliance {}",
        site.name, site.source, args.compliance
    );
    print_table(&["quantity", "baseline", "controlled"], &rows(&study));
    println!(
        "grind-interval factor {}  cost saving {:.1} %  growth-rate reduction {:.1} %",
        sci(study.grind_interval_factor),
        100.0 * study.grinding_cost_saving_fraction,
        100.0 * study.growth_rate_reduction_fraction
    );
    Ok(())
}

fn rows(s: &ControlStudy) -> Vec<Vec<String>> {
    let opt = |v: Option<f64>| v.map(sci).unwrap_or_else(|| "-".into());
    vec![
        vec![
            "growth rate Gr (per pass)".into(),
            sci(s.baseline.rate.growth_rate),
            sci(s.controlled.rate.growth_rate),
        ],
        vec![
            "dominant wavelength (mm)".into(),
            sci(1e3 * s.baseline.rate.dominant_wavelength_m),
            sci(1e3 * s.controlled.rate.dominant_wavelength_m),
        ],
        vec![
            "passes to limit".into(),
            count(s.baseline.passes_to_limit),
            count(s.controlled.passes_to_limit),
        ],
        vec![
            "years to limit".into(),
            opt(s.baseline.years_to_limit),
            opt(s.controlled.years_to_limit),
        ],
        vec![
            "annual rate Gr·n_year".into(),
            opt(s.baseline.annual_rate),
            opt(s.controlled.annual_rate),
        ],
    ]
}
