//! Named track and vehicle types: the parameter sets a network row refers to with
//! `track_type` and `vehicle_type`, from which the physically based site model is
//! built (`physical`).
//!
//! A track type holds the track geometry and the four rail modal sets (the
//! `[rail_modes]` of a site file); a vehicle type holds the wheelset, the suspension
//! and the contact/wear settings of the 3D model (`[wheelset]`, `[suspension]`,
//! `[model_3d]`). The types `appendix_b` (track and vehicle) are shipped with the
//! library; users add their own as `track/<name>.toml` and `vehicle/<name>.toml` in a
//! types folder, which take precedence over shipped types of the same name.

use crate::error::{Error, Result};
use crate::field::InitialRoughness;
use crate::sim3d::params::{RawCurve, RawModel3d, RawRailModes, RawSuspension, RawWheelset};
use crate::site::{RawRoughness, RawSite};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The shipped track type `appendix_b` (the case-study track).
pub const APPENDIX_B_TRACK_TOML: &str = include_str!("../../data/types/track/appendix_b.toml");
/// The shipped vehicle type `appendix_b` (the case-study bogie).
pub const APPENDIX_B_VEHICLE_TOML: &str = include_str!("../../data/types/vehicle/appendix_b.toml");

/// `[track]` of a track type: the curve's geometry apart from radius and cant.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawTrackGeometry {
    pub track_gauge_m: f64,
    pub sleeper_spacing_m: f64,
    #[serde(default)]
    pub contact_spacing_m: Option<f64>,
    #[serde(default)]
    pub rail_crown_radius_m: Option<f64>,
}

/// A track type file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackType {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Roughness after grinding on this track (a standard spectrum's name or a level
    /// in dB re 1 µm): the start of sites of this type that set none themselves.
    #[serde(default)]
    pub initial_roughness: Option<RawRoughness>,
    pub track: RawTrackGeometry,
    pub rail_modes: RawRailModes,
}

/// A vehicle type file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VehicleType {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub wheelset: RawWheelset,
    pub suspension: RawSuspension,
    pub model_3d: RawModel3d,
}

/// The track and vehicle types known to a screening run.
#[derive(Debug, Clone, Default)]
pub struct Catalog {
    pub tracks: BTreeMap<String, TrackType>,
    pub vehicles: BTreeMap<String, VehicleType>,
    /// What the user should know (a user type replacing a shipped one).
    pub notes: Vec<String>,
}

fn parse<T: for<'de> Deserialize<'de>>(text: &str, source: &str) -> Result<T> {
    // One line naming the file and the line (the parser's own text is 5-6 lines).
    toml::from_str(text).map_err(|e| crate::io::toml_error(source, text, &e))
}

impl Catalog {
    /// The shipped types only.
    pub fn shipped() -> Self {
        let track: TrackType = parse(APPENDIX_B_TRACK_TOML, "shipped track type appendix_b")
            .expect("the shipped track type is valid (tested)");
        let vehicle: VehicleType =
            parse(APPENDIX_B_VEHICLE_TOML, "shipped vehicle type appendix_b")
                .expect("the shipped vehicle type is valid (tested)");
        let mut c = Catalog::default();
        c.tracks.insert(track.name.clone(), track);
        c.vehicles.insert(vehicle.name.clone(), vehicle);
        c
    }

    /// The shipped types plus those of `dir` (`track/*.toml`, `vehicle/*.toml`); a
    /// user type replaces a shipped one of the same name. Each file's `name` must
    /// equal its file stem, so that a row's `track_type` finds the file it names.
    pub fn with_folder(dir: &Path) -> Result<Self> {
        if !dir.is_dir() {
            return Err(Error::param(
                "--types",
                format!(
                    "{} is not a folder (track/NAME.toml, vehicle/NAME.toml)",
                    dir.display()
                ),
            ));
        }
        let mut c = Self::shipped();
        let shipped = Self::shipped();
        for (kind, sub) in [
            ("track", dir.join("track")),
            ("vehicle", dir.join("vehicle")),
        ] {
            for path in toml_files(&sub)? {
                let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
                let source = path.display().to_string();
                let stem = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().to_string())
                    .unwrap_or_default();
                let name = if kind == "track" {
                    let t: TrackType = parse(&text, &source)?;
                    if let Some(r) = &t.initial_roughness {
                        r.validate().map_err(|e| Error::Parse {
                            file: source.clone(),
                            message: e.to_string(),
                        })?;
                    }
                    let name = t.name.clone();
                    c.tracks.insert(name.clone(), t);
                    name
                } else {
                    let v: VehicleType = parse(&text, &source)?;
                    let name = v.name.clone();
                    c.vehicles.insert(name.clone(), v);
                    name
                };
                let replaced = if kind == "track" {
                    shipped.tracks.contains_key(&name)
                } else {
                    shipped.vehicles.contains_key(&name)
                };
                if replaced {
                    c.notes.push(format!(
                        "{source}: the user {kind} type \"{name}\" replaces the shipped one"
                    ));
                }
                if name != stem {
                    return Err(Error::Parse {
                        file: source,
                        message: format!("name = \"{name}\" must equal the file name \"{stem}\""),
                    });
                }
            }
        }
        Ok(c)
    }

    /// An error unless both types are known.
    pub fn check_names(&self, track_type: &str, vehicle_type: &str) -> Result<()> {
        self.types(track_type, vehicle_type).map(|_| ())
    }

    fn types(&self, track_type: &str, vehicle_type: &str) -> Result<(&TrackType, &VehicleType)> {
        let track = self.tracks.get(track_type).ok_or_else(|| {
            Error::param(
                "track_type",
                format!(
                    "unknown track type \"{track_type}\" (known: {})",
                    names(&self.tracks)
                ),
            )
        })?;
        let vehicle = self.vehicles.get(vehicle_type).ok_or_else(|| {
            Error::param(
                "vehicle_type",
                format!(
                    "unknown vehicle type \"{vehicle_type}\" (known: {})",
                    names(&self.vehicles)
                ),
            )
        })?;
        Ok((track, vehicle))
    }

    /// The track type's `initial_roughness`, if it gives one (checked when read).
    pub fn track_roughness(&self, track_type: &str) -> Result<Option<InitialRoughness>> {
        match self
            .tracks
            .get(track_type)
            .and_then(|t| t.initial_roughness.as_ref())
        {
            Some(r) => r.validate().map(Some),
            None => Ok(None),
        }
    }

    /// The 3D sections of a site on curve `radius_m`, `cant_mm` with the named types.
    pub fn physical_site(
        &self,
        track_type: &str,
        vehicle_type: &str,
        radius_m: f64,
        cant_mm: f64,
    ) -> Result<RawSite> {
        let (track, vehicle) = self.types(track_type, vehicle_type)?;
        let g = &track.track;
        Ok(RawSite {
            curve: Some(RawCurve {
                curve_radius_m: radius_m,
                cant_mm,
                track_gauge_m: g.track_gauge_m,
                sleeper_spacing_m: g.sleeper_spacing_m,
                contact_spacing_m: g.contact_spacing_m,
                rail_crown_radius_m: g.rail_crown_radius_m,
            }),
            wheelset: Some(vehicle.wheelset.clone()),
            suspension: Some(vehicle.suspension.clone()),
            rail_modes: Some(track.rail_modes.clone()),
            model_3d: Some(vehicle.model_3d.clone()),
            ..RawSite::default()
        })
    }
}

fn names<T>(m: &BTreeMap<String, T>) -> String {
    m.keys().cloned().collect::<Vec<_>>().join(", ")
}

/// `*.toml` files of `dir`, sorted (none if the folder does not exist).
fn toml_files(dir: &Path) -> Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::site::Site;

    /// The shipped `appendix_b` types are the embedded case-study site's sections, so
    /// that the screening of the case-study curve uses the same model as
    /// `simulate-3d` (a drift between the two files fails here).
    /// A TOML error of a type file is one line naming the file and the line (the
    /// parser's own text runs over 5-6 lines with an excerpt).
    #[test]
    fn a_toml_error_names_the_file_and_line() {
        let e = parse::<TrackType>("[track]\ntrack_gauge_m = = 1\n", "types/track/t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("types/track/t.toml:2"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }

    #[test]
    fn shipped_types_are_the_case_study_sections() {
        let site = Site::case_study().raw;
        let c = Catalog::shipped();
        let curve = site.curve.as_ref().unwrap();
        let raw = c
            .physical_site(
                "appendix_b",
                "appendix_b",
                curve.curve_radius_m,
                curve.cant_mm,
            )
            .unwrap();
        assert_eq!(raw.curve, site.curve);
        assert_eq!(raw.wheelset, site.wheelset);
        assert_eq!(raw.suspension, site.suspension);
        assert_eq!(raw.rail_modes, site.rail_modes);
        assert_eq!(raw.model_3d, site.model_3d);
    }

    #[test]
    fn unknown_types_are_named_with_the_known_ones() {
        let c = Catalog::shipped();
        let e = c
            .physical_site("slab", "appendix_b", 300.0, 50.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("slab") && e.contains("appendix_b"), "{e}");
        let e = c
            .physical_site("appendix_b", "tram", 300.0, 50.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("tram") && e.contains("vehicle_type"), "{e}");
    }

    #[test]
    fn user_types_load_and_must_match_their_file_name() {
        let dir = std::env::temp_dir().join(format!("corr-catalog-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("track")).unwrap();
        let stiff = APPENDIX_B_TRACK_TOML.replace("name = \"appendix_b\"", "name = \"stiff\"");
        std::fs::write(dir.join("track/stiff.toml"), &stiff).unwrap();
        let c = Catalog::with_folder(&dir).unwrap();
        assert!(c.tracks.contains_key("stiff") && c.tracks.contains_key("appendix_b"));
        std::fs::write(dir.join("track/other.toml"), &stiff).unwrap();
        let e = Catalog::with_folder(&dir).unwrap_err().to_string();
        assert!(e.contains("other.toml") && e.contains("stiff"), "{e}");
        std::fs::write(dir.join("track/other.toml"), "name = \"other\"\n[track]\n").unwrap();
        let e = Catalog::with_folder(&dir).unwrap_err().to_string();
        assert!(e.contains("other.toml"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
