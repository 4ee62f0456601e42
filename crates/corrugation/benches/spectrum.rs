//! The Rust side of the Python-overhead measurement (issue 14: ≤ 5 % for a
//! 10^4-point `growth_spectrum` call): G(λ) of the case study on 10^4 log-spaced
//! wavelengths, 10–1000 mm. The Python side is
//! `crates/corrugation-py/benches/bench_spectrum.py` on the same grid.

use corrugation::growth::WavelengthRange;
use corrugation::site::Site;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 20)]
fn growth_spectrum_10k(bencher: divan::Bencher) {
    let site = Site::case_study();
    let (model, dist) = (site.model().unwrap().clone(), site.speed().unwrap().clone());
    let grid = WavelengthRange::default().log_grid(10_000);
    bencher.bench(|| model.growth_spectrum(divan::black_box(&dist), divan::black_box(&grid)));
}
