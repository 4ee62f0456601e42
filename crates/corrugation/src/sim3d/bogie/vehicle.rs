//! Bogie with two wheelsets in a curve over a modal track: degrees of freedom, loads
//! and the equations of motion (Section 2.2, Appendix B).
//!
//! Frame: track-following, x forward, y toward the LOW (inner) rail, z down; the curve
//! turns toward +y. Small rotations: roll φ about x, pitch θ about y, yaw ψ about z.
//!
//! Wheelset (each): lateral y, vertical z, roll φ, yaw ψ, longitudinal x, and the
//! rotation perturbations β of its two wheels (β̇ > 0: faster rolling). The common part
//! of β is the spin, the difference the axle torsion (two inertias on the shaft GJ/L:
//! this *is* the first torsional mode, ω = √(GJ/L·(1/I_l + 1/I_h)) ≈ 81 Hz).
//! Flexible modes (default: the first symmetric bending mode, `params::derived_bending_mode`,
//! ≈ 120 Hz; or user-supplied modal data) move the contact points laterally/vertically.
//! Wheelset roll/yaw inertia: 2(I_d + m_w b²) + m_axle ℓ²/12 with the axle mass from
//! its diameter and length (steel 7850 kg/m³), the wheels at the contact half-spacing b.
//! With `wheelset.unsprung_mass_per_contact_kg` = m the vertical dynamics use a heave
//! mass 2m and roll inertia 2mb² instead (each contact carries m, the wheels
//! uncoupled vertically: the paper's Fig. 17 one-wheel "unsprung mass").
//!
//! Bogie frame: y, z, roll, pitch, yaw (it runs at the imposed speed, no x). Primary
//! suspension: at each axlebox (±a along, ±(L/2 + bearing) across) springs kx, ky, kz and
//! dampers; in the curve the wheelsets' track frames are yawed by ±a/R and shifted by
//! a²/2R relative to the bogie's, which is what makes the leading wheelset run with an
//! angle of attack. Secondary: lateral and yaw dampers to the carbody, which follows
//! the curve steadily; the carbody load (no secondary stiffness given) is a constant
//! force with its centrifugal and cant load transfer as a roll moment at its centre of
//! mass height. Bogie centre of mass 0.18 m above the axles (assumed).
//!
//! Contact: tread contact on each wheel (Hertz, creep forces with falling friction,
//! conicity λ: rolling radius r0 ± λy, contact angle λ), and a flange contact on the
//! HIGH rail when the wheelset has moved more than the flange clearance toward it
//! (radius and angle from Appendix B; rail gauge-corner radius 13 mm, assumed;
//! its tangential force is the longitudinal and the lateral in-plane part, the latter
//! projected on the track plane).

use crate::sim3d::contact_law::{creep_forces_at, ContactGeometry, CreepForces, Friction, Hertz};
use crate::sim3d::params::{axle_torsional_stiffness, Sim3dParams, WHEELSET_MODE_DAMPING};
pub use crate::sim3d::rail_contact::RailAtContact;
use crate::sim3d::track::ModalTrack;

pub const GRAVITY: f64 = 9.81;
/// Bogie centre of mass above the axle centres (m), assumed.
pub const BOGIE_CG_ABOVE_AXLE_M: f64 = 0.18;
/// Gauge-corner radius of the rail for the flange contact (m), assumed.
pub const GAUGE_CORNER_RADIUS_M: f64 = 0.013;

/// Sides: 0 low (inner, +y), 1 high (outer, −y).
pub const LOW: usize = 0;
pub const HIGH: usize = 1;
/// Sign of the lateral position of side s.
#[inline]
pub fn side_sign(s: usize) -> f64 {
    if s == LOW {
        1.0
    } else {
        -1.0
    }
}

/// Offsets in the state vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    pub n_flex: usize,
    pub n_vert: usize,
    pub n_lat: usize,
}

impl Layout {
    pub const WS_RIGID: usize = 7; // y z φ ψ x β_low β_high
    pub fn per_wheelset(&self) -> usize {
        Self::WS_RIGID + self.n_flex
    }
    pub fn wheelset(&self, w: usize) -> usize {
        w * self.per_wheelset()
    }
    pub fn bogie(&self) -> usize {
        2 * self.per_wheelset()
    }
    /// Rail modes of contact c = 2·wheelset + side: vertical then lateral.
    pub fn rail(&self, c: usize) -> usize {
        self.bogie() + 5 + c * (self.n_vert + self.n_lat)
    }
    /// Number of degrees of freedom (the state has 2·dofs entries).
    pub fn dofs(&self) -> usize {
        self.rail(4)
    }
}

/// Per-contact results of one evaluation (what wear and the figures need).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactOut {
    /// Tread normal force (N).
    pub normal: f64,
    pub tread: CreepForces,
    pub flange_normal: f64,
    pub flange_power: f64,
    /// Total lateral and vertical (down = +) force of the rail on the wheel (N).
    pub force_y: f64,
    pub force_z: f64,
    pub creep_x: f64,
    pub creep_y: f64,
}

/// Heights (m) under each contact c = 2w + s at the current instant, with the bay
/// weight of each contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Excitation {
    pub height: [f64; 4],
    pub bay_weight: [f64; 4],
}

/// The assembled model: parameters and derived constants.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub p: Sim3dParams,
    pub layout: Layout,
    pub vertical: ModalTrack,
    pub lateral: ModalTrack,
    pub tread: Hertz,
    pub flange: Hertz,
    pub friction: Friction,
    /// Speed (m/s), fixed at construction (the curve accelerations derive from it).
    pub speed: f64,
    /// Wheelset yaw inertia (kg m²); also its roll inertia of the rigid wheelset.
    pub ws_rot_inertia: f64,
    /// Wheelset heave mass (kg) and roll inertia (kg m²) of the vertical dynamics:
    /// the rigid wheelset's, or 2m and 2mb² with an unsprung mass m per contact.
    pub heave_mass: f64,
    pub roll_inertia: f64,
    /// Wheel spin inertias [wheelset][side].
    pub spin_inertia: [[f64; 2]; 2],
    pub torsion_k: f64,
    pub torsion_c: f64,
    /// Half distance of the axleboxes (m).
    pub axlebox_half: f64,
    /// Multiplies every suspension and wheelset-mode damper (1 in a pass; > 1 to settle).
    pub damping_boost: f64,
    /// Time-stepping scheme (`integrate`); the exponential one falls back to
    /// classical RK4 where the rail sets are not time-invariant (`TermByTerm`).
    pub scheme: crate::sim3d::integrate::Scheme,
    /// Constants of the equations of motion that depend on `p`, `speed` and the
    /// inertias above only, computed once in [`Vehicle::new`] (the trigonometry was
    /// 4 % of a pass, the divisions by the speed and the inertias a few more).
    fixed: FixedTerms,
}

/// The curve accelerations (`Vehicle::curve_accelerations`), the flange angle's
/// sine and cosine, 1/V, and the reciprocal inertias of the wheelsets' rigid
/// coordinates ([wheelset][coordinate], `Layout::WS_RIGID` order), their flexible
/// modes (1/modal mass) and the bogie's.
#[derive(Debug, Clone)]
struct FixedTerms {
    curve_acc: (f64, f64),
    flange_sin: f64,
    flange_cos: f64,
    inv_speed: f64,
    inv_wheelset: [[f64; Layout::WS_RIGID]; 2],
    inv_flex: Vec<f64>,
    inv_bogie: [f64; 5],
}

impl FixedTerms {
    fn new(p: &Sim3dParams, speed: f64, rigid: [[f64; Layout::WS_RIGID]; 2]) -> Self {
        let th = p.curve.cant_angle();
        let c = speed * speed / p.curve.radius;
        let s = &p.suspension;
        let (m, i) = (s.bogie_mass, s.bogie_inertia);
        FixedTerms {
            curve_acc: (
                c * th.cos() - GRAVITY * th.sin(),
                GRAVITY * th.cos() + c * th.sin(),
            ),
            flange_sin: p.wheelset.flange_angle.sin(),
            flange_cos: p.wheelset.flange_angle.cos(),
            inv_speed: 1.0 / speed,
            inv_wheelset: rigid.map(|w| w.map(|x| 1.0 / x)),
            inv_flex: p
                .wheelset
                .modes
                .iter()
                .map(|m| 1.0 / m.modal_mass)
                .collect(),
            inv_bogie: [m, m, i[0], i[1], i[2]].map(|x| 1.0 / x),
        }
    }
}

impl Vehicle {
    pub fn new(p: &Sim3dParams, speed: f64) -> crate::Result<Self> {
        let w = &p.wheelset;
        let interpolation = p.model.bay_interpolation;
        let vertical = ModalTrack::with_interpolation(
            p.rail.vertical_midspan.clone(),
            p.rail.vertical_sleeper.clone(),
            p.curve.sleeper_spacing,
            interpolation,
        );
        let lateral = ModalTrack::with_interpolation(
            p.rail.lateral_midspan.clone(),
            p.rail.lateral_sleeper.clone(),
            p.curve.sleeper_spacing,
            interpolation,
        );
        let layout = Layout {
            n_flex: w.modes.len(),
            n_vert: vertical.len(),
            n_lat: lateral.len(),
        };
        let b = p.curve.contact_half_spacing;
        let axle_len = w.axle_length + 2.0 * w.wheel_to_bearing;
        let m_axle = 7850.0 * std::f64::consts::PI * w.axle_diameter.powi(2) / 4.0 * axle_len;
        let m_wheel = ((w.mass - m_axle) / 2.0).max(0.25 * w.mass);
        let ws_rot_inertia =
            2.0 * (w.wheel_diameter_inertia + m_wheel * b * b) + m_axle * axle_len.powi(2) / 12.0;
        let (heave_mass, roll_inertia) = match w.unsprung_mass_per_contact {
            Some(m) => (2.0 * m, 2.0 * m * b * b),
            None => (w.mass, ws_rot_inertia),
        };
        let torsion_k = axle_torsional_stiffness(w);
        let i_w = w.wheel_spin_inertia;
        let spin_inertia = [
            [i_w, i_w],
            [i_w + w.gear_inertia / 2.0, i_w + w.gear_inertia / 2.0],
        ];
        // Torsional damping at ratio WHEELSET_MODE_DAMPING of the two-inertia mode.
        let i_red = i_w / 2.0;
        let torsion_c = 2.0 * WHEELSET_MODE_DAMPING * (torsion_k * i_red).sqrt();
        Ok(Vehicle {
            p: p.clone(),
            layout,
            vertical,
            lateral,
            tread: Hertz::new(ContactGeometry {
                wheel_radius: w.rolling_radius,
                rail_transverse_radius: p.curve.rail_crown_radius,
            })?,
            flange: Hertz::new(ContactGeometry {
                wheel_radius: w.flange_radius,
                rail_transverse_radius: GAUGE_CORNER_RADIUS_M,
            })?,
            friction: Friction {
                peak: p.model.peak_friction,
                high_creep: p.model.high_creep_friction,
                decay: p.model.friction_decay,
                law: p.model.creep_law,
            },
            speed,
            ws_rot_inertia,
            heave_mass,
            roll_inertia,
            spin_inertia,
            torsion_k,
            torsion_c,
            axlebox_half: w.axle_length / 2.0 + w.wheel_to_bearing,
            damping_boost: 1.0,
            scheme: crate::sim3d::integrate::Scheme::default(),
            fixed: FixedTerms::new(
                p,
                speed,
                std::array::from_fn(|ws| {
                    let [low, high] = spin_inertia[ws];
                    let m = w.mass;
                    [m, heave_mass, roll_inertia, ws_rot_inertia, m, low, high]
                }),
            ),
        })
    }

    /// Number of state entries (positions then velocities).
    pub fn state_len(&self) -> usize {
        2 * self.layout.dofs()
    }

    /// Unbalanced lateral acceleration toward the high rail and the normal
    /// acceleration into the track plane (m/s²), at the curve and speed the vehicle
    /// was built with.
    pub fn curve_accelerations(&self) -> (f64, f64) {
        self.fixed.curve_acc
    }

    /// Longitudinal position of wheelset w relative to the bogie centre (m).
    pub fn wheelset_x(&self, w: usize) -> f64 {
        if w == 0 {
            self.p.suspension.wheelbase / 2.0
        } else {
            -self.p.suspension.wheelbase / 2.0
        }
    }

    /// Time derivative of the state `y` (positions then velocities) into `dy`;
    /// contact results into `out` (index c = 2w + s).
    pub fn derivatives(
        &self,
        y: &[f64],
        ex: &Excitation,
        dy: &mut [f64],
        out: &mut [ContactOut; 4],
    ) {
        self.evaluate(y, ex, dy, out, true);
    }

    /// As [`Vehicle::derivatives`] without the rail's own linear modal terms: on
    /// every rail coordinate the position entry is 0 and the velocity entry the
    /// forcing acceleration g_in F / m (the part N of y' = L y + N that the
    /// exponential integrator needs, `exponential`). Only for time-invariant rail
    /// sets ([`ModalTrack::is_time_invariant`]).
    pub fn forcing(&self, y: &[f64], ex: &Excitation, dy: &mut [f64], out: &mut [ContactOut; 4]) {
        self.evaluate(y, ex, dy, out, false);
    }

    /// Whether the rail coordinates are time-invariant oscillators (the exponential
    /// integrator applies).
    pub fn rail_is_time_invariant(&self) -> bool {
        self.vertical.is_time_invariant() && self.lateral.is_time_invariant()
    }

    /// The oscillator of every rail coordinate, in state order (positions
    /// `layout.rail(0)..layout.dofs()`); time-invariant sets only.
    pub fn rail_terms(&self) -> Vec<crate::sim3d::params::ModalTerm> {
        let (v, l) = (
            self.vertical.coordinate_terms(),
            self.lateral.coordinate_terms(),
        );
        (0..4).flat_map(|_| v.iter().chain(&l).copied()).collect()
    }

    fn evaluate(
        &self,
        y: &[f64],
        ex: &Excitation,
        dy: &mut [f64],
        out: &mut [ContactOut; 4],
        rail_linear_terms: bool,
    ) {
        let n = self.layout.dofs();
        let r0 = self.layout.rail(0);
        let (q, v) = y.split_at(n);
        let rail = self.rail_at_contacts(q, v, ex);
        let rail_force = self.plain_derivatives(y, ex, &rail, dy, out);
        let (dq, acc) = dy.split_at_mut(n);
        if rail_linear_terms {
            dq[r0..].copy_from_slice(&v[r0..]);
        } else {
            dq[r0..].fill(0.0);
        }
        self.rail_accelerations(q, v, ex, &rail_force, acc, rail_linear_terms);
    }

    /// The derivatives of the vehicle's own coordinates (every entry before
    /// `layout.rail(0)`, positions and velocities; the rail entries of `dy` are left
    /// as they are) with the rail heads at `rail`, and the contact results into
    /// `out`; returns the reaction on each contact's rail, (vertical, lateral) per
    /// contact c. The rail entries of `y` are not read.
    pub fn plain_derivatives(
        &self,
        y: &[f64],
        ex: &Excitation,
        rail: &[RailAtContact; 4],
        dy: &mut [f64],
        out: &mut [ContactOut; 4],
    ) -> [(f64, f64); 4] {
        let n = self.layout.dofs();
        let r0 = self.layout.rail(0);
        let (q, v) = y.split_at(n);
        let (dq, acc) = dy.split_at_mut(n);
        dq[..r0].copy_from_slice(&v[..r0]);
        // Generalised forces accumulated in `acc`, divided by the masses at the end.
        acc[..r0].fill(0.0);
        let rail_force = self.contact_forces(q, v, ex, rail, acc, out);
        self.suspension_forces(q, v, acc);
        self.body_loads(v, acc);
        self.divide_by_masses(q, v, acc);
        rail_force
    }

    /// Accumulates the wheelsets' generalised contact forces into `f`; returns the
    /// reaction on each contact's rail, (vertical, lateral) per contact c.
    fn contact_forces(
        &self,
        q: &[f64],
        v: &[f64],
        ex: &Excitation,
        rail: &[RailAtContact; 4],
        f: &mut [f64],
        out: &mut [ContactOut; 4],
    ) -> [(f64, f64); 4] {
        let mut rail_force = [(0.0, 0.0); 4];
        let l = self.layout;
        let w_ = &self.p.wheelset;
        let b = self.p.curve.contact_half_spacing;
        let r0 = w_.rolling_radius;
        let lam = w_.conicity;
        let vel = self.speed;
        let spin_rate = vel / r0;
        let inv_r = 1.0 / self.p.curve.radius;
        for w in 0..2 {
            let o = l.wheelset(w);
            let (y, z, phi, psi) = (q[o], q[o + 1], q[o + 2], q[o + 3]);
            let (yd, phid, psid, xd) = (v[o], v[o + 2], v[o + 3], v[o + 4]);
            for s in 0..2 {
                let c = 2 * w + s;
                let sg = side_sign(s);
                let RailAtContact {
                    vertical: uv,
                    lateral: ul,
                    lateral_velocity: uld,
                } = rail[c];
                // Flexible-mode contributions at this contact.
                let (mut fl, mut fld, mut fv) = (0.0, 0.0, 0.0);
                for (k, m) in w_.modes.iter().enumerate() {
                    let i = o + Layout::WS_RIGID + k;
                    fl += m.participation[2 * s] * q[i];
                    fld += m.participation[2 * s] * v[i];
                    fv += m.participation[2 * s + 1] * q[i];
                }
                let y_rel = y + fl - ul;
                let dr = sg * lam * y_rel;
                let delta = z + sg * b * phi + fv + dr - uv + ex.height[c];
                let contact = self.tread.contact(delta);
                let normal = contact.0;
                let beta_d = v[o + 5 + s];
                // Slip velocities (Section "Contact" of the module docs).
                let vx =
                    vel - sg * b * (vel * inv_r + psid) + xd - (spin_rate + beta_d) * (r0 + dr);
                let vy = yd + fld - r0 * phid - uld - vel * psi;
                let nu_x = vx * self.fixed.inv_speed;
                let nu_y = vy * self.fixed.inv_speed;
                let tread = creep_forces_at(&self.tread, &self.friction, contact, nu_x, nu_y, vel);
                let mut fx = tread.fx;
                let mut fy = tread.fy - sg * lam * normal;
                let mut fz = -normal;
                let mut torque = -(r0 + dr) * tread.fx;
                let (mut nf, mut pf) = (0.0, 0.0);
                if s == HIGH {
                    let gap = -y_rel - w_.flange_clearance;
                    if gap > 0.0 {
                        let (gf_sin, gf_cos) = (self.fixed.flange_sin, self.fixed.flange_cos);
                        let flange = self.flange.contact(gap * gf_sin);
                        nf = flange.0;
                        let vxf = vel - sg * b * (vel * inv_r + psid) + xd
                            - (spin_rate + beta_d) * w_.flange_radius;
                        // Without longitudinal flange friction the flange slides
                        // laterally only (`model_3d.flange_longitudinal_friction`).
                        let nu_xf = if self.p.model.flange_longitudinal_friction {
                            vxf * self.fixed.inv_speed
                        } else {
                            0.0
                        };
                        let cf = creep_forces_at(
                            &self.flange,
                            &self.friction,
                            flange,
                            nu_xf,
                            vy * gf_cos * self.fixed.inv_speed,
                            vel,
                        );
                        fx += cf.fx;
                        fy += nf * gf_sin + cf.fy * gf_cos;
                        fz -= nf * gf_cos;
                        torque -= w_.flange_radius * cf.fx;
                        pf = cf.power_long + cf.power_lat;
                    }
                }
                // Wheelset generalised forces.
                f[o] += fy;
                f[o + 1] += fz;
                f[o + 2] += sg * b * fz - r0 * fy;
                f[o + 3] += -sg * b * fx;
                f[o + 4] += fx;
                f[o + 5 + s] += torque;
                for (k, m) in w_.modes.iter().enumerate() {
                    f[o + Layout::WS_RIGID + k] +=
                        m.participation[2 * s] * fy + m.participation[2 * s + 1] * fz;
                }
                // Rail: reaction of the wheel forces (on every mode of the set).
                rail_force[c] = (-fz, -fy);
                out[c] = ContactOut {
                    normal,
                    tread,
                    flange_normal: nf,
                    flange_power: pf,
                    force_y: fy,
                    force_z: fz,
                    creep_x: nu_x,
                    creep_y: nu_y,
                };
            }
        }
        rail_force
    }

    fn suspension_forces(&self, q: &[f64], v: &[f64], f: &mut [f64]) {
        let l = self.layout;
        let s = &self.p.suspension;
        let boost = self.damping_boost;
        let ob = l.bogie();
        let (yb, zb, phb, thb, psb) = (q[ob], q[ob + 1], q[ob + 2], q[ob + 3], q[ob + 4]);
        let (ybd, zbd, phbd, thbd, psbd) = (v[ob], v[ob + 1], v[ob + 2], v[ob + 3], v[ob + 4]);
        let hb = BOGIE_CG_ABOVE_AXLE_M;
        let radius = self.p.curve.radius;
        for w in 0..2 {
            let o = l.wheelset(w);
            let xw = self.wheelset_x(w);
            // Curve offsets of the wheelset's track frame relative to the bogie's.
            let y_off = xw * xw / (2.0 * radius);
            let psi_off = xw / radius;
            let (x, y, z, phi, psi) = (
                q[o + 4],
                q[o] + y_off,
                q[o + 1],
                q[o + 2],
                q[o + 3] + psi_off,
            );
            let (xd, yd, zd, phid, psid) = (v[o + 4], v[o], v[o + 1], v[o + 2], v[o + 3]);
            for side in [-1.0, 1.0] {
                let py = side * self.axlebox_half;
                // Axlebox point (0, py, 0) of the wheelset.
                let (ax, ay, az) = (x - psi * py, y, z + phi * py);
                let (axd, ayd, azd) = (xd - psid * py, yd, zd + phid * py);
                // Bogie point (xw, py, hb).
                let (bx, by, bz) = (
                    thb * hb - psb * py,
                    yb + psb * xw - phb * hb,
                    zb + phb * py - thb * xw,
                );
                let (bxd, byd, bzd) = (
                    thbd * hb - psbd * py,
                    ybd + psbd * xw - phbd * hb,
                    zbd + phbd * py - thbd * xw,
                );
                let fx = s.kx * (bx - ax) + boost * s.cx * (bxd - axd);
                let fy = s.ky * (by - ay) + boost * s.cy * (byd - ayd);
                let fz = s.kz * (bz - az) + boost * s.cz * (bzd - azd);
                // On the wheelset.
                f[o + 4] += fx;
                f[o] += fy;
                f[o + 1] += fz;
                f[o + 2] += py * fz;
                f[o + 3] += -py * fx;
                // Reaction on the bogie at (xw, py, hb).
                f[ob] -= fy;
                f[ob + 1] -= fz;
                f[ob + 2] -= py * fz - hb * fy;
                f[ob + 3] -= hb * fx - xw * fz;
                f[ob + 4] -= xw * fy - py * fx;
            }
            // Axle torsion between the wheels.
            let (bl, bh) = (q[o + 5], q[o + 6]);
            let (bld, bhd) = (v[o + 5], v[o + 6]);
            let t = self.torsion_k * (bl - bh) + boost * self.torsion_c * (bld - bhd);
            f[o + 5] -= t;
            f[o + 6] += t;
        }
        // Secondary dampers to the carbody.
        f[ob] -= boost * s.secondary_lateral_damping * ybd;
        f[ob + 4] -= boost * s.secondary_yaw_damping * psbd;
    }

    /// Gravity, centrifugal force and the carbody load (with its load transfer).
    fn body_loads(&self, _v: &[f64], f: &mut [f64]) {
        let l = self.layout;
        let (a_u, a_n) = self.curve_accelerations();
        let s = &self.p.suspension;
        let m_w = self.p.wheelset.mass;
        for w in 0..2 {
            let o = l.wheelset(w);
            f[o] -= m_w * a_u;
            f[o + 1] += m_w * a_n;
        }
        let ob = l.bogie();
        let m = s.bogie_mass + s.wagon_mass;
        f[ob] -= m * a_u;
        f[ob + 1] += m * a_n;
        // Carbody lateral force acts at its centre of mass, h above the bogie's.
        let h = s.wagon_cg_height - self.p.wheelset.rolling_radius - BOGIE_CG_ABOVE_AXLE_M;
        f[ob + 2] += -h * s.wagon_mass * a_u;
    }

    /// The vehicle's generalised forces into accelerations (wheelsets and bogie).
    fn divide_by_masses(&self, q: &[f64], v: &[f64], f: &mut [f64]) {
        let l = self.layout;
        let fixed = &self.fixed;
        for (w, inv) in fixed.inv_wheelset.iter().enumerate() {
            let o = l.wheelset(w);
            for (a, inv_m) in f[o..o + Layout::WS_RIGID].iter_mut().zip(inv) {
                *a *= inv_m;
            }
            for (k, m) in self.p.wheelset.modes.iter().enumerate() {
                let i = o + Layout::WS_RIGID + k;
                let zeta = m.zeta * self.damping_boost;
                f[i] = f[i] * fixed.inv_flex[k]
                    - 2.0 * zeta * m.omega * v[i]
                    - m.omega * m.omega * q[i];
            }
        }
        let ob = l.bogie();
        for (a, inv_m) in f[ob..ob + 5].iter_mut().zip(&fixed.inv_bogie) {
            *a *= inv_m;
        }
    }
}
