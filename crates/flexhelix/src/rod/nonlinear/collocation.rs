//! Gauss-Legendre collocation of the boundary-value problem on P equal panels and the Newton
//! linearisation, condensed panel by panel.
//!
//! On panel k (start y_k, stages Y_i at s_k + c_i h, end y_k+1):
//!
//! ```text
//! G_i = Y_i - y_k - h Sum_j a_ij f(Y_j) = 0,    H = y_k+1 - y_k - h Sum_j b_j f(Y_j) = 0,
//! r(0) = r0(0), q(0) = q0(0),                   F(L) = F_end, M(L) = M_end(r(L)).
//! ```
//!
//! Linearised, the stage corrections are dY = Z dy_k + z_G + z_lambda dlambda (one
//! factorisation of the 13s x 13s stage matrix per panel, by its block structure: `stage`) and
//! the panel maps dy_k+1 = Phi_k dy_k + c_k + c_lambda dlambda, with Phi = I + Sum_i d_i (Z_i - I),
//! d = A^-T b. The maps and the end
//! conditions form a banded system of 13 (P + 1) unknowns, solved by banded LU with partial
//! pivoting (stable for the exponential modes of a tensed rod, unlike single shooting).
//! det(Jacobian) = det(banded) Prod_k det(stage matrix_k).

use super::NonlinearError;
use super::gauss::{Tableau, basis};
use super::linalg::{Banded, dense_lu, dense_solve};
use super::loads::LocalLoad;
use super::rotation;
use super::stage::StageLu;
use super::system::{Jac, Model, NY, Y};
use crate::numerics::vec3::{Vec3, norm};
use rayon::prelude::*;

/// Sub- and super-diagonals of the condensed system.
const KL: usize = 19;
const KU: usize = 18;

/// How finely the rod is discretised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    /// Gauss points per panel s (order 2s at panel ends, s + 1 between).
    pub stages: usize,
    /// Largest allowed h nu, where nu = |Omega| + sqrt(|F|/A) + (|K|/A)^(1/3) + sqrt(|N|/A) is the
    /// local rate of the solution (its turning per length); sets the number of panels.
    pub max_turning: f64,
    pub min_panels: usize,
    pub max_panels: usize,
}

impl Default for Discretisation {
    /// 6 Gauss points, h nu <= 0.5: measured relative error about 1e-12 (docs/nonlinear.md).
    fn default() -> Self {
        Discretisation { stages: 6, max_turning: 1.5, min_panels: 4, max_panels: 20_000 }
    }
}

impl Discretisation {
    /// Exactly `panels` panels of `stages` points, whatever the deformation (convergence
    /// studies; the solution warns when the mesh is coarser than `max_turning` = 0.5 asks).
    pub fn fixed(panels: usize, stages: usize) -> Self {
        Discretisation { stages, max_turning: 1.5, min_panels: panels, max_panels: panels }
    }

    pub(crate) fn check(&self) -> Result<(), NonlinearError> {
        if !(1..=12).contains(&self.stages) {
            return Err(NonlinearError::BadDiscretisation {
                name: "stages",
                value: self.stages as f64,
                allowed: "1..=12",
            });
        }
        if !(self.max_turning.is_finite() && self.max_turning > 0.0 && self.max_turning <= 2.0) {
            return Err(NonlinearError::BadDiscretisation {
                name: "max_turning",
                value: self.max_turning,
                allowed: "(0, 2]",
            });
        }
        if self.min_panels == 0 || self.min_panels > self.max_panels {
            return Err(NonlinearError::BadDiscretisation {
                name: "min_panels",
                value: self.min_panels as f64,
                allowed: "1..=max_panels",
            });
        }
        Ok(())
    }
}

/// P equal panels with the collocation tableau.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    pub panels: usize,
    /// Panel length in internal units.
    pub h: f64,
    pub tab: Tableau,
    /// d = A^-T b.
    pub d: Vec<f64>,
}

impl Mesh {
    pub fn new(panels: usize, length: f64, stages: usize) -> Self {
        let tab = Tableau::gauss(stages);
        let s = stages;
        // Solve A^T d = b.
        let mut at = vec![0.0; s * s];
        for i in 0..s {
            for j in 0..s {
                at[i * s + j] = tab.a[j][i];
            }
        }
        let mut piv = vec![0; s];
        let mut d = tab.b.clone();
        dense_lu(&mut at, s, &mut piv).expect("the Gauss matrix A is invertible");
        dense_solve(&at, s, &piv, &mut d, 1);
        Mesh { panels, h: length / panels as f64, tab, d }
    }
    pub fn stages(&self) -> usize {
        self.tab.stages()
    }
    /// Internal arc length of stage i of panel k.
    pub fn stage_s(&self, k: usize, i: usize) -> f64 {
        (k as f64 + self.tab.c[i]) * self.h
    }
    pub fn joint_s(&self, k: usize) -> f64 {
        k as f64 * self.h
    }
    /// Internal arc lengths of all stage nodes, panel by panel.
    pub fn nodes(&self) -> Vec<f64> {
        (0..self.panels)
            .flat_map(|k| (0..self.stages()).map(move |i| (k, i)))
            .map(|(k, i)| self.stage_s(k, i))
            .collect()
    }
    /// Positions in [0, 1] of a panel's start, stages and end (the interpolation nodes).
    pub fn panel_nodes(&self) -> Vec<f64> {
        let mut t = Vec::with_capacity(self.stages() + 2);
        t.push(0.0);
        t.extend(&self.tab.c);
        t.push(1.0);
        t
    }
    /// Number of unknowns of the condensed system.
    pub fn condensed_len(&self) -> usize {
        NY * (self.panels + 1)
    }
}

/// The unknowns: joint and stage states (internal units) and the load parameter.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct State {
    pub joints: Vec<Y>,
    /// Stage i of panel k at index k s + i.
    pub stages: Vec<Y>,
    pub lambda: f64,
}

impl State {
    /// The unloaded rest state on `mesh`.
    pub fn rest(model: &Model, mesh: &Mesh) -> Self {
        let at = |s: f64| -> Y {
            let p = model.rest.position(s * model.units.len);
            let q = model.rest.quaternion(s * model.units.len);
            let l = model.units.len;
            [p[0] / l, p[1] / l, p[2] / l, q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        };
        let joints = (0..=mesh.panels).map(|k| at(mesh.joint_s(k))).collect();
        let stages = mesh.nodes().into_iter().map(at).collect();
        State { joints, stages, lambda: 0.0 }
    }

    /// Values at the s + 2 points of panel k (start, stages, end), at `Mesh::panel_nodes`.
    pub(crate) fn panel_points(&self, mesh: &Mesh, k: usize) -> Vec<&Y> {
        let s = mesh.stages();
        let mut v = Vec::with_capacity(s + 2);
        v.push(&self.joints[k]);
        v.extend(&self.stages[k * s..(k + 1) * s]);
        v.push(&self.joints[k + 1]);
        v
    }

    /// The state at internal arc length s by the degree s + 1 interpolant through the panel's
    /// start, stages and end.
    pub fn interpolate(&self, mesh: &Mesh, s: f64) -> Y {
        let x = (s / mesh.h).clamp(0.0, mesh.panels as f64);
        let k = (x.floor() as usize).min(mesh.panels - 1);
        let tau = x - k as f64;
        let v = self.panel_points(mesh, k);
        let l = basis(&mesh.panel_nodes(), tau);
        let mut y = [0.0; NY];
        for (w, yy) in l.iter().zip(v) {
            for c in 0..NY {
                y[c] += w * yy[c];
            }
        }
        y
    }

    /// This state carried over to another mesh by interpolation.
    pub fn remeshed(&self, from: &Mesh, to: &Mesh) -> State {
        let joints = (0..=to.panels).map(|k| self.interpolate(from, to.joint_s(k))).collect();
        let stages = to.nodes().into_iter().map(|s| self.interpolate(from, s)).collect();
        State { joints, stages, lambda: self.lambda }
    }
}

/// One panel's condensed linearisation.
#[derive(Debug, Clone)]
struct PanelLin {
    /// M^-1 [E | -G | h (A x I) f_lambda] in the reduced form of `StageLu::reduce`, (13 s) x 15
    /// row-major.
    x: Vec<f64>,
    /// The factored stage matrix (for the chord residual update; shared by clones).
    lu: std::sync::Arc<StageLu>,
    phi: Jac,
    c: Y,
    clam: Y,
    sign: f64,
    /// max |G|, |H|.
    residual: f64,
    /// Largest local rate nu at the stages (internal units).
    rate: f64,
}

/// The linearised system at one state.
#[derive(Debug, Clone)]
pub(crate) struct Linearisation {
    panels: Vec<PanelLin>,
    band: Banded,
    /// Right-hand side of the Newton step (-R condensed) and the lambda column (-R_lambda).
    rhs: Vec<f64>,
    rhs_lambda: Vec<f64>,
    /// dM(L)/dr(L), internal units.
    end_dm: [[f64; 3]; 3],
    /// max |residual| (internal units).
    pub residual: f64,
    /// Sign of det of the full collocation Jacobian.
    #[cfg_attr(not(test), allow(dead_code))]
    pub det_sign: f64,
    /// Largest h nu over the mesh.
    pub turning: f64,
}

/// A Newton correction of the joint unknowns for a given dlambda.
#[derive(Debug, Clone)]
pub(crate) struct Correction {
    /// Solution for dlambda = 0 (a) and per unit dlambda (b): dy = a + b dlambda.
    pub a: Vec<f64>,
    pub b: Vec<f64>,
}

/// Inputs of one linearisation besides the model and the state.
pub(crate) struct Extra<'a> {
    /// Nonlocal force density per unit g(lambda) at every stage node (internal units).
    pub k_nonlocal: Option<&'a [Vec3]>,
    /// Additional local loads (velocity-dependent drag of an implicit time step).
    pub loads: &'a [&'a dyn LocalLoad],
    /// Jacobian of the unloaded rod (lambda = 0) with the residual at the state's lambda: the
    /// linear theory's step.
    pub jacobian_at_zero_load: bool,
}

impl Linearisation {
    /// Residual, Jacobian and its condensed factorisation at `state`.
    pub fn new(model: &Model, mesh: &Mesh, state: &State, extra: &Extra<'_>) -> Result<Self, NonlinearError> {
        let panels: Vec<PanelLin> = (0..mesh.panels)
            .into_par_iter()
            .map(|k| panel(model, mesh, state, k, extra))
            .collect::<Result<_, _>>()?;
        let n = mesh.condensed_len();
        let p = mesh.panels;
        let mut band = Banded::zeros(n, KL, KU);
        let mut rhs = vec![0.0; n];
        let mut rhs_lambda = vec![0.0; n];
        // Clamp: r(0), q(0).
        let y0 = &state.joints[0];
        let l = model.units.len;
        let r0 = model.rest.position(0.0);
        let q0 = model.rest.quaternion(0.0);
        for i in 0..3 {
            band.set(i, i, 1.0);
            rhs[i] = -(y0[i] - r0[i] / l);
        }
        for i in 0..4 {
            band.set(3 + i, 3 + i, 1.0);
            rhs[3 + i] = -(y0[3 + i] - q0[i]);
        }
        let mut residual = rhs[..7].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut det_sign = 1.0;
        let mut rate = 0.0f64;
        for (k, pl) in panels.iter().enumerate() {
            let row = 7 + NY * k;
            for a in 0..NY {
                for c in 0..NY {
                    band.set(row + a, NY * k + c, -pl.phi[a][c]);
                }
                band.set(row + a, NY * (k + 1) + a, 1.0);
                rhs[row + a] = pl.c[a];
                rhs_lambda[row + a] = pl.clam[a];
            }
            residual = residual.max(pl.residual);
            det_sign *= pl.sign;
            rate = rate.max(pl.rate);
        }
        // Free end: F(L) = F_end, M(L) = M_end(r(L)).
        let yl = &state.joints[p];
        let (val, dl, dm) = model.end(state.lambda, [yl[0], yl[1], yl[2]]);
        let row = 7 + NY * p;
        for i in 0..6 {
            band.set(row + i, NY * p + 7 + i, 1.0);
            rhs[row + i] = -(yl[7 + i] - val[i]);
            rhs_lambda[row + i] = dl[i];
            residual = residual.max(rhs[row + i].abs());
        }
        for i in 0..3 {
            for j in 0..3 {
                band.set(row + 3 + i, NY * p + j, -dm[i][j]);
            }
        }
        let sign = band.factor().ok_or(NonlinearError::SingularJacobian { lambda: state.lambda })?;
        det_sign *= sign;
        Ok(Linearisation {
            panels,
            band,
            rhs,
            rhs_lambda,
            end_dm: dm,
            residual,
            det_sign,
            turning: rate * mesh.h,
        })
    }

    /// Chord (simplified) Newton: the residual at a new `state` of the same mesh, keeping the
    /// Jacobian and its factorisations (stage LUs, panel maps, banded LU) of the state this
    /// linearisation was made at. One stage back-substitution per panel instead of the stage
    /// LU and 15 solves; `solve` then gives the chord correction.
    pub fn refresh(
        &mut self,
        model: &Model,
        mesh: &Mesh,
        state: &State,
        extra: &Extra<'_>,
    ) -> Result<(), NonlinearError> {
        self.panels
            .par_iter_mut()
            .enumerate()
            .try_for_each(|(k, pl)| refresh_panel(model, mesh, state, k, extra, pl))?;
        let p = mesh.panels;
        let y0 = &state.joints[0];
        let l = model.units.len;
        let r0 = model.rest.position(0.0);
        let q0 = model.rest.quaternion(0.0);
        for i in 0..3 {
            self.rhs[i] = -(y0[i] - r0[i] / l);
        }
        for i in 0..4 {
            self.rhs[3 + i] = -(y0[3 + i] - q0[i]);
        }
        let mut residual = self.rhs[..7].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut rate = 0.0f64;
        for (k, pl) in self.panels.iter().enumerate() {
            let row = 7 + NY * k;
            self.rhs[row..row + NY].copy_from_slice(&pl.c);
            residual = residual.max(pl.residual);
            rate = rate.max(pl.rate);
        }
        let yl = &state.joints[p];
        let (val, dl, _) = model.end(state.lambda, [yl[0], yl[1], yl[2]]);
        let row = 7 + NY * p;
        for i in 0..6 {
            self.rhs[row + i] = -(yl[7 + i] - val[i]);
            self.rhs_lambda[row + i] = dl[i];
            residual = residual.max(self.rhs[row + i].abs());
        }
        self.residual = residual;
        self.turning = rate * mesh.h;
        Ok(())
    }

    /// Solves for the joint corrections.
    pub fn solve(&self) -> Correction {
        let mut a = self.rhs.clone();
        self.band.solve(&mut a);
        let mut b = self.rhs_lambda.clone();
        self.band.solve(&mut b);
        Correction { a, b }
    }

    /// Applies dy = a + b dlambda to the joints and the matching stage corrections.
    pub fn apply(&self, mesh: &Mesh, state: &mut State, corr: &Correction, dlambda: f64) {
        let s = mesh.stages();
        state.stages.par_chunks_mut(s).zip(&self.panels).enumerate().for_each(|(k, (stages, pl))| {
            let dyk: Vec<f64> = (0..NY).map(|c| corr.a[NY * k + c] + corr.b[NY * k + c] * dlambda).collect();
            // The reduced stage correction, then the full one.
            let mut v: Vec<f64> = pl
                .x
                .chunks_exact(15)
                .map(|r| r[13] + r[14] * dlambda + r[..NY].iter().zip(&dyk).map(|(x, y)| x * y).sum::<f64>())
                .collect();
            pl.lu.expand(&mut v, 1);
            for (st, dv) in stages.iter_mut().zip(v.chunks_exact(NY)) {
                for (y, d) in st.iter_mut().zip(dv) {
                    *y += d;
                }
            }
        });
        for (k, y) in state.joints.iter_mut().enumerate() {
            for c in 0..NY {
                y[c] += corr.a[NY * k + c] + corr.b[NY * k + c] * dlambda;
            }
        }
        state.lambda += dlambda;
    }

    /// Number of negative real eigenvalues of the 6 x 6 shooting matrix
    /// S = d(F(L) - F_end, M(L) - M_end)/d(F(0), M(0)) (it changes where the Jacobian is
    /// singular, by the number of eigenvalues crossing zero), and the real eigenvalue nearest 0.
    pub fn shooting_count(&self) -> Result<(usize, f64), NonlinearError> {
        let mut y = [[0.0; 6]; NY];
        for i in 0..6 {
            y[7 + i][i] = 1.0;
        }
        for pl in &self.panels {
            let mut next = [[0.0; 6]; NY];
            for a in 0..NY {
                for c in 0..NY {
                    let p = pl.phi[a][c];
                    if p != 0.0 {
                        for j in 0..6 {
                            next[a][j] += p * y[c][j];
                        }
                    }
                }
            }
            // Rescale to avoid overflow on very long tensed rods (does not change signs).
            let m = next.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
            let f = if m > 1e100 { 1.0 / m } else { 1.0 };
            y = next.map(|row| row.map(|v| v * f));
        }
        let s = faer::Mat::<f64>::from_fn(6, 6, |i, j| {
            if i < 3 {
                y[7 + i][j]
            } else {
                y[7 + i][j] - (0..3).map(|m| self.end_dm[i - 3][m] * y[m][j]).sum::<f64>()
            }
        });
        let ev = s.eigenvalues().map_err(|_| NonlinearError::Eigenvalues)?;
        let scale = ev.iter().fold(0.0f64, |m, z| m.max(z.re.abs().hypot(z.im)));
        let mut count = 0;
        let mut nearest = f64::INFINITY;
        for z in &ev {
            if z.im.abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
                if z.re < 0.0 {
                    count += 1;
                }
                if z.re.abs() < nearest.abs() {
                    nearest = z.re;
                }
            }
        }
        Ok((count, nearest))
    }
}

/// Right-hand sides f (and with `with_jacobian` their Jacobians) at the stages of panel k, the
/// lambda derivatives, and the largest local rate nu there.
#[allow(clippy::type_complexity)]
fn stage_values(
    model: &Model,
    mesh: &Mesh,
    state: &State,
    k: usize,
    extra: &Extra<'_>,
    with_jacobian: bool,
) -> Result<(Vec<Y>, Vec<Jac>, Vec<Y>, f64), NonlinearError> {
    let s = mesh.stages();
    let lambda = state.lambda;
    let mut fs = Vec::with_capacity(s);
    let mut js = Vec::with_capacity(if with_jacobian { s } else { 0 });
    let mut fl = Vec::with_capacity(s);
    let mut rate = 0.0f64;
    for i in 0..s {
        let idx = k * s + i;
        let y = &state.stages[idx];
        let knl = extra.k_nonlocal.map(|v| v[idx]);
        let mut rhs = model.rhs(idx, mesh.stage_s(k, i), y, lambda, knl, extra.loads, with_jacobian);
        if with_jacobian && extra.jacobian_at_zero_load {
            rhs.jac = model.rhs(idx, mesh.stage_s(k, i), y, 0.0, None, &[], true).jac;
        }
        if rhs.f.iter().any(|v| !v.is_finite()) {
            return Err(NonlinearError::NotFinite {
                what: "right-hand side",
                s: mesh.stage_s(k, i) * model.units.len,
            });
        }
        // Local rate nu.
        let om = norm(model.omega(y));
        let fmag = norm([y[7], y[8], y[9]]);
        let kmag = norm([rhs.f[7], rhs.f[8], rhs.f[9]]);
        let nq = {
            // N = F x t - M'.
            let t = rotation::rotate([y[3], y[4], y[5], y[6]], [0.0, 0.0, 1.0]);
            let fxt = crate::numerics::vec3::cross([y[7], y[8], y[9]], t);
            norm([fxt[0] - rhs.f[10], fxt[1] - rhs.f[11], fxt[2] - rhs.f[12]])
        };
        rate = rate.max(om + fmag.sqrt() + kmag.cbrt() + nq.sqrt());
        fs.push(rhs.f);
        if with_jacobian {
            js.push(rhs.jac);
        }
        fl.push(rhs.flam);
    }
    Ok((fs, js, fl, rate))
}

/// Stage residuals G (13 s), end residual H and max |G|, |H| of panel k.
fn panel_residuals(mesh: &Mesh, state: &State, k: usize, fs: &[Y]) -> (Vec<f64>, Y, f64) {
    let s = mesh.stages();
    let h = mesh.h;
    let tab = &mesh.tab;
    let yk = &state.joints[k];
    let yk1 = &state.joints[k + 1];
    let mut g = vec![0.0; NY * s];
    let mut residual = 0.0f64;
    for i in 0..s {
        for a in 0..NY {
            let mut v = state.stages[k * s + i][a] - yk[a];
            for j in 0..s {
                v -= h * tab.a[i][j] * fs[j][a];
            }
            g[NY * i + a] = v;
            residual = residual.max(v.abs());
        }
    }
    let mut hres = [0.0; NY];
    for a in 0..NY {
        let mut v = yk1[a] - yk[a];
        for j in 0..s {
            v -= h * tab.b[j] * fs[j][a];
        }
        hres[a] = v;
        residual = residual.max(v.abs());
    }
    (g, hres, residual)
}

/// Largest h nu over the mesh at `state` (no Jacobian).
pub(crate) fn turning(
    model: &Model,
    mesh: &Mesh,
    state: &State,
    extra: &Extra<'_>,
) -> Result<f64, NonlinearError> {
    let rates: Vec<f64> = (0..mesh.panels)
        .into_par_iter()
        .map(|k| stage_values(model, mesh, state, k, extra, false).map(|v| v.3))
        .collect::<Result<_, _>>()?;
    Ok(rates.into_iter().fold(0.0, f64::max) * mesh.h)
}

/// New residual of panel k with the stored stage factorisation (chord Newton).
fn refresh_panel(
    model: &Model,
    mesh: &Mesh,
    state: &State,
    k: usize,
    extra: &Extra<'_>,
    pl: &mut PanelLin,
) -> Result<(), NonlinearError> {
    let s = mesh.stages();
    let (fs, _, _, rate) = stage_values(model, mesh, state, k, extra, false)?;
    let (g, hres, residual) = panel_residuals(mesh, state, k, &fs);
    let mut z: Vec<f64> = g.iter().map(|v| -v).collect();
    pl.lu.reduce(&mut z, 1);
    let sum = pl.lu.weighted_sum(&z, 1);
    for (row, zr) in z.iter().enumerate() {
        pl.x[row * 15 + 13] = *zr;
    }
    pl.c = std::array::from_fn(|a| sum[a] - hres[a] + (0..s).map(|i| mesh.d[i] * g[NY * i + a]).sum::<f64>());
    pl.residual = residual;
    pl.rate = rate;
    Ok(())
}

/// Linearises panel k.
fn panel(
    model: &Model,
    mesh: &Mesh,
    state: &State,
    k: usize,
    extra: &Extra<'_>,
) -> Result<PanelLin, NonlinearError> {
    let s = mesh.stages();
    let h = mesh.h;
    let tab = &mesh.tab;
    let lambda = state.lambda;
    let (fs, js, fl, rate) = stage_values(model, mesh, state, k, extra, true)?;
    let n = NY * s;
    let (g, hres, residual) = panel_residuals(mesh, state, k, &fs);
    let mut x = vec![0.0; n * 15];
    for i in 0..s {
        for a in 0..NY {
            let r = &mut x[(NY * i + a) * 15..(NY * i + a + 1) * 15];
            r[a] = 1.0;
            r[13] = -g[NY * i + a];
            r[14] = (0..s).map(|j| h * tab.a[i][j] * fl[j][a]).sum();
        }
    }
    // Stage matrix M = I - h (A x I) blockdiag(J_j), factored by its block structure.
    let (lu, sign) =
        StageLu::factor(&js, &tab.a, h, &mesh.d).ok_or(NonlinearError::SingularJacobian { lambda })?;
    // x holds the reduced stage solutions M^-1 [E | -G | h (A x I) f_lambda] (`StageLu::reduce`).
    lu.reduce(&mut x, 15);
    let sum = lu.weighted_sum(&x, 15);
    // Phi = I + Sum d_i (Z_i - I), c = -H + Sum d_i (zG_i + G_i), c_lambda = Sum d_i zl_i.
    let dsum: f64 = mesh.d.iter().sum();
    let mut phi = [[0.0; NY]; NY];
    let mut c = [0.0; NY];
    let mut clam = [0.0; NY];
    for a in 0..NY {
        let r = &sum[a * 15..(a + 1) * 15];
        phi[a][..NY].copy_from_slice(&r[..NY]);
        phi[a][a] += 1.0 - dsum;
        c[a] = r[13] - hres[a] + (0..s).map(|i| mesh.d[i] * g[NY * i + a]).sum::<f64>();
        clam[a] = r[14];
    }
    Ok(PanelLin { x, lu: std::sync::Arc::new(lu), phi, c, clam, sign, residual, rate })
}
