//! What the EN 15610 processing did to each profile of a `field` campaign, for the
//! text report and the JSON: the spikes removed (§7.2) and the runs the curvature
//! processing raised (§7.3), where (sample indices and positions along the rail),
//! and the standard's method A band levels beside the tool's own third-octave levels
//! of the same (processed) record, band by band.

use super::analysis::ProcessedProfile;
use super::en15610::{Change, En15610Result};
use super::third_octave::band_index_of;
use crate::error::short;
use crate::text::Text;
use serde_json::{json, Value};

/// Runs listed by position in the text report (the JSON lists all).
const TEXT_RUNS: usize = 8;

/// One band: the standard's level, the tool's (if it resolves the band) and
/// standard − tool (dB).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandComparison {
    pub wavelength_m: f64,
    pub en15610_db: f64,
    pub tool_db: Option<f64>,
}

impl BandComparison {
    pub fn difference_db(&self) -> Option<f64> {
        self.tool_db.map(|t| self.en15610_db - t)
    }
}

/// The standard's bands beside the tool's levels of the same processed record.
pub fn compare_bands(p: &ProcessedProfile, r: &En15610Result) -> Vec<BandComparison> {
    r.levels
        .iter()
        .map(|l| {
            let j = band_index_of(l.band.centre_wavenumber);
            BandComparison {
                wavelength_m: l.band.nominal_wavelength_m,
                en15610_db: l.level_db,
                tool_db: p
                    .third_octave
                    .iter()
                    .find(|t| band_index_of(t.band.centre_wavenumber) == j)
                    .map(|t| t.level_db),
            }
        })
        .collect()
}

fn changes_json(changes: &[Change], p: &ProcessedProfile) -> Value {
    let at = |i: usize| p.start_m + i as f64 * p.spacing_m;
    json!({
        "runs": changes.len(),
        "samples_changed": En15610Result::samples_changed(changes),
        "changes": changes.iter().map(|c| json!({
            "first_sample": c.first,
            "last_sample": c.last,
            "from_m": at(c.first),
            "to_m": at(c.last),
            "largest_change_um": c.largest_m * 1e6,
        })).collect::<Vec<_>>(),
    })
}

/// The `en15610` object of a measurement in `field --json` (None: not asked).
pub fn measurement_json(p: &ProcessedProfile) -> Option<Value> {
    let r = p.en15610.as_ref()?;
    let o = &r.options;
    let bands: Vec<Value> = compare_bands(p, r)
        .iter()
        .map(|b| {
            let mut v = json!({
                "centre_wavelength_m": b.wavelength_m,
                "level_db": b.en15610_db,
            });
            // Only where the tool's spectrum resolves the band.
            if let (Some(t), Some(d)) = (b.tool_db, b.difference_db()) {
                v["tool_level_db"] = json!(t);
                v["difference_db"] = json!(d);
            }
            v
        })
        .collect();
    let mut v = json!({
        "spike_removal": o.spike_removal,
        "curvature_processing": o.curvature_processing,
        "wheel_radius_m": o.wheel_radius_m,
        "segment_m": o.segment_m,
        "third_octave": bands,
    });
    // Each step's report only when the step ran.
    if o.spike_removal {
        v["spikes"] = changes_json(&r.spikes, p);
    }
    if o.curvature_processing {
        v["curvature"] = changes_json(&r.curvature, p);
    }
    Some(v)
}

fn changes_line(what: &str, changes: &[Change], p: &ProcessedProfile) -> String {
    let samples = En15610Result::samples_changed(changes);
    let mut s = format!(
        "  {what}: {} runs, {samples} samples changed",
        changes.len()
    );
    let at = |i: usize| short(p.start_m + i as f64 * p.spacing_m);
    let listed: Vec<String> = changes
        .iter()
        .take(TEXT_RUNS)
        .map(|c| {
            let place = if c.first == c.last {
                format!("{} m", at(c.first))
            } else {
                format!("{}–{} m", at(c.first), at(c.last))
            };
            format!("{place} ({} um)", short(c.largest_m * 1e6))
        })
        .collect();
    if !listed.is_empty() {
        s.push_str(&format!(": {}", listed.join(", ")));
        if changes.len() > TEXT_RUNS {
            s.push_str(&format!(", … ({} more)", changes.len() - TEXT_RUNS));
        }
    }
    s
}

/// The EN 15610 lines of one measurement in the `field` report.
pub fn measurement_text(t: &mut Text, name: &str, p: &ProcessedProfile) {
    let Some(r) = &p.en15610 else { return };
    let o = &r.options;
    t.line(format!(
        "EN 15610 {name}: method A, {} m segments",
        short(o.segment_m)
    ));
    if o.spike_removal {
        t.line(changes_line("spikes removed (7.2)", &r.spikes, p));
    }
    if o.curvature_processing {
        let what = format!(
            "curvature processing (7.3, R = {} m)",
            short(o.wheel_radius_m)
        );
        t.line(changes_line(&what, &r.curvature, p));
    }
    let dash = || "-".to_string();
    let rows: Vec<Vec<String>> = compare_bands(p, r)
        .iter()
        .map(|b| {
            vec![
                short(b.wavelength_m * 1e3),
                format!("{:.2}", b.en15610_db),
                b.tool_db.map_or_else(dash, |v| format!("{v:.2}")),
                b.difference_db().map_or_else(dash, |v| format!("{v:+.2}")),
            ]
        })
        .collect();
    t.table(
        &[
            "band (mm)",
            "EN 15610 (dB re 1 um)",
            "tool (dB re 1 um)",
            "difference (dB)",
        ],
        &rows,
    )
    .line("");
}
