//! Fixed-step integration of one bogie pass (classical Runge–Kutta, 4th order).
//!
//! Step choice: the stiffest parts are the contact on the lightest rail mode (Hertz
//! k_H ≈ 1.2e9 N/m on 40 kg with k = 1–2e9 N/m: ω ≈ 8e3 rad/s) and the heavily damped
//! on-sleeper vertical mode 1 (c/m = 1e5 1/s). RK4 is stable for |λ·dt| < 2.78 on the
//! negative real axis, so dt = 2e-5 s (λ dt = 2 for that mode, ω dt = 0.16 for the
//! contact) is stable and resolves the 100–1000 Hz band with ≥ 50 steps per period;
//! `tests::halving_the_step` shows convergence. At 15 m/s one step is 0.3 mm, below
//! the 1 mm profile spacing, so every profile sample is seen.

use super::vehicle::{ContactOut, Excitation, Vehicle};
use crate::error::{Error, Result};

/// The rails' profiles for a pass: heights (m, up = +) at uniform spacing, periodic
/// with the record length (the section is run as a loop, see `run_pass`).
#[derive(Debug, Clone, PartialEq)]
pub struct RailProfiles {
    pub spacing: f64,
    /// [low, high].
    pub heights: [Vec<f64>; 2],
}

impl RailProfiles {
    pub fn len(&self) -> usize {
        self.heights[0].len()
    }
    pub fn is_empty(&self) -> bool {
        self.heights[0].is_empty()
    }
    pub fn length(&self) -> f64 {
        self.len() as f64 * self.spacing
    }
    /// Linear interpolation of rail s at x (periodic).
    #[inline]
    pub fn height(&self, s: usize, x: f64) -> f64 {
        let h = &self.heights[s];
        let n = h.len();
        let u = (x / self.spacing).rem_euclid(n as f64);
        let i = (u.floor() as usize).min(n - 1);
        let t = u - i as f64;
        let j = if i + 1 == n { 0 } else { i + 1 };
        h[i] + t * (h[j] - h[i])
    }
}

/// What a pass produces.
#[derive(Debug, Clone, PartialEq)]
pub struct PassResult {
    /// Tread frictional energy deposited per profile sample (J), [low, high] rail.
    pub energy: [Vec<f64>; 2],
    /// Longitudinal and lateral parts, summed over samples and wheels, per rail (J).
    pub energy_long: [f64; 2],
    pub energy_lat: [f64; 2],
    /// Energy-weighted mean contact semi-axes (a, b) per rail (m).
    pub semi_axes: [(f64, f64); 2],
    /// Leading low wheel, per profile sample: lateral and longitudinal frictional power (W).
    pub power_lat_lead_low: Vec<f64>,
    pub power_long_lead_low: Vec<f64>,
    /// Normal force of the leading low wheel per sample (N).
    pub normal_lead_low: Vec<f64>,
    /// Flange frictional energy (J, not applied to the running band).
    pub flange_energy: f64,
    pub steps: usize,
}

/// Workspace of the RK4 scheme.
struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Rk4 {
    fn new(n: usize) -> Self {
        Rk4 {
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
        }
    }

    /// One step; the contact results are those of the first stage (time t).
    fn step(
        &mut self,
        veh: &Vehicle,
        y: &mut [f64],
        dt: f64,
        ex: [&Excitation; 3],
        out: &mut [ContactOut; 4],
    ) {
        let mut scratch = [ContactOut::default(); 4];
        let [k1, k2, k3, k4] = &mut self.k;
        veh.derivatives(y, ex[0], k1, out);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + 0.5 * dt * k1[i];
        }
        veh.derivatives(&self.tmp, ex[1], k2, &mut scratch);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + 0.5 * dt * k2[i];
        }
        veh.derivatives(&self.tmp, ex[1], k3, &mut scratch);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + dt * k3[i];
        }
        veh.derivatives(&self.tmp, ex[2], k4, &mut scratch);
        for i in 0..y.len() {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

/// Excitation of the four contacts with the bogie centre at X.
pub fn excitation(
    veh: &Vehicle,
    rails: Option<&RailProfiles>,
    x_bogie: f64,
    length: f64,
) -> Excitation {
    let mut ex = Excitation::default();
    for w in 0..2 {
        let x = x_bogie + veh.wheelset_x(w);
        let xp = if length > 0.0 {
            x.rem_euclid(length)
        } else {
            x
        };
        for s in 0..2 {
            let c = 2 * w + s;
            ex.height[c] = rails.map(|r| r.height(s, xp)).unwrap_or(0.0);
            ex.bay_weight[c] = veh.vertical.weight(xp);
        }
    }
    ex
}

/// Integrates for `duration` from state `y` with the excitation as a function of the
/// bogie position; `each(step, x_bogie, out)` sees every step's contact results.
pub fn integrate<F: FnMut(usize, f64, &[ContactOut; 4])>(
    veh: &Vehicle,
    y: &mut [f64],
    dt: f64,
    steps: usize,
    x_start: f64,
    rails: Option<&RailProfiles>,
    mut each: F,
) -> Result<()> {
    let mut rk = Rk4::new(y.len());
    let length = rails.map(|r| r.length()).unwrap_or(0.0);
    let mut out = [ContactOut::default(); 4];
    let v = veh.speed;
    let mut ex0 = excitation(veh, rails, x_start, length);
    for k in 0..steps {
        let x = x_start + v * dt * k as f64;
        let exh = excitation(veh, rails, x + 0.5 * v * dt, length);
        let ex1 = excitation(veh, rails, x + v * dt, length);
        rk.step(veh, y, dt, [&ex0, &exh, &ex1], &mut out);
        each(k, x, &out);
        ex0 = ex1;
        if k % 4096 == 0 && y.iter().any(|a| !a.is_finite()) {
            return Err(Error::Numerical(format!(
                "3D integration diverged at t = {:.4} s (dt = {dt:e} s too large?)",
                k as f64 * dt
            )));
        }
    }
    if y.iter().any(|a| !a.is_finite()) {
        return Err(Error::Numerical("3D integration diverged".into()));
    }
    Ok(())
}

/// One bogie pass over the loop of rail profiles, from the steady-curving state `y0`.
/// The bogie runs `run_in + L`; wear is recorded for X ∈ [run_in, run_in + L), so each
/// wheel passes every profile sample exactly once.
pub fn run_pass(
    veh: &Vehicle,
    y0: &[f64],
    rails: &RailProfiles,
    dt: f64,
    run_in: f64,
) -> Result<PassResult> {
    let n = rails.len();
    let length = rails.length();
    let v = veh.speed;
    let steps = ((run_in + length) / (v * dt)).ceil() as usize;
    let mut y = y0.to_vec();
    let mut res = PassResult {
        energy: [vec![0.0; n], vec![0.0; n]],
        energy_long: [0.0; 2],
        energy_lat: [0.0; 2],
        semi_axes: [(0.0, 0.0); 2],
        power_lat_lead_low: vec![0.0; n],
        power_long_lead_low: vec![0.0; n],
        normal_lead_low: vec![0.0; n],
        flange_energy: 0.0,
        steps,
    };
    let mut hits = vec![0u32; n];
    let mut ab_sum = [(0.0, 0.0, 0.0); 2];
    let lead_x = veh.wheelset_x(0);
    integrate(veh, &mut y, dt, steps, 0.0, Some(rails), |_, x, out| {
        if x < run_in || x >= run_in + length {
            return;
        }
        for w in 0..2 {
            let xp = (x + veh.wheelset_x(w)).rem_euclid(length);
            let u = xp / rails.spacing;
            let i = (u.floor() as usize).min(n - 1);
            let t = u - i as f64;
            let j = if i + 1 == n { 0 } else { i + 1 };
            for s in 0..2 {
                let o = &out[2 * w + s];
                let e = (o.tread.power_long + o.tread.power_lat) * dt;
                res.energy[s][i] += (1.0 - t) * e;
                res.energy[s][j] += t * e;
                res.energy_long[s] += o.tread.power_long * dt;
                res.energy_lat[s] += o.tread.power_lat * dt;
                res.flange_energy += o.flange_power * dt;
                ab_sum[s].0 += e * o.tread.a;
                ab_sum[s].1 += e * o.tread.b;
                ab_sum[s].2 += e;
            }
        }
        let xp = (x + lead_x).rem_euclid(length);
        let i = ((xp / rails.spacing) as usize).min(n - 1);
        let o = &out[0];
        res.power_lat_lead_low[i] += o.tread.power_lat;
        res.power_long_lead_low[i] += o.tread.power_long;
        res.normal_lead_low[i] += o.normal;
        hits[i] += 1;
    })?;
    for i in 0..n {
        if hits[i] > 0 {
            let h = hits[i] as f64;
            res.power_lat_lead_low[i] /= h;
            res.power_long_lead_low[i] /= h;
            res.normal_lead_low[i] /= h;
        }
    }
    for s in 0..2 {
        if ab_sum[s].2 > 0.0 {
            res.semi_axes[s] = (ab_sum[s].0 / ab_sum[s].2, ab_sum[s].1 / ab_sum[s].2);
        }
    }
    Ok(res)
}
