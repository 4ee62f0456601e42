//! Checks of the 2D model against independent results: Eq. (25) for one speed, the
//! exact sampled-data response of a first-order hold, the analytic growth rate of
//! Eq. (23) under random speeds (law of large numbers), the periodic fast path, the
//! closed form of accelerated wear, and bit-exact determinism and resume.

use super::accel::accel_error;
use super::kernel::{Hold, ModeStep};
use super::*;
use crate::growth::{GrowthModel, Mode, WavelengthRange};
use crate::io::Profile;
use crate::speed::SpeedDistribution;
use num_complex::Complex64;
use std::f64::consts::PI;

fn table1() -> GrowthModel {
    GrowthModel::new(2.4e-6, vec![Mode::new(0, 0.785, 850.0, 0.014).unwrap()]).unwrap()
}

fn sinusoid(n: usize, dx: f64, wavelength: f64, amp: f64) -> Profile {
    let k = 2.0 * PI / wavelength;
    Profile::new(
        0.0,
        dx,
        (0..n)
            .map(|i| amp * (k * i as f64 * dx + 0.4).sin())
            .collect(),
    )
    .unwrap()
}

/// Complex amplitude of e^{jkx} in z over samples [from, n) (a whole number of
/// wavelengths, so the projection is exact for a pure sinusoid).
fn project(z: &[f64], dx: f64, wavelength: f64, from: usize) -> Complex64 {
    let k = 2.0 * PI / wavelength;
    let per = (wavelength / dx).round() as usize;
    let count = (z.len() - from) / per * per;
    let s: Complex64 = (from..from + count)
        .map(|i| z[i] * Complex64::from_polar(1.0, -k * i as f64 * dx))
        .sum();
    s * 2.0 / count as f64
}

/// One pass of the time-domain kernel, returning the per-pass complex amplification
/// of a sinusoid measured in the steady part of the profile.
fn measured_amplification(hold: Hold, per_wavelength: usize, v: f64, wavelength: f64) -> Complex64 {
    let dx = wavelength / per_wavelength as f64;
    let n = (24.0 / dx) as usize;
    let p = sinusoid(n, dx, wavelength, 1e-6);
    let m = table1();
    let step = ModeStep::new(0.785, 850.0, 0.014, dx / v, hold);
    let mut z = p.heights_m.clone();
    step.pass_in_place(&mut z, m.kb);
    // Start transient e^{−ζωt} < 1e-8 after 18.4 time constants: 18.4·V/(ζω) ≈ 23 m
    // would be the whole profile; the last 6 m start after 18 m ≈ 14.4 time
    // constants (5.6e-7 of the response, 1e-6 of the growth).
    let from = (18.0 / dx) as usize;
    project(&z, dx, wavelength, from) / project(&p.heights_m, dx, wavelength, from)
}

/// The exact steady response per sample of the sampled-data system to a sampled
/// sinusoid e^{jκk}: the linear interpolant of the samples has the line κ and its
/// images κ + 2πm with weights sinc²; each image reaches the samples as e^{jκk}.
fn sampled_data_amplification(per_wavelength: usize, v: f64, wavelength: f64) -> Complex64 {
    let m = table1();
    let h = wavelength / per_wavelength as f64 / v;
    let kappa = 2.0 * PI / per_wavelength as f64;
    let mode = m.modes[0];
    let mut y = Complex64::new(0.0, 0.0);
    for i in -20000i64..=20000 {
        let w = kappa + 2.0 * PI * i as f64; // rad per sample
        let half = 0.5 * w;
        let sinc2 = (half.sin() / half).powi(2);
        let om = w / h;
        let s = om / mode.omega;
        y += sinc2 * (-mode.kc) / Complex64::new(1.0 - s * s, 2.0 * mode.zeta * s);
    }
    m.alpha() + m.kb * y
}

#[test]
fn per_pass_amplification_of_a_sinusoid_is_eq25() {
    let m = table1();
    let v = 54.7 / 3.6;
    // Near the growth peak (Ω ≈ ω√(1+2ζ)) and on its flanks.
    for factor in [1.0, 0.97, 1.03, 1.5] {
        let omega_exc = m.modes[0].peak_excitation() * factor;
        let wavelength = 2.0 * PI * v / omega_exc;
        let h_sim = measured_amplification(Hold::FirstOrder, 50, v, wavelength);
        let h25 = m.transfer(omega_exc);
        // The literal check: |H| to 1e-4 relative (|H| − 1 ~ 3e-5, so this alone is weak).
        assert!((h_sim.norm() / h25.norm() - 1.0).abs() < 1e-4);
        // The discretisation is exact for the piecewise-linear input: the measured
        // growth equals the sampled-data prediction (images summed to |m| = 20000,
        // tail ~1e-13) to the 1e-6 left by the start transient.
        let g_sim = h_sim.norm() - 1.0;
        let g_sd = sampled_data_amplification(50, v, wavelength).norm() - 1.0;
        assert!((g_sim / g_sd - 1.0).abs() < 2e-6, "{g_sim} vs {g_sd}");
        // Against the continuous Eq. (25) the growth differs only by the interpolation
        // of the samples: the line is attenuated by ε = 1 − sinc²(1/50) = 1.3e-3,
        // which moves the growth Kb(1 − Kc Re(1/D)) (to first order in Kb) by
        // ε·|Kc Re(1/D)|/|1 − Kc Re(1/D)|; 2 % margin for the images and O(Kb²).
        let g25 = h25.norm() - 1.0;
        let eps = 1.0 - ((PI / 50.0).sin() / (PI / 50.0)).powi(2);
        let y = (m.transfer(omega_exc) - m.alpha()) / m.kb; // −Kc/D
        let bound = 1.02 * eps * y.re.abs() / (1.0 + y.re).abs();
        assert!(
            (g_sim / g25 - 1.0).abs() < bound,
            "{factor}: {g_sim} vs {g25}, bound {bound}"
        );
    }
}

#[test]
fn zero_order_hold_is_biased_first_order_is_not() {
    let m = table1();
    let v = 54.7 / 3.6;
    // At the single-speed growth peak Ω* = ω√(1 + 2ζ).
    let omega_exc = m.modes[0].peak_excitation();
    let wavelength = 2.0 * PI * v / omega_exc;
    let g25 = m.transfer(omega_exc).norm() - 1.0;
    let y = (m.transfer(omega_exc) - m.alpha()) / m.kb; // −Kc/D
    for per in [50, 100] {
        let g_foh = measured_amplification(Hold::FirstOrder, per, v, wavelength).norm() - 1.0;
        let g_zoh = measured_amplification(Hold::ZeroOrder, per, v, wavelength).norm() - 1.0;
        // FOH: only the interpolation attenuation ε = 1 − sinc²(1/per) (see above).
        let x = PI / per as f64;
        let eps = 1.0 - (x.sin() / x).powi(2);
        let foh_bound = 1.02 * eps * y.re.abs() / (1.0 + y.re).abs();
        assert!(
            (g_foh / g25 - 1.0).abs() < foh_bound,
            "FOH {g_foh} vs {g25}"
        );
        // ZOH: the half-sample delay turns the response by φ = π/per, moving the
        // growth by ≈ φ·|Im y|/|1 + Re y| (here ≈ 3 % at 100, 6 % at 50 samples per
        // wavelength); require at least half of that first-order estimate.
        let zoh_shift = x * y.im.abs() / (1.0 + y.re).abs();
        let bias = (g_zoh / g25 - 1.0).abs();
        assert!(
            bias > 0.5 * zoh_shift && bias > 10.0 * foh_bound,
            "ZOH {per}: {bias} vs {zoh_shift}"
        );
        eprintln!("{per} samples/λ: FOH bias {:.2e}, ZOH bias {bias:.2e} (first-order estimate {zoh_shift:.2e})", g_foh / g25 - 1.0);
    }
}

fn case_study_normal() -> SpeedDistribution {
    SpeedDistribution::normal(54.7 / 3.6, 4.6 / 3.6).unwrap()
}

fn config(passes: u64, method: Method) -> RunConfig {
    RunConfig {
        passes,
        accel: 1.0,
        snapshot_every: passes.div_ceil(10).max(1),
        method,
        band_m: (0.03, 0.3),
    }
}

#[test]
fn random_speed_growth_converges_to_analytic_gr() {
    // Periodic path (exact for a periodic profile): the dominant component's log
    // amplitude is Σ ln|H(V_i)|, so its growth per pass has sampling sd
    // √(Var ln|H| / N) about the analytic E[ln|H|] (law of large numbers).
    let m = table1();
    let dist = case_study_normal();
    let gr = m.growth_rate(&dist, WavelengthRange::default()).unwrap();
    let l = gr.dominant_wavelength_m;
    let dx = l / 50.0;
    let p = sinusoid(500, dx, l, 1e-6); // 10 wavelengths: λ* on bin 10
    let speeds = SpeedSource::Random {
        distribution: dist.clone(),
        seed: 11,
    };
    let passes = 40_000;
    let mut sim =
        Simulation::new(&m, &p, speeds.clone(), config(passes, Method::Periodic)).unwrap();
    assert!(sim.run(&|| false, &mut |_, _| {}));
    let out = sim.outcome().unwrap();
    assert!((out.dominant_wavelength_m / l - 1.0).abs() < 1e-9);
    let sd = accel_error(&m, &speeds, l, 1.0, passes as f64).relative_sampling_sd;
    let err = out.endpoint_growth_rate / gr.growth_rate - 1.0;
    // 4 sd: a seeded run outside it would mean a model error, not bad luck (p < 1e-4).
    assert!(err.abs() < 4.0 * sd, "rel. error {err:.2e}, sd {sd:.2e}");
    assert!(sd < 0.02, "test too weak: sd {sd}");
}

#[test]
fn time_domain_growth_is_the_product_of_per_pass_transfers() {
    // Time-domain path, random speeds: each pass multiplies the steady sinusoid by
    // the sampled-data amplification at its speed; the simulated endpoint growth
    // equals their product (to the start transient in the analysed window) and is
    // within the LLN tolerance of the analytic Gr.
    let m = table1();
    let dist = case_study_normal();
    let gr = m.growth_rate(&dist, WavelengthRange::default()).unwrap();
    let l = gr.dominant_wavelength_m;
    let dx = l / 50.0;
    let n = (20.0 / dx) as usize;
    let p = sinusoid(n, dx, l, 1e-6);
    let speeds = SpeedSource::Random {
        distribution: dist.clone(),
        seed: 5,
    };
    let passes = 1500;
    let mut sim =
        Simulation::new(&m, &p, speeds.clone(), config(passes, Method::TimeDomain)).unwrap();
    sim.run(&|| false, &mut |_, _| {});
    let z = sim.profile().heights_m;
    let from = (14.0 / dx) as usize; // > 9 time constants at 70 km/h
    let measured = (project(&z, dx, l, from).norm() / project(&p.heights_m, dx, l, from).norm())
        .ln()
        / passes as f64;
    let mut stream = speeds.stream(0);
    let expected: f64 = (0..passes)
        .map(|_| {
            let v = stream.next_speed();
            // per_wavelength = 50 at every speed (the spatial sampling is fixed).
            sampled_data_amplification(50, v, l).norm().ln()
        })
        .sum::<f64>()
        / passes as f64;
    // Transient e^{−9} ≈ 1.2e-4 of the response, ~3e-3 of the growth per pass at most.
    assert!(
        (measured / expected - 1.0).abs() < 3e-3,
        "{measured} vs {expected}"
    );
    let sd = accel_error(&m, &speeds, l, 1.0, passes as f64).relative_sampling_sd;
    let err = measured.exp_m1() / gr.growth_rate - 1.0;
    // Sampling (4 sd) plus the 1.3e-3 interpolation bias of 50 samples per wavelength.
    assert!(err.abs() < 4.0 * sd + 1.4e-3, "{err} vs sd {sd}");
}

#[test]
fn fast_path_agrees_with_time_domain_away_from_the_start() {
    let m = table1();
    let p = test_profile::SyntheticProfile {
        length_m: 6.0,
        spacing_m: 0.001,
        roughness_rms_m: 0.5e-6,
        component_wavelength_m: 0.1,
        component_amplitude_m: 1e-6,
        seed: 3,
    }
    .generate()
    .unwrap();
    let speeds = SpeedSource::Random {
        distribution: case_study_normal(),
        seed: 9,
    };
    let mut cfg = config(100, Method::TimeDomain);
    cfg.accel = 100.0;
    let mut td = Simulation::new(&m, &p, speeds.clone(), cfg.clone()).unwrap();
    td.run(&|| false, &mut |_, _| {});
    cfg.method = Method::Periodic;
    let mut fp = Simulation::new(&m, &p, speeds, cfg).unwrap();
    fp.run(&|| false, &mut |_, _| {});
    let (a, b) = (td.profile().heights_m, fp.profile().heights_m);
    // Away from the start (2.5 m ≈ 2 time constants at the slowest... use the
    // transient decay: 3 m ≈ 2.4 time constants at 55 km/h is not enough, so compare
    // from 4.5 m ≈ 3.5 τ on, where the start transient is e^{−3.5} ≈ 3 % of the
    // per-pass response and shrinking).
    let from = 4500;
    let change: f64 = (from..a.len())
        .map(|i| (a[i] - p.heights_m[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let diff: f64 = (from..a.len())
        .map(|i| (a[i] - b[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    // The paths differ by the start transient (decayed) and the first-order-hold
    // interpolation (≤ 1 − sinc²(1/20) = 0.8 % of the response at the shortest
    // wavelength of the profile, 20 mm).
    assert!(
        diff < 0.04 * change,
        "diff {diff:.3e} vs change {change:.3e}"
    );
}

#[test]
fn accelerated_wear_follows_its_closed_form() {
    // Constant speed, periodic sinusoid: one simulated pass multiplies by 1 + A w
    // exactly, so the growth per wheelset pass is |1 + A w|^{1/A} − 1, and
    // accel_error predicts its bias relative to |1 + w| − 1.
    let m = table1();
    let v = 15.0;
    let l = 2.0 * PI * v / m.modes[0].peak_excitation();
    let dx = l / 40.0;
    let p = sinusoid(400, dx, l, 1e-6);
    let speeds = SpeedSource::Random {
        distribution: SpeedDistribution::constant(v).unwrap(),
        seed: 0,
    };
    let a = 1150.0;
    let mut cfg = config(20, Method::Periodic);
    cfg.accel = a;
    let mut sim = Simulation::new(&m, &p, speeds.clone(), cfg).unwrap();
    sim.run(&|| false, &mut |_, _| {});
    let out = sim.outcome().unwrap();
    let w = m.transfer(2.0 * PI * v / l) - 1.0;
    let closed = ((1.0 + a * w).norm().ln() / a).exp_m1();
    assert!((out.endpoint_growth_rate / closed - 1.0).abs() < 1e-8);
    let exact = m.transfer(2.0 * PI * v / l).norm() - 1.0;
    let est = accel_error(&m, &speeds, l, a, 20.0 * a).relative_bias;
    assert!(((closed / exact - 1.0) - est).abs() < 1e-6, "{est}");
    // Series ln|1 + x| = Re(x − x²/2 + x³/3 − x⁴/4 + …): at the peak Re(w²) nearly
    // cancels (Re w ≈ |Im w|), so the cubic term matters; with |Aw| ≈ 0.055 the
    // truncation after x⁴ is ~|Aw|⁵/5 ≈ 1e-7 of Re(Aw), far below the 1 % asked.
    let series = |x: Complex64| (x - x * x / 2.0 + x * x * x / 3.0 - x * x * x * x / 4.0).re;
    let predicted = (series(a * w) / a - series(w)) / series(w);
    assert!((est / predicted - 1.0).abs() < 0.01, "{est} vs {predicted}");
    assert!(est < -1e-3, "A = 1150 biases the growth at the peak: {est}");
}

fn two_mode_model() -> GrowthModel {
    GrowthModel::new(
        2.4e-6,
        vec![
            Mode::new(0, 0.785, 850.0, 0.014).unwrap(),
            Mode::new(1, 0.2, 1500.0, 0.03).unwrap(),
        ],
    )
    .unwrap()
}

fn run_in_pool(threads: usize, method: Method) -> (Vec<u64>, Vec<u64>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let p = test_profile::SyntheticProfile {
            length_m: 3.0,
            ..test_profile::SyntheticProfile::case_study_like(1)
        }
        .generate()
        .unwrap();
        let speeds = SpeedSource::Random {
            distribution: case_study_normal(),
            seed: 42,
        };
        let mut sim = Simulation::new(&two_mode_model(), &p, speeds, config(60, method)).unwrap();
        sim.run(&|| false, &mut |_, _| {});
        let amps = sim
            .history()
            .iter()
            .flat_map(|s| s.spectrum.amplitudes_m.iter().map(|a| a.to_bits()))
            .collect();
        (
            sim.profile()
                .heights_m
                .iter()
                .map(|h| h.to_bits())
                .collect(),
            amps,
        )
    })
}

#[test]
fn same_seed_same_bits_on_one_and_two_threads() {
    for method in [Method::TimeDomain, Method::Periodic] {
        assert_eq!(run_in_pool(1, method.clone()), run_in_pool(2, method));
    }
}

#[test]
fn resumed_run_equals_uninterrupted_run() {
    let m = table1();
    let p = test_profile::SyntheticProfile {
        length_m: 3.0,
        ..test_profile::SyntheticProfile::case_study_like(2)
    }
    .generate()
    .unwrap();
    let speeds = SpeedSource::Random {
        distribution: case_study_normal(),
        seed: 8,
    };
    for method in [Method::TimeDomain, Method::Periodic] {
        let mut cfg = config(90, method);
        cfg.snapshot_every = 7;
        let mut full = Simulation::new(&m, &p, speeds.clone(), cfg.clone()).unwrap();
        full.run(&|| false, &mut |_, _| {});
        let mut part = Simulation::new(&m, &p, speeds.clone(), cfg.clone()).unwrap();
        let count = std::cell::Cell::new(0);
        let finished = part.run(&|| count.get() >= 38, &mut |_, _| {
            count.set(count.get() + 1)
        });
        assert!(!finished && part.done() == 38);
        let bytes = part.checkpoint_bytes();
        let mut resumed = Simulation::resume(&m, &p, speeds.clone(), cfg.clone(), &bytes).unwrap();
        assert!(resumed.run(&|| false, &mut |_, _| {}));
        let bits = |s: &Simulation| -> Vec<u64> {
            s.profile().heights_m.iter().map(|h| h.to_bits()).collect()
        };
        assert_eq!(bits(&full), bits(&resumed));
        assert_eq!(full.history(), resumed.history());
        assert_eq!(full.outcome().unwrap(), resumed.outcome().unwrap());
        // Another seed → another fingerprint → refused.
        let other = SpeedSource::Random {
            distribution: case_study_normal(),
            seed: 9,
        };
        assert!(Simulation::resume(&m, &p, other, cfg, &bytes).is_err());
    }
}

#[test]
fn hertz_contact_reproduces_linear_model_at_small_amplitude() {
    let m = table1();
    let contact = nonlinear::HertzContact::default();
    let v = 15.0;
    let l = 2.0 * PI * v / m.modes[0].peak_excitation();
    let dx = l / 50.0;
    let n = (16.0 / dx) as usize;
    let run = |amp: f64, method: Method| {
        let p = sinusoid(n, dx, l, amp);
        let speeds = SpeedSource::Random {
            distribution: SpeedDistribution::constant(v).unwrap(),
            seed: 0,
        };
        let mut cfg = config(4, method);
        cfg.accel = 1000.0;
        let mut sim = Simulation::new(&m, &p, speeds, cfg).unwrap();
        sim.run(&|| false, &mut |_, _| {});
        let z = sim.profile().heights_m;
        let from = (10.0 / dx) as usize;
        (project(&z, dx, l, from).norm() / project(&p.heights_m, dx, l, from).norm()).ln()
    };
    // Small amplitude: contact deflection |1 − Kc/D|·1e-10 m ≈ 3 nm ≪ δ₀ = 100 µm:
    // the Hertz curvature changes the force by ~ε/4 with ε = 3e-5.
    let lin = run(1e-10, Method::TimeDomain);
    let hz = run(1e-10, Method::Hertz(contact));
    assert!((hz / lin - 1.0).abs() < 1e-3, "{hz} vs {lin}");
    // Large amplitude: the deflection amplitude exceeds δ₀ (loss of contact), the
    // force variation saturates at −P₀ and the growth falls.
    let big = run(20e-6, Method::Hertz(contact));
    assert!(big < 0.7 * lin, "{big} vs {lin}");
}

#[test]
fn bad_configuration_is_rejected() {
    let m = table1();
    let p = sinusoid(100, 0.001, 0.1, 1e-6);
    let speeds = SpeedSource::Random {
        distribution: case_study_normal(),
        seed: 0,
    };
    let mut c = config(10, Method::TimeDomain);
    c.passes = 0;
    let e = Simulation::new(&m, &p, speeds.clone(), c)
        .unwrap_err()
        .to_string();
    assert!(e.contains("passes"), "{e}");
    let mut c = config(10, Method::TimeDomain);
    c.accel = 0.5;
    let e = Simulation::new(&m, &p, speeds.clone(), c)
        .unwrap_err()
        .to_string();
    assert!(e.contains("accel"), "{e}");
    let mut c = config(10, Method::TimeDomain);
    c.accel = f64::NAN;
    assert!(Simulation::new(&m, &p, speeds.clone(), c).is_err());
    assert!(Simulation::resume(&m, &p, speeds, config(10, Method::TimeDomain), b"junk").is_err());
}

/// Checkpoint body bytes with a valid checksum appended: a structural edit then has
/// to be caught by the structural check.
fn sealed(mut body: Vec<u8>) -> Vec<u8> {
    let sum = super::run::checksum(&body);
    body.extend_from_slice(&sum.to_le_bytes());
    body
}

#[test]
fn damaged_or_edited_checkpoints_are_refused() {
    let m = table1();
    let p = sinusoid(200, 0.002, 0.1, 1e-6);
    let speeds = SpeedSource::Random {
        distribution: case_study_normal(),
        seed: 2,
    };
    for method in [Method::TimeDomain, Method::Periodic] {
        let mut cfg = config(20, method);
        cfg.snapshot_every = 3;
        let mut sim = Simulation::new(&m, &p, speeds.clone(), cfg.clone()).unwrap();
        let count = std::cell::Cell::new(0);
        sim.run(&|| count.get() >= 10, &mut |_, _| {
            count.set(count.get() + 1)
        });
        let bytes = sim.checkpoint_bytes();
        let resume = |b: &[u8]| Simulation::resume(&m, &p, speeds.clone(), cfg.clone(), b);
        assert_eq!(resume(&bytes).unwrap().done(), 10);
        // Every single flipped bit of every byte is caught (FNV-1a: a bijection per
        // step, so one changed byte always changes the sum).
        for i in 0..bytes.len() {
            for bit in [0x01u8, 0x80] {
                let mut b = bytes.clone();
                b[i] ^= bit;
                assert!(resume(&b).is_err(), "byte {i} bit {bit:#x} accepted");
            }
        }
        assert!(resume(&bytes[..bytes.len() - 1]).is_err());
        // Structural edits with a valid checksum. Layout: magic (9), fingerprint (8),
        // done (8), profile values (count, values), snapshots (count, each: passes,
        // wavelengths, amplitudes).
        let body = &bytes[..bytes.len() - 8];
        let with_done = |done: u64| {
            let mut b = body.to_vec();
            b[17..25].copy_from_slice(&done.to_le_bytes());
            sealed(b)
        };
        let msg = |b: &[u8]| resume(b).unwrap_err().to_string();
        assert_eq!(resume(&with_done(10)).unwrap().done(), 10);
        assert!(
            msg(&with_done(99)).contains("more than"),
            "{}",
            msg(&with_done(99))
        );
        // 12 passes take 5 snapshots (0, 3, 6, 9, 12), the checkpoint holds 4.
        assert!(msg(&with_done(12)).contains("snapshots"));
        // Empty profile values.
        let n = u64::from_le_bytes(body[25..33].try_into().unwrap()) as usize;
        let mut empty = body[..25].to_vec();
        empty.extend_from_slice(&0u64.to_le_bytes());
        empty.extend_from_slice(&body[33 + 8 * n..]);
        assert!(msg(&sealed(empty)).contains("wrong size"));
        // No snapshots at all.
        let mut none = body[..33 + 8 * n].to_vec();
        none.extend_from_slice(&0u64.to_le_bytes());
        assert!(msg(&sealed(none)).contains("snapshots"));
        // The last amplitude made negative; a non-finite profile value.
        let mut neg = body.to_vec();
        let at = neg.len() - 8;
        neg[at..].copy_from_slice(&(-1.0f64).to_bits().to_le_bytes());
        assert!(msg(&sealed(neg)).contains("band"));
        let mut nan = body.to_vec();
        nan[33..41].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
        assert!(msg(&sealed(nan)).contains("non-finite"));
        // Trailing bytes.
        let mut long = body.to_vec();
        long.push(0);
        assert!(msg(&sealed(long)).contains("trailing"));
    }
}

#[test]
fn a_band_without_a_wavelength_of_the_profile_is_refused_before_the_run() {
    let m = table1();
    // 64 samples at 1 m: wavelengths 64 m / k ≥ 2 m, none in 30-300 mm.
    let p = sinusoid(64, 1.0, 8.0, 1e-6);
    let speeds = SpeedSource::Random {
        distribution: case_study_normal(),
        seed: 0,
    };
    let e = Simulation::new(&m, &p, speeds, config(10, Method::TimeDomain))
        .unwrap_err()
        .to_string();
    assert!(e.contains("band") && e.contains("no wavelength"), "{e}");
}
