//! `simulate-2d` end to end: outputs, bad input (clear error, non-zero exit), and
//! resume after an interruption giving exactly the uninterrupted result.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-sim2d-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A profile: 100 mm sinusoid plus a deterministic ripple, `n` samples at 1 mm.
fn write_profile(path: &Path, n: usize, spacing: impl Fn(usize) -> f64) {
    let mut s = String::from("distance_m,height_um\n");
    let mut x = 0.0;
    for i in 0..n {
        let h =
            (2.0 * std::f64::consts::PI * x / 0.1).sin() + 0.2 * ((i * 7919) % 13) as f64 / 13.0;
        s.push_str(&format!("{x:.6},{h:.6}\n"));
        x += spacing(i);
    }
    std::fs::write(path, s).unwrap();
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn writes_profile_and_json() {
    let d = dir("ok");
    let p = d.join("p.csv");
    write_profile(&p, 3000, |_| 0.001);
    let out = d.join("out");
    let o = run(&[
        "simulate-2d",
        "--profile",
        p.to_str().unwrap(),
        "--passes",
        "2000",
        "--accel",
        "20",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["passes"].as_f64(), Some(2000.0));
    assert!(v["peak_growth_rate"].as_f64().unwrap().is_finite());
    let text = std::fs::read_to_string(out.join("profile_final.csv")).unwrap();
    assert!(text.starts_with("distance_m,height_um\n"));
    assert_eq!(text.lines().count(), 3001);
    for f in [
        "fig7a_profiles.png",
        "fig7b_peak_growth.svg",
        "peak_history.csv",
        "summary.json",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert!(!out.join("checkpoint.bin").exists());
    // The Hertz option and the periodic path run through the same command.
    for extra in [["--contact", "hertz"], ["--path", "periodic"]] {
        let o = run(&[
            "simulate-2d",
            "--profile",
            p.to_str().unwrap(),
            "--passes",
            "200",
            "--accel",
            "20",
            "--detrend",
            "--out",
            out.to_str().unwrap(),
            "--json",
            extra[0],
            extra[1],
        ]);
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let d = dir("bad");
    let good = d.join("good.csv");
    write_profile(&good, 500, |_| 0.001);
    let uneven = d.join("uneven.csv");
    write_profile(&uneven, 500, |i| if i == 200 { 0.002 } else { 0.001 });
    let zero = d.join("zero.csv");
    std::fs::write(&zero, "speed_kmh\n50\n0\n").unwrap();
    let neg = d.join("neg.csv");
    std::fs::write(&neg, "speed_kmh\n50\n-3\n").unwrap();
    let out = d.join("out");
    let (g, o) = (good.to_str().unwrap(), out.to_str().unwrap());
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--profile", uneven.to_str().unwrap(), "--passes", "10"],
            "non-uniform spacing",
        ),
        (
            vec![
                "--profile",
                g,
                "--passes",
                "10",
                "--speed-log",
                zero.to_str().unwrap(),
            ],
            "zero.csv:3",
        ),
        (
            vec![
                "--profile",
                g,
                "--passes",
                "10",
                "--speed-log",
                neg.to_str().unwrap(),
            ],
            "must be > 0",
        ),
        (vec!["--profile", g, "--passes", "0"], "--passes"),
        (
            vec!["--profile", g, "--passes", "10", "--accel", "0.5"],
            "--accel",
        ),
        (
            vec!["--profile", g, "--passes", "10", "--resume"],
            "checkpoint",
        ),
    ];
    for (args, needle) in cases {
        let mut all = vec!["simulate-2d", "--out", o, "--quiet"];
        all.extend(args);
        let r = run(&all);
        assert!(!r.status.success(), "{all:?} succeeded");
        assert!(stderr(&r).contains(needle), "{all:?}: {}", stderr(&r));
    }
}

#[test]
fn interrupted_run_resumes_to_the_same_bits() {
    let d = dir("resume");
    let p = d.join("p.csv");
    write_profile(&p, 2000, |_| 0.001);
    let base = |out: &Path| -> Vec<String> {
        [
            "simulate-2d",
            "--profile",
            p.to_str().unwrap(),
            "--passes",
            "3000",
            "--seed",
            "5",
            "--snapshot-every",
            "250",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let full = d.join("full");
    let r = bin().args(base(&full)).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    // Interrupted exactly as by Ctrl-C (the same stop flag), at a pass between
    // snapshots and checkpoints.
    let part = d.join("part");
    let r = bin()
        .args(base(&part))
        .args(["--stop-after", "1234"])
        .output()
        .unwrap();
    assert!(
        !r.status.success() && stderr(&r).contains("--resume"),
        "{}",
        stderr(&r)
    );
    assert!(part.join("checkpoint.bin").exists());
    let r = bin().args(base(&part)).arg("--resume").output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    for f in ["profile_final.csv", "peak_history.csv"] {
        assert_eq!(
            std::fs::read(full.join(f)).unwrap(),
            std::fs::read(part.join(f)).unwrap(),
            "{f}"
        );
    }
    // A resume with other arguments is refused.
    let r = bin()
        .args(base(&part))
        .args(["--seed", "6", "--resume"])
        .output()
        .unwrap();
    assert!(!r.status.success());
}

#[cfg(unix)]
#[test]
fn sigint_leaves_a_checkpoint() {
    let d = dir("sigint");
    let p = d.join("p.csv");
    write_profile(&p, 4000, |_| 0.001);
    let out = d.join("out");
    let args = [
        "simulate-2d",
        "--profile",
        p.to_str().unwrap(),
        "--passes",
        "200000",
        "--quiet",
        "--checkpoint-every-s",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ];
    let child = bin()
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let ck = out.join("checkpoint.bin");
    for _ in 0..400 {
        if ck.exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let o = child.wait_with_output().unwrap();
    assert!(!o.status.success(), "run ended before the signal");
    assert!(stderr(&o).contains("checkpoint written"), "{}", stderr(&o));
    assert!(ck.exists());
}
