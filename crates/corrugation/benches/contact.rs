//! Contact-mechanics benchmarks (issue 5 targets: one SHE or Polach evaluation
//! ≤ 200 ns; one FASTSIM on a 20×20 grid ≤ 20 µs). Input: the reference case
//! with a small longitudinal creepage added.

use corrugation::contact::{
    fastsim, hertz, kalker_coefficients, polach, shen_hedrick_elkins, Bound, ContactInput,
    Creepage, Curvatures, FastsimOptions, Material, PolachParams,
};
use divan::black_box;

fn main() {
    divan::main();
}

fn input() -> ContactInput {
    ContactInput {
        creepage: Creepage {
            xi: 1e-4,
            eta: -6.25e-4,
            phi_per_m: 0.625,
        },
        normal_force_n: 82e3,
        a_m: 8e-3,
        b_m: 4e-3,
        mu: 0.3,
        material: Material::new(82e9, 0.28).unwrap(),
        speed_m_s: 15.0,
    }
}

#[divan::bench]
fn she_one_contact() -> f64 {
    let i = input();
    shen_hedrick_elkins(black_box(&i)).unwrap().fy_n
}

#[divan::bench]
fn polach_dry_one_contact() -> f64 {
    let i = input();
    polach(black_box(&i), black_box(&PolachParams::DRY))
        .unwrap()
        .fy_n
}

#[divan::bench]
fn kalker_coefficients_lookup() -> f64 {
    kalker_coefficients(black_box(8e-3), black_box(4e-3), black_box(0.28))
        .unwrap()
        .c22
}

#[divan::bench(args = [Bound::Parabolic, Bound::Elliptic])]
fn fastsim_20x20(bound: Bound) -> f64 {
    let i = input();
    fastsim(black_box(&i), &FastsimOptions::new(bound, 20))
        .unwrap()
        .fy_n
}

#[divan::bench]
fn hertz_solve() -> f64 {
    let c = Curvatures {
        a_per_m: 1.19,
        b_per_m: 3.3,
    };
    hertz(
        black_box(c),
        black_box(82e3),
        &Material::new(82e9, 0.28).unwrap(),
    )
    .unwrap()
    .a_m
}
