//! The result of a nonlinear solve: the deformed configuration at any s, internal forces and
//! moments, tip quantities, solver statistics and warnings.

use super::collocation::{Mesh, State};
use super::gauss::basis;
use super::rest::RestShape;
use super::rotation::{self, Quat};
use super::solver::{NonlinearRod, Setup};
use super::system::{Model, NY, Y};
use crate::geometry::Frame;
use crate::numerics::vec3::{Vec3, dot, norm, scale, sub};
use crate::rod::RodState;
use std::f64::consts::PI;
use std::sync::Arc;

/// How the solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverStats {
    /// Newton iterations over all continuation steps.
    pub newton_iterations: usize,
    /// Accepted continuation steps (0: the load was reached in one Newton solve from rest).
    pub continuation_steps: usize,
    /// max |residual| of the collocation equations at the last linearisation (internal units:
    /// lengths / l, forces / (A/l^2), moments / (A/l)).
    pub residual: f64,
    pub panels: usize,
    pub stages: usize,
    /// Largest h nu of the deformed rod (see [`super::Discretisation::max_turning`]).
    pub turning: f64,
    /// Mesh refinements after the deformation turned out faster than the first mesh allows.
    pub remeshes: usize,
}

/// Conditions worth reporting alongside a converged answer.
#[derive(Debug, Clone, PartialEq)]
pub enum NonlinearWarning {
    /// The deformed rod turns faster than the discretisation tolerance allows even after
    /// refinement (or during a continuation on a fixed mesh): accuracy below the stated one.
    CoarseDiscretisation { turning: f64, max_turning: f64 },
    /// The surface strain a |Omega - Omega0| exceeds 0.1: the rod theory (inextensible,
    /// linear elastic) is stretched.
    LargeStrain { max_strain: f64 },
    /// The Jacobian was singular somewhere between the start and the target load (the count of
    /// negative real eigenvalues of the shooting matrix changed): the equilibrium found may be
    /// unstable or on another branch than the one from rest; use continuation to see.
    PassedCriticalPoint { start_count: usize, end_count: usize },
}

/// Tip quantities (SI, lab).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipState {
    /// Deformed r(L).
    pub position: Vec3,
    /// r(L) - r0(L).
    pub displacement: Vec3,
    /// Angle (rad, in [0, pi]) of the rotation taking the rest tip frame to the deformed one.
    pub rotation_angle: f64,
    /// Rotation vector of that rotation, unwrapped continuously along s from the clamp (its
    /// length can exceed pi: the total turning of the tip).
    pub rotation_vector: Vec3,
    /// Deformed material frame at the tip.
    pub frame: Frame,
    /// F(L) and M(L) (the end load).
    pub force: Vec3,
    pub moment: Vec3,
}

/// The equilibrium of the geometrically exact rod.
#[derive(Debug, Clone)]
pub struct NonlinearSolution {
    pub(crate) rod: NonlinearRod,
    pub(crate) model: Arc<Model>,
    pub(crate) loads: super::solver::LoadSet,
    pub(crate) mesh: Mesh,
    pub(crate) state: State,
    /// Nonlocal K per unit g(lambda) at the stage nodes (internal units).
    pub(crate) k_nonlocal: Option<Vec<Vec3>>,
    stats: SolverStats,
    warnings: Vec<NonlinearWarning>,
}

impl NonlinearSolution {
    pub(crate) fn new(
        rod: &NonlinearRod,
        setup: Setup,
        mesh: Mesh,
        state: State,
        k_nonlocal: Option<Vec<Vec3>>,
        stats: SolverStats,
        mut warnings: Vec<NonlinearWarning>,
    ) -> Self {
        let mut sol = NonlinearSolution {
            rod: *rod,
            model: setup.model,
            loads: setup.loads,
            mesh,
            state,
            k_nonlocal,
            stats,
            warnings: Vec::new(),
        };
        let max_strain = sol.max_strain();
        if max_strain > 0.1 {
            warnings.push(NonlinearWarning::LargeStrain { max_strain });
        }
        sol.warnings = warnings;
        sol
    }

    /// The load parameter lambda of this equilibrium.
    pub fn lambda(&self) -> f64 {
        self.state.lambda
    }
    pub fn rest(&self) -> &RestShape {
        &self.model.rest
    }
    pub fn rod(&self) -> &NonlinearRod {
        &self.rod
    }
    pub fn loads(&self) -> &super::solver::LoadSet {
        &self.loads
    }
    pub fn stats(&self) -> &SolverStats {
        &self.stats
    }
    pub fn warnings(&self) -> &[NonlinearWarning] {
        &self.warnings
    }
    pub fn length(&self) -> f64 {
        self.model.rest.length()
    }

    /// The internal state at internal arc length s: at a panel end the stored value, else one
    /// Gauss step from the panel start (order 2s, as at the panel ends) with the fixed-point
    /// stage iteration, or the interpolant of the panel's nodes if that does not converge.
    fn eval(&self, s: f64) -> Y {
        let mesh = &self.mesh;
        let x = (s / mesh.h).clamp(0.0, mesh.panels as f64);
        let k = (x.floor() as usize).min(mesh.panels - 1);
        let tau = x - k as f64;
        if tau <= 1e-13 {
            return self.state.joints[k];
        }
        if tau >= 1.0 - 1e-13 {
            return self.state.joints[k + 1];
        }
        let ns = mesh.stages();
        let tab = &mesh.tab;
        let hh = tau * mesh.h;
        let yk = self.state.joints[k];
        let s0 = mesh.joint_s(k);
        let mut ys: Vec<Y> = (0..ns).map(|i| self.state.interpolate(mesh, s0 + tab.c[i] * hh)).collect();
        // Nonlocal K at the sub-step nodes from the panel's stage values.
        let knl: Option<Vec<Vec3>> = self.k_nonlocal.as_ref().map(|kv| {
            (0..ns)
                .map(|i| {
                    let w = basis(&tab.c, tau * tab.c[i]);
                    let mut out = [0.0; 3];
                    for (j, wj) in w.iter().enumerate() {
                        for c in 0..3 {
                            out[c] += wj * kv[k * ns + j][c];
                        }
                    }
                    out
                })
                .collect()
        });
        let lam = self.state.lambda;
        let model = &self.model;
        let f_at = |ys: &[Y]| -> Vec<Y> {
            (0..ns)
                .map(|i| {
                    let kn = knl.as_ref().map(|v| v[i]);
                    model.rhs(usize::MAX, s0 + tab.c[i] * hh, &ys[i], lam, kn, &[], false).f
                })
                .collect()
        };
        let mut converged = false;
        for _ in 0..100 {
            let f = f_at(&ys);
            let mut change = 0.0f64;
            let mut size = 1.0f64;
            for i in 0..ns {
                for c in 0..NY {
                    let v = yk[c] + hh * (0..ns).map(|j| tab.a[i][j] * f[j][c]).sum::<f64>();
                    change = change.max((v - ys[i][c]).abs());
                    size = size.max(v.abs());
                    ys[i][c] = v;
                }
            }
            if !change.is_finite() {
                break;
            }
            if change <= 1e-15 * size {
                converged = true;
                break;
            }
        }
        if !converged {
            return self.state.interpolate(mesh, s);
        }
        let f = f_at(&ys);
        let mut y = yk;
        for c in 0..NY {
            y[c] += hh * (0..ns).map(|j| tab.b[j] * f[j][c]).sum::<f64>();
        }
        y
    }

    fn at(&self, s: f64) -> Y {
        self.eval(s.clamp(0.0, self.length()) / self.model.units.len)
    }

    /// Deformed centreline r(s) (m).
    pub fn position(&self, s: f64) -> Vec3 {
        let y = self.at(s);
        scale(self.model.units.len, [y[0], y[1], y[2]])
    }
    /// Material frame at s as a unit quaternion.
    pub fn quaternion(&self, s: f64) -> Quat {
        let y = self.at(s);
        rotation::normalized([y[3], y[4], y[5], y[6]])
    }
    /// Deformed material frame (d1, d2, d3) at s.
    pub fn frame(&self, s: f64) -> Frame {
        let [n, b, t] = rotation::frame(self.quaternion(s));
        Frame { n, b, t }
    }
    /// Internal force F(s) (N), exerted on [0, s] by (s, L].
    pub fn force(&self, s: f64) -> Vec3 {
        let y = self.at(s);
        scale(self.model.units.force, [y[7], y[8], y[9]])
    }
    /// Internal moment M(s) about r(s) (N m).
    pub fn moment(&self, s: f64) -> Vec3 {
        let y = self.at(s);
        scale(self.model.units.moment, [y[10], y[11], y[12]])
    }
    /// Darboux vector in body components (Omega1, Omega2, Omega3) (1/m).
    pub fn darboux(&self, s: f64) -> Vec3 {
        let y = self.at(s);
        scale(1.0 / self.model.units.len, self.model.omega(&y))
    }

    /// All stored points (panel ends and stage nodes), in order of s, as (s, state).
    fn stored(&self) -> Vec<(f64, Y)> {
        let mesh = &self.mesh;
        let ns = mesh.stages();
        let l = self.model.units.len;
        let mut out = Vec::with_capacity(mesh.panels * (ns + 1) + 1);
        for k in 0..mesh.panels {
            out.push((mesh.joint_s(k) * l, self.state.joints[k]));
            for i in 0..ns {
                out.push((mesh.stage_s(k, i) * l, self.state.stages[k * ns + i]));
            }
        }
        out.push((self.length(), self.state.joints[mesh.panels]));
        out
    }

    /// Largest surface strain a |Omega - Omega0| over the panel ends and collocation nodes.
    pub fn max_strain(&self) -> f64 {
        let a = self.model.rest.filament_radius();
        let o0 = self.model.omega0;
        let l = self.model.units.len;
        self.stored().iter().fold(0.0f64, |m, (_, y)| m.max(a * norm(sub(self.model.omega(y), o0)) / l))
    }

    /// Tip quantities.
    pub fn tip_summary(&self) -> TipState {
        let l = self.length();
        let y = self.state.joints[self.mesh.panels];
        let u = &self.model.units;
        let position = scale(u.len, [y[0], y[1], y[2]]);
        let q = rotation::normalized([y[3], y[4], y[5], y[6]]);
        let rel = rotation::mul(q, rotation::conj(self.model.rest.quaternion(l)));
        let [n, b, t] = rotation::frame(q);
        TipState {
            position,
            displacement: sub(position, self.model.rest.position(l)),
            rotation_angle: rotation::angle(rel),
            rotation_vector: self.unwrapped_rotation(),
            frame: Frame { n, b, t },
            force: scale(u.force, [y[7], y[8], y[9]]),
            moment: scale(u.moment, [y[10], y[11], y[12]]),
        }
    }

    /// Rotation vector of q(L) q0(L)*, continued along the stored points from the clamp.
    fn unwrapped_rotation(&self) -> Vec3 {
        let mut prev = [0.0; 3];
        for (s, y) in self.stored() {
            let q = rotation::normalized([y[3], y[4], y[5], y[6]]);
            let rel = rotation::mul(q, rotation::conj(self.model.rest.quaternion(s)));
            let v = rotation::to_rotation_vector(rel);
            let phi = norm(v);
            let mut best = v;
            if phi > 0.0 {
                let u = scale(1.0 / phi, v);
                let mut dist = norm(sub(v, prev));
                for m in [-2.0, -1.0, 1.0, 2.0] {
                    let c = scale(phi + 4.0 * PI * m, u);
                    let d = norm(sub(c, prev));
                    if d < dist {
                        dist = d;
                        best = c;
                    }
                }
            }
            prev = best;
        }
        prev
    }

    /// Axial extension dz = z.(r(L) - r0(L)) with z the rest helix axis.
    pub fn dz(&self) -> f64 {
        dot(self.model.rest.axis(), self.tip_summary().displacement)
    }

    /// The state at s read like the linear theory's [`RodState`]: `frame` is the undeformed
    /// frame at s, `rotation` the rotation vector (angle <= pi) of the rotation taking the rest
    /// frame to the deformed one, `displacement` r(s) - r0(s).
    pub fn state(&self, s: f64) -> RodState {
        let s = s.clamp(0.0, self.length());
        let y = self.at(s);
        let u = &self.model.units;
        let r = scale(u.len, [y[0], y[1], y[2]]);
        let q = rotation::normalized([y[3], y[4], y[5], y[6]]);
        let mut rel = rotation::mul(q, rotation::conj(self.model.rest.quaternion(s)));
        if rel[0] < 0.0 {
            rel = rel.map(|c| -c);
        }
        RodState {
            s,
            frame: self.model.rest.frame(s),
            force: scale(u.force, [y[7], y[8], y[9]]),
            moment: scale(u.moment, [y[10], y[11], y[12]]),
            rotation: rotation::to_rotation_vector(rel),
            displacement: sub(r, self.model.rest.position(s)),
        }
    }

    /// [`NonlinearSolution::state`] at s = L.
    pub fn tip(&self) -> RodState {
        self.state(self.length())
    }

    /// States at s_k = k L / n, k = 0..=n.
    pub fn sample(&self, n: usize) -> Vec<RodState> {
        let n = n.max(1);
        (0..=n).map(|k| self.state(self.length() * k as f64 / n as f64)).collect()
    }

    /// Deformed centreline at n + 1 equally spaced points.
    pub fn centreline(&self, n: usize) -> Vec<Vec3> {
        let n = n.max(1);
        (0..=n).map(|k| self.position(self.length() * k as f64 / n as f64)).collect()
    }
}
