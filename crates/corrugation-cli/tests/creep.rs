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
