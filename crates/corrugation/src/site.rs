//! The site file (TOML), exactly as in the interface contract of DESIGN.md.
//!
//! Parsing rejects unknown keys (typos must not pass silently); validation turns the
//! raw values into typed, SI models and names the offending key on error
//! (`speed.sd_kmh`, `model.modes[0].damping_ratio`, …).

use crate::error::{require_in_range, require_positive, short, Error, Result};
use crate::field::InitialRoughness;
use crate::growth::{GrowthModel, Mode};
use crate::io::DataRoot;
use crate::speed::{Empirical, SpeedDistribution, MAX_MIXTURE_DEPTH};
use crate::units::kmh_to_ms;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub mod keyed_json;
pub mod params_3d;
pub mod sections_3d;

/// The embedded case-study site (Table 1, Section 3 of the paper).
pub const CASE_STUDY_SITE_TOML: &str = include_str!("../data/case_study_site.toml");

/// Plausible pass speeds (km/h), shared with the speed-log reader.
pub use crate::units::SPEED_RANGE_KMH;
/// Plausible `sd_kmh` (km/h): a spread wider than any speed is a unit error.
pub const SD_RANGE_KMH: (f64, f64) = (1e-6, 500.0);
/// Plausible `min_kmh` of a uniform distribution (km/h; may be ≤ 0: truncated).
pub const MIN_SPEED_RANGE_KMH: (f64, f64) = (-1000.0, 1000.0);
/// Plausible `natural_frequency_rad_s` (rad/s): 0.0016 Hz to 160 kHz.
pub const NATURAL_FREQUENCY_RANGE_RAD_S: (f64, f64) = (1e-2, 1e6);
/// Plausible `traffic.wheelset_passes_per_year`.
pub const PASSES_PER_YEAR_RANGE: (f64, f64) = (1.0, 1e9);
/// Plausible mixture `weight` (relative; normalised to sum to one).
pub const WEIGHT_RANGE: (f64, f64) = (1e-12, 1e12);

/// Raw `[speed]` table (also used for mixture components).
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawSpeed {
    pub distribution: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sd_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub components: Option<Vec<RawSpeed>>,
}

/// Raw `[traffic]` table.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawTraffic {
    pub wheelset_passes_per_year: f64,
}

/// Raw `[[model.modes]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawMode {
    pub kc: f64,
    pub natural_frequency_rad_s: f64,
    pub damping_ratio: f64,
}

/// Raw `[model]` table (Table 1).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawModel {
    pub kb: f64,
    pub modes: Vec<RawMode>,
}

/// Raw `initial_roughness`: `"cnossos-average"` or a level such as `-2.5`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(
    untagged,
    expecting = "`initial_roughness` as a spectrum's name (a string) or a level in dB re 1 um (a number)"
)]
pub enum RawRoughness {
    LevelDb(f64),
    Name(String),
}

impl RawRoughness {
    /// The typed start; the error names `initial_roughness`.
    pub fn validate(&self) -> Result<InitialRoughness> {
        match self {
            RawRoughness::LevelDb(l) => InitialRoughness::level(*l),
            RawRoughness::Name(n) => n.parse(),
        }
    }
}

/// The site file as written.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawSite {
    #[serde(default)]
    pub name: String,
    /// Roughness after grinding: a standard spectrum's name or a level in dB re 1 µm
    /// (the start of `control`, `plan` and `screen` without a measured amplitude).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_roughness: Option<RawRoughness>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub traffic: Option<RawTraffic>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<RawSpeed>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<RawModel>,
    /// Sections of the 3D model (`simulate-3d`), see [`sections_3d`]; [`params_3d`] makes them typed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curve: Option<sections_3d::RawCurve>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheelset: Option<sections_3d::RawWheelset>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suspension: Option<sections_3d::RawSuspension>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_modes: Option<sections_3d::RawRailModes>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_3d: Option<sections_3d::RawModel3d>,
}

/// A parsed and validated site.
#[derive(Debug, Clone)]
pub struct Site {
    pub name: String,
    /// Where the site came from (file path or "embedded case study").
    pub source: String,
    pub raw: RawSite,
    pub wheelset_passes_per_year: Option<f64>,
    pub speed: Option<SpeedDistribution>,
    pub model: Option<GrowthModel>,
    /// `initial_roughness`, if the file gives it.
    pub initial_roughness: Option<InitialRoughness>,
    /// Things the user should know that are not errors (e.g. renormalised mixture
    /// weights); the CLI prints them on stderr.
    pub notes: Vec<String>,
}

impl Site {
    /// The embedded case-study site.
    pub fn case_study() -> Self {
        Self::from_toml_str(
            CASE_STUDY_SITE_TOML,
            "embedded case-study site",
            Path::new("."),
        )
        .expect("the embedded site is valid (tested)")
    }

    /// Reads and validates a site file.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_file_in(path, &DataRoot::unconfined())
    }

    /// [`Site::from_file`] with every file the site names confined to `root`.
    pub fn from_file_in(path: &Path, root: &DataRoot) -> Result<Self> {
        Self::from_text_in(&crate::io::read_text(path)?, path, root)
    }

    /// A site from the `text` of the file at `path` (already read): what
    /// [`Site::from_file_in`] gives for that file, without reading it again. A file
    /// with nothing but blank and comment lines is an error: read as a site it would
    /// silently be one without speeds, model or traffic.
    pub fn from_text_in(text: &str, path: &Path, root: &DataRoot) -> Result<Self> {
        let base = path.parent().unwrap_or(Path::new("."));
        let source = path.display().to_string();
        let blank = text
            .lines()
            .all(|l| l.trim().is_empty() || l.trim_start().starts_with('#'));
        if blank {
            return Err(Error::Parse {
                file: source,
                message: "empty site file (no [speed], [model], [traffic] or 3D section)".into(),
            });
        }
        Self::from_raw_in(parse_raw(text, &source)?, &source, base, root)
    }

    /// Parses `text`; `source` names it in errors, `base` resolves relative paths.
    pub fn from_toml_str(text: &str, source: &str, base: &Path) -> Result<Self> {
        Self::from_raw(parse_raw(text, source)?, source, base)
    }

    /// Validates a raw site.
    pub fn from_raw(raw: RawSite, source: &str, base: &Path) -> Result<Self> {
        Self::from_raw_in(raw, source, base, &DataRoot::unconfined())
    }

    /// Validates a raw site, resolving the files it names under `root`.
    pub fn from_raw_in(raw: RawSite, source: &str, base: &Path, root: &DataRoot) -> Result<Self> {
        let in_file = |e: Error| match e {
            Error::InvalidParameter { key, message } => Error::Parse {
                file: source.to_string(),
                message: format!("invalid `{key}`: {message}"),
            },
            other => other,
        };
        let wheelset_passes_per_year = match &raw.traffic {
            Some(t) => Some(
                require_in_range(
                    "traffic.wheelset_passes_per_year",
                    t.wheelset_passes_per_year,
                    PASSES_PER_YEAR_RANGE.0,
                    PASSES_PER_YEAR_RANGE.1,
                )
                .map_err(in_file)?,
            ),
            None => None,
        };
        let mut notes = Vec::new();
        let speed = match &raw.speed {
            Some(s) => {
                if s.weight.is_some() {
                    return Err(in_file(Error::param(
                        "speed.weight",
                        "only a mixture component has a weight",
                    )));
                }
                let mut ctx = SpeedContext {
                    base,
                    root,
                    source,
                    notes: &mut notes,
                };
                Some(speed_in(s, "speed", 0, &mut ctx).map_err(in_file)?)
            }
            None => None,
        };
        let model = match &raw.model {
            Some(m) => Some(model_from_raw(m).map_err(in_file)?),
            None => None,
        };
        params_3d::validate_sections(&raw).map_err(in_file)?;
        let initial_roughness = match &raw.initial_roughness {
            Some(r) => Some(r.validate().map_err(in_file)?),
            None => None,
        };
        Ok(Site {
            initial_roughness,
            name: raw.name.clone(),
            source: source.to_string(),
            raw,
            wheelset_passes_per_year,
            speed,
            model,
            notes,
        })
    }

    /// The pass-speed distribution, or an error naming the missing section.
    pub fn speed(&self) -> Result<&SpeedDistribution> {
        self.speed.as_ref().ok_or_else(|| self.missing("[speed]"))
    }

    /// The 2D growth model, or an error naming the missing section.
    pub fn model(&self) -> Result<&GrowthModel> {
        self.model.as_ref().ok_or_else(|| self.missing("[model]"))
    }

    /// Annual traffic, or an error naming the missing key.
    pub fn passes_per_year(&self) -> Result<f64> {
        self.wheelset_passes_per_year
            .ok_or_else(|| self.missing("traffic.wheelset_passes_per_year"))
    }

    fn missing(&self, what: &str) -> Error {
        Error::Parse {
            file: self.source.clone(),
            message: format!("missing {what}"),
        }
    }

    /// The site as TOML (for `--write-site`).
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(&self.raw)
            .map(|t| crate::format::tidy_toml_floats(&t))
            .map_err(|e| Error::Numerical(e.to_string()))
    }
}

/// The raw site of TOML `text`; errors name `source` and the line.
fn parse_raw(text: &str, source: &str) -> Result<RawSite> {
    toml::from_str(text).map_err(|e| {
        let err = crate::io::toml_error(source, text, &e);
        if e.message().contains("recursion") {
            match err {
                Error::Data {
                    file,
                    line,
                    message,
                } => Error::Data {
                    file,
                    line,
                    message: format!(
                        "{message} (mixtures may nest at most {MAX_MIXTURE_DEPTH} levels)"
                    ),
                },
                Error::Parse { file, message } => Error::Parse {
                    file,
                    message: format!(
                        "{message} (mixtures may nest at most {MAX_MIXTURE_DEPTH} levels)"
                    ),
                },
                other => other,
            }
        } else {
            err
        }
    })
}

fn model_from_raw(m: &RawModel) -> Result<GrowthModel> {
    let modes = m
        .modes
        .iter()
        .enumerate()
        .map(|(i, r)| {
            require_in_range(
                &format!("model.modes[{i}].natural_frequency_rad_s"),
                r.natural_frequency_rad_s,
                NATURAL_FREQUENCY_RANGE_RAD_S.0,
                NATURAL_FREQUENCY_RANGE_RAD_S.1,
            )?;
            Mode::new(i, r.kc, r.natural_frequency_rad_s, r.damping_ratio)
        })
        .collect::<Result<Vec<_>>>()?;
    GrowthModel::new(m.kb, modes)
}

/// What the validation of a speed table needs besides the table.
struct SpeedContext<'a> {
    /// Folder of the site file (relative file names).
    base: &'a Path,
    root: &'a DataRoot,
    /// The site file, for errors.
    source: &'a str,
    notes: &'a mut Vec<String>,
}

/// Checks `v` against a plausibility range, naming `key`.
fn plausible(key: &str, v: f64, (lo, hi): (f64, f64)) -> Result<f64> {
    crate::error::require_finite(key, v)?;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(Error::param(
            key,
            format!(
                "{} is outside the plausible range [{}, {}]",
                short(v),
                short(lo),
                short(hi)
            ),
        ))
    }
}

/// Keys each distribution takes, besides `distribution` (and `weight` in a mixture).
fn allowed_keys(distribution: &str) -> Option<&'static [&'static str]> {
    Some(match distribution {
        "normal" => &["mean_kmh", "sd_kmh"],
        "uniform" => &["min_kmh", "max_kmh"],
        "constant" => &["speed_kmh"],
        "empirical" => &["file"],
        "mixture" => &["components"],
        _ => return None,
    })
}

/// Validates a raw speed table at `key` (e.g. `speed.components[1]`).
pub fn speed_from_raw(s: &RawSpeed, key: &str, base: &Path) -> Result<SpeedDistribution> {
    let mut notes = Vec::new();
    let mut ctx = SpeedContext {
        base,
        root: &DataRoot::unconfined(),
        source: "site file",
        notes: &mut notes,
    };
    speed_in(s, key, 0, &mut ctx)
}

/// [`speed_from_raw`] at mixture nesting `depth`.
fn speed_in(
    s: &RawSpeed,
    key: &str,
    depth: usize,
    ctx: &mut SpeedContext,
) -> Result<SpeedDistribution> {
    let allowed = allowed_keys(&s.distribution).ok_or_else(|| {
        Error::param(
            format!("{key}.distribution"),
            format!(
                "unknown distribution \"{}\" (normal | uniform | constant | mixture | empirical)",
                s.distribution
            ),
        )
    })?;
    let present = [
        ("mean_kmh", s.mean_kmh.is_some()),
        ("sd_kmh", s.sd_kmh.is_some()),
        ("min_kmh", s.min_kmh.is_some()),
        ("max_kmh", s.max_kmh.is_some()),
        ("speed_kmh", s.speed_kmh.is_some()),
        ("file", s.file.is_some()),
        ("components", s.components.is_some()),
    ];
    for (name, is_set) in present {
        if is_set && !allowed.contains(&name) {
            return Err(Error::param(
                format!("{key}.{name}"),
                format!("not used by distribution = \"{}\"", s.distribution),
            ));
        }
    }
    let need = |name: &str, v: Option<f64>| -> Result<f64> {
        let k = format!("{key}.{name}");
        let v = v.ok_or_else(|| Error::param(&k, "missing"))?;
        crate::error::require_finite(&k, v)
    };
    let rename = |e: Error, k: String| match e {
        Error::InvalidParameter { message, .. } => Error::param(k, message),
        other => other,
    };
    match s.distribution.as_str() {
        "normal" => {
            let mean = need("mean_kmh", s.mean_kmh)?;
            let sd = need("sd_kmh", s.sd_kmh)?;
            require_positive(&format!("{key}.sd_kmh"), sd)?;
            require_positive(&format!("{key}.mean_kmh"), mean)?;
            plausible(&format!("{key}.sd_kmh"), sd, SD_RANGE_KMH)?;
            plausible(&format!("{key}.mean_kmh"), mean, SPEED_RANGE_KMH)?;
            SpeedDistribution::normal(kmh_to_ms(mean), kmh_to_ms(sd))
                .map_err(|e| rename(e, format!("{key}.mean_kmh")))
        }
        "uniform" => {
            let min = need("min_kmh", s.min_kmh)?;
            let max = need("max_kmh", s.max_kmh)?;
            if min >= max {
                return Err(Error::param(
                    format!("{key}.min_kmh"),
                    format!("min_kmh {min} must be < max_kmh {max}"),
                ));
            }
            require_positive(&format!("{key}.max_kmh"), max)?;
            plausible(&format!("{key}.max_kmh"), max, SPEED_RANGE_KMH)?;
            plausible(&format!("{key}.min_kmh"), min, MIN_SPEED_RANGE_KMH)?;
            SpeedDistribution::uniform(kmh_to_ms(min), kmh_to_ms(max))
        }
        "constant" => {
            let v = need("speed_kmh", s.speed_kmh)?;
            require_positive(&format!("{key}.speed_kmh"), v)?;
            plausible(&format!("{key}.speed_kmh"), v, SPEED_RANGE_KMH)?;
            SpeedDistribution::constant(kmh_to_ms(v))
        }
        "empirical" => {
            let file = s
                .file
                .as_ref()
                .ok_or_else(|| Error::param(format!("{key}.file"), "missing"))?;
            let path: PathBuf =
                ctx.root
                    .resolve(file, ctx.base, ctx.source, &format!("{key}.file"))?;
            let speeds = crate::io::read_speed_log(&path)?;
            let ms: Vec<f64> = speeds.iter().map(|&v| kmh_to_ms(v)).collect();
            Ok(SpeedDistribution::Empirical(Empirical::from_speeds(&ms)?))
        }
        "mixture" => {
            let comps = s
                .components
                .as_ref()
                .ok_or_else(|| Error::param(format!("{key}.components"), "missing"))?;
            if comps.is_empty() {
                return Err(Error::param(
                    format!("{key}.components"),
                    "needs at least one component",
                ));
            }
            if depth >= MAX_MIXTURE_DEPTH {
                return Err(Error::param(
                    format!("{key}.components"),
                    format!("mixtures may nest at most {MAX_MIXTURE_DEPTH} levels"),
                ));
            }
            let mut parts = Vec::with_capacity(comps.len());
            for (i, c) in comps.iter().enumerate() {
                let ck = format!("{key}.components[{i}]");
                let w = c
                    .weight
                    .ok_or_else(|| Error::param(format!("{ck}.weight"), "missing"))?;
                require_positive(&format!("{ck}.weight"), w)?;
                plausible(&format!("{ck}.weight"), w, WEIGHT_RANGE)?;
                parts.push((w, speed_in(c, &ck, depth + 1, ctx)?));
            }
            let total: f64 = parts.iter().map(|(w, _)| w).sum();
            // Weights written as fractions that sum to one within rounding of the
            // decimal text (1e-9) are not worth a note.
            if (total - 1.0).abs() > 1e-9 {
                ctx.notes.push(format!(
                    "{}: the weights of `{key}.components` sum to {}; normalised to sum to 1",
                    ctx.source,
                    short(total)
                ));
            }
            SpeedDistribution::mixture(parts)
        }
        _ => unreachable!("checked by allowed_keys"),
    }
}

impl RawSite {
    /// The site as written to a file in `to_dir`: every relative data path (an
    /// empirical speed log's `file`), read so far from `from_dir`, rewritten to name
    /// the same file from `to_dir` (absolute when no relative path exists).
    pub fn relocated(&self, from_dir: &Path, to_dir: &Path) -> RawSite {
        let mut raw = self.clone();
        if let Some(speed) = raw.speed.as_mut() {
            relocate_speed(speed, from_dir, to_dir);
        }
        raw
    }
}

fn relocate_speed(s: &mut RawSpeed, from_dir: &Path, to_dir: &Path) {
    if let Some(file) = s.file.as_mut() {
        if Path::new(file.as_str()).is_relative() {
            let target = absolute(&from_dir.join(file.as_str()));
            *file = relative_path(&target, &absolute(to_dir))
                .unwrap_or(target)
                .to_string_lossy()
                .into_owned();
        }
    }
    for c in s.components.iter_mut().flatten() {
        relocate_speed(c, from_dir, to_dir);
    }
}

/// `p` absolute and without `.`/`..` where the file system can say (canonical), or
/// joined to the working directory otherwise.
fn absolute(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| {
        std::env::current_dir()
            .map(|d| d.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    })
}

/// The path of `target` seen from the folder `from` (both absolute), `None` when they
/// share no root (another drive).
fn relative_path(target: &Path, from: &Path) -> Option<PathBuf> {
    use std::path::Component;
    let t: Vec<Component> = target.components().collect();
    let f: Vec<Component> = from.components().collect();
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return None;
    }
    let mut rel = PathBuf::new();
    for _ in common..f.len() {
        rel.push("..");
    }
    for c in &t[common..] {
        rel.push(c);
    }
    Some(rel)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Site> {
        Site::from_toml_str(text, "test.toml", Path::new("."))
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn embedded_site_is_table1() {
        let s = Site::case_study();
        let m = s.model().unwrap();
        assert_eq!(m.kb, 2.4e-6);
        assert_eq!(m.modes.len(), 1);
        assert!((s.speed().unwrap().mean() * 3.6 - 54.7).abs() < 1e-9);
    }

    #[test]
    fn unknown_key_is_named() {
        let e = err("[speed]\ndistribution = \"normal\"\nmean_kmh = 50\nsdkmh = 4\n");
        assert!(e.contains("sdkmh"), "{e}");
        let e = err("[traffic]\nwheelset_passes_per_yer = 5\n");
        assert!(e.contains("wheelset_passes_per_yer"), "{e}");
    }

    #[test]
    fn invalid_values_name_their_key() {
        let cases = [
            ("[speed]\ndistribution = \"normal\"\nmean_kmh = 50\nsd_kmh = 0\n", "speed.sd_kmh"),
            ("[speed]\ndistribution = \"normal\"\nmean_kmh = 50\nsd_kmh = nan\n", "speed.sd_kmh"),
            ("[speed]\ndistribution = \"normal\"\nmean_kmh = 50\n", "speed.sd_kmh"),
            ("[speed]\ndistribution = \"uniform\"\nmin_kmh = 60\nmax_kmh = 50\n", "speed.min_kmh"),
            ("[speed]\ndistribution = \"uniform\"\nmin_kmh = 40\nmax_kmh = 50\nsd_kmh = 3\n", "speed.sd_kmh"),
            ("[speed]\ndistribution = \"gamma\"\n", "speed.distribution"),
            (
                "[speed]\ndistribution = \"mixture\"\n[[speed.components]]\nweight = 0\ndistribution = \"constant\"\nspeed_kmh = 50\n",
                "speed.components[0].weight",
            ),
            ("[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\nnatural_frequency_rad_s = -850\ndamping_ratio = 0.014\n", "model.modes[0].natural_frequency_rad_s"),
            ("[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\nnatural_frequency_rad_s = 850\ndamping_ratio = 0\n", "model.modes[0].damping_ratio"),
            ("[model]\nkb = -1\n[[model.modes]]\nkc = 0.785\nnatural_frequency_rad_s = 850\ndamping_ratio = 0.01\n", "model.kb"),
            ("[model]\nkb = 1e-6\n[[model.modes]]\nkc = inf\nnatural_frequency_rad_s = 850\ndamping_ratio = 0.01\n", "model.modes[0].kc"),
            ("[traffic]\nwheelset_passes_per_year = -3\n", "traffic.wheelset_passes_per_year"),
            ("[model]\nkb = 1e-6\n", "modes"),
        ];
        for (text, key) in cases {
            let e = err(text);
            assert!(
                e.contains(key) && e.contains("test.toml"),
                "expected `{key}` in: {e}"
            );
        }
    }

    /// `initial_roughness`: a spectrum's name or a level (integer or float); a bad
    /// name, a non-finite or implausible level, or a wrong type is an error naming
    /// the key and the file.
    #[test]
    fn initial_roughness_key() {
        use crate::field::StandardSpectrum;
        let s = parse("initial_roughness = \"cnossos-average\"\n").unwrap();
        assert_eq!(
            s.initial_roughness,
            Some(InitialRoughness::Spectrum(StandardSpectrum::CnossosAverage))
        );
        let s = parse("initial_roughness = 3\n").unwrap();
        assert_eq!(s.initial_roughness, Some(InitialRoughness::LevelDb(3.0)));
        let s = parse("initial_roughness = -2.5\n").unwrap();
        assert_eq!(s.initial_roughness, Some(InitialRoughness::LevelDb(-2.5)));
        assert_eq!(parse("name = \"x\"\n").unwrap().initial_roughness, None);
        for bad in ["\"cnossos\"", "nan", "inf", "1e9", "\"-70 dB\"", "true"] {
            let e = err(&format!("initial_roughness = {bad}\n"));
            assert!(
                e.contains("initial_roughness") && e.contains("test.toml"),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn nested_mixture_parses() {
        let s = parse(
            "[speed]\ndistribution = \"mixture\"\n\
             [[speed.components]]\nweight = 1\ndistribution = \"constant\"\nspeed_kmh = 36\n\
             [[speed.components]]\nweight = 1\ndistribution = \"mixture\"\n\
             [[speed.components.components]]\nweight = 2\ndistribution = \"uniform\"\nmin_kmh = 36\nmax_kmh = 72\n",
        )
        .unwrap();
        // 0.5·10 m/s + 0.5·15 m/s
        assert!((s.speed().unwrap().mean() - 12.5).abs() < 1e-9);
    }

    #[test]
    fn missing_section_is_named() {
        let s = parse("name = \"x\"\n").unwrap();
        assert!(s.model().unwrap_err().to_string().contains("[model]"));
    }

    /// A relative `file` (nested in a mixture) names the same file after relocation:
    /// `a/speeds.csv` read from `a/` is `../a/speeds.csv` from `b/`.
    #[test]
    fn relocated_paths_name_the_same_file() {
        let root = std::env::temp_dir().join(format!("corr-relocate-{}", std::process::id()));
        let (a, b) = (root.join("a"), root.join("b"));
        std::fs::create_dir_all(&a).unwrap();
        std::fs::create_dir_all(&b).unwrap();
        std::fs::write(a.join("speeds.csv"), "speed_kmh\n50\n55\n60\n52\n").unwrap();
        let raw: RawSite = toml::from_str(
            "[speed]\ndistribution = \"mixture\"\n[[speed.components]]\nweight = 1.0\n\
             distribution = \"empirical\"\nfile = \"speeds.csv\"\n",
        )
        .unwrap();
        let moved = raw.relocated(&a, &b);
        let file = moved.speed.as_ref().unwrap().components.as_ref().unwrap()[0]
            .file
            .clone()
            .unwrap();
        assert_eq!(Path::new(&file), Path::new("../a/speeds.csv"));
        assert!(Site::from_raw(moved, "t", &b).is_ok());
        std::fs::remove_dir_all(&root).unwrap();
    }
}
