//! Issue 7 target: a 5-mode fit of a 2,000-point FRF in ≤ 0.5 s.

use corrugation::dynamics::synthetic::{linear_grid, noisy_receptance, Noise};
use corrugation::dynamics::{appendix_b, RailSet};
use corrugation::fit::fit_receptance;

fn main() {
    divan::main();
}

/// 5 modes, 2,000 points (10–2000 Hz), 1 % noise, each Appendix B set.
#[divan::bench(args = ["vertical_midspan", "vertical_sleeper", "lateral_midspan", "lateral_sleeper"], sample_count = 5)]
fn five_mode_fit_2000_points(bencher: divan::Bencher, set: &str) {
    let set = RailSet::from_name(set).unwrap();
    let f = linear_grid(10.0, 2000.0, 2000).unwrap();
    let data = noisy_receptance(
        &appendix_b(set),
        &f,
        Noise {
            relative_sd: 0.01,
            seed: 1,
        },
    )
    .unwrap();
    bencher.bench(|| fit_receptance(divan::black_box(&data), 5).unwrap());
}
