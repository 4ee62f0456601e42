//! `initial_roughness` through the binary (`control`, `plan`, `screen`): the start
//! against the closed form of a band level, the time to the limit against the
//! exponential growth, the option against the site key and the network column, and
//! bad values refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// The stderr of a refused run (exit status not 0).
fn refused(args: &[&str]) -> String {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} was accepted");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("corr-rough-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn case_study_toml() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../corrugation/data/case_study_site.toml");
    std::fs::read_to_string(p).unwrap()
}

/// The case-study site with `initial_roughness = value` (TOML text).
fn site_with(dir: &Path, value: &str) -> PathBuf {
    let p = dir.join(format!("site_{}.toml", dir.read_dir().unwrap().count()));
    std::fs::write(
        &p,
        format!("initial_roughness = {value}\n{}", case_study_toml()),
    )
    .unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// √2·10^(L/20) µm: the amplitude of the sinusoid whose rms is the level L dB re 1 µm.
fn amplitude_um(level_db: f64) -> f64 {
    2f64.sqrt() * 10f64.powf(level_db / 20.0)
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn control_starts_from_the_roughness_option_or_key() {
    let dir = fresh_dir("control");
    let level = -3.0;
    let by_option = json(&["control", "--initial-roughness", "-3", "--json"]);
    let a0 = amplitude_um(level);
    // JSON keeps every digit; the closed form is one pow and one product.
    assert!(rel(f(&by_option["initial_amplitude_um"]), a0) < 1e-14);
    assert_eq!(by_option["initial_amplitude_source"], "initial_roughness");
    // Exponential growth compounded per pass: n = ln(A_lim/A0)/ln(1 + Gr).
    let gr = f(&by_option["baseline"]["growth_rate"]);
    let n = (100.0 / a0).ln() / gr.ln_1p();
    assert!(rel(f(&by_option["baseline"]["passes_to_limit"]), n) < 1e-12);
    let site = site_with(&dir, "-3");
    let by_key = json(&["control", "--site", s(&site), "--json"]);
    for k in [
        "baseline",
        "controlled",
        "initial_amplitude_um",
        "initial_amplitude_source",
    ] {
        assert_eq!(by_key[k], by_option[k], "{k}");
    }
    assert_eq!(by_key["initial_roughness_origin"], "site file");
    // A spectrum: read at the baseline's dominant wavelength; option = key.
    let spec = json(&[
        "control",
        "--initial-roughness",
        "cnossos-average",
        "--json",
    ]);
    let keyed = site_with(&dir, "\"cnossos-average\"");
    let spec_key = json(&["control", "--site", s(&keyed), "--json"]);
    assert_eq!(
        spec["initial_amplitude_um"],
        spec_key["initial_amplitude_um"]
    );
    assert_eq!(
        spec["initial_roughness_wavelength_m"],
        spec["baseline"]["dominant_wavelength_m"]
    );
    // A given amplitude wins over the site key; nothing given: 5 µm.
    let given = json(&[
        "control",
        "--site",
        s(&site),
        "--initial-amplitude-um",
        "7",
        "--json",
    ]);
    assert_eq!(given["initial_amplitude_um"], 7.0);
    assert_eq!(given["initial_amplitude_source"], "given");
    let default = json(&["control", "--json"]);
    assert_eq!(default["initial_amplitude_um"], 5.0);
    assert_eq!(default["initial_amplitude_source"], "default");
}

#[test]
fn plan_starts_from_the_roughness_option_or_key() {
    let dir = fresh_dir("plan");
    let rate = [
        "--growth-rate",
        "8e-6",
        "--growth-rate-ci95",
        "6e-6,1e-5",
        "--samples",
        "200",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a = vec!["plan"];
        a.extend_from_slice(extra);
        a.extend_from_slice(&rate);
        json(&a)
    };
    let by_option = with(&["--initial-roughness", "0"]);
    assert!(rel(f(&by_option["initial_amplitude_um"]), amplitude_um(0.0)) < 1e-14);
    let site = site_with(&dir, "0");
    let by_key = with(&["--site", s(&site)]);
    assert_eq!(
        by_key["initial_amplitude_um"],
        by_option["initial_amplitude_um"]
    );
    assert_eq!(by_key["strategies"], by_option["strategies"]);
    assert_eq!(with(&[])["initial_amplitude_source"], "default");
}

/// A network with a row level, a site-file key, and rows with neither: the row
/// column first, then the site file, then --initial-roughness, then 5 µm; each
/// site's grind interval is ln(A_lim/A0)/ln(1 + Gr)/passes a year.
#[test]
fn screen_takes_the_row_then_the_site_file_then_the_option() {
    let dir = fresh_dir("screen");
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, case_study_toml()).unwrap();
    let keyed = site_with(&dir, "2");
    let net = dir.join("network.csv");
    std::fs::write(
        &net,
        format!(
            "site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,sd_kmh,\
             track_type,vehicle_type,site_file,initial_roughness\n\
             row,242,56.2,300,353000,54.7,4.6,appendix_b,appendix_b,{p},-3\n\
             key,242,56.2,300,353000,54.7,4.6,appendix_b,appendix_b,{k},\n\
             none,242,56.2,300,353000,54.7,4.6,appendix_b,appendix_b,{p},\n",
            p = s(&plain),
            k = s(&keyed)
        ),
    )
    .unwrap();
    let screen = |out: &str, extra: &[&str]| {
        let o = dir.join(out);
        let mut a = vec!["screen", s(&net), "--out", s(&o), "--json", "--quiet"];
        a.extend_from_slice(extra);
        let v = json(&a);
        let sites = v["sites"].as_array().unwrap().clone();
        move |id: &str| {
            sites
                .iter()
                .find(|x| x["site_id"] == id)
                .unwrap_or_else(|| panic!("no site {id}"))
                .clone()
        }
    };
    let plain_run = screen("a", &[]);
    let opt_run = screen("b", &["--initial-roughness", "6"]);
    for (site, level, source) in [
        (plain_run("row"), Some(-3.0), "initial_roughness"),
        (plain_run("key"), Some(2.0), "initial_roughness"),
        (plain_run("none"), None, "default"),
        (opt_run("row"), Some(-3.0), "initial_roughness"),
        (opt_run("none"), Some(6.0), "initial_roughness"),
    ] {
        let a0 = level.map_or(5.0, amplitude_um);
        assert!(rel(f(&site["initial_amplitude_um"]), a0) < 1e-14, "{site}");
        assert_eq!(site["initial_amplitude_source"], source);
        let b = &site["strategies"][0];
        let years = (100.0 / a0).ln() / f(&b["growth_rate"]).ln_1p() / 353000.0;
        // Same formula, other operation order: a few ulps.
        assert!(rel(f(&b["grind_interval_years"]), years) < 1e-12, "{site}");
    }
    assert!(opt_run("none")["initial_roughness"]
        .as_str()
        .unwrap()
        .contains("--initial-roughness"));
    let csv = std::fs::read_to_string(dir.join("a/results.csv")).unwrap();
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with("initial_amplitude_um,initial_amplitude_source"));
    // A bad row value is that row's error, with its line.
    std::fs::write(
        &net,
        std::fs::read_to_string(&net)
            .unwrap()
            .replace(",-3\n", ",loud\n"),
    )
    .unwrap();
    let v = json(&[
        "screen",
        s(&net),
        "--out",
        s(&dir.join("c")),
        "--json",
        "--quiet",
        "--allow-failed-sites",
    ]);
    let failure = &v["failures"][0];
    assert_eq!(failure["line"], 2);
    assert!(failure["message"]
        .as_str()
        .unwrap()
        .contains("initial_roughness"));
}

#[test]
fn bad_roughness_values_are_refused() {
    let dir = fresh_dir("bad");
    for bad in ["nan", "inf", "cnossos", "61", ""] {
        let e = refused(&["control", "--initial-roughness", bad]);
        assert!(
            e.contains("initial_roughness") || e.contains("initial-roughness"),
            "{bad}: {e}"
        );
    }
    for bad in ["nan", "-inf", "\"loud\"", "1e3", "true"] {
        let site = site_with(&dir, bad);
        for cmd in ["control", "plan"] {
            let e = refused(&[cmd, "--site", s(&site)]);
            assert!(
                e.contains("initial_roughness") && e.contains(s(&site)),
                "{bad}: {e}"
            );
        }
    }
    for cmd in ["control", "plan"] {
        let e = refused(&[
            cmd,
            "--initial-amplitude-um",
            "5",
            "--initial-roughness",
            "0",
        ]);
        assert!(e.contains("conflict"), "{e}");
    }
    // A start above the limit is refused, naming the start.
    let e = refused(&["control", "--initial-roughness", "60"]);
    assert!(e.contains("--limit-amplitude-um"), "{e}");
}

/// A track type file may give `initial_roughness`: rows of that type that set none
/// (no column value, no site-file key) start from it, before --initial-roughness;
/// a row's own value still wins; a bad value is an error naming the type file.
#[test]
fn a_track_type_gives_the_start_of_its_sites() {
    let dir = fresh_dir("track-type");
    let types = dir.join("types/track");
    std::fs::create_dir_all(&types).unwrap();
    let shipped = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../corrugation/data/types/track/appendix_b.toml"),
    )
    .unwrap();
    let typed = shipped.replacen(
        "name = \"appendix_b\"",
        "name = \"rough\"\ninitial_roughness = 4.0",
        1,
    );
    assert_ne!(typed, shipped, "the shipped type's name line moved");
    std::fs::write(types.join("rough.toml"), &typed).unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, case_study_toml()).unwrap();
    let net = dir.join("network.csv");
    std::fs::write(
        &net,
        format!(
            "site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,sd_kmh,\
             track_type,vehicle_type,site_file,initial_roughness\n\
             typed,242,56.2,300,353000,54.7,4.6,rough,appendix_b,{p},\n\
             row,242,56.2,300,353000,54.7,4.6,rough,appendix_b,{p},-3\n\
             other,242,56.2,300,353000,54.7,4.6,appendix_b,appendix_b,{p},\n",
            p = s(&plain)
        ),
    )
    .unwrap();
    let t = dir.join("types");
    let v = json(&[
        "screen",
        s(&net),
        "--out",
        s(&dir.join("o")),
        "--types",
        s(&t),
        "--initial-roughness",
        "6",
        "--json",
        "--quiet",
    ]);
    let site = |id: &str| {
        v["sites"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["site_id"] == id)
            .unwrap()
            .clone()
    };
    for (id, level, origin) in [
        ("typed", 4.0, "track type"),
        ("row", -3.0, "network row"),
        ("other", 6.0, "--initial-roughness"),
    ] {
        let x = site(id);
        assert!(
            rel(f(&x["initial_amplitude_um"]), amplitude_um(level)) < 1e-14,
            "{x}"
        );
        assert!(
            x["initial_roughness"].as_str().unwrap().contains(origin),
            "{x}"
        );
    }
    std::fs::write(types.join("rough.toml"), typed.replace("= 4.0", "= 99.0")).unwrap();
    let e = refused(&[
        "screen",
        s(&net),
        "--out",
        s(&dir.join("p")),
        "--types",
        s(&t),
        "--quiet",
    ]);
    assert!(
        e.contains("rough.toml") && e.contains("initial_roughness"),
        "{e}"
    );
}
