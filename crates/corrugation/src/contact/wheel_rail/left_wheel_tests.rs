//! The left-wheel convention: a left wheel on the mirror image of a right wheel's
//! profiles (the SIMPACK files with every point's y negated and `mirror.y` toggled,
//! so that the reader's processing gives back the same contact-coordinate curve) at
//! the mirrored position (lateral shift, yaw and roll negated) is the mirrored
//! problem: the lateral force on the rail flips sign; FX, FZ and per patch FN, FX,
//! FS, PMAX, the contact angle and |y_rail| are the right wheel's. The mirrored
//! problem in the side frame is the same arithmetic, so equal to the last bit.

use super::*;
use crate::contact::study::LawName;
use crate::contact::{Bound, FastsimVariant, Material, PolachParams};
use crate::io::{read_measured_profile, ProfileKind};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../validation/manchester_a22")
        .join(name)
}

/// SIMPACK profile text mirrored in y: points' y negated, `mirror.y` toggled.
pub fn mirrored_simpack(text: &str) -> String {
    let mut in_points = false;
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim();
        let new = if t.starts_with("point.begin") {
            in_points = true;
            line.to_string()
        } else if t.starts_with("point.end") {
            in_points = false;
            line.to_string()
        } else if in_points && !t.starts_with('!') && !t.is_empty() {
            let mut parts = t.split_whitespace();
            let y: f64 = parts.next().unwrap().parse().unwrap();
            let rest: Vec<&str> = parts.collect();
            format!("{:.7E}\t{}", -y, rest.join("\t"))
        } else if t.starts_with("mirror.y") {
            let (key, value) = line.split_once('=').unwrap();
            let flag = value.trim_start().chars().next().unwrap();
            let toggled = if flag == '1' { '0' } else { '1' };
            let rest = value.trim_start()[1..].to_string();
            format!("{key}=  {toggled}{rest}")
        } else {
            line.to_string()
        };
        out.push_str(&new);
        out.push('\n');
    }
    out
}

fn request(wheel: &Path, rail: &Path, side: Side, pose: WheelsetPose) -> WheelRailRequest {
    WheelRailRequest {
        wheel: read_measured_profile(wheel, ProfileKind::Wheel).unwrap(),
        rail: read_measured_profile(rail, ProfileKind::Rail).unwrap(),
        side,
        layout: TrackLayout {
            rail_inclination: 0.0,
            ..TrackLayout::STANDARD
        },
        pose,
        vertical_load_n: 1e4,
        speed_m_s: 2.0,
        pitch_rate_rad_s: Some(-4.2635629),
        friction: 0.3,
        material: Material::new(82e9, 0.28).unwrap(),
        law: LawName::Fastsim.law(
            PolachParams::DRY,
            Bound::Parabolic,
            40,
            FastsimVariant::Corrected,
        ),
    }
}

#[test]
fn a_left_wheel_on_mirrored_profiles_is_the_mirrored_right_wheel() {
    let dir = std::env::temp_dir().join(format!("corr-left-wheel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mirror = |name: &str| {
        let p = dir.join(name);
        let text = std::fs::read_to_string(data(name)).unwrap();
        std::fs::write(&p, mirrored_simpack(&text)).unwrap();
        p
    };
    let (wl, rl) = (mirror("MBench_S1002_v3.prw"), mirror("MBench_UIC60_v3.prr"));
    let (wr, rr) = (data("MBench_S1002_v3.prw"), data("MBench_UIC60_v3.prr"));
    // The mirrored files describe the same curves once processed.
    let same = |a: &Path, b: &Path, kind| {
        read_measured_profile(a, kind).unwrap().profile
            == read_measured_profile(b, kind).unwrap().profile
    };
    assert!(same(&wl, &wr, ProfileKind::Wheel) && same(&rl, &rr, ProfileKind::Rail));
    // A tread position and a flange one (the benchmark's case at 7 mm).
    for (shift, yaw, roll) in [(0.002, 0.0048, 0.0), (0.007, 0.0168, -0.006393)] {
        let right = WheelsetPose {
            lateral_shift_m: shift,
            yaw_rad: yaw,
            roll_rad: roll,
        };
        let left = WheelsetPose {
            lateral_shift_m: -shift,
            yaw_rad: -yaw,
            roll_rad: -roll,
        };
        let r = wheel_rail_contact(&request(&wr, &rr, Side::Right, right)).unwrap();
        let l = wheel_rail_contact(&request(&wl, &rl, Side::Left, left)).unwrap();
        eprintln!(
            "shift {} mm: right FY {:.3} FZ {:.3}, left FY {:.3} FZ {:.3}; y_rail right {:?} left {:?}",
            shift * 1e3,
            r.total.fy_n,
            r.total.fz_n,
            l.total.fy_n,
            l.total.fz_n,
            r.patches.iter().map(|p| p.y_rail_m * 1e3).collect::<Vec<_>>(),
            l.patches.iter().map(|p| p.y_rail_m * 1e3).collect::<Vec<_>>(),
        );
        // Not vacuous: a lateral force to flip (33 N on the tread, kN on the flange).
        assert!(r.total.fy_n.abs() > 10.0, "{r:?}");
        assert_eq!(l.total.fy_n, -r.total.fy_n);
        assert_eq!((l.total.fx_n, l.total.fz_n), (r.total.fx_n, r.total.fz_n));
        assert_eq!(l.patches.len(), r.patches.len());
        for (a, b) in l.patches.iter().zip(&r.patches) {
            assert_eq!(a.normal, b.normal);
            assert_eq!((a.fx_n, a.fs_n), (b.fx_n, b.fs_n));
            assert_eq!(a.contact_angle_rad, b.contact_angle_rad);
            assert_eq!(a.y_rail_m.abs(), b.y_rail_m.abs());
            assert_eq!(a.z_rail_m, b.z_rail_m);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
