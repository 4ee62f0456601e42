//! `wheel-rail --side left --json` on the mirror image of the Manchester right-wheel
//! problem (profiles mirrored in y, the position mirrored): the lateral force flips
//! sign, FX, FZ and per patch FN, FX, FS, PMAX and |y_rail_mm| are the right wheel's
//! (docs/json.md). The mirrored problem is the same arithmetic: equal to the digit.

use std::path::{Path, PathBuf};
use std::process::Command;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../validation/manchester_a22")
        .join(name)
}

/// SIMPACK text with every point's y negated and `mirror.y` toggled: the mirror
/// image in the file's numbers, the same curve after SIMPACK's processing.
fn mirrored(text: &str) -> String {
    let mut in_points = false;
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("point.begin") || t.starts_with("point.end") {
            in_points = t.starts_with("point.begin");
            out.push_str(line);
        } else if in_points && !t.starts_with('!') && !t.is_empty() {
            let mut parts = t.split_whitespace();
            let y: f64 = parts.next().unwrap().parse().unwrap();
            out.push_str(&format!(
                "{:.7E}\t{}",
                -y,
                parts.collect::<Vec<_>>().join("\t")
            ));
        } else if t.starts_with("mirror.y") {
            let (key, value) = line.split_once('=').unwrap();
            let v = value.trim_start();
            let toggled = if v.starts_with('1') { '0' } else { '1' };
            out.push_str(&format!("{key}=  {toggled}{}", &v[1..]));
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

fn run(wheel: &Path, rail: &Path, side: &str, sign: f64) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .arg("wheel-rail")
        .arg("--wheel-profile")
        .arg(wheel)
        .arg("--rail-profile")
        .arg(rail)
        .args(["--side", side, "--json", "--rail-inclination", "0"])
        .arg(format!("--lateral-shift-mm={}", sign * 7.0))
        .arg(format!("--yaw-rad={}", sign * 0.0168))
        .arg(format!("--roll-rad={}", sign * -0.006393))
        .args([
            "--vertical-load-n",
            "10000",
            "--pitch-rate-rad-s=-4.2635629",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_left_wheel_on_mirrored_profiles_gives_the_mirrored_json() {
    let dir = std::env::temp_dir().join(format!("corr-cli-left-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mirror = |name: &str| {
        let p = dir.join(name);
        std::fs::write(&p, mirrored(&std::fs::read_to_string(data(name)).unwrap())).unwrap();
        p
    };
    let (w, r) = ("MBench_S1002_v3.prw", "MBench_UIC60_v3.prr");
    let right = run(&data(w), &data(r), "right", 1.0);
    let left = run(&mirror(w), &mirror(r), "left", -1.0);
    let f = |v: &serde_json::Value, k: &str| v["total"][k].as_f64().unwrap();
    eprintln!(
        "FY right {} left {}; FZ right {} left {}",
        f(&right, "fy_n"),
        f(&left, "fy_n"),
        f(&right, "fz_n"),
        f(&left, "fz_n")
    );
    // Flange contact at 7 mm: a lateral force of kN to flip.
    assert!(f(&right, "fy_n") > 1000.0);
    assert_eq!(f(&left, "fy_n"), -f(&right, "fy_n"));
    for k in ["fx_n", "fz_n"] {
        assert_eq!(f(&left, k), f(&right, k), "{k}");
    }
    let (pl, pr) = (
        left["patches"].as_array().unwrap(),
        right["patches"].as_array().unwrap(),
    );
    assert_eq!(pl.len(), pr.len());
    for (a, b) in pl.iter().zip(pr) {
        for k in [
            "fn_n",
            "fx_n",
            "fs_n",
            "pmax_mpa",
            "contact_angle_rad",
            "z_rail_mm",
        ] {
            assert_eq!(a[k], b[k], "{k}");
        }
        let y = |p: &serde_json::Value| p["y_rail_mm"].as_f64().unwrap().abs();
        assert_eq!(y(a), y(b));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
