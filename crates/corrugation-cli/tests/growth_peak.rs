//! Issue 12 §1 through the binary: Gr is the maximum of the command's own
//! `--spectrum-csv` for multi-peaked speed distributions, does not depend on the
//! wavelength range while the peak is inside it, and a maximum on an end of the range
//! is reported (warning on stderr, `peak_at_range_edge` in the JSON).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// (JSON on stdout, stderr) of a successful run.
fn json(args: &[&str]) -> (serde_json::Value, String) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {stderr}");
    let v = serde_json::from_slice(&out.stdout).expect("stdout is one JSON object");
    (v, stderr)
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-gr-peak-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes through a per-thread temporary and a rename: tests on parallel threads
/// write the same site file, and a plain rewrite (truncate, then write) could be
/// read half-written by the other test.
fn write(name: &str, text: &str) -> PathBuf {
    let p = dir().join(name);
    let staged = dir().join(format!("{name}.{:?}.part", std::thread::current().id()));
    std::fs::write(&staged, text).unwrap();
    std::fs::rename(&staged, &p).unwrap();
    p
}

const TABLE1: &str = "[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\n\
                      natural_frequency_rad_s = 850.0\ndamping_ratio = 0.014\n";

fn normal(weight: f64, mean: f64, sd: f64) -> String {
    format!(
        "[[speed.components]]\nweight = {weight}\ndistribution = \"normal\"\n\
         mean_kmh = {mean}\nsd_kmh = {sd}\n"
    )
}

/// The case: a 50/50 mixture of N(48, 3) and N(61, 3.5) km/h, Table 1 mode.
fn two_peak_site() -> PathBuf {
    let text = format!(
        "name = \"two-peak mixture\"\n[speed]\ndistribution = \"mixture\"\n{}{}{TABLE1}",
        normal(0.5, 48.0, 3.0),
        normal(0.5, 61.0, 3.5)
    );
    write("two_peak.toml", &text)
}

/// Four components under two modes.
fn four_component_site() -> PathBuf {
    let text = format!(
        "name = \"four components, two modes\"\n[speed]\ndistribution = \"mixture\"\n\
         {}{}{}{}{TABLE1}[[model.modes]]\nkc = 0.5\nnatural_frequency_rad_s = 1400.0\n\
         damping_ratio = 0.02\n",
        normal(0.3, 32.0, 3.0),
        normal(0.2, 48.0, 2.5),
        normal(0.3, 66.0, 4.0),
        normal(0.2, 85.0, 3.0)
    );
    write("four_components.toml", &text)
}

/// The Table 1 mode moved to 1 Hz: the peak is near 13.5 m, outside the default range.
fn one_hz_site() -> PathBuf {
    write(
        "one_hz.toml",
        "name = \"mode at 1 Hz\"\n[speed]\ndistribution = \"normal\"\nmean_kmh = 54.7\n\
         sd_kmh = 4.6\n[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\n\
         natural_frequency_rad_s = 6.283185307179586\ndamping_ratio = 0.014\n",
    )
}

/// The largest G of a `--spectrum-csv` file and its wavelength.
fn spectrum_max(path: &Path) -> (f64, f64) {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse::<f64>().unwrap(), b.parse::<f64>().unwrap())
        })
        .fold(
            (f64::NAN, f64::NEG_INFINITY),
            |m, p| if p.1 > m.1 { p } else { m },
        )
}

/// Gr against the command's own spectrum: never below its largest sample, and above
/// it by no more than the sampling can miss (4000 points over 10–1000 mm: steps of
/// 1.2e-3 in ln λ against peaks ≳ 0.05 wide, a miss ≲ ½(1.2e-3/0.05)² ≈ 3e-4).
fn assert_gr_is_spectrum_max(site: &Path, name: &str) -> serde_json::Value {
    let csv = dir().join(name);
    let (v, _) = json(&[
        "growth",
        "--site",
        site.to_str().unwrap(),
        "--json",
        "--points",
        "4000",
        "--spectrum-csv",
        csv.to_str().unwrap(),
    ]);
    let gr = v["growth_rate"].as_f64().unwrap();
    let (l, g) = spectrum_max(&csv);
    assert!(
        gr >= g * (1.0 - 1e-9) && gr <= g * (1.0 + 3e-4),
        "{name}: Gr {gr:.6e}, spectrum maximum {g:.6e} at {l} m"
    );
    let lr = v["dominant_wavelength_m"].as_f64().unwrap();
    assert!((lr / l - 1.0).abs() < 0.01, "{name}: {lr} vs {l}");
    assert_eq!(v["peak_at_range_edge"], false);
    v
}

#[test]
fn mixture_gr_is_the_maximum_of_its_own_spectrum() {
    // Issue 12: reported 7.104e-6 at 87.1 mm, spectrum maximum 7.67e-6 at 90.7 mm.
    let v = assert_gr_is_spectrum_max(&two_peak_site(), "two_peak.csv");
    assert!(v["growth_rate"].as_f64().unwrap() > 7.6e-6, "{v}");
    assert_gr_is_spectrum_max(&four_component_site(), "four.csv");
}

#[test]
fn bimodal_speed_log_gr_is_the_maximum_of_its_own_spectrum() {
    // Stopping and express trains: 1500 passes around 45 km/h, 1000 around 68 km/h,
    // drawn by a fixed linear congruential generator and Box–Muller (deterministic).
    let mut state: u64 = 12;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut text = String::from("speed_kmh\n");
    for i in 0..2500 {
        let z = (-2.0 * uniform().ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos();
        let v = if i < 1500 {
            45.0 + 3.5 * z
        } else {
            68.0 + 4.0 * z
        };
        text.push_str(&format!("{v:.2}\n"));
    }
    write("bimodal_speeds.csv", &text);
    let site = write(
        "bimodal.toml",
        &format!(
            "name = \"bimodal log\"\n[speed]\ndistribution = \"empirical\"\n\
             file = \"bimodal_speeds.csv\"\n{TABLE1}"
        ),
    );
    assert_gr_is_spectrum_max(&site, "bimodal.csv");
}

#[test]
fn gr_does_not_depend_on_the_range_while_the_peak_is_inside() {
    // Issue 12: one site gave 3.26e-6, 3.75e-6 or 5.05e-6 depending on the range.
    let site = four_component_site();
    let gr = |lo: &str, hi: &str| {
        let (v, _) = json(&[
            "growth",
            "--site",
            site.to_str().unwrap(),
            "--json",
            "--min-wavelength-mm",
            lo,
            "--max-wavelength-mm",
            hi,
        ]);
        assert_eq!(v["peak_at_range_edge"], false, "{lo}–{hi} mm");
        (
            v["growth_rate"].as_f64().unwrap(),
            v["dominant_wavelength_m"].as_f64().unwrap(),
        )
    };
    let (g0, l0) = gr("10", "1000");
    for (lo, hi) in [("5", "3000"), ("20", "500"), ("30", "300"), ("40", "80")] {
        let (g, l) = gr(lo, hi);
        // The same peak refined to 1e-9 in ln λ: equal to far below 1e-6.
        assert!(
            (g / g0 - 1.0).abs() < 1e-9 && (l / l0 - 1.0).abs() < 1e-6,
            "{lo}–{hi} mm: {g:.9e} at {l} vs {g0:.9e} at {l0}"
        );
    }
}

#[test]
fn maximum_on_the_range_edge_is_reported_by_growth_control_and_compliance() {
    let site = one_hz_site();
    let s = site.to_str().unwrap();
    let (v, err) = json(&["growth", "--site", s, "--json"]);
    assert_eq!(v["peak_at_range_edge"], true, "{v}");
    assert_eq!(v["dominant_wavelength_m"].as_f64().unwrap(), 1.0);
    assert!(
        err.contains("warning") && err.contains("upper end") && err.contains("--max-wavelength-mm"),
        "{err}"
    );
    // Widened, the true peak: Table 1's 8.635e-6 (only V/(λω) matters) at 135 × 100 mm.
    let (v, err) = json(&[
        "growth",
        "--site",
        s,
        "--json",
        "--max-wavelength-mm",
        "100000",
    ]);
    assert_eq!(v["peak_at_range_edge"], false, "{v}");
    assert!(!err.contains("warning"), "{err}");
    let (cs, _) = json(&["growth", "--json"]);
    let ratio = |k: &str| v[k].as_f64().unwrap() / cs[k].as_f64().unwrap();
    assert!((ratio("growth_rate") - 1.0).abs() < 1e-6, "{v} vs {cs}");
    assert!(
        (ratio("dominant_wavelength_m") / (850.0 / (2.0 * std::f64::consts::PI)) - 1.0).abs()
            < 1e-6
    );

    let (v, err) = json(&["control", "--site", s, "--json"]);
    assert_eq!(v["peak_at_range_edge"], true, "{v}");
    assert_eq!(v["baseline"]["peak_at_range_edge"], true, "{v}");
    assert!(err.contains("warning: baseline"), "{err}");
    let (v, err) = json(&["compliance", "--site", s, "--json", "--steps", "3"]);
    assert_eq!(v["peak_at_range_edge"], true, "{v}");
    assert!(v["points"]
        .as_array()
        .unwrap()
        .iter()
        .all(|p| p["peak_at_range_edge"] == true));
    assert!(err.contains("warning: compliance 0 %"), "{err}");
}

#[test]
fn case_study_peak_is_inside_without_warning() {
    for cmd in [
        &["growth", "--json"][..],
        &["control", "--json"],
        &["compliance", "--json", "--steps", "3"],
    ] {
        let (v, err) = json(cmd);
        assert_eq!(v["peak_at_range_edge"], false, "{cmd:?}: {v}");
        assert!(!err.contains("warning"), "{cmd:?}: {err}");
    }
}
