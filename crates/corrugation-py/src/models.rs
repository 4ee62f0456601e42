//! The site, speed distributions and the analytic models (Eq. 2, 3, 23; Sections 5,
//! 6), the contact laws and the receptance fit.

use crate::convert::{interruptible, json_text, value_error, OrPy};
use corrugation::contact::study::{creep_study, CreepRequest, LawName};
use corrugation::contact::{
    Bound as FastsimBound, ContactInput, Creepage, FastsimVariant, Material, PolachParams,
};
use corrugation::control::{
    compliance_curve, compliance_mixture, control_study, mean_abs_acceleration, spread_scaled,
    GrindAmplitudes, StationSpeeds,
};
use corrugation::dynamics::MeasuredReceptance;
use corrugation::field::speed_stats::SpeedLogStats;
use corrugation::growth::WavelengthRange;
use corrugation::report::analytic;
use corrugation::site::{keyed_json, speed_from_raw};
use corrugation::speed::SpeedDistribution;
use corrugation::units::{kmh_to_ms, ms_to_kmh};
use num_complex::Complex64;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// A validated site: the TOML site file of docs/site-file.md (`[traffic]`,
/// `[speed]`, `[model]` of Table 1 and the 3D model's sections), read and checked
/// by the library. Made by `Site.from_toml(path)`, `Site.from_toml_str(text,
/// base_dir)`, `Site.from_json(text, base_dir)` (the sections as JSON; errors name
/// the key, `speed.mean_kmh`) or `Site.case_study()`; `to_toml()`, `to_json()` give
/// it back. Properties: `name`, `source` (its file), `wheelset_passes_per_year`,
/// `mean_speed_kmh`, `sd_speed_kmh` and `notes` (what the CLI prints as notes, e.g.
/// mixture weights normalised to sum to 1). Frozen. The package `corrugation` wraps
/// it in `corrugation.Site`, which every function of the package takes.
#[pyclass(frozen, module = "corrugation._core")]
#[derive(Clone)]
pub struct Site {
    pub inner: corrugation::site::Site,
}

#[pymethods]
impl Site {
    /// Reads and validates a site file (TOML); relative paths in it are resolved
    /// against its folder. Raises OSError if it cannot be read, ValueError if invalid.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        Ok(Site {
            inner: corrugation::site::Site::from_file(&path).py()?,
        })
    }

    /// The embedded case-study site (Table 1, Section 3 of the paper).
    #[staticmethod]
    fn case_study() -> Self {
        Site {
            inner: corrugation::site::Site::case_study(),
        }
    }

    /// A site from TOML text; `base_dir` resolves relative file names.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, source = "<string>"))]
    fn from_toml_str(text: &str, base_dir: Option<PathBuf>, source: &str) -> PyResult<Self> {
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        Ok(Site {
            inner: corrugation::site::Site::from_toml_str(text, source, &base).py()?,
        })
    }

    /// A site from the JSON text of its sections (the keys of the site file; `null`
    /// is an absent key). Errors name the key (`speed.mean_kmh`).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, source = "<dict>"))]
    fn from_json(text: &str, base_dir: Option<PathBuf>, source: &str) -> PyResult<Self> {
        let raw = keyed_json::raw_site(text).map_err(|e| value_error(format!("{source}: {e}")))?;
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        Ok(Site {
            inner: corrugation::site::Site::from_raw(raw, source, &base).py()?,
        })
    }

    /// The site's sections as JSON text (the keys of the site file).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner.raw).map_err(|e| value_error(e.to_string()))
    }

    /// The site file (TOML).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml().py()
    }

    /// What the user should know that is not an error (e.g. mixture weights
    /// normalised to sum to 1): the CLI's notes.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.inner.notes.clone()
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Where the site came from (file path or "embedded case-study site").
    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    #[getter]
    fn wheelset_passes_per_year(&self) -> Option<f64> {
        self.inner.wheelset_passes_per_year
    }

    /// Mean of the pass-speed distribution (km/h).
    #[getter]
    fn mean_speed_kmh(&self) -> PyResult<f64> {
        Ok(ms_to_kmh(self.inner.speed().py()?.mean()))
    }

    /// Standard deviation of the pass-speed distribution (km/h).
    #[getter]
    fn sd_speed_kmh(&self) -> PyResult<f64> {
        Ok(ms_to_kmh(self.inner.speed().py()?.sd()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Site(name={:?}, source={:?})",
            self.inner.name, self.inner.source
        )
    }
}

/// A speed distribution from the JSON text of a `[speed]` table.
fn speed_of(json_text: &str, base_dir: Option<PathBuf>) -> PyResult<SpeedDistribution> {
    let raw = keyed_json::raw_speed(json_text).py()?;
    let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
    speed_from_raw(&raw, "speed", &base).py()
}

/// Mean and sd (km/h) of a speed distribution given as the JSON of a `[speed]` table.
#[pyfunction]
#[pyo3(signature = (speed_json, base_dir = None))]
pub fn speed_summary(speed_json: &str, base_dir: Option<PathBuf>) -> PyResult<(f64, f64)> {
    let d = speed_of(speed_json, base_dir)?;
    Ok((ms_to_kmh(d.mean()), ms_to_kmh(d.sd())))
}

/// Probability density per km/h of a speed distribution at `speeds_kmh`.
#[pyfunction]
#[pyo3(signature = (speed_json, speeds_kmh, base_dir = None))]
pub fn speed_pdf<'py>(
    py: Python<'py>,
    speed_json: &str,
    speeds_kmh: PyReadonlyArray1<'py, f64>,
    base_dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let d = speed_of(speed_json, base_dir)?;
    // pdf per m/s → per km/h: divide by 3.6.
    let v: Vec<f64> = speeds_kmh
        .as_array()
        .iter()
        .map(|&s| d.pdf(kmh_to_ms(s)) / 3.6)
        .collect();
    Ok(v.into_pyarray(py))
}

fn range(min_wavelength_m: f64, max_wavelength_m: f64) -> PyResult<WavelengthRange> {
    WavelengthRange::new(min_wavelength_m, max_wavelength_m).py()
}

/// Gr = max G(λ) (Eq. 3) with the dominant wavelength and frequency.
#[pyfunction]
#[pyo3(signature = (site, min_wavelength_m = 0.01, max_wavelength_m = 1.0))]
pub fn growth_rate(
    py: Python<'_>,
    site: &Site,
    min_wavelength_m: f64,
    max_wavelength_m: f64,
) -> PyResult<String> {
    let r = range(min_wavelength_m, max_wavelength_m)?;
    let s = &site.inner;
    let (model, dist) = (s.model().py()?, s.speed().py()?);
    let gr = py.detach(|| model.growth_rate(dist, r)).py()?;
    // The CLI's `growth --json` and its warning (a Python warning in the package).
    let mut v = analytic::growth_json(s, dist, &gr);
    v["warnings"] = json!(analytic::range_edge_warning("", &gr, r)
        .into_iter()
        .collect::<Vec<_>>());
    json_text(&v)
}

/// Wavelengths per GIL release in [`growth_spectrum`]: a few ms of work, so a
/// Ctrl-C is seen within milliseconds and the check costs nothing measurable.
const SPECTRUM_CHUNK: usize = 2048;

/// G(λ) (Eq. 23) at each wavelength (m), as a float64 array of the same length.
#[pyfunction]
pub fn growth_spectrum<'py>(
    py: Python<'py>,
    site: &Site,
    wavelengths_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = &site.inner;
    let (model, dist) = (s.model().py()?, s.speed().py()?);
    let wavelengths = wavelengths_m.as_array();
    if let Some(bad) = wavelengths.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
        return Err(value_error(format!(
            "invalid `wavelengths_m`: every wavelength must be finite and > 0, got {bad}"
        )));
    }
    let wavelengths: Vec<f64> = wavelengths.iter().copied().collect();
    let mut out = Vec::with_capacity(wavelengths.len());
    for chunk in wavelengths.chunks(SPECTRUM_CHUNK) {
        out.extend(py.detach(|| model.growth_spectrum(dist, chunk)));
        py.check_signals()?;
    }
    Ok(out.into_pyarray(py))
}

/// The controlled distribution: `target`'s speed, or the site's spread scaled.
fn controlled(site: &Site, target: Option<&Site>, sd_scale: f64) -> PyResult<SpeedDistribution> {
    match target {
        Some(t) => Ok(t.inner.speed().py()?.clone()),
        None => {
            corrugation::control::check_sd_scale("sd_scale", sd_scale).py()?;
            spread_scaled(site.inner.speed().py()?, sd_scale).py()
        }
    }
}

/// Growth, grind interval and cost saving under a controlled distribution (Section 5).
#[pyfunction]
#[pyo3(signature = (site, sd_scale = 2.0, target = None, compliance = 1.0,
    initial_amplitude_um = None, limit_amplitude_um = 100.0,
    min_wavelength_m = 0.01, max_wavelength_m = 1.0, initial_roughness = None))]
#[allow(clippy::too_many_arguments)]
pub fn control(
    py: Python<'_>,
    site: &Site,
    sd_scale: f64,
    target: Option<&Site>,
    compliance: f64,
    initial_amplitude_um: Option<f64>,
    limit_amplitude_um: f64,
    min_wavelength_m: f64,
    max_wavelength_m: f64,
    initial_roughness: Option<String>,
) -> PyResult<String> {
    let r = range(min_wavelength_m, max_wavelength_m)?;
    let argument = crate::convert::roughness(initial_roughness.as_deref(), initial_amplitude_um)?;
    let s = &site.inner;
    let (model, baseline) = (s.model().py()?, s.speed().py()?);
    let target = controlled(site, target, sd_scale)?;
    let mixed = compliance_mixture(baseline, &target, compliance).py()?;
    // As `control`: the given start, else the roughness (argument, then the site's
    // `initial_roughness`) at the baseline's dominant wavelength, else 5 µm.
    let start = corrugation::initial_amplitude::resolve(
        initial_amplitude_um.map(|a| a * 1e-6),
        None,
        corrugation::initial_amplitude::pick_roughness_named(
            "initial_roughness argument",
            argument,
            s.initial_roughness,
        ),
        || Ok(model.growth_rate(baseline, r)?.dominant_wavelength_m),
    )
    .py()?;
    let amplitudes = GrindAmplitudes {
        initial: start.amplitude_m,
        limit: limit_amplitude_um * 1e-6,
    };
    let study = py
        .detach(|| {
            control_study(
                model,
                baseline,
                &mixed,
                r,
                amplitudes,
                s.wheelset_passes_per_year,
            )
        })
        .py()?;
    // The CLI's `control --json` (its `peak_at_range_edge`) and its warnings.
    let mut v = analytic::control_json(s, &study, &start, compliance).py()?;
    let warnings: Vec<String> = [
        ("baseline: ", &study.baseline.rate),
        ("controlled: ", &study.controlled.rate),
    ]
    .into_iter()
    .filter_map(|(what, g)| analytic::range_edge_warning(what, g, r))
    .collect();
    v["warnings"] = json!(warnings);
    json_text(&v)
}

/// Gr against driver compliance at `steps` values from 0 to 1 (Fig. 15).
#[pyfunction]
#[pyo3(signature = (site, sd_scale = 2.0, target = None, steps = 11,
    min_wavelength_m = 0.01, max_wavelength_m = 1.0))]
pub fn compliance(
    py: Python<'_>,
    site: &Site,
    sd_scale: f64,
    target: Option<&Site>,
    steps: usize,
    min_wavelength_m: f64,
    max_wavelength_m: f64,
) -> PyResult<String> {
    if !(2..=10_000).contains(&steps) {
        return Err(value_error(format!(
            "invalid `steps`: must be in [2, 10000], got {steps}"
        )));
    }
    let r = range(min_wavelength_m, max_wavelength_m)?;
    let s = &site.inner;
    let (model, baseline) = (s.model().py()?, s.speed().py()?);
    let target = controlled(site, target, sd_scale)?;
    let points = interruptible(py, |_| compliance_curve(model, baseline, &target, steps, r))?;
    // The CLI's `compliance --json` and one warning per point on a range end.
    let mut v = analytic::compliance_json(&s.name, &points);
    let warnings: Vec<String> = points
        .iter()
        .filter_map(|(c, g)| analytic::range_edge_warning(&format!("compliance {c}: "), g, r))
        .collect();
    v["warnings"] = json!(warnings);
    json_text(&v)
}

/// The traction side effect of a broadened distribution (Section 6.1, Eq. 4, 5).
#[pyfunction]
#[pyo3(signature = (site, sd_scale = 2.0, target = None, approach_distance_m = 70.0,
    stopping_fraction = 0.5, stopping_speed_kmh = 0.0, express_speed_kmh = 60.0,
    station_sd_kmh = None))]
#[allow(clippy::too_many_arguments)]
pub fn traction(
    py: Python<'_>,
    site: &Site,
    sd_scale: f64,
    target: Option<&Site>,
    approach_distance_m: f64,
    stopping_fraction: f64,
    stopping_speed_kmh: f64,
    express_speed_kmh: f64,
    station_sd_kmh: Option<f64>,
) -> PyResult<String> {
    let s = &site.inner;
    let existing = s.speed().py()?;
    let target = controlled(site, target, sd_scale)?;
    let station = StationSpeeds {
        stopping_fraction,
        stopping_speed: kmh_to_ms(stopping_speed_kmh),
        express_speed: kmh_to_ms(express_speed_kmh),
        sd: station_sd_kmh
            .map(kmh_to_ms)
            .unwrap_or_else(|| existing.sd()),
    };
    let p1 = station.distribution().py()?;
    let (before, after) = py
        .detach(|| -> corrugation::Result<(f64, f64)> {
            Ok((
                mean_abs_acceleration(&p1, existing, approach_distance_m)?,
                mean_abs_acceleration(&p1, &target, approach_distance_m)?,
            ))
        })
        .py()?;
    json_text(&json!({
        "site": s.name,
        "approach_distance_m": approach_distance_m,
        "station": {
            "stopping_fraction": station.stopping_fraction,
            "stopping_speed_kmh": stopping_speed_kmh,
            "express_speed_kmh": express_speed_kmh,
            "sd_kmh": ms_to_kmh(station.sd),
        },
        "uncontrolled_mean_abs_accel_m_s2": before,
        "controlled_mean_abs_accel_m_s2": after,
        "relative_increase": after / before - 1.0,
    }))
}

/// Creep forces of one contact (Kalker linear, Shen-Hedrick-Elkins, Polach, FASTSIM):
/// the `creep --json` object (`corrugation::contact::study`), in SI units.
#[pyfunction]
#[pyo3(signature = (law = "fastsim", xi = 0.0, eta = -6.25e-4, phi_per_m = 0.625,
    normal_force_n = 82e3, a_m = 8e-3, b_m = 4e-3, mu = 0.3, shear_modulus_pa = 82e9,
    poisson_ratio = 0.28, speed_m_s = 15.0, grid = 40, bound = "parabolic",
    polach_set = "dry", fastsim_variant = "corrected"))]
#[allow(clippy::too_many_arguments)]
pub fn creep(
    py: Python<'_>,
    law: &str,
    xi: f64,
    eta: f64,
    phi_per_m: f64,
    normal_force_n: f64,
    a_m: f64,
    b_m: f64,
    mu: f64,
    shear_modulus_pa: f64,
    poisson_ratio: f64,
    speed_m_s: f64,
    grid: usize,
    bound: &str,
    polach_set: &str,
    fastsim_variant: &str,
) -> PyResult<String> {
    let material = Material::new(shear_modulus_pa, poisson_ratio).py()?;
    let input = ContactInput {
        creepage: Creepage { xi, eta, phi_per_m },
        normal_force_n,
        a_m,
        b_m,
        mu,
        material,
        speed_m_s,
    };
    if !(1..=1000).contains(&grid) {
        return Err(value_error(format!(
            "invalid `grid`: must be in [1, 1000], got {grid}"
        )));
    }
    let name: LawName = law.parse().py()?;
    let bound: FastsimBound = bound.parse().py()?;
    let polach: PolachParams = polach_set.parse().py()?;
    let variant: FastsimVariant = fastsim_variant.parse().py()?;
    let request = CreepRequest {
        law: name.law(polach, bound, grid, variant),
        input,
        grid,
        variant,
        convergence: false,
        curves: false,
    };
    let study = py.detach(|| creep_study(&request)).py()?;
    json_text(&study.json())
}

/// Statistics of a speed log (km/h, one value per bogie pass): Section 3, Fig. 6;
/// the `speeds --json` object (`file` when the log came from one, `site` with a
/// site's distribution beside it).
#[pyfunction]
#[pyo3(signature = (speeds_kmh, file = None, site = None))]
pub fn speed_stats(
    speeds_kmh: PyReadonlyArray1<'_, f64>,
    file: Option<String>,
    site: Option<&Site>,
) -> PyResult<String> {
    let v: Vec<f64> = speeds_kmh.as_array().iter().copied().collect();
    let stats = SpeedLogStats::of(&v).py()?;
    let beside = match site {
        Some(s) => Some((s.inner.name.as_str(), s.inner.speed().py()?)),
        None => None,
    };
    let mut json =
        corrugation::field::report::speeds_json(&stats, file.as_deref().unwrap_or(""), beside);
    if file.is_none() {
        if let Some(o) = json.as_object_mut() {
            o.remove("file");
        }
    }
    json_text(&json)
}

/// Reads a speed log CSV (`speed_kmh` column) into km/h values.
pub fn read_speed_log(path: &Path) -> PyResult<Vec<f64>> {
    corrugation::io::read_speed_log(path).py()
}

/// The speeds (km/h) of a speed log CSV with a `speed_kmh` column, one row per bogie pass.
#[pyfunction(name = "read_speed_log")]
pub fn read_speed_log_py<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(read_speed_log(&path)?.into_pyarray(py))
}

/// Modal fit of a receptance (Section 4.2, Figs. 8, 9) by Levenberg-Marquardt.
#[pyfunction]
#[pyo3(signature = (frequency_hz, receptance_m_per_n, modes = 5))]
pub fn fit_receptance(
    py: Python<'_>,
    frequency_hz: PyReadonlyArray1<'_, f64>,
    receptance_m_per_n: PyReadonlyArray1<'_, Complex64>,
    modes: usize,
) -> PyResult<String> {
    let f: Vec<f64> = frequency_hz.as_array().iter().copied().collect();
    let r: Vec<Complex64> = receptance_m_per_n.as_array().iter().copied().collect();
    let data = MeasuredReceptance::new(f, r, "receptance").py()?;
    let fit = interruptible(py, |_| corrugation::fit::fit_receptance(&data, modes))?;
    json_text(&corrugation::fit::json::fit_json(&fit))
}
