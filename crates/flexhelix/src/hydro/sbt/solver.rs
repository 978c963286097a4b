//! Assembly of Q (Eq. 20), its LU factorisation, and the solutions.

use super::SbtError;
use super::kernel::Kernel;
use super::problem::{Collocation, SbtProblem, VelocityPoint};
use super::structured::{Structured, is_screw_symmetric};
use crate::geometry::{Centreline, Segment};
use crate::numerics::vec3::{Mat3, Vec3, ZERO, add, axpy, cross, dot, is_finite, scale, sub};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Conj, Mat, MatMut, Par};
use rayon::prelude::*;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Parallel tasks of the dense LU and triangular solves. Fixed, not the pool's size: faer splits
/// the work by this number, so results are bit-identical whatever RAYON_NUM_THREADS is (tested
/// by the CLI's `output_is_byte_identical_whatever_the_thread_count`).
const LU_TASKS: usize = 4;
use std::f64::consts::PI;
use std::sync::Arc;

/// Most circumference points per segment.
const MAX_POINTS: usize = 64;

/// (cos psi_m, sin psi_m) of the collocation points and their number.
fn circumference(collocation: Collocation) -> ([(f64, f64); MAX_POINTS], usize) {
    let m = collocation.points();
    let mut t = [(1.0, 0.0); MAX_POINTS];
    for (k, v) in t.iter_mut().enumerate().take(m) {
        let (s, c) = (2.0 * PI * k as f64 / m as f64).sin_cos();
        *v = (c, s);
    }
    (t, m)
}

#[inline]
fn collocation_point(seg: &Segment, a: f64, cs: (f64, f64)) -> Vec3 {
    add(seg.mid, add(scale(a * cs.0, seg.normal), scale(a * cs.1, seg.binormal)))
}

/// Q_jk of Eq. (20) for one problem: -(1/(8 pi eta)) (1/M) Sum_m of the kernel's influence of
/// source segment k at the M collocation points of target segment j.
struct Rows<'k> {
    kernel: &'k dyn Kernel,
    table: [(f64, f64); MAX_POINTS],
    points: usize,
    radius: f64,
    pref: f64,
}

impl<'k> Rows<'k> {
    fn new(kernel: &'k dyn Kernel, filament_radius: f64, viscosity: f64, collocation: Collocation) -> Self {
        let (table, points) = circumference(collocation);
        Rows {
            kernel,
            table,
            points,
            radius: filament_radius,
            pref: -1.0 / (8.0 * PI * viscosity * points as f64),
        }
    }

    /// Q_jk in lab components for target segment j and source segment k.
    fn block(&self, tgt: &Segment, src: &Segment) -> Mat3 {
        let mut acc = [[0.0; 3]; 3];
        for &cs in &self.table[..self.points] {
            let b = self.kernel.influence(src, collocation_point(tgt, self.radius, cs), self.radius);
            for i in 0..3 {
                for j in 0..3 {
                    acc[i][j] += b[i][j];
                }
            }
        }
        acc.map(|row| row.map(|v| self.pref * v))
    }
}

/// Assembles the dense 3N x 3N matrix Q of Eq. (20), v_alpha = Sum_beta Q_alpha,beta K_beta (lab
/// components), for any kernel. Runs in parallel over the 3-column blocks beta (contiguous in
/// faer's column-major storage). No stability check: for analysis, and the oracle of the
/// structured solver.
pub fn assemble_matrix(
    centreline: &Centreline,
    filament_radius: f64,
    viscosity: f64,
    collocation: Collocation,
    kernel: &dyn Kernel,
) -> Mat<f64> {
    let segs = centreline.segments();
    let n = segs.len();
    let mut q = Mat::<f64>::zeros(3 * n, 3 * n);
    let kernel = Rows::new(kernel, filament_radius, viscosity, collocation);
    q.par_col_chunks_mut(3).enumerate().for_each(|(beta, mut cols): (usize, MatMut<'_, f64>)| {
        let src = &segs[beta];
        for (alpha, tgt) in segs.iter().enumerate() {
            let b = kernel.block(tgt, src);
            for i in 0..3 {
                for j in 0..3 {
                    cols[(3 * alpha + i, j)] = b[i][j];
                }
            }
        }
    });
    q
}

/// How [`SbtSolver`] solves Q K = v.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverMethod {
    /// Dense LU with partial pivoting of the assembled 3N x 3N matrix: O(N^2) memory, O(N^3)
    /// time. Any centreline.
    Dense,
    /// Block-Toeplitz GMRES with FFT products (module `structured`): O(N) memory,
    /// O(N log N) per iteration. Centrelines with a screw symmetry (uniformly cut helix,
    /// straight rod, ring).
    Structured,
}

/// The dense LU factor of Q.
#[derive(Debug)]
struct DenseLu {
    lu: Mat<f64>,
    perm_fwd: Vec<usize>,
    perm_inv: Vec<usize>,
    norm1: f64,
}

impl DenseLu {
    fn factor(mut q: Mat<f64>) -> Result<Self, SbtError> {
        let dim = q.nrows();
        let mut norm1 = 0.0_f64;
        for j in 0..dim {
            let c: f64 = q.col(j).iter().map(|v| v.abs()).sum();
            if !c.is_finite() {
                return Err(SbtError::NonFinite { what: format!("column {j} of Q") });
            }
            norm1 = norm1.max(c);
        }
        let mut perm_fwd = vec![0usize; dim];
        let mut perm_inv = vec![0usize; dim];
        let par = Par::rayon(LU_TASKS);
        let mut buf =
            MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(dim, dim, par, Default::default()));
        factor::lu_in_place(
            q.as_mut(),
            &mut perm_fwd,
            &mut perm_inv,
            par,
            MemStack::new(&mut buf),
            Default::default(),
        );
        for i in 0..dim {
            let p = q[(i, i)];
            if !(p.is_finite() && p.abs() > f64::MIN_POSITIVE * norm1) {
                return Err(SbtError::Singular { index: i, pivot: p });
            }
        }
        Ok(DenseLu { lu: q, perm_fwd, perm_inv, norm1 })
    }

    /// Solves Q K = rhs (or Q^T) in place for every column of rhs (3N rows).
    fn solve_in_place(&self, rhs: MatMut<'_, f64>, transpose: bool) {
        let dim = self.lu.nrows();
        let perm = PermRef::new_checked(&self.perm_fwd, &self.perm_inv, dim);
        let par = Par::rayon(LU_TASKS);
        let k = rhs.ncols();
        let lu = self.lu.as_ref();
        if transpose {
            let mut buf = MemBuffer::new(solve::solve_transpose_in_place_scratch::<usize, f64>(dim, k, par));
            solve::solve_transpose_in_place_with_conj(
                lu,
                lu,
                perm,
                Conj::No,
                rhs,
                par,
                MemStack::new(&mut buf),
            );
        } else {
            let mut buf = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(dim, k, par));
            solve::solve_in_place_with_conj(lu, lu, perm, Conj::No, rhs, par, MemStack::new(&mut buf));
        }
    }
}

#[derive(Debug)]
enum Backend {
    Dense(DenseLu),
    /// The structured solver, with the dense LU built on first need if GMRES ever fails.
    Structured(Box<Structured>, OnceLock<Result<DenseLu, SbtError>>),
}

/// Solves Q K = v for one problem, for any number of right-hand sides.
#[derive(Debug)]
pub struct SbtSolver {
    problem: SbtProblem,
    backend: Backend,
    /// Largest GMRES iteration count so far (structured solver).
    iterations: AtomicUsize,
}

impl SbtSolver {
    /// The structured solver where the centreline has a screw symmetry, else the dense LU.
    pub fn new(problem: &SbtProblem) -> Result<Self, SbtError> {
        match Self::structured(problem) {
            Ok(s) => Ok(s),
            Err(SbtError::NotScrewSymmetric) => Self::dense(problem),
            Err(e) => Err(e),
        }
    }

    /// Assembles Q and factors it (LU with partial pivoting, in place, Q is not kept).
    pub fn dense(problem: &SbtProblem) -> Result<Self, SbtError> {
        Self::from_matrix(problem, dense_matrix(problem))
    }

    /// Assembles the 2N - 1 Toeplitz blocks in segment frames and prepares the FFTs.
    ///
    /// # Errors
    /// [`SbtError::NotScrewSymmetric`] if no rigid motion maps each segment onto the next or the
    /// kernel is not screw-invariant; [`SbtError::Singular`] from the dense fallback.
    pub fn structured(problem: &SbtProblem) -> Result<Self, SbtError> {
        let c = problem.centreline();
        if !(problem.kernel().is_screw_invariant() && is_screw_symmetric(c)) {
            return Err(SbtError::NotScrewSymmetric);
        }
        let rows = Rows::new(
            problem.kernel(),
            problem.filament_radius(),
            problem.viscosity(),
            problem.collocation(),
        );
        let s = Structured::new(c, |t, s| rows.block(t, s));
        let backend = match s {
            Some(s) => Backend::Structured(Box::new(s), OnceLock::new()),
            // A singular circulant preconditioner: use the dense LU.
            None => Backend::Dense(DenseLu::factor(dense_matrix(problem))?),
        };
        Ok(SbtSolver { problem: problem.clone(), backend, iterations: AtomicUsize::new(0) })
    }

    /// Factors an assembled Q (from [`assemble_matrix`] for the same problem).
    pub fn from_matrix(problem: &SbtProblem, q: Mat<f64>) -> Result<Self, SbtError> {
        let dim = 3 * problem.segments();
        assert_eq!(q.nrows(), dim, "Q does not belong to this problem");
        Ok(SbtSolver {
            problem: problem.clone(),
            backend: Backend::Dense(DenseLu::factor(q)?),
            iterations: AtomicUsize::new(0),
        })
    }

    pub fn problem(&self) -> &SbtProblem {
        &self.problem
    }

    /// The method in use.
    pub fn method(&self) -> SolverMethod {
        match self.backend {
            Backend::Dense(_) => SolverMethod::Dense,
            Backend::Structured(..) => SolverMethod::Structured,
        }
    }

    /// Largest number of GMRES iterations any solve has taken so far (0 for the dense LU).
    pub fn gmres_iterations(&self) -> usize {
        self.iterations.load(Ordering::Relaxed)
    }

    /// Solves Q K = rhs (or Q^T K = rhs) in place for every column of rhs (3N rows).
    fn solve_in_place(&self, mut rhs: MatMut<'_, f64>, transpose: bool) -> Result<(), SbtError> {
        match &self.backend {
            Backend::Dense(lu) => lu.solve_in_place(rhs, transpose),
            Backend::Structured(s, fallback) => {
                let mut cols: Vec<Vec<f64>> =
                    (0..rhs.ncols()).map(|j| rhs.as_ref().col(j).iter().copied().collect()).collect();
                match s.solve_columns(&mut cols, transpose) {
                    Some(iters) => {
                        self.iterations.fetch_max(iters, Ordering::Relaxed);
                        for (j, c) in cols.iter().enumerate() {
                            for (i, v) in c.iter().enumerate() {
                                rhs[(i, j)] = *v;
                            }
                        }
                    }
                    None => {
                        let lu = fallback
                            .get_or_init(|| DenseLu::factor(dense_matrix(&self.problem)))
                            .as_ref()
                            .map_err(Clone::clone)?;
                        lu.solve_in_place(rhs, transpose);
                    }
                }
            }
        }
        Ok(())
    }

    fn norm1(&self) -> f64 {
        match &self.backend {
            Backend::Dense(lu) => lu.norm1,
            Backend::Structured(s, _) => s.norm1(),
        }
    }

    fn solution(&self, k: Vec<Vec3>) -> SbtSolution {
        SbtSolution {
            centreline: self.problem.centreline_arc(),
            filament_radius: self.problem.filament_radius(),
            viscosity: self.problem.viscosity(),
            kernel: self.problem.kernel_arc(),
            force_density: k,
        }
    }

    /// K for prescribed velocities at the collocation points (one per segment, lab frame).
    pub fn solve_velocities(&self, velocities: &[Vec3]) -> Result<SbtSolution, SbtError> {
        let n = self.problem.segments();
        if velocities.len() != n {
            return Err(SbtError::VelocityCount { given: velocities.len(), expected: n });
        }
        if let Some(i) = velocities.iter().position(|v| !is_finite(*v)) {
            return Err(SbtError::NonFinite { what: format!("velocity {i}") });
        }
        let mut rhs = Mat::<f64>::from_fn(3 * n, 1, |r, _| velocities[r / 3][r % 3]);
        self.solve_in_place(rhs.as_mut(), false)?;
        Ok(self
            .solution((0..n).map(|b| [rhs[(3 * b, 0)], rhs[(3 * b + 1, 0)], rhs[(3 * b + 2, 0)]]).collect()))
    }

    /// Prescribed velocity of collocation row alpha for the rigid motion
    /// v = U + Omega x (p - about), p = r(s_alpha) or the surface point(s) (`VelocityPoint`).
    fn rigid_velocity(&self, seg: &Segment, u: Vec3, omega: Vec3, about: Vec3) -> Vec3 {
        let p = match self.problem.velocity_point() {
            VelocityPoint::Centreline => seg.mid,
            VelocityPoint::Surface => {
                let (table, m) = circumference(self.problem.collocation());
                let a = self.problem.filament_radius();
                let sum = table[..m].iter().fold(ZERO, |acc, &cs| add(acc, collocation_point(seg, a, cs)));
                scale(1.0 / m as f64, sum)
            }
        };
        add(u, cross(omega, sub(p, about)))
    }

    /// K for the filament moving rigidly through fluid at rest, v = U + Omega x r (about the
    /// origin; the paper's v = v z for translation and omega z x r(s) for rotation).
    pub fn solve_rigid(&self, u: Vec3, omega: Vec3) -> Result<SbtSolution, SbtError> {
        self.solve_rigid_about(u, omega, ZERO)
    }

    /// K for the rigid motion v = U + Omega x (r - about): U is the velocity of the point `about`.
    pub fn solve_rigid_about(&self, u: Vec3, omega: Vec3, about: Vec3) -> Result<SbtSolution, SbtError> {
        for (name, v) in [("U", u), ("Omega", omega), ("about", about)] {
            if !is_finite(v) {
                return Err(SbtError::NonFinite { what: name.into() });
            }
        }
        let v: Vec<Vec3> = self
            .problem
            .centreline()
            .segments()
            .iter()
            .map(|s| self.rigid_velocity(s, u, omega, about))
            .collect();
        self.solve_velocities(&v)
    }

    /// The 6x6 resistance matrix R, (F, T) = -R (U, Omega), for the filament moving rigidly
    /// through fluid at rest with velocity U of the point `about` and angular velocity Omega; F
    /// and T (about `about`) are exerted by the fluid on the filament. One factorisation, six
    /// right-hand sides.
    pub fn resistance_matrix(&self, about: Vec3) -> Result<[[f64; 6]; 6], SbtError> {
        if !is_finite(about) {
            return Err(SbtError::NonFinite { what: "about".into() });
        }
        let segs = self.problem.centreline().segments();
        let n = segs.len();
        let mut rhs = Mat::<f64>::zeros(3 * n, 6);
        for mode in 0..6 {
            let mut u = ZERO;
            let mut w = ZERO;
            if mode < 3 {
                u[mode] = 1.0;
            } else {
                w[mode - 3] = 1.0;
            }
            for (b, s) in segs.iter().enumerate() {
                let v = self.rigid_velocity(s, u, w, about);
                for i in 0..3 {
                    rhs[(3 * b + i, mode)] = v[i];
                }
            }
        }
        self.solve_in_place(rhs.as_mut(), false)?;
        let mut r = [[0.0; 6]; 6];
        for mode in 0..6 {
            let sol = self.solution(
                (0..n)
                    .map(|b| [rhs[(3 * b, mode)], rhs[(3 * b + 1, mode)], rhs[(3 * b + 2, mode)]])
                    .collect(),
            );
            let f = sol.total_force();
            let t = sol.total_torque(about);
            for i in 0..3 {
                r[i][mode] = -f[i];
                r[i + 3][mode] = -t[i];
            }
        }
        Ok(r)
    }

    /// Estimate of the 1-norm condition number ||Q||_1 ||Q^-1||_1 (Hager-Higham estimator; a
    /// lower bound, usually within a factor 3 of the true value). For the structured solver the
    /// matrix is Q in segment frames (the same 2-norm condition number).
    pub fn condition_estimate(&self) -> Result<f64, SbtError> {
        let dim = 3 * self.problem.segments();
        let mut x = Mat::<f64>::from_fn(dim, 1, |_, _| 1.0 / dim as f64);
        let mut est = 0.0;
        let mut last_j = usize::MAX;
        for _ in 0..5 {
            let mut y = x.clone();
            self.solve_frame_in_place(y.as_mut(), false)?;
            est = y.col(0).iter().map(|v| v.abs()).sum::<f64>();
            let mut z = Mat::<f64>::from_fn(dim, 1, |i, _| if y[(i, 0)] >= 0.0 { 1.0 } else { -1.0 });
            self.solve_frame_in_place(z.as_mut(), true)?;
            let (j, zmax) =
                (0..dim).map(|i| (i, z[(i, 0)].abs())).fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
            let ztx: f64 = (0..dim).map(|i| z[(i, 0)] * x[(i, 0)]).sum();
            if zmax <= ztx || j == last_j {
                break;
            }
            last_j = j;
            x = Mat::<f64>::zeros(dim, 1);
            x[(j, 0)] = 1.0;
        }
        // Higham's alternative vector guards against the worst cases of the iteration.
        let mut alt = Mat::<f64>::from_fn(dim, 1, |i, _| {
            let s = if i % 2 == 0 { 1.0 } else { -1.0 };
            s * (1.0 + i as f64 / (dim as f64 - 1.0).max(1.0))
        });
        self.solve_frame_in_place(alt.as_mut(), false)?;
        let alt_est = 2.0 * alt.col(0).iter().map(|v| v.abs()).sum::<f64>() / (3.0 * dim as f64);
        Ok(self.norm1() * est.max(alt_est))
    }

    /// Like `solve_in_place`, but for the matrix whose 1-norm `norm1` measures: Q for the dense
    /// LU, B = R^T Q R (segment frames) for the structured solver.
    fn solve_frame_in_place(&self, mut rhs: MatMut<'_, f64>, transpose: bool) -> Result<(), SbtError> {
        let frames: Vec<_> = self.problem.centreline().segments().iter().map(Segment::frame).collect();
        let structured = matches!(self.backend, Backend::Structured(..));
        let map = |rhs: &mut MatMut<'_, f64>, to_lab: bool| {
            for j in 0..rhs.ncols() {
                for (k, f) in frames.iter().enumerate() {
                    let v = [rhs[(3 * k, j)], rhs[(3 * k + 1, j)], rhs[(3 * k + 2, j)]];
                    let w = if to_lab { f.to_lab(v) } else { f.to_frame(v) };
                    for i in 0..3 {
                        rhs[(3 * k + i, j)] = w[i];
                    }
                }
            }
        };
        if structured {
            map(&mut rhs, true);
        }
        self.solve_in_place(rhs.as_mut(), transpose)?;
        if structured {
            map(&mut rhs, false);
        }
        Ok(())
    }
}

/// The dense Q of a problem.
fn dense_matrix(problem: &SbtProblem) -> Mat<f64> {
    assemble_matrix(
        problem.centreline(),
        problem.filament_radius(),
        problem.viscosity(),
        problem.collocation(),
        problem.kernel(),
    )
}

/// Force per length K on every segment (fluid on filament) for one right-hand side.
#[derive(Debug, Clone)]
pub struct SbtSolution {
    centreline: Arc<Centreline>,
    filament_radius: f64,
    viscosity: f64,
    kernel: Arc<dyn Kernel>,
    force_density: Vec<Vec3>,
}

impl SbtSolution {
    /// K_beta in lab components, one per segment (N/m).
    pub fn force_density(&self) -> &[Vec3] {
        &self.force_density
    }
    /// K_beta in segment-frame components (K.n, K.b, K.t) = (K1, K2, K3).
    pub fn frame_components(&self) -> Vec<Vec3> {
        self.centreline
            .segments()
            .iter()
            .zip(&self.force_density)
            .map(|(s, k)| s.frame().to_frame(*k))
            .collect()
    }
    /// Arc length s_beta of each segment midpoint.
    pub fn arc_lengths(&self) -> Vec<f64> {
        self.centreline.segments().iter().map(|s| s.s_mid).collect()
    }
    pub fn centreline(&self) -> &Centreline {
        &self.centreline
    }
    /// F = Sum_beta K_beta h_beta, exerted by the fluid on the filament.
    pub fn total_force(&self) -> Vec3 {
        self.centreline
            .segments()
            .iter()
            .zip(&self.force_density)
            .fold(ZERO, |f, (s, k)| axpy(f, s.length, *k))
    }
    /// T = Sum_beta (mid_beta - about) x K_beta h_beta, exact for uniform K on a straight segment.
    pub fn total_torque(&self, about: Vec3) -> Vec3 {
        self.centreline
            .segments()
            .iter()
            .zip(&self.force_density)
            .fold(ZERO, |t, (s, k)| axpy(t, s.length, cross(sub(s.mid, about), *k)))
    }
    /// Flow u(x) of Eq. (19) (with the corrected doublet) at any point x, for fluid at rest at
    /// infinity.
    pub fn flow(&self, x: Vec3) -> Vec3 {
        let pref = -1.0 / (8.0 * PI * self.viscosity);
        let u = self.centreline.segments().iter().zip(&self.force_density).fold(ZERO, |u, (s, k)| {
            let m = self.kernel.influence(s, x, self.filament_radius);
            add(u, [dot(m[0], *k), dot(m[1], *k), dot(m[2], *k)])
        });
        scale(pref, u)
    }
}
