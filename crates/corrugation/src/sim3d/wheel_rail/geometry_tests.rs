use super::*;
use crate::contact::wheel_rail::{wheel_rail_contact, Side, WheelRailContact, WheelRailRequest};
use crate::contact::{Bound, FastsimOptions, Law, Material};
use crate::io::{read_measured_profile, ProfileFormat, ProfileKind};

const LAMBDA: f64 = 0.05;
const ROOT_M: f64 = 0.032;
const FLANGE: f64 = 2.0;
const CROWN_R: f64 = 0.3;
const CROWN_END: f64 = 0.02;
const CORNER_R: f64 = 0.013;

/// A profile from points drawn with y toward the flange / gauge side (the CSV
/// convention), in contact coordinates (y toward the field, z down): `rail` turns a
/// height into a depth.
fn measured(kind: ProfileKind, pts: Vec<(f64, f64)>) -> MeasuredProfile {
    let sign = if kind == ProfileKind::Rail { -1.0 } else { 1.0 };
    let (y, z): (Vec<f64>, Vec<f64>) = pts.into_iter().rev().map(|(y, z)| (-y, sign * z)).unzip();
    MeasuredProfile {
        kind,
        format: ProfileFormat::Csv,
        profile: TransverseProfile::new(y, z).unwrap(),
    }
}

/// A conical tread of conicity λ up to the flange root at 32 mm, then a straight
/// flange face of slope 2 (63°) to 30 mm depth; 0.1 mm points.
fn cone_wheel() -> MeasuredProfile {
    let pts = (-400..=460)
        .map(|i| {
            let y = i as f64 * 1e-4;
            let z = if y < ROOT_M {
                LAMBDA * y
            } else {
                LAMBDA * ROOT_M + FLANGE * (y - ROOT_M)
            };
            (y, z)
        })
        .collect();
    measured(ProfileKind::Wheel, pts)
}

fn crown(y: f64) -> f64 {
    CROWN_R - (CROWN_R * CROWN_R - y * y).sqrt()
}

/// Centre (y, z) of the gauge-corner circle tangent to the crown at CROWN_END.
fn corner_centre() -> (f64, f64) {
    let (py, pz) = (CROWN_END, -crown(CROWN_END));
    let (ny, nz) = (py / CROWN_R, (pz + CROWN_R) / CROWN_R);
    (py - CORNER_R * ny, pz - CORNER_R * nz)
}

/// Rail head (heights): crown circle (R = 300 mm) to 20 mm, then a tangent
/// gauge-corner circle (13 mm) down to nearly vertical, then (`face`) a gauge face of
/// slope 20 to 30 mm depth; 0.1 mm points.
fn rail(face: bool) -> MeasuredProfile {
    let (yc, zc) = corner_centre();
    let end = yc + 0.999 * CORNER_R;
    let corner = |y: f64| zc + (CORNER_R * CORNER_R - (y - yc).powi(2)).sqrt();
    let mut pts: Vec<(f64, f64)> = (-300..)
        .map(|i| i as f64 * 1e-4)
        .take_while(|&y| y <= end)
        .map(|y| (y, if y <= CROWN_END { -crown(y) } else { corner(y) }))
        .collect();
    if face {
        let (y0, z0) = *pts.last().unwrap();
        pts.extend((1..=80).map(|i| (y0 + i as f64 * 1e-5, z0 - 20.0 * i as f64 * 1e-5)));
    }
    measured(ProfileKind::Rail, pts)
}

/// The layout of the closed forms: no inclination and the wheel's taping line over
/// the rail's origin (the gauge point 10 mm down: the corner reaches 13 mm).
fn over_the_crown(rail: &MeasuredProfile) -> TrackLayout {
    let base = TrackLayout {
        rail_inclination: 0.0,
        gauge_height_m: 0.01,
        ..TrackLayout::STANDARD
    };
    let origin = PlacedRail::new(&rail.profile, &base).unwrap().origin_y_m;
    TrackLayout {
        flange_back_offset_m: origin - 0.5 * base.flange_back_m,
        ..base
    }
}

#[test]
fn cone_and_circular_rail_give_the_closed_forms() {
    let r = rail(false);
    let g = profile_geometry(&cone_wheel(), &r, &over_the_crown(&r)).unwrap();
    // Tread: the cone touches where the crown's slope is −λ, at y_t = λR/√(1+λ²),
    // whatever u, so the contact radius moves by exactly λ u; on the 0.1 mm strips
    // the radius is the cone's at the strip nearest y_t (≤ λ·0.05 mm = 2.5 µm), so
    // the least-squares slope over u_k = (c/2)·k/10, k = −10 … 10, is off by at most
    // 2.5 µm·Σ|u_k|/Σu_k² = 2.5 µm·11/(0.77·c/2) = 1.5e-3 at c = 4.7 mm.
    let y_t = LAMBDA * CROWN_R / (1.0 + LAMBDA * LAMBDA).sqrt();
    assert!((g.conicity - LAMBDA).abs() < 1.5e-3, "{g:?}");
    assert!(
        (g.rolling_radius_offset_m - LAMBDA * y_t).abs() < 5e-6,
        "{g:?}"
    );
    // The rail slope under the tread contact is the cone's: −λ toward the gauge.
    assert!(
        (g.tread_contact_angle_rad + LAMBDA.atan()).abs() < 1e-3,
        "{g:?}"
    );
    // Crown: the curvature of a parabola fitted to a circle over ±5 mm: within
    // (5/300)² of 1/R.
    assert!(
        (g.rail_crown_radius_m / CROWN_R - 1.0).abs() < 1e-3,
        "{g:?}"
    );
    // Flange: the face touches the corner circle where its slope is −2, at
    // y_f = y_c + ρ·2/√5; the flange gap (face over that point) equals the tread's
    // gap at u = clearance, both linear in u:
    // −(λ·root + 2(y_f + u − root)) − z_f = −λ(y_t + u) + crown(y_t). The strips
    // sample the face every 0.1 mm: 1e-5 m.
    let (yc, zc) = corner_centre();
    let dy = CORNER_R * FLANGE / (1.0 + FLANGE * FLANGE).sqrt();
    let (y_f, z_f) = (yc + dy, zc + (CORNER_R * CORNER_R - dy * dy).sqrt());
    let lhs0 = -(LAMBDA * ROOT_M + FLANGE * (y_f - ROOT_M)) - z_f;
    let rhs0 = -LAMBDA * y_t + crown(y_t);
    let u = (lhs0 - rhs0) / (FLANGE - LAMBDA);
    assert!(
        (g.flange_clearance_m - u).abs() < 1e-5,
        "{} vs {u}",
        g.flange_clearance_m
    );
    assert!((g.flange_angle_rad - FLANGE.atan()).abs() < 2e-3, "{g:?}");
    let r_f = LAMBDA * ROOT_M + FLANGE * (y_f + u - ROOT_M);
    assert!((g.flange_radius_offset_m - r_f).abs() < 1e-4, "{g:?}");
}

#[test]
fn a_field_side_chamfer_is_not_the_flange() {
    // A chamfer rising at slope 1 toward the field side (beyond 35 mm): same
    // constants as without it (the contact never reaches it).
    let plain = cone_wheel();
    let mut chamfered = plain.clone();
    for (y, z) in chamfered
        .profile
        .y_m
        .iter()
        .zip(chamfered.profile.z_m.iter_mut())
    {
        if *y > 0.035 {
            *z += y - 0.035;
        }
    }
    let r = rail(false);
    let layout = over_the_crown(&r);
    let (a, b) = (
        profile_geometry(&plain, &r, &layout).unwrap(),
        profile_geometry(&chamfered, &r, &layout).unwrap(),
    );
    assert_eq!(a, b);
}

#[test]
fn unusable_profiles_are_errors() {
    let flat = measured(
        ProfileKind::Wheel,
        (0..50).map(|i| (i as f64 * 1e-3, 0.0)).collect(),
    );
    let r = rail(false);
    let e = profile_geometry(&flat, &r, &over_the_crown(&r))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no flange"), "{e}");
}

fn manchester(name: &str, kind: ProfileKind) -> MeasuredProfile {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation/manchester_a22");
    read_measured_profile(&dir.join(name), kind).unwrap()
}

/// `wheel-rail` for the right wheel at lateral shift u (no yaw, no roll).
fn wheel_rail_at(
    wheel: &MeasuredProfile,
    rail: &MeasuredProfile,
    layout: &TrackLayout,
    u: f64,
) -> WheelRailContact {
    let req = WheelRailRequest {
        wheel: wheel.clone(),
        rail: rail.clone(),
        side: Side::Right,
        layout: *layout,
        pose: WheelsetPose {
            lateral_shift_m: u,
            ..WheelsetPose::default()
        },
        vertical_load_n: 1e4,
        speed_m_s: 2.0,
        pitch_rate_rad_s: None,
        friction: 0.3,
        material: Material::new(82e9, 0.28).unwrap(),
        law: Law::Fastsim(FastsimOptions::new(Bound::Parabolic, 10)),
    };
    wheel_rail_contact(&req).unwrap()
}

/// The constants against `wheel-rail` evaluations: the centred tread patch's
/// rolling radius and contact angle, the conicity as the least-squares slope of the
/// `wheel-rail` tread patch's radius at the same 21 shifts, and at u = clearance a
/// flange patch with the flange radius and angle. The same strips at the same pose:
/// equal to rounding (1e-12 m, 1e-12 rad; the conicity to 1e-9 relative).
fn check_against_wheel_rail(
    name: &str,
    w: &MeasuredProfile,
    r: &MeasuredProfile,
    layout: &TrackLayout,
) {
    let g = profile_geometry(w, r, layout).unwrap();
    let r0 = layout.nominal_radius_m;
    let centred = wheel_rail_at(w, r, layout, 0.0);
    let tread = &centred.patches[0];
    eprintln!("{name}: 3D constants {g:?}");
    eprintln!(
        "{name}: wheel-rail at 0 mm: radius − R0 {:.6} mm, angle {:.6} rad",
        (tread.rolling_radius_m - r0) * 1e3,
        tread.contact_angle_rad
    );
    assert!((tread.rolling_radius_m - r0 - g.rolling_radius_offset_m).abs() < 1e-12);
    assert!((tread.contact_angle_rad - g.tread_contact_angle_rad).abs() < 1e-12);
    let c = g.flange_clearance_m;
    let (mut suu, mut sur) = (0.0, 0.0);
    for k in -10..=10 {
        let u = c / 2.0 * k as f64 / 10.0;
        let p = &wheel_rail_at(w, r, layout, u).patches[0];
        suu += u * u;
        sur += u * (p.rolling_radius_m - tread.rolling_radius_m);
    }
    eprintln!("{name}: conicity from wheel-rail {:.6}", sur / suu);
    assert!((sur / suu / g.conicity - 1.0).abs() < 1e-9, "{}", sur / suu);
    let at_c = wheel_rail_at(w, r, layout, c);
    // The flange patch: the steepest (the tread's, if it still touches, is flatter).
    let flange = at_c
        .patches
        .iter()
        .min_by(|a, b| a.contact_angle_rad.total_cmp(&b.contact_angle_rad))
        .unwrap_or_else(|| panic!("{name}: no patch at {c} m"));
    assert!(
        flange.contact_angle_rad < tread.contact_angle_rad - 0.1,
        "{at_c:?}"
    );
    eprintln!(
        "{name}: wheel-rail at {:.4} mm: flange radius − R0 {:.6} mm, angle {:.6} rad",
        c * 1e3,
        (flange.rolling_radius_m - r0) * 1e3,
        -flange.contact_angle_rad
    );
    assert!((flange.rolling_radius_m - r0 - g.flange_radius_offset_m).abs() < 1e-12);
    assert!((-flange.contact_angle_rad - g.flange_angle_rad).abs() < 1e-12);
}

#[test]
fn the_constants_are_what_wheel_rail_computes_on_manchester_s1002_uic60() {
    // The benchmark's layout: the UIC60 drawn already inclined (no further
    // inclination), standard gauge and flange-back distance, R0 = 460 mm.
    let layout = TrackLayout {
        rail_inclination: 0.0,
        ..TrackLayout::STANDARD
    };
    let w = manchester("MBench_S1002_v3.prw", ProfileKind::Wheel);
    let r = manchester("MBench_UIC60_v3.prr", ProfileKind::Rail);
    check_against_wheel_rail("S1002/UIC60", &w, &r, &layout);
}

#[test]
fn the_constants_are_what_wheel_rail_computes_on_the_cone_and_crown() {
    // The closed-form profiles (with a gauge face to 30 mm for the 14 mm gauge
    // point) on the standard layout, rail inclined 1:40.
    check_against_wheel_rail(
        "cone/crown",
        &cone_wheel(),
        &rail(true),
        &TrackLayout::STANDARD,
    );
}
