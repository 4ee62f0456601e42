//! What the bad-input sweep of issue 24 (validation/bad_inputs/sweep.py) found, each
//! checked through the binary: an output path that is a FIFO is refused and left a
//! FIFO (the rename used to replace it, and a device the same way when run as root);
//! an empty site file is an error in every command (field printed an internal error);
//! a site without traffic gives `field` null annual rates, not an internal error;
//! options that have no effect without another are errors; a strategies file
//! without a strategy is an error (it screened the baseline alone, silently).

use std::os::unix::fs::FileTypeExt;
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn examples(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    p.to_str().unwrap().to_string()
}

#[test]
fn an_output_that_is_a_fifo_is_refused_and_stays_a_fifo() {
    let d = fresh_dir("fifo");
    let fifo = d.join("g.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo not available: skipped");
        return;
    }
    let o = run(&["growth", "--spectrum-csv", fifo.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_empty_site_file_is_an_error_and_a_site_without_traffic_has_no_annual_rate() {
    let d = fresh_dir("site");
    let empty = d.join("empty.toml");
    std::fs::write(&empty, "# nothing here\n\n").unwrap();
    let campaign = examples("campaign.toml");
    for args in [
        vec!["field", "--campaign", &campaign, "--json", "--site"],
        vec!["growth", "--site"],
        vec!["control", "--site"],
    ] {
        let mut args = args.clone();
        args.push(empty.to_str().unwrap());
        let o = run(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("empty site file") && e.contains("empty.toml"),
            "{e}"
        );
        assert!(!e.contains("Please report"), "{e}");
    }
    let named = d.join("named.toml");
    std::fs::write(&named, "name = \"no traffic\"\n").unwrap();
    let o = run(&[
        "field",
        "--campaign",
        &campaign,
        "--json",
        "--site",
        named.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["annual_rate_fft"].is_null() && v["years_to_limit_fft"].is_null());
    // The growth rate does not depend on traffic: the case-study site's value.
    let with_traffic = run(&["field", "--campaign", &campaign, "--json"]);
    let w: serde_json::Value = serde_json::from_slice(&with_traffic.stdout).unwrap();
    assert_eq!(v["growth_rate_fft"], w["growth_rate_fft"]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn options_without_effect_are_errors_naming_the_option_they_need() {
    let speeds = examples("speeds.csv");
    for (args, needs) in [
        (
            vec!["growth", "--sd-scale", "3"],
            "--sd-scale has no effect without --plot",
        ),
        (
            vec!["growth", "--points", "50"],
            "--points has no effect without --spectrum-csv",
        ),
        (
            vec!["speeds", &speeds, "--bin-kmh", "2"],
            "--bin-kmh has no effect without --plot",
        ),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needs), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_strategies_file_without_a_strategy_is_an_error() {
    let d = fresh_dir("strategies");
    let net = d.join("net");
    let o = run(&[
        "generate-network",
        "--sites",
        "3",
        "--seed",
        "1",
        "--physical-fraction",
        "0",
        "--out",
        net.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let empty = d.join("none.toml");
    std::fs::write(&empty, "# no strategy yet\n").unwrap();
    let out = d.join("out");
    let o = run(&[
        "screen",
        net.join("network.csv").to_str().unwrap(),
        "--strategies",
        empty.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("none.toml") && stderr(&o).contains("no [[strategy]]"));
    assert!(!out.join("results.csv").exists());
    std::fs::remove_dir_all(&d).unwrap();
}
