//! The viscous loads of the motion itself, as local loads of the rod statics.
//!
//! An implicit step replaces the velocity of every material point by its backward
//! differentiation formula on the stored states of that point,
//!
//! ```text
//! dr/dt ~ c0 r - Sum_j a_j r_j = c0 r - r_h,     dd_m/dt ~ c0 d_m - d_m,h,
//! ```
//!
//! (backward Euler: c0 = a_1 = 1/dt; BDF2 in [`super::integrator`]), and adds the drag of that
//! velocity to the static balance F' + K = 0, M' + d3 x F + N = 0:
//!
//! ```text
//! v   = dr/dt + v_b(r)                                  velocity relative to the fluid
//! K   = -zeta_perp [v - (t.v) t] - zeta_par (t.v) t     resistive-force drag, Eq. (9)
//! w_t = (d2 . dd1/dt - d1 . dd2/dt) / 2 + Omega (z.t)   spin about the tangent (lab)
//! N   = -zeta_r w_t t,   zeta_r = 4 pi mu a^2            rotational drag of the spin
//! ```
//!
//! with t = d3. In the frame co-rotating with a motor (angular velocity Omega z about the lab z
//! axis through the origin), v_b = Omega z x r and the spin gains Omega (z.t); a streaming fluid
//! (velocity U) gives v_b = -U. The spin formula is exact for the exact director velocities
//! (d2 . dd1/dt = -d1 . dd2/dt = w.d3) and, with the discrete velocities, linear in the new
//! directors: d(w_t)/dd1 = d2,h / 2, d(w_t)/dd2 = -d1,h / 2 (the c0 terms drop out since
//! d1 . d2 = 0). All derivatives are analytic, so Newton keeps its quadratic convergence.

use crate::hydro::rft::Rft;
use crate::numerics::vec3::{Vec3, add, cross, dot, scale, sub};
use crate::rod::nonlinear::loads::{LocalLoad, LocalValue, Node, rft_density, skew};

/// The history combination of one material point: r_h = Sum_j a_j r_j, d_m,h = Sum_j a_j d_m,j
/// (SI, per second).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PointHistory {
    pub r: Vec3,
    pub d1: Vec3,
    pub d2: Vec3,
}

/// How the drag of the motion enters a Newton iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TranslationalDrag {
    /// Resistive-force drag: value and derivatives.
    Full,
    /// Derivatives only: the value comes from a nonlocal model (slender-body theory on the
    /// current shape); the resistive-force derivatives stand in for its Jacobian.
    JacobianOnly,
}

/// The drag of the motion of one implicit step (translation and spin).
#[derive(Debug, Clone)]
pub(crate) struct MotionDrag {
    pub rft: Rft,
    pub translational: TranslationalDrag,
    /// zeta_r (N s): torque per length per rad/s of spin.
    pub zeta_rot: f64,
    /// c0 (1/s).
    pub c0: f64,
    /// History of each collocation node (index k s + i).
    pub history: Vec<PointHistory>,
    /// Motor angular velocity Omega about lab z (rad/s) of the co-rotating frame; 0 in the lab.
    pub omega: f64,
    /// Fluid velocity far away (m/s) in the frame of the computation.
    pub flow: Vec3,
}

impl MotionDrag {
    /// Velocity relative to the fluid of the material point `index` at r (SI).
    pub fn velocity(&self, index: usize, r: Vec3) -> Vec3 {
        let h = &self.history[index];
        let v = sub(scale(self.c0, r), h.r);
        add(sub(v, self.flow), cross([0.0, 0.0, self.omega], r))
    }

    /// Spin about the tangent (rad/s, lab) of the material point with frame d.
    pub fn spin(&self, index: usize, d: &[Vec3; 3]) -> f64 {
        let h = &self.history[index];
        0.5 * (dot(d[0], h.d2) - dot(d[1], h.d1)) + self.omega * d[2][2]
    }
}

impl LocalLoad for MotionDrag {
    fn add_to(&self, _lambda: f64, node: &Node, out: &mut LocalValue) {
        let Some(h) = self.history.get(node.index) else {
            // Points between nodes (evaluation of a solution) carry no motion drag.
            return;
        };
        let t = node.d[2];
        // Translation.
        let v = self.velocity(node.index, node.r);
        let (k, dk_dt, dk_dv) = rft_density(&self.rft, t, v);
        if self.translational == TranslationalDrag::Full {
            out.k = add(out.k, k);
        }
        // dv/dr = c0 I + Omega [z]x.
        let mut dv_dr = skew([0.0, 0.0, self.omega]);
        for (i, row) in dv_dr.iter_mut().enumerate() {
            row[i] += self.c0;
        }
        for i in 0..3 {
            for j in 0..3 {
                out.dk_dr[i][j] += (0..3).map(|m| dk_dv[i][m] * dv_dr[m][j]).sum::<f64>();
                out.dk_dd[2][i][j] += dk_dt[i][j];
            }
        }
        // Spin.
        let zr = self.zeta_rot;
        if zr > 0.0 {
            let w = self.spin(node.index, &node.d);
            out.n = add(out.n, scale(-zr * w, t));
            let dw_dd1 = scale(0.5, h.d2);
            let dw_dd2 = scale(-0.5, h.d1);
            let dw_dd3 = [0.0, 0.0, self.omega];
            for i in 0..3 {
                for j in 0..3 {
                    out.dn_dd[0][i][j] -= zr * t[i] * dw_dd1[j];
                    out.dn_dd[1][i][j] -= zr * t[i] * dw_dd2[j];
                    let delta = if i == j { w } else { 0.0 };
                    out.dn_dd[2][i][j] -= zr * (delta + t[i] * dw_dd3[j]);
                }
            }
        }
    }
    fn is_conservative(&self) -> bool {
        false
    }
}

/// The rotational drag of a filament turning rigidly at `angular_velocity` Omega about the lab
/// z axis (the steady state of a motor-driven filament, seen in the co-rotating frame):
/// N = -zeta_r Omega (z.t) t, independent of the load parameter. Added to the static `rotation`
/// load (which carries only the translational drag, as the linear theory) it gives the static
/// problem whose solution is the long-time limit of the dynamics with a rotating clamp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinDrag {
    /// zeta_r = 4 pi mu a^2 (N s).
    pub zeta_rot: f64,
    /// Omega (rad/s).
    pub angular_velocity: f64,
}

impl LocalLoad for SpinDrag {
    fn add_to(&self, _lambda: f64, node: &Node, out: &mut LocalValue) {
        let t = node.d[2];
        let c = self.zeta_rot * self.angular_velocity;
        out.n = add(out.n, scale(-c * t[2], t));
        for i in 0..3 {
            for j in 0..3 {
                let delta = if i == j { t[2] } else { 0.0 };
                let z = if j == 2 { t[i] } else { 0.0 };
                out.dn_dd[2][i][j] -= c * (delta + z);
            }
        }
    }
    fn is_conservative(&self) -> bool {
        false
    }
}

/// Dissipation density -(K.v + N.w) = v.zeta.v + zeta_r w_t^2 (W/m) of the RFT drag at tangent t.
pub(crate) fn rft_dissipation(rft: &Rft, zeta_rot: f64, t: Vec3, v: Vec3, spin: f64) -> f64 {
    let tv = dot(t, v);
    let perp = sub(v, scale(tv, t));
    rft.zeta_perp * dot(perp, perp) + rft.zeta_par * tv * tv + zeta_rot * spin * spin
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::nonlinear::rotation;

    /// Derivatives of the motion drag against central differences in r and in each director.
    #[test]
    fn motion_drag_derivatives_match_differences() {
        let rft = Rft::new(2.0, 1.2).unwrap();
        let q_old = rotation::normalized([0.7, 0.2, -0.3, 0.4]);
        let d_old = rotation::frame(q_old);
        let drag = MotionDrag {
            rft,
            translational: TranslationalDrag::Full,
            zeta_rot: 0.3,
            c0: 1.7,
            history: vec![PointHistory {
                r: [0.2, -0.1, 0.4],
                d1: scale(1.3, d_old[0]),
                d2: scale(1.3, d_old[1]),
            }],
            omega: 0.8,
            flow: [0.1, 0.0, 0.5],
        };
        let q = rotation::normalized([0.8, 0.1, -0.3, 0.4]);
        let node = Node { index: 0, s: 0.0, r: [0.3, -0.7, 1.1], d: rotation::frame(q) };
        let mut v = LocalValue::default();
        drag.add_to(0.0, &node, &mut v);
        let h = 1e-6;
        let eval = |n: &Node| {
            let mut o = LocalValue::default();
            drag.add_to(0.0, n, &mut o);
            o
        };
        for j in 0..3 {
            let (mut p, mut m) = (node, node);
            p.r[j] += h;
            m.r[j] -= h;
            let (a, b) = (eval(&p), eval(&m));
            for i in 0..3 {
                assert!(((a.k[i] - b.k[i]) / (2.0 * h) - v.dk_dr[i][j]).abs() < 1e-7);
                assert!(((a.n[i] - b.n[i]) / (2.0 * h) - v.dn_dr[i][j]).abs() < 1e-7);
            }
            for mdir in 0..3 {
                let (mut p, mut m) = (node, node);
                p.d[mdir][j] += h;
                m.d[mdir][j] -= h;
                let (a, b) = (eval(&p), eval(&m));
                for i in 0..3 {
                    let fk = (a.k[i] - b.k[i]) / (2.0 * h);
                    let fnn = (a.n[i] - b.n[i]) / (2.0 * h);
                    assert!((fk - v.dk_dd[mdir][i][j]).abs() < 1e-7, "dK/dd{mdir}");
                    assert!((fnn - v.dn_dd[mdir][i][j]).abs() < 1e-7, "dN/dd{mdir} [{i}][{j}]");
                }
            }
        }
    }

    #[test]
    fn spin_drag_derivatives_match_differences() {
        let s = SpinDrag { zeta_rot: 0.4, angular_velocity: 1.5 };
        let q = rotation::normalized([0.8, 0.1, -0.3, 0.4]);
        let node = Node { index: 0, s: 0.0, r: [0.0; 3], d: rotation::frame(q) };
        let mut v = LocalValue::default();
        s.add_to(1.5, &node, &mut v);
        let h = 1e-6;
        for j in 0..3 {
            let (mut p, mut m) = (node, node);
            p.d[2][j] += h;
            m.d[2][j] -= h;
            let (mut a, mut b) = (LocalValue::default(), LocalValue::default());
            s.add_to(1.5, &p, &mut a);
            s.add_to(1.5, &m, &mut b);
            for i in 0..3 {
                assert!(((a.n[i] - b.n[i]) / (2.0 * h) - v.dn_dd[2][i][j]).abs() < 1e-8);
            }
        }
    }
}
