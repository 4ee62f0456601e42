//! A network row made ready to evaluate: the files it names read (confined to the
//! run's data root), its speed distribution resolved, its model built, its
//! campaign analysed and its content key computed.

use super::network::{NetworkSite, RowSpeed};
use super::physical::PhysicalModel;
use super::{key, PreparedSite, ScreenInputs, SiteModel};
use crate::error::{Error, Result};
use crate::site::Site;
use crate::speed::{Empirical, SpeedDistribution};
use crate::units::kmh_to_ms;

/// Reads what a row refers to (every file confined to the inputs' data root) and
/// builds its model.
pub(super) fn prepare(row: &NetworkSite, inputs: &ScreenInputs) -> Result<PreparedSite> {
    let root = inputs.root;
    let site = match &row.site_file {
        // Refused: a device, an empty file (it would screen the row as a physical
        // site from its types alone), a file it names outside `root`.
        Some(path) => Some(Site::from_file_in(path, root)?),
        None => None,
    };
    let speed = match (site.as_ref().and_then(|s| s.speed.clone()), &row.speed) {
        (Some(s), _) => s,
        (None, RowSpeed::Normal { mean_kmh, sd_kmh }) => {
            SpeedDistribution::normal(kmh_to_ms(*mean_kmh), kmh_to_ms(*sd_kmh))?
        }
        (None, RowSpeed::Log(path)) => {
            let ms: Vec<f64> = crate::io::read_speed_log(path)?
                .into_iter()
                .map(kmh_to_ms)
                .collect();
            SpeedDistribution::Empirical(Empirical::from_speeds(&ms)?)
        }
        (None, RowSpeed::FromSiteFile) => {
            return Err(Error::param(
                "speed",
                "the site file has no [speed] and the row gives no speeds",
            ))
        }
    };
    let model = match site.as_ref().and_then(|s| s.model.clone()) {
        Some(m) => {
            // Checked although the analytic model does not use them: a row naming
            // an unknown type is a typo whatever its site file holds.
            inputs
                .catalog
                .check_names(&row.track_type, &row.vehicle_type)?;
            SiteModel::Analytic(m)
        }
        None => SiteModel::Physical(Box::new(physical_model(row, site.as_ref(), inputs)?)),
    };
    let field = match &row.campaign {
        Some(path) => Some(campaign_state(path, row.wheelset_passes_per_year, root)?),
        None => None,
    };
    let roughness = match row.roughness()? {
        Some(r) => Some((r, "network row")),
        None => match site.as_ref().and_then(|s| s.initial_roughness) {
            Some(r) => Some((r, "site file")),
            None => match inputs.catalog.track_roughness(&row.track_type)? {
                Some(r) => Some((r, "track type")),
                None => inputs
                    .settings
                    .initial_roughness
                    .map(|r| (r, "--initial-roughness")),
            },
        },
    };
    let fingerprint = key::SiteContent {
        row,
        roughness,
        speed: &speed,
        model: match &model {
            SiteModel::Analytic(m) => format!("analytic {m:?}"),
            SiteModel::Physical(p) => format!("physical {}", p.key),
        },
        field,
        strategies: inputs.strategies,
        settings: inputs.settings,
    }
    .key();
    Ok(PreparedSite {
        row: row.clone(),
        speed,
        model,
        passes_per_year: row.wheelset_passes_per_year,
        field,
        roughness,
        fingerprint,
    })
}

/// The physical configuration key of a row without a site file (its curve and
/// types alone); None for a row naming a site file, which only its task reads
/// (`distributed::batches`).
pub(super) fn row_physical_key(row: &NetworkSite, inputs: &ScreenInputs) -> Result<Option<String>> {
    if row.site_file.is_some() {
        return Ok(None);
    }
    physical_model(row, None, inputs).map(|m| Some(m.key))
}

/// The physical model of a row: its curve and types, the site file's own 3D
/// sections taking precedence over the types.
fn physical_model(
    row: &NetworkSite,
    site: Option<&Site>,
    inputs: &ScreenInputs,
) -> Result<PhysicalModel> {
    let mut raw = inputs.catalog.physical_site(
        &row.track_type,
        &row.vehicle_type,
        row.radius_m,
        row.cant_mm,
    )?;
    if let Some(s) = site {
        let r = &s.raw;
        raw.curve = r.curve.clone().or(raw.curve);
        raw.wheelset = r.wheelset.clone().or(raw.wheelset);
        raw.suspension = r.suspension.clone().or(raw.suspension);
        raw.rail_modes = r.rail_modes.clone().or(raw.rail_modes);
        raw.model_3d = r.model_3d.clone().or(raw.model_3d);
    }
    PhysicalModel::new(&raw, inputs.settings.node_step_kmh)
}

/// Amplitude at the last measurement and the field Gr of a campaign (FFT fit).
fn campaign_state(
    path: &std::path::Path,
    passes_per_year: f64,
    root: &crate::io::DataRoot,
) -> Result<(f64, f64)> {
    let campaign = crate::io::Campaign::from_file_in(path, root)?;
    let measurements = crate::field::analysis::load_campaign(&campaign, Some(passes_per_year))?;
    let options = crate::field::analysis::FieldOptions {
        passes_per_year: Some(passes_per_year),
        ..Default::default()
    };
    let a = crate::field::analysis::analyse_campaign(&measurements, options)?;
    let last = measurements.last().map_or(0, |m| m.wheelset_passes) as f64;
    Ok((a.fft.fit.amplitude_at(last), a.fft.fit.growth_rate))
}
