//! Results: the force density at the nodes and anywhere along the filament (panel
//! interpolation), the rotlet torque density, totals, the flow field and the coupling to the rod.

use super::ends::radius_squared;
use super::operator::{Operator, doublet, stokeslet};
use crate::loads::{Basis, Distributed};
use crate::numerics::vec3::{Vec3, add, cross, dot, mat_vec, norm, scale, sub};
use std::f64::consts::PI;
use std::sync::Arc;

/// Force density (and rotlet torque density) of one solve.
#[derive(Debug, Clone)]
pub struct KrSolution {
    op: Arc<Operator>,
    viscosity: f64,
    k: Vec<Vec3>,
    spin: Vec<f64>,
}

impl KrSolution {
    pub(crate) fn new(op: Arc<Operator>, viscosity: f64, k: Vec<Vec3>, spin: Vec<f64>) -> KrSolution {
        KrSolution { op, viscosity, k, spin }
    }

    /// Arc length of the nodes.
    pub fn nodes(&self) -> &[f64] {
        &self.op.nodes.s
    }
    /// Force per length K the fluid exerts on the filament at the nodes (lab components, N/m).
    pub fn force_density(&self) -> &[Vec3] {
        &self.k
    }
    /// Spin rates omega_t about the tangent at the nodes (rad/s).
    pub fn spin(&self) -> &[f64] {
        &self.spin
    }
    /// Panel breakpoints (see [`super::KrProblem::breakpoints`]).
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self.op.panels.iter().map(|p| p.start).collect();
        b.push(self.op.length());
        b
    }

    /// Panel containing s (clamped to [0, L]) and its reference coordinate.
    fn locate(&self, s: f64) -> (usize, f64) {
        let panels = &self.op.panels;
        let s = s.clamp(0.0, self.op.length());
        let p = panels.partition_point(|p| p.end < s).min(panels.len() - 1);
        let pn = &panels[p];
        (p, (2.0 * (s - pn.start) / pn.length() - 1.0).clamp(-1.0, 1.0))
    }

    fn interpolate<T: Copy>(&self, s: f64, values: &[T], combine: impl Fn(&[f64], &[T]) -> T) -> T {
        let q = self.op.order();
        let (p, t) = self.locate(s);
        let mut l = vec![0.0; q];
        self.op.rule.lagrange(t, &mut l);
        combine(&l, &values[p * q..(p + 1) * q])
    }

    /// K(s) anywhere on [0, L]: the degree q - 1 interpolant on the panel containing s.
    pub fn force_density_at(&self, s: f64) -> Vec3 {
        self.interpolate(s, &self.k, |l, v| {
            l.iter().zip(v).fold([0.0; 3], |acc, (w, x)| add(acc, scale(*w, *x)))
        })
    }

    /// Rotlet torque per length on the filament, N(s) = -4 pi mu a(s)^2 omega_t(s) t(s).
    pub fn torque_density_at(&self, s: f64) -> Vec3 {
        let w = self.interpolate(s, &self.spin, |l, v| l.iter().zip(v).map(|(a, b)| a * b).sum());
        let a2 =
            radius_squared(self.op.ends, self.op.radius, self.op.length(), s.clamp(0.0, self.op.length()));
        scale(-4.0 * PI * self.viscosity * a2 * w, self.op.curve.tangent(s))
    }

    /// Total force on the filament, Int K ds (N).
    pub fn total_force(&self) -> Vec3 {
        let n = &self.op.nodes;
        self.k.iter().zip(&n.w).fold([0.0; 3], |acc, (k, w)| add(acc, scale(*w, *k)))
    }

    /// Total torque about `about`, Int [(r - about) x K + N] ds (N m), rotlet included.
    pub fn total_torque(&self, about: Vec3) -> Vec3 {
        let n = &self.op.nodes;
        let mut t = [0.0; 3];
        for i in 0..self.k.len() {
            let rot = scale(-4.0 * PI * self.viscosity * n.a2[i] * self.spin[i], n.t[i]);
            t = add(t, scale(n.w[i], add(cross(sub(n.r[i], about), self.k[i]), rot)));
        }
        t
    }

    /// Rotlet torque alone, Int N ds.
    pub fn rotlet_torque(&self) -> Vec3 {
        let n = &self.op.nodes;
        (0..self.k.len()).fold([0.0; 3], |acc, i| {
            add(acc, scale(-4.0 * PI * self.viscosity * n.a2[i] * self.spin[i] * n.w[i], n.t[i]))
        })
    }

    /// Fluid velocity at x (fluid at rest at infinity, frame of the fluid):
    /// u = (1/(8 pi mu)) Int [G F + (a^2/2) D (I - t t) F] ds + rotlet
    /// (a^2 omega_t / 2) Int t x y / |y|^3 ds, with F = -K and y = x - r(s).
    /// Panels nearer to x than their length are integrated on subdivided panels (K
    /// interpolated), so x may be as close as the surface. Err(NonFinite) for a point within
    /// a/2 of the centreline (inside the filament) or a non-finite result.
    pub fn flow(&self, x: Vec3) -> Result<Vec3, super::KrError> {
        let op = &self.op;
        let q = op.order();
        let n = &op.nodes;
        let c = 1.0 / (8.0 * PI * self.viscosity);
        let inside = std::cell::Cell::new(f64::INFINITY);
        let contribution = |r: Vec3, t: Vec3, a2: f64, k: Vec3, spin: f64, w: f64| -> Vec3 {
            let y = sub(x, r);
            inside.set(inside.get().min(dot(y, y) / op.radius.powi(2)));
            let f = scale(-1.0, k);
            let fp = sub(f, scale(dot(f, t), t));
            let u = add(mat_vec(&stokeslet(y), f), scale(0.5 * a2, mat_vec(&doublet(y), fp)));
            let d = norm(y);
            let rot = scale(0.5 * a2 * spin / (d * d * d) / c, cross(t, y));
            scale(w, add(u, rot))
        };
        let mut u = [0.0; 3];
        for (p, panel) in op.panels.iter().enumerate() {
            let idx = p * q..(p + 1) * q;
            let dist = idx.clone().map(|i| norm(sub(x, n.r[i]))).fold(f64::INFINITY, f64::min);
            if dist > panel.length() {
                for i in idx {
                    u = add(u, contribution(n.r[i], n.t[i], n.a2[i], self.k[i], self.spin[i], n.w[i]));
                }
            } else {
                let m = ((2.0 * panel.length() / dist.max(1e-300)).ceil() as usize).clamp(2, 512);
                let h = panel.length() / m as f64;
                let mut l = vec![0.0; q];
                for sub_k in 0..m {
                    let s0 = panel.start + h * sub_k as f64;
                    for (tj, wj) in op.rule.t.iter().zip(&op.rule.w) {
                        let s = s0 + 0.5 * h * (tj + 1.0);
                        let tau = 2.0 * (s - panel.start) / panel.length() - 1.0;
                        op.rule.lagrange(tau, &mut l);
                        let k = l
                            .iter()
                            .zip(&self.k[p * q..(p + 1) * q])
                            .fold([0.0; 3], |acc, (a, v)| add(acc, scale(*a, *v)));
                        let spin: f64 =
                            l.iter().zip(&self.spin[p * q..(p + 1) * q]).map(|(a, v)| a * v).sum();
                        let a2 = radius_squared(op.ends, op.radius, op.length(), s);
                        u = add(
                            u,
                            contribution(
                                op.curve.position(s),
                                op.curve.tangent(s),
                                a2,
                                k,
                                spin,
                                0.5 * h * wj,
                            ),
                        );
                    }
                }
            }
        }
        let u = scale(c, u);
        // Nearest sample within a/2 of the centreline: x is inside the filament.
        if inside.get() < 0.25 {
            return Err(super::KrError::NonFinite {
                what: format!(
                    "flow at {x:?}: the point is inside the filament (within a/2 of the centreline)"
                ),
            });
        }
        if crate::numerics::vec3::is_finite(u) {
            Ok(u)
        } else {
            Err(super::KrError::NonFinite { what: format!("flow at {x:?} (on the centreline?)") })
        }
    }

    /// Means of K over `n` equal segments of [0, L], exact for the panel interpolant (each
    /// segment-panel overlap integrated by q-point Gauss–Legendre): the total force and its
    /// first moments are kept to rounding and O((L/n)^2).
    pub fn segment_means(&self, n: usize) -> Vec<Vec3> {
        let op = &self.op;
        let l = op.length();
        let q = op.order();
        let h = l / n as f64;
        let mut out = vec![[0.0; 3]; n];
        let mut lag = vec![0.0; q];
        for (p, panel) in op.panels.iter().enumerate() {
            let k0 = ((panel.start / h).floor() as usize).min(n - 1);
            let k1 = ((panel.end / h).ceil() as usize).min(n);
            for (k, o) in out.iter_mut().enumerate().take(k1).skip(k0) {
                let (a, b) = ((k as f64 * h).max(panel.start), ((k + 1) as f64 * h).min(panel.end));
                if b <= a {
                    continue;
                }
                for (tj, wj) in op.rule.t.iter().zip(&op.rule.w) {
                    let s = 0.5 * (a + b) + 0.5 * (b - a) * tj;
                    op.rule.lagrange(2.0 * (s - panel.start) / panel.length() - 1.0, &mut lag);
                    let kv = lag
                        .iter()
                        .zip(&self.k[p * q..(p + 1) * q])
                        .fold([0.0; 3], |acc, (c, v)| add(acc, scale(*c, *v)));
                    *o = add(*o, scale(0.5 * (b - a) * wj / h, kv));
                }
            }
        }
        out
    }

    /// The force density as a rod load, piecewise constant on `n` equal segments
    /// ([`Self::segment_means`]; the rod integrates these exactly). Preferred for the rod: the
    /// interpolant of [`Self::as_distributed`] is only accurate where the rod's quadrature
    /// respects the panel breakpoints.
    pub fn as_piecewise(&self, n: usize) -> Distributed {
        Distributed::piecewise(Basis::Lab, self.segment_means(n))
    }

    /// The force density as a rod load (`loads::Distributed`, lab components, evaluated by panel
    /// interpolation). For [`crate::LinearRod::solve`] with a helix of the same length.
    pub fn as_distributed(&self) -> Distributed {
        let me = self.clone();
        Distributed::function(Basis::Lab, move |s| me.force_density_at(s))
    }

    /// The rotlet torque density as a rod load (lab components).
    pub fn torque_as_distributed(&self) -> Distributed {
        let me = self.clone();
        Distributed::function(Basis::Lab, move |s| me.torque_density_at(s))
    }
}
