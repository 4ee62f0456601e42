//! `field --en15610` through the binary: a campaign of profiles with spikes and a pit
//! injected at known samples; the report names what the standard's processing removed
//! against what was put in, and the growth rate is the clean campaign's.

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const DX: f64 = 0.001;
const SAMPLES: usize = 10_000;
/// Corrugation 100 mm, 2 → 4 → 8 µm over 0, 1e5, 2e5 passes: Gr = 2^(1/1e5) − 1.
const AMPLITUDES_UM: [f64; 3] = [2.0, 4.0, 8.0];
const PASSES: [u64; 3] = [0, 100_000, 200_000];

/// What is injected: (measurement, first sample, heights µm; < 0 a pit).
const INJECTED: [(usize, usize, &[f64]); 4] = [
    (0, 2025, &[50.0]),
    (1, 5024, &[10.0, 20.0, 10.0]),
    (2, 1025, &[40.0]),
    (2, 7500, &[-30.0]),
];

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-cli-en15610-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Samples 25, 125, … mm are the sinusoid's crests (zero slope): a spike there sits
/// on a flat top. The pit sits on a rising zero crossing (7500): on a crest the
/// noise flips the slope's sign beside it and §7.2 takes the pit's rim for a spike
/// (as the procedure reads: a sign change and r'' < −1e7 µm/m² at the rim).
fn write_profile(path: &Path, amplitude_um: f64, injected: &[(usize, &[f64])], dx: f64) {
    // Plus a uniform ±0.02 µm roughness (a fixed LCG, the same in every record) so
    // that no band is empty: its curvature (≤ 0.08 /m) and slope (≤ 4e-5) are far
    // below the spike thresholds, and the wheel raises it by less than 0.04 µm.
    let mut state = 12345u64;
    let mut noise = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        0.04 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
    };
    let mut h: Vec<f64> = (0..SAMPLES)
        .map(|i| amplitude_um * (TAU * i as f64 * DX / 0.1).sin() + noise())
        .collect();
    for (first, heights) in injected {
        for (k, v) in heights.iter().enumerate() {
            h[first + k] += v;
        }
    }
    let step = (dx / DX).round() as usize;
    let mut text = String::from("distance_m,height_um\n");
    for (i, v) in h.iter().enumerate().step_by(step) {
        text.push_str(&format!("{:.4},{v:.6}\n", i as f64 * DX));
    }
    std::fs::write(path, text).unwrap();
}

/// A campaign of three profiles; `spikes` puts in [`INJECTED`].
fn campaign(dir: &Path, spikes: bool, dx: f64) -> PathBuf {
    let mut toml = String::new();
    for (m, (a, n)) in AMPLITUDES_UM.iter().zip(PASSES).enumerate() {
        let inj: Vec<(usize, &[f64])> = INJECTED
            .iter()
            .filter(|(k, _, _)| spikes && *k == m)
            .map(|&(_, s, h)| (s, h))
            .collect();
        let file = format!("p{m}.csv");
        write_profile(&dir.join(&file), *a, &inj, dx);
        toml.push_str(&format!(
            "[[measurement]]\nfile = \"{file}\"\nwheelset_passes = {n}\n"
        ));
    }
    let path = dir.join("campaign.toml");
    std::fs::write(&path, toml).unwrap();
    path
}

fn field(campaign: &Path, flags: &[&str]) -> Output {
    bin()
        .arg("field")
        .args(flags)
        .arg("--campaign")
        .arg(campaign)
        .output()
        .unwrap()
}

#[test]
fn injected_spikes_and_a_pit_are_what_the_processing_reports() {
    let dir = scratch("spikes");
    let c = campaign(&dir, true, DX);
    let v = json(&field(&c, &["--en15610", "--json"]));
    let ms = v["measurements"].as_array().unwrap();
    for (m, meas) in ms.iter().enumerate() {
        let e = &meas["en15610"];
        let spikes = e["spikes"]["changes"].as_array().unwrap();
        let curv = e["curvature"]["changes"].as_array().unwrap();
        let put_spikes: Vec<_> = INJECTED
            .iter()
            .filter(|(k, _, h)| *k == m && h[0] > 0.0)
            .collect();
        let put_pits: Vec<_> = INJECTED
            .iter()
            .filter(|(k, _, h)| *k == m && h[0] < 0.0)
            .collect();
        eprintln!("measurement {m}: spikes {spikes:?} curvature {curv:?}");
        assert_eq!(spikes.len(), put_spikes.len(), "{m}: {spikes:?}");
        for (s, (_, first, heights)) in spikes.iter().zip(&put_spikes) {
            // The edges are the nearest samples with |r'| < 5e-3 (central
            // differences): the neighbours of the spike still see it, so the edges
            // are two samples out and the line replaces one sample either side.
            let (lo, hi) = (first - 1, first + heights.len());
            assert_eq!(s["first_sample"].as_u64(), Some(lo as u64), "{s}");
            assert_eq!(s["last_sample"].as_u64(), Some(hi as u64), "{s}");
            assert!((s["from_m"].as_f64().unwrap() - lo as f64 * DX).abs() < 1e-12);
            // Largest change = the injected peak over the chord, which joins the
            // edges d = (run + 2)/2 samples either side of the crest, A·k²·d²/2
            // below it (0.063 µm for 8 µm and d = 2 mm); the noise moves the sample
            // and the chord's ends by ≤ 0.02 µm each: 0.045 µm.
            let peak = heights.iter().copied().fold(0.0, f64::max);
            let d = (hi - lo + 2) as f64 / 2.0 * DX;
            let a = AMPLITUDES_UM[m] * 1e-6;
            let expect = peak + a * (TAU / 0.1f64).powi(2) * d * d / 2.0 * 1e6;
            let got = s["largest_change_um"].as_f64().unwrap();
            assert!((got - expect).abs() < 0.045, "{m}: {got} vs {expect}");
        }
        // A pit is not a spike (7.2): the wheel (7.3) bridges it, resting on the
        // higher neighbour, A·k·dx (0.503 µm at 8 µm) up the slope, its lowest point
        // R − √(R² − 1 mm²) = 1.3333 µm below that neighbour. The
        // 2–8 µm sinusoid's own raise, z'²/(2(1/R − z'')) ≤ 0.047 µm, stays under the
        // 0.1 µm reporting threshold: the pit is the only run.
        assert_eq!(curv.len(), put_pits.len(), "{m}: {curv:?}");
        for (r, (_, first, heights)) in curv.iter().zip(&put_pits) {
            assert_eq!(r["first_sample"].as_u64(), Some(*first as u64));
            assert_eq!(r["last_sample"].as_u64(), Some(*first as u64));
            let lift = 0.375 - (0.375f64.powi(2) - DX * DX).sqrt();
            let rim = AMPLITUDES_UM[m] * 1e-6 * (TAU * DX / 0.1).sin();
            let expect = (-heights[0] * 1e-6 - lift + rim) * 1e6;
            let got = r["largest_change_um"].as_f64().unwrap();
            // The noise moves the pit's sample and its rims by ≤ 0.02 µm each.
            assert!((got - expect).abs() < 0.045, "{got} vs {expect}");
        }
        // The standard's bands beside the tool's: difference = the two levels'.
        for b in e["third_octave"].as_array().unwrap() {
            if let Some(t) = b["tool_level_db"].as_f64() {
                let d = b["level_db"].as_f64().unwrap() - t;
                assert!((b["difference_db"].as_f64().unwrap() - d).abs() < 1e-12);
            }
        }
    }
    // Spikes removed, the record is the clean one: Gr = 2^(1e-5) − 1 = 6.9315e-6 to
    // the noise in the peak's line (~3e-4 µm on 2 µm, 1e-3 relative on Gr), and the
    // clean campaign's rate (same noise) to 1e-4: what the chords leave (≤ 0.016 µm
    // on 5 of 10,000 samples).
    let gr = v["growth_rate_fft"].as_f64().unwrap();
    let exact = 2f64.powf(1e-5) - 1.0;
    eprintln!("Gr with --en15610 {gr:e}, exact {exact:e}");
    assert!((gr / exact - 1.0).abs() < 1e-3, "{gr} vs {exact}");
    let clean = json(&field(&campaign(&scratch("clean"), false, DX), &["--json"]));
    let gr_clean = clean["growth_rate_fft"].as_f64().unwrap();
    eprintln!("Gr of the clean campaign {gr_clean:e}");
    assert!((gr / gr_clean - 1.0).abs() < 1e-4, "{gr} vs {gr_clean}");
    let raw = json(&field(&c, &["--json"]));
    eprintln!(
        "Gr with the spikes left in {:e}",
        raw["growth_rate_fft"].as_f64().unwrap()
    );
    // The text report names the runs by position.
    let text = field(&c, &["--en15610"]);
    let out = String::from_utf8_lossy(&text.stdout);
    assert!(
        out.contains("spikes removed (7.2): 1 runs, 5 samples changed: 5.023–5.027 m (20.0"),
        "{out}"
    );
    assert!(out.contains(
        "curvature processing (7.3, R = 0.375 m): 1 runs, 1 samples changed: 7.5 m (29.1"
    ));
    assert!(out.contains("2.024–2.026 m (50.0"), "{out}");
    // Off by default, and each step alone.
    let plain = json(&field(&c, &["--json"]));
    assert!(plain["measurements"][0].get("en15610").is_none());
    let only = json(&field(&c, &["--remove-spikes", "--json"]));
    let e = &only["measurements"][2]["en15610"];
    assert_eq!(e["curvature_processing"], false);
    assert!(e.get("curvature").is_none());
    assert_eq!(e["spikes"]["runs"], 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_record_the_standard_cannot_take_names_the_file() {
    // 2 mm sampling: EN 15610 5.5 asks for 1 mm or less.
    let dir = scratch("coarse");
    let c = campaign(&dir, false, 0.002);
    let out = field(&c, &["--en15610"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("p0.csv") && err.contains("1 mm or less"),
        "{err}"
    );
    // Without the switch the same campaign runs (the tool's pipeline takes 2 mm).
    assert!(field(&c, &["--json"]).status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}
