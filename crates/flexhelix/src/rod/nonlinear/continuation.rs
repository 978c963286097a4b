//! Pseudo-arclength continuation of the equilibrium branch in the load parameter, with fold
//! and bifurcation detection and a stability index.
//!
//! The branch (x(sigma), lambda(sigma)) is followed with the tangent predictor and the
//! corrector on <t, (x, lambda) - (x0, lambda0)> = ds (x the panel-end unknowns, weighted
//! 1/(P+1); lambda weighted 1/to^2), so it passes folds. Test functions:
//! - fold: the lambda component of the tangent changes sign;
//! - bifurcation: the number of negative real eigenvalues of the 6 x 6 shooting matrix
//!   d(F(L) - F_end, M(L) - M_end)/d(F(0), M(0)) changes (the Jacobian is singular there; the
//!   change is the number of eigenvalues crossing zero, so the double eigenvalue of the
//!   isotropic Euler column is seen, which a determinant sign would miss) without a fold.
//!
//! Both are located by regula falsi (fold: on the tangent component) or bisection (bifurcation:
//! on the count) in the arclength of the bracketing step, to a relative load tolerance.
//!
//! Stability index: 0 on the unloaded rest state (stable); +1 (-1) at a fold approached with
//! |lambda| increasing (decreasing), +m (-m) at a bifurcation of multiplicity m crossed with
//! |lambda| increasing (decreasing) - exchange of stability along the followed branch, exact for
//! conservative loads whose eigenvalues cross in the generic direction. For non-conservative
//! loads (drag, dead couples) it only counts critical points: it is not an energy criterion
//! (a flutter instability, complex eigenvalues crossing, is not detected).

use super::NonlinearError;
use super::collocation::{Correction, Linearisation, Mesh, State};
use super::loads::{LineOfAction, Scaling};
use super::rest::RestShape;
use super::solution::{NonlinearSolution, NonlinearWarning, SolverStats};
use super::solver::{Arclength, Converged, LoadSet, NonlinearRod, Setup, flatten, inner};
use crate::numerics::vec3::{Vec3, dot, sub};

/// Settings of [`NonlinearRod::continuation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Steps the branch would take if it were straight (sets the first arclength step).
    pub steps: usize,
    /// Give up (with an error) after this many accepted points.
    pub max_points: usize,
    /// Locate folds and bifurcations (else they are reported at the bracketing point).
    pub locate: bool,
    /// Relative load tolerance of the located critical points.
    pub locate_tolerance: f64,
    /// Largest arclength step as a multiple of the first (1: about `steps` equal steps).
    pub max_step_growth: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            steps: 100,
            max_points: 2000,
            locate: true,
            locate_tolerance: 1e-8,
            max_step_growth: 10.0,
        }
    }
}

/// One point of the branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    pub lambda: f64,
    /// z.(r(L) - r0(L)).
    pub dz: f64,
    pub tip_position: Vec3,
    pub tip_rotation_angle: f64,
    /// The linear theory's dz at this load, when all loads scale alike (else None).
    pub linear_dz: Option<f64>,
    /// Stability index 0 (see the module documentation).
    pub stable: bool,
    pub index: usize,
    pub newton_iterations: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CriticalKind {
    /// The load passes an extremum (limit point).
    Fold,
    /// The Jacobian is singular with `multiplicity` eigenvalues crossing zero, without a fold.
    Bifurcation { multiplicity: usize },
}

/// A located fold or bifurcation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    pub kind: CriticalKind,
    pub lambda: f64,
    pub dz: f64,
    pub tip_position: Vec3,
}

/// The followed branch.
#[derive(Debug, Clone)]
pub struct Branch {
    pub points: Vec<BranchPoint>,
    pub folds: Vec<CriticalPoint>,
    pub bifurcations: Vec<CriticalPoint>,
    /// Whether the branch reached the target load (it can turn back at a fold).
    pub reached_target: bool,
    /// Whether every load is conservative, so that the stability index is energetic.
    pub conservative: bool,
    pub newton_iterations: usize,
    pub warnings: Vec<NonlinearWarning>,
    /// The equilibrium at the last point.
    pub last: NonlinearSolution,
}

/// A converged point with its tangent.
#[derive(Clone)]
struct Point {
    state: State,
    tx: Vec<f64>,
    tl: f64,
    count: usize,
}

struct Run<'a> {
    rod: &'a NonlinearRod,
    setup: &'a Setup,
    mesh: &'a Mesh,
    wx: f64,
    wl: f64,
    iterations: usize,
}

impl Run<'_> {
    /// Unit tangent at a converged linearisation, oriented along `prev` (or towards +lambda
    /// times `dir` when there is none).
    fn tangent(&self, lin: &Linearisation, prev: Option<(&[f64], f64)>, dir: f64) -> (Vec<f64>, f64) {
        let b = lin.solve().b;
        let n = inner(self.wx, self.wl, &b, 1.0, &b, 1.0).sqrt();
        let (mut tx, mut tl): (Vec<f64>, f64) = (b.iter().map(|v| v / n).collect(), 1.0 / n);
        let sign = match prev {
            Some((px, pl)) => inner(self.wx, self.wl, &tx, tl, px, pl),
            None => dir,
        };
        if sign < 0.0 {
            tx.iter_mut().for_each(|v| *v = -*v);
            tl = -tl;
        }
        (tx, tl)
    }

    /// Predictor and corrector from `base` by arclength `ds`.
    fn step(&mut self, base: &Point, base_lin: &Linearisation, ds: f64) -> Option<(State, Converged)> {
        let mut trial = base.state.clone();
        let pred = Correction { a: base.tx.iter().map(|v| v * ds).collect(), b: vec![0.0; base.tx.len()] };
        base_lin.apply(self.mesh, &mut trial, &pred, ds * base.tl);
        let x0 = flatten(&base.state);
        let arc = Arclength {
            tx: &base.tx,
            tl: base.tl,
            x0: &x0,
            l0: base.state.lambda,
            ds,
            wx: self.wx,
            wl: self.wl,
        };
        // Chord iterations with the base point's factorisations, then one Newton step with a
        // fresh Jacobian at the converged point (its tangent and shooting matrix are needed).
        let jacobian = Some(base_lin.clone());
        match self.rod.newton_with(self.setup, self.mesh, &mut trial, Some(&arc), &[], jacobian, true) {
            Ok(c) => {
                self.iterations += c.iterations;
                Some((trial, c))
            }
            Err(f) => {
                self.iterations += f.iterations;
                None
            }
        }
    }

    fn point(&self, state: State, lin: &Linearisation, prev: &Point) -> Result<Point, NonlinearError> {
        let (tx, tl) = self.tangent(lin, Some((&prev.tx, prev.tl)), 1.0);
        let (count, _) = lin.shooting_count()?;
        Ok(Point { state, tx, tl, count })
    }
}

impl NonlinearRod {
    /// Follows the equilibrium branch from the rest state (lambda = 0) to lambda = `to` by
    /// pseudo-arclength continuation, detecting and locating folds and bifurcations.
    pub fn continuation(
        &self,
        rest: &RestShape,
        loads: &LoadSet,
        to: f64,
        options: ContinuationOptions,
    ) -> Result<Branch, NonlinearError> {
        if !(to.is_finite() && to != 0.0) {
            return Err(NonlinearError::BadInput {
                name: "continuation target",
                value: to,
                reason: "must be finite and nonzero",
            });
        }
        if options.steps == 0 || options.max_points < options.steps {
            return Err(NonlinearError::BadInput {
                name: "continuation steps",
                value: options.steps as f64,
                reason: "need 1 <= steps <= max_points",
            });
        }
        let setup = self.setup(rest, loads);
        let mesh = self.initial_mesh(&setup)?;
        let mut state = State::rest(&setup.model, &mesh);
        let conv0 =
            self.newton(&setup, &mesh, &mut state, None, &[]).map_err(|f| NonlinearError::NoConvergence {
                target: to,
                reached: 0.0,
                step: 0.0,
                residual: f.residual,
                iterations: f.iterations,
            })?;
        let dir = to.signum();
        let mut run = Run {
            rod: self,
            setup: &setup,
            mesh: &mesh,
            wx: 1.0 / (mesh.panels + 1) as f64,
            wl: 1.0 / (to * to),
            iterations: conv0.iterations,
        };
        let (tx, tl) = run.tangent(&conv0.lin, None, dir);
        let (count, _) = conv0.lin.shooting_count()?;
        let mut cur = Point { state, tx, tl, count };
        let mut cur_lin = conv0.lin;
        let mut cur_knl = conv0.k_nonlocal;
        let linear_unit = self.linear_unit_dz(rest, loads)?;
        let linear_dz = |lam: f64| linear_unit.map(|(scaling, dz1)| scaling.factor(lam).0 * dz1);
        let ds0 = (to / tl).abs() / options.steps as f64;
        let (ds_max, ds_min) = (options.max_step_growth.max(1.0) * ds0, 1e-7 * ds0);
        let mut ds = ds0;
        let mut index = 0usize;
        let mut points = vec![self.branch_point(&setup, &mesh, &cur.state, linear_dz(0.0), 0, 0)];
        let mut folds = Vec::new();
        let mut bifurcations = Vec::new();
        let mut warnings = Vec::new();
        let mut reached = false;
        let mut max_turning = cur_lin.turning;
        while points.len() < options.max_points {
            let Some((state, conv)) = run.step(&cur, &cur_lin, ds) else {
                ds *= 0.5;
                if ds < ds_min {
                    return Err(NonlinearError::ContinuationFailed {
                        target: to,
                        reached: cur.state.lambda,
                        points: points.len(),
                        step: ds,
                    });
                }
                continue;
            };
            let its = conv.iterations;
            let factorisations = conv.factorisations;
            let next = run.point(state, &conv.lin, &cur)?;
            max_turning = max_turning.max(conv.lin.turning);
            let increasing = cur.tl * dir > 0.0;
            let fold = cur.tl.signum() != next.tl.signum();
            let crossed = next.count.abs_diff(cur.count);
            if fold || crossed > 0 {
                let (kind, lam_state) = if fold {
                    (CriticalKind::Fold, self.locate_fold(&mut run, &cur, &cur_lin, ds, &next, &options))
                } else {
                    let m = crossed;
                    (
                        CriticalKind::Bifurcation { multiplicity: m },
                        self.locate_bifurcation(&mut run, &cur, &cur_lin, ds, &next, &options),
                    )
                };
                let p = match &lam_state {
                    Some(s) => s.clone(),
                    None => next.state.clone(),
                };
                let bp = self.branch_point(&setup, &mesh, &p, None, 0, 0);
                let cp = CriticalPoint { kind, lambda: bp.lambda, dz: bp.dz, tip_position: bp.tip_position };
                let m = match kind {
                    CriticalKind::Fold => 1,
                    CriticalKind::Bifurcation { multiplicity } => multiplicity,
                };
                index = if increasing { index + m } else { index.saturating_sub(m) };
                match kind {
                    CriticalKind::Fold => folds.push(cp),
                    CriticalKind::Bifurcation { .. } => bifurcations.push(cp),
                }
            }
            // Past the target: land on it exactly.
            let past = (next.state.lambda - to) * dir >= 0.0;
            if past {
                let (lo, hi) = (cur.state.lambda, next.state.lambda);
                let f = (to - lo) / (hi - lo);
                let mut end = cur.state.clone();
                for (e, (a, b)) in end.joints.iter_mut().zip(cur.state.joints.iter().zip(&next.state.joints))
                {
                    for c in 0..e.len() {
                        e[c] = a[c] + f * (b[c] - a[c]);
                    }
                }
                for (e, (a, b)) in end.stages.iter_mut().zip(cur.state.stages.iter().zip(&next.state.stages))
                {
                    for c in 0..e.len() {
                        e[c] = a[c] + f * (b[c] - a[c]);
                    }
                }
                end.lambda = to;
                let jacobian = Some(conv.lin.clone());
                match self.newton_with(&setup, &mesh, &mut end, None, &[], jacobian, true) {
                    Ok(c) => {
                        run.iterations += c.iterations;
                        points.push(self.branch_point(
                            &setup,
                            &mesh,
                            &end,
                            linear_dz(to),
                            index,
                            c.iterations,
                        ));
                        cur.state = end;
                        cur_lin = c.lin;
                        cur_knl = c.k_nonlocal;
                        reached = true;
                        break;
                    }
                    Err(_) => {
                        // Keep the overshooting point instead; the branch is still right.
                        points.push(self.branch_point(
                            &setup,
                            &mesh,
                            &next.state,
                            linear_dz(next.state.lambda),
                            index,
                            its,
                        ));
                        cur = next;
                        cur_lin = conv.lin;
                        cur_knl = conv.k_nonlocal;
                        reached = true;
                        break;
                    }
                }
            }
            points.push(self.branch_point(
                &setup,
                &mesh,
                &next.state,
                linear_dz(next.state.lambda),
                index,
                its,
            ));
            // Turned back through zero load: the target is beyond a fold.
            let back = next.state.lambda * dir < 0.0;
            cur = next;
            cur_lin = conv.lin;
            cur_knl = conv.k_nonlocal;
            if back {
                break;
            }
            // Easy: the chord iterations converged (the one factorisation is the final step's).
            ds = if its <= 3 || (factorisations <= 1 && its <= 6) {
                (ds * 1.6).min(ds_max)
            } else if factorisations >= 3 || its >= 10 {
                ds * 0.6
            } else {
                ds
            };
        }
        if !reached && points.len() >= options.max_points {
            return Err(NonlinearError::ContinuationFailed {
                target: to,
                reached: cur.state.lambda,
                points: points.len(),
                step: ds,
            });
        }
        if max_turning > 1.25 * self.discretisation().max_turning {
            warnings.push(NonlinearWarning::CoarseDiscretisation {
                turning: max_turning,
                max_turning: self.discretisation().max_turning,
            });
        }
        let stats = SolverStats {
            newton_iterations: run.iterations,
            continuation_steps: points.len() - 1,
            residual: cur_lin.residual,
            panels: mesh.panels,
            stages: mesh.stages(),
            turning: cur_lin.turning,
            remeshes: 0,
        };
        let last =
            NonlinearSolution::new(self, setup.clone(), mesh.clone(), cur.state, cur_knl, stats, Vec::new());
        let e = &loads.end;
        let conservative =
            loads.is_conservative() && e.couple == [0.0; 3] && matches!(e.line_of_action, LineOfAction::Tip);
        Ok(Branch {
            points,
            folds,
            bifurcations,
            reached_target: reached,
            conservative,
            newton_iterations: run.iterations,
            warnings,
            last,
        })
    }

    /// (scaling, dz of the linear theory at lambda = 1) when every load scales alike.
    fn linear_unit_dz(
        &self,
        rest: &RestShape,
        loads: &LoadSet,
    ) -> Result<Option<(Scaling, f64)>, NonlinearError> {
        // Loads do not expose their scaling: probe it from two load values.
        let d1 = dot(rest.axis(), self.linear_tip_displacement(rest, loads, 1.0)?);
        let d2 = dot(rest.axis(), self.linear_tip_displacement(rest, loads, 2.0)?);
        let scaling = if (d2 - 2.0 * d1).abs() <= 1e-9 * d2.abs().max(1e-300) {
            Scaling::Linear
        } else if (d2 - 4.0 * d1).abs() <= 1e-9 * d2.abs().max(1e-300) {
            Scaling::Quadratic
        } else {
            return Ok(None);
        };
        Ok(Some((scaling, d1)))
    }

    fn branch_point(
        &self,
        setup: &Setup,
        mesh: &Mesh,
        state: &State,
        linear_dz: Option<f64>,
        index: usize,
        its: usize,
    ) -> BranchPoint {
        let m = &setup.model;
        let p = mesh.panels;
        let y = state.joints[p];
        let l = m.rest.length();
        let tip = [y[0] * m.units.len, y[1] * m.units.len, y[2] * m.units.len];
        let q = super::rotation::normalized([y[3], y[4], y[5], y[6]]);
        let rel = super::rotation::mul(q, super::rotation::conj(m.rest.quaternion(l)));
        BranchPoint {
            lambda: state.lambda,
            dz: dot(m.rest.axis(), sub(tip, m.rest.position(l))),
            tip_position: tip,
            tip_rotation_angle: super::rotation::angle(rel),
            linear_dz,
            stable: index == 0,
            index,
            newton_iterations: its,
        }
    }

    /// Regula falsi (Illinois) on the tangent's lambda component over the bracketing step.
    fn locate_fold(
        &self,
        run: &mut Run<'_>,
        base: &Point,
        base_lin: &Linearisation,
        ds: f64,
        next: &Point,
        o: &ContinuationOptions,
    ) -> Option<State> {
        if !o.locate {
            return None;
        }
        let (mut a, mut fa) = (0.0, base.tl);
        let (mut b, mut fb) = (ds, next.tl);
        let mut best: Option<State> = None;
        let mut side = 0;
        for _ in 0..60 {
            let c = (a * fb - b * fa) / (fb - fa);
            let c = if c.is_finite() && c > a && c < b { c } else { 0.5 * (a + b) };
            let (st, conv) = run.step(base, base_lin, c)?;
            let (_, tl) = run.tangent(&conv.lin, Some((&base.tx, base.tl)), 1.0);
            let lam = st.lambda;
            best = Some(st);
            if (b - a) * base.tl.abs() <= o.locate_tolerance * lam.abs().max(1e-300) || tl == 0.0 {
                break;
            }
            if tl.signum() == fa.signum() {
                a = c;
                fa = tl;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                b = c;
                fb = tl;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        best
    }

    /// Bisection on the eigenvalue count over the bracketing step.
    fn locate_bifurcation(
        &self,
        run: &mut Run<'_>,
        base: &Point,
        base_lin: &Linearisation,
        ds: f64,
        next: &Point,
        o: &ContinuationOptions,
    ) -> Option<State> {
        if !o.locate {
            return None;
        }
        let (mut a, mut b) = (0.0, ds);
        let (mut la, mut lb) = (base.state.lambda, next.state.lambda);
        let mut best = None;
        for _ in 0..100 {
            if (lb - la).abs() <= o.locate_tolerance * la.abs().max(lb.abs()).max(1e-300) {
                break;
            }
            let c = 0.5 * (a + b);
            let (st, conv) = run.step(base, base_lin, c)?;
            let count = conv.lin.shooting_count().ok()?.0;
            if count == base.count {
                a = c;
                la = st.lambda;
            } else {
                b = c;
                lb = st.lambda;
            }
            best = Some(st);
        }
        // Report the midpoint load on the branch.
        let mid = 0.5 * (a + b);
        match run.step(base, base_lin, mid) {
            Some((st, _)) => Some(st),
            None => best,
        }
    }
}
