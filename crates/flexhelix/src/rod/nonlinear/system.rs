//! The first-order Kirchhoff system in internal units and its Jacobian.
//!
//! State y = (r, q, F, M) in R^13 (lab components; q the frame quaternion):
//!
//! ```text
//! r' = d3                                   (inextensible, unshearable)
//! q' = (1/2) q (0, Omega_b)                 (d_i' = Omega x d_i)
//! F' = -K                                   (force balance)
//! M' = -d3 x F - N                          (moment balance)
//! Omega_b = Omega0 + (M.d1 / A, M.d2 / A, M.d3 / C)   (M = A(O1 d1 + (O2 - k0) d2) + C(O3 - t0) d3)
//! ```
//!
//! Units: length l (1/|Omega0| or L), force A/l^2, moment A/l, so that every entry is O(1).

use super::loads::{EndLoad, LocalLoad, LocalValue, Node, Scaling};
use super::rest::RestShape;
use super::rotation::{self, Quat};
use crate::hydro::rft::Rft;
use crate::numerics::vec3::{Vec3, cross};
use std::sync::Arc;

/// Length of the state.
pub(crate) const NY: usize = 13;
pub(crate) type Y = [f64; NY];
pub(crate) type Jac = [[f64; NY]; NY];

/// Unit conversions between SI and internal units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Units {
    /// Length unit l (m).
    pub len: f64,
    /// Force unit A / l^2 (N).
    pub force: f64,
    /// Moment unit A / l (N m).
    pub moment: f64,
    /// Force-per-length unit A / l^3 (N/m).
    pub kdens: f64,
    /// Torque-per-length unit A / l^2 (N).
    pub ndens: f64,
}

impl Units {
    pub fn new(len: f64, bending: f64) -> Self {
        let force = bending / (len * len);
        Units { len, force, moment: bending / len, kdens: force / len, ndens: force }
    }
}

/// Everything the residual needs besides the unknowns.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    pub rest: RestShape,
    /// A / C.
    pub a_over_c: f64,
    pub units: Units,
    /// Omega0 in internal units.
    pub omega0: Vec3,
    pub local: Vec<Arc<dyn LocalLoad>>,
    pub end: EndLoad,
    /// Local stand-in of the nonlocal drag, for the Jacobian only.
    pub surrogate: Option<(Rft, super::loads::Motion)>,
    /// Scaling of the nonlocal drag.
    pub nonlocal_scaling: Scaling,
}

/// f, df/dy and df/dlambda at one node.
pub(crate) struct Rhs {
    pub f: Y,
    pub jac: Jac,
    pub flam: Y,
}

impl Model {
    /// Lab node (SI) of internal state y at internal arc length s.
    pub fn node(&self, index: usize, s: f64, y: &Y) -> Node {
        let q: Quat = [y[3], y[4], y[5], y[6]];
        let l = self.units.len;
        Node { index, s: s * l, r: [y[0] * l, y[1] * l, y[2] * l], d: rotation::frame(q) }
    }

    /// Body components Omega_b (internal units) of state y.
    pub fn omega(&self, y: &Y) -> Vec3 {
        let q: Quat = [y[3], y[4], y[5], y[6]];
        let mb = rotation::rotate_t(q, [y[10], y[11], y[12]]);
        [self.omega0[0] + mb[0], self.omega0[1] + mb[1], self.omega0[2] + self.a_over_c * mb[2]]
    }

    /// Right-hand side at node `index` (internal arc length s) with the nonlocal force density
    /// per unit g(lambda) `k_nonlocal` (internal units) added to K. `extra` loads (e.g. the
    /// drag of the motion in an implicit time step) are added to the model's local loads.
    pub fn rhs(
        &self,
        index: usize,
        s: f64,
        y: &Y,
        lambda: f64,
        k_nonlocal: Option<Vec3>,
        extra: &[&dyn LocalLoad],
        with_jacobian: bool,
    ) -> Rhs {
        let q: Quat = [y[3], y[4], y[5], y[6]];
        let f_int = [y[7], y[8], y[9]];
        let m_int = [y[10], y[11], y[12]];
        let d = rotation::frame(q);
        let t = d[2];
        let mb = rotation::rotate_t(q, m_int);
        let dscale = [1.0, 1.0, self.a_over_c];
        let w = [self.omega0[0] + mb[0], self.omega0[1] + mb[1], self.omega0[2] + self.a_over_c * mb[2]];
        // Loads in SI, then internal units.
        let node = self.node(index, s, y);
        let mut lv = LocalValue::default();
        for l in &self.local {
            l.add_to(lambda, &node, &mut lv);
        }
        for l in extra {
            l.add_to(lambda, &node, &mut lv);
        }
        let u = &self.units;
        let mut k = lv.k.map(|v| v / u.kdens);
        let n = lv.n.map(|v| v / u.ndens);
        let mut dk_dl = lv.dk_dlambda.map(|v| v / u.kdens);
        let dn_dl = lv.dn_dlambda.map(|v| v / u.ndens);
        if let Some(kn) = k_nonlocal {
            let (g, dg) = self.nonlocal_scaling.factor(lambda);
            for i in 0..3 {
                k[i] += g * kn[i];
                dk_dl[i] += dg * kn[i];
            }
        }
        let mut f = [0.0; NY];
        f[0..3].copy_from_slice(&t);
        // q (0, w) = (-v.w, s w + v x w).
        let v = [q[1], q[2], q[3]];
        let vw = cross(v, w);
        f[3] = -0.5 * (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]);
        for i in 0..3 {
            f[4 + i] = 0.5 * (q[0] * w[i] + vw[i]);
            f[7 + i] = -k[i];
        }
        let fxt = cross(f_int, t);
        for i in 0..3 {
            f[10 + i] = fxt[i] - n[i];
        }
        let mut flam = [0.0; NY];
        for i in 0..3 {
            flam[7 + i] = -dk_dl[i];
            flam[10 + i] = -dn_dl[i];
        }
        let mut jac = [[0.0; NY]; NY];
        if !with_jacobian {
            return Rhs { f, jac, flam };
        }
        if let Some((rft, motion)) = &self.surrogate {
            // Derivatives of the local stand-in only (its value is not used).
            let mut sv = LocalValue::default();
            let drag = super::loads::RftDrag { rft: *rft, motion: *motion, scaling: self.nonlocal_scaling };
            drag.add_to(lambda, &node, &mut sv);
            for i in 0..3 {
                for j in 0..3 {
                    lv.dk_dr[i][j] += sv.dk_dr[i][j];
                    lv.dk_dd[2][i][j] += sv.dk_dd[2][i][j];
                }
            }
        }
        let dt = rotation::d_rotate(q, [0.0, 0.0, 1.0]);
        let dd = [rotation::d_rotate(q, [1.0, 0.0, 0.0]), rotation::d_rotate(q, [0.0, 1.0, 0.0]), dt];
        // r' = d3.
        for i in 0..3 {
            for c in 0..4 {
                jac[i][3 + c] = dt[i][c];
            }
        }
        // q' = (1/2) W(w) q + (1/2) Q(q) dw.
        let wm = [
            [0.0, -w[0], -w[1], -w[2]],
            [w[0], 0.0, w[2], -w[1]],
            [w[1], -w[2], 0.0, w[0]],
            [w[2], w[1], -w[0], 0.0],
        ];
        let qm = [[-v[0], -v[1], -v[2]], [q[0], -v[2], v[1]], [v[2], q[0], -v[0]], [-v[1], v[0], q[0]]];
        let dmb_dq = rotation::d_rotate_t(q, m_int);
        for a in 0..4 {
            for c in 0..4 {
                let mut x = 0.5 * wm[a][c];
                for m in 0..3 {
                    x += 0.5 * qm[a][m] * dscale[m] * dmb_dq[m][c];
                }
                jac[3 + a][3 + c] = x;
            }
            for j in 0..3 {
                // d(mb_m)/dM_j = d_m[j].
                let mut x = 0.0;
                for m in 0..3 {
                    x += 0.5 * qm[a][m] * dscale[m] * d[m][j];
                }
                jac[3 + a][10 + j] = x;
            }
        }
        // Loads: SI derivatives to internal units.
        let l = u.len;
        let kr = l / u.kdens;
        let nr = l / u.ndens;
        for i in 0..3 {
            for j in 0..3 {
                jac[7 + i][j] = -lv.dk_dr[i][j] * kr;
                jac[10 + i][j] = -lv.dn_dr[i][j] * nr;
            }
            for c in 0..4 {
                let mut xk = 0.0;
                let mut xn = 0.0;
                for m in 0..3 {
                    for j in 0..3 {
                        xk += lv.dk_dd[m][i][j] * dd[m][j][c];
                        xn += lv.dn_dd[m][i][j] * dd[m][j][c];
                    }
                }
                jac[7 + i][3 + c] = -xk / u.kdens;
                jac[10 + i][3 + c] = -xn / u.ndens;
            }
        }
        // M' = F x t - N: d/dq += [F]x dt, d/dF = -[t]x.
        let fx = super::loads::skew(f_int);
        let tx = super::loads::skew(t);
        for i in 0..3 {
            for c in 0..4 {
                jac[10 + i][3 + c] += (0..3).map(|m| fx[i][m] * dt[m][c]).sum::<f64>();
            }
            for j in 0..3 {
                jac[10 + i][7 + j] = -tx[i][j];
            }
        }
        Rhs { f, jac, flam }
    }

    /// End conditions at s = L in internal units: (F(L), M(L)), d/dlambda and dM(L)/dr(L).
    pub fn end(&self, lambda: f64, tip: Vec3) -> ([f64; 6], [f64; 6], [[f64; 3]; 3]) {
        let u = &self.units;
        let tip_si = tip.map(|v| v * u.len);
        let e = self.end.value(&self.rest, lambda, tip_si);
        let mut val = [0.0; 6];
        let mut dl = [0.0; 6];
        for i in 0..3 {
            val[i] = e.force[i] / u.force;
            val[3 + i] = e.moment[i] / u.moment;
            dl[i] = e.dforce_dlambda[i] / u.force;
            dl[3 + i] = e.dmoment_dlambda[i] / u.moment;
        }
        let dm = e.dmoment_dr.map(|row| row.map(|v| v * u.len / u.moment));
        (val, dl, dm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Helix;
    use crate::rod::nonlinear::loads::{FieldTorque, Motion, RftDrag};

    /// The analytic Jacobian of the right-hand side against central differences, with loads
    /// that depend on r and on the tangent.
    #[test]
    fn jacobian_matches_differences() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, 0.01e-6).unwrap();
        let rest = RestShape::helix(h);
        let a = 1e-24;
        let units = Units::new(rest.length_unit(), a);
        let rft = Rft::new(2e-3, 1e-3).unwrap();
        let model = Model {
            rest,
            a_over_c: 1.0 / 0.7,
            units,
            omega0: rest.darboux().map(|v| v * units.len),
            local: vec![
                Arc::new(RftDrag::new(rft, Motion::Rotation { omega: [0.0, 0.0, 600.0], centre: [0.0; 3] })),
                Arc::new(FieldTorque::new(3e-25, [1e5, 2e5, 5e5])),
            ],
            end: EndLoad::default(),
            surrogate: None,
            nonlocal_scaling: Scaling::Linear,
        };
        let q = rotation::normalized([0.6, -0.2, 0.5, 0.3]);
        let y: Y = [0.3, -0.4, 1.2, q[0], q[1], q[2], q[3], 0.2, -0.1, 0.5, 0.05, 0.3, -0.2];
        let base = model.rhs(3, 0.7, &y, 1.4, None, &[], true);
        for c in 0..NY {
            let hh = 1e-6;
            let (mut yp, mut ym) = (y, y);
            yp[c] += hh;
            ym[c] -= hh;
            let fp = model.rhs(3, 0.7, &yp, 1.4, None, &[], false).f;
            let fm = model.rhs(3, 0.7, &ym, 1.4, None, &[], false).f;
            for i in 0..NY {
                let fd = (fp[i] - fm[i]) / (2.0 * hh);
                let scale = 1.0 + base.jac[i][c].abs();
                assert!(
                    (fd - base.jac[i][c]).abs() < 1e-6 * scale,
                    "J[{i}][{c}] = {} vs {fd}",
                    base.jac[i][c]
                );
            }
        }
        let fp = model.rhs(3, 0.7, &y, 1.4 + 1e-6, None, &[], false).f;
        let fm = model.rhs(3, 0.7, &y, 1.4 - 1e-6, None, &[], false).f;
        for i in 0..NY {
            let fd = (fp[i] - fm[i]) / 2e-6;
            assert!((fd - base.flam[i]).abs() < 1e-6 * (1.0 + fd.abs()), "flam[{i}]");
        }
    }
}
