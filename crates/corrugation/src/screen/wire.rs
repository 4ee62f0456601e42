//! The compact binary form of a distributed run's messages: the rows a task carries
//! ([`encode_rows`]) and the report it returns ([`encode_report`]). Numbers travel
//! as their 8 bytes (little-endian), so a decoded value is the same double, bit for
//! bit, with no text to format or parse; strings and paths as a length and their
//! UTF-8 bytes; an option as a tag byte. A message starts with a tag naming its
//! kind and version, and a decoder refuses anything but a whole, well-formed
//! message (a worker of another version, a truncated transfer).

use super::network::{NetworkSite, RowSpeed};
use super::physical::CalibrationBand;
use super::{ModelKind, ScreenReport, SiteFailure, SiteResult, StrategyFailure, StrategyResult};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

const ROWS_TAG: &[u8; 4] = b"CRW1";
const REPORT_TAG: &[u8; 4] = b"CRP1";

/// A message being written.
struct Out(Vec<u8>);

impl Out {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn path(&mut self, p: &Path) -> Result<()> {
        let s = p
            .to_str()
            .ok_or_else(|| Error::Request(format!("{}: a path that is not UTF-8", p.display())))?;
        self.str(s);
        Ok(())
    }
    fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            Some(x) => {
                self.u8(1);
                self.f64(x);
            }
            None => self.u8(0),
        }
    }
    fn opt_str(&mut self, v: Option<&str>) {
        match v {
            Some(s) => {
                self.u8(1);
                self.str(s);
            }
            None => self.u8(0),
        }
    }
    fn opt_path(&mut self, v: Option<&Path>) -> Result<()> {
        match v {
            Some(p) => {
                self.u8(1);
                self.path(p)
            }
            None => {
                self.u8(0);
                Ok(())
            }
        }
    }
}

/// A message being read; every read checks that the bytes are there.
struct In<'a> {
    bytes: &'a [u8],
    at: usize,
}

fn malformed(what: &str) -> Error {
    Error::Parse {
        file: "distributed batch message".into(),
        message: format!("{what} (not a message of this corrugation version, or cut short)"),
    }
}

impl<'a> In<'a> {
    fn start(bytes: &'a [u8], tag: &[u8; 4]) -> Result<Self> {
        let mut r = In { bytes, at: 0 };
        if r.take(4)? != tag {
            return Err(malformed("unknown message tag"));
        }
        Ok(r)
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| malformed("message ends early"))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn array8(&mut self) -> Result<[u8; 8]> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.array8()?))
    }
    fn len(&mut self) -> Result<usize> {
        let n = usize::try_from(self.u64()?).map_err(|_| malformed("length out of range"))?;
        // Every element takes at least one byte: a longer count is corrupt (and
        // must not reserve memory for it).
        if n > self.bytes.len() - self.at {
            return Err(malformed("count beyond the message"));
        }
        Ok(n)
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.array8()?))
    }
    fn string(&mut self) -> Result<String> {
        let n = self.len()?;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| malformed("text that is not UTF-8"))
    }
    fn flag(&mut self) -> Result<bool> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(malformed("bad option tag")),
        }
    }
    fn opt_f64(&mut self) -> Result<Option<f64>> {
        Ok(if self.flag()? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    fn opt_string(&mut self) -> Result<Option<String>> {
        Ok(if self.flag()? {
            Some(self.string()?)
        } else {
            None
        })
    }
    fn opt_path(&mut self) -> Result<Option<PathBuf>> {
        Ok(self.opt_string()?.map(PathBuf::from))
    }
    fn end(self) -> Result<()> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(malformed("bytes after the end of the message"))
        }
    }
}

/// The rows of a batch as a task carries them.
pub fn encode_rows(rows: &[NetworkSite]) -> Result<Vec<u8>> {
    let mut o = Out(Vec::with_capacity(16 + rows.len() * 128));
    o.0.extend_from_slice(ROWS_TAG);
    o.len(rows.len());
    for r in rows {
        put_row(&mut o, r)?;
    }
    Ok(o.0)
}

/// The rows [`encode_rows`] wrote.
pub fn decode_rows(bytes: &[u8]) -> Result<Vec<NetworkSite>> {
    let mut i = In::start(bytes, ROWS_TAG)?;
    let n = i.len()?;
    let rows = (0..n)
        .map(|_| get_row(&mut i))
        .collect::<Result<Vec<_>>>()?;
    i.end()?;
    Ok(rows)
}

fn put_row(o: &mut Out, r: &NetworkSite) -> Result<()> {
    o.str(&r.site_id);
    o.u64(r.line);
    for v in [
        r.radius_m,
        r.cant_mm,
        r.length_m,
        r.wheelset_passes_per_year,
    ] {
        o.f64(v);
    }
    match &r.speed {
        RowSpeed::Normal { mean_kmh, sd_kmh } => {
            o.u8(0);
            o.f64(*mean_kmh);
            o.f64(*sd_kmh);
        }
        RowSpeed::Log(p) => {
            o.u8(1);
            o.path(p)?;
        }
        RowSpeed::FromSiteFile => o.u8(2),
    }
    o.str(&r.track_type);
    o.str(&r.vehicle_type);
    o.opt_path(r.site_file.as_deref())?;
    o.opt_path(r.campaign.as_deref())?;
    match r.lat_lon {
        Some((lat, lon)) => {
            o.u8(1);
            o.f64(lat);
            o.f64(lon);
        }
        None => o.u8(0),
    }
    o.opt_str(r.initial_roughness.as_deref());
    Ok(())
}

fn get_row(i: &mut In) -> Result<NetworkSite> {
    let site_id = i.string()?;
    let line = i.u64()?;
    let (radius_m, cant_mm, length_m, passes) = (i.f64()?, i.f64()?, i.f64()?, i.f64()?);
    let speed = match i.u8()? {
        0 => RowSpeed::Normal {
            mean_kmh: i.f64()?,
            sd_kmh: i.f64()?,
        },
        1 => RowSpeed::Log(PathBuf::from(i.string()?)),
        2 => RowSpeed::FromSiteFile,
        _ => return Err(malformed("bad speed tag")),
    };
    Ok(NetworkSite {
        site_id,
        line,
        radius_m,
        cant_mm,
        length_m,
        wheelset_passes_per_year: passes,
        speed,
        track_type: i.string()?,
        vehicle_type: i.string()?,
        site_file: i.opt_path()?,
        campaign: i.opt_path()?,
        lat_lon: if i.flag()? {
            Some((i.f64()?, i.f64()?))
        } else {
            None
        },
        initial_roughness: i.opt_string()?,
    })
}

/// A batch's report as a task returns it.
pub fn encode_report(r: &ScreenReport) -> Vec<u8> {
    let mut o = Out(Vec::with_capacity(64 + r.results.len() * 400));
    o.0.extend_from_slice(REPORT_TAG);
    o.len(r.results.len());
    for s in &r.results {
        put_site(&mut o, s);
    }
    o.len(r.failures.len());
    for f in &r.failures {
        o.str(&f.site_id);
        o.u64(f.line);
        o.str(&f.message);
    }
    for n in [r.computed, r.reused, r.nodes_computed] {
        o.len(n);
    }
    o.len(r.notes.len());
    for n in &r.notes {
        o.str(n);
    }
    o.0
}

/// The report [`encode_report`] wrote.
pub fn decode_report(bytes: &[u8]) -> Result<ScreenReport> {
    let mut i = In::start(bytes, REPORT_TAG)?;
    let n = i.len()?;
    let results = (0..n)
        .map(|_| get_site(&mut i))
        .collect::<Result<Vec<_>>>()?;
    let n = i.len()?;
    let failures = (0..n)
        .map(|_| {
            Ok(SiteFailure {
                site_id: i.string()?,
                line: i.u64()?,
                message: i.string()?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let (computed, reused, nodes_computed) = (i.len_value()?, i.len_value()?, i.len_value()?);
    let n = i.len()?;
    let notes = (0..n).map(|_| i.string()).collect::<Result<Vec<_>>>()?;
    i.end()?;
    Ok(ScreenReport {
        results,
        failures,
        computed,
        reused,
        nodes_computed,
        notes,
    })
}

impl In<'_> {
    /// A count that is a value, not the length of what follows.
    fn len_value(&mut self) -> Result<usize> {
        usize::try_from(self.u64()?).map_err(|_| malformed("count out of range"))
    }
}

fn put_site(o: &mut Out, s: &SiteResult) {
    o.str(&s.site_id);
    o.u8(match s.model {
        ModelKind::Analytic => 0,
        ModelKind::Physical => 1,
    });
    o.str(&s.fingerprint);
    o.opt_f64(s.field_growth_rate);
    o.len(s.strategies.len());
    for t in &s.strategies {
        put_strategy(o, t);
    }
    o.f64(s.initial_amplitude_um);
    o.str(&s.initial_amplitude_source);
    o.opt_str(s.initial_roughness.as_deref());
    o.len(s.failed_strategies.len());
    for f in &s.failed_strategies {
        o.str(&f.strategy);
        o.str(&f.message);
    }
}

fn get_site(i: &mut In) -> Result<SiteResult> {
    let site_id = i.string()?;
    let model = match i.u8()? {
        0 => ModelKind::Analytic,
        1 => ModelKind::Physical,
        _ => return Err(malformed("bad model tag")),
    };
    let fingerprint = i.string()?;
    let field_growth_rate = i.opt_f64()?;
    let n = i.len()?;
    let strategies = (0..n)
        .map(|_| get_strategy(i))
        .collect::<Result<Vec<_>>>()?;
    let initial_amplitude_um = i.f64()?;
    let initial_amplitude_source = i.string()?;
    let initial_roughness = i.opt_string()?;
    let n = i.len()?;
    let failed_strategies = (0..n)
        .map(|_| {
            Ok(StrategyFailure {
                strategy: i.string()?,
                message: i.string()?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(SiteResult {
        site_id,
        model,
        fingerprint,
        field_growth_rate,
        strategies,
        initial_amplitude_um,
        initial_amplitude_source,
        initial_roughness,
        failed_strategies,
    })
}

fn put_strategy(o: &mut Out, t: &StrategyResult) {
    o.str(&t.strategy);
    o.f64(t.growth_rate);
    o.f64(t.dominant_wavelength_m);
    o.opt_f64(t.grind_interval_years);
    o.opt_f64(t.time_to_limit_years);
    o.opt_f64(t.grind_interval_factor);
    o.f64(t.ground_m_per_year);
    o.opt_f64(t.annual_cost);
    o.str(&t.note);
    match &t.calibration {
        Some(c) => {
            o.u8(1);
            for v in [
                c.wear_calibration,
                c.growth_rate_uncalibrated,
                c.growth_rate_low,
                c.growth_rate_high,
            ] {
                o.f64(v);
            }
        }
        None => o.u8(0),
    }
}

fn get_strategy(i: &mut In) -> Result<StrategyResult> {
    Ok(StrategyResult {
        strategy: i.string()?,
        growth_rate: i.f64()?,
        dominant_wavelength_m: i.f64()?,
        grind_interval_years: i.opt_f64()?,
        time_to_limit_years: i.opt_f64()?,
        grind_interval_factor: i.opt_f64()?,
        ground_m_per_year: i.f64()?,
        annual_cost: i.opt_f64()?,
        note: i.string()?,
        calibration: if i.flag()? {
            Some(CalibrationBand {
                wear_calibration: i.f64()?,
                growth_rate_uncalibrated: i.f64()?,
                growth_rate_low: i.f64()?,
                growth_rate_high: i.f64()?,
            })
        } else {
            None
        },
    })
}

#[cfg(test)]
#[path = "wire_tests.rs"]
mod tests;
