//! Steady curving: the equilibrium of the bogie in the curve at a speed (steady
//! creepages, angle of attack, flange contact on the high rail where it occurs).
//!
//! Solved on smooth rails without sleeper passing (bay-average track). From rest, the
//! full nonlinear model is integrated with the suspension and wheelset-mode dampers
//! boosted (the equilibrium does not depend on damping, only the way to it does)
//! until the velocities have died away, which finds the stable equilibrium; Newton's
//! method then makes it exact. From a nearby speed's steady state (a warm start),
//! Newton's method alone. The same model then runs the dynamic pass about it.

use crate::error::{Error, Result};
use crate::sim3d::integrate::{excitation, integrate_with, Stepper};
use crate::sim3d::vehicle::{ContactOut, Excitation, Vehicle, HIGH, LOW};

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
    let rail_defl = wheel_load * veh.vertical.static_compliance(SETTLE_BAY_WEIGHT);
    let coords = veh
        .vertical
        .static_coordinates(SETTLE_BAY_WEIGHT, wheel_load);
    for c in 0..4 {
        let r = l.rail(c);
        y[r..r + l.n_vert].copy_from_slice(&coords);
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
/// speed: the Monte Carlo warm-starts each pass from the previous one). A warm start
/// goes straight to Newton's method on the static equilibrium; a cold start, or a
/// warm start Newton cannot finish, first settles in time (which finds the stable
/// equilibrium), then Newton polishes it.
pub fn steady_curving_from(veh: &Vehicle, dt: f64, start: Option<&[f64]>) -> Result<SteadyCurving> {
    steady_curving_until(veh, dt, start, &|| false)
}

/// [`steady_curving_from`] that ends with [`Error::Cancelled`] soon after `stop`
/// is set (the settling in time looks at it, see `integrate_until`).
pub fn steady_curving_until(
    veh: &Vehicle,
    dt: f64,
    start: Option<&[f64]>,
    stop: &dyn Fn() -> bool,
) -> Result<SteadyCurving> {
    let v = settling_vehicle(veh);
    let warm = start.filter(|s| s.len() == v.state_len());
    if let Some(s) = warm {
        if let Some(y) = newton_equilibrium(&v, s) {
            return Ok(finish(&v, y));
        }
    }
    let y = match warm {
        Some(s) => s.to_vec(),
        None => initial_guess(&v),
    };
    let settled = settle_in_time(&v, dt, y, stop)?;
    let y = newton_equilibrium(&v, &settled).unwrap_or(settled);
    Ok(finish(&v, y))
}

/// The model the steady state is solved on: bay-average track (no sleeper passing)
/// and boosted dampers (which change the way to the equilibrium, not the equilibrium).
fn settling_vehicle(veh: &Vehicle) -> Vehicle {
    let mut v = veh.clone();
    v.damping_boost = SETTLE_DAMPING_BOOST;
    v.vertical.fixed_weight = Some(SETTLE_BAY_WEIGHT);
    v.lateral.fixed_weight = Some(SETTLE_BAY_WEIGHT);
    v
}

/// Largest velocity of the non-spin degrees of freedom.
fn residual_velocity(v: &Vehicle, y: &[f64]) -> f64 {
    let l = v.layout;
    let n = l.dofs();
    (0..n)
        .filter(|&i| {
            let in_ws = i < l.bogie();
            let k = i % l.per_wheelset();
            !(in_ws && (k == 5 || k == 6))
        })
        .map(|i| y[n + i].abs())
        .fold(0.0, f64::max)
}

/// Integrates in chunks of 0.02 s until the residual velocities are below 1 µm/s
/// (µrad/s): residual inertial forces are then < 1e-4 of the wheel loads.
fn settle_in_time(
    v: &Vehicle,
    dt: f64,
    mut y: Vec<f64>,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<f64>> {
    let chunk = (0.02 / dt).ceil() as usize;
    let n = v.layout.dofs();
    let torsion_rate = |y: &[f64]| -> f64 {
        (0..2)
            .map(|w| {
                let o = v.layout.wheelset(w);
                (y[n + o + 5] - y[n + o + 6]).abs()
            })
            .fold(0.0, f64::max)
    };
    let mut stepper = Stepper::new(v, dt);
    for _ in 0..150 {
        integrate_with(
            v,
            &mut stepper,
            &mut y,
            chunk,
            0.0,
            None,
            stop,
            |_, _, _| {},
        )?;
        if residual_velocity(v, &y) < 1e-6 && torsion_rate(&y) < 1e-5 {
            break;
        }
    }
    let res = residual_velocity(v, &y);
    if res > 1e-5 {
        return Err(Error::Numerical(format!(
            "steady curving did not settle (residual velocity {res:e})"
        )));
    }
    Ok(y)
}

/// The static equilibrium by Newton's method from `start`: the unknowns are every
/// position, except that each wheelset's low-wheel rotation slot carries the common
/// steady spin rate Ω of its two wheels (their absolute rotation does not matter,
/// only the torsion angle β_low − β_high); all other velocities are zero. The
/// residual is the accelerations. Jacobian by forward differences; a halving line
/// search (down to 1/1024 of the Newton step, which is then taken anyway). Accepted
/// when the accelerations' norm is below 1e-6 (round-off is ~1e-12); `None` if that
/// is not reached in 30 iterations (the caller then settles in time).
fn newton_equilibrium(v: &Vehicle, start: &[f64]) -> Option<Vec<f64>> {
    let l = v.layout;
    let n = l.dofs();
    let spin_slots: Vec<usize> = (0..2).map(|w| l.wheelset(w) + 5).collect();
    let mut x: Vec<f64> = start[..n].to_vec();
    for &i in &spin_slots {
        x[i] = 0.5 * (start[n + i] + start[n + i + 1]);
    }
    let base_low_rotation: Vec<f64> = spin_slots.iter().map(|&i| start[i]).collect();
    let to_state = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; 2 * n];
        y[..n].copy_from_slice(x);
        for (k, &i) in spin_slots.iter().enumerate() {
            y[i] = base_low_rotation[k];
            y[n + i] = x[i];
            y[n + i + 1] = x[i];
        }
        y
    };
    let mut out = [ContactOut::default(); 4];
    let mut dy = vec![0.0; 2 * n];
    let smooth = smooth_track(v);
    let mut residual = |x: &[f64]| -> Vec<f64> {
        v.derivatives(&to_state(x), &smooth, &mut dy, &mut out);
        dy[n..].to_vec()
    };
    let norm = |r: &[f64]| r.iter().map(|a| a * a).sum::<f64>().sqrt();
    let mut r = residual(&x);
    let r0 = norm(&r);
    for _ in 0..30 {
        let mut jac = nalgebra::DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            let h = 1e-7 * x[j].abs() + 1e-10;
            let mut xp = x.clone();
            xp[j] += h;
            let rp = residual(&xp);
            for i in 0..n {
                jac[(i, j)] = (rp[i] - r[i]) / h;
            }
        }
        let rhs = nalgebra::DVector::from_iterator(n, r.iter().map(|a| -a));
        let step = jac.lu().solve(&rhs)?;
        let mut t = 1.0;
        let current = norm(&r);
        let (next_x, next_r) = loop {
            let xt: Vec<f64> = x.iter().zip(step.iter()).map(|(a, d)| a + t * d).collect();
            let rt = residual(&xt);
            if norm(&rt) < current || t < 1e-3 {
                break (xt, rt);
            }
            t *= 0.5;
        };
        let moved = step.iter().map(|d| (t * d).abs()).fold(0.0, f64::max);
        x = next_x;
        r = next_r;
        // Converged: the accelerations are at round-off (1e-12 of the start) or the
        // step is below a picometre (picoradian).
        if norm(&r) <= 1e-12 * r0.max(1.0) || moved < 1e-12 {
            let y = to_state(&x);
            return (norm(&r) < 1e-6).then_some(y);
        }
    }
    None
}

/// The excitation of the settling model: smooth rails at the bay-average weight.
fn smooth_track(v: &Vehicle) -> Excitation {
    excitation(v, None, 0.0, 0.0)
}

/// The steady state with its contact forces.
fn finish(v: &Vehicle, y: Vec<f64>) -> SteadyCurving {
    let l = v.layout;
    let mut last = [ContactOut::default(); 4];
    let mut dy = vec![0.0; y.len()];
    v.derivatives(&y, &smooth_track(v), &mut dy, &mut last);
    SteadyCurving {
        attack_angle: [y[l.wheelset(0) + 3], y[l.wheelset(1) + 3]],
        lateral: [y[l.wheelset(0)], y[l.wheelset(1)]],
        residual_velocity: residual_velocity(v, &y),
        state: y,
        contacts: last,
    }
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

    #[test]
    fn newton_equilibrium_is_the_settled_state_and_warm_starts_agree() {
        let p = Sim3dParams::case_study();
        let veh = Vehicle::new(&p, 54.7 / 3.6).unwrap();
        let sv = settling_vehicle(&veh);
        let settled =
            settle_in_time(&sv, p.model.time_step, initial_guess(&sv), &|| false).unwrap();
        let newton = newton_equilibrium(&sv, &settled).unwrap();
        let l = sv.layout;
        let n = l.dofs();
        let spins = [l.wheelset(0) + 5, l.wheelset(1) + 5];
        // Positions: the settled state stops at residual velocities < 1e-6 m/s; with
        // the slowest settling time constants (~0.1 s) it is within ~1e-7 m of the
        // equilibrium, so 1e-6 m (rad) bounds the difference.
        let d = (0..n)
            .filter(|i| !spins.contains(i))
            .map(|i| (settled[i] - newton[i]).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-6, "{d:e}");
        // Newton's state is static: accelerations at round-off.
        let mut dy = vec![0.0; 2 * n];
        let mut out = [ContactOut::default(); 4];
        sv.derivatives(&newton, &smooth_track(&sv), &mut dy, &mut out);
        let acc = dy[n..].iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        assert!(acc < 1e-9, "{acc:e}");
        // A warm start from another speed converges to the cold solution.
        let other = Vehicle::new(&p, 40.0 / 3.6).unwrap();
        let from_other = steady_curving(&other, p.model.time_step).unwrap();
        let warm = steady_curving_from(&veh, p.model.time_step, Some(&from_other.state)).unwrap();
        let cold = steady_curving(&veh, p.model.time_step).unwrap();
        // (Both wheel rotations are left out: their absolute values are arbitrary.)
        let rotations = [spins[0], spins[0] + 1, spins[1], spins[1] + 1];
        let d = (0..n)
            .filter(|i| !rotations.contains(i))
            .map(|i| (warm.state[i] - cold.state[i]).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-12, "{d:e}");
    }
}
