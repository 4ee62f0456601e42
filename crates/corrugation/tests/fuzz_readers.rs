//! Fuzz-style property tests of every file reader (issue 12, "Must show"): arbitrary
//! bytes and mutated valid files must give a clean error or a valid result: no
//! panic, no hang. Bounded for CI: 160 cases per reader and property, inputs of at
//! most a few kB (the whole file runs in about a second in release).
//!
//! Readers: site TOML, campaign TOML, profile CSV, speed-log CSV, receptance CSV,
//! transverse-profile CSV. (Checkpoints are binary formats of the simulations, not
//! parsed in `io`; their validation is tested with the simulations.)

use corrugation::io::{
    read_profile_from, read_receptance_from, read_speed_log_from, read_transverse_profile_from,
    Campaign,
};
use corrugation::site::{Site, CASE_STUDY_SITE_TOML};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

const CASES: u32 = 160;

/// Fragments that parsers treat specially: separators, signs, exponents, non-finite
/// spellings, quoting, TOML structure, huge and tiny numbers, paths.
const TOKENS: &[&str] = &[
    ",",
    "\n",
    "\r\n",
    "\"",
    "#",
    "-",
    "+",
    "e",
    "e-",
    "e308",
    "e-300",
    "1e200",
    "nan",
    "inf",
    "-inf",
    "0",
    "-0",
    ".",
    "..",
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    "mixture",
    "empirical",
    "components",
    "weight = 1",
    "file = \"../x.csv\"",
    "file = \"/etc/passwd\"",
    "\u{0}",
    "\u{feff}",
    "é",
    " ",
    "\t",
    "9999999999999999999999",
    "1_000",
    "0x10",
    "true",
];

/// One edit of a byte string.
#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    Token(usize, usize),
    Duplicate(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Edit::Replace(p, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Edit::Insert(p, b)),
        (any::<usize>(), 1usize..40).prop_map(|(p, n)| Edit::Delete(p, n)),
        (any::<usize>(), any::<usize>()).prop_map(|(p, t)| Edit::Token(p, t)),
        (any::<usize>(), 1usize..80).prop_map(|(p, n)| Edit::Duplicate(p, n)),
    ]
}

/// Applies `edits` to `seed`.
fn mutate(seed: &str, edits: &[Edit]) -> Vec<u8> {
    let mut b = seed.as_bytes().to_vec();
    for e in edits {
        let at = |p: usize, len: usize| if len == 0 { 0 } else { p % (len + 1) };
        match *e {
            Edit::Replace(p, v) if !b.is_empty() => {
                let i = p % b.len();
                b[i] = v;
            }
            Edit::Replace(..) => {}
            Edit::Insert(p, v) => {
                let i = at(p, b.len());
                b.insert(i, v);
            }
            Edit::Delete(p, n) => {
                let i = at(p, b.len()).min(b.len());
                let j = (i + n).min(b.len());
                b.drain(i..j);
            }
            Edit::Token(p, t) => {
                let i = at(p, b.len());
                let tok = TOKENS[t % TOKENS.len()].as_bytes();
                b.splice(i..i, tok.iter().copied());
            }
            Edit::Duplicate(p, n) => {
                let i = at(p, b.len()).min(b.len());
                let j = (i + n).min(b.len());
                let piece = b[i..j].to_vec();
                b.splice(j..j, piece);
            }
        }
    }
    b
}

/// A folder with the files the seed site and campaign name.
/// The data folder the seed sites refer to, written once per test process: the
/// tests run on parallel threads, and rewriting the files while another test reads
/// them (truncate, then write) made `seeds_are_valid` fail at random.
fn data_dir() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("corr-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("speeds.csv"), SPEEDS).unwrap();
        std::fs::write(d.join("a.csv"), PROFILE).unwrap();
        std::fs::write(d.join("b.csv"), PROFILE).unwrap();
        d
    })
    .clone()
}

const SPEEDS: &str = "# log\ntime_s,speed_kmh\n0,50.5\n1,60\n2,48.25\n3,55\n4,1e1\n";
const PROFILE: &str =
    "# p\ndistance_m,height_um\n0,1.5\n0.001,-2\n0.002,3e0\n0.003,0.25\n0.004,-1\n0.005,2\n";
const RECEPTANCE: &str = "# r\nfrequency_hz,real_m_per_n,imag_m_per_n\n10,1e-9,-2e-9\n20,3e-9,-1e-9\n30,2.5e-9,-4e-9\n40,-1e-9,-3e-9\n";
const TRANSVERSE: &str = "y_mm,z_mm\n-30,0.5\n-15,0.1\n0,0\n15,0.2\n30,1.5\n45,8\n";
const CAMPAIGN: &str = "name = \"c\"\n[[measurement]]\nfile = \"a.csv\"\nwheelset_passes = 0\n\n[[measurement]]\nfile = \"b.csv\"\nwheelset_passes = 1000\n";
const MIXTURE_SITE: &str = "name = \"m\"\n[traffic]\nwheelset_passes_per_year = 3e5\n[speed]\ndistribution = \"mixture\"\n[[speed.components]]\nweight = 0.5\ndistribution = \"normal\"\nmean_kmh = 48\nsd_kmh = 3\n[[speed.components]]\nweight = 0.5\ndistribution = \"mixture\"\n[[speed.components.components]]\nweight = 1\ndistribution = \"uniform\"\nmin_kmh = 50\nmax_kmh = 70\n[[speed.components.components]]\nweight = 2\ndistribution = \"empirical\"\nfile = \"speeds.csv\"\n[model]\nkb = 2.4e-6\n[[model.modes]]\nkc = 0.785\nnatural_frequency_rad_s = 850\ndamping_ratio = 0.014\n";

/// A parsed site is usable: finite moments, positive mean.
fn check_site(text: &str, base: &Path) {
    if let Ok(site) = Site::from_toml_str(text, "fuzz.toml", base) {
        if let Some(d) = &site.speed {
            let (m, v) = d.mean_variance();
            assert!(
                m.is_finite() && m > 0.0 && v.is_finite() && v >= 0.0,
                "{d:?}"
            );
        }
        if let Some(model) = &site.model {
            assert!(model.kb.is_finite() && !model.modes.is_empty());
        }
    }
}

fn check_campaign(text: &str, base: &Path) {
    if let Ok(c) = Campaign::from_toml_str(text, &base.join("campaign.toml")) {
        assert!(c.measurements.len() >= 2);
        assert!(c
            .measurements
            .windows(2)
            .all(|w| w[0].wheelset_passes < w[1].wheelset_passes));
    }
}

fn check_csv(bytes: &[u8]) {
    let path = Path::new("fuzz.csv");
    if let Ok(p) = read_profile_from(bytes, path) {
        assert!(p.heights_m.len() >= 2 && p.spacing_m > 0.0);
        assert!(p.heights_m.iter().all(|h| h.is_finite() && h.abs() <= 1.0));
    }
    if let Ok(s) = read_speed_log_from(bytes, path) {
        assert!(s.len() >= 2 && s.iter().all(|v| (0.01..=1000.0).contains(v)));
    }
    if let Ok(r) = read_receptance_from(bytes, path) {
        assert!(r.frequency_hz.windows(2).all(|w| w[1] > w[0]));
        assert!(r
            .receptance_m_per_n
            .iter()
            .all(|z| z.re.is_finite() && z.im.is_finite()));
    }
    if let Ok(t) = read_transverse_profile_from(bytes, path) {
        assert!(t.y_m.windows(2).all(|w| w[1] > w[0]));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn csv_readers_survive_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        check_csv(&bytes);
    }

    #[test]
    fn csv_readers_survive_mutated_files(
        seed in 0usize..4,
        edits in prop::collection::vec(edit(), 1..10),
    ) {
        let seed = [SPEEDS, PROFILE, RECEPTANCE, TRANSVERSE][seed];
        check_csv(&mutate(seed, &edits));
    }

    #[test]
    fn toml_readers_survive_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        let base = data_dir();
        check_site(&text, &base);
        check_campaign(&text, &base);
    }

    #[test]
    fn toml_readers_survive_mutated_files(
        seed in 0usize..3,
        edits in prop::collection::vec(edit(), 1..10),
    ) {
        let base = data_dir();
        let seed = [CASE_STUDY_SITE_TOML, MIXTURE_SITE, CAMPAIGN][seed];
        let bytes = mutate(seed, &edits);
        let text = String::from_utf8_lossy(&bytes);
        check_site(&text, &base);
        check_campaign(&text, &base);
    }
}

#[test]
fn seeds_are_valid() {
    let base = data_dir();
    assert!(Site::from_toml_str(MIXTURE_SITE, "m.toml", &base).is_ok());
    assert!(Campaign::from_toml_str(CAMPAIGN, &base.join("c.toml")).is_ok());
    let p = Path::new("seed.csv");
    assert!(read_profile_from(PROFILE.as_bytes(), p).is_ok());
    assert!(read_speed_log_from(SPEEDS.as_bytes(), p).is_ok());
    assert!(read_receptance_from(RECEPTANCE.as_bytes(), p).is_ok());
    assert!(read_transverse_profile_from(TRANSVERSE.as_bytes(), p).is_ok());
}
