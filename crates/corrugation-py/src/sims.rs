//! The field campaign, tuning and the 2D and 3D simulations.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use crate::models::{read_speed_log, Site};
use corrugation::control::spread_scaled;
use corrugation::field::{analyse_campaign as analyse, load_campaign};
use corrugation::fit::workflow::{field_data, tuned_site};
use corrugation::growth::WavelengthRange;
use corrugation::io::{read_profile, Campaign, Profile};
use corrugation::sim2d::accel::accel_error;
use corrugation::sim2d::{Method, RunConfig, Simulation, SpeedSource};
use corrugation::sim3d::driver::RunControl3d;
use corrugation::sim3d::montecarlo::Estimator;
use corrugation::sim3d::report::{growth_curve, small_amplitude_comparison_json};
use corrugation::sim3d::request::Request3d;
use corrugation::sim3d::study::{small_amplitude, SmallAmplitudeStudy};
use corrugation::units::kmh_to_ms;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::Ordering;

/// Field campaign analysis (Section 3, Eq. 1, Figs. 2-5): the `field --json` object.
/// `en15610` (both steps), `remove_spikes`, `curvature_filter`, `en15610_spectrum`:
/// the EN 15610 switches of `field`.
#[pyfunction]
#[pyo3(signature = (campaign = None, site = None, limit_um = 100.0,
    band_pass_short_mm = 30.0, band_pass_long_mm = 300.0, en15610 = false,
    remove_spikes = false, curvature_filter = false, en15610_spectrum = false))]
#[allow(clippy::too_many_arguments)]
pub fn analyse_campaign(
    py: Python<'_>,
    campaign: Option<PathBuf>,
    site: Option<&Site>,
    limit_um: f64,
    band_pass_short_mm: f64,
    band_pass_long_mm: f64,
    en15610: bool,
    remove_spikes: bool,
    curvature_filter: bool,
    en15610_spectrum: bool,
) -> PyResult<String> {
    let case = corrugation::site::Site::case_study();
    let site = site.map(|s| &s.inner).unwrap_or(&case);
    let user = corrugation::field::report::FieldUserOptions {
        limit_um,
        band_pass_short_mm,
        band_pass_long_mm,
        en15610,
        remove_spikes,
        curvature_filter,
        en15610_spectrum,
    };
    let options = user.options(site.wheelset_passes_per_year);
    let v = match &campaign {
        Some(p) => {
            let c = Campaign::from_file(p).py()?;
            let measurements = load_campaign(&c, site.wheelset_passes_per_year).py()?;
            let a = interruptible(py, |_| analyse(&measurements, options))?;
            corrugation::field::report::campaign_json(&a, p, &c)
        }
        None => {
            let measurements = corrugation::field::examples::measurements().py()?;
            let a = interruptible(py, |_| analyse(&measurements, options))?;
            let mut v = corrugation::field::json::field_json(&a);
            v["campaign"] = json!(null);
            v["campaign_name"] = json!(null);
            v
        }
    };
    json_text(&v)
}

/// Tunes Kb and each mode's Kc, ω, ζ (Table 1) to a campaign (Section 4.1): the
/// `tune --json` object plus `tuned_site_toml`.
#[pyfunction]
#[pyo3(signature = (site = None, campaign = None, damping_ratio = None, damping_ratio_rel_sd = 0.1))]
pub fn tune(
    py: Python<'_>,
    site: Option<&Site>,
    campaign: Option<PathBuf>,
    damping_ratio: Option<f64>,
    damping_ratio_rel_sd: f64,
) -> PyResult<String> {
    let case = corrugation::site::Site::case_study();
    let site = site.map(|s| &s.inner).unwrap_or(&case);
    let (start, dist) = (site.model().py()?, site.speed().py()?);
    let (t, data) = interruptible(py, |_| {
        let analysis = corrugation::fit::workflow::analyse(campaign.as_deref(), site)?;
        let mut data = field_data(&analysis, start.modes.len())?;
        if let Some(z) = damping_ratio {
            corrugation::error::require_positive("damping_ratio", z)?;
            corrugation::error::require_positive("damping_ratio_rel_sd", damping_ratio_rel_sd)?;
            data.damping_prior[0] = Some((z, damping_ratio_rel_sd));
        }
        let t = corrugation::fit::tune(start, dist, &data, WavelengthRange::default())?;
        Ok((t, data))
    })?;
    let mut v = corrugation::fit::json::tune_json(&t, &data);
    v["tuned_site_toml"] = json!(tuned_site(site, &t, std::path::Path::new("."))
        .py()?
        .to_toml()
        .py()?);
    json_text(&v)
}

/// A profile from a file or from heights (µm) at a spacing (m).
fn profile_of(
    profile: Option<PathBuf>,
    heights_um: Option<PyReadonlyArray1<'_, f64>>,
    spacing_m: Option<f64>,
) -> PyResult<Profile> {
    match (profile, heights_um, spacing_m) {
        (Some(p), None, None) => read_profile(&p).py(),
        (None, Some(h), Some(dx)) => {
            let heights: Vec<f64> = h.as_array().iter().map(|v| v * 1e-6).collect();
            Profile::new(0.0, dx, heights).py()
        }
        _ => Err(value_error(
            "give either `profile` (a CSV file) or both `heights_um` and `spacing_m`",
        )),
    }
}

/// The 2D time-domain model (Sections 2.1, 4.1): the profile evolved pass by pass
/// with the linear contact of Eq. (20).
#[pyfunction]
#[pyo3(signature = (site, passes, profile = None, heights_um = None, spacing_m = None,
    accel = 1.0, seed = 0, sd_scale = 1.0, speed_log = None, snapshot_every = None,
    method = "time", band_min_mm = 30.0, band_max_mm = 300.0, detrend = false))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_2d(
    py: Python<'_>,
    site: &Site,
    passes: u64,
    profile: Option<PathBuf>,
    heights_um: Option<PyReadonlyArray1<'_, f64>>,
    spacing_m: Option<f64>,
    accel: f64,
    seed: u64,
    sd_scale: f64,
    speed_log: Option<PathBuf>,
    snapshot_every: Option<u64>,
    method: &str,
    band_min_mm: f64,
    band_max_mm: f64,
    detrend: bool,
) -> PyResult<String> {
    let s = &site.inner;
    let model = s.model().py()?.clone();
    let mut prof = profile_of(profile, heights_um, spacing_m)?;
    if detrend {
        prof.heights_m = corrugation::field::filter::detrend(&prof.heights_m);
    }
    let speeds = match &speed_log {
        Some(p) => {
            SpeedSource::log(read_speed_log(p)?.into_iter().map(kmh_to_ms).collect()).py()?
        }
        None => SpeedSource::Random {
            distribution: spread_scaled(s.speed().py()?, sd_scale).py()?,
            seed,
        },
    };
    if passes == 0 {
        return Err(value_error("invalid `passes`: must be ≥ 1"));
    }
    if !(accel.is_finite() && accel >= 1.0) {
        return Err(value_error(format!(
            "invalid `accel`: must be ≥ 1, got {accel}"
        )));
    }
    let simulated = (passes as f64 / accel).ceil() as u64;
    let periodic = method == "periodic";
    let method = match method {
        "time" => Method::TimeDomain,
        "periodic" => Method::Periodic,
        other => {
            return Err(value_error(format!(
                "invalid `method`: \"{other}\" (time | periodic)"
            )))
        }
    };
    let config = RunConfig {
        passes: simulated,
        accel,
        // As `simulate-2d`: 20 snapshots over the run.
        snapshot_every: snapshot_every.unwrap_or(simulated.div_ceil(20).max(1)),
        method,
        band_m: (band_min_mm * 1e-3, band_max_mm * 1e-3),
    };
    let result = interruptible(py, |stop| {
        let mut sim = Simulation::new(&model, &prof, speeds.clone(), config)?;
        if !sim.run(&|| stop.load(Ordering::Relaxed), &mut |_, _| {}) {
            return Err(corrugation::Error::Cancelled);
        }
        let out = sim.outcome()?;
        let err = accel_error(
            &model,
            &speeds,
            out.dominant_wavelength_m,
            accel,
            out.wheelset_passes,
        );
        let analytic = match &speeds {
            SpeedSource::Random { distribution, .. } => Some((
                model
                    .growth_rate(distribution, WavelengthRange::default())?
                    .growth_rate,
                model.growth_at(distribution, out.dominant_wavelength_m),
            )),
            SpeedSource::Log(_) => None,
        };
        let history: Vec<(f64, f64, f64)> = sim
            .history()
            .iter()
            .map(|h| {
                let (l, a) = h.peak();
                (h.wheelset_passes, l, a)
            })
            .collect();
        let final_profile = sim.profile();
        Ok(json!({
            "passes": out.wheelset_passes,
            "simulated_passes": out.simulated_passes,
            "accel": accel,
            "peak_growth_rate": out.peak_growth_rate,
            "endpoint_growth_rate": out.endpoint_growth_rate,
            "dominant_wavelength_m": out.dominant_wavelength_m,
            "initial_peak_um": out.initial_peak_m * 1e6,
            "final_peak_um": out.final_peak_m * 1e6,
            "analytic_growth_rate": analytic.map(|a| a.0),
            "analytic_growth_at_dominant_wavelength": analytic.map(|a| a.1),
            "accel_relative_bias": err.relative_bias,
            "speed_sampling_relative_sd": err.relative_sampling_sd,
            "analysis_start_m": sim.analysis_start_m(),
            "contact": "linear",
            "path": if periodic { "periodic" } else { "time" },
            "history_wheelset_passes": history.iter().map(|h| h.0).collect::<Vec<_>>(),
            "history_peak_wavelength_m": history.iter().map(|h| h.1).collect::<Vec<_>>(),
            "history_peak_um": history.iter().map(|h| h.2 * 1e6).collect::<Vec<_>>(),
            "final_profile_start_m": final_profile.start_m,
            "final_profile_spacing_m": final_profile.spacing_m,
            "final_profile_height_um": final_profile.heights_m.iter().map(|h| h * 1e6).collect::<Vec<_>>(),
        }))
    })?;
    json_text(&result)
}

/// The `simulate-3d` request from the Python arguments (`None`: the site's value).
#[allow(clippy::too_many_arguments)]
fn request_3d(
    sets: Option<usize>,
    passes: Option<usize>,
    accel: Option<f64>,
    seed: u64,
    sd_scale: f64,
    dt_s: Option<f64>,
    profile: Option<PathBuf>,
    wear_calibration: Option<f64>,
    estimator: &str,
    sleeper_passing: bool,
    flange_longitudinal_friction: bool,
    wheel_profile: Option<PathBuf>,
    rail_profile: Option<PathBuf>,
) -> PyResult<Request3d> {
    Ok(Request3d {
        sets,
        bogie_passes_per_set: passes,
        accelerated_wear_factor: accel,
        seed,
        sd_scale,
        time_step_s: dt_s,
        profile,
        wear_calibration,
        estimator: estimator.parse::<Estimator>().py()?,
        sleeper_passing,
        flange_longitudinal_friction,
        wheel_profile,
        rail_profile,
        ..Request3d::default()
    })
}

/// The site given, or the embedded case study.
fn site_or_case(site: Option<&Site>) -> corrugation::site::Site {
    site.map(|s| s.inner.clone())
        .unwrap_or_else(corrugation::site::Site::case_study)
}

/// The 3D bogie-curving model's Monte Carlo (Sections 2.2, 4.2, 5; Figs. 10-12):
/// `simulate-3d --json` (`sim3d::request`, `sim3d::driver`) plus the per-set speeds
/// and Fig. 11's growth curve.
#[pyfunction]
#[pyo3(signature = (site = None, sets = None, passes = None, accel = None, seed = 1,
    sd_scale = 1.0, dt_s = None, profile = None, wear_calibration = None,
    estimator = "band", sleeper_passing = true, flange_longitudinal_friction = true,
    wheel_profile = None, rail_profile = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_3d(
    py: Python<'_>,
    site: Option<&Site>,
    sets: Option<usize>,
    passes: Option<usize>,
    accel: Option<f64>,
    seed: u64,
    sd_scale: f64,
    dt_s: Option<f64>,
    profile: Option<PathBuf>,
    wear_calibration: Option<f64>,
    estimator: &str,
    sleeper_passing: bool,
    flange_longitudinal_friction: bool,
    wheel_profile: Option<PathBuf>,
    rail_profile: Option<PathBuf>,
) -> PyResult<String> {
    let request = request_3d(
        sets,
        passes,
        accel,
        seed,
        sd_scale,
        dt_s,
        profile,
        wear_calibration,
        estimator,
        sleeper_passing,
        flange_longitudinal_friction,
        wheel_profile,
        rail_profile,
    )?;
    let run = request.prepare(site_or_case(site)).py()?;
    let v = interruptible(py, |stop| {
        let control = RunControl3d {
            resume: false,
            overwrite: false,
            stop_after: None,
            cancel: stop,
            progress: &|_, _| {},
        };
        let done = run.run(None, &control)?;
        let agg = &done.result;
        let mut v = done.to_json()?;
        v["wheelset_passes_per_bogie_pass"] = json!(agg.wheelset_passes_per_bogie_pass);
        v["wavelengths_m"] = json!(agg.wavelengths_m);
        v["mean_growth_spectrum"] = json!(agg.mean_growth_spectrum);
        v["dominant_bin"] = json!(agg.dominant_bin);
        v["accel"] = json!(run.mc.accel);
        v["seed"] = json!(run.mc.seed);
        v["set_speeds_kmh"] = json!(done
            .sets
            .iter()
            .map(|s| s.speeds_kmh.clone())
            .collect::<Vec<_>>());
        // Fig. 11: the dominant bin's amplitude relative to its start, mean over sets
        // and the 95 % CI half-width, after each bogie pass.
        let curve = growth_curve(&done.sets, agg.dominant_bin);
        let per = agg.wheelset_passes_per_bogie_pass;
        v["growth_curve_wheelset_passes"] =
            json!((0..curve.len()).map(|k| k as f64 * per).collect::<Vec<_>>());
        v["growth_curve_mean"] = json!(curve.iter().map(|p| p.0).collect::<Vec<_>>());
        v["growth_curve_ci95"] = json!(curve.iter().map(|p| p.1).collect::<Vec<_>>());
        Ok(v)
    })?;
    json_text(&v)
}

/// `simulate-3d --small-amplitude --json`: small-amplitude growth of one bogie pass
/// at the mean speed, 3D against the 2D model from the same modal data, with the
/// site's contact and decoupled (`sim3d::study`); with `speed_averaged` also the
/// speed-averaged growth of the three models (`SmallAmplitudeStudy`, the CLI's).
#[pyfunction]
#[pyo3(signature = (site = None, wear_calibration = None, dt_s = None,
    flange_longitudinal_friction = true, wheel_profile = None, rail_profile = None,
    speed_averaged = false))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_3d_small_amplitude(
    py: Python<'_>,
    site: Option<&Site>,
    wear_calibration: Option<f64>,
    dt_s: Option<f64>,
    flange_longitudinal_friction: bool,
    wheel_profile: Option<PathBuf>,
    rail_profile: Option<PathBuf>,
    speed_averaged: bool,
) -> PyResult<String> {
    let site = site_or_case(site);
    let request = Request3d {
        time_step_s: dt_s,
        wear_calibration,
        flange_longitudinal_friction,
        wheel_profile,
        rail_profile,
        ..Request3d::default()
    };
    let (params, geometry) = request.small_amplitude_params(&site).py()?;
    let v = interruptible(py, |_| match speed_averaged {
        true => Ok(SmallAmplitudeStudy::run(&site, &request, None, false, false)?.to_json()),
        false => Ok(small_amplitude_comparison_json(
            geometry.as_ref(),
            &small_amplitude(&site, &params)?,
        )),
    })?;
    json_text(&v)
}
