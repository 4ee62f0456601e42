//! Option combinations: an option that another one overrides or makes meaningless is
//! an error naming both, never silently ignored.

use super::Given;
use crate::error::{Error, Result};

/// One combination rule of one command (option ids as clap names them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// The two options cannot be given together; the text says why.
    Conflicts(&'static str, &'static str, &'static str, &'static str),
    /// The first option means nothing without one of the others.
    RequiresAny(&'static str, &'static str, &'static [&'static str]),
}

/// Why a given start amplitude and a roughness cannot go together.
const START_TWICE: &str = "both give the start; give one";

/// Every combination rule of the commands.
pub const RULES: &[Rule] = &[
    Rule::Conflicts(
        "plan",
        "campaign",
        "growth_rate",
        "both give the measured growth rate; give one",
    ),
    Rule::Conflicts(
        "plan",
        "campaign",
        "growth_rate_ci95",
        "the campaign's fit gives the 95 % interval",
    ),
    Rule::RequiresAny("plan", "growth_rate_ci95", &["growth_rate"]),
    Rule::Conflicts(
        "control",
        "initial_amplitude_um",
        "initial_roughness",
        START_TWICE,
    ),
    Rule::Conflicts(
        "plan",
        "initial_amplitude_um",
        "initial_roughness",
        START_TWICE,
    ),
    Rule::Conflicts(
        "screen",
        "initial_amplitude_um",
        "initial_roughness",
        START_TWICE,
    ),
    Rule::RequiresAny(
        "tune",
        "damping_ratio_rel_sd",
        &["damping_ratio", "receptance"],
    ),
    Rule::RequiresAny("growth", "sd_scale", &["plot"]),
    Rule::RequiresAny("growth", "points", &["spectrum_csv"]),
    Rule::RequiresAny("speeds", "bin_kmh", &["plot"]),
    Rule::Conflicts(
        "simulate-3d",
        "diagnose",
        "small_amplitude",
        "each replaces the Monte Carlo run; run them one at a time",
    ),
];

fn flag(key: &str) -> String {
    format!("--{}", key.replace('_', "-"))
}

impl Rule {
    /// The command the rule belongs to.
    pub fn command(&self) -> &'static str {
        match self {
            Rule::Conflicts(c, ..) | Rule::RequiresAny(c, ..) => c,
        }
    }

    /// An error if the given options break the rule; a note (none yet) otherwise.
    pub fn check(&self, given: &dyn Given) -> Result<Option<String>> {
        match *self {
            Rule::Conflicts(_, a, b, why) if given.given(a) && given.given(b) => Err(
                Error::Request(format!("{} and {} conflict: {why}", flag(a), flag(b))),
            ),
            Rule::RequiresAny(_, a, others)
                if given.given(a) && !others.iter().any(|o| given.given(o)) =>
            {
                let names: Vec<String> = others.iter().map(|o| flag(o)).collect();
                Err(Error::Request(format!(
                    "{} has no effect without {}",
                    flag(a),
                    names.join(" or ")
                )))
            }
            _ => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct These(&'static [&'static str]);
    impl Given for These {
        fn given(&self, key: &str) -> bool {
            self.0.contains(&key)
        }
    }

    #[test]
    fn conflicting_and_orphaned_options_are_errors() {
        let e = crate::guard::check_rules("plan", &These(&["campaign", "growth_rate"]));
        assert!(e
            .unwrap_err()
            .to_string()
            .contains("--campaign and --growth-rate"));
        let e = crate::guard::check_rules("plan", &These(&["growth_rate_ci95"]));
        assert_eq!(
            e.unwrap_err().to_string(),
            "--growth-rate-ci95 has no effect without --growth-rate"
        );
        let ok = crate::guard::check_rules("plan", &These(&["growth_rate", "growth_rate_ci95"]));
        assert!(ok.unwrap().is_empty());
        let ok = crate::guard::check_rules("tune", &These(&["damping_ratio_rel_sd", "receptance"]));
        assert!(ok.is_ok());
    }
}
