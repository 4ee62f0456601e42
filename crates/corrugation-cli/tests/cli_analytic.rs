//! End-to-end checks of the analytic commands through the binary: JSON contract keys,
//! bad input → non-zero exit with a message naming the key.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn growth_json_has_contract_keys() {
    let v = json(&["growth", "--json"]);
    for k in [
        "growth_rate",
        "dominant_wavelength_m",
        "dominant_frequency_hz",
    ] {
        assert!(v[k].as_f64().is_some(), "missing {k}: {v}");
    }
    // Table 1 with σ = 4.6 km/h: the dominant wavelength is in the field's 90–110 mm.
    let l = v["dominant_wavelength_m"].as_f64().unwrap();
    assert!((0.09..0.11).contains(&l), "{l}");
}

#[test]
fn control_compliance_traction_json_keys() {
    let v = json(&["control", "--sd-scale", "2", "--json"]);
    for k in ["grind_interval_factor", "grinding_cost_saving_fraction"] {
        assert!(v[k].as_f64().is_some(), "missing {k}");
    }
    let (b, c) = (
        v["baseline"]["growth_rate"].as_f64().unwrap(),
        v["controlled"]["growth_rate"].as_f64().unwrap(),
    );
    assert!(c < b);
    let f = v["grind_interval_factor"].as_f64().unwrap();
    assert!((f - b.ln_1p() / c.ln_1p()).abs() < 1e-12);
    let v = json(&["compliance", "--sd-scale", "2", "--steps", "3", "--json"]);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    assert!((pts[0]["growth_rate"].as_f64().unwrap() - b).abs() < 1e-15);
    assert!((pts[2]["growth_rate"].as_f64().unwrap() - c).abs() < 1e-15);
    let v = json(&["traction", "--approach-distance-m", "70", "--json"]);
    assert!(v["uncontrolled_mean_abs_accel_m_s2"].as_f64().unwrap() > 0.0);
    assert!(v["controlled_mean_abs_accel_m_s2"].as_f64().unwrap() > 0.0);
}

#[test]
fn spectrum_csv_and_plot_are_written() {
    let dir = std::env::temp_dir().join(format!("corr-cli-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("g.csv");
    let stem = dir.join("g");
    let out = run(&[
        "growth",
        "--spectrum-csv",
        csv.to_str().unwrap(),
        "--points",
        "50",
        "--plot",
        stem.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("wavelength_m,growth_per_pass\n"));
    assert_eq!(text.lines().count(), 51);
    assert!(dir.join("g.svg").exists() && dir.join("g.png").exists());
}

#[test]
fn bad_site_files_fail_with_the_key_named() {
    let cases = [
        ("typo.toml", "[speed]\ndistribution = \"normal\"\nmean_kmh = 50\nsd_km = 4\n", "sd_km"),
        ("sd.toml", "[speed]\ndistribution = \"normal\"\nmean_kmh = 50\nsd_kmh = -4\n", "speed.sd_kmh"),
        ("zeta.toml", "[speed]\ndistribution = \"constant\"\nspeed_kmh = 50\n[model]\nkb = 2e-6\n[[model.modes]]\nkc = 0.7\nnatural_frequency_rad_s = 850\ndamping_ratio = -0.1\n", "damping_ratio"),
        ("syntax.toml", "[speed\n", "syntax.toml"),
        ("nomodel.toml", "[speed]\ndistribution = \"constant\"\nspeed_kmh = 50\n", "[model]"),
    ];
    for (name, text, needle) in cases {
        let p = temp_file(name, text);
        let out = run(&["growth", "--site", p.to_str().unwrap()]);
        assert!(!out.status.success(), "{name} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    let out = run(&["growth", "--site", "/nonexistent/site.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/site.toml"));
    let out = run(&["control", "--compliance", "1.5"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("compliance"));
}

#[test]
fn empirical_site_uses_a_speed_log() {
    let log: String = std::iter::once("speed_kmh\n".to_string())
        .chain((0..400).map(|i| format!("{}\n", 50.0 + 10.0 * ((i as f64) * 0.37).sin())))
        .collect();
    temp_file("log.csv", &log);
    let site = temp_file(
        "emp.toml",
        "[speed]\ndistribution = \"empirical\"\nfile = \"log.csv\"\n[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\nnatural_frequency_rad_s = 850\ndamping_ratio = 0.014\n",
    );
    let v = json(&["growth", "--site", site.to_str().unwrap(), "--json"]);
    let mean = v["mean_speed_kmh"].as_f64().unwrap();
    // KDE mean = sample mean of the log (symmetric kernel).
    let sample_mean = (0..400)
        .map(|i| 50.0 + 10.0 * ((i as f64) * 0.37).sin())
        .sum::<f64>()
        / 400.0;
    assert!(
        (mean - sample_mean).abs() < 1e-6 * sample_mean,
        "{mean} vs {sample_mean}"
    );
}
