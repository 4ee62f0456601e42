//! Steady curving: the equilibrium of the bogie in the curve at a speed (steady
//! creepages, angle of attack, flange contact on the high rail where it occurs).
//!
//! Found by integrating the full nonlinear model on smooth rails without sleeper
//! passing (bay-average track) with the suspension and wheelset-mode dampers boosted
//! (the equilibrium does not depend on damping, only the way to it does) until the
//! velocities have died away. The same model then runs the dynamic pass about it.

use super::integrate::integrate;
use super::vehicle::{ContactOut, Vehicle, HIGH, LOW};
use crate::error::{Error, Result};

/// Damper boost while settling.
pub const SETTLE_DAMPING_BOOST: f64 = 20.0;
/// Bay weight of the smooth track used for the steady state (bay average of sin²).
pub const SETTLE_BAY_WEIGHT: f64 = 0.5;

/// The steady state and its contact forces.
#[derive(Debug, Clone)]
pub struct SteadyCurving {
    pub state: Vec<f64>,
    pub contacts: [ContactOut; 4],
    /// Wheelset angles of attack (rad), leading and trailing (yaw relative to the track).
    pub attack_angle: [f64; 2],
    /// Wheelset lateral displacements (m; + toward the low rail).
    pub lateral: [f64; 2],
    /// Largest remaining velocity of the non-spin DOFs (m/s or rad/s).
    pub residual_velocity: f64,
}

impl SteadyCurving {
    /// Σ of the lateral contact forces on the wheels (N, + toward the low rail).
    pub fn lateral_force_sum(&self) -> f64 {
        self.contacts.iter().map(|c| c.force_y).sum()
    }
    /// Σ of the vertical wheel loads (N, positive = rail carrying the wheel).
    pub fn wheel_load_sum(&self) -> f64 {
        self.contacts.iter().map(|c| -c.force_z).sum()
    }
    /// Whether the leading high wheel is in flange contact.
    pub fn leading_flange_contact(&self) -> bool {
        self.contacts[HIGH].flange_normal > 0.0
    }
    pub fn leading_low(&self) -> &ContactOut {
        &self.contacts[LOW]
    }
}

/// A starting state near equilibrium: static vertical deflections, centred wheelsets.
pub fn initial_guess(veh: &Vehicle) -> Vec<f64> {
    let l = veh.layout;
    let n = l.dofs();
    let mut y = vec![0.0; 2 * n];
    let (_, a_n) = veh.curve_accelerations();
    let wheel_load = veh.p.total_mass() * a_n / 4.0;
    let delta0 = veh.tread.penetration(wheel_load);
    let rail_defl: f64 = (0..l.n_vert)
        .map(|i| wheel_load / veh.vertical.term(i, SETTLE_BAY_WEIGHT).stiffness)
        .sum();
    for c in 0..4 {
        let r = l.rail(c);
        for i in 0..l.n_vert {
            y[r + i] = wheel_load / veh.vertical.term(i, SETTLE_BAY_WEIGHT).stiffness;
        }
    }
    let s = &veh.p.suspension;
    let z_w = delta0 + rail_defl;
    for w in 0..2 {
        y[l.wheelset(w) + 1] = z_w;
    }
    let sprung = (s.bogie_mass + s.wagon_mass) * a_n / 4.0;
    y[l.bogie() + 1] = z_w + sprung / s.kz;
    y
}

/// Settles to the steady curving state at the vehicle's speed.
pub fn steady_curving(veh: &Vehicle, dt: f64) -> Result<SteadyCurving> {
    steady_curving_from(veh, dt, None)
}

/// As `steady_curving`, starting from `start` (e.g. the steady state at a nearby
/// speed: the Monte Carlo warm-starts each pass from the previous one).
pub fn steady_curving_from(veh: &Vehicle, dt: f64, start: Option<&[f64]>) -> Result<SteadyCurving> {
    let mut v = veh.clone();
    v.damping_boost = SETTLE_DAMPING_BOOST;
    v.vertical.fixed_weight = Some(SETTLE_BAY_WEIGHT);
    v.lateral.fixed_weight = Some(SETTLE_BAY_WEIGHT);
    let mut y = match start {
        Some(s) if s.len() == v.state_len() => s.to_vec(),
        _ => initial_guess(&v),
    };
    let chunk = (0.02 / dt).ceil() as usize;
    let mut last = [ContactOut::default(); 4];
    let n = v.layout.dofs();
    let residual = |y: &[f64]| -> f64 {
        let l = v.layout;
        (0..n)
            .filter(|&i| {
                let in_ws = i < l.bogie();
                let k = i % l.per_wheelset();
                !(in_ws && (k == 5 || k == 6))
            })
            .map(|i| y[n + i].abs())
            .fold(0.0, f64::max)
    };
    let torsion_rate = |y: &[f64]| -> f64 {
        (0..2)
            .map(|w| {
                let o = v.layout.wheelset(w);
                (y[n + o + 5] - y[n + o + 6]).abs()
            })
            .fold(0.0, f64::max)
    };
    // Converged when residual velocities are below 1 µm/s (µrad/s): residual
    // inertial forces are then < 1e-4 of the wheel loads.
    for _ in 0..150 {
        integrate(&v, &mut y, dt, chunk, 0.0, None, |_, _, out| last = *out)?;
        if residual(&y) < 1e-6 && torsion_rate(&y) < 1e-5 {
            break;
        }
    }
    let res = residual(&y);
    if res > 1e-5 {
        return Err(Error::Numerical(format!(
            "steady curving did not settle (residual velocity {res:e})"
        )));
    }
    let l = v.layout;
    Ok(SteadyCurving {
        attack_angle: [y[l.wheelset(0) + 3], y[l.wheelset(1) + 3]],
        lateral: [y[l.wheelset(0)], y[l.wheelset(1)]],
        state: y,
        contacts: last,
        residual_velocity: res,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim3d::params::Sim3dParams;

    fn steady(speed: f64) -> (Vehicle, SteadyCurving) {
        let p = Sim3dParams::case_study();
        let veh = Vehicle::new(&p, speed).unwrap();
        let st = steady_curving(&veh, p.model.time_step).unwrap();
        (veh, st)
    }

    #[test]
    fn steady_curving_balances_the_loads() {
        let (veh, st) = steady(54.7 / 3.6);
        let m = veh.p.total_mass();
        let (a_u, a_n) = veh.curve_accelerations();
        eprintln!(
            "steady: y = {:?} mm, attack = {:?} mrad, flange N = {:.0} N, loads = {:?}, creep low lead = ({:.2e}, {:.2e})",
            st.lateral.map(|y| y * 1e3),
            st.attack_angle.map(|a| a * 1e3),
            st.contacts[HIGH].flange_normal,
            st.contacts.map(|c| -c.force_z),
            st.leading_low().creep_x,
            st.leading_low().creep_y
        );
        // Static equilibrium of the whole bogie: the wheel loads carry the weight and
        // the normal acceleration (tolerance: residual velocities < 1e-5 mean residual
        // inertial forces far below 1e-4 of the weight).
        assert!(
            (st.wheel_load_sum() / (m * a_n) - 1.0).abs() < 1e-4,
            "{}",
            st.wheel_load_sum()
        );
        // Lateral: the contact forces balance the unbalanced lateral acceleration
        // (toward the high rail, so the rails push toward the low rail, +y).
        assert!(
            (st.lateral_force_sum() / (m * a_u) - 1.0).abs() < 1e-3,
            "{} vs {}",
            st.lateral_force_sum(),
            m * a_u
        );
        // The leading wheelset runs with a positive angle of attack (nose toward the
        // inside of the curve is negative here: flange forward on the high rail).
        assert!(st.attack_angle[0].abs() > st.attack_angle[1].abs());
    }
}
