//! Long runs through the binary (issue 12 §5): checkpoints by passes and by time with
//! an early first one, kill -9 at seeded random moments of a 2D and a 3D run (the
//! resumed result bit-identical to an uninterrupted run), a checkpoint never
//! discarded silently, damaged or hand-edited checkpoints refused cleanly, no stale
//! temporaries, and inputs validated before the first pass.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-ckpt-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

/// Runs and asserts a clean failure (exit 1 with a message, not a panic); returns stderr.
fn refused(args: &[String]) -> String {
    let o = bin().args(args).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// The 2D test profile: 100 mm sinusoid plus a deterministic ripple, 1 mm spacing.
fn write_profile(path: &Path, n: usize, spacing_m: f64) {
    let mut s = String::from("distance_m,height_um\n");
    for i in 0..n {
        let x = i as f64 * spacing_m;
        let h =
            (2.0 * std::f64::consts::PI * x / 0.1).sin() + 0.2 * ((i * 7919) % 13) as f64 / 13.0;
        s.push_str(&format!("{x:.6},{h:.6}\n"));
    }
    std::fs::write(path, s).unwrap();
}

/// SplitMix64: the seeded source of the kill moments.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn modified(path: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// Runs `args` to completion through `kills` kill -9s. Each attempt resumes from the
/// checkpoint when one is there, and is killed at a seeded random moment after it has
/// written a checkpoint of its own: a delay drawn uniformly from 0–40 % of `full`
/// (the uninterrupted run's wall time), so that the kill falls anywhere in a pass or
/// a checkpoint write and always leaves progress to resume. Returns how many
/// attempts resumed.
fn run_through_kills(
    args: &[String],
    checkpoint: &Path,
    full: Duration,
    kills: usize,
    seed: u64,
) -> usize {
    let mut rng = seed;
    let mut resumed = 0;
    for attempt in 0..=kills {
        let mut cmd = bin();
        cmd.args(args).stdout(Stdio::null()).stderr(Stdio::null());
        if checkpoint.exists() {
            cmd.arg("--resume");
            resumed += 1;
        }
        if attempt == kills {
            assert!(cmd.status().unwrap().success(), "last attempt failed");
            return resumed;
        }
        let u = (splitmix(&mut rng) >> 11) as f64 / (1u64 << 53) as f64;
        let before = modified(checkpoint);
        let mut child = cmd.spawn().unwrap();
        let mut deadline: Option<Instant> = None;
        loop {
            if let Some(status) = child.try_wait().unwrap() {
                assert!(status.success(), "attempt {attempt} failed");
                return resumed; // finished before its kill moment
            }
            match deadline {
                None if modified(checkpoint).is_some_and(|m| Some(m) != before) => {
                    deadline = Some(Instant::now() + full.mul_f64(0.4 * u));
                }
                Some(t) if Instant::now() >= t => break,
                _ => {}
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        child.kill().unwrap(); // SIGKILL on unix
        child.wait().unwrap();
    }
    resumed
}

/// The files of `dir` (and its `snapshots/`), sorted, with their bytes; JSON files
/// without the keys that name the folder.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    for d in [dir.to_path_buf(), dir.join("snapshots")] {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if !p.is_file() {
                continue;
            }
            let mut bytes = std::fs::read(&p).unwrap();
            if p.file_name().unwrap() == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                v.as_object_mut().unwrap().remove("profile_final");
                bytes = v.to_string().into_bytes();
            }
            files.push((p.strip_prefix(dir).unwrap().display().to_string(), bytes));
        }
    }
    files.sort();
    files
}

fn names(files: &[(String, Vec<u8>)]) -> Vec<&str> {
    files.iter().map(|f| f.0.as_str()).collect()
}

fn args_2d(profile: &Path, out: &Path, extra: &[&str]) -> Vec<String> {
    let mut v = strings(&[
        "simulate-2d",
        "--profile",
        profile.to_str().unwrap(),
        "--passes",
        "3000",
        "--seed",
        "5",
        "--snapshot-every",
        "250",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    v.extend(strings(extra));
    v
}

#[cfg(unix)]
#[test]
fn kill_9_at_random_moments_of_a_2d_run_resumes_to_the_same_bits() {
    let d = dir("kill2d");
    let p = d.join("p.csv");
    write_profile(&p, 2000, 0.001);
    let full = d.join("full");
    let t0 = Instant::now();
    let r = bin().args(args_2d(&p, &full, &[])).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    let took = t0.elapsed();
    let part = d.join("part");
    // A checkpoint every 50 passes (of 3000): each attempt leaves one behind.
    let args = args_2d(&p, &part, &["--checkpoint-every-passes", "50"]);
    let resumed = run_through_kills(&args, &part.join("checkpoint.bin"), took, 3, 12);
    eprintln!("2D run of {took:?}: {resumed} attempts resumed after kill -9");
    assert!(resumed >= 1, "every attempt finished before its kill");
    let (a, b) = (contents(&full), contents(&part));
    assert_eq!(names(&a), names(&b));
    for (x, y) in a.iter().zip(&b) {
        assert!(x.1 == y.1, "{} differs", x.0);
    }
}

#[cfg(unix)]
#[test]
fn kill_9_at_random_moments_of_a_3d_run_resumes_to_the_same_bits() {
    let d = dir("kill3d");
    let args = |out: &Path| {
        strings(&[
            "simulate-3d",
            "--sets",
            "2",
            "--passes",
            "2",
            "--accel",
            "200",
            "--quiet",
            "--checkpoint-every-s",
            "0",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let full = d.join("full");
    let t0 = Instant::now();
    let r = bin().args(args(&full)).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    let took = t0.elapsed();
    let part = d.join("part");
    let resumed = run_through_kills(&args(&part), &part.join("checkpoint_3d.json"), took, 2, 7);
    eprintln!("3D run of {took:?}: {resumed} attempts resumed after kill -9");
    assert!(resumed >= 1, "every attempt finished before its kill");
    let (a, b) = (contents(&full), contents(&part));
    assert_eq!(names(&a), names(&b));
    for (x, y) in a.iter().zip(&b) {
        assert!(x.1 == y.1, "{} differs", x.0);
    }
}

#[cfg(unix)]
#[test]
fn the_first_2d_checkpoint_comes_within_seconds() {
    let d = dir("first");
    let p = d.join("p.csv");
    write_profile(&p, 4000, 0.001);
    let out = d.join("out");
    // Far more passes than the test waits for; default checkpoint options.
    let args = strings(&[
        "simulate-2d",
        "--profile",
        p.to_str().unwrap(),
        "--passes",
        "100000000",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let mut child = bin()
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let ck = out.join("checkpoint.bin");
    let t0 = Instant::now();
    // 2 s by design; 20 s leaves room for a loaded machine, and is still below the
    // old 30 s interval.
    while !ck.exists() && t0.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(ck.exists(), "no checkpoint after {:?}", t0.elapsed());
    // It is a valid checkpoint: the resumed run continues (and stops after one pass).
    let mut resume = args.clone();
    resume.extend(strings(&["--resume", "--stop-after", "1"]));
    let e = refused(&resume);
    assert!(e.contains("interrupted after"), "{e}");
}

/// A hand edit of a set state in a checkpoint.
type Edit = fn(&mut serde_json::Value);

/// Replaces the checkpoint's payload and writes a valid checksum (FNV-1a of the
/// payload text), so that the structural check, not the checksum, must catch it.
fn reseal_3d(payload: &serde_json::Value) -> String {
    let text = payload.to_string();
    let sum = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{{\"checksum\":\"{sum:016x}\",\"payload\":{text}}}")
}

#[test]
fn a_3d_checkpoint_is_validated_and_never_discarded_silently() {
    let d = dir("valid3d");
    let out = d.join("out");
    let base = strings(&[
        "simulate-3d",
        "--sets",
        "2",
        "--passes",
        "2",
        "--accel",
        "200",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let with = |extra: &[&str]| -> Vec<String> {
        let mut v = base.clone();
        v.extend(strings(extra));
        v
    };
    // --resume with nothing to resume is refused.
    let e = refused(&with(&["--resume"]));
    assert!(e.contains("no checkpoint"), "{e}");
    // One pass done in one set: the checkpoint holds a set state.
    let e = refused(&with(&["--stop-after", "1"]));
    assert!(e.contains("interrupted"), "{e}");
    let ck = out.join("checkpoint_3d.json");
    let original = std::fs::read_to_string(&ck).unwrap();
    // Without --resume the checkpoint is neither used nor discarded.
    let e = refused(&base);
    assert!(e.contains("--overwrite") && e.contains("--resume"), "{e}");
    assert_eq!(std::fs::read_to_string(&ck).unwrap(), original);
    // Other options: refused, not mixed.
    let mut other = with(&["--resume"]);
    other[6] = "300".into();
    let e = refused(&other);
    assert!(e.contains("different run"), "{e}");
    // A changed byte fails the checksum.
    let at = original.len() / 2;
    let mut flipped = original.clone().into_bytes();
    flipped[at] = if flipped[at] == b'1' { b'2' } else { b'1' };
    std::fs::write(&ck, &flipped).unwrap();
    let e = refused(&with(&["--resume"]));
    assert!(
        e.contains("corrupt") && e.contains("checkpoint_3d.json"),
        "{e}"
    );
    // Hand edits with a valid checksum fail the structural check, without a panic.
    let payload: serde_json::Value = serde_json::from_str(
        original
            .split_once(",\"payload\":")
            .unwrap()
            .1
            .strip_suffix('}')
            .unwrap(),
    )
    .unwrap();
    assert!(payload["in_progress"]
        .as_array()
        .is_some_and(|p| !p.is_empty()));
    let edits: [(&str, Edit); 4] = [
        ("done = 0, rails_low truncated", |s| {
            s["done"] = 0.into();
            s["rails_low"].as_array_mut().unwrap().truncate(10);
        }),
        ("done = 99", |s| s["done"] = 99.into()),
        ("empty arrays", |s| {
            s["rails_low"] = serde_json::json!([]);
            s["log_amplitude"] = serde_json::json!([]);
        }),
        ("other speeds", |s| s["speeds_m_s"][0] = 20.0.into()),
    ];
    for (what, edit) in edits {
        let mut p = payload.clone();
        edit(&mut p["in_progress"][0]);
        std::fs::write(&ck, reseal_3d(&p)).unwrap();
        let e = refused(&with(&["--resume"]));
        assert!(e.contains("does not fit"), "{what}: {e}");
    }
    // The untouched checkpoint resumes to the uninterrupted result.
    std::fs::write(&ck, &original).unwrap();
    // Leftovers of a write killed half-way are removed.
    std::fs::write(out.join(".checkpoint_3d.tmp.json"), "{\"checks").unwrap();
    let o = bin().args(with(&["--resume"])).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(!ck.exists() && !out.join(".checkpoint_3d.tmp.json").exists());
    let whole_dir = d.join("whole");
    let mut whole = base.clone();
    *whole.last_mut().unwrap() = whole_dir.to_str().unwrap().into();
    let o = bin().args(&whole).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let whole: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["growth_rate", "set_growth_rates", "dominant_wavelength_m"] {
        assert_eq!(whole[k], resumed[k], "{k}");
    }
    // --overwrite discards a checkpoint and starts afresh.
    std::fs::write(&ck, &original).unwrap();
    let o = bin().args(with(&["--overwrite"])).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!ck.exists());
}

#[test]
fn a_2d_checkpoint_is_validated_and_never_discarded_silently() {
    let d = dir("valid2d");
    let p = d.join("p.csv");
    write_profile(&p, 2000, 0.001);
    let full = d.join("full");
    let r = bin().args(args_2d(&p, &full, &[])).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    let out = d.join("out");
    let base = args_2d(&p, &out, &[]);
    let with = |extra: &[&str]| -> Vec<String> {
        let mut v = base.clone();
        v.extend(strings(extra));
        v
    };
    let e = refused(&with(&["--stop-after", "1234"]));
    assert!(e.contains("--resume"), "{e}");
    let ck = out.join("checkpoint.bin");
    let original = std::fs::read(&ck).unwrap();
    // Without --resume: refused, the checkpoint kept as it was.
    let e = refused(&base);
    assert!(
        e.contains("--overwrite") && e.contains("checkpoint.bin"),
        "{e}"
    );
    assert_eq!(std::fs::read(&ck).unwrap(), original);
    // A flipped bit in the saved profile fails the checksum (every byte: unit test).
    let mut flipped = original.clone();
    flipped[100] ^= 0x04;
    std::fs::write(&ck, &flipped).unwrap();
    let e = refused(&with(&["--resume"]));
    assert!(
        e.contains("checksum") && e.contains("checkpoint.bin"),
        "{e}"
    );
    // Leftovers of writes killed half-way (checkpoint and snapshot) are removed.
    std::fs::write(&ck, &original).unwrap();
    let stale = [
        out.join(".checkpoint.tmp.bin"),
        out.join("snapshots/.profile_0000001250.tmp.csv"),
    ];
    for s in &stale {
        std::fs::write(s, "half").unwrap();
    }
    let r = bin().args(with(&["--resume"])).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    for s in &stale {
        assert!(!s.exists(), "{} left behind", s.display());
    }
    assert!(!ck.exists());
    assert_eq!(contents(&full), contents(&out));
    // --overwrite discards a checkpoint and starts afresh, to the same result.
    std::fs::write(&ck, &original).unwrap();
    let r = bin().args(with(&["--overwrite"])).output().unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    assert_eq!(contents(&full), contents(&out));
    // --resume with nothing to resume is refused.
    let e = refused(&with(&["--resume"]));
    assert!(e.contains("no checkpoint"), "{e}");
}

#[test]
fn a_profile_at_1_m_fails_before_any_pass_naming_the_file() {
    let d = dir("coarse");
    // 60 m at 1 m: no wavelength of the 30-300 mm (2D) or 50-300 mm (3D) band.
    let p = d.join("coarse.csv");
    write_profile(&p, 60, 1.0);
    let out = d.join("out2d");
    // Ten million passes: a run that started would not end within the test.
    let e = refused(&strings(&[
        "simulate-2d",
        "--profile",
        p.to_str().unwrap(),
        "--passes",
        "10000000",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(e.contains("coarse.csv") && e.contains("band"), "{e}");
    assert!(!out.join("snapshots").exists(), "the run started");
    let out = d.join("out3d");
    let e = refused(&strings(&[
        "simulate-3d",
        "--profile",
        p.to_str().unwrap(),
        "--sets",
        "1",
        "--passes",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(e.contains("coarse.csv") && e.contains("band"), "{e}");
    assert!(!out.join("checkpoint_3d.json").exists());
}

#[test]
fn bad_checkpoint_options_are_refused() {
    let d = dir("opts");
    let p = d.join("p.csv");
    write_profile(&p, 500, 0.001);
    for (flag, value) in [
        ("--checkpoint-every-s", "nan"),
        ("--checkpoint-every-s", "-1"),
        ("--checkpoint-every-passes", "0"),
    ] {
        let out = d.join("out");
        let mut args = args_2d(&p, &out, &[]);
        args.push(format!("{flag}={value}"));
        let e = refused(&args);
        assert!(e.contains(flag), "{flag} {value}: {e}");
    }
}
