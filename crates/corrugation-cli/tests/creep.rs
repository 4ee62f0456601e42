//! `creep` command: JSON keys of the interface contract, agreement with the library,
//! and a clear error (non-zero exit, flag named) on bad input.

use std::process::Command;

fn creep(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .arg("creep")
        .args(args)
        .output()
        .expect("run corrugation")
}

#[test]
fn json_has_the_contract_keys() {
    for law in ["linear", "she", "polach", "fastsim"] {
        let out = creep(&["--law", law, "--json", "--grid", "10"]);
        assert!(out.status.success(), "{law}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in ["fx_n", "fy_n", "mz_nm", "frictional_power_w"] {
            assert!(v[key].is_number(), "{law}: {key}");
        }
        // Power split sums to the total.
        let sum = v["longitudinal_power_w"].as_f64().unwrap()
            + v["lateral_power_w"].as_f64().unwrap()
            + v["spin_power_w"].as_f64().unwrap();
        let total = v["frictional_power_w"].as_f64().unwrap();
        assert!((sum - total).abs() <= 1e-9 * total.abs());
    }
}

#[test]
fn linear_matches_hand_formula() {
    // Fx = −G ab C11 ξ with C11 from the same JSON (SI: a, b given in mm).
    let out = creep(&[
        "--law",
        "linear",
        "--json",
        "--xi",
        "1e-4",
        "--eta",
        "0",
        "--phi-per-m",
        "0",
        "--a-mm",
        "6",
        "--b-mm",
        "6",
        "--g-pa",
        "8e10",
        "--nu",
        "0.25",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let c11 = v["kalker"]["c11"].as_f64().unwrap();
    assert!(
        (c11 - 4.12).abs() < 1e-12,
        "circle, ν = 0.25: table C11 = 4.12"
    );
    let fx = v["fx_n"].as_f64().unwrap();
    let want = -8e10 * 36e-6 * 4.12 * 1e-4;
    assert!((fx / want - 1.0).abs() < 1e-12);
}

#[test]
fn bad_input_is_a_clear_error() {
    for (flag, value) in [
        ("--fn-n", "-1"),
        ("--a-mm", "0"),
        ("--eta", "NaN"),
        ("--mu", "0"),
        ("--mu", "-0.2"),
    ] {
        let out = creep(&["--law", "she", flag, value]);
        assert!(!out.status.success(), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{flag}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// Full-sliding case of issue 12: a/b = 0.2 (ab = 32 mm²), creepage 0.1 at 30°.
fn full_sliding(variant: &str) -> serde_json::Value {
    let a_mm = (32.0_f64 * 0.2).sqrt();
    let (a, b) = (format!("{a_mm}"), format!("{}", a_mm / 0.2));
    let (xi, eta) = (
        format!("{}", 0.1 * 30f64.to_radians().cos()),
        format!("{}", 0.1 * 30f64.to_radians().sin()),
    );
    let out = creep(&[
        "--law",
        "fastsim",
        "--json",
        "--grid",
        "100",
        "--fastsim-variant",
        variant,
        "--a-mm",
        &a,
        "--b-mm",
        &b,
        "--xi",
        &xi,
        "--eta",
        &eta,
        "--phi-per-m",
        "0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn fastsim_variant_sets_the_full_sliding_direction() {
    // CONTACT: 29.9°; classic FASTSIM: 23.5° (along (C11 ξ, C22 η)). The corrected
    // default pushes along the slip, 30° (0.2°: CONTACT's distance plus rounding).
    let angle = |v: &serde_json::Value| {
        let (fx, fy) = (v["fx_n"].as_f64().unwrap(), v["fy_n"].as_f64().unwrap());
        fy.atan2(fx).to_degrees() + 180.0
    };
    let corrected = full_sliding("corrected");
    assert_eq!(corrected["fastsim_variant"], "corrected");
    assert!(
        (angle(&corrected) - 29.9).abs() < 0.2,
        "{}",
        angle(&corrected)
    );
    let classic = full_sliding("classic");
    assert_eq!(classic["fastsim_variant"], "classic");
    assert!((angle(&classic) - 23.5).abs() < 0.2, "{}", angle(&classic));
    // The default is the corrected variant.
    let out = creep(&["--law", "fastsim", "--json", "--grid", "10"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["fastsim_variant"], "corrected");
    let out = creep(&["--law", "fastsim", "--fastsim-variant", "bogus"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fastsim-variant"));
}

#[test]
fn spin_moment_uses_the_exact_c33() {
    // Reference case: Mz = −66.0 N·m with CONTACT's exact C33 (issue 12; −58.1 with
    // the simplified theory's). The ν-interpolated table gives −66.42: 1 % allows it
    // (see the library test). The JSON carries both C33 values.
    let out = creep(&["--law", "linear", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mz = v["mz_nm"].as_f64().unwrap();
    assert!((mz / -66.0 - 1.0).abs() < 0.01, "{mz}");
    let c33 = v["kalker"]["c33"].as_f64().unwrap();
    assert!((c33 / 0.788 - 1.0).abs() < 0.012, "{c33}");
    assert!(v["kalker"]["c33_simplified"].as_f64().unwrap() < 0.65);
}
