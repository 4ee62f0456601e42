//! `design` and `plan` through the binary: contract keys, the round trip design →
//! `--write-site` → `growth --site`, figures, and errors on bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(args)
        .output()
        .expect("binary runs")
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

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-design-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn design_round_trip_through_growth_reproduces_the_reported_gr() {
    let dir = temp_dir("rt");
    let site = dir.join("best.toml");
    let site_s = site.to_str().unwrap();
    let v = json(&[
        "design",
        "--family",
        "classes",
        "--classes",
        "2",
        "--journey-time-budget-s",
        "2",
        "--pareto-points",
        "3",
        "--write-site",
        site_s,
        "--json",
    ]);
    for k in [
        "growth_rate",
        "dominant_wavelength_m",
        "journey_time_penalty_s",
        "traction_relative_increase",
        "grind_interval_factor",
    ] {
        assert!(v["best"][k].as_f64().is_some(), "missing best.{k}: {v}");
    }
    assert!(v["baseline"]["growth_rate"].as_f64().is_some());
    assert!(v["best"]["speed"]["distribution"].is_string());
    let pareto = v["pareto"].as_array().unwrap();
    assert!(!pareto.is_empty());
    for p in pareto {
        assert!(
            p["journey_time_penalty_s"].as_f64().is_some() && p["growth_rate"].as_f64().is_some()
        );
    }
    assert!(v["best"]["journey_time_penalty_s"].as_f64().unwrap() <= 2.0);
    // The written site is read by `growth` and gives the same Gr: the reported value
    // is computed on the very table that was written (bit-identical).
    let g = json(&["growth", "--site", site_s, "--json"]);
    let (a, b) = (
        g["growth_rate"].as_f64().unwrap(),
        v["best"]["growth_rate"].as_f64().unwrap(),
    );
    assert_eq!(a, b, "growth --site {a} vs design {b}");
    assert_eq!(
        g["dominant_wavelength_m"],
        v["best"]["dominant_wavelength_m"]
    );
    // ... and by `control --target-site` (every command accepts the section).
    let c = json(&["control", "--target-site", site_s, "--json"]);
    assert_eq!(c["controlled"]["growth_rate"].as_f64().unwrap(), b);
}

#[test]
fn design_band_and_spread_families_and_figures() {
    let dir = temp_dir("fig");
    let stem = dir.join("d");
    let v = json(&[
        "design",
        "--family",
        "band",
        "--pareto-points",
        "2",
        "--plot",
        stem.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["best"]["strategy"]["family"], "band");
    for f in [
        "d_pareto.svg",
        "d_pareto.png",
        "d_spectrum.svg",
        "d_spectrum.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let s = json(&[
        "design",
        "--family",
        "spread",
        "--line-speed-kmh",
        "80",
        "--min-speed-kmh",
        "30",
        "--pareto-points",
        "0",
        "--json",
    ]);
    // Spread scaling alone: the widest spread the limits allow is best (Section 5).
    let scale = s["best"]["strategy"]["sd_scale"].as_f64().unwrap();
    let max_scale = (80.0f64 - 54.7).min(54.7 - 30.0) / (2.0 * 4.6);
    assert!(
        (scale / max_scale - 1.0).abs() < 0.02,
        "{scale} vs {max_scale}"
    );
}

#[test]
fn design_rejects_bad_limits_with_the_key() {
    let out = run(&["design", "--compliance", "1.5"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("compliance"));
    let out = run(&["design", "--min-speed-kmh", "70", "--line-speed-kmh", "60"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("min_speed_kmh"));
}

#[test]
fn plan_json_keys_per_strategy_with_a_designed_strategy() {
    let dir = temp_dir("plan");
    let site = dir.join("s.toml");
    let site_s = site.to_str().unwrap();
    json(&[
        "design",
        "--pareto-points",
        "0",
        "--journey-time-budget-s",
        "5",
        "--write-site",
        site_s,
        "--json",
    ]);
    let stem = dir.join("amp");
    let v = json(&[
        "plan",
        "--growth-rate",
        "8.77e-6",
        "--growth-rate-ci95",
        "7.5e-6,1.0e-5",
        "--strategy-site",
        site_s,
        "--cost-per-grind",
        "50000",
        "--horizon-years",
        "8",
        "--plot",
        stem.to_str().unwrap(),
        "--json",
    ]);
    let s = v["strategies"].as_array().unwrap();
    assert_eq!(s.len(), 2);
    for st in s {
        let q = &st["grind_interval_years"];
        let (a, b, c) = (
            q["p05"].as_f64().unwrap(),
            q["p50"].as_f64().unwrap(),
            q["p95"].as_f64().unwrap(),
        );
        assert!(a < b && b < c);
        assert!(st["annual_cost"].as_f64().unwrap() > 0.0);
    }
    // The designed strategy grows slower: longer interval, lower cost, positive saving.
    let (t0, t1) = (
        s[0]["grind_interval_years"]["p50"].as_f64().unwrap(),
        s[1]["grind_interval_years"]["p50"].as_f64().unwrap(),
    );
    assert!(t1 > t0);
    assert!(s[1]["annual_saving"].as_f64().unwrap() > 0.0);
    // Median interval of the measured traffic: ln(100/5)/(ln(1+Gr)·n_year).
    let expect = (20.0f64).ln() / (8.77e-6f64.ln_1p() * 353_000.0);
    assert!((t0 / expect - 1.0).abs() < 0.01, "{t0} vs {expect}");
    assert!(dir.join("amp.png").exists() && dir.join("amp.svg").exists());
    assert!(!v["assumptions"].as_array().unwrap().is_empty());
}

#[test]
fn plan_from_the_example_campaign_and_bad_input() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/campaign.toml");
    let v = json(&[
        "plan",
        "--campaign",
        root.to_str().unwrap(),
        "--samples",
        "2000",
        "--json",
    ]);
    assert!(v["strategies"][0]["grind_interval_years"]["p50"]
        .as_f64()
        .is_some());
    let out = run(&["plan", "--growth-rate", "8e-6"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("ci95"));
    let out = run(&["plan", "--limit-amplitude-um", "1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("limit_amplitude_um"));
}
