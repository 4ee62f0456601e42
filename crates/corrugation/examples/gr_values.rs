//! Gr of 4,300 site-strategies, timed on one thread, values dumped, to compare two
//! builds of the growth rate: the 1,000-site generated network (seed 1) × its four
//! strategies, and 300 other sites (1-3 modes; normal, three-normal mixture, KDE of
//! log-normal speeds, uniform, constant). `REPS=6 cargo run --release --example
//! gr_values -- OUT.txt` (REPS-1 untimed warm-up passes); compare the files of two
//! builds line by line (Gr, lambda, edge flag).
use corrugation::growth::{GrowthModel, Mode, WavelengthRange};
use corrugation::screen::generate::{generate, GeneratorSettings};
use corrugation::screen::network::{Network, RowSpeed};
use corrugation::screen::strategy::parse_strategies;
use corrugation::speed::{Empirical, SpeedDistribution};
use rand::{Rng, SeedableRng};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

fn main() {
    let out = std::env::args().nth(1).unwrap_or("gr_values.txt".into());
    let g = generate(GeneratorSettings {
        sites: 1000,
        seed: 1,
        physical_fraction: 0.0,
    })
    .unwrap();
    let text = |n: &str| g.files.iter().find(|f| f.0 == n).unwrap().1.clone();
    let net = Network::from_csv_str(&text("network.csv"), Path::new("network.csv")).unwrap();
    let st = parse_strategies(&text("strategies.toml"), Path::new("s.toml")).unwrap();
    let mut cases: Vec<(GrowthModel, SpeedDistribution)> = Vec::new();
    for row in &net.sites {
        let f = row.site_file.as_ref().unwrap().display().to_string();
        let s = corrugation::site::Site::from_toml_str(&text(&f), &f, Path::new(".")).unwrap();
        let RowSpeed::Normal { mean_kmh, sd_kmh } = row.speed else {
            panic!()
        };
        let d = SpeedDistribution::normal(mean_kmh / 3.6, sd_kmh / 3.6).unwrap();
        for s2 in &st {
            cases.push((s.model.clone().unwrap(), s2.apply(&d).unwrap()));
        }
    }
    let n_gen = cases.len();
    // Other sites: mixtures, 1-3 modes, empirical (lognormal speeds), uniform, constant.
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    for i in 0..300 {
        let nm = 1 + i % 3;
        let modes: Vec<Mode> = (0..nm)
            .map(|k| {
                Mode::new(
                    k,
                    rng.random_range(0.3..1.2),
                    rng.random_range(500.0..2500.0),
                    rng.random_range(0.005..0.06),
                )
                .unwrap()
            })
            .collect();
        let m = GrowthModel::new(2.4e-6 * rng.random_range(0.3..3.0), modes).unwrap();
        let mean: f64 = rng.random_range(8.0..33.0);
        let d = match i % 5 {
            0 => SpeedDistribution::normal(mean, mean * rng.random_range(0.02..0.25)).unwrap(),
            1 => SpeedDistribution::mixture(vec![
                (0.4, SpeedDistribution::normal(mean, 1.0).unwrap()),
                (0.6, SpeedDistribution::normal(mean * 1.3, 2.0).unwrap()),
                (0.2, SpeedDistribution::normal(mean * 0.7, 0.8).unwrap()),
            ])
            .unwrap(),
            2 => {
                let sp: Vec<f64> = (0..400)
                    .map(|_| {
                        let z: f64 =
                            rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng);
                        mean * (0.12 * z).exp()
                    })
                    .collect();
                SpeedDistribution::Empirical(Empirical::from_speeds(&sp).unwrap())
            }
            3 => SpeedDistribution::uniform(mean * 0.8, mean * 1.2).unwrap(),
            _ => SpeedDistribution::constant(mean).unwrap(),
        };
        cases.push((m, d));
    }
    let range = WavelengthRange::default();
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(1);
    for _ in 1..reps {
        for (m, d) in &cases {
            std::hint::black_box(m.growth_rate(d, range).unwrap());
        }
    }
    let t = Instant::now();
    let mut res = Vec::with_capacity(cases.len());
    for (m, d) in &cases[..n_gen] {
        res.push(m.growth_rate(d, range).unwrap());
    }
    let dt = t.elapsed().as_secs_f64();
    let t2 = Instant::now();
    for (m, d) in &cases[n_gen..] {
        res.push(m.growth_rate(d, range).unwrap());
    }
    let dt2 = t2.elapsed().as_secs_f64();
    eprintln!("generated: {n_gen} in {dt:.4} s = {:.1} us each ({:.0}/s one thread); others {} in {dt2:.4} s", dt / n_gen as f64 * 1e6, n_gen as f64 / dt, cases.len() - n_gen);
    let mut f = std::fs::File::create(out).unwrap();
    for r in &res {
        writeln!(
            f,
            "{:e} {:e} {}",
            r.growth_rate, r.dominant_wavelength_m, r.peak_at_range_edge
        )
        .unwrap();
    }
}
