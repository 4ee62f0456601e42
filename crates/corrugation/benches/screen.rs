//! Benchmarks of network screening (issue: ≥ 10^4 analytic site-strategies/s on 2
//! cores): a generated 1000-site analytic network × 4 strategies (baseline and the
//! generator's three), files read and models built in every iteration as in a run,
//! no result store. Throughput = 4000 / the reported time. The physically based
//! sites' cost is one 3D small-amplitude node (`physical_node_case_study`) times the
//! nodes a configuration needs (15-30 at 2.5 km/h).

use corrugation::screen::catalog::Catalog;
use corrugation::screen::generate::{generate, GeneratorSettings};
use corrugation::screen::network::Network;
use corrugation::screen::physical::{test_loop, NodeCache, PhysicalModel};
use corrugation::screen::store::NoStore;
use corrugation::screen::strategy::parse_strategies;
use corrugation::screen::{screen_network, ScreenInputs, ScreenSettings};
use std::path::PathBuf;

fn main() {
    divan::main();
}

fn generated(sites: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-bench-screen-{sites}"));
    let g = generate(GeneratorSettings {
        sites,
        seed: 1,
        physical_fraction: 0.0,
    })
    .unwrap();
    std::fs::create_dir_all(dir.join("sites")).unwrap();
    for (name, text) in &g.files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir
}

#[divan::bench(sample_count = 10)]
fn analytic_1000_sites_x4_strategies(bencher: divan::Bencher) {
    let dir = generated(1000);
    let network = Network::from_file(&dir.join("network.csv")).unwrap();
    let text = std::fs::read_to_string(dir.join("strategies.toml")).unwrap();
    let strategies = parse_strategies(&text, &dir.join("strategies.toml")).unwrap();
    let catalog = Catalog::shipped();
    let settings = ScreenSettings::default();
    let inputs = ScreenInputs {
        strategies: &strategies,
        strategies_text: &text,
        catalog: &catalog,
        settings: &settings,
    };
    bencher.bench(|| {
        let r = screen_network(
            &network,
            &inputs,
            &NoStore,
            &NodeCache::in_memory(),
            &|_| {},
        );
        assert_eq!(r.results.len(), 1000);
        r
    });
}

#[divan::bench(sample_count = 3)]
fn physical_node_case_study(bencher: divan::Bencher) {
    let m = PhysicalModel::new(&corrugation::site::Site::case_study().raw, 2.5).unwrap();
    let l = test_loop();
    bencher.bench(|| m.compute_node(22, l).unwrap());
}
