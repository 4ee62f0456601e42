//! Issue 12 §1: Gr is the true maximum of G(λ) over the range, for every distribution
//! the site format allows. Every case is checked against [`dense_maximum`], an
//! independent brute-force search: full-accuracy G on a dense log grid, each local
//! maximum of the samples refined by golden section on G itself (no derivative, no
//! shared code with the production search beyond the quadrature of G).

use super::*;
use crate::speed::Empirical;

/// Samples of the dense reference scan. Its step in ln λ is ln(100)/4999 ≈ 9.2e-4 on
/// the default range, far below the narrowest peak of any test here (full width at
/// half maximum ≥ 3.46 ζ ≥ 0.017 for ζ ≥ 0.005), so every local maximum shows up in
/// the samples.
const DENSE_POINTS: usize = 5000;

/// (λ, G) of the maximum of G over `range`, by brute force (see the module doc).
fn dense_maximum(m: &GrowthModel, d: &SpeedDistribution, range: WavelengthRange) -> (f64, f64) {
    let n = DENSE_POINTS;
    let (a, b) = (range.min_m.ln(), range.max_m.ln());
    let u: Vec<f64> = (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect();
    let e = |u: f64| m.expected_log_growth(d, u.exp());
    let s: Vec<f64> = u.iter().map(|&x| e(x)).collect();
    let mut best = (f64::NAN, f64::NEG_INFINITY);
    for i in 0..n {
        let left = i == 0 || s[i] >= s[i - 1];
        let right = i == n - 1 || s[i] >= s[i + 1];
        if !(left && right) {
            continue;
        }
        let (mut lo, mut hi) = (u[i.saturating_sub(1)], u[(i + 1).min(n - 1)]);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        // 60 golden-section steps shrink the bracket by 0.618^60 ≈ 3e-13.
        for _ in 0..60 {
            let (c, dd) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if e(c) > e(dd) {
                hi = dd;
            } else {
                lo = c;
            }
        }
        let x = 0.5 * (lo + hi);
        for (x, v) in [(x, e(x)), (u[i], s[i])] {
            if v > best.1 {
                best = (x.exp(), v);
            }
        }
    }
    (best.0, best.1.exp_m1())
}

fn kmh(v: f64) -> f64 {
    v / 3.6
}

fn normal_kmh(mean: f64, sd: f64) -> SpeedDistribution {
    SpeedDistribution::normal(kmh(mean), kmh(sd)).unwrap()
}

fn table1() -> GrowthModel {
    GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap()
}

/// Two modes: the Table 1 mode and a stiffer, more damped one.
fn two_modes() -> GrowthModel {
    GrowthModel::new(
        2.4e-6,
        vec![
            Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
            Mode::new(1, 0.5, 1400.0, 0.02).unwrap(),
        ],
    )
    .unwrap()
}

/// Stopping, local, express and fast trains.
fn four_components() -> SpeedDistribution {
    SpeedDistribution::mixture(vec![
        (0.3, normal_kmh(32.0, 3.0)),
        (0.2, normal_kmh(48.0, 2.5)),
        (0.3, normal_kmh(66.0, 4.0)),
        (0.2, normal_kmh(85.0, 3.0)),
    ])
    .unwrap()
}

/// A speed log of stopping and express trains without randomness: the quantiles
/// (i + ½)/n of a 55/45 mixture of N(45, 3.5) and N(68, 4) km/h, in m/s.
fn bimodal_log() -> Vec<f64> {
    let quantile = |p: f64| {
        let cdf = |v: f64| {
            0.55 * crate::speed::normal_cdf((v - 45.0) / 3.5)
                + 0.45 * crate::speed::normal_cdf((v - 68.0) / 4.0)
        };
        crate::roots::brent(|v| cdf(v) - p, 1.0, 150.0, 1e-10).unwrap()
    };
    let n = 4000;
    (0..n)
        .map(|i| kmh(quantile((i as f64 + 0.5) / n as f64)))
        .collect()
}

/// Gr agrees with the dense reference: 1e-6 relative is the requirement; the
/// two searches share only the quadrature, whose error is smooth in λ.
fn assert_is_maximum(m: &GrowthModel, d: &SpeedDistribution, range: WavelengthRange) -> GrowthRate {
    let gr = m.growth_rate(d, range).unwrap();
    let (l, g) = dense_maximum(m, d, range);
    assert!(
        (gr.growth_rate / g - 1.0).abs() < 1e-6,
        "Gr {:.6e} at {:.4} mm, dense maximum {g:.6e} at {:.4} mm",
        gr.growth_rate,
        1e3 * gr.dominant_wavelength_m,
        1e3 * l
    );
    gr
}

#[test]
fn two_normal_mixture_gr_is_the_spectrum_maximum() {
    // Issue 12: reported 7.104e-6 at 87.1 mm; the spectrum peaks at 7.67e-6 at 90.7 mm.
    let d = SpeedDistribution::mixture(vec![
        (0.5, normal_kmh(48.0, 3.0)),
        (0.5, normal_kmh(61.0, 3.5)),
    ])
    .unwrap();
    let gr = assert_is_maximum(&table1(), &d, WavelengthRange::default());
    assert!(
        (0.0905..0.0910).contains(&gr.dominant_wavelength_m),
        "{gr:?}"
    );
}

#[test]
fn four_component_two_mode_site_gr_is_the_maximum() {
    assert_is_maximum(&two_modes(), &four_components(), WavelengthRange::default());
}

#[test]
fn gr_does_not_depend_on_the_range_while_the_peak_is_inside() {
    let (m, d) = (two_modes(), four_components());
    let (l, g) = dense_maximum(&m, &d, WavelengthRange::default());
    for (lo, hi) in [
        (0.01, 1.0),
        (0.02, 0.5),
        (0.005, 3.0),
        (0.5 * l, 2.0 * l),
        (0.9 * l, 1.1 * l),
    ] {
        let gr = m
            .growth_rate(&d, WavelengthRange::new(lo, hi).unwrap())
            .unwrap();
        // Same peak, refined to 1e-9 in ln λ: equal far below the 1e-6 requirement.
        assert!(
            (gr.growth_rate / g - 1.0).abs() < 1e-6
                && (gr.dominant_wavelength_m / l - 1.0).abs() < 1e-5,
            "range {lo}–{hi} m: {gr:?} vs {g:.6e} at {l}"
        );
    }
}

#[test]
fn bimodal_speed_log_gr_is_the_maximum() {
    let d = SpeedDistribution::Empirical(Empirical::from_speeds(&bimodal_log()).unwrap());
    assert_is_maximum(&table1(), &d, WavelengthRange::default());
    assert_is_maximum(&two_modes(), &d, WavelengthRange::default());
}

#[test]
fn example_empirical_site_gr_is_the_maximum() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/site_empirical.toml");
    let site = crate::site::Site::from_file(&path).unwrap();
    assert_is_maximum(
        site.model().unwrap(),
        site.speed().unwrap(),
        WavelengthRange::default(),
    );
}

#[test]
fn uniform_and_constant_mixture_gr_is_the_maximum() {
    // Sharp edges (uniform) and a point mass (constant): features of width ζ only.
    let d = SpeedDistribution::mixture(vec![
        (
            0.4,
            SpeedDistribution::uniform(kmh(30.0), kmh(50.0)).unwrap(),
        ),
        (0.3, SpeedDistribution::constant(kmh(70.0)).unwrap()),
        (0.3, normal_kmh(80.0, 2.0)),
    ])
    .unwrap();
    assert_is_maximum(&two_modes(), &d, WavelengthRange::default());
}
