//! Fixed-step integration of one bogie pass.
//!
//! Scheme (`Scheme`, default `ExponentialRk4`): the rail's modal coordinates are
//! linear time-invariant oscillators driven by the contact force (receptance and
//! mode-shape bay interpolation: only their input and output gains move along the
//! bay), so they are propagated exactly over each step by ETDRK4 (`exponential`),
//! and the rest of the state (wheelsets, bogie) by classical RK4, stage for stage.
//! Classical RK4 on the whole state was limited by the heavily damped on-sleeper
//! vertical mode 1 (c/m = 1e5 1/s, real-axis limit |λ dt| < 2.78: dt = 2.5e-5 s,
//! `--dt-s 4e-5` diverged); it is kept as the reference and for `term_by_term`
//! interpolation, whose m, k, c vary along the bay. Since issue 20's speed item the
//! default steps the rail modes through their sets' sums (`modal_sums`, the same
//! ETDRK4 regrouped; the per-coordinate form is `Scheme::ExponentialRk4PerCoordinate`).
//!
//! Step choice. What is left explicit is the coupling through the contact: the Hertz
//! spring (k_H ≈ 1.2e9 N/m) on all vertical rail coordinates together,
//! ω ≈ √(k_H Σ g_i/m_i) ≈ 9e3 rad/s, and the lateral creep damping on the lateral
//! coordinates (≤ 1.6e4 1/s at the linear creep coefficient). At dt = 1e-4 s these
//! are ω dt ≈ 0.9 and λ dt ≈ 1.6, inside RK4's limits (2.83, 2.78). A pass makes
//! the step commensurate with the profile spacing (`pass_step`: the largest
//! dt ≤ `model_3d.time_step_s` with V dt = Δx/j), so every 1 mm sample is seen and
//! the piecewise-linear profile's kinks fall on step boundaries; with the default
//! 1e-4 s that is one 1 mm step per sample above 36 km/h (6.6e-5 s at 54.7 km/h,
//! 5.1e-5 s at 70 km/h, 9.0e-5 s at 40 km/h). Convergence, measured on the
//! small-amplitude growth spectrum (test `halving_the_time_step…` in `linear`; the
//! largest change at any wavelength relative to the peak growth), one step per
//! sample against two: 4.8e-4 at 40 km/h, 6.3e-4 at 54.7 km/h, 1.16e-3 at 70 km/h;
//! against a 6e-6 s reference 8.6e-4, 1.03e-3 and 1.46e-3 (classical RK4 at the old
//! 2.5e-5 s: 1.7e-4, 1.1e-4, 1.4e-4). The exponential and the classical scheme
//! agree to 2e-9 of the peak at 6.25e-6 s. The wear of a step is its power over its
//! segment by the corrected midpoint rule (`run_pass`).

use crate::error::{Error, Result};
use crate::sim3d::exponential::ExpRk4;
use crate::sim3d::modal_sums::ModalSums;
use crate::sim3d::vehicle::{ContactOut, Excitation, Vehicle};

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

/// The time-stepping scheme of a pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// Classical RK4 on the whole state (the scheme before issue 13's performance
    /// item; kept as the independent reference and for time-varying rail sets).
    ClassicalRk4,
    /// ETDRK4 with the rail modes propagated exactly (`exponential`); classical RK4
    /// on the rest of the state; the rail modes stepped through their group sums
    /// (`modal_sums`).
    #[default]
    ExponentialRk4,
    /// The same ETDRK4 with every rail coordinate taken through every stage
    /// (`exponential::ExpRk4`, the scheme before issue 20's speed item): equal to
    /// `ExponentialRk4` to round-off, kept as its reference.
    ExponentialRk4PerCoordinate,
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
        // Both wheels of a wheelset are at the same track position: one bay weight.
        let weight = veh.vertical.weight(xp);
        for s in 0..2 {
            let c = 2 * w + s;
            ex.height[c] = rails.map(|r| r.height(s, xp)).unwrap_or(0.0);
            ex.bay_weight[c] = weight;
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
    each: F,
) -> Result<()> {
    integrate_until(veh, y, dt, steps, x_start, rails, &|| false, each)
}

/// Steps between two looks at the stop flag of [`integrate_until`]: a few
/// milliseconds of integration at most (one step of the bogie is about 5 µs).
pub const STOP_CHECK_STEPS: usize = 256;

/// [`integrate`] that looks at `stop` every [`STOP_CHECK_STEPS`] steps and ends
/// with [`Error::Cancelled`] when it is set (`y` is then part-way).
#[allow(clippy::too_many_arguments)]
pub fn integrate_until<F: FnMut(usize, f64, &[ContactOut; 4])>(
    veh: &Vehicle,
    y: &mut [f64],
    dt: f64,
    steps: usize,
    x_start: f64,
    rails: Option<&RailProfiles>,
    stop: &dyn Fn() -> bool,
    each: F,
) -> Result<()> {
    let mut stepper = Stepper::new(veh, dt);
    integrate_with(veh, &mut stepper, y, steps, x_start, rails, stop, each)
}

/// The workspace of the vehicle's scheme at one step, made once for any number of
/// [`integrate_with`] calls: its coefficients (the rail modes' matrix exponentials)
/// were 10 % of settling from rest when made again for every 0.02 s chunk.
pub struct Stepper {
    dt: f64,
    rk: Rk4,
    sums: Option<ModalSums>,
    etd: Option<ExpRk4>,
}

impl Stepper {
    /// The scheme of `veh` (`Vehicle::scheme`; classical RK4 where the rail sets
    /// are not time-invariant) at step dt (s).
    pub fn new(veh: &Vehicle, dt: f64) -> Self {
        let scheme = match veh.scheme {
            Scheme::ExponentialRk4 | Scheme::ExponentialRk4PerCoordinate
                if !veh.rail_is_time_invariant() =>
            {
                Scheme::ClassicalRk4
            }
            s => s,
        };
        Stepper {
            dt,
            rk: Rk4::new(veh.state_len()),
            sums: (scheme == Scheme::ExponentialRk4).then(|| ModalSums::new(veh, dt)),
            etd: (scheme == Scheme::ExponentialRk4PerCoordinate).then(|| {
                let l = veh.layout;
                ExpRk4::new(l.dofs(), l.rail(0), &veh.rail_terms(), dt)
            }),
        }
    }
}

/// [`integrate_until`] with a stepper made for `veh` ([`Stepper::new`]).
#[allow(clippy::too_many_arguments)]
pub fn integrate_with<F: FnMut(usize, f64, &[ContactOut; 4])>(
    veh: &Vehicle,
    stepper: &mut Stepper,
    y: &mut [f64],
    steps: usize,
    x_start: f64,
    rails: Option<&RailProfiles>,
    stop: &dyn Fn() -> bool,
    mut each: F,
) -> Result<()> {
    let Stepper { dt, rk, sums, etd } = stepper;
    let dt = *dt;
    let length = rails.map(|r| r.length()).unwrap_or(0.0);
    let mut out = [ContactOut::default(); 4];
    let mut scratch = [ContactOut::default(); 4];
    let v = veh.speed;
    let mut ex0 = excitation(veh, rails, x_start, length);
    for k in 0..steps {
        if k % STOP_CHECK_STEPS == 0 && stop() {
            return Err(Error::Cancelled);
        }
        let x = x_start + v * dt * k as f64;
        let exh = excitation(veh, rails, x + 0.5 * v * dt, length);
        let ex1 = excitation(veh, rails, x + v * dt, length);
        if let Some(sums) = sums.as_mut() {
            sums.step(veh, y, [&ex0, &exh, &exh, &ex1], &mut out);
        } else if let Some(etd) = etd.as_mut() {
            let ex = [&ex0, &exh, &exh, &ex1];
            // The contact results are those of the first stage (time t).
            etd.step(y, |stage, ys, dy| {
                let o = if stage == 0 { &mut out } else { &mut scratch };
                veh.forcing(ys, ex[stage], dy, o);
            });
        } else {
            rk.step(veh, y, dt, [&ex0, &exh, &ex1], &mut out);
        }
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

/// Spreads the energy `e` of one step, during which the contact ran from `x` over
/// `travel` (m), on the profile samples in proportion to the overlap of that segment
/// with each sample's cell [(i − ½)Δx, (i + ½)Δx) (periodic). Conservative, and a
/// uniform power deposits exactly the same energy on every sample: a point or
/// hat-function deposit would leave a ripple of the step/sample beat (about 10 % at
/// 0.38 mm steps on 1 mm samples), which the wear would turn into profile noise.
pub fn deposit(energy: &mut [f64], spacing: f64, x: f64, travel: f64, e: f64) {
    let n = energy.len();
    if travel <= 0.0 {
        let i = ((x / spacing).round() as usize) % n;
        energy[i] += e;
        return;
    }
    // Cell coordinates: cell i spans [i − ½, i + ½).
    let mut u = x / spacing + 0.5;
    let end = u + travel / spacing;
    let per_cell = e * spacing / travel;
    while u < end {
        let cell = u.floor();
        let next = (cell + 1.0).min(end);
        energy[(cell as usize) % n] += per_cell * (next - u);
        u = next;
    }
}

/// The time step of a pass at speed V over profiles of spacing Δx: the largest
/// dt ≤ `max_dt` whose travel V dt is Δx/j for a whole j ≥ 1. The profile is
/// piecewise linear between its samples; with commensurate steps its kinks fall on
/// step boundaries, so every step sees a smooth excitation and every sample is seen
/// (V dt ≤ Δx). A step drifting against the samples instead makes an error that
/// beats with the drift (measured: 1.7e-3 of the peak growth at 70 km/h and
/// dt = 5e-5 s, V dt = 0.97 mm, against 1.5e-4 at 4e-5 s).
pub fn pass_step(max_dt: f64, speed: f64, spacing: f64) -> f64 {
    let j = (spacing / (speed * max_dt)).ceil().max(1.0);
    spacing / (j * speed)
}

/// One bogie pass over the loop of rail profiles, from the steady-curving state `y0`.
/// The bogie runs `run_in + L`; wear is recorded for X ∈ [run_in, run_in + L), so each
/// wheel passes every profile sample exactly once. `max_dt` bounds the step, which
/// is made commensurate with the profile spacing ([`pass_step`]).
pub fn run_pass(
    veh: &Vehicle,
    y0: &[f64],
    rails: &RailProfiles,
    max_dt: f64,
    run_in: f64,
) -> Result<PassResult> {
    run_pass_until(veh, y0, rails, max_dt, run_in, &|| false)
}

/// [`run_pass`] that ends with [`Error::Cancelled`] within [`STOP_CHECK_STEPS`]
/// steps of `stop` being set.
pub fn run_pass_until(
    veh: &Vehicle,
    y0: &[f64],
    rails: &RailProfiles,
    max_dt: f64,
    run_in: f64,
    stop: &dyn Fn() -> bool,
) -> Result<PassResult> {
    let n = rails.len();
    let length = rails.length();
    let v = veh.speed;
    let dt = pass_step(max_dt, v, rails.spacing);
    // Step k stands for [x_k − V dt/2, x_k + V dt/2): the last one must reach past
    // run_in + L, hence the extra half step.
    let steps = ((run_in + length) / (v * dt) + 0.5).ceil() as usize;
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
    let mut record = |x: f64, out: &[ContactOut; 4], power: &[[f64; 3]; 4]| {
        // The power at x stands for the segment [x − V dt/2, x + V dt/2) (midpoint
        // rule: a segment starting at x would shift the wear by V dt/2, a first-order
        // phase error), clipped to the recorded window so that every sample is
        // covered exactly once by each wheel.
        let half = 0.5 * v * dt;
        let (seg_start, seg_end) = ((x - half).max(run_in), (x + half).min(run_in + length));
        if seg_end <= seg_start {
            return;
        }
        let share = (seg_end - seg_start) / (v * dt);
        for w in 0..2 {
            let xp = (seg_start + veh.wheelset_x(w)).rem_euclid(length);
            for s in 0..2 {
                let (o, [p_long, p_lat, p_flange]) = (&out[2 * w + s], power[2 * w + s]);
                let e = (p_long + p_lat) * dt * share;
                deposit(
                    &mut res.energy[s],
                    rails.spacing,
                    xp,
                    seg_end - seg_start,
                    e,
                );
                res.energy_long[s] += p_long * dt * share;
                res.energy_lat[s] += p_lat * dt * share;
                res.flange_energy += p_flange * dt * share;
                ab_sum[s].0 += e * o.tread.a;
                ab_sum[s].1 += e * o.tread.b;
                ab_sum[s].2 += e;
            }
        }
        // The sample whose cell [(i − ½)Δx, (i + ½)Δx) holds x (as `deposit`; with
        // steps of Δx/j landing on the samples a floor would split them by round-off).
        let xp = (x + lead_x).rem_euclid(length);
        let i = ((xp / rails.spacing + 0.5).floor() as usize) % n;
        let o = &out[0];
        res.power_lat_lead_low[i] += o.tread.power_lat;
        res.power_long_lead_low[i] += o.tread.power_long;
        res.normal_lead_low[i] += o.normal;
        hits[i] += 1;
    };
    // Each step is recorded one step late, with the corrected midpoint rule
    // P + (P₋ − 2P + P₊)/24 over its segment (exact for a cubic power; the plain
    // midpoint rule's error (k V dt)²/24 at wavenumber k made the growth spectrum
    // converge at second order only). The first step has no predecessor and the
    // last none after it: both lie outside the recorded window (run-in, past its
    // end) unless run_in = 0, where the first is recorded uncorrected.
    let powers = |out: &[ContactOut; 4]| -> [[f64; 3]; 4] {
        out.map(|o| [o.tread.power_long, o.tread.power_lat, o.flange_power])
    };
    let mut before: Option<[[f64; 3]; 4]> = None;
    let mut pending: Option<(f64, [ContactOut; 4])> = None;
    integrate_until(
        veh,
        &mut y,
        dt,
        steps + 1,
        0.0,
        Some(rails),
        stop,
        |_, x, out| {
            let next = powers(out);
            if let Some((xc, oc)) = pending.take() {
                let mut p = powers(&oc);
                if let Some(b) = before {
                    for c in 0..4 {
                        for q in 0..3 {
                            p[c][q] += (b[c][q] - 2.0 * p[c][q] + next[c][q]) / 24.0;
                        }
                    }
                }
                record(xc, &oc, &p);
                before = Some(powers(&oc));
            }
            pending = Some((x, *out));
        },
    )?;
    for (i, &hit) in hits.iter().enumerate() {
        if hit > 0 {
            let h = hit as f64;
            res.power_lat_lead_low[i] /= h;
            res.power_long_lead_low[i] /= h;
            res.normal_lead_low[i] /= h;
        }
    }
    for (axes, sum) in res.semi_axes.iter_mut().zip(ab_sum) {
        if sum.2 > 0.0 {
            *axes = (sum.0 / sum.2, sum.1 / sum.2);
        }
    }
    Ok(res)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim3d::curving::steady_curving;
    use crate::sim3d::params::Sim3dParams;

    fn setup() -> (Vehicle, Vec<f64>, f64) {
        let p = Sim3dParams::case_study();
        let veh = Vehicle::new(&p, 54.7 / 3.6).unwrap();
        let st = steady_curving(&veh, p.model.time_step).unwrap();
        (veh, st.state, p.model.time_step)
    }

    #[test]
    fn deposit_is_conservative_and_uniform_for_uniform_power() {
        // Steps of 1/2632 m (0.38 mm, as at 54.7 km/h and dt = 2.5e-5 s) over 1 mm
        // samples of a 1 m loop, run 3 times round: every sample is covered 3 times,
        // so it must hold exactly 3 · (1 mm / step) unit step energies (round-off).
        let (n, laps, per_lap) = (1000, 3, 2632);
        let step = 1.0 / per_lap as f64;
        let mut e = vec![0.0; n];
        for k in 0..laps * per_lap {
            deposit(&mut e, 1e-3, (k as f64 * step).rem_euclid(1.0), step, 1.0);
        }
        let expected = laps as f64 * 1e-3 / step;
        let worst = e
            .iter()
            .map(|v| (v / expected - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "ripple {worst:e}");
        let total: f64 = e.iter().sum();
        assert!((total / (laps * per_lap) as f64 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn every_sample_gets_the_same_energy_on_a_smooth_rail() {
        // Bay-average track, no profile: the steady power is uniform, so the energy
        // per sample of a pass must be uniform, at speeds whose window is covered by
        // a whole, a more-than-half and a less-than-half last step. Tolerance 1e-4:
        // the residual dynamics from the steady state (see the test below).
        let p = Sim3dParams::case_study();
        let n = 3000;
        let rails = RailProfiles {
            spacing: 1e-3,
            heights: [vec![0.0; n], vec![0.0; n]],
        };
        for kmh in [40.0, 54.7, 61.3] {
            let mut veh = Vehicle::new(&p, kmh / 3.6).unwrap();
            veh.vertical.fixed_weight = Some(crate::sim3d::curving::SETTLE_BAY_WEIGHT);
            veh.lateral.fixed_weight = Some(crate::sim3d::curving::SETTLE_BAY_WEIGHT);
            let st = steady_curving(&veh, p.model.time_step).unwrap();
            let r = run_pass(&veh, &st.state, &rails, p.model.time_step, 0.5).unwrap();
            for e in &r.energy {
                let mean = e.iter().sum::<f64>() / n as f64;
                let worst = e.iter().map(|v| (v / mean - 1.0).abs()).fold(0.0, f64::max);
                assert!(
                    worst < 1e-4,
                    "{kmh} km/h: energy per sample varies by {worst:e}"
                );
            }
        }
    }

    #[test]
    fn smooth_rail_without_sleeper_passing_has_no_dynamic_force() {
        // From the steady state on a smooth rail with the bay-average track (no
        // parametric excitation), the contact forces must stay at their steady
        // values: any change would be a spurious dynamic force of the model.
        let (mut veh, y0, dt) = setup();
        veh.vertical.fixed_weight = Some(crate::sim3d::curving::SETTLE_BAY_WEIGHT);
        veh.lateral.fixed_weight = Some(crate::sim3d::curving::SETTLE_BAY_WEIGHT);
        let mut y = y0.clone();
        let mut first: Option<[f64; 4]> = None;
        let mut max_dev: f64 = 0.0;
        integrate(&veh, &mut y, dt, 5000, 0.0, None, |_, _, out| {
            let n = [out[0].normal, out[1].normal, out[2].normal, out[3].normal];
            let f = *first.get_or_insert(n);
            for c in 0..4 {
                max_dev = max_dev.max((n[c] - f[c]).abs() / f[c]);
            }
        })
        .unwrap();
        // Settled to residual velocities < 1e-6: force drift below 1e-4 of the load.
        assert!(max_dev < 1e-4, "relative normal-force change {max_dev:e}");
    }

    #[test]
    fn sleeper_passing_excites_at_the_sleeper_frequency() {
        // With sleepers, the leading low wheel's normal force varies with the bay
        // position: it must be periodic with the bay (compare one bay apart) and
        // clearly non-zero (static deflection differs by ~0.15 mm sleeper/mid-span).
        let (veh, y0, dt) = setup();
        let n = 4000;
        let rails = RailProfiles {
            spacing: 1e-3,
            heights: [vec![0.0; n], vec![0.0; n]],
        };
        let r = run_pass(&veh, &y0, &rails, dt, 1.5).unwrap();
        let f = &r.normal_lead_low;
        let (lo, hi) = f
            .iter()
            .fold((f64::MAX, f64::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
        assert!(hi - lo > 1e3, "sleeper-passing force range {} N", hi - lo);
        let bay = 685;
        let d: f64 = (1000..2000)
            .map(|i| (f[i] - f[i + bay]).abs())
            .fold(0.0, f64::max);
        assert!(d < 0.05 * (hi - lo), "not periodic with the bay: {d}");
    }

    /// A pass over a 1.37 m loop (two sleeper bays: the bay weight has no jump where
    /// the loop closes) of 2 µm rms roughness with sleeper passing, from 0.5 m of
    /// run-in, with the given scheme and largest step.
    fn short_pass(scheme: Scheme, max_dt: f64) -> PassResult {
        let (mut veh, y0, _) = setup();
        veh.scheme = scheme;
        let n = 1370;
        let low = crate::sim3d::test_profile::seeded_profile(n, 1e-3, 2e-6, 5).heights_m;
        let rails = RailProfiles {
            spacing: 1e-3,
            heights: [low.clone(), low],
        };
        run_pass(&veh, &y0, &rails, max_dt, 0.5).unwrap()
    }

    #[test]
    fn exponential_pass_matches_classical_rk4_at_a_small_step() {
        // The two schemes differ only in how the rail modes are stepped; at
        // 1.25e-5 s both are converged far below the test's 1e-6 of the mean
        // energy per sample (the small-amplitude spectra agree to 2e-9 at 6.25e-6 s).
        let (a, b) = (
            short_pass(Scheme::ExponentialRk4, 1.25e-5),
            short_pass(Scheme::ClassicalRk4, 1.25e-5),
        );
        for s in 0..2 {
            let mean = a.energy[s].iter().sum::<f64>() / a.energy[s].len() as f64;
            let worst = a.energy[s]
                .iter()
                .zip(&b.energy[s])
                .map(|(x, y)| (x - y).abs() / mean)
                .fold(0.0, f64::max);
            assert!(worst < 1e-6, "rail {s}: {worst:e}");
        }
        let worst = a
            .normal_lead_low
            .iter()
            .zip(&b.normal_lead_low)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6 * 6e4, "normal force {worst} N");
    }

    #[test]
    fn modal_sums_equal_the_per_coordinate_scheme() {
        // `modal_sums` regroups the per-coordinate ETDRK4's arithmetic (sums over a
        // set's coordinates taken before instead of after the stage products), so the
        // two agree to round-off: ~1e-16 per operation over 1,870 steps, measured
        // ≤ 1.3e-13 of the mean energy per sample; 1e-11 leaves room for other
        // compilers' operation order and is far below any discretisation error
        // (1e-4, `default_step_agrees_with_a_fine_classical_reference`). For each
        // bay interpolation: two gain pairs moving along the bay (receptance, mode
        // shape) and one set at a fixed weight (term by term, the settling model).
        use crate::sim3d::params::BayInterpolation;
        for interpolation in [
            BayInterpolation::Receptance,
            BayInterpolation::ModeShape,
            BayInterpolation::TermByTerm,
        ] {
            let mut p = Sim3dParams::case_study();
            p.model.bay_interpolation = interpolation;
            let mut veh = Vehicle::new(&p, 54.7 / 3.6).unwrap();
            if interpolation == BayInterpolation::TermByTerm {
                veh.vertical.fixed_weight = Some(0.3);
                veh.lateral.fixed_weight = Some(0.3);
            }
            let y0 = steady_curving(&veh, p.model.time_step).unwrap().state;
            let n = 1370;
            let low = crate::sim3d::test_profile::seeded_profile(n, 1e-3, 2e-6, 5).heights_m;
            let rails = RailProfiles {
                spacing: 1e-3,
                heights: [low.clone(), low],
            };
            let mut pass = |scheme| {
                veh.scheme = scheme;
                run_pass(&veh, &y0, &rails, p.model.time_step, 0.5).unwrap()
            };
            let (a, b) = (
                pass(Scheme::ExponentialRk4),
                pass(Scheme::ExponentialRk4PerCoordinate),
            );
            for s in 0..2 {
                let mean = b.energy[s].iter().sum::<f64>() / n as f64;
                let worst = a.energy[s]
                    .iter()
                    .zip(&b.energy[s])
                    .map(|(x, y)| (x - y).abs() / mean)
                    .fold(0.0, f64::max);
                assert!(worst < 1e-11, "{interpolation:?}, rail {s}: {worst:e}");
            }
        }
    }

    #[test]
    fn default_step_agrees_with_a_fine_classical_reference() {
        // The default step (one 1 mm step per sample at 54.7 km/h) against classical
        // RK4 at 1.25e-5 s on a rough rail with sleeper passing: energy per sample
        // within 1e-3 of its mean (measured 2.1e-4 at the sample where the recorded
        // window closes, 9e-5 elsewhere; the sleeper passing and the roughness
        // modulate it by ±50 %; the small-amplitude spectrum is in `linear`).
        let p = Sim3dParams::case_study();
        let (a, b) = (
            short_pass(Scheme::ExponentialRk4, p.model.time_step),
            short_pass(Scheme::ClassicalRk4, 1.25e-5),
        );
        for s in 0..2 {
            let mean = b.energy[s].iter().sum::<f64>() / b.energy[s].len() as f64;
            let spread = b.energy[s]
                .iter()
                .map(|x| (x - mean).abs() / mean)
                .fold(0.0, f64::max);
            let worst = a.energy[s]
                .iter()
                .zip(&b.energy[s])
                .map(|(x, y)| (x - y).abs() / mean)
                .fold(0.0, f64::max);
            eprintln!("rail {s}: largest difference {worst:e} of the mean, modulation {spread:.3}");
            assert!(worst < 1e-3, "rail {s}: {worst:e}");
        }
    }

    #[test]
    fn exponential_scheme_is_stable_where_classical_rk4_diverges() {
        // dt = 4e-5 s puts the on-sleeper vertical mode 1 at λ dt = −4, outside
        // RK4's stability interval: the old scheme must report divergence. The new
        // one, at 4e-5 s and at 9e-5 s (the default step at 40 km/h), must give the
        // sleeper-passing normal force of classical RK4 at 2.5e-5 s after the start
        // transient (t > 0.1 s): its range within 0.1 % of the load (measured equal
        // to the newton, 53048-55583 N, for all three).
        let (mut veh, y0, _) = setup();
        let range = |veh: &Vehicle, dt: f64| -> (f64, f64) {
            let mut y = y0.clone();
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            integrate(
                veh,
                &mut y,
                dt,
                (0.2 / dt) as usize,
                0.0,
                None,
                |k, _, out| {
                    if k as f64 * dt > 0.1 {
                        (lo, hi) = (lo.min(out[0].normal), hi.max(out[0].normal));
                    }
                },
            )
            .unwrap();
            (lo, hi)
        };
        veh.scheme = Scheme::ClassicalRk4;
        let mut y = y0.clone();
        assert!(integrate(&veh, &mut y, 4e-5, 5000, 0.0, None, |_, _, _| {}).is_err());
        let reference = range(&veh, 2.5e-5);
        assert!(reference.1 - reference.0 > 1e3, "{reference:?}");
        veh.scheme = Scheme::ExponentialRk4;
        for dt in [4e-5, 9e-5] {
            let (lo, hi) = range(&veh, dt);
            let tol = 1e-3 * reference.1;
            assert!(
                (lo - reference.0).abs() < tol && (hi - reference.1).abs() < tol,
                "dt {dt:e}: {lo}..{hi} against {reference:?}"
            );
        }
    }

    #[test]
    fn pass_step_is_commensurate_and_bounded() {
        // V dt = Δx/j with j whole, dt ≤ max_dt, and the largest such dt.
        for (max_dt, kmh) in [(1e-4, 54.7), (1e-4, 30.0), (2.5e-5, 70.0), (1e-4, 70.0)] {
            let v = kmh / 3.6;
            let dt = pass_step(max_dt, v, 1e-3);
            let j = 1e-3 / (v * dt);
            assert!((j - j.round()).abs() < 1e-9 && j.round() >= 1.0, "{j}");
            assert!(dt <= max_dt * (1.0 + 1e-12));
            assert!(j.round() == 1.0 || 1e-3 / ((j.round() - 1.0) * v) > max_dt);
        }
    }
}
