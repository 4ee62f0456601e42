//! The vehicle's coupling to the rail's modal coordinates: the rail-head motion
//! under each contact from the coordinates, and the coordinates' accelerations under
//! the contact forces. The contact itself sees the rail only through
//! [`RailAtContact`], so an integrator that propagates the rail modes itself
//! (`modal_sums`) can hand it the rail heads directly.

use crate::sim3d::track;
use crate::sim3d::vehicle::{Excitation, Vehicle};

/// Rail-head motion under one contact: vertical and lateral displacement (m) and
/// lateral velocity (m/s), in the directions of the rail's modal coordinates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RailAtContact {
    pub vertical: f64,
    pub lateral: f64,
    pub lateral_velocity: f64,
}

impl Vehicle {
    /// The rail heads under the four contacts from the modal positions `q` and
    /// velocities `v` (the whole state's halves) at the excitation's bay weights.
    pub fn rail_at_contacts(&self, q: &[f64], v: &[f64], ex: &Excitation) -> [RailAtContact; 4] {
        let l = self.layout;
        std::array::from_fn(|c| {
            let r = l.rail(c);
            let bw = ex.bay_weight[c];
            let lat = r + l.n_vert..r + l.n_vert + l.n_lat;
            RailAtContact {
                vertical: self.vertical.displacement(bw, &q[r..r + l.n_vert]),
                lateral: self.lateral.displacement(bw, &q[lat.clone()]),
                lateral_velocity: self.lateral.displacement(bw, &v[lat]),
            }
        })
    }

    /// The rail coordinates' accelerations into `f` (the velocity half of the
    /// derivative) under the contacts' rail forces (vertical, lateral) per contact:
    /// with the rail's own linear terms, or the forcing part alone (the exponential
    /// integrators propagate the rest).
    pub(crate) fn rail_accelerations(
        &self,
        q: &[f64],
        v: &[f64],
        ex: &Excitation,
        rail_force: &[(f64, f64); 4],
        f: &mut [f64],
        rail_linear_terms: bool,
    ) {
        let l = self.layout;
        for (c, &(force_v, force_l)) in rail_force.iter().enumerate() {
            // Each set's accelerations are written over all its entries.
            let r = l.rail(c);
            let wv = ex.bay_weight[c];
            let nv = l.n_vert;
            let rl = r + nv;
            let nl = l.n_lat;
            if !rail_linear_terms {
                track::forcing_accelerations(&self.vertical, wv, force_v, &mut f[r..r + nv]);
                track::forcing_accelerations(&self.lateral, wv, force_l, &mut f[rl..rl + nl]);
                continue;
            }
            track::accelerations(
                &self.vertical,
                wv,
                &q[r..r + nv],
                &v[r..r + nv],
                force_v,
                &mut f[r..r + nv],
            );
            track::accelerations(
                &self.lateral,
                wv,
                &q[rl..rl + nl],
                &v[rl..rl + nl],
                force_l,
                &mut f[rl..rl + nl],
            );
        }
    }
}
