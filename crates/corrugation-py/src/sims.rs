//! The field campaign, tuning and the 2D and 3D simulations.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use crate::models::{read_speed_log, Site};
use corrugation::control::spread_scaled;
use corrugation::field::{
    analyse_campaign as analyse, load_campaign, FieldOptions, ProfileOptions,
};
use corrugation::fit::workflow::{field_data, tuned_site};
use corrugation::growth::WavelengthRange;
use corrugation::io::{read_profile, Campaign, Profile};
use corrugation::sim2d::accel::accel_error;
use corrugation::sim2d::{Method, RunConfig, Simulation, SpeedSource};
use corrugation::sim3d::montecarlo::{
    aggregate_with, run_monte_carlo_resumable, Estimator, MonteCarlo,
};
use corrugation::sim3d::study::{rails_from_profile, seeded_rails, small_amplitude};
use corrugation::sim3d::Sim3dParams;
use corrugation::units::kmh_to_ms;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Field campaign analysis (Section 3, Eq. 1, Figs. 2-5): the `field --json` object.
#[pyfunction]
#[pyo3(signature = (campaign = None, site = None, limit_um = 100.0,
    band_pass_short_mm = 30.0, band_pass_long_mm = 300.0))]
pub fn analyse_campaign(
    py: Python<'_>,
    campaign: Option<PathBuf>,
    site: Option<&Site>,
    limit_um: f64,
    band_pass_short_mm: f64,
    band_pass_long_mm: f64,
) -> PyResult<String> {
    let case = corrugation::site::Site::case_study();
    let site = site.map(|s| &s.inner).unwrap_or(&case);
    let (measurements, name) = match &campaign {
        Some(p) => {
            let c = Campaign::from_file(p).py()?;
            (load_campaign(&c).py()?, Some(c.name))
        }
        None => (corrugation::field::examples::measurements().py()?, None),
    };
    let options = FieldOptions {
        profile: ProfileOptions {
            short_wavelength_m: band_pass_short_mm * 1e-3,
            long_wavelength_m: band_pass_long_mm * 1e-3,
        },
        limit_amplitude_m: limit_um * 1e-6,
        passes_per_year: site.wheelset_passes_per_year,
    };
    let a = interruptible(py, |_| analyse(&measurements, options))?;
    let mut v = corrugation::output::field_json(&a);
    v["campaign"] = json!(campaign.map(|p| p.display().to_string()));
    v["campaign_name"] = json!(name);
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
    let mut v = corrugation::output::tune_json(&t, &data);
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

/// The 3D bogie-curving model's Monte Carlo (Sections 2.2, 4.2, 5; Figs. 10-12).
#[pyfunction]
#[pyo3(signature = (site = None, sets = None, passes = None, accel = None, seed = 1,
    sd_scale = 1.0, dt_s = None, profile = None, wear_calibration = None,
    estimator = "peak", sleeper_passing = true))]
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
) -> PyResult<String> {
    let case = corrugation::site::Site::case_study();
    let site = site.map(|s| &s.inner).unwrap_or(&case);
    let params = Sim3dParams::from_raw(&site.raw).py()?;
    let m = &params.model;
    let mc = MonteCarlo {
        sets: sets.unwrap_or(m.sets),
        passes: passes.unwrap_or(m.bogie_passes_per_set),
        accel: accel.unwrap_or(m.accelerated_wear_factor),
        seed,
        dt: dt_s.unwrap_or(m.time_step),
        run_in: m.run_in,
        wear_calibration: wear_calibration.unwrap_or(m.wear_calibration),
        sleeper_passing,
    };
    if mc.sets == 0 || mc.sets > 1000 || mc.passes < 2 || mc.passes > 100_000 {
        return Err(value_error(
            "invalid `sets`/`passes`: need 1 ≤ sets ≤ 1000 and 2 ≤ passes ≤ 100000",
        ));
    }
    let ok = |v: f64, lo: f64, hi: f64| v.is_finite() && v > lo && v <= hi;
    if !ok(mc.accel, 0.0, f64::MAX)
        || !ok(mc.dt, 0.0, 1e-4)
        || !ok(mc.wear_calibration, 0.0, f64::MAX)
    {
        return Err(value_error("invalid `accel`, `dt_s` or `wear_calibration`: need accel > 0, 0 < dt_s ≤ 1e-4, wear_calibration > 0"));
    }
    if !(sd_scale.is_finite() && sd_scale >= 0.0) {
        return Err(value_error(format!(
            "invalid `sd_scale`: must be ≥ 0, got {sd_scale}"
        )));
    }
    let estimator = match estimator {
        "peak" => Estimator::SpectralPeak,
        "fastest" => Estimator::FastestGrowth,
        "smoothed" => Estimator::SmoothedFastest,
        other => {
            return Err(value_error(format!(
                "invalid `estimator`: \"{other}\" (peak | fastest | smoothed)"
            )))
        }
    };
    let initial = match &profile {
        Some(p) => rails_from_profile(
            &read_profile(p).py()?,
            m.profile_length,
            &p.display().to_string(),
        )
        .py()?,
        None => seeded_rails(m.profile_length),
    };
    let dist = spread_scaled(site.speed().py()?, sd_scale).py()?;
    let counter = AtomicUsize::new(0);
    let (sets_done, agg) = interruptible(py, |stop| {
        let (done, unfinished) = run_monte_carlo_resumable(
            &params,
            &dist,
            &initial,
            &mc,
            (vec![], vec![]),
            &counter,
            |_| {},
            |_| {},
            || stop.load(Ordering::Relaxed),
        )?;
        if !unfinished.is_empty() {
            return Err(corrugation::Error::Cancelled);
        }
        let agg = aggregate_with(&done, &initial, mc.accel, estimator)?;
        Ok((done, agg))
    })?;
    let mut v = serde_json::to_value(&agg).map_err(|e| value_error(e.to_string()))?;
    v["sets"] = json!(mc.sets);
    v["bogie_passes_per_set"] = json!(mc.passes);
    v["accel"] = json!(mc.accel);
    v["seed"] = json!(seed);
    v["sd_scale"] = json!(sd_scale);
    v["profile"] = json!(profile
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "seeded test profile".into()));
    v["set_speeds_kmh"] = json!(sets_done
        .iter()
        .map(|s| s.speeds_kmh.clone())
        .collect::<Vec<_>>());
    // Fig. 11: the dominant bin's amplitude relative to its start, mean over sets and
    // the 95 % CI half-width, after each bogie pass.
    let curve = corrugation::report::sim3d::growth_curve(&sets_done, agg.dominant_bin);
    let per = agg.wheelset_passes_per_bogie_pass;
    v["growth_curve_wheelset_passes"] =
        json!((0..curve.len()).map(|k| k as f64 * per).collect::<Vec<_>>());
    v["growth_curve_mean"] = json!(curve.iter().map(|p| p.0).collect::<Vec<_>>());
    v["growth_curve_ci95"] = json!(curve.iter().map(|p| p.1).collect::<Vec<_>>());
    json_text(&v)
}

/// Small-amplitude growth of one bogie pass at the mean speed: 3D against the 2D
/// model from the same modal data, with the site's contact and decoupled.
#[pyfunction]
#[pyo3(signature = (site = None, wear_calibration = None))]
pub fn simulate_3d_small_amplitude(
    py: Python<'_>,
    site: Option<&Site>,
    wear_calibration: Option<f64>,
) -> PyResult<String> {
    let case = corrugation::site::Site::case_study();
    let site = site.map(|s| &s.inner).unwrap_or(&case);
    let mut params = Sim3dParams::from_raw(&site.raw).py()?;
    if let Some(c) = wear_calibration {
        if !(c.is_finite() && c > 0.0) {
            return Err(value_error(format!(
                "invalid `wear_calibration`: must be > 0, got {c}"
            )));
        }
        params = params.with_wear_calibration(c);
    }
    let [full, decoupled] = interruptible(py, |_| small_amplitude(site, &params))?;
    let case_json = |r: &corrugation::sim3d::linear::SmallAmplitudeGrowth| {
        json!({
            "speed_m_s": r.speed_m_s,
            "wavelengths_m": r.wavelengths_m,
            "growth_3d": r.growth_3d,
            "growth_2d": r.growth_2d,
            "growth_2d_lateral": r.growth_2d_lateral,
            "growth_2d_frozen": r.growth_2d_frozen,
            "impedance_ratio": r.impedance_ratio,
            "contact_damping_ns_per_m": r.contact_damping_ns_per_m,
        })
    };
    json_text(&json!({"full": case_json(&full), "decoupled": case_json(&decoupled)}))
}
