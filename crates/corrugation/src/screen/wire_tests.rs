//! The binary messages give back exactly what was written (compared field by field
//! with `PartialEq`, doubles by their bits), for every variant of a row and a
//! report, and refuse a message cut short, of another kind, or with bytes after it.

use super::*;

/// Rows covering every variant: each speed kind, with and without site file,
/// campaign, position and roughness; doubles whose text would not round-trip
/// through a short decimal (the binary form keeps their bits).
fn rows() -> Vec<NetworkSite> {
    let base = NetworkSite {
        site_id: "S1".into(),
        line: 2,
        radius_m: 1.0 / 3.0,
        cant_mm: 56.5,
        length_m: 680.0,
        wheelset_passes_per_year: 6.0e4,
        speed: RowSpeed::Normal {
            mean_kmh: 120.0,
            sd_kmh: f64::MIN_POSITIVE,
        },
        track_type: "appendix_b".into(),
        vehicle_type: "é vehicle".into(),
        site_file: None,
        campaign: None,
        lat_lon: None,
        initial_roughness: None,
    };
    vec![
        base.clone(),
        NetworkSite {
            site_id: "S2".into(),
            line: u64::MAX,
            speed: RowSpeed::Log(PathBuf::from("/data/speeds.csv")),
            site_file: Some(PathBuf::from("/data/sites/S2.toml")),
            campaign: Some(PathBuf::from("/data/campaign.toml")),
            lat_lon: Some((51.5, -0.125)),
            initial_roughness: Some("-10 dB".into()),
            ..base.clone()
        },
        NetworkSite {
            site_id: String::new(),
            speed: RowSpeed::FromSiteFile,
            ..base
        },
    ]
}

fn strategy(name: &str, calibration: Option<CalibrationBand>) -> StrategyResult {
    StrategyResult {
        strategy: name.into(),
        growth_rate: -2.5e-9,
        dominant_wavelength_m: 0.1,
        grind_interval_years: None,
        time_to_limit_years: Some(f64::INFINITY),
        grind_interval_factor: Some(1.0 + f64::EPSILON),
        ground_m_per_year: 0.0,
        annual_cost: None,
        note: "peak at the range edge".into(),
        calibration,
    }
}

fn report() -> ScreenReport {
    let band = CalibrationBand {
        wear_calibration: 0.7,
        growth_rate_uncalibrated: 1e-7,
        growth_rate_low: 5e-8,
        growth_rate_high: 2e-7,
    };
    let site = SiteResult {
        site_id: "S1".into(),
        model: ModelKind::Analytic,
        fingerprint: "ab".repeat(32),
        field_growth_rate: Some(3.0e-8),
        strategies: vec![strategy("baseline", None), strategy("x2", None)],
        initial_amplitude_um: 5.0,
        initial_amplitude_source: "default".into(),
        initial_roughness: None,
        failed_strategies: vec![],
    };
    let physical = SiteResult {
        site_id: "P1".into(),
        model: ModelKind::Physical,
        field_growth_rate: None,
        strategies: vec![strategy("baseline", Some(band))],
        initial_roughness: Some("EN 13231-3 (track type)".into()),
        failed_strategies: vec![StrategyFailure {
            strategy: "bad".into(),
            message: "invalid `sd_scale`".into(),
        }],
        ..site.clone()
    };
    ScreenReport {
        results: vec![site, physical],
        failures: vec![SiteFailure {
            site_id: "B".into(),
            line: 7,
            message: "no such file".into(),
        }],
        computed: 2,
        reused: 1,
        nodes_computed: 17,
        notes: vec!["a note".into()],
    }
}

#[test]
fn rows_and_reports_come_back_as_written() {
    let rows = rows();
    assert_eq!(decode_rows(&encode_rows(&rows).unwrap()).unwrap(), rows);
    assert_eq!(decode_rows(&encode_rows(&[]).unwrap()).unwrap(), vec![]);
    let rep = report();
    assert_eq!(decode_report(&encode_report(&rep)).unwrap(), rep);
}

/// Every prefix of a message (a transfer cut short), the other kind's tag and a
/// trailing byte are errors, never a panic or a partial result.
#[test]
fn damaged_messages_are_refused() {
    let rows = encode_rows(&rows()).unwrap();
    let rep = encode_report(&report());
    for n in 0..rows.len() {
        assert!(decode_rows(&rows[..n]).is_err(), "rows cut at {n}");
    }
    for n in 0..rep.len() {
        assert!(decode_report(&rep[..n]).is_err(), "report cut at {n}");
    }
    assert!(decode_report(&rows).is_err());
    assert!(decode_rows(&rep).is_err());
    let mut longer = rep.clone();
    longer.push(0);
    assert!(decode_report(&longer).is_err());
    // A count far beyond the message is refused before anything is reserved.
    let mut huge = b"CRW1".to_vec();
    huge.extend_from_slice(&u64::MAX.to_le_bytes());
    assert!(decode_rows(&huge).is_err());
}
