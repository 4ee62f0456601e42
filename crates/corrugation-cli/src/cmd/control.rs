//! `control`: growth under a changed speed distribution (Section 5): grind interval,
//! cost saving, time to the limiting amplitude.

use super::growth::{warn_if_on_range_edge, RangeArg};
use crate::common::{emit, print_json, OutputArg, SiteArg};
use anyhow::{Context, Result};
use corrugation::control::{compliance_mixture, control_study, spread_scaled, GrindAmplitudes};
use corrugation::report::analytic::{control_json, control_text};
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
    let (initial, limit) = (args.initial_amplitude_um, args.limit_amplitude_um);
    corrugation::error::require_positive("--initial-amplitude-um", initial)?;
    corrugation::error::require_positive("--limit-amplitude-um", limit)?;
    anyhow::ensure!(
        limit > initial,
        "--limit-amplitude-um {} must exceed --initial-amplitude-um {}: a grind interval is the time to grow from the one to the other",
        corrugation::error::short(limit),
        corrugation::error::short(initial)
    );
    let site = args.site.load()?;
    let (model, baseline) = (site.model()?, site.speed()?);
    let target = args.target.controlled(baseline)?;
    let controlled =
        compliance_mixture(baseline, &target, args.compliance).context("--compliance")?;
    let amplitudes = GrindAmplitudes {
        initial: initial * 1e-6,
        limit: limit * 1e-6,
    };
    let range = args.range.range()?;
    let traffic = site.wheelset_passes_per_year;
    let study = control_study(model, baseline, &controlled, range, amplitudes, traffic)?;
    warn_if_on_range_edge("baseline: ", &study.baseline.rate, range);
    warn_if_on_range_edge("controlled: ", &study.controlled.rate, range);
    match args.output.json {
        true => print_json(&control_json(&site, &study, args.compliance)?),
        false => emit(control_text(&site, &study, args.compliance).as_str()),
    }
}
