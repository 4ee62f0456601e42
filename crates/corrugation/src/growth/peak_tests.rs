//! Compiled only in tests (`#[cfg(test)] mod peak_tests;` in growth.rs).
//!
//! Issue 12 §1: Gr is the true maximum of G(λ) over the range, for every distribution
//! the site format allows. Every case is checked against [`dense_maximum`], an
//! independent brute-force search: full-accuracy G on a dense log grid, each local
//! maximum of the samples refined by golden section on G itself (no derivative, no
//! shared code with the production search beyond the quadrature of G).

use super::*;
use crate::speed::Empirical;

/// Samples of the dense reference scan. Its step in ln λ is ln(100)/1999 ≈ 2.3e-3 on
/// the default range, a quarter of the narrowest distance between a maximum and a
/// minimum of G in any test here (2ζ ≥ 0.01 for ζ ≥ 0.005; a speed spread only widens
/// it), so every local maximum shows up in the samples.
const DENSE_POINTS: usize = 2000;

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

/// Table 1 with the natural frequency at 1 Hz (2π rad/s): the peak is near 13.5 m.
fn one_hz_mode() -> GrowthModel {
    GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 2.0 * PI, 0.014).unwrap()]).unwrap()
}

#[test]
fn peak_beyond_the_range_is_reported_on_the_edge() {
    // Issue 12: "a mode at 1 Hz gives 2.41e-6 at 1000 mm with no word".
    let (m, d) = (one_hz_mode(), normal_kmh(54.7, 4.6));
    let range = WavelengthRange::default();
    let gr = m.growth_rate(&d, range).unwrap();
    assert!(gr.peak_at_range_edge, "{gr:?}");
    assert_eq!(gr.dominant_wavelength_m, range.max_m);
    // On the edge, Gr is G there: the largest value inside the range (dense reference).
    // The reference's golden section ends within its last bracket, 3e-13 in ln λ,
    // of the end (G rises to the end by ~1e-16 of itself across that bracket, the
    // size of the closed form's rounding, so the section may stop short of it).
    let (l, g) = dense_maximum(&m, &d, range);
    assert!((l / range.max_m - 1.0).abs() < 3e-13, "{l}");
    assert!((gr.growth_rate / g - 1.0).abs() < 1e-12);
    // With the range widened the true peak is found, inside.
    let wide = WavelengthRange::new(0.01, 100.0).unwrap();
    let gr = assert_is_maximum(&m, &d, wide);
    assert!(!gr.peak_at_range_edge);
    // ω divided by 850/(2π) = 135.3: the case-study peak (8.635e-6 at 100.1 mm) keeps
    // its value and moves to 135.3 × 100.1 mm (Ω/ω depends on V/(λω) only).
    let cs = table1().growth_rate(&d, range).unwrap();
    assert!(
        (gr.growth_rate / cs.growth_rate - 1.0).abs() < 1e-6,
        "{gr:?} vs {cs:?}"
    );
    let scale = 850.0 / (2.0 * PI);
    assert!((gr.dominant_wavelength_m / (scale * cs.dominant_wavelength_m) - 1.0).abs() < 1e-6);
}

#[test]
fn peak_below_the_range_is_reported_on_the_lower_edge() {
    // The case-study peak (100.1 mm) with the range starting at 110 mm: G falls with λ
    // from the lower end into the trough, and the upper end (1 m) is far lower.
    let (m, d) = (table1(), normal_kmh(54.7, 4.6));
    let range = WavelengthRange::new(0.11, 1.0).unwrap();
    let gr = m.growth_rate(&d, range).unwrap();
    assert!(
        gr.peak_at_range_edge && gr.dominant_wavelength_m == 0.11,
        "{gr:?}"
    );
    let (_, g) = dense_maximum(&m, &d, range);
    assert!((gr.growth_rate / g - 1.0).abs() < 1e-12);
}

#[test]
fn case_study_peak_is_inside_and_unchanged() {
    // The case-study Gr (8.635e-6 per pass at 100.1 mm) is not on an edge.
    let gr = assert_is_maximum(
        &table1(),
        &normal_kmh(54.7, 4.6),
        WavelengthRange::default(),
    );
    assert!(!gr.peak_at_range_edge);
    assert!((gr.growth_rate / 8.635e-6 - 1.0).abs() < 1e-4, "{gr:?}");
}

/// A random site: 2–5 normal components and 1–4 modes over the ranges of real sites.
fn random_site() -> impl proptest::strategy::Strategy<Value = (GrowthModel, SpeedDistribution)> {
    use proptest::prelude::*;
    let component = (0.05f64..1.0, 20.0f64..120.0, 0.01f64..0.15);
    let mode = (0.05f64..1.5, 300.0f64..3000.0, 0.005f64..0.1);
    (
        proptest::collection::vec(component, 2..=5),
        proptest::collection::vec(mode, 1..=4),
        1e-7f64..1e-5,
    )
        .prop_map(|(components, modes, kb)| {
            let d = SpeedDistribution::mixture(
                components
                    .into_iter()
                    .map(|(w, mean, cv)| (w, normal_kmh(mean, cv * mean)))
                    .collect(),
            )
            .unwrap();
            let modes = modes
                .into_iter()
                .enumerate()
                .map(|(i, (kc, omega, zeta))| Mode::new(i, kc, omega, zeta).unwrap())
                .collect();
            (GrowthModel::new(kb, modes).unwrap(), d)
        })
}

proptest::proptest! {
    // 24 cases: each dense reference costs 2000 full evaluations of up to five leaves
    // (≈ 0.05 s), so the test runs in a few seconds in release.
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Gr equals the dense-scan maximum to 1e-6 relative for random mixtures and modes
    /// (ζ ≥ 0.005 keeps every peak wider than the reference's step, see DENSE_POINTS).
    #[test]
    fn random_mixtures_match_the_dense_scan((m, d) in random_site()) {
        let range = WavelengthRange::default();
        let gr = m.growth_rate(&d, range).unwrap();
        let (l, g) = dense_maximum(&m, &d, range);
        proptest::prop_assert!(
            (gr.growth_rate / g - 1.0).abs() < 1e-6,
            "Gr {:.6e} at {:.4} mm, dense {:.6e} at {:.4} mm", gr.growth_rate,
            1e3 * gr.dominant_wavelength_m, g, 1e3 * l
        );
        // The edge flag says whether the dense maximum is on an end.
        let on_end = l <= range.min_m * (1.0 + 1e-9) || l >= range.max_m * (1.0 - 1e-9);
        proptest::prop_assert_eq!(gr.peak_at_range_edge, on_end);
    }
}

#[test]
fn refinement_started_off_the_peak_climbs_to_it() {
    // The "no bracket" path (issue 12: refine_peak kept its guess): started at scan
    // nodes whose neighbours do not bracket the peak, the refinement maximises G on
    // the bracket, moves towards the rising side and ends on the true peak.
    let (m, d) = (table1(), normal_kmh(54.7, 4.6));
    let range = WavelengthRange::default();
    let (l, g) = dense_maximum(&m, &d, range);
    let nodes = scan::grid(&m, &d, range.min_m.ln(), range.max_m.ln());
    let peak = nodes.partition_point(|&u| u < l.ln());
    // Starts left of the peak (G rises to it from the range's start) and right of it
    // before the trough that follows it.
    for start in [peak.saturating_sub(3), peak.saturating_sub(2), peak + 1] {
        let p = super::Spectrum::new(&m, &d).climb(&nodes, start, None);
        assert!(!p.at_range_edge);
        assert!(
            (p.log_growth.exp_m1() / g - 1.0).abs() < 1e-9
                && (p.ln_wavelength - l.ln()).abs() < 1e-6,
            "from node {start}: {p:?} vs {g:.9e} at {l}"
        );
    }
}
