//! Solvers of A K = -8 pi mu U: dense LU (any centreline; the oracle) and the structured
//! block-Toeplitz GMRES for screw-symmetric centrelines (module `structured`).

use super::operator::Operator;
use super::results::KrSolution;
use super::structured::Structured;
use super::{KrError, KrProblem};
use crate::numerics::vec3::{Mat3, Vec3, cross, dot, is_finite, sub};
use faer::linalg::solvers::{PartialPivLu, SolveCore};
use faer::{Conj, Mat, MatRef};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Relative residual at which GMRES stops.
pub(crate) const GMRES_TOL: f64 = 1e-12;
const RESTART: usize = 60;
const MAX_ITERATIONS: usize = 600;

/// Which solver a [`KrSolver`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KrMethod {
    /// Assembled (3n)^2 matrix, LU with partial pivoting. Any centreline.
    Dense,
    /// Block-Toeplitz interior (FFT products) + dense end rows and columns, GMRES with a
    /// block-Jacobi preconditioner. Helix, straight rod, ring.
    Structured,
}

#[derive(Debug)]
enum Backend {
    Dense(PartialPivLu<f64>),
    /// The structured solver, with the dense LU built on first need if GMRES ever fails.
    Structured(Box<Structured>, std::sync::OnceLock<Result<PartialPivLu<f64>, KrError>>),
}

/// Solves the Keller–Rubinow equations of one problem for any number of right-hand sides.
#[derive(Debug)]
pub struct KrSolver {
    problem: KrProblem,
    backend: Backend,
    iterations: AtomicUsize,
    fell_back: AtomicBool,
}

/// Assembles A (3n x 3n, node-major rows 3i + c), in parallel over source panels.
pub(crate) fn assemble(op: &Operator) -> Mat<f64> {
    let n = op.len();
    let q = op.order();
    let dim = 3 * n;
    let mut data = vec![0.0; dim * dim];
    data.par_chunks_mut(dim * 3 * q).enumerate().for_each(|(p, cols)| {
        let mut out = vec![[[0.0; 3]; 3]; q];
        for i in 0..n {
            op.block(i, p, &mut out, true);
            for (k, b) in out.iter().enumerate() {
                for c in 0..3 {
                    let col = &mut cols[(3 * k + c) * dim..(3 * k + c + 1) * dim];
                    for r in 0..3 {
                        col[3 * i + r] = b[r][c];
                    }
                }
            }
        }
    });
    MatRef::from_column_major_slice(&data, dim, dim).to_owned()
}

/// The matrix A of 8 pi mu U = A F (3n x 3n, rows and columns node-major: 3i + c), for
/// analysis (spectrum, condition); solvers assemble it themselves.
pub fn assemble_matrix(problem: &KrProblem) -> Mat<f64> {
    assemble(&problem.op)
}

/// Max entry difference of two resistance matrices normalised as R~ = D R D, D = diag(1, 1, 1,
/// 1/l, 1/l, 1/l), l^2 = tr R_OO / tr R_UU, divided by the largest entry of R~ of `reference`.
pub fn normalised_difference(r: &[[f64; 6]; 6], reference: &[[f64; 6]; 6]) -> f64 {
    let tr_u: f64 = (0..3).map(|i| reference[i][i]).sum();
    let tr_o: f64 = (3..6).map(|i| reference[i][i]).sum();
    let l = (tr_o / tr_u).sqrt();
    let d = |i: usize| if i < 3 { 1.0 } else { 1.0 / l };
    let mut diff: f64 = 0.0;
    let mut big: f64 = 0.0;
    for i in 0..6 {
        for j in 0..6 {
            let k = d(i) * d(j);
            diff = diff.max(k * (r[i][j] - reference[i][j]).abs());
            big = big.max(k * reference[i][j].abs());
        }
    }
    diff / big
}

impl KrSolver {
    /// Structured solver when the centreline is screw-symmetric, dense otherwise.
    pub fn new(problem: &KrProblem) -> Result<KrSolver, KrError> {
        if problem.op.curve.screw_symmetric() && problem.op.interior.len() >= 2 {
            Self::structured(problem)
        } else {
            Self::dense(problem)
        }
    }

    /// Dense assembly and LU.
    pub fn dense(problem: &KrProblem) -> Result<KrSolver, KrError> {
        let lu = factor(problem)?;
        Ok(KrSolver {
            problem: problem.clone(),
            backend: Backend::Dense(lu),
            iterations: AtomicUsize::new(0),
            fell_back: AtomicBool::new(false),
        })
    }

    /// Structured solver; `Err(NotScrewSymmetric)` for a spline centreline.
    pub fn structured(problem: &KrProblem) -> Result<KrSolver, KrError> {
        if !problem.op.curve.screw_symmetric() || problem.op.interior.is_empty() {
            return Err(KrError::NotScrewSymmetric);
        }
        let s = Structured::new(&problem.op)?;
        Ok(KrSolver {
            problem: problem.clone(),
            backend: Backend::Structured(Box::new(s), std::sync::OnceLock::new()),
            iterations: AtomicUsize::new(0),
            fell_back: AtomicBool::new(false),
        })
    }

    /// True when GMRES failed once and the structured solver switched to the dense LU.
    pub fn fell_back_to_dense(&self) -> bool {
        self.fell_back.load(Ordering::Relaxed)
    }
}

fn factor(problem: &KrProblem) -> Result<PartialPivLu<f64>, KrError> {
    {
        let a = assemble(&problem.op);
        for j in 0..a.ncols() {
            if a.col(j).iter().any(|v| !v.is_finite()) {
                return Err(KrError::NonFinite { what: format!("column {j} of the Keller-Rubinow matrix") });
            }
        }
        let lu = a.partial_piv_lu();
        let u = lu.U();
        let scale = (0..u.nrows()).map(|i| u[(i, i)].abs()).fold(0.0, f64::max);
        for i in 0..u.nrows() {
            let p = u[(i, i)];
            if !(p.is_finite() && p.abs() > 1e-14 * scale) {
                return Err(KrError::Singular { index: i, pivot: p });
            }
        }
        Ok(lu)
    }
}

impl KrSolver {
    pub fn method(&self) -> KrMethod {
        match self.backend {
            Backend::Dense(_) => KrMethod::Dense,
            Backend::Structured(..) => KrMethod::Structured,
        }
    }

    /// Largest GMRES iteration count of any solve so far (0 for the dense solver).
    pub fn gmres_iterations(&self) -> usize {
        self.iterations.load(Ordering::Relaxed)
    }

    pub fn problem(&self) -> &KrProblem {
        &self.problem
    }

    /// Solves A x = b for node-major right-hand sides (in place).
    fn solve_columns(&self, columns: &mut [Vec<f64>]) -> Result<(), KrError> {
        let dense = |lu: &PartialPivLu<f64>, columns: &mut [Vec<f64>]| {
            let dim = 3 * self.problem.op.len();
            let mut rhs = Mat::<f64>::from_fn(dim, columns.len(), |r, c| columns[c][r]);
            lu.solve_in_place_with_conj(Conj::No, rhs.as_mut());
            for (c, col) in columns.iter_mut().enumerate() {
                for (r, v) in col.iter_mut().enumerate() {
                    *v = rhs[(r, c)];
                }
            }
        };
        match &self.backend {
            Backend::Dense(lu) => {
                dense(lu, columns);
                Ok(())
            }
            Backend::Structured(s, fallback) => {
                let saved = columns.to_vec();
                let res: Vec<Result<usize, KrError>> =
                    columns.par_iter_mut().map(|col| s.solve(col)).collect();
                let mut failed = false;
                for r in res {
                    match r {
                        Ok(it) => {
                            self.iterations.fetch_max(it, Ordering::Relaxed);
                        }
                        Err(KrError::NoConvergence { .. }) => failed = true,
                        Err(e) => return Err(e),
                    }
                }
                if failed {
                    let lu =
                        fallback.get_or_init(|| factor(&self.problem)).as_ref().map_err(|e| e.clone())?;
                    columns.clone_from_slice(&saved);
                    dense(lu, columns);
                    self.fell_back.store(true, Ordering::Relaxed);
                }
                Ok(())
            }
        }
    }

    fn check_count(&self, what: &'static str, given: usize) -> Result<(), KrError> {
        let expected = self.problem.op.len();
        if given != expected {
            return Err(KrError::Count { what, given, expected });
        }
        Ok(())
    }

    /// Force density for prescribed centreline velocities at the nodes ([`KrProblem::nodes`]),
    /// relative to the fluid at infinity, and optional spin rates omega_t (rad/s) about the
    /// tangent (rotlet torque density -4 pi mu a^2 omega_t t).
    pub fn solve_velocities(&self, velocities: &[Vec3], spin: Option<&[f64]>) -> Result<KrSolution, KrError> {
        self.check_count("velocities", velocities.len())?;
        if let Some(w) = spin {
            self.check_count("spin rates", w.len())?;
        }
        if let Some(k) = velocities.iter().position(|v| !is_finite(*v)) {
            return Err(KrError::NonFinite { what: format!("velocity {k}") });
        }
        let spin = spin.map(|w| w.to_vec()).unwrap_or_else(|| vec![0.0; velocities.len()]);
        if let Some(k) = spin.iter().position(|w| !w.is_finite()) {
            return Err(KrError::NonFinite { what: format!("spin rate {k}") });
        }
        let mut cols = vec![self.rhs(velocities)];
        self.solve_columns(&mut cols)?;
        self.solution(&cols[0], spin)
    }

    /// As [`Self::solve_velocities`], with the velocity and spin given as functions of (s, r(s)).
    pub fn solve_velocity_field(
        &self,
        velocity: impl Fn(f64, Vec3) -> Vec3,
        spin: impl Fn(f64, Vec3) -> f64,
    ) -> Result<KrSolution, KrError> {
        let n = &self.problem.op.nodes;
        let v: Vec<Vec3> = n.s.iter().zip(&n.r).map(|(s, r)| velocity(*s, *r)).collect();
        let w: Vec<f64> = n.s.iter().zip(&n.r).map(|(s, r)| spin(*s, *r)).collect();
        self.solve_velocities(&v, Some(&w))
    }

    /// Rigid motion through fluid at rest: centreline velocity U + Omega x (r - about), spin
    /// Omega . t about the tangent.
    pub fn solve_rigid(&self, u: Vec3, omega: Vec3, about: Vec3) -> Result<KrSolution, KrError> {
        let (v, w) = self.rigid(u, omega, about);
        self.solve_velocities(&v, Some(&w))
    }

    fn rigid(&self, u: Vec3, omega: Vec3, about: Vec3) -> (Vec<Vec3>, Vec<f64>) {
        let n = &self.problem.op.nodes;
        let v = n.r.iter().map(|r| crate::numerics::vec3::add(u, cross(omega, sub(*r, about)))).collect();
        let w = n.t.iter().map(|t| dot(omega, *t)).collect();
        (v, w)
    }

    /// -8 pi mu U, node-major.
    fn rhs(&self, v: &[Vec3]) -> Vec<f64> {
        let k = -8.0 * PI * self.problem.viscosity();
        v.iter().flat_map(|x| [k * x[0], k * x[1], k * x[2]]).collect()
    }

    fn solution(&self, col: &[f64], spin: Vec<f64>) -> Result<KrSolution, KrError> {
        let k: Vec<Vec3> = col.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        if let Some(i) = k.iter().position(|v| !is_finite(*v)) {
            return Err(KrError::NonFinite { what: format!("force density at node {i}") });
        }
        Ok(KrSolution::new(self.problem.op.clone(), self.problem.viscosity(), k, spin))
    }

    /// The 6 x 6 resistance matrix about `about`: (F, T_about) = -R (U_about, Omega), F and T
    /// exerted by the fluid on the filament (T includes the rotlet couple). Six solves.
    pub fn resistance_matrix(&self, about: Vec3) -> Result<[[f64; 6]; 6], KrError> {
        let mut cols = Vec::with_capacity(6);
        let mut spins = Vec::with_capacity(6);
        for m in 0..6 {
            let mut u = [0.0; 3];
            let mut o = [0.0; 3];
            if m < 3 {
                u[m] = 1.0;
            } else {
                o[m - 3] = 1.0;
            }
            let (v, w) = self.rigid(u, o, about);
            cols.push(self.rhs(&v));
            spins.push(w);
        }
        self.solve_columns(&mut cols)?;
        let mut r = [[0.0; 6]; 6];
        for (m, (col, spin)) in cols.iter().zip(spins).enumerate() {
            let sol = self.solution(col, spin)?;
            let (f, t) = (sol.total_force(), sol.total_torque(about));
            for i in 0..3 {
                r[i][m] = -f[i];
                r[i + 3][m] = -t[i];
            }
        }
        Ok(r)
    }

    /// The forward map: centreline velocities U_i = -(1/(8 pi mu)) Sum_j A_ij K_j of a nodal
    /// force density K (for checks and for coupling).
    pub fn velocities_of(&self, force_density: &[Vec3]) -> Result<Vec<Vec3>, KrError> {
        self.check_count("force densities", force_density.len())?;
        let op = &self.problem.op;
        let q = op.order();
        let k = -1.0 / (8.0 * PI * self.problem.viscosity());
        let out: Vec<Vec3> = (0..op.len())
            .into_par_iter()
            .map(|i| {
                let mut blocks = vec![[[0.0; 3]; 3]; q];
                let mut u = [0.0; 3];
                for p in 0..op.panels.len() {
                    op.block(i, p, &mut blocks, true);
                    for (j, b) in blocks.iter().enumerate() {
                        let f = force_density[p * q + j];
                        let bf: Vec3 = mat_vec(b, f);
                        u = crate::numerics::vec3::add(u, bf);
                    }
                }
                crate::numerics::vec3::scale(k, u)
            })
            .collect();
        Ok(out)
    }
}

#[inline]
fn mat_vec(m: &Mat3, v: Vec3) -> Vec3 {
    crate::numerics::vec3::mat_vec(m, v)
}

/// Right-preconditioned restarted GMRES (modified Gram–Schmidt, Givens rotations) for A x = b;
/// returns x and the iteration count, or the iterations and relative residual on failure.
pub(crate) fn gmres(
    b: &[f64],
    op: impl Fn(&[f64], &mut [f64]),
    pc: impl Fn(&[f64], &mut [f64]),
) -> Result<(Vec<f64>, usize), KrError> {
    let dim = b.len();
    let nrm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let bnorm = nrm(b);
    let mut x = vec![0.0; dim];
    if bnorm == 0.0 {
        return Ok((x, 0));
    }
    let target = GMRES_TOL * bnorm;
    let mut r = b.to_vec();
    let mut z = vec![0.0; dim];
    let mut w = vec![0.0; dim];
    let mut iterations = 0;
    let mut best = f64::INFINITY;
    loop {
        let beta = nrm(&r);
        if !beta.is_finite() {
            return Err(KrError::NonFinite { what: "GMRES residual".into() });
        }
        if beta <= target {
            return Ok((x, iterations));
        }
        // A restart that gains less than a factor 2 means rounding has taken over.
        if beta > 0.5 * best || iterations >= MAX_ITERATIONS {
            if beta <= 1e2 * target {
                return Ok((x, iterations));
            }
            return Err(KrError::NoConvergence { iterations, residual: beta / bnorm, tolerance: GMRES_TOL });
        }
        best = beta;
        let mut v: Vec<Vec<f64>> = vec![r.iter().map(|c| c / beta).collect()];
        let mut h = vec![vec![0.0; RESTART + 1]; RESTART];
        let mut cs = vec![0.0; RESTART];
        let mut sn = vec![0.0; RESTART];
        let mut g = vec![0.0; RESTART + 1];
        g[0] = beta;
        let mut used = 0;
        for j in 0..RESTART {
            pc(&v[j], &mut z);
            op(&z, &mut w);
            for i in 0..=j {
                let hij: f64 = w.iter().zip(&v[i]).map(|(a, b)| a * b).sum();
                h[j][i] = hij;
                w.iter_mut().zip(&v[i]).for_each(|(a, b)| *a -= hij * b);
            }
            let hn = nrm(&w);
            h[j][j + 1] = hn;
            for i in 0..j {
                let (a, bb) = (h[j][i], h[j][i + 1]);
                h[j][i] = cs[i] * a + sn[i] * bb;
                h[j][i + 1] = -sn[i] * a + cs[i] * bb;
            }
            let (a, bb) = (h[j][j], h[j][j + 1]);
            let t = a.hypot(bb);
            if t == 0.0 || !t.is_finite() {
                return Err(KrError::NonFinite { what: "GMRES Hessenberg matrix".into() });
            }
            cs[j] = a / t;
            sn[j] = bb / t;
            h[j][j] = t;
            h[j][j + 1] = 0.0;
            g[j + 1] = -sn[j] * g[j];
            g[j] *= cs[j];
            used = j + 1;
            iterations += 1;
            if g[j + 1].abs() <= 0.1 * target || iterations >= MAX_ITERATIONS || hn == 0.0 {
                break;
            }
            v.push(w.iter().map(|c| c / hn).collect());
        }
        let mut y = vec![0.0; used];
        for i in (0..used).rev() {
            let mut s = g[i];
            for k in i + 1..used {
                s -= h[k][i] * y[k];
            }
            y[i] = s / h[i][i];
        }
        w.iter_mut().for_each(|c| *c = 0.0);
        for (i, vi) in v.iter().enumerate().take(used) {
            w.iter_mut().zip(vi).for_each(|(wk, vk)| *wk += y[i] * vk);
        }
        pc(&w, &mut z);
        x.iter_mut().zip(&z).for_each(|(xk, zk)| *xk += zk);
        op(&x, &mut w);
        r.iter_mut().zip(b.iter().zip(&w)).for_each(|(rk, (bk, wk))| *rk = bk - wk);
    }
}
