//! `field` on a campaign by date: the passes follow from the site's traffic and the
//! growth rate is the one of the same campaign written with the passes counted by
//! hand; dates and passes mixed is an error naming the line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-cli-dates-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn field(campaign: &Path, json: bool) -> Output {
    let mut c = bin();
    c.arg("field").arg("--campaign").arg(campaign);
    if json {
        c.arg("--json");
    }
    c.output().unwrap()
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The four example profiles, each with `key = value`.
fn campaign(dir: &Path, name: &str, head: &str, key: &str, values: [&str; 4]) -> PathBuf {
    let mut text = head.to_string();
    for (m, v) in ["00", "03", "06", "09"].iter().zip(values) {
        let file = examples().join(format!("profile_{m}_months.csv"));
        text.push_str(&format!(
            "[[measurement]]\nfile = \"{}\"\n{key} = {v}\n",
            file.display()
        ));
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_campaign_by_date_gives_the_rate_of_the_passes_counted_by_hand() {
    let dir = scratch("rate");
    // Grinding 2025-01-06, measured at 0, 91, 182 and 273 days (Jan 25 + Feb 28 +
    // Mar 31 + 7 = 91, …). The embedded case-study site: 353,000 passes a year, so
    // 91 d → 91·353000/365.25 = 87,947.98 → 87,948; 175,895.96 → 175,896;
    // 263,843.94 → 263,844 (rounded to the pass).
    let dates = campaign(
        &dir,
        "dated.toml",
        "grinding_date = 2025-01-06\n",
        "date",
        ["2025-01-06", "2025-04-07", "2025-07-07", "2025-10-06"],
    );
    let hand = campaign(
        &dir,
        "hand.toml",
        "",
        "wheelset_passes",
        ["0", "87948", "175896", "263844"],
    );
    let (d, h) = (json(&field(&dates, true)), json(&field(&hand, true)));
    // The same records at the same passes: the same fit, bit for bit.
    for key in [
        "growth_rate_fft",
        "growth_rate_third_octave",
        "years_to_limit_fft",
    ] {
        assert_eq!(d[key], h[key], "{key}");
    }
    eprintln!(
        "Gr by date {}, by hand {}",
        d["growth_rate_fft"], h["growth_rate_fft"]
    );
    assert_eq!(d["grinding_date"], "2025-01-06");
    let ms = d["measurements"].as_array().unwrap();
    assert_eq!(ms[3]["date"], "2025-10-06");
    assert_eq!(ms[3]["wheelset_passes"], 263_844);
    assert!(h.get("grinding_date").is_none() && h["measurements"][0].get("date").is_none());
    // The text shows the date beside the passes.
    let text = String::from_utf8(field(&dates, false).stdout).unwrap();
    assert!(
        text.contains("wheelset passes counted from 2025-01-06 at 353000 a year (days / 365.25)"),
        "{text}"
    );
    let row = text.lines().find(|l| l.contains("2025-07-07")).unwrap();
    assert!(row.contains("175896"), "{row}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mixing_dates_and_passes_names_the_line() {
    let dir = scratch("mixed");
    let path = dir.join("mixed.toml");
    let a = examples().join("profile_00_months.csv");
    let b = examples().join("profile_03_months.csv");
    std::fs::write(
        &path,
        format!(
            "[[measurement]]\nfile = \"{}\"\ndate = 2025-01-06\n[[measurement]]\nfile = \"{}\"\nwheelset_passes = 88250\n",
            a.display(),
            b.display()
        ),
    )
    .unwrap();
    let out = field(&path, false);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("mixed.toml:6: gives wheelset_passes where line 3 gives a date"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
