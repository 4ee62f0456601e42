//! G(λ) against the independent scipy/QUADPACK reference in
//! validation/analytic_growth (see its README).

use corrugation::growth::{GrowthModel, Mode};
use corrugation::speed::SpeedDistribution;

fn case(name: &str) -> (GrowthModel, SpeedDistribution) {
    let mode = |i, kc, om, z| Mode::new(i, kc, om, z).unwrap();
    let (kb, modes, mean, sd) = match name {
        "table1_measured_sd" => (2.4e-6, vec![mode(0, 0.785, 850.0, 0.014)], 54.7, 4.6),
        "table1_doubled_sd" => (2.4e-6, vec![mode(0, 0.785, 850.0, 0.014)], 54.7, 9.2),
        "narrow_zeta_wide_spread" => (2.4e-6, vec![mode(0, 0.785, 850.0, 0.005)], 54.7, 10.94),
        "two_modes" => (
            3.0e-6,
            vec![mode(0, 0.6, 850.0, 0.014), mode(1, 0.4, 1400.0, 0.02)],
            60.0,
            5.0,
        ),
        other => panic!("unknown case {other}"),
    };
    (
        GrowthModel::new(kb, modes).unwrap(),
        SpeedDistribution::normal(mean / 3.6, sd / 3.6).unwrap(),
    )
}

#[test]
fn growth_spectrum_matches_scipy_reference() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/analytic_growth/expected.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let (mut n, mut worst) = (0, 0.0f64);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (model, dist) = case(f[0]);
        let lambda_m = f[1].parse::<f64>().unwrap() * 1e-3;
        let expected: f64 = f[2].parse().unwrap();
        let got = model.growth_at(&dist, lambda_m);
        // 1e-6 relative: the accuracy promised for E[f(V)] (issue 2).
        assert!(
            (got - expected).abs() <= 1e-6 * expected.abs(),
            "{line}: got {got}"
        );
        worst = worst.max((got / expected - 1.0).abs());
        n += 1;
    }
    assert_eq!(n, 36);
    eprintln!("worst relative difference to scipy: {worst:.2e}");
}
