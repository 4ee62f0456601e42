//! `simulate-3d` end to end: the JSON contract, resume giving the uninterrupted
//! result, the small-amplitude comparison, and bad input (clear error, non-zero exit).

use std::path::PathBuf;
use std::process::{Command, Output};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-sim3d-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .arg("simulate-3d")
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The embedded site with one line replaced.
fn site_with(d: &std::path::Path, from: &str, to: &str) -> PathBuf {
    let text = include_str!("../../corrugation/data/case_study_site.toml");
    assert!(text.contains(from), "{from}");
    let p = d.join("site.toml");
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

#[test]
fn json_contract_and_an_owned_output_folder() {
    let d = dir("contract");
    let out = d.join("out");
    let o = out.to_str().unwrap();
    // A reused folder: another mode's figure and a half-written checkpoint of an
    // earlier run are removed; a file the command does not write is kept.
    std::fs::create_dir_all(&out).unwrap();
    let stale = [
        out.join("fig16_3d_contact_impedance_ratio.png"),
        out.join(".checkpoint_3d.tmp.json"),
    ];
    for s in &stale {
        std::fs::write(s, "old").unwrap();
    }
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let args = [
        "--sets", "2", "--passes", "2", "--accel", "200", "--out", o, "--json",
    ];
    let first = json(&run(&args));
    for key in [
        "growth_rate",
        "growth_rate_ci95",
        "dominant_wavelength_m",
        "lateral_frictional_power_fraction",
    ] {
        assert!(first[key].is_number(), "{key}: {}", first[key]);
    }
    let share = first["lateral_frictional_power_fraction"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&share));
    let l = first["dominant_wavelength_m"].as_f64().unwrap();
    assert!((0.05..=0.3).contains(&l), "outside the searched band: {l}");
    for s in &stale {
        assert!(!s.exists(), "{} left behind", s.display());
    }
    assert!(out.join("notes.txt").exists());
    assert!(out.join("fig11_growth_3d.png").exists());
    // A finished run leaves no checkpoint, so there is nothing to resume.
    assert!(!out.join("checkpoint_3d.json").exists());
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let e = failure(&resumed);
    assert!(e.contains("no checkpoint"), "{e}");
}

#[test]
fn the_default_profile_does_not_depend_on_the_folder() {
    // A folder with its own examples/profile_03_months.csv (here unreadable) must
    // not change the default, which is the embedded example profile.
    let d = dir("cwd");
    std::fs::create_dir_all(d.join("examples")).unwrap();
    std::fs::write(d.join("examples/profile_03_months.csv"), "not,a\nprofile\n").unwrap();
    let args = ["--sets", "1", "--passes", "2", "--accel", "200", "--json"];
    let o = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .current_dir(&d)
        .arg("simulate-3d")
        .args(args)
        .output()
        .unwrap();
    let default = json(&o);
    let tree = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/profile_03_months.csv"
    );
    let mut given = args.to_vec();
    given.extend(["--profile", tree]);
    let explicit = json(&run(&given));
    assert_eq!(default["growth_rate"], explicit["growth_rate"]);
    assert_eq!(default["set_growth_rates"], explicit["set_growth_rates"]);
    assert!(
        default["profile"].as_str().unwrap().contains("embedded"),
        "{}",
        default["profile"]
    );
}

#[test]
fn small_amplitude_json() {
    let v = json(&run(&["--small-amplitude", "--json"]));
    for case in ["site_contact", "decoupled"] {
        for key in [
            "peak_wavelength_3d_m",
            "peak_wavelength_2d_m",
            "growth_3d",
            "growth_2d",
            "growth_2d_frozen",
        ] {
            assert!(!v[case][key].is_null(), "{case}.{key}");
        }
    }
    // The decoupled 3D model (full sliding: no contact damping, so the frozen-creepage
    // limit of Eq. 18 applies) is the 2D model (see sim3d::linear's test): same peak.
    assert_eq!(
        v["decoupled"]["peak_wavelength_3d_m"],
        v["decoupled"]["peak_wavelength_2d_frozen_m"]
    );
    // At the site contact the constant-force Eq. 19 follows the 3D shape (issue 13).
    let corr = v["site_contact"]["shape_correlation_3d_2d"]
        .as_f64()
        .unwrap();
    assert!(corr >= 0.8, "{corr}");
    // Speed-averaged rows of the three models: each reported rate is the maximum of
    // its reported spectrum, and the ratio is their quotient.
    let models = v["speed_averaged"].as_array().expect("speed_averaged");
    assert_eq!(models.len(), 3);
    for m in models {
        let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k}"));
        let max = |k: &str| {
            m[k].as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .fold(f64::MIN, f64::max)
        };
        assert_eq!(f("growth_rate_sd"), max("growth_sd"));
        assert_eq!(f("growth_rate_2sd"), max("growth_2sd"));
        assert!((f("ratio_sd_2sd") - f("growth_rate_sd") / f("growth_rate_2sd")).abs() < 1e-12);
    }
}

/// Runs `args`, asserts a failure, returns stderr.
fn failure(args: &[&str]) -> String {
    let o = run(args);
    assert!(!o.status.success(), "{args:?} accepted");
    stderr(&o)
}

#[test]
fn bad_input_names_the_problem() {
    let d = dir("bad");
    let short = ["--sets", "1", "--passes", "2"];
    let with = |extra: &[&str]| -> Vec<String> {
        extra.iter().chain(&short).map(|s| s.to_string()).collect()
    };
    let fails = |extra: &[&str]| -> String {
        let v = with(extra);
        failure(&v.iter().map(|s| s.as_str()).collect::<Vec<_>>())
    };

    let missing = d.join("nope.csv");
    let e = fails(&["--profile", missing.to_str().unwrap()]);
    assert!(e.contains("nope.csv"), "{e}");

    let bad = d.join("bad.csv");
    std::fs::write(&bad, "distance_m,height_um\n0.000,1.0\n0.001,abc\n").unwrap();
    let e = fails(&["--profile", bad.to_str().unwrap()]);
    assert!(e.contains("bad.csv:3"), "{e}");

    for args in [
        vec!["--sets", "0"],
        vec!["--passes", "1"],
        vec!["--dt-s", "1e-3"],
        vec!["--accel=-5"],
        vec!["--wear-calibration", "0"],
    ] {
        let e = failure(&args);
        let flag = args[0].split('=').next().unwrap();
        assert!(e.contains(flag), "{args:?}: {e}");
    }

    let site = site_with(&d, "peak_friction = 0.6", "peak_friction = -0.6");
    let e = fails(&["--site", site.to_str().unwrap()]);
    assert!(
        e.contains("peak_friction") && e.contains("site.toml"),
        "{e}"
    );
}

#[test]
fn transverse_profiles_set_the_contact_geometry() {
    let d = dir("geometry");
    // Conical tread λ = 0.05 with a flange face of slope 2 from 32 mm; rail crown of
    // 300 mm radius and a gauge face of slope 3 (the library's closed-form test checks
    // the values in detail).
    let mut wheel = String::from("y_mm,z_mm\n");
    for i in -400..=460 {
        let y = i as f64 * 0.1;
        let z = if y < 32.0 {
            0.05 * y
        } else {
            1.6 + 2.0 * (y - 32.0)
        };
        wheel.push_str(&format!("{y:.1},{z:.6}\n"));
    }
    let mut rail = String::from("y_mm,z_mm\n");
    for i in -300..=300 {
        let y = i as f64 * 0.1;
        let z = if y <= 20.0 {
            -(300.0 - (300.0f64 * 300.0 - y * y).sqrt())
        } else {
            -(300.0 - (300.0f64 * 300.0 - 400.0).sqrt()) - 3.0 * (y - 20.0)
        };
        rail.push_str(&format!("{y:.1},{z:.6}\n"));
    }
    let (w, r) = (d.join("wheel.csv"), d.join("rail.csv"));
    std::fs::write(&w, wheel).unwrap();
    std::fs::write(&r, rail).unwrap();
    let (ws, rs) = (w.to_str().unwrap(), r.to_str().unwrap());
    // Placed as `wheel-rail` places them: no inclination, and the taping line over
    // the rail's centre. The gauge point (14 mm below the crown) is on the face at
    // 20 + (14 − 0.667)/3 = 24.444 mm, so the rail's centre lies 717.5 + 24.444 =
    // 741.944 mm from the track centre: flange back 680 + 61.944 mm.
    let v = json(&run(&[
        "--small-amplitude",
        "--json",
        "--wheel-profile",
        ws,
        "--rail-profile",
        rs,
        "--rail-inclination",
        "0",
        "--flange-back-offset-mm",
        "61.944",
    ]));
    let g = &v["contact_geometry"];
    // The 0.1 mm strips of the contact search quantise the radius: 1.5e-3 (the
    // library's closed-form test).
    assert!(
        (g["conicity"].as_f64().unwrap() - 0.05).abs() < 1.5e-3,
        "{g}"
    );
    assert!(
        (g["rail_crown_radius_m"].as_f64().unwrap() / 0.3 - 1.0).abs() < 1e-2,
        "{g}"
    );
    // Speeds without a steady curving state are reported as dropped, all outside
    // the grid that is used, and the mass the end values then stand for is reported
    // too. (Settling from rest stalled at the slowest speeds of this geometry; since
    // every speed starts Newton's method from the anchor's state they have one.)
    let grid: Vec<f64> = v["speed_grid_kmh"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let dropped = v["speed_grid_dropped_kmh"].as_array().unwrap();
    for d in dropped {
        let d = d.as_f64().unwrap();
        assert!(d < grid[0] || d > grid[1], "{d} inside {grid:?}");
    }
    let outside = v["speed_grid_mass_outside_2sd"].as_f64().unwrap();
    assert!((0.0..0.5).contains(&outside), "{outside}");
    // A wheel without a flange: an error naming the file and the reason.
    let flat = d.join("flat.csv");
    std::fs::write(&flat, "y_mm,z_mm\n0,0\n1,0\n2,0\n3,0\n4,0\n5,0\n").unwrap();
    let e = failure(&[
        "--small-amplitude",
        "--wheel-profile",
        flat.to_str().unwrap(),
        "--rail-profile",
        rs,
    ]);
    assert!(e.contains("flat.csv") && e.contains("no flange"), "{e}");
}

#[test]
fn interrupted_mid_set_resumes_with_the_same_bits() {
    let d = dir("interrupt");
    let (a, b) = (d.join("a"), d.join("b"));
    let args = |out: &std::path::Path| -> Vec<String> {
        [
            "--sets", "2", "--passes", "3", "--accel", "200", "--json", "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.to_str().unwrap().to_string()])
        .collect()
    };
    let argv = |v: &[String]| -> Output {
        let refs: Vec<&str> = v.iter().map(|s| s.as_str()).collect();
        run(&refs)
    };
    let whole = json(&argv(&args(&a)));
    // Stopped after 2 of 6 passes: both sets are part-way (one pass each, or two on
    // one), so the checkpoint holds set states, not finished sets.
    let mut stopped = args(&b);
    stopped.extend(["--stop-after".into(), "2".into()]);
    let e = failure(&stopped.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(e.contains("interrupted"), "{e}");
    let ck: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("checkpoint_3d.json")).unwrap())
            .unwrap();
    let states = &ck["payload"]["in_progress"];
    assert!(states.as_array().is_some_and(|p| !p.is_empty()));
    let mut resumed = args(&b);
    resumed.push("--resume".into());
    let rest = json(&argv(&resumed));
    assert_eq!(whole["growth_rate"], rest["growth_rate"]);
    assert_eq!(whole["set_growth_rates"], rest["set_growth_rates"]);
    assert_eq!(
        whole["lateral_frictional_power_fraction"],
        rest["lateral_frictional_power_fraction"]
    );
}

#[test]
fn diagnose_reports_the_steady_state_per_wheel() {
    // Issue 13: the steady curving state wheel by wheel. Checks by hand: the four
    // wheel loads carry the bogie's weight (with the curve's normal acceleration: to
    // 1e-3), the leading high wheel is in flange contact (pure rolling would need
    // 19.8 mm > 8 mm clearance), the lateral creepage is minus the angle of attack,
    // and the flange treatment switches sides in the alternative.
    let v = json(&run(&["--diagnose", "--json"]));
    let st = &v["steady_state"];
    let c = st["contacts"].as_array().expect("contacts");
    assert_eq!(c.len(), 4);
    let treads: f64 = c.iter().map(|x| x["normal_n"].as_f64().unwrap()).sum();
    // The treads and the flange's vertical part (contact angle 1.12 rad from the
    // vertical) carry the 2 x 800 + 4000 + 20000 kg; the curve's normal acceleration
    // g cos θ + V²/R sin θ is g to 0.5 % on the 56.2 mm cant: 2 %.
    let load = treads + c[1]["flange_normal_n"].as_f64().unwrap() * 1.12_f64.cos();
    let weight = 25_600.0 * 9.81;
    assert!((load / weight - 1.0).abs() < 0.02, "{load} vs {weight}");
    assert!(c[1]["flange_normal_n"].as_f64().unwrap() > 0.0);
    for (i, x) in c.iter().enumerate() {
        let attack = st["attack_angle_rad"][i / 2].as_f64().unwrap();
        assert!((x["creep_lat"].as_f64().unwrap() + attack).abs() < 1e-6);
        for k in [
            "contact_damping_ns_per_m",
            "fig16_ratio_max",
            "wear_mm_per_year",
            "lateral_share",
        ] {
            assert!(x[k].as_f64().is_some(), "{k}");
        }
    }
    assert_eq!(v["flange_longitudinal_friction"], true);
    assert_eq!(
        v["alternative_flange_treatment"]["flange_longitudinal_friction"],
        false
    );
    // Without the flange's longitudinal friction the leading low tread loses its
    // braking creep, so its lateral share rises (0.86 -> 0.99 measured).
    let share = |s: &serde_json::Value| s["contacts"][0]["lateral_share"].as_f64().unwrap();
    assert!(share(&v["alternative_flange_treatment"]["steady_state"]) > share(st));
}

#[test]
fn diagnose_without_traffic_reports_no_wear_per_year() {
    // A site without `traffic.wheelset_passes_per_year`: the steady state is still
    // reported, its wear per year is null (not a NaN refused by the JSON guard),
    // and the depth per pass is there.
    let d = dir("no-traffic");
    let site = site_with(&d, "[traffic]\nwheelset_passes_per_year = 353000\n", "");
    let v = json(&run(&[
        "--diagnose",
        "--json",
        "--site",
        site.to_str().unwrap(),
    ]));
    let c = &v["steady_state"]["contacts"][0];
    assert!(c["wear_mm_per_year"].is_null(), "{c}");
    assert!(c["worn_depth_per_wheelset_pass_m"].as_f64().unwrap() > 0.0);
    assert!(v["steady_state"]["wheelset_passes_per_year"].is_null());
}

#[test]
fn compare_reads_both_spreads_over_one_band() {
    // Paired runs (2 sets x 2 bogie passes each, fast): one band for both, fixed from
    // the sd run; the sd run's own default `band` estimate is read over the same band
    // (its peak +/- 1.5 %), so the two must agree exactly.
    let v = json(&run(&[
        "--compare",
        "--sets",
        "2",
        "--passes",
        "2",
        "--accel",
        "200",
        "--json",
    ]));
    let c = &v["comparison"];
    let e = &c["band_energy"];
    assert_eq!(e["same_band"], serde_json::json!(true), "{e}");
    assert_eq!(e["band_sd"], e["band_2sd"]);
    assert_eq!(c["fixed_bin"]["band_sd"], c["fixed_bin"]["band_2sd"]);
    assert_eq!(v["sd"]["sd_scale"], serde_json::json!(1.0));
    assert_eq!(v["two_sd"]["sd_scale"], serde_json::json!(2.0));
    assert_eq!(v["sd"]["growth_rate"], e["growth_rate_sd"]);
    assert_eq!(v["sd"]["estimate_band_m"], e["band_sd"]["wavelength_m"]);
    let (g1, g2) = (
        e["growth_rate_sd"].as_f64().unwrap(),
        e["growth_rate_2sd"].as_f64().unwrap(),
    );
    let r = e["ratio"]["ratio"].as_f64().unwrap();
    assert!((r - g1 / g2).abs() <= 1e-12 * r.abs(), "{r} {g1} {g2}");
    // The uncalibrated rate is the rate over the factor; the paper's ratio is shown.
    let sd = &v["sd"];
    let back =
        sd["growth_rate_uncalibrated"].as_f64().unwrap() * sd["wear_calibration"].as_f64().unwrap();
    assert!((back - g1).abs() <= 1e-12 * g1.abs());
    assert!((c["paper_ratio"].as_f64().unwrap() - 8.8 / 5.4).abs() < 1e-12);
}

#[test]
fn broadband_start_and_band_options() {
    let v = json(&run(&[
        "--broadband",
        "3",
        "--sets",
        "1",
        "--passes",
        "2",
        "--accel",
        "200",
        "--json",
    ]));
    let p = v["profile"].as_str().unwrap();
    assert!(p.contains("broadband") && p.contains("seed 3"), "{p}");
    // A whole number of 0.685 m bays (35).
    assert!((v["loop_length_m"].as_f64().unwrap() - 35.0 * 0.685).abs() < 1e-9);
    let l = v["fastest_growth_wavelength_m"].as_f64().unwrap();
    assert!((0.05..=0.3).contains(&l), "{l}");
    for (args, flag) in [
        (vec!["--band-mm", "20,40"], "--band-mm"),
        (
            vec!["--band-mm", "90,110", "--estimator", "peak"],
            "--band-mm",
        ),
        (
            vec!["--broadband", "1", "--profile", "/nonexistent.csv"],
            "--broadband",
        ),
    ] {
        let e = failure(&args);
        assert!(e.contains(flag), "{args:?}: {e}");
    }
}
