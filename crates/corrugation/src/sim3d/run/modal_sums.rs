//! ETDRK4 (`exponential`) of a pass with the rail modes stepped through their
//! group sums: the default scheme since issue 20's speed item.
//!
//! Every modal coordinate j of a group (one contact's mid-span or on-sleeper set,
//! vertical or lateral) is driven by the same scalar forcing f (the contact's rail
//! force times the group's input gain), with acceleration f/m_j. The contact needs
//! the rail head only, the group's output gain times Σ_j q_j (and Σ_j q̇_j
//! laterally). ETDRK4's stage states of coordinate j are linear in its state y_j at
//! the step's start and in the stage forcings, so their group sums are
//!
//! - stage 0: S = Σ y_j;
//! - stages 1 and 2: A + P f₀ and A + P f₁, with A = Σ e^{hL/2} y_j and
//!   P = Σ p_j/m_j (p_j the half-step response to a unit forcing acceleration);
//! - stage 3: B + Q f₀ + P (2 f₂ − f₀), with B = Σ e^{hL} y_j (= (e^{hL/2})² y_j)
//!   and Q = Σ e^{hL/2} p_j/m_j (the stage starts from a_j = e^{hL/2} y_j + p_j f₀/m_j);
//!
//! and only the final update touches every coordinate: y_j ← e^{hL} y_j +
//! (w₁ f₀ + w₂ (f₁ + f₂) + w₃ f₃)/m_j, whose e^{hL} y_j is B's term. Per step each
//! coordinate is read once and written once instead of going through four stages,
//! their rail-head sums and forcing accelerations. The arithmetic is the
//! per-coordinate scheme's regrouped: equal to it to round-off (test
//! `modal_sums_equal_the_per_coordinate_scheme` in `integrate`).

use crate::sim3d::exponential::{mat_vec, mode_steps};
use crate::sim3d::rail_contact::RailAtContact;
use crate::sim3d::track::Gains;
use crate::sim3d::vehicle::{ContactOut, Excitation, Vehicle};
use nalgebra::{Matrix2, Vector2};

/// Groups per contact: vertical mid-span and on-sleeper, lateral mid-span and
/// on-sleeper.
const GROUPS: usize = 4;

/// Step coefficients of one coordinate, the forcing weights already divided by m.
#[derive(Debug, Clone, Copy)]
struct Coordinate {
    e_full: Matrix2<f64>,
    e_half: Matrix2<f64>,
    weights: [Vector2<f64>; 3],
}

/// A group's position range and its summed forcing responses P and Q.
#[derive(Debug, Clone, Copy)]
struct Group {
    start: usize,
    end: usize,
    p: Vector2<f64>,
    q: Vector2<f64>,
}

/// The workspace of the scheme for one vehicle and step.
#[derive(Debug, Clone)]
pub struct ModalSums {
    dofs: usize,
    first_modal: usize,
    h: f64,
    coords: Vec<Coordinate>,
    groups: [Group; 4 * GROUPS],
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    /// e^{hL} y_j of each coordinate at the step's start.
    free_full: Vec<Vector2<f64>>,
}

impl ModalSums {
    /// The scheme for `veh` (time-invariant rail sets only) at step h (s).
    pub fn new(veh: &Vehicle, h: f64) -> Self {
        let l = veh.layout;
        let (dofs, first_modal) = (l.dofs(), l.rail(0));
        let terms = veh.rail_terms();
        let steps = mode_steps(&terms, h);
        let coords: Vec<Coordinate> = steps
            .iter()
            .zip(&terms)
            .map(|(s, t)| {
                let inv_m = 1.0 / t.mass;
                Coordinate {
                    e_full: s.e_full,
                    e_half: s.e_half,
                    weights: s.weights.map(|w| w * inv_m),
                }
            })
            .collect();
        let (vm, lm) = (veh.vertical.mid_count(), veh.lateral.mid_count());
        let groups = std::array::from_fn(|g| {
            let r = l.rail(g / GROUPS);
            let (start, end) = match g % GROUPS {
                0 => (r, r + vm),
                1 => (r + vm, r + l.n_vert),
                2 => (r + l.n_vert, r + l.n_vert + lm),
                _ => (r + l.n_vert + lm, r + l.n_vert + l.n_lat),
            };
            let (mut p, mut q) = (Vector2::zeros(), Vector2::zeros());
            for j in start..end {
                let p_j = steps[j - first_modal].p_half / terms[j - first_modal].mass;
                p += p_j;
                q += steps[j - first_modal].e_half * p_j;
            }
            Group { start, end, p, q }
        });
        let n = 2 * dofs;
        ModalSums {
            dofs,
            first_modal,
            h,
            coords,
            groups,
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            stage: vec![0.0; n],
            free_full: vec![Vector2::zeros(); dofs - first_modal],
        }
    }

    /// One step of y with the excitations of the stages (t, t + h/2 twice, t + h);
    /// the contact results of the first stage (time t) into `out`.
    pub fn step(
        &mut self,
        veh: &Vehicle,
        y: &mut [f64],
        ex: [&Excitation; 4],
        out: &mut [ContactOut; 4],
    ) {
        let (n, r, h) = (self.dofs, self.first_modal, self.h);
        let mut scratch = [ContactOut::default(); 4];
        let [k0, k1, k2, k3] = &mut self.k;
        let tmp = &mut self.stage;
        let (coords, groups, free) = (&self.coords, &self.groups, &mut self.free_full);
        let zero = [Vector2::zeros(); 4 * GROUPS];
        let (mut s0, mut a0, mut b0) = (zero, zero, zero);
        for (g, grp) in groups.iter().enumerate() {
            let (mut s, mut a, mut b) = (Vector2::zeros(), Vector2::zeros(), Vector2::zeros());
            let (lo, hi) = (grp.start, grp.end);
            let terms = coords[lo - r..hi - r].iter().zip(&mut free[lo - r..hi - r]);
            for ((c, e), (&q, &v)) in terms.zip(y[lo..hi].iter().zip(&y[n + lo..n + hi])) {
                *e = mat_vec(&c.e_full, q, v);
                s += Vector2::new(q, v);
                a += mat_vec(&c.e_half, q, v);
                b += *e;
            }
            (s0[g], a0[g], b0[g]) = (s, a, b);
        }
        let plain = |tmp: &mut [f64], y: &[f64], k: &[f64], c: f64| {
            for i in 0..r {
                tmp[i] = y[i] + c * k[i];
            }
            for i in n..n + r {
                tmp[i] = y[i] + c * k[i];
            }
        };
        let f0 = stage(veh, ex[0], &s0, y, k0, out);
        plain(tmp, y, k0, 0.5 * h);
        let sums: [Vector2<f64>; 4 * GROUPS] = std::array::from_fn(|g| a0[g] + groups[g].p * f0[g]);
        let f1 = stage(veh, ex[1], &sums, tmp, k1, &mut scratch);
        plain(tmp, y, k1, 0.5 * h);
        let sums: [Vector2<f64>; 4 * GROUPS] = std::array::from_fn(|g| a0[g] + groups[g].p * f1[g]);
        let f2 = stage(veh, ex[2], &sums, tmp, k2, &mut scratch);
        plain(tmp, y, k2, h);
        let sums: [Vector2<f64>; 4 * GROUPS] = std::array::from_fn(|g| {
            let grp = &groups[g];
            b0[g] + grp.q * f0[g] + grp.p * (2.0 * f2[g] - f0[g])
        });
        let f3 = stage(veh, ex[3], &sums, tmp, k3, &mut scratch);
        let update = |i: usize| h / 6.0 * (k0[i] + 2.0 * (k1[i] + k2[i]) + k3[i]);
        for i in (0..r).chain(n..n + r) {
            y[i] += update(i);
        }
        let (positions, velocities) = y.split_at_mut(n);
        for (g, grp) in groups.iter().enumerate() {
            let (f0, f12, f3) = (f0[g], f1[g] + f2[g], f3[g]);
            let (lo, hi) = (grp.start, grp.end);
            let terms = coords[lo - r..hi - r].iter().zip(&free[lo - r..hi - r]);
            let state = positions[lo..hi].iter_mut().zip(&mut velocities[lo..hi]);
            for ((c, e), (q, v)) in terms.zip(state) {
                let [w1, w2, w3] = &c.weights;
                let u = e + w1 * f0 + w2 * f12 + w3 * f3;
                (*q, *v) = (u.x, u.y);
            }
        }
    }
}

/// One stage: the rail heads from the group sums, the vehicle's derivatives into
/// `k`, and the groups' forcings (input gain × the contact's rail force).
fn stage(
    veh: &Vehicle,
    ex: &Excitation,
    sums: &[Vector2<f64>; 4 * GROUPS],
    state: &[f64],
    k: &mut [f64],
    out: &mut [ContactOut; 4],
) -> [f64; 4 * GROUPS] {
    let gains: [(Gains, Gains); 4] = std::array::from_fn(|c| {
        let w = ex.bay_weight[c];
        (veh.vertical.gains(w), veh.lateral.gains(w))
    });
    let rail: [RailAtContact; 4] = std::array::from_fn(|c| {
        let (gv, gl) = &gains[c];
        let s = &sums[GROUPS * c..GROUPS * (c + 1)];
        RailAtContact {
            vertical: gv.mid_out * s[0].x + gv.sleeper_out * s[1].x,
            lateral: gl.mid_out * s[2].x + gl.sleeper_out * s[3].x,
            lateral_velocity: gl.mid_out * s[2].y + gl.sleeper_out * s[3].y,
        }
    });
    let force = veh.plain_derivatives(state, ex, &rail, k, out);
    std::array::from_fn(|g| {
        let (c, kind) = (g / GROUPS, g % GROUPS);
        let (gv, gl) = &gains[c];
        match kind {
            0 => gv.mid_in * force[c].0,
            1 => gv.sleeper_in * force[c].0,
            2 => gl.mid_in * force[c].1,
            _ => gl.sleeper_in * force[c].1,
        }
    })
}
