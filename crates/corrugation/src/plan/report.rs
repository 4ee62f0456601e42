//! The `plan` workflow: the measured rate from a campaign, a given interval or the
//! site model; the measured traffic and an optional strategy; the plan as JSON, text
//! and the amplitude figure.

use super::{
    model_rate, plan, strategy_effect, FieldRate, ModelUncertainty, Plan, PlanInputs, Quantiles,
    StrategyEffect,
};
use crate::error::{Error, Result};
use crate::field::{analyse_campaign, load_campaign, FieldOptions, InitialRoughness};
use crate::growth::WavelengthRange;
use crate::initial_amplitude::{pick_roughness, InitialAmplitude};
use crate::options::WavelengthRangeMm;
use crate::site::Site;
use crate::text::{sci, Text};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Where the measured growth rate comes from.
pub enum MeasuredRate<'a> {
    /// A field campaign file (its FFT fit and 95 % interval).
    Campaign(&'a std::path::Path),
    /// A growth rate per pass and its 95 % interval `[low, high]`.
    Given { growth_rate: f64, ci95: &'a [f64] },
    /// The site model's Gr with the tuning uncertainty.
    SiteModel,
}

/// What `plan` computes (amplitudes in µm as given): the measured rate from
/// `campaign`, else from `growth_rate` and its interval, else from the site model.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct PlanRequest {
    /// Field campaign: its fitted growth rate and 95 % interval are the measured rate.
    #[cfg_attr(feature = "clap", arg(long, value_name = "FILE"))]
    pub campaign: Option<PathBuf>,
    /// Measured growth rate per pass (instead of a campaign; with --growth-rate-ci95).
    #[cfg_attr(feature = "clap", arg(long))]
    pub growth_rate: Option<f64>,
    /// 95 % interval of --growth-rate: LOW,HIGH.
    #[cfg_attr(feature = "clap", arg(long, value_delimiter = ','))]
    pub growth_rate_ci95: Vec<f64>,
    /// A site whose [speed] section is the strategy (e.g. from `design --write-site`).
    #[cfg_attr(feature = "clap", arg(long, value_name = "FILE"))]
    pub strategy_site: Option<PathBuf>,
    /// Amplitude just after grinding (µm); default the campaign's fitted start, else
    /// the roughness (--initial-roughness or the site's `initial_roughness`), else 5.
    #[cfg_attr(feature = "clap", arg(long))]
    pub initial_amplitude_um: Option<f64>,
    /// Roughness just after grinding: cnossos-average, cnossos-iso3095,
    /// iso3095-limit or a level in dB re 1 µm; the start is its amplitude at the
    /// site model's dominant wavelength (overrides the site's `initial_roughness`).
    #[cfg_attr(
        feature = "clap",
        arg(long, value_name = "SPECTRUM|DB", allow_hyphen_values = true)
    )]
    pub initial_roughness: Option<InitialRoughness>,
    /// Amplitude at which the rail is reground (µm; the field pipeline's limit).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 100.0))]
    pub limit_amplitude_um: f64,
    /// Wheelset passes a year; default the site's traffic.
    #[cfg_attr(feature = "clap", arg(long))]
    pub passes_per_year: Option<f64>,
    /// Cost of one grinding intervention (any currency; 1 → costs in grinds).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1.0))]
    pub cost_per_grind: f64,
    /// Planning horizon (years).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 10.0))]
    pub horizon_years: f64,
    /// Relative standard deviation of every tuned model parameter (Kb, Kc, ω, ζ):
    /// the tuning uncertainty of the strategy's predicted effect.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.1))]
    pub tuning_rel_sd: f64,
    /// Monte Carlo draws.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 20_000, value_parser = crate::options::count_usize::<100, 10_000_000>))]
    pub samples: usize,
    // (no doc comment: `--seed` has no help line)
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
    /// Write the amplitude-against-time figure (STEM.svg and STEM.png).
    #[cfg_attr(feature = "clap", arg(long, value_name = "STEM"))]
    pub plot: Option<PathBuf>,
    #[cfg_attr(feature = "clap", command(flatten))]
    pub range: WavelengthRangeMm,
}

impl PlanRequest {
    /// Where the measured rate comes from.
    pub fn rate(&self) -> MeasuredRate<'_> {
        match (&self.campaign, self.growth_rate) {
            (Some(path), _) => MeasuredRate::Campaign(path),
            (None, Some(growth_rate)) => MeasuredRate::Given {
                growth_rate,
                ci95: &self.growth_rate_ci95,
            },
            (None, None) => MeasuredRate::SiteModel,
        }
    }
}

/// A plan with its inputs.
#[derive(Debug, Clone)]
pub struct PlanReport {
    pub site: String,
    /// Where the measured rate came from, in words.
    pub source: String,
    /// The start amplitude and where it came from (`inputs.initial_amplitude`).
    pub start: InitialAmplitude,
    pub inputs: PlanInputs,
    pub plan: Plan,
    pub limit_amplitude_um: f64,
    pub tuning_rel_sd: f64,
}

fn in_context(what: &str) -> impl Fn(Error) -> Error + '_ {
    move |e| Error::Request(format!("{what}: {e}"))
}

/// The measured rate, its source in words and a campaign's fitted start amplitude.
fn field_rate(
    site: &Site,
    r: &PlanRequest,
    range: WavelengthRange,
    unc: &ModelUncertainty,
) -> Result<(FieldRate, String, Option<f64>)> {
    match r.rate() {
        MeasuredRate::Campaign(path) => {
            let name = path.display();
            let campaign = crate::io::Campaign::from_file(path)
                .map_err(in_context(&format!("cannot read campaign {name}")))?;
            let measurements = &load_campaign(&campaign, site.wheelset_passes_per_year)?;
            let options = FieldOptions {
                limit_amplitude_m: r.limit_amplitude_um * 1e-6,
                ..FieldOptions::default()
            };
            let a = analyse_campaign(measurements, options)
                .map_err(in_context(&format!("cannot analyse campaign {name}")))?;
            let f =
                FieldRate::from_fit(&a.fft.fit).map_err(in_context(&format!("campaign {name}")))?;
            let source = format!("campaign {name} (FFT fit)");
            Ok((f, source, Some(a.fft.fit.initial_amplitude)))
        }
        MeasuredRate::Given { growth_rate, ci95 } => {
            if ci95.len() != 2 {
                return Err(Error::Request(
                    "--growth-rate needs --growth-rate-ci95 LOW,HIGH".into(),
                ));
            }
            let f = FieldRate::from_ci95(growth_rate, ci95[0], ci95[1])?;
            Ok((f, "given growth rate and 95 % interval".into(), None))
        }
        MeasuredRate::SiteModel => {
            let f = model_rate(site.model()?, site.speed()?, range, unc)?;
            let source = format!("site model, tuning sd {} per parameter", r.tuning_rel_sd);
            Ok((f, source, None))
        }
    }
}

/// Runs the plan on `site` (its model, measured speeds and traffic).
pub fn plan_report(site: &Site, r: &PlanRequest) -> Result<PlanReport> {
    let range = r.range.range()?;
    let (model, measured) = (site.model()?, site.speed()?);
    if !(0.0..=1.0).contains(&r.tuning_rel_sd) {
        return Err(Error::Request(format!(
            "--tuning-rel-sd must be in [0, 1], got {}",
            r.tuning_rel_sd
        )));
    }
    let unc = ModelUncertainty::uniform(r.tuning_rel_sd);
    let passes_per_year = match r.passes_per_year {
        Some(n) => n,
        None => site.passes_per_year().map_err(in_context(
            "give --passes-per-year or a site with [traffic]",
        ))?,
    };
    let (field, source, fitted_a0) = field_rate(site, r, range, &unc)?;
    let mut strategies = vec![StrategyEffect::measured()];
    if let Some(p) = &r.strategy_site {
        let s = Site::from_file(p).map_err(in_context(&format!(
            "cannot load strategy site {}",
            p.display()
        )))?;
        let d = s
            .speed()
            .map_err(in_context(&format!("strategy site {}", p.display())))?;
        strategies.push(strategy_effect(
            "strategy", model, measured, d, range, &unc,
        )?);
    }
    if r.initial_amplitude_um.is_some() && r.initial_roughness.is_some() {
        return Err(Error::Request(
            "--initial-amplitude-um and --initial-roughness conflict: both give the start; give one".into(),
        ));
    }
    let roughness = pick_roughness(r.initial_roughness, site.initial_roughness);
    let start = crate::initial_amplitude::resolve(
        r.initial_amplitude_um.map(|a| a * 1e-6),
        fitted_a0,
        roughness,
        || Ok(model.growth_rate(measured, range)?.dominant_wavelength_m),
    )?;
    let inputs = PlanInputs {
        field,
        strategies,
        initial_amplitude: start.amplitude_m,
        limit_amplitude: r.limit_amplitude_um * 1e-6,
        passes_per_year,
        cost_per_grind: r.cost_per_grind,
        horizon_years: r.horizon_years,
        samples: r.samples,
        seed: r.seed,
        band_points: 400,
    };
    let plan = plan(&inputs)?;
    Ok(PlanReport {
        site: site.name.clone(),
        source,
        start,
        inputs,
        plan,
        limit_amplitude_um: r.limit_amplitude_um,
        tuning_rel_sd: r.tuning_rel_sd,
    })
}

fn q(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.2}"))
        .unwrap_or_else(|| "never".into())
}

fn band(x: &Quantiles) -> (String, String, String) {
    (
        q(x.p50),
        format!("{} – {}", q(x.p25), q(x.p75)),
        format!("{} – {}", q(x.p05), q(x.p95)),
    )
}

impl PlanReport {
    /// The amplitude-against-time figure.
    pub fn chart(&self) -> crate::plot::Chart {
        super::amplitude_chart(&self.plan, self.inputs.limit_amplitude)
    }

    /// The JSON object of docs/json.md (`plan`).
    pub fn json(&self) -> Result<Value> {
        let mut v = to_value(&self.plan)?;
        if let Some(arr) = v["strategies"].as_array_mut() {
            for (s, e) in arr.iter_mut().zip(&self.inputs.strategies) {
                // The figure data is long; the bands are in grind_dates_years.
                if let Some(o) = s.as_object_mut() {
                    o.remove("amplitude");
                }
                s["growth_log_ratio"] = json!(e.log_ratio);
                s["growth_log_ratio_sd"] = json!(e.log_ratio_sd);
            }
        }
        let i = &self.inputs;
        v["site"] = json!(self.site);
        v["growth_rate_source"] = json!(self.source);
        v["field"] = to_value(&i.field)?;
        self.start.json_fields(&mut v);
        v["limit_amplitude_um"] = json!(self.limit_amplitude_um);
        v["passes_per_year"] = json!(i.passes_per_year);
        v["tuning_rel_sd"] = json!(self.tuning_rel_sd);
        Ok(v)
    }

    /// The printed plan: intervals and costs per strategy, grind dates, assumptions.
    pub fn text(&self) -> Text {
        let (p, i) = (&self.plan, &self.inputs);
        let mut t = Text::new();
        t.line(format!(
            "Grinding plan: {}; A0 {} → limit {} µm, {} passes a year, horizon {} years",
            self.source,
            self.start.describe(),
            sci(i.limit_amplitude * 1e6),
            sci(i.passes_per_year),
            i.horizon_years
        ));
        let rows: Vec<Vec<String>> = p
            .strategies
            .iter()
            .map(|s| {
                let (m, b50, b90) = band(&s.grind_interval_years);
                vec![
                    s.name.clone(),
                    m,
                    b50,
                    b90,
                    sci(s.annual_cost),
                    sci(s.annual_saving),
                    format!("{:.1}", 100.0 * s.saving_fraction),
                ]
            })
            .collect();
        let header = [
            "strategy",
            "interval p50 (y)",
            "50 % band (y)",
            "90 % band (y)",
            "annual cost",
            "annual saving",
            "saving (%)",
        ];
        t.table(&header, &rows);
        for s in &p.strategies {
            t.line(format!(
                "\n{}: grind dates (years from the last grind)",
                s.name
            ));
            let rows: Vec<Vec<String>> = s
                .grind_dates_years
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    let (m, b50, b90) = band(d);
                    vec![format!("grind {}", k + 1), m, b50, b90]
                })
                .collect();
            t.table(
                &["grind", "p50 (y)", "50 % band (y)", "90 % band (y)"],
                &rows,
            );
        }
        t.line("\nAssumptions:");
        for a in &p.assumptions {
            t.line(format!("- {a}"));
        }
        t
    }
}

fn to_value<T: serde::Serialize>(v: &T) -> Result<Value> {
    serde_json::to_value(v).map_err(|e| Error::Numerical(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> PlanRequest {
        PlanRequest {
            campaign: None,
            growth_rate: None,
            growth_rate_ci95: vec![],
            strategy_site: None,
            initial_amplitude_um: None,
            initial_roughness: None,
            limit_amplitude_um: 100.0,
            passes_per_year: None,
            cost_per_grind: 1.0,
            horizon_years: 10.0,
            tuning_rel_sd: 0.1,
            samples: 100,
            seed: 1,
            plot: None,
            range: WavelengthRangeMm::default(),
        }
    }

    /// With a given rate and `initial_roughness` at L dB, the plan starts from the
    /// closed form √2·10^(L/20) µm, whether the option or the site key gives it; a
    /// given amplitude wins over both.
    #[test]
    fn the_start_follows_the_roughness_unless_an_amplitude_is_given() {
        let level = 2.0;
        let given = PlanRequest {
            growth_rate: Some(8e-6),
            growth_rate_ci95: vec![6e-6, 1e-5],
            passes_per_year: Some(3e5),
            ..request()
        };
        let site = Site::case_study();
        let by_option = PlanRequest {
            initial_roughness: Some(InitialRoughness::LevelDb(level)),
            ..given.clone()
        };
        let a = plan_report(&site, &by_option).unwrap();
        let a0 = 2f64.sqrt() * 1e-6 * 10f64.powf(level / 20.0);
        assert!((a.inputs.initial_amplitude / a0 - 1.0).abs() < 1e-15);
        assert_eq!(
            a.json().unwrap()["initial_amplitude_source"],
            "initial_roughness"
        );
        let mut keyed = site.clone();
        keyed.initial_roughness = Some(InitialRoughness::LevelDb(level));
        let b = plan_report(&keyed, &given).unwrap();
        assert_eq!(b.inputs, a.inputs);
        let explicit = PlanRequest {
            initial_amplitude_um: Some(7.0),
            ..given.clone()
        };
        let c = plan_report(&keyed, &explicit).unwrap();
        assert_eq!(c.start.source_name(), "given");
        assert!((c.inputs.initial_amplitude - 7e-6).abs() < 1e-20);
        let d = plan_report(&site, &given).unwrap();
        assert_eq!(
            (d.inputs.initial_amplitude, d.start.source_name()),
            (5e-6, "default")
        );
    }

    #[test]
    fn a_campaign_wins_over_a_given_rate_which_wins_over_the_site_model() {
        assert!(matches!(request().rate(), MeasuredRate::SiteModel));
        let given = PlanRequest {
            growth_rate: Some(1e-6),
            ..request()
        };
        assert!(
            matches!(given.rate(), MeasuredRate::Given { growth_rate, .. } if growth_rate == 1e-6)
        );
        let both = PlanRequest {
            campaign: Some(PathBuf::from("c.toml")),
            ..given
        };
        assert!(matches!(both.rate(), MeasuredRate::Campaign(_)));
    }
}
