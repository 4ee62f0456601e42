//! The 3D model's contact constants from measured wheel and rail profiles (optional
//! input; without it the model uses the Appendix B radii and angles and the site's
//! conicity, crown radius and flange clearance).
//!
//! The model's contact is linearised (vehicle.rs: rolling radius r0 ± λy, a separate
//! flange contact beyond a clearance), so the profiles fix exactly those constants.
//! They are read off the `wheel-rail` command's geometry
//! ([`crate::contact::wheel_rail`]): the same profile readers and contact
//! coordinates, the rail inclined and placed by its gauge point and the wheel by its
//! flange back ([`TrackLayout`]), and the same contact-point search (the wheel's
//! strips' interpenetration, [`search::strips`]) for the right wheel of a wheelset
//! shifted laterally by u without yaw or roll. The wheel's tread and flange are
//! separate zones (the flange zone starts where the wheel's slope, from the taping
//! line toward the flange, first exceeds [`FLANGE_SLOPE`]); the contact of a zone is
//! its most interpenetrating strip, the point `wheel-rail` loads first:
//! - tread radius offset and contact angle: the tread contact at u = 0 (its strip's
//!   radius minus the nominal one; the rail slope there, `wheel-rail`'s
//!   `contact_angle_rad`), and the conicity: the least-squares slope of the tread
//!   contact's radius against u over |u| ≤ clearance/2;
//! - rail crown radius: the radius of curvature of a parabola fitted to the placed
//!   rail over ±[`CROWN_FIT_M`] about the u = 0 contact (the model's Hertz patch takes
//!   the wheel transversely straight);
//! - flange clearance: the least u > 0 at which the flange zone interpenetrates as
//!   far as the tread (bisection to 1e-9 m); the flange angle (minus the rail slope,
//!   > 0) and radius offset at that contact.

use crate::contact::wheel_rail::search::{self, Strip};
use crate::contact::wheel_rail::track::{PlacedRail, PlacedWheelset};
use crate::contact::wheel_rail::{TrackLayout, WheelsetPose};
use crate::error::{Error, Result};
use crate::io::{MeasuredProfile, TransverseProfile};

/// Wheel slope (dz/dy toward the flange) at which the flange zone begins (≈ 27°).
pub const FLANGE_SLOPE: f64 = 0.5;
/// Half-width of the crown-radius fit (m).
pub const CROWN_FIT_M: f64 = 5e-3;
/// Grid of the flange-start scan (m).
const GRID_M: f64 = 5e-5;
/// Largest lateral displacement searched for flange contact (m).
const MAX_CLEARANCE_M: f64 = 0.03;

/// The model's contact constants derived from profiles.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ProfileGeometry {
    /// Tread contact radius minus the nominal rolling radius, centred wheelset (m).
    pub rolling_radius_offset_m: f64,
    pub conicity: f64,
    /// Rail slope angle at the centred tread contact (rad; `wheel-rail`'s sign).
    pub tread_contact_angle_rad: f64,
    pub rail_crown_radius_m: f64,
    pub flange_clearance_m: f64,
    pub flange_angle_rad: f64,
    /// Flange contact radius minus the nominal rolling radius (m).
    pub flange_radius_offset_m: f64,
    /// Nominal radius the offsets are from (m).
    pub nominal_radius_m: f64,
}

/// Where the wheel's flange zone starts (wheel y, m; the flange lies at smaller y):
/// scanning from the taping line toward the flange (so a field-side chamfer is not
/// taken for it), the first grid step whose rise toward the flange is above
/// FLANGE_SLOPE.
fn flange_start(wheel: &TransverseProfile) -> Result<f64> {
    let (a, last) = wheel.span();
    let b = last.min(0.0);
    let n = ((b - a).max(0.0) / GRID_M) as usize;
    let rise = |y: f64| Some((wheel.at(y - GRID_M)? - wheel.at(y)?) / GRID_M);
    (0..n)
        .map(|i| b - i as f64 * GRID_M)
        .find(|&y| rise(y).is_some_and(|s| s > FLANGE_SLOPE))
        .ok_or_else(|| Error::param("wheel profile", "has no flange (slope never exceeds 0.5)"))
}

/// The wheel and rail on the track, searched at lateral shifts.
struct Geometry<'a> {
    wheel: &'a TransverseProfile,
    rail: PlacedRail,
    layout: TrackLayout,
    flange_from: f64,
}

impl Geometry<'_> {
    /// The most interpenetrating strip of the tread and of the flange zone at shift u.
    fn contacts(&self, u: f64) -> (Option<Strip>, Option<Strip>) {
        let pose = WheelsetPose {
            lateral_shift_m: u,
            ..WheelsetPose::default()
        };
        let wheelset = PlacedWheelset::new(pose, &self.layout);
        let strips = search::strips(
            self.wheel,
            self.layout.nominal_radius_m,
            &wheelset,
            &self.rail,
        );
        let best = |flange: bool| {
            strips
                .iter()
                .filter(|s| (s.y_wheel_m <= self.flange_from) == flange)
                .max_by(|a, b| a.penetration_m.total_cmp(&b.penetration_m))
                .copied()
        };
        (best(false), best(true))
    }

    fn tread(&self, u: f64) -> Result<Strip> {
        self.contacts(u).0.ok_or_else(no_overlap)
    }

    /// How far the flange stays above the tread's contact (m; ∞ while no flange
    /// strip is over the rail).
    fn relative(&self, u: f64) -> Result<f64> {
        let (t, f) = self.contacts(u);
        let t = t.ok_or_else(no_overlap)?;
        Ok(f.map_or(f64::INFINITY, |f| t.penetration_m - f.penetration_m))
    }
}

fn no_overlap() -> Error {
    Error::param("wheel/rail profiles", "do not overlap laterally")
}

/// The model's contact constants from a wheel and a rail profile on `layout` (its
/// nominal radius the model's rolling radius).
pub fn profile_geometry(
    wheel: &MeasuredProfile,
    rail: &MeasuredProfile,
    layout: &TrackLayout,
) -> Result<ProfileGeometry> {
    layout.validate()?;
    let g = Geometry {
        wheel: &wheel.profile,
        rail: PlacedRail::new(&rail.profile, layout)?,
        layout: *layout,
        flange_from: flange_start(&wheel.profile)?,
    };
    if g.relative(0.0)? <= 0.0 {
        return Err(Error::param(
            "wheel/rail profiles",
            "the flange touches with the wheelset centred",
        ));
    }
    let clearance = flange_clearance(&g)?;
    let flange = g.contacts(clearance).1.ok_or_else(no_overlap)?;
    let centred = g.tread(0.0)?;
    let r0 = layout.nominal_radius_m;
    // Conicity: least-squares slope through the centred radius over |u| ≤ c/2.
    let (mut suu, mut sur) = (0.0, 0.0);
    for k in -10..=10 {
        let u = clearance / 2.0 * k as f64 / 10.0;
        let dr = g.tread(u)?.radius_m - centred.radius_m;
        suu += u * u;
        sur += u * dr;
    }
    Ok(ProfileGeometry {
        rolling_radius_offset_m: centred.radius_m - r0,
        conicity: sur / suu,
        tread_contact_angle_rad: search::contact_angle(&centred, &g.rail)?,
        rail_crown_radius_m: crown_radius(&g.rail, centred.point[1])?,
        flange_clearance_m: clearance,
        flange_angle_rad: -search::contact_angle(&flange, &g.rail)?,
        flange_radius_offset_m: flange.radius_m - r0,
        nominal_radius_m: r0,
    })
}

/// The least shift at which the flange interpenetrates as far as the tread.
fn flange_clearance(g: &Geometry<'_>) -> Result<f64> {
    let step = 1e-4;
    let mut u_hi = step;
    while g.relative(u_hi)? > 0.0 {
        u_hi += step;
        if u_hi > MAX_CLEARANCE_M {
            return Err(Error::param(
                "wheel/rail profiles",
                "no flange contact within 30 mm of lateral displacement",
            ));
        }
    }
    let mut u_lo = u_hi - step;
    while u_hi - u_lo > 1e-9 {
        let mid = 0.5 * (u_lo + u_hi);
        if g.relative(mid)? > 0.0 {
            u_lo = mid;
        } else {
            u_hi = mid;
        }
    }
    Ok(u_hi)
}

/// Transverse radius of the placed rail at track y from a parabola
/// z = c0 + c1 t + c2 t² fitted over ±CROWN_FIT_M (least squares; z down, so a
/// convex crown has c2 > 0).
fn crown_radius(rail: &PlacedRail, y: f64) -> Result<f64> {
    let pts: Vec<(f64, f64)> = (-100..=100)
        .map(|i| CROWN_FIT_M * i as f64 / 100.0)
        .filter_map(|t| Some((t, rail.z_at(y + t)?)))
        .collect();
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut v = nalgebra::Vector3::<f64>::zeros();
    for &(t, z) in &pts {
        let b = nalgebra::Vector3::new(1.0, t, t * t);
        m += b * b.transpose();
        v += b * z;
    }
    let c = m
        .lu()
        .solve(&v)
        .ok_or_else(|| Error::param("rail profile", "too few points at the contact"))?;
    if !(c[2] > 0.0) {
        return Err(Error::param(
            "rail profile",
            "the crown is not convex at the contact point",
        ));
    }
    // Radius of curvature of the section: (1 + z'²)^{3/2} / |z''| at the contact.
    Ok((1.0 + c[1] * c[1]).powf(1.5) / (2.0 * c[2]))
}

impl crate::sim3d::params::Sim3dParams {
    /// The same parameters with the contact constants derived from transverse
    /// profiles (`geometry::profile_geometry`): conicity, tread and flange contact
    /// radii, flange angle and clearance, rail crown radius, checked against the
    /// ranges the site keys have. (A derived bending mode keeps the nominal radius:
    /// the offset is a few mm on 421 mm.)
    pub fn with_profile_geometry(&self, g: &ProfileGeometry) -> Result<Self> {
        let mut p = self.clone();
        let nominal = p.wheelset.rolling_radius;
        p.wheelset.rolling_radius = crate::site::params_3d::pos(
            "profiles: tread radius",
            nominal + g.rolling_radius_offset_m,
        )?;
        p.wheelset.flange_radius = crate::site::params_3d::pos(
            "profiles: flange radius",
            nominal + g.flange_radius_offset_m,
        )?;
        p.wheelset.conicity =
            crate::error::require_in_range("profiles: conicity", g.conicity, 1e-4, 0.5)?;
        p.wheelset.flange_angle = crate::error::require_in_range(
            "profiles: flange angle",
            g.flange_angle_rad,
            0.1,
            std::f64::consts::FRAC_PI_2 - 1e-3,
        )?;
        p.wheelset.flange_clearance =
            crate::site::params_3d::pos("profiles: flange clearance", g.flange_clearance_m)?;
        p.curve.rail_crown_radius =
            crate::site::params_3d::pos("profiles: rail crown radius", g.rail_crown_radius_m)?;
        Ok(p)
    }
}

#[cfg(test)]
#[path = "geometry_tests.rs"]
mod tests;
