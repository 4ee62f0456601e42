//! A seeded generator of synthetic networks, for tests and benchmarks.
//!
//! Each site is a curve of radius R (log-uniform 150–2000 m) run at a mean speed
//! giving a total lateral acceleration of 0.6–1.0 m/s² (V = √(aR), 25–120 km/h), with
//! a cant of 70 % of the equilibrium cant (at most 150 mm) and a speed spread of
//! 2–8 km/h. Analytic sites get a site file with a tuned `[model]` drawn about
//! Table 1 (Kb log-normal about 2.4e-6, one or two modes of 600–1500 rad/s,
//! ζ 0.01–0.04, Kc 0.4–1.0). A share of the sites is physical: on the case-study
//! track and vehicle, on design radii of 242, 300 and 400 m with their cant, at
//! speeds near the case study's, so that they share few configurations. The
//! network is synthetic: its numbers describe no real line.

use crate::error::Result;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::fmt::Write as _;

/// What the generator writes: file name → text (the caller writes them).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedNetwork {
    /// `network.csv`, `strategies.toml` and `sites/<id>.toml`, relative paths.
    pub files: Vec<(String, String)>,
    pub analytic_sites: usize,
    pub physical_sites: usize,
}

/// Settings of the generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorSettings {
    pub sites: usize,
    pub seed: u64,
    /// Share of physically modelled sites (0–1).
    pub physical_fraction: f64,
}

/// Largest network the generator writes (files, not a model limit).
pub const MAX_SITES: usize = 1_000_000;

/// The strategies file written beside the network.
pub const STRATEGIES_TOML: &str = "# Synthetic strategies for a generated network.\n\
[[strategy]]\nname = \"spread_x1.5\"\nsd_scale = 1.5\n\n\
[[strategy]]\nname = \"spread_x2\"\nsd_scale = 2.0\n\n\
[[strategy]]\nname = \"spread_x2_half_compliance\"\nsd_scale = 2.0\ncompliance = 0.5\n";

/// A network of `settings.sites` sites, reproducible from the seed.
pub fn generate(settings: GeneratorSettings) -> Result<GeneratedNetwork> {
    crate::error::require_in_range("sites", settings.sites as f64, 1.0, MAX_SITES as f64)?;
    crate::error::require_in_range("physical_fraction", settings.physical_fraction, 0.0, 1.0)?;
    let mut rng = Pcg64::seed_from_u64(settings.seed);
    let mut csv = String::from(
        "site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,sd_kmh,track_type,vehicle_type,site_file\n",
    );
    let mut files = Vec::new();
    let mut physical = 0;
    for i in 0..settings.sites {
        let id = format!("S{:05}", i + 1);
        let length = round(rng.random_range(50.0..800.0), 0);
        let passes = round(rng.random_range(5e4..6e5), -3);
        let sd = round(rng.random_range(2.0..8.0), 1);
        if rng.random::<f64>() < settings.physical_fraction {
            physical += 1;
            let (radius, cant) =
                [(242.0, 56.2), (300.0, 60.0), (400.0, 50.0)][rng.random_range(0..3)];
            let mean = round(rng.random_range(48.0..60.0), 1);
            let sd = round(rng.random_range(3.0..6.0), 1);
            writeln!(
                csv,
                "{id},{radius},{cant},{length},{passes},{mean},{sd},appendix_b,appendix_b,"
            )
            .expect("string");
            continue;
        }
        let radius = round(150.0 * (2000.0f64 / 150.0).powf(rng.random::<f64>()), 0);
        let accel = rng.random_range(0.6..1.0);
        let mean = round(((accel * radius).sqrt() * 3.6).clamp(25.0, 120.0), 1);
        let v = mean / 3.6;
        let cant = round((0.7 * 1.067 * v * v / (9.81 * radius) * 1e3).min(150.0), 1);
        let file = format!("sites/{id}.toml");
        files.push((file.clone(), analytic_site(&id, &mut rng)));
        writeln!(
            csv,
            "{id},{radius},{cant},{length},{passes},{mean},{sd},appendix_b,appendix_b,{file}"
        )
        .expect("string");
    }
    files.insert(0, ("strategies.toml".into(), STRATEGIES_TOML.into()));
    files.insert(0, ("network.csv".into(), csv));
    Ok(GeneratedNetwork {
        files,
        analytic_sites: settings.sites - physical,
        physical_sites: physical,
    })
}

/// A site file with a tuned `[model]` drawn about Table 1.
fn analytic_site(id: &str, rng: &mut Pcg64) -> String {
    let kb = 2.4e-6 * (0.3 * normal(rng)).exp();
    let mut s = format!(
        "# Synthetic site {id} (generate-network): a tuned 2D model drawn about Table 1.\n\
         name = \"{id}\"\n[model]\nkb = {:e}\n",
        round_sig(kb, 3)
    );
    let modes = if rng.random::<f64>() < 0.3 { 2 } else { 1 };
    for _ in 0..modes {
        let omega = round(rng.random_range(600.0..1500.0), 0);
        let zeta = round(rng.random_range(0.01..0.04), 4);
        let kc = round(rng.random_range(0.4..1.0), 3);
        writeln!(
            s,
            "[[model.modes]]\nkc = {kc}\nnatural_frequency_rad_s = {omega}\ndamping_ratio = {zeta}"
        )
        .expect("string");
    }
    s
}

/// A standard normal draw (Box–Muller; one draw per call keeps the stream simple).
fn normal(rng: &mut Pcg64) -> f64 {
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// `x` rounded to `digits` decimals (negative: to tens, hundreds, …).
fn round(x: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    (x * f).round() / f
}

fn round_sig(x: f64, sig: i32) -> f64 {
    let e = x.abs().log10().floor() as i32;
    round(x, sig - 1 - e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::screen::network::Network;
    use std::path::Path;

    fn settings(sites: usize, seed: u64) -> GeneratorSettings {
        GeneratorSettings {
            sites,
            seed,
            physical_fraction: 0.1,
        }
    }

    #[test]
    fn same_seed_same_files_other_seed_other_files() {
        let a = generate(settings(50, 7)).unwrap();
        assert_eq!(a, generate(settings(50, 7)).unwrap());
        assert_ne!(a.files, generate(settings(50, 8)).unwrap().files);
        assert_eq!(a.analytic_sites + a.physical_sites, 50);
        assert_eq!(a.files.len(), 2 + a.analytic_sites);
    }

    /// The generated files are valid inputs: the network parses without bad rows,
    /// every site file loads with a [model], the strategies parse.
    #[test]
    fn generated_files_are_valid_inputs() {
        let g = generate(settings(200, 3)).unwrap();
        let text = |name: &str| &g.files.iter().find(|f| f.0 == name).unwrap().1;
        let n = Network::from_csv_str(text("network.csv"), Path::new("gen/network.csv")).unwrap();
        assert_eq!(n.sites.len(), 200);
        assert!(n.bad_rows.is_empty(), "{:?}", n.bad_rows);
        for (name, body) in g.files.iter().filter(|f| f.0.starts_with("sites/")) {
            let s = crate::site::Site::from_toml_str(body, name, Path::new(".")).unwrap();
            assert!(s.model.is_some(), "{name}");
        }
        let st =
            crate::screen::strategy::parse_strategies(text("strategies.toml"), Path::new("s.toml"))
                .unwrap();
        assert_eq!(st.len(), 4);
        assert!(generate(settings(0, 1)).is_err());
    }
}
