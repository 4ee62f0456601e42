//! The `simulate-3d` request: the user's options (units in the names, `None` for the
//! site's value), checked and resolved against the site into everything a Monte
//! Carlo run needs ([`Run3d`], run by `sim3d::driver`), or into the model parameters
//! of the small-amplitude and steady-state studies. Messages name the command-line
//! flag to change.

use crate::contact::wheel_rail::TrackLayout;
use crate::control::spread_scaled;
use crate::error::{Error, Result};
use crate::io::{
    read_measured_profile, read_profile, read_profile_from, OwnedOutputs, ProfileKind,
};
use crate::sim3d::estimate::Fixed;
use crate::sim3d::geometry::{profile_geometry, ProfileGeometry};
use crate::sim3d::integrate::RailProfiles;
use crate::sim3d::montecarlo::{band_bins, Estimator, MonteCarlo, DOMINANT_BAND_M};
use crate::sim3d::study::TEST_PROFILE_SEED;
use crate::sim3d::study::{broadband_rails, loop_length_m, rails_from_profile, seeded_rails};
use crate::sim3d::Sim3dParams;
use crate::site::Site;
use std::path::{Path, PathBuf};

/// The example 3-month profile (synthetic, examples/README.md), embedded in the
/// library: the default does not depend on the folder the tool runs in.
pub const EXAMPLE_PROFILE: &str = "profile_03_months.csv";

/// The name of the embedded example profile in messages and in the JSON.
pub const EXAMPLE_PROFILE_NAME: &str = "examples/profile_03_months.csv (embedded)";

/// Checkpoint file name in the output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint_3d.json";

/// What to simulate, as the user gave it (`None`: the site's `model_3d` value).
#[derive(Debug, Clone, PartialEq)]
pub struct Request3d {
    pub sets: Option<usize>,
    pub bogie_passes_per_set: Option<usize>,
    pub accelerated_wear_factor: Option<f64>,
    /// Seed of the pass speeds.
    pub seed: u64,
    /// Scale of the speed distribution's spread about its mean.
    pub sd_scale: f64,
    pub time_step_s: Option<f64>,
    /// Initial low-rail profile (CSV); `None`: the embedded example profile.
    pub profile: Option<PathBuf>,
    pub wear_calibration: Option<f64>,
    pub estimator: Estimator,
    /// Whether the track stiffness varies over the sleeper bay.
    pub sleeper_passing: bool,
    /// `false` overrides the site's `model_3d.flange_longitudinal_friction`.
    pub flange_longitudinal_friction: bool,
    /// Wheel and rail profiles (SIMPACK or CSV, as `wheel-rail` reads them): the
    /// contact geometry.
    pub wheel_profile: Option<PathBuf>,
    pub rail_profile: Option<PathBuf>,
    /// Where the profiles sit on the track (gauge, gauge-point depth, flange back,
    /// rail inclination), as in `wheel-rail`; the nominal radius is the site's
    /// rolling radius.
    pub track: TrackLayout,
    /// Seconds between checkpoints of a run in an output folder.
    pub checkpoint_every_s: f64,
    /// A band of wavelengths (m) fixed for the `band` estimator and the σ/2σ
    /// comparison (`None`: about the σ run's dominant wavelength).
    pub band_m: Option<(f64, f64)>,
    /// Start from a seeded broadband roughness (ISO 3095 limit − 3 dB, `--broadband
    /// SEED`) instead of a profile, so that the wavelength that grows is the model's.
    pub broadband_seed: Option<u64>,
}

impl Default for Request3d {
    /// The site's values, seed 1, the measured spread, the band estimator (about the
    /// final spectrum's peak).
    fn default() -> Self {
        Request3d {
            sets: None,
            bogie_passes_per_set: None,
            accelerated_wear_factor: None,
            seed: 1,
            sd_scale: 1.0,
            time_step_s: None,
            profile: None,
            wear_calibration: None,
            estimator: Estimator::BandEnergy,
            sleeper_passing: true,
            flange_longitudinal_friction: true,
            wheel_profile: None,
            rail_profile: None,
            track: TrackLayout::STANDARD,
            checkpoint_every_s: 30.0,
            band_m: None,
            broadband_seed: None,
        }
    }
}

/// Everything a Monte Carlo run needs, resolved from the request and the site.
#[derive(Debug, Clone)]
pub struct Run3d {
    pub site: Site,
    pub params: Sim3dParams,
    /// The contact geometry from the transverse profiles, if given.
    pub geometry: Option<ProfileGeometry>,
    pub initial: RailProfiles,
    pub mc: MonteCarlo,
    pub sd_scale: f64,
    /// The initial profile's description (messages, JSON `profile`).
    pub profile_source: String,
    pub estimator: Estimator,
    /// The band the estimator is read over, if fixed (`band` estimator).
    pub fixed: Option<Fixed>,
    pub checkpoint_every_s: f64,
}

fn request(message: impl Into<String>) -> Error {
    Error::Request(message.into())
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// The integration step must be in [1e-7, 1e-4] s, as the site key
/// `model_3d.time_step_s` (a step of 1e-300 s ran for hours and never reached the
/// end of a pass, where the cancel flag is checked).
fn time_step_ok(dt: f64) -> bool {
    positive(dt) && (1e-7..=1e-4).contains(&dt)
}

impl Request3d {
    /// The site's 3D parameters with this request's flange treatment, and the contact
    /// geometry from the transverse profiles if both are given.
    pub fn model_params(&self, site: &Site) -> Result<(Sim3dParams, Option<ProfileGeometry>)> {
        let mut params = Sim3dParams::from_raw(&site.raw)
            .map_err(|e| request(format!("{}: 3D model sections: {e}", site.source)))?;
        if !self.flange_longitudinal_friction {
            params.model.flange_longitudinal_friction = false;
        }
        let (Some(w), Some(r)) = (&self.wheel_profile, &self.rail_profile) else {
            return Ok((params, None));
        };
        let read = |p: &Path, kind: ProfileKind, what: &str| {
            read_measured_profile(p, kind)
                .map_err(|e| request(format!("cannot read {what} profile {}: {e}", p.display())))
        };
        let wheel = read(w, ProfileKind::Wheel, "wheel")?;
        let rail = read(r, ProfileKind::Rail, "rail")?;
        let layout = TrackLayout {
            nominal_radius_m: params.wheelset.rolling_radius,
            ..self.track
        };
        let on = |e: Error| {
            request(format!(
                "contact geometry of {} on {}: {e}",
                w.display(),
                r.display()
            ))
        };
        let g = profile_geometry(&wheel, &rail, &layout).map_err(on)?;
        Ok((params.with_profile_geometry(&g).map_err(on)?, Some(g)))
    }

    /// [`Self::model_params`] with the request's wear calibration (steady state,
    /// small amplitude).
    pub fn calibrated_params(&self, site: &Site) -> Result<(Sim3dParams, Option<ProfileGeometry>)> {
        let (mut params, geometry) = self.model_params(site)?;
        if let Some(c) = self.wear_calibration {
            if !positive(c) {
                return Err(request("--wear-calibration must be > 0"));
            }
            params.model.wear_calibration = c;
        }
        Ok((params, geometry))
    }

    /// [`Self::calibrated_params`] with the request's time step (small amplitude).
    pub fn small_amplitude_params(
        &self,
        site: &Site,
    ) -> Result<(Sim3dParams, Option<ProfileGeometry>)> {
        let (mut params, geometry) = self.calibrated_params(site)?;
        if let Some(dt) = self.time_step_s {
            if !time_step_ok(dt) {
                return Err(request("--dt-s must be in [1e-7, 1e-4] s"));
            }
            params.model.time_step = dt;
        }
        Ok((params, geometry))
    }

    /// The Monte Carlo run of this request on `site`: every option checked, the
    /// initial rails read (or seeded).
    pub fn prepare(&self, site: Site) -> Result<Run3d> {
        let (params, geometry) = self.model_params(&site)?;
        let m = &params.model;
        let mut mc = MonteCarlo {
            sets: self.sets.unwrap_or(m.sets),
            passes: self.bogie_passes_per_set.unwrap_or(m.bogie_passes_per_set),
            accel: self
                .accelerated_wear_factor
                .unwrap_or(m.accelerated_wear_factor),
            seed: self.seed,
            dt: self.time_step_s.unwrap_or(m.time_step),
            run_in: m.run_in,
            wear_calibration: self.wear_calibration.unwrap_or(m.wear_calibration),
            sleeper_passing: self.sleeper_passing,
        };
        if mc.sets == 0 || mc.passes < 2 {
            return Err(request("--sets must be ≥ 1 and --passes ≥ 2"));
        }
        if !(positive(mc.accel) && time_step_ok(mc.dt)) {
            return Err(request("--accel must be > 0 and --dt-s in [1e-7, 1e-4] s"));
        }
        if !positive(mc.wear_calibration) {
            return Err(request("--wear-calibration must be > 0"));
        }
        crate::control::check_sd_scale("--sd-scale", self.sd_scale)?;
        mc.dt = mc.dt.min(1e-4);
        spread_scaled(site.speed()?, self.sd_scale)
            .map_err(|e| request(format!("--sd-scale: {e}")))?;
        let fixed = self.fixed_band()?;
        if fixed.is_some() && self.estimator != Estimator::BandEnergy {
            return Err(request("--band-mm needs --estimator band (or --compare)"));
        }
        let length = loop_length_m(&params);
        let (initial, profile_source) = match self.broadband_seed {
            Some(seed) if self.profile.is_none() => broadband_rails(length, seed)?,
            Some(_) => return Err(request("--broadband and --profile exclude each other")),
            None => initial_rails(self.profile.as_deref(), length)?,
        };
        Ok(Run3d {
            site,
            params,
            geometry,
            initial,
            mc,
            sd_scale: self.sd_scale,
            profile_source,
            estimator: self.estimator,
            fixed,
            checkpoint_every_s: self.checkpoint_every_s,
        })
    }

    /// The user's band as a fixed place, checked: inside the growth band, lo < hi.
    pub fn fixed_band(&self) -> Result<Option<Fixed>> {
        let Some((lo, hi)) = self.band_m else {
            return Ok(None);
        };
        let (a, b) = DOMINANT_BAND_M;
        if !(lo.is_finite() && hi.is_finite() && a <= lo && lo < hi && hi <= b) {
            return Err(request(format!(
                "--band-mm {:.1},{:.1}: must be two wavelengths with {:.0} <= lo < hi <= {:.0} mm",
                lo * 1e3,
                hi * 1e3,
                a * 1e3,
                b * 1e3
            )));
        }
        Ok(Some(Fixed::Band(lo, hi)))
    }

    /// The paired runs of the σ/2σ comparison (`--compare`): this request at its
    /// spread and at twice it, the same seeds, profile and options, read with the
    /// band estimator (the comparison fixes the band itself, `compare::Comparison`).
    pub fn prepare_pair(&self, site: Site) -> Result<[Run3d; 2]> {
        let one = Request3d {
            estimator: Estimator::BandEnergy,
            ..self.clone()
        };
        self.fixed_band()?;
        crate::control::check_sd_scale("--sd-scale", self.sd_scale)?;
        if 2.0 * self.sd_scale > crate::control::SD_SCALE_MAX {
            return Err(Error::Request(format!(
                "--compare runs at twice --sd-scale: it must be at most {}",
                crate::control::SD_SCALE_MAX / 2.0
            )));
        }
        let two = Request3d {
            sd_scale: 2.0 * self.sd_scale,
            ..one.clone()
        };
        let first = one.prepare(site.clone())?;
        Ok([first, two.prepare(site)?])
    }
}

/// The initial rails: the profile's first `length_m` on the low rail and the same
/// section shifted by half its length on the high rail (no high-rail measurement;
/// [`rails_from_profile`]), and their description. `None`: the embedded example
/// profile (the seeded test profile if it were missing).
pub fn initial_rails(profile: Option<&Path>, length_m: f64) -> Result<(RailProfiles, String)> {
    let embedded = crate::field::examples::file(EXAMPLE_PROFILE);
    let read = |p: &Path, text: Option<&str>| {
        match text {
            Some(text) => read_profile_from(text.as_bytes(), p),
            None => read_profile(p),
        }
        .map_err(|e| request(format!("cannot read profile {}: {e}", p.display())))
    };
    let prof = match (profile, embedded) {
        (Some(p), _) => Some((p, read(p, None)?)),
        (None, Some(text)) => {
            let p = Path::new(EXAMPLE_PROFILE_NAME);
            Some((p, read(p, Some(text))?))
        }
        (None, None) => None,
    };
    let (rails, source) = match prof {
        Some((p, prof)) => {
            let n = ((length_m / prof.spacing_m).round() as usize).min(prof.heights_m.len());
            if (n as f64) * prof.spacing_m < 1.0 {
                return Err(request(format!(
                    "{}: profile shorter than 1 m",
                    p.display()
                )));
            }
            let source = format!(
                "{} (first {:.1} m, detrended, 20-500 mm)",
                p.display(),
                n as f64 * prof.spacing_m
            );
            (
                rails_from_profile(&prof, length_m, &p.display().to_string())?,
                source,
            )
        }
        None => (
            seeded_rails(length_m),
            format!("seeded test profile (seed {TEST_PROFILE_SEED}, rms 2 um)"),
        ),
    };
    if band_bins(rails.len(), rails.spacing, DOMINANT_BAND_M).is_empty() {
        return Err(request(format!(
            "{source}: no wavelength of the {:.0}-{:.0} mm growth band in {} samples at {} m spacing",
            DOMINANT_BAND_M.0 * 1e3,
            DOMINANT_BAND_M.1 * 1e3,
            rails.len(),
            rails.spacing
        )));
    }
    Ok((rails, source))
}

/// The files `simulate-3d` writes in its output folder (Monte Carlo and
/// small-amplitude), and its checkpoint.
pub fn outputs(dir: &Path) -> OwnedOutputs {
    OwnedOutputs {
        dir: dir.to_path_buf(),
        checkpoint: CHECKPOINT_FILE,
        owns: |name| {
            ["profile_final_set0.csv", "sets_3d.json"].contains(&name)
                || crate::io::is_figure_of(
                    &[
                        "fig10_spectrum_3d",
                        "fig11_growth_3d",
                        "fig12_frictional_power",
                        "small_amplitude_3d_vs_2d",
                        "fig16_3d_contact_impedance_ratio",
                        "fig14_linear_growth_sd_2sd",
                    ],
                    name,
                )
        },
        sub: &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(r: &Request3d) -> String {
        r.prepare(Site::case_study()).unwrap_err().to_string()
    }

    #[test]
    fn every_invalid_option_is_refused_naming_its_flag() {
        let base = Request3d::default();
        let cases: [(Request3d, &str); 6] = [
            (
                Request3d {
                    sets: Some(0),
                    ..base.clone()
                },
                "--sets",
            ),
            (
                Request3d {
                    bogie_passes_per_set: Some(1),
                    ..base.clone()
                },
                "--passes",
            ),
            (
                Request3d {
                    accelerated_wear_factor: Some(0.0),
                    ..base.clone()
                },
                "--accel",
            ),
            (
                Request3d {
                    time_step_s: Some(1e-3),
                    ..base.clone()
                },
                "--dt-s",
            ),
            (
                Request3d {
                    wear_calibration: Some(f64::NAN),
                    ..base.clone()
                },
                "--wear-calibration",
            ),
            (
                Request3d {
                    sd_scale: -1.0,
                    ..base.clone()
                },
                "--sd-scale",
            ),
        ];
        for (r, flag) in cases {
            let e = error_of(&r);
            assert!(e.contains(flag), "{flag}: {e}");
        }
        let missing = Request3d {
            profile: Some("/nonexistent/p.csv".into()),
            ..base.clone()
        };
        let e = error_of(&missing);
        assert!(
            e.starts_with("cannot read profile /nonexistent/p.csv"),
            "{e}"
        );
        let e = Request3d {
            time_step_s: Some(0.0),
            ..base.clone()
        }
        .small_amplitude_params(&Site::case_study())
        .unwrap_err()
        .to_string();
        assert!(e.contains("--dt-s"), "{e}");
    }

    #[test]
    fn the_site_values_fill_what_the_request_leaves_open() {
        let run = Request3d::default().prepare(Site::case_study()).unwrap();
        let m = &run.params.model;
        assert_eq!(
            (run.mc.sets, run.mc.passes, run.mc.accel, run.mc.dt),
            (
                m.sets,
                m.bogie_passes_per_set,
                m.accelerated_wear_factor,
                m.time_step
            )
        );
        // The default profile is the embedded example, cut to the whole number of
        // sleeper bays nearest the site's length (to one sample): the loop closes on a
        // whole bay, so no short bay at the seam (24 m would be 35.04 bays).
        assert!(
            run.profile_source.contains("(embedded)"),
            "{}",
            run.profile_source
        );
        let bay = run.params.curve.sleeper_spacing;
        let bays = run.initial.length() / bay;
        assert!(
            (bays - bays.round()).abs() * bay <= run.initial.spacing,
            "{bays}"
        );
        assert!((run.initial.length() - m.profile_length).abs() <= bay / 2.0);
        // The bay weight is then periodic with the loop: equal on either side of the
        // seam (to rounding of the positions).
        let veh = crate::sim3d::vehicle::Vehicle::new(&run.params, 15.0).unwrap();
        let l = run.initial.length();
        for x in [0.0, 0.1, 0.3427] {
            let (w0, w1) = (veh.vertical.weight(x), veh.vertical.weight(x + l));
            assert!((w0 - w1).abs() < 1e-9, "{x}: {w0} {w1}");
        }
        let off = Request3d {
            flange_longitudinal_friction: false,
            ..Request3d::default()
        };
        let (p, g) = off.model_params(&Site::case_study()).unwrap();
        assert!(!p.model.flange_longitudinal_friction && g.is_none());
    }

    #[test]
    fn estimator_names_round_trip() {
        use crate::named::Named;
        for name in Estimator::NAMES {
            assert_eq!(name.parse::<Estimator>().unwrap().name(), *name);
        }
    }
}
