//! Speed-control design (`corrugation::design`) and the grinding plan with
//! uncertainty (`corrugation::plan`): the `design` and `plan` commands' problems built
//! from the same arguments, their results as the commands' `--json` text.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use crate::models::Site;
use crate::progress::observed;
use corrugation::control::StationSpeeds;
use corrugation::design::report::{budget_rows_observed, json as design_json};
use corrugation::design::strategy::absolute_files;
use corrugation::design::{
    design_observed, Baseline, DesignOptions, DesignProblem, Family, Limits, SearchOptions,
    TractionSetup,
};
use corrugation::field::{analyse_campaign, load_campaign, FieldOptions};
use corrugation::growth::WavelengthRange;
use corrugation::io::Campaign;
use corrugation::plan::{
    model_rate, plan as run_plan, strategy_effect, FieldRate, ModelUncertainty, PlanInputs,
    StrategyEffect,
};
use corrugation::units::kmh_to_ms;
use pyo3::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn to_value<T: serde::Serialize>(v: &T) -> PyResult<Value> {
    serde_json::to_value(v).map_err(|e| value_error(e.to_string()))
}

/// The folder that relative file names of a site resolve against: its file's.
fn base_dir(site: &corrugation::site::Site) -> PathBuf {
    let p = Path::new(&site.source);
    match p.parent() {
        Some(d) if p.is_file() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The speed strategy that slows corrugation most within the limits (the `design`
/// command): JSON with the keys of `design --json`, plus `best_site_toml` (the site
/// with the best `[speed]`, as `--write-site` writes it). `progress(event)` as in
/// `case_study`: `{"stage", "stages", "name"}` before each search (best strategy,
/// Pareto front, journey-time budgets) and `{"stage", "done", "total"}` in cost
/// evaluations; Ctrl-C stops at the next evaluation.
#[pyfunction]
#[pyo3(signature = (site, family = "classes", classes = 2, line_speed_kmh = None,
    min_speed_kmh = None, site_length_m = 500.0, journey_time_budget_s = None,
    max_traction_increase = None, compliance = 1.0, driver_sd_kmh = None, seed = 1,
    starts = 4, pareto_points = 6, budgets_s = Vec::new(), approach_distance_m = 70.0,
    stopping_fraction = 0.5, express_speed_kmh = 60.0, min_wavelength_m = 0.01,
    max_wavelength_m = 1.0, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn design(
    py: Python<'_>,
    site: &Site,
    family: &str,
    classes: usize,
    line_speed_kmh: Option<f64>,
    min_speed_kmh: Option<f64>,
    site_length_m: f64,
    journey_time_budget_s: Option<f64>,
    max_traction_increase: Option<f64>,
    compliance: f64,
    driver_sd_kmh: Option<f64>,
    seed: u64,
    starts: usize,
    pareto_points: usize,
    budgets_s: Vec<f64>,
    approach_distance_m: f64,
    stopping_fraction: f64,
    express_speed_kmh: f64,
    min_wavelength_m: f64,
    max_wavelength_m: f64,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let s = &site.inner;
    let (model, dist) = (s.model().py()?, s.speed().py()?);
    let raw_speed = s
        .raw
        .speed
        .as_ref()
        .ok_or_else(|| value_error("the site has no [speed] section"))?;
    let raw = absolute_files(raw_speed, &base_dir(s));
    let family = match family {
        "spread" => Family::Spread,
        "classes" => {
            if !(1..=8).contains(&classes) {
                return Err(value_error(format!(
                    "invalid `classes`: must be in 1..=8, got {classes}"
                )));
            }
            Family::Classes(classes)
        }
        "band" => Family::Band,
        other => {
            return Err(value_error(format!(
                "invalid `family`: \"{other}\" (spread | classes | band)"
            )))
        }
    };
    let defaults = Limits::around(dist);
    let limits = Limits {
        line_speed: line_speed_kmh.map(kmh_to_ms).unwrap_or(defaults.line_speed),
        min_speed: min_speed_kmh.map(kmh_to_ms).unwrap_or(defaults.min_speed),
        site_length: site_length_m,
        journey_time_budget: journey_time_budget_s,
        max_traction_increase,
        compliance,
    };
    let problem = DesignProblem {
        model,
        baseline: Baseline { dist, raw: &raw },
        range: WavelengthRange::new(min_wavelength_m, max_wavelength_m).py()?,
        family,
        driver_sd: driver_sd_kmh.map(kmh_to_ms).unwrap_or_else(|| dist.sd()),
        limits,
        traction: TractionSetup {
            station: StationSpeeds {
                stopping_fraction,
                stopping_speed: 0.0,
                express_speed: kmh_to_ms(express_speed_kmh),
                sd: dist.sd(),
            },
            approach_distance: approach_distance_m,
        },
    };
    let search = SearchOptions {
        starts: starts.clamp(1, 64),
        seed,
        ..SearchOptions::default()
    };
    let options = DesignOptions {
        search,
        pareto_points: pareto_points.min(50),
    };
    // Stages numbered through: the design's (1 or 2), then the budgets' (0 or 1).
    let own = if options.pareto_points > 0 { 2 } else { 1 };
    let stages = own + usize::from(!budgets_s.is_empty());
    let (result, budgets) = observed(py, progress, |observer| {
        let r = design_observed(&problem, options, &observer.numbered(0, stages))?;
        let rows = budget_rows_observed(
            &problem,
            &budgets_s,
            search,
            &observer.numbered(own, stages),
        )?;
        Ok((r, rows))
    })?;
    let mut best_site = s.clone();
    best_site.raw.speed = Some(result.best.speed.clone());
    // The JSON of `design --json`, built where the CLI builds it.
    let mut out = design_json(&s.name, &problem, &result, &budgets).py()?;
    out["best_site_toml"] = Value::String(best_site.to_toml().py()?);
    json_text(&out)
}

/// Where `plan`'s measured rate comes from (its arguments).
struct RateSource<'a> {
    campaign: Option<&'a Path>,
    growth_rate: Option<f64>,
    growth_rate_ci95: Option<(f64, f64)>,
    limit_amplitude_um: f64,
    tuning_rel_sd: f64,
}

/// The measured rate of `plan`: a campaign's fit, a given Gr with its 95 % interval,
/// or the site model's Gr with the tuning uncertainty; the campaign's fitted start.
fn field_rate(
    site: &corrugation::site::Site,
    src: &RateSource<'_>,
    range: WavelengthRange,
    unc: &ModelUncertainty,
) -> PyResult<(FieldRate, String, Option<f64>)> {
    if let Some(path) = src.campaign {
        let c = Campaign::from_file(path).py()?;
        let measurements = load_campaign(&c, site.wheelset_passes_per_year).py()?;
        let options = FieldOptions {
            limit_amplitude_m: src.limit_amplitude_um * 1e-6,
            ..FieldOptions::default()
        };
        let a = analyse_campaign(&measurements, options).py()?;
        let f = FieldRate::from_fit(&a.fft.fit).py()?;
        return Ok((
            f,
            format!("campaign {} (FFT fit)", path.display()),
            Some(a.fft.fit.initial_amplitude),
        ));
    }
    if let Some(g) = src.growth_rate {
        let (lo, hi) = src
            .growth_rate_ci95
            .ok_or_else(|| value_error("`growth_rate` needs `growth_rate_ci95` (low, high)"))?;
        let f = FieldRate::from_ci95(g, lo, hi).py()?;
        return Ok((f, "given growth rate and 95 % interval".into(), None));
    }
    let f = model_rate(site.model().py()?, site.speed().py()?, range, unc).py()?;
    Ok((
        f,
        format!("site model, tuning sd {} per parameter", src.tuning_rel_sd),
        None,
    ))
}

/// The grinding plan with uncertainty (the `plan` command): JSON with the keys of
/// `plan --json`; each strategy also keeps its `amplitude` band (the figure's data).
#[pyfunction]
#[pyo3(signature = (site, campaign = None, growth_rate = None, growth_rate_ci95 = None,
    strategy_site = None, initial_amplitude_um = None, limit_amplitude_um = 100.0,
    passes_per_year = None, cost_per_grind = 1.0, horizon_years = 10.0,
    tuning_rel_sd = 0.1, samples = 20_000, seed = 1, min_wavelength_m = 0.01,
    max_wavelength_m = 1.0, initial_roughness = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    site: &Site,
    campaign: Option<PathBuf>,
    growth_rate: Option<f64>,
    growth_rate_ci95: Option<(f64, f64)>,
    strategy_site: Option<&Site>,
    initial_amplitude_um: Option<f64>,
    limit_amplitude_um: f64,
    passes_per_year: Option<f64>,
    cost_per_grind: f64,
    horizon_years: f64,
    tuning_rel_sd: f64,
    samples: usize,
    seed: u64,
    min_wavelength_m: f64,
    max_wavelength_m: f64,
    initial_roughness: Option<String>,
) -> PyResult<String> {
    let argument = crate::convert::roughness(initial_roughness.as_deref(), initial_amplitude_um)?;
    let s = &site.inner;
    let range = WavelengthRange::new(min_wavelength_m, max_wavelength_m).py()?;
    if !(0.0..=1.0).contains(&tuning_rel_sd) {
        return Err(value_error(format!(
            "invalid `tuning_rel_sd`: must be in [0, 1], got {tuning_rel_sd}"
        )));
    }
    let unc = ModelUncertainty::uniform(tuning_rel_sd);
    let passes_per_year = match passes_per_year {
        Some(n) => n,
        None => s.passes_per_year().py()?,
    };
    let src = RateSource {
        campaign: campaign.as_deref(),
        growth_rate,
        growth_rate_ci95,
        limit_amplitude_um,
        tuning_rel_sd,
    };
    let (field, source, fitted_a0) = field_rate(s, &src, range, &unc)?;
    let mut strategies = vec![StrategyEffect::measured()];
    if let Some(t) = strategy_site {
        let (model, measured) = (s.model().py()?, s.speed().py()?);
        let d = t.inner.speed().py()?;
        strategies.push(strategy_effect("strategy", model, measured, d, range, &unc).py()?);
    }
    // As `plan`: the given start, else the campaign's fitted one, else the
    // roughness (argument, then site key) at the dominant wavelength, else 5 µm.
    let start = corrugation::initial_amplitude::resolve(
        initial_amplitude_um.map(|a| a * 1e-6),
        fitted_a0,
        corrugation::initial_amplitude::pick_roughness_named(
            "initial_roughness argument",
            argument,
            s.initial_roughness,
        ),
        || {
            let (model, measured) = (s.model()?, s.speed()?);
            Ok(model.growth_rate(measured, range)?.dominant_wavelength_m)
        },
    )
    .py()?;
    let inputs = PlanInputs {
        field,
        strategies,
        initial_amplitude: start.amplitude_m,
        limit_amplitude: limit_amplitude_um * 1e-6,
        passes_per_year,
        cost_per_grind,
        horizon_years,
        samples,
        seed,
        band_points: 400,
    };
    let result = interruptible(py, |_| run_plan(&inputs))?;
    let mut v = to_value(&result)?;
    if let Some(arr) = v["strategies"].as_array_mut() {
        for (sv, e) in arr.iter_mut().zip(&inputs.strategies) {
            sv["growth_log_ratio"] = json!(e.log_ratio);
            sv["growth_log_ratio_sd"] = json!(e.log_ratio_sd);
        }
    }
    v["site"] = json!(s.name);
    v["growth_rate_source"] = json!(source);
    v["field"] = to_value(&inputs.field)?;
    start.json_fields(&mut v);
    v["limit_amplitude_um"] = json!(limit_amplitude_um);
    v["passes_per_year"] = json!(passes_per_year);
    v["tuning_rel_sd"] = json!(tuning_rel_sd);
    json_text(&v)
}
