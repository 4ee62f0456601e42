//! Speed strategies: the three families of advice, their decision vectors, and the
//! pass-speed distribution and `[speed]` table each one produces.
//!
//! Every strategy acts on the share `compliance` of the trains; the rest keep the
//! measured (baseline) distribution, as in Section 6.2 of the paper.

use crate::control::spread_scaled;
use crate::error::{Error, Result};
use crate::site::RawSpeed;
use crate::speed::SpeedDistribution;
use crate::units::ms_to_kmh;
use std::path::Path;

/// A family of speed advice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// The spread scaled about the mean (as `control --sd-scale`).
    Spread,
    /// `k` advisory classes: a share pᵢ of the trains is directed to vᵢ, with driver
    /// scatter.
    Classes(usize),
    /// Targets uniform on [v_lo, v_hi], with driver scatter.
    Band,
}

/// One advisory class: a share of the complying trains and its target speed (m/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpeedClass {
    pub share: f64,
    pub target_m_s: f64,
}

/// A concrete strategy of one family.
#[derive(Debug, Clone, PartialEq)]
pub enum Strategy {
    Spread { sd_scale: f64 },
    Classes { classes: Vec<SpeedClass> },
    Band { low_m_s: f64, high_m_s: f64 },
}

/// Smallest spread scale searched (a quarter of the measured spread).
pub const MIN_SD_SCALE: f64 = 0.25;
/// The spread family's advised speeds span mean ± this many scaled sd (95 % of the
/// advised speeds); the line and minimum speeds bound this span.
pub const SPREAD_TARGET_SDS: f64 = 2.0;
/// Normals per driver-scatter sd across a band (see [`band_components`]).
const BAND_COMPONENTS_PER_SD: f64 = 4.0;
const MAX_BAND_COMPONENTS: usize = 64;

/// What a strategy acts on.
#[derive(Debug, Clone)]
pub struct Baseline<'a> {
    pub dist: &'a SpeedDistribution,
    /// Its `[speed]` table with file paths made absolute ([`absolute_files`]).
    pub raw: &'a RawSpeed,
}

/// The decision box of a family: (lower, upper) bounds of the decision vector, with
/// targets in [min_speed, line_speed] (m/s).
pub fn decision_box(
    family: Family,
    baseline: &SpeedDistribution,
    min_speed: f64,
    line_speed: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    match family {
        Family::Spread => {
            let (mean, sd) = (baseline.mean(), baseline.sd());
            let room = (line_speed - mean).min(mean - min_speed);
            let s_max = room / (SPREAD_TARGET_SDS * sd);
            if !(s_max > MIN_SD_SCALE) {
                return Err(Error::param(
                    "line_speed_kmh",
                    format!(
                        "the spread family needs mean ± {SPREAD_TARGET_SDS}·sd·{MIN_SD_SCALE} inside \
                         [min speed, line speed] = [{:.1}, {:.1}] km/h around the mean {:.1} km/h",
                        ms_to_kmh(min_speed),
                        ms_to_kmh(line_speed),
                        ms_to_kmh(mean)
                    ),
                ));
            }
            Ok((vec![MIN_SD_SCALE], vec![s_max]))
        }
        Family::Classes(k) => {
            let mut lo = vec![min_speed; k];
            let mut hi = vec![line_speed; k];
            lo.extend(std::iter::repeat_n(0.0, k - 1));
            hi.extend(std::iter::repeat_n(1.0, k - 1));
            Ok((lo, hi))
        }
        Family::Band => Ok((vec![min_speed; 2], vec![line_speed; 2])),
    }
}

/// The strategy of decision vector `x` (stick-breaking shares for classes: share₁ =
/// u₁, share₂ = (1 − u₁)u₂, …, the last takes the rest).
pub fn decode(family: Family, x: &[f64]) -> Strategy {
    match family {
        Family::Spread => Strategy::Spread { sd_scale: x[0] },
        Family::Classes(k) => {
            let mut rest = 1.0;
            let mut classes = Vec::with_capacity(k);
            for i in 0..k {
                let share = if i + 1 < k { rest * x[k + i] } else { rest };
                rest -= share;
                classes.push(SpeedClass {
                    share,
                    target_m_s: x[i],
                });
            }
            // Slowest first (the classes are interchangeable; this orders the output).
            classes.sort_by(|a, b| a.target_m_s.total_cmp(&b.target_m_s));
            Strategy::Classes { classes }
        }
        Family::Band => Strategy::Band {
            low_m_s: x[0].min(x[1]),
            high_m_s: x[0].max(x[1]),
        },
    }
}

/// Normal components (share, mean, sd; m/s) approximating targets uniform on
/// [low, high] plus normal driver scatter `sd`: the band is cut into m equal
/// pieces of width h ≤ sd/4, each a normal at its centre with the piece's own
/// variance added, sd² + h²/12. Mean and variance are exact; the density error is
/// O((h/sd)⁴) ≈ 1e-4 relative.
pub fn band_components(low: f64, high: f64, sd: f64) -> Vec<(f64, f64, f64)> {
    let width = (high - low).max(0.0);
    let m = ((BAND_COMPONENTS_PER_SD * width / sd).ceil() as usize).clamp(1, MAX_BAND_COMPONENTS);
    let h = width / m as f64;
    let sd_piece = (sd * sd + h * h / 12.0).sqrt();
    (0..m)
        .map(|j| (1.0 / m as f64, low + h * (j as f64 + 0.5), sd_piece))
        .collect()
}

/// Controlled part of the traffic as (share, component) pairs summing to one.
fn controlled_components(
    strategy: &Strategy,
    baseline: &SpeedDistribution,
    driver_sd: f64,
) -> Result<Vec<(f64, SpeedDistribution)>> {
    Ok(match strategy {
        Strategy::Spread { sd_scale } => vec![(1.0, spread_scaled(baseline, *sd_scale)?)],
        Strategy::Classes { classes } => classes
            .iter()
            .filter(|c| c.share > 0.0)
            .map(|c| Ok((c.share, SpeedDistribution::normal(c.target_m_s, driver_sd)?)))
            .collect::<Result<_>>()?,
        Strategy::Band { low_m_s, high_m_s } => band_components(*low_m_s, *high_m_s, driver_sd)
            .into_iter()
            .map(|(w, m, s)| Ok((w, SpeedDistribution::normal(m, s)?)))
            .collect::<Result<_>>()?,
    })
}

/// The pass-speed distribution under `strategy`: a share `compliance` follows it,
/// the rest keeps the baseline. One flat mixture, the same as [`raw_speed`] parses to.
pub fn distribution(
    strategy: &Strategy,
    baseline: &SpeedDistribution,
    driver_sd: f64,
    compliance: f64,
) -> Result<SpeedDistribution> {
    let mut parts = Vec::new();
    if compliance < 1.0 {
        parts.push((1.0 - compliance, baseline.clone()));
    }
    for (w, d) in controlled_components(strategy, baseline, driver_sd)? {
        parts.push((compliance * w, d));
    }
    if parts.len() == 1 {
        return Ok(parts.pop().expect("one part").1);
    }
    SpeedDistribution::mixture(parts)
}

/// The `[speed]` table of `strategy` (km/h), parsing to [`distribution`].
pub fn raw_speed(
    strategy: &Strategy,
    baseline: Baseline<'_>,
    driver_sd: f64,
    compliance: f64,
) -> Result<RawSpeed> {
    let normal = |mean: f64, sd: f64| RawSpeed {
        distribution: "normal".into(),
        mean_kmh: Some(ms_to_kmh(mean)),
        sd_kmh: Some(ms_to_kmh(sd)),
        ..RawSpeed::default()
    };
    let controlled: Vec<(f64, RawSpeed)> = match strategy {
        Strategy::Spread { sd_scale } => vec![(
            1.0,
            raw_scaled(baseline.raw, ms_to_kmh(baseline.dist.mean()), *sd_scale)?,
        )],
        Strategy::Classes { classes } => classes
            .iter()
            .filter(|c| c.share > 0.0)
            .map(|c| (c.share, normal(c.target_m_s, driver_sd)))
            .collect(),
        Strategy::Band { low_m_s, high_m_s } => band_components(*low_m_s, *high_m_s, driver_sd)
            .into_iter()
            .map(|(w, m, s)| (w, normal(m, s)))
            .collect(),
    };
    let mut parts = Vec::new();
    if compliance < 1.0 {
        parts.push((1.0 - compliance, baseline.raw.clone()));
    }
    for (w, r) in controlled {
        parts.push((compliance * w, r));
    }
    if parts.len() == 1 {
        let mut r = parts.pop().expect("one part").1;
        r.weight = None;
        return Ok(r);
    }
    Ok(RawSpeed {
        distribution: "mixture".into(),
        components: Some(
            parts
                .into_iter()
                .map(|(w, mut r)| {
                    r.weight = Some(w);
                    r
                })
                .collect(),
        ),
        ..RawSpeed::default()
    })
}

/// A `[speed]` table with every speed mapped by v ↦ c + s(v − c) (km/h), the table
/// form of `SpeedDistribution::scaled_about`. An empirical log has no scaled form in
/// the site file.
fn raw_scaled(raw: &RawSpeed, centre_kmh: f64, scale: f64) -> Result<RawSpeed> {
    let map = |v: Option<f64>| v.map(|v| centre_kmh + scale * (v - centre_kmh));
    let mut out = raw.clone();
    match raw.distribution.as_str() {
        "normal" => {
            out.mean_kmh = map(raw.mean_kmh);
            out.sd_kmh = raw.sd_kmh.map(|s| s * scale);
        }
        "uniform" => {
            out.min_kmh = map(raw.min_kmh);
            out.max_kmh = map(raw.max_kmh);
        }
        "constant" => out.speed_kmh = map(raw.speed_kmh),
        "mixture" => {
            out.components = raw
                .components
                .as_ref()
                .map(|cs| {
                    cs.iter()
                        .map(|c| raw_scaled(c, centre_kmh, scale))
                        .collect()
                })
                .transpose()?;
        }
        other => {
            return Err(Error::param(
                "family",
                format!(
                    "the spread family cannot write a scaled `{other}` distribution as a \
                     [speed] section; use the classes or band family"
                ),
            ))
        }
    }
    Ok(out)
}

/// The table with every relative `file` made absolute against `base` (the folder
/// of the site it came from), so that it stays valid wherever it is written.
pub fn absolute_files(raw: &RawSpeed, base: &Path) -> RawSpeed {
    let mut out = raw.clone();
    if let Some(f) = &raw.file {
        let p = Path::new(f);
        if !p.is_absolute() {
            let joined = base.join(p);
            let abs = std::path::absolute(&joined).unwrap_or(joined);
            out.file = Some(abs.display().to_string());
        }
    }
    if let Some(cs) = &raw.components {
        out.components = Some(cs.iter().map(|c| absolute_files(c, base)).collect());
    }
    out
}

/// Rounds the numbers of a written table for people: speeds to 1e-4 km/h, weights
/// to 1e-9 (the last weight of a mixture takes the remainder so that they sum to 1).
pub fn rounded(raw: &RawSpeed) -> RawSpeed {
    let r4 = |v: Option<f64>| v.map(|v| (v * 1e4).round() / 1e4);
    let mut out = raw.clone();
    out.mean_kmh = r4(raw.mean_kmh);
    out.sd_kmh = r4(raw.sd_kmh);
    out.min_kmh = r4(raw.min_kmh);
    out.max_kmh = r4(raw.max_kmh);
    out.speed_kmh = r4(raw.speed_kmh);
    out.weight = raw.weight.map(|w| (w * 1e9).round() / 1e9);
    if let Some(cs) = &raw.components {
        let mut cs: Vec<RawSpeed> = cs.iter().map(rounded).collect();
        let n = cs.len();
        if n > 1 {
            let head: f64 = cs[..n - 1].iter().filter_map(|c| c.weight).sum();
            let last = ((1.0 - head) * 1e9).round() / 1e9;
            if last > 0.0 {
                cs[n - 1].weight = Some(last);
            }
        }
        out.components = Some(cs);
    }
    out
}

impl Strategy {
    /// Targets in km/h for people: (share, target_kmh) per class.
    pub fn describe(&self) -> String {
        match self {
            Strategy::Spread { sd_scale } => format!("speed spread ×{sd_scale:.3}"),
            Strategy::Classes { classes } => classes
                .iter()
                .map(|c| {
                    format!(
                        "{:.1} % at {:.1} km/h",
                        100.0 * c.share,
                        ms_to_kmh(c.target_m_s)
                    )
                })
                .collect::<Vec<_>>()
                .join(", "),
            Strategy::Band { low_m_s, high_m_s } => format!(
                "targets uniform on [{:.1}, {:.1}] km/h",
                ms_to_kmh(*low_m_s),
                ms_to_kmh(*high_m_s)
            ),
        }
    }

    /// The strategy as JSON with units in the keys.
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Strategy::Spread { sd_scale } => {
                serde_json::json!({"family": "spread", "sd_scale": sd_scale})
            }
            Strategy::Classes { classes } => serde_json::json!({
                "family": "classes",
                "classes": classes.iter().map(|c| serde_json::json!({
                    "share": c.share, "target_kmh": ms_to_kmh(c.target_m_s)
                })).collect::<Vec<_>>(),
            }),
            Strategy::Band { low_m_s, high_m_s } => serde_json::json!({
                "family": "band", "low_kmh": ms_to_kmh(*low_m_s), "high_kmh": ms_to_kmh(*high_m_s)
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::site::speed_from_raw;

    #[test]
    fn band_mixture_has_the_convolution_moments() {
        // U[lo, hi] + N(0, sd): mean (lo+hi)/2, variance (hi−lo)²/12 + sd².
        let (lo, hi, sd) = (12.0, 18.0, 1.2);
        let parts = band_components(lo, hi, sd);
        let d = SpeedDistribution::mixture(
            parts
                .iter()
                .map(|&(w, m, s)| (w, SpeedDistribution::normal(m, s).unwrap()))
                .collect(),
        )
        .unwrap();
        let (m, v) = d.mean_variance();
        assert!((m - 15.0).abs() < 1e-12);
        assert!((v - (36.0 / 12.0 + sd * sd)).abs() < 1e-12, "{v}");
        // Density against the exact convolution [Φ((v−lo)/sd) − Φ((v−hi)/sd)]/(hi−lo):
        // O((h/sd)⁴) with h = sd/4 → well below 1e-3 of the peak density.
        let exact = |v: f64| {
            (crate::speed::normal_cdf((v - lo) / sd) - crate::speed::normal_cdf((v - hi) / sd))
                / (hi - lo)
        };
        for i in 0..=60 {
            let v = 8.0 + 14.0 * i as f64 / 60.0;
            assert!((d.pdf(v) - exact(v)).abs() < 1e-3 * exact(15.0), "{v}");
        }
    }

    #[test]
    fn raw_table_parses_to_the_same_distribution() {
        let base = SpeedDistribution::normal(15.2, 1.28).unwrap();
        let raw = RawSpeed {
            distribution: "normal".into(),
            mean_kmh: Some(ms_to_kmh(15.2)),
            sd_kmh: Some(ms_to_kmh(1.28)),
            ..RawSpeed::default()
        };
        let b = Baseline {
            dist: &base,
            raw: &raw,
        };
        for (s, c) in [
            (Strategy::Spread { sd_scale: 2.0 }, 1.0),
            (Strategy::Spread { sd_scale: 1.5 }, 0.5),
            (
                Strategy::Classes {
                    classes: vec![
                        SpeedClass {
                            share: 0.3,
                            target_m_s: 12.0,
                        },
                        SpeedClass {
                            share: 0.7,
                            target_m_s: 18.0,
                        },
                    ],
                },
                0.8,
            ),
            (
                Strategy::Band {
                    low_m_s: 13.0,
                    high_m_s: 17.0,
                },
                1.0,
            ),
        ] {
            let d = distribution(&s, &base, 1.28, c).unwrap();
            let parsed = speed_from_raw(
                &raw_speed(&s, b.clone(), 1.28, c).unwrap(),
                "speed",
                Path::new("."),
            )
            .unwrap();
            let (m1, v1) = d.mean_variance();
            let (m2, v2) = parsed.mean_variance();
            // km/h ↔ m/s conversion rounding only.
            assert!(
                (m1 - m2).abs() < 1e-12 * m1 && (v1 - v2).abs() < 1e-10 * v1,
                "{s:?}"
            );
            for v in [10.0, 14.0, 15.5, 19.0] {
                assert!((d.pdf(v) - parsed.pdf(v)).abs() < 1e-10, "{s:?} at {v}");
            }
        }
    }

    #[test]
    fn stick_breaking_shares_sum_to_one() {
        let s = decode(Family::Classes(3), &[10.0, 12.0, 14.0, 0.2, 0.5]);
        let Strategy::Classes { classes } = s else {
            panic!()
        };
        let shares: Vec<f64> = classes.iter().map(|c| c.share).collect();
        assert_eq!(shares, vec![0.2, 0.4, 0.4]);
        // Sorted by target.
        let s = decode(Family::Classes(2), &[14.0, 12.0, 0.3]);
        let Strategy::Classes { classes } = s else {
            panic!()
        };
        assert_eq!((classes[0].target_m_s, classes[0].share), (12.0, 0.7));
    }
}
