//! Speed strategies applied to every site of a network: the strategies file.
//!
//! ```toml
//! [[strategy]]
//! name = "double_spread"
//! sd_scale = 2.0            # spread about the site's mean scaled (Section 5)
//!
//! [[strategy]]
//! name = "advisory_45_65"
//! compliance = 0.5          # share of trains that follow it (Section 6.2); default 1
//! [strategy.speed]          # a distribution as in a site file's [speed]
//! distribution = "uniform"
//! min_kmh = 45.0
//! max_kmh = 65.0
//! ```
//!
//! The strategy `baseline` (the site unchanged) is always screened first; a file may
//! not define a strategy of that name.

use crate::control::{compliance_mixture, spread_scaled};
use crate::error::{Error, Result};
use crate::site::{speed_from_raw, RawSpeed};
use crate::speed::SpeedDistribution;
use serde::Deserialize;
use std::path::Path;

/// Name of the strategy that leaves the site unchanged.
pub const BASELINE: &str = "baseline";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStrategy {
    name: String,
    #[serde(default)]
    sd_scale: Option<f64>,
    #[serde(default)]
    speed: Option<RawSpeed>,
    #[serde(default)]
    compliance: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStrategies {
    #[serde(default)]
    strategy: Vec<RawStrategy>,
}

/// What a strategy does to a site's distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// The site unchanged.
    None,
    /// Spread about the site's mean scaled by this factor.
    SdScale(f64),
    /// Every site gets this distribution (an advisory speed board).
    Distribution(SpeedDistribution),
}

/// One strategy.
#[derive(Debug, Clone, PartialEq)]
pub struct Strategy {
    pub name: String,
    pub change: Change,
    /// Share of trains that follow the strategy; the rest keep the site's distribution.
    pub compliance: f64,
}

impl Strategy {
    /// The site unchanged.
    pub fn baseline() -> Self {
        Strategy {
            name: BASELINE.into(),
            change: Change::None,
            compliance: 1.0,
        }
    }

    /// The distribution of a site under this strategy.
    pub fn apply(&self, site: &SpeedDistribution) -> Result<SpeedDistribution> {
        let controlled = match &self.change {
            Change::None => return Ok(site.clone()),
            Change::SdScale(s) => spread_scaled(site, *s)?,
            Change::Distribution(d) => d.clone(),
        };
        if self.compliance >= 1.0 {
            Ok(controlled)
        } else {
            compliance_mixture(site, &controlled, self.compliance)
        }
    }
}

/// The baseline followed by the strategies of `path`.
pub fn read_strategies(path: &Path) -> Result<Vec<Strategy>> {
    let text = crate::io::read_text_file(path)?;
    parse_strategies(&text, path)
}

/// Parses strategies TOML; `path` names it and its folder resolves speed-log files.
pub fn parse_strategies(text: &str, path: &Path) -> Result<Vec<Strategy>> {
    let file = path.display().to_string();
    let in_file = |message: String| Error::Parse {
        file: file.clone(),
        message,
    };
    // One line naming the file and the line (the parser's own text is 5-6 lines).
    let raw: RawStrategies =
        toml::from_str(text).map_err(|e| crate::io::toml_error(&file, text, &e))?;
    if raw.strategy.is_empty() {
        // A file given on purpose that holds no strategy would screen the baseline
        // alone, as if no file had been given: say so instead.
        return Err(in_file(
            "no [[strategy]] in the file (without --strategies only the baseline is screened)"
                .into(),
        ));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = vec![Strategy::baseline()];
    for (i, s) in raw.strategy.iter().enumerate() {
        let key = format!("strategy[{i}]");
        let problem = if s.name.trim().is_empty() {
            Some("is empty")
        } else if s.name == BASELINE {
            Some("is the baseline's name (the baseline is always included)")
        } else if out.iter().any(|o| o.name == s.name) {
            Some("is used twice")
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(in_file(format!(
                "`{key}.name` \"{}\" {problem}",
                crate::error::excerpt(&s.name)
            )));
        }
        let change = match (s.sd_scale, &s.speed) {
            (Some(f), None) => {
                if crate::control::check_sd_scale("sd_scale", f).is_err() {
                    return Err(in_file(format!(
                        "`{key}.sd_scale` must be in (0, {}], got {}",
                        crate::control::SD_SCALE_MAX,
                        crate::error::short(f)
                    )));
                }
                Change::SdScale(f)
            }
            (None, Some(speed)) if speed.weight.is_some() => {
                // As in a site file: a weight belongs to a mixture component.
                return Err(in_file(format!(
                    "invalid `{key}.speed.weight`: only a mixture component has a weight"
                )));
            }
            (None, Some(speed)) => Change::Distribution(
                speed_from_raw(speed, &format!("{key}.speed"), base)
                    .map_err(|e| in_file(e.to_string()))?,
            ),
            _ => {
                return Err(in_file(format!(
                    "`{key}` needs exactly one of sd_scale or a [strategy.speed] table"
                )))
            }
        };
        let compliance = s.compliance.unwrap_or(1.0);
        if !(0.0..=1.0).contains(&compliance) {
            return Err(in_file(format!(
                "`{key}.compliance` must be in [0, 1], got {compliance}"
            )));
        }
        out.push(Strategy {
            name: s.name.clone(),
            change,
            compliance,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::kmh_to_ms;

    fn parse(text: &str) -> Result<Vec<Strategy>> {
        parse_strategies(text, Path::new("strategies.toml"))
    }

    #[test]
    fn baseline_first_then_the_file() {
        let s = parse(
            "[[strategy]]\nname = \"x2\"\nsd_scale = 2.0\n\
             [[strategy]]\nname = \"board\"\ncompliance = 0.5\n[strategy.speed]\ndistribution = \"constant\"\nspeed_kmh = 36\n",
        )
        .unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!(s[0], Strategy::baseline());
        assert_eq!(s[1].change, Change::SdScale(2.0));
        let site = SpeedDistribution::normal(kmh_to_ms(54.0), kmh_to_ms(4.0)).unwrap();
        // sd_scale 2: the normal's sd doubles about the same mean.
        let d = s[1].apply(&site).unwrap();
        assert!((d.sd() / site.sd() - 2.0).abs() < 1e-9 && (d.mean() - site.mean()).abs() < 1e-9);
        // 50 % compliance with a constant 10 m/s: mean halfway between the two.
        let m = s[2].apply(&site).unwrap();
        assert!((m.mean() - 0.5 * (site.mean() + 10.0)).abs() < 1e-9);
        // A file with no strategy in it is refused, not read as the baseline alone.
        for empty in ["", "# only a comment\n"] {
            let e = parse(empty).unwrap_err().to_string();
            assert!(
                e.contains("strategies.toml") && e.contains("no [[strategy]]"),
                "{e}"
            );
        }
    }

    /// A TOML error is one line with the file and line; a 70,000-character name
    /// that is refused is quoted in part only (the message stays short).
    #[test]
    fn toml_errors_and_long_names_make_short_messages() {
        let e = parse("[[strategy]]\nname = \"a\"\nsd_scale = = 2\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("strategies.toml:3") && e.lines().count() == 1,
            "{e}"
        );
        let long = "b".repeat(70_000);
        let text = format!(
            "[[strategy]]\nname = \"{long}\"\nsd_scale = 2\n[[strategy]]\nname = \"{long}\"\nsd_scale = 3\n"
        );
        let e = parse(&text).unwrap_err().to_string();
        assert!(e.contains("used twice") && e.len() < 500, "{}", e.len());
        let one = format!("[[strategy]]\nname = \"{long}\"\nsd_scale = 2\n");
        assert_eq!(parse(&one).unwrap()[1].name, long);
    }

    #[test]
    fn bad_strategies_are_named() {
        for (text, needle) in [
            ("[[strategy]]\nname = \"baseline\"\nsd_scale = 2\n", "baseline"),
            ("[[strategy]]\nname = \"a\"\nsd_scale = 2\n[[strategy]]\nname = \"a\"\nsd_scale = 3\n", "twice"),
            ("[[strategy]]\nname = \"a\"\n", "exactly one"),
            ("[[strategy]]\nname = \"a\"\nsd_scale = -1\n", "sd_scale"),
            ("[[strategy]]\nname = \"a\"\nsd_scale = 2\ncompliance = 2\n", "compliance"),
            ("[[strategy]]\nname = \"a\"\nsd_scale = 2\ncolour = 1\n", "colour"),
            ("[[strategy]]\nname = \"a\"\n[strategy.speed]\ndistribution = \"gamma\"\n", "strategy[0].speed.distribution"),
            ("[[strategy]]\nname = \"a\"\n[strategy.speed]\ndistribution = \"constant\"\nspeed_kmh = 40\nweight = 0.5\n", "strategy[0].speed.weight"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains("strategies.toml"), "{needle}: {e}");
        }
    }
}
