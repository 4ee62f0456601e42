//! Output paths through the binary (issue 12 §5, §6): a command owns its output
//! folder (a reused one never mixes runs) and creates the parent folders of every
//! output path.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-outdir-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn write_profile(path: &Path, n: usize) {
    let mut s = String::from("distance_m,height_um\n");
    for i in 0..n {
        let x = i as f64 * 0.001;
        let h =
            (2.0 * std::f64::consts::PI * x / 0.1).sin() + 0.2 * ((i * 7919) % 13) as f64 / 13.0;
        s.push_str(&format!("{x:.6},{h:.6}\n"));
    }
    std::fs::write(path, s).unwrap();
}

fn simulate_2d(profile: &Path, out: &Path, passes: &str, every: &str) -> Output {
    bin()
        .args(["simulate-2d", "--profile", profile.to_str().unwrap()])
        .args(["--passes", passes, "--snapshot-every", every, "--quiet"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap()
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn a_reused_2d_folder_shows_only_the_new_run() {
    let d = dir("reuse2d");
    let p = d.join("p.csv");
    write_profile(&p, 1000);
    let out = d.join("out");
    ok(simulate_2d(&p, &out, "2000", "500"));
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    ok(simulate_2d(&p, &out, "300", "100"));
    // Exactly the snapshots of the second run (0, 100, 200, 300 passes).
    let expected: Vec<String> = [0, 100, 200, 300]
        .iter()
        .map(|n| format!("profile_{n:010}.csv"))
        .collect();
    assert_eq!(listing(&out.join("snapshots")), expected);
    // Fig. 7a draws this run's profiles, none of the first run's.
    let svg = std::fs::read_to_string(out.join("fig7a_profiles.svg")).unwrap();
    assert!(svg.contains("300 passes"), "no 300-pass curve");
    for old in ["500 passes", "1000 passes", "2000 passes"] {
        assert!(!svg.contains(old), "fig7a shows the earlier run's {old}");
    }
    let history = std::fs::read_to_string(out.join("peak_history.csv")).unwrap();
    assert_eq!(history.lines().count(), 5, "{history}");
    // A file the command does not write is the user's: kept.
    assert!(out.join("notes.txt").exists());
}

#[test]
fn parent_folders_of_output_paths_are_created() {
    // As the README's first example, on a fresh clone: relative paths into a folder
    // that does not exist yet.
    let d = dir("parents");
    ok(bin()
        .current_dir(&d)
        .args(["growth", "--spectrum-csv", "out/g.csv", "--points", "20"])
        .args(["--plot", "out/figs/g"])
        .output()
        .unwrap());
    let text = std::fs::read_to_string(d.join("out/g.csv")).unwrap();
    assert!(text.starts_with("wavelength_m,growth_per_pass\n"));
    assert!(d.join("out/figs/g.svg").is_file() && d.join("out/figs/g.png").is_file());
    ok(bin()
        .current_dir(&d)
        .args(["compliance", "--sd-scale", "2", "--steps", "3"])
        .args(["--plot", "out/compliance/curve"])
        .output()
        .unwrap());
    assert!(d.join("out/compliance/curve.svg").is_file());
    assert!(d.join("out/compliance/curve.png").is_file());
}
