//! Hydrodynamic loads that depend on the whole deformed centreline (nonlocal), and the paper's
//! slender-body theory (Eqs. 17-20) re-solved on the deformed shape.
//!
//! A [`NonlocalHydro`] gives K at every collocation node from the deformed centreline and the
//! velocity of each of its points; Newton then uses a local resistive-force stand-in
//! ([`NonlocalHydro::surrogate`]) for the Jacobian of K, so it converges linearly with a rate
//! set by how well the stand-in follows the shape sensitivity of the nonlocal drag (measured
//! in docs/nonlinear.md), while the residual, and so the answer, is the nonlocal one.

use super::NonlinearError;
use super::collocation::{Mesh, State};
use super::loads::Motion;
use super::rest::RestShape;
use super::rotation;
use super::system::Model;
use crate::geometry::Frame;
use crate::geometry::{Centreline, CurveDiscretisation};
use crate::hydro::rft::Rft;
use crate::hydro::sbt::{Collocation, SbtProblem, SbtSolver, assemble_matrix};
use crate::numerics::vec3::Vec3;
use std::fmt;
use std::sync::Arc;

/// The deformed centreline as seen by a nonlocal load (SI).
#[derive(Debug, Clone, Copy)]
pub struct ShapeView<'a> {
    pub(crate) model: &'a Model,
    pub(crate) mesh: &'a Mesh,
    pub(crate) state: &'a State,
}

impl ShapeView<'_> {
    pub fn rest(&self) -> &RestShape {
        &self.model.rest
    }
    /// Contour length L.
    pub fn length(&self) -> f64 {
        self.model.rest.length()
    }
    pub fn filament_radius(&self) -> f64 {
        self.model.rest.filament_radius()
    }
    /// Arc lengths of the collocation nodes, where K is wanted.
    pub fn node_arc_lengths(&self) -> Vec<f64> {
        self.mesh.nodes().into_iter().map(|s| s * self.model.units.len).collect()
    }
    /// Deformed r(s) (interpolated between nodes).
    pub fn position(&self, s: f64) -> Vec3 {
        let l = self.model.units.len;
        let y = self.state.interpolate(self.mesh, s / l);
        [y[0] * l, y[1] * l, y[2] * l]
    }
    /// Deformed material frame (d1, d2, d3) at s (interpolated, orthonormalised).
    pub fn frame(&self, s: f64) -> Frame {
        let y = self.state.interpolate(self.mesh, s / self.model.units.len);
        let [n, b, t] = rotation::frame(rotation::normalized([y[3], y[4], y[5], y[6]]));
        Frame { n, b, t }
    }
}

/// A hydrodynamic model that gives K from the whole deformed centreline.
pub trait NonlocalHydro: Send + Sync + fmt::Debug {
    /// Force per length (lab, N/m, exerted by the fluid) at each of `shape.node_arc_lengths()`
    /// when the point s of the centreline at r moves at `velocity(s, r)` relative to the fluid
    /// at infinity.
    fn force_density(
        &self,
        shape: &ShapeView<'_>,
        velocity: &dyn Fn(f64, Vec3) -> Vec3,
    ) -> Result<Vec<Vec3>, NonlinearError>;
    /// Local resistance coefficients standing in for this model in the Newton Jacobian.
    fn surrogate(&self) -> Rft;
}

/// A nonlocal drag and the motion that drives it (linear in the load parameter).
#[derive(Debug, Clone)]
pub struct NonlocalLoad {
    pub hydro: Arc<dyn NonlocalHydro>,
    pub motion: Motion,
}

/// K per unit load parameter at every stage node, internal units.
pub(crate) fn evaluate(
    nl: &NonlocalLoad,
    model: &Model,
    mesh: &Mesh,
    state: &State,
) -> Result<Vec<Vec3>, NonlinearError> {
    let view = ShapeView { model, mesh, state };
    let motion = nl.motion;
    let k = nl.hydro.force_density(&view, &|_, r| motion.velocity(r))?;
    if k.len() != mesh.panels * mesh.stages() {
        return Err(NonlinearError::BadInput {
            name: "nonlocal force densities",
            value: k.len() as f64,
            reason: "one value per collocation node needed",
        });
    }
    let u = model.units.kdens;
    Ok(k.iter().map(|v| v.map(|c| c / u)).collect())
}

/// Largest N for which the deformed collocation system is factored densely; above it the
/// undeformed (structured) solver preconditions GMRES on the deformed matrix (the assembly of
/// the deformed matrix, 9 N^2 entries, then costs more than the few GMRES iterations; at
/// N = 300 on the close coil it replaces a dense LU several times as expensive).
pub(crate) const DENSE_MAX: usize = 100;

/// The paper's slender-body theory on the deformed centreline: N tangent segments of equal
/// arc length through the deformed r(s) and t(s) (as `CurveDiscretisation::Tangent` on the
/// helix), no-slip at the collocation points of the deformed material normal d1, Q K = v solved
/// at every Newton iterate. The segment values K_beta are carried to the collocation nodes by a
/// cubic spline in s of their material-frame components (piecewise-constant K would make the
/// collocation first order).
#[derive(Debug)]
pub struct SbtDrag {
    viscosity: f64,
    filament_radius: f64,
    segments: usize,
    collocation: Collocation,
    surrogate: Rft,
    /// Solver for the undeformed shape (preconditioner for N > DENSE_MAX).
    pub(crate) rest_solver: Option<SbtSolver>,
}

impl SbtDrag {
    /// SBT with `segments` segments (None: as the rigid-helix solve chooses, `auto_segments`)
    /// for filaments of rest shape `rest`; `surrogate` stands in for the Jacobian (e.g.
    /// `Rft::slender`, or [`SbtDrag::fitted_surrogate`]).
    pub fn new(
        rest: &RestShape,
        viscosity: f64,
        segments: Option<usize>,
        collocation: Collocation,
        surrogate: Rft,
    ) -> Result<Self, NonlinearError> {
        let a = rest.filament_radius();
        let shape = match rest.curve() {
            super::rest::RestCurve::Helix(h) => {
                crate::geometry::Shape::Helix { helix: *h, discretisation: CurveDiscretisation::Tangent }
            }
            super::rest::RestCurve::Straight { length, .. } => {
                crate::geometry::Shape::Straight { length: *length }
            }
        };
        let mut builder = SbtProblem::builder(shape, a, viscosity).collocation(collocation);
        if let Some(n) = segments {
            builder = builder.segments(n);
        }
        let rigid = builder.build()?;
        let n = rigid.segments();
        let rest_solver = if n > DENSE_MAX {
            let c = rest_centreline(rest, n);
            let p = SbtProblem::builder_from_centreline(c, a, viscosity).collocation(collocation).build()?;
            Some(SbtSolver::new(&p)?)
        } else {
            None
        };
        Ok(SbtDrag { viscosity, filament_radius: a, segments: n, collocation, surrogate, rest_solver })
    }

    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Resistance coefficients fitted (least squares over the segments) to the SBT force of
    /// the undeformed shape in `motion`: a better Jacobian stand-in than the slender-body RFT
    /// values for close coils.
    pub fn fitted_surrogate(
        rest: &RestShape,
        viscosity: f64,
        segments: usize,
        motion: Motion,
    ) -> Result<Rft, NonlinearError> {
        let a = rest.filament_radius();
        let c = rest_centreline(rest, segments);
        let p = SbtProblem::builder_from_centreline(c, a, viscosity).build()?;
        let solver = SbtSolver::new(&p)?;
        let segs = p.centreline().segments();
        let v: Vec<Vec3> = segs.iter().map(|s| motion.velocity(s.mid)).collect();
        let k = solver.solve_velocities(&v)?;
        let t: Vec<Vec3> = segs.iter().map(|s| s.tangent).collect();
        fit_local_drag(&t, &v, k.force_density())
    }
    /// Solves Q K = v on `c`.
    fn solve(&self, c: Centreline, v: &[Vec3]) -> Result<Vec<Vec3>, NonlinearError> {
        let p = SbtProblem::builder_from_centreline(c, self.filament_radius, self.viscosity)
            .collocation(self.collocation)
            .build()?;
        if let Some(pre) = &self.rest_solver
            && let Some(k) = gmres(&p, pre, v)?
        {
            return Ok(k);
        }
        Ok(SbtSolver::dense(&p)?.solve_velocities(v)?.force_density().to_vec())
    }
}

/// The local drag law K = -zeta_perp v_perp - zeta_par (t.v) t closest (least squares) to the
/// force densities `k` of points with tangents `t` moving at `v`: the Jacobian stand-in of a
/// nonlocal model (Eqs. 9-11 with fitted coefficients).
pub(crate) fn fit_local_drag(t: &[Vec3], v: &[Vec3], k: &[Vec3]) -> Result<Rft, NonlinearError> {
    use crate::numerics::vec3::{dot, scale, sub};
    // Normal equations in (zp, zl).
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((ti, vi), ki) in t.iter().zip(v).zip(k) {
        let par = scale(dot(*ti, *vi), *ti);
        let (p, q) = (scale(-1.0, sub(*vi, par)), scale(-1.0, par));
        a11 += dot(p, p);
        a12 += dot(p, q);
        a22 += dot(q, q);
        b1 += dot(p, *ki);
        b2 += dot(q, *ki);
    }
    let det = a11 * a22 - a12 * a12;
    let (zp, zl) = if det.abs() > 1e-12 * a11 * a22 {
        ((b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det)
    } else {
        // Only one direction of motion seen: one coefficient, ratio 2 as in Eqs. (10)-(11).
        let zp = (b1 + 0.5 * b2) / (a11 + a12 + 0.25 * a22).max(f64::MIN_POSITIVE);
        (zp, 0.5 * zp)
    };
    Rft::new(zp.max(1e-3 * zl.abs()).abs(), zl.abs().max(1e-3 * zp.abs()))
        .map_err(|_| NonlinearError::BadInput { name: "fitted zeta_perp", value: zp, reason: "not positive" })
}

/// The stand-in fitted to the nonlocal density `k` (per unit load, internal units) of `state`.
pub(crate) fn fitted_stand_in(
    nl: &NonlocalLoad,
    model: &Model,
    state: &State,
    k: &[Vec3],
) -> Result<Rft, NonlinearError> {
    let l = model.units.len;
    let mut t = Vec::with_capacity(k.len());
    let mut v = Vec::with_capacity(k.len());
    for y in &state.stages {
        t.push(rotation::rotate(rotation::normalized([y[3], y[4], y[5], y[6]]), [0.0, 0.0, 1.0]));
        v.push(nl.motion.velocity([y[0] * l, y[1] * l, y[2] * l]));
    }
    let kd = model.units.kdens;
    let ksi: Vec<Vec3> = k.iter().map(|x| x.map(|c| c * kd)).collect();
    fit_local_drag(&t, &v, &ksi)
}

/// Tangent segments through the rest shape (placed).
fn rest_centreline(rest: &RestShape, n: usize) -> Centreline {
    let r = *rest;
    Centreline::from_curve(
        rest.length(),
        n,
        CurveDiscretisation::Tangent,
        false,
        move |s| r.position(s),
        move |s| r.frame(s),
    )
}

impl NonlocalHydro for SbtDrag {
    fn force_density(
        &self,
        shape: &ShapeView<'_>,
        velocity: &dyn Fn(f64, Vec3) -> Vec3,
    ) -> Result<Vec<Vec3>, NonlinearError> {
        let c = Centreline::from_curve(
            shape.length(),
            self.segments,
            CurveDiscretisation::Tangent,
            false,
            |s| shape.position(s),
            |s| shape.frame(s),
        );
        let mids: Vec<f64> = c.segments().iter().map(|s| s.s_mid).collect();
        let v: Vec<Vec3> = c.segments().iter().map(|s| velocity(s.s_mid, s.mid)).collect();
        let k = self.solve(c, &v)?;
        // Interpolate material-frame components, nearly constant along a helix (lab
        // components turn with the coil and would need a much finer spline).
        let kb: Vec<Vec3> = mids.iter().zip(&k).map(|(&s, k)| shape.frame(s).to_frame(*k)).collect();
        let spline = CubicSpline::new(&mids, &kb);
        Ok(shape.node_arc_lengths().into_iter().map(|s| shape.frame(s).to_lab(spline.eval(s))).collect())
    }
    fn surrogate(&self) -> Rft {
        self.surrogate
    }
}

/// Natural cubic spline through vector values at increasing points (C2, so that the
/// collocation keeps its order on the interpolated slender-body force density); linear
/// beyond the end points.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    v: Vec<Vec3>,
    /// Second derivatives at the points.
    m: Vec<Vec3>,
}

impl CubicSpline {
    /// Spline through (x_i, v_i); x strictly increasing, at least 2 points.
    pub fn new(x: &[f64], v: &[Vec3]) -> Self {
        let n = x.len();
        let mut m = vec![[0.0; 3]; n];
        if n >= 3 {
            // Tridiagonal system for the interior second derivatives (Thomas algorithm).
            let mut diag = vec![0.0; n];
            let mut rhs = vec![[0.0; 3]; n];
            let mut sup = vec![0.0; n];
            for i in 1..n - 1 {
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                diag[i] = 2.0 * (h0 + h1);
                sup[i] = h1;
                for c in 0..3 {
                    rhs[i][c] = 6.0 * ((v[i + 1][c] - v[i][c]) / h1 - (v[i][c] - v[i - 1][c]) / h0);
                }
            }
            for i in 2..n - 1 {
                let w = (x[i] - x[i - 1]) / diag[i - 1];
                diag[i] -= w * sup[i - 1];
                for c in 0..3 {
                    rhs[i][c] -= w * rhs[i - 1][c];
                }
            }
            for i in (1..n - 1).rev() {
                for c in 0..3 {
                    let next = if i + 1 < n - 1 { m[i + 1][c] } else { 0.0 };
                    m[i][c] = (rhs[i][c] - sup[i] * next) / diag[i];
                }
            }
        }
        CubicSpline { x: x.to_vec(), v: v.to_vec(), m }
    }

    /// Value at s.
    pub fn eval(&self, s: f64) -> Vec3 {
        let (x, v, m) = (&self.x, &self.v, &self.m);
        let n = x.len();
        if n == 1 {
            return v[0];
        }
        let i = x.partition_point(|&p| p <= s).clamp(1, n - 1) - 1;
        let h = x[i + 1] - x[i];
        let mut out = [0.0; 3];
        if s < x[0] || s > x[n - 1] {
            // Linear extension with the end slope S'(x_0) or S'(x_n-1).
            for c in 0..3 {
                let d = (v[i + 1][c] - v[i][c]) / h;
                out[c] = if s < x[0] {
                    v[0][c] + (d - h * (2.0 * m[i][c] + m[i + 1][c]) / 6.0) * (s - x[0])
                } else {
                    v[n - 1][c] + (d + h * (m[i][c] + 2.0 * m[i + 1][c]) / 6.0) * (s - x[n - 1])
                };
            }
            return out;
        }
        let (a, b) = ((x[i + 1] - s) / h, (s - x[i]) / h);
        for c in 0..3 {
            out[c] = a * v[i][c]
                + b * v[i + 1][c]
                + ((a * a * a - a) * m[i][c] + (b * b * b - b) * m[i + 1][c]) * h * h / 6.0;
        }
        out
    }
}

/// Right-preconditioned flexible GMRES on the deformed collocation system, preconditioned by
/// the undeformed solver. None when it does not reach 1e-12 relative in 120 iterations.
fn gmres(p: &SbtProblem, pre: &SbtSolver, v: &[Vec3]) -> Result<Option<Vec<Vec3>>, NonlinearError> {
    let q = assemble_matrix(p.centreline(), p.filament_radius(), p.viscosity(), p.collocation(), p.kernel());
    let n = q.nrows();
    let matvec = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; n];
        for j in 0..n {
            let xj = x[j];
            if xj != 0.0 {
                for (yi, qi) in y.iter_mut().zip(q.col(j).iter()) {
                    *yi += qi * xj;
                }
            }
        }
        y
    };
    let precond = |r: &[f64]| -> Result<Vec<f64>, NonlinearError> {
        let vv: Vec<Vec3> = r.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let k = pre.solve_velocities(&vv)?;
        Ok(k.force_density().iter().flat_map(|k| k.iter().copied()).collect())
    };
    let b: Vec<f64> = v.iter().flat_map(|x| x.iter().copied()).collect();
    let bnorm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    if bnorm == 0.0 {
        return Ok(Some(vec![[0.0; 3]; v.len()]));
    }
    let m = 60;
    let mut x = vec![0.0; n];
    for _restart in 0..2 {
        let ax = matvec(&x);
        let r: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        let beta = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if beta <= 1e-12 * bnorm {
            break;
        }
        let mut vs: Vec<Vec<f64>> = vec![r.iter().map(|x| x / beta).collect()];
        let mut zs: Vec<Vec<f64>> = Vec::new();
        let mut hm = vec![vec![0.0; m]; m + 1];
        let (mut cs, mut sn) = (vec![0.0; m], vec![0.0; m]);
        let mut gv = vec![0.0; m + 1];
        gv[0] = beta;
        let mut k_used = 0;
        for k in 0..m {
            let z = precond(&vs[k])?;
            let mut w = matvec(&z);
            zs.push(z);
            for i in 0..=k {
                let hik = w.iter().zip(&vs[i]).map(|(a, b)| a * b).sum::<f64>();
                hm[i][k] = hik;
                for (wj, vj) in w.iter_mut().zip(&vs[i]) {
                    *wj -= hik * vj;
                }
            }
            let hn = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            hm[k + 1][k] = hn;
            for i in 0..k {
                let t = cs[i] * hm[i][k] + sn[i] * hm[i + 1][k];
                hm[i + 1][k] = -sn[i] * hm[i][k] + cs[i] * hm[i + 1][k];
                hm[i][k] = t;
            }
            let d = hm[k][k].hypot(hm[k + 1][k]);
            cs[k] = hm[k][k] / d;
            sn[k] = hm[k + 1][k] / d;
            hm[k][k] = d;
            hm[k + 1][k] = 0.0;
            gv[k + 1] = -sn[k] * gv[k];
            gv[k] *= cs[k];
            k_used = k + 1;
            if gv[k + 1].abs() <= 1e-12 * bnorm || hn == 0.0 {
                break;
            }
            vs.push(w.iter().map(|x| x / hn).collect());
        }
        // Back substitution.
        let mut yk = vec![0.0; k_used];
        for i in (0..k_used).rev() {
            let mut s = gv[i];
            for j in i + 1..k_used {
                s -= hm[i][j] * yk[j];
            }
            yk[i] = s / hm[i][i];
        }
        for (j, z) in zs.iter().enumerate().take(k_used) {
            for (xi, zi) in x.iter_mut().zip(z) {
                *xi += yk[j] * zi;
            }
        }
    }
    let ax = matvec(&x);
    let res = b.iter().zip(&ax).map(|(b, a)| (b - a) * (b - a)).sum::<f64>().sqrt();
    if res.is_nan() || res > 1e-10 * bnorm {
        return Ok(None);
    }
    Ok(Some(x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_is_exact_for_lines_and_accurate_for_smooth_data() {
        let x: Vec<f64> = (0..40).map(|i| 0.5 + i as f64).collect();
        let line: Vec<Vec3> = x.iter().map(|&t| [2.0 * t - 1.0, -t, 3.0]).collect();
        let sp = CubicSpline::new(&x, &line);
        for s in [0.0, 0.7, 13.3, 39.5, 40.0] {
            let v = sp.eval(s);
            assert!((v[0] - (2.0 * s - 1.0)).abs() < 1e-12 && (v[1] + s).abs() < 1e-12, "{s}: {v:?}");
        }
        let f = |t: f64| (0.2 * t).sin();
        let vals: Vec<Vec3> = x.iter().map(|&t| [f(t), 0.0, 0.0]).collect();
        let sp = CubicSpline::new(&x, &vals);
        // Interior: O(h^4) (h = 1, wavenumber 0.2).
        for s in [10.25, 20.6, 30.1] {
            assert!((sp.eval(s)[0] - f(s)).abs() < 2e-4, "{s}");
        }
    }
}
