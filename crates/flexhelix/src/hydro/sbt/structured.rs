//! Structured solver for centrelines with a screw symmetry.
//!
//! When one rigid motion S maps segment k onto segment k+1 for every k (a uniformly cut helix:
//! rotation by sigma h about z with translation h cos(alpha) along z; a straight rod; a ring),
//! the Stokeslet and doublet kernels of Eq. (19) are invariant under S, so in segment-frame
//! components the system of Eq. (20),
//!
//! ```text
//! B_jk = R_j^T Q_jk R_k = T_{j-k},   R_k = [n_k b_k t_k],   B kappa = R^T v,   K_k = R_k kappa_k,
//! ```
//!
//! is block Toeplitz with 2N - 1 distinct 3 x 3 blocks T_d. Only those are assembled (O(N)).
//! B kappa = w is solved by restarted GMRES with products B x computed through a block-circulant
//! embedding of size P >= 2N - 1 and FFTs (O(N log N) per product), right-preconditioned by
//! Strang's block-circulant approximation (c_d = T_d for |d| <= N/2, wrapped), which is
//! inverted exactly, frequency by frequency. Memory is O(N).
//!
//! Two real right-hand sides travel together as one complex one (B is real), so the six columns
//! of the resistance matrix cost three solves.

use crate::geometry::Frame;
use crate::geometry::{Centreline, Segment};
use crate::numerics::vec3::{Mat3, Vec3, norm, sub};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;
use rustfft::num_complex::Complex64 as C64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

type CMat3 = [[C64; 3]; 3];

/// Relative residual ||w - B kappa|| / ||w|| at which GMRES stops.
pub(crate) const GMRES_TOL: f64 = 1e-14;
/// Krylov dimension before a restart.
const RESTART: usize = 40;
/// Most GMRES iterations in all; beyond this the caller falls back to the dense LU.
const MAX_ITERATIONS: usize = 400;
/// Relative tolerance of the symmetry check, on frames and on positions (per unit length).
const SYMMETRY_TOL: f64 = 1e-12;

/// True when one rigid motion maps every segment onto the next (frames, ends and lengths).
pub fn is_screw_symmetric(c: &Centreline) -> bool {
    let segs = c.segments();
    if segs.len() < 2 {
        return true;
    }
    let scale = c.length() + segs.iter().map(|s| norm(s.mid)).fold(0.0, f64::max);
    let rot = |a: &Segment, b: &Segment| -> Mat3 {
        // S = R_b R_a^T.
        let (fa, fb) = (frame_columns(a), frame_columns(b));
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| fb[i][k] * fa[j][k]).sum();
            }
        }
        m
    };
    let s0 = rot(&segs[0], &segs[1]);
    let t0 = sub(segs[1].mid, crate::numerics::vec3::mat_vec(&s0, segs[0].mid));
    let h0 = segs[0].length;
    segs.windows(2).all(|w| {
        let s = rot(&w[0], &w[1]);
        let same_rot = (0..3).all(|i| (0..3).all(|j| (s[i][j] - s0[i][j]).abs() <= SYMMETRY_TOL));
        let image = |p: Vec3| crate::numerics::vec3::add(crate::numerics::vec3::mat_vec(&s0, p), t0);
        let close = |p: Vec3, q: Vec3| norm(sub(p, q)) <= SYMMETRY_TOL * scale;
        same_rot
            && (w[1].length - h0).abs() <= SYMMETRY_TOL * h0
            && close(image(w[0].start), w[1].start)
            && close(image(w[0].end), w[1].end)
    })
}

/// Rows of R = [n b t]: m[i][k] = component i of frame vector k.
fn frame_columns(s: &Segment) -> Mat3 {
    let (n, b, t) = (s.normal, s.binormal, s.tangent);
    [[n[0], b[0], t[0]], [n[1], b[1], t[1]], [n[2], b[2], t[2]]]
}

/// R_j^T Q R_k.
fn to_segment_frames(tgt: &Segment, q: &Mat3, src: &Segment) -> Mat3 {
    let (rj, rk) = (frame_columns(tgt), frame_columns(src));
    let mut qr = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            qr[i][j] = (0..3).map(|l| q[i][l] * rk[l][j]).sum();
        }
    }
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|l| rj[l][i] * qr[l][j]).sum();
        }
    }
    out
}

fn inverse(m: &CMat3) -> Option<CMat3> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let cof = [[c(0, 0), c(0, 1), c(0, 2)], [c(1, 0), c(1, 1), c(1, 2)], [c(2, 0), c(2, 1), c(2, 2)]];
    let det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    let scale: f64 = m.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
    if !(det.norm().is_finite() && det.norm() > 1e-13 * scale * scale * scale) {
        return None;
    }
    let mut inv = [[C64::new(0.0, 0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            inv[i][j] = cof[j][i] / det;
        }
    }
    Some(inv)
}

/// y = M x, or M^H x.
#[inline]
fn apply3(m: &CMat3, x: [C64; 3], hermitian: bool) -> [C64; 3] {
    let mut y = [C64::new(0.0, 0.0); 3];
    for i in 0..3 {
        for j in 0..3 {
            y[i] += if hermitian { m[j][i].conj() } else { m[i][j] } * x[j];
        }
    }
    y
}

/// DFTs (length `len`) of the nine component sequences of a block sequence c_m, m = 0..len.
fn block_dft(c: &[Mat3], fft: &dyn Fft<f64>) -> Vec<CMat3> {
    let len = c.len();
    let mut buf = vec![C64::new(0.0, 0.0); 9 * len];
    for (m, b) in c.iter().enumerate() {
        for i in 0..3 {
            for j in 0..3 {
                buf[(3 * i + j) * len + m] = C64::new(b[i][j], 0.0);
            }
        }
    }
    fft.process(&mut buf);
    (0..len)
        .map(|f| {
            let mut h = [[C64::new(0.0, 0.0); 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    h[i][j] = buf[(3 * i + j) * len + f];
                }
            }
            h
        })
        .collect()
}

/// Buffers of one solve (FFT data and scratch), reused across products.
#[derive(Debug, Default)]
struct Workspace {
    data: Vec<C64>,
    scratch: Vec<C64>,
}

/// A block-circulant operator of period `len` given by the DFT of its first block column:
/// y = C x or C^T x for x of length n <= len (zero-padded), via FFTs.
struct Circulant {
    len: usize,
    hat: Vec<CMat3>,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
}

impl std::fmt::Debug for Circulant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Circulant").field("len", &self.len).finish_non_exhaustive()
    }
}

impl Circulant {
    fn new(first_column: &[Mat3], planner: &mut FftPlanner<f64>) -> Self {
        let len = first_column.len();
        let forward = planner.plan_fft_forward(len);
        let inverse = planner.plan_fft_inverse(len);
        let hat = block_dft(first_column, forward.as_ref());
        Circulant { len, hat, forward, inverse }
    }

    /// The inverse operator, if every frequency block is invertible.
    fn inverted(&self) -> Option<Self> {
        let hat = self.hat.iter().map(inverse).collect::<Option<Vec<_>>>()?;
        Some(Circulant { len: self.len, hat, forward: self.forward.clone(), inverse: self.inverse.clone() })
    }

    /// y[c n + k] = (C x)_k (component-major vectors of n blocks), or C^T x if `transpose`
    /// (C real: the DFT blocks of C^T are the conjugate transposes of those of C).
    fn apply(&self, x: &[C64], y: &mut [C64], n: usize, transpose: bool, work: &mut Workspace) {
        let p = self.len;
        let zero = C64::new(0.0, 0.0);
        let (buf, scratch) = (&mut work.data, &mut work.scratch);
        buf.resize(3 * p, zero);
        for c in 0..3 {
            buf[c * p..c * p + n].copy_from_slice(&x[c * n..(c + 1) * n]);
            buf[c * p + n..(c + 1) * p].fill(zero);
        }
        let need = self.forward.get_inplace_scratch_len().max(self.inverse.get_inplace_scratch_len());
        scratch.resize(need, zero);
        self.forward.process_with_scratch(buf, scratch);
        for (f, h) in self.hat.iter().enumerate() {
            let v = apply3(h, [buf[f], buf[p + f], buf[2 * p + f]], transpose);
            for c in 0..3 {
                buf[c * p + f] = v[c];
            }
        }
        self.inverse.process_with_scratch(buf, scratch);
        let inv = 1.0 / p as f64;
        for c in 0..3 {
            for k in 0..n {
                y[c * n + k] = buf[c * p + k] * inv;
            }
        }
    }
}

/// The assembled Toeplitz blocks, the FFT embedding and the preconditioner of one problem.
#[derive(Debug)]
pub(crate) struct Structured {
    n: usize,
    frames: Vec<Frame>,
    embedding: Circulant,
    preconditioner: Circulant,
    /// ||B||_1 in segment frames.
    norm1: f64,
}

impl Structured {
    /// Assembles T_d, d = -(N-1)..=(N-1), with `block(target, source)` = Q_jk (lab components),
    /// and prepares the FFTs; None when the preconditioner is singular.
    pub(crate) fn new(
        centreline: &Centreline,
        block: impl Fn(&Segment, &Segment) -> Mat3 + Sync,
    ) -> Option<Self> {
        let segs = centreline.segments();
        let n = segs.len();
        // t[d + n - 1] = T_d: T_d = B_{d,0} for d >= 0, B_{0,-d} for d < 0.
        let t: Vec<Mat3> = (0..2 * n - 1)
            .into_par_iter()
            .map(|i| {
                let (j, k) = if i + 1 >= n { (i + 1 - n, 0) } else { (0, n - 1 - i) };
                to_segment_frames(&segs[j], &block(&segs[j], &segs[k]), &segs[k])
            })
            .collect();
        let td = |d: isize| &t[(d + n as isize - 1) as usize];
        // ||B||_1: column (k, j) sums |T_d[i][j]| over d = -k..=N-1-k (prefix sums, O(N)).
        let mut prefix = vec![[0.0; 3]; 2 * n];
        for (i, b) in t.iter().enumerate() {
            for j in 0..3 {
                prefix[i + 1][j] = prefix[i][j] + (0..3).map(|r| b[r][j].abs()).sum::<f64>();
            }
        }
        let norm1 = (0..n)
            .flat_map(|k| (0..3).map(move |j| (k, j)))
            .map(|(k, j)| prefix[2 * n - 1 - k][j] - prefix[n - 1 - k][j])
            .fold(0.0, f64::max);
        let mut planner = FftPlanner::new();
        let p = (2 * n - 1).next_power_of_two();
        let zero = [[0.0; 3]; 3];
        let mut embed = vec![zero; p];
        for d in 0..n {
            embed[d] = *td(d as isize);
            if d > 0 {
                embed[p - d] = *td(-(d as isize));
            }
        }
        let embedding = Circulant::new(&embed, &mut planner);
        // Strang: s_m = T_m for m <= N/2, T_{m-N} beyond.
        let strang: Vec<Mat3> =
            (0..n).map(|m| if 2 * m <= n { *td(m as isize) } else { *td(m as isize - n as isize) }).collect();
        let preconditioner = Circulant::new(&strang, &mut planner).inverted()?;
        let frames = segs.iter().map(Segment::frame).collect();
        Some(Structured { n, frames, embedding, preconditioner, norm1 })
    }

    pub(crate) fn norm1(&self) -> f64 {
        self.norm1
    }

    /// Solves B kappa = w (or B^T kappa = w) for a complex right-hand side in segment-frame,
    /// component-major layout; returns the GMRES iterations, or None without convergence.
    pub(crate) fn solve(&self, w: &[C64], transpose: bool) -> Option<(Vec<C64>, usize)> {
        gmres(
            w,
            |x, y, buf| self.embedding.apply(x, y, self.n, transpose, buf),
            |x, y, buf| self.preconditioner.apply(x, y, self.n, transpose, buf),
        )
    }

    /// Solves Q K = v for real lab-frame right-hand sides given as (rows 3k + i) column slices,
    /// two at a time; None if GMRES fails on any.
    pub(crate) fn solve_columns(&self, columns: &mut [Vec<f64>], transpose: bool) -> Option<usize> {
        let n = self.n;
        let results: Vec<Option<usize>> = columns
            .par_chunks_mut(2)
            .map(|pair| {
                let mut w = vec![C64::new(0.0, 0.0); 3 * n];
                for (k, f) in self.frames.iter().enumerate() {
                    let get = |col: &Vec<f64>| f.to_frame([col[3 * k], col[3 * k + 1], col[3 * k + 2]]);
                    let re = get(&pair[0]);
                    let im = if pair.len() > 1 { get(&pair[1]) } else { [0.0; 3] };
                    for c in 0..3 {
                        w[c * n + k] = C64::new(re[c], im[c]);
                    }
                }
                let (kappa, iters) = self.solve(&w, transpose)?;
                for (k, f) in self.frames.iter().enumerate() {
                    let re = f.to_lab([kappa[k].re, kappa[n + k].re, kappa[2 * n + k].re]);
                    let im = f.to_lab([kappa[k].im, kappa[n + k].im, kappa[2 * n + k].im]);
                    for c in 0..3 {
                        pair[0][3 * k + c] = re[c];
                        if pair.len() > 1 {
                            pair[1][3 * k + c] = im[c];
                        }
                    }
                }
                Some(iters)
            })
            .collect();
        results.into_iter().try_fold(0, |acc, r| r.map(|i| acc.max(i)))
    }
}

fn norm2(x: &[C64]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// Right-preconditioned restarted GMRES (modified Gram-Schmidt, complex Givens rotations) for
/// A x = b with A applied by `op` and the preconditioner M^-1 by `pc`. Starts from x = 0.
fn gmres(
    b: &[C64],
    op: impl Fn(&[C64], &mut [C64], &mut Workspace),
    pc: impl Fn(&[C64], &mut [C64], &mut Workspace),
) -> Option<(Vec<C64>, usize)> {
    let dim = b.len();
    let zero = C64::new(0.0, 0.0);
    let mut x = vec![zero; dim];
    let bnorm = norm2(b);
    if bnorm == 0.0 {
        return Some((x, 0));
    }
    let target = GMRES_TOL * bnorm;
    let mut buf = Workspace::default();
    let mut r = b.to_vec();
    let mut z = vec![zero; dim];
    let mut w = vec![zero; dim];
    let mut iterations = 0;
    let mut best = f64::INFINITY;
    loop {
        let beta = norm2(&r);
        if !beta.is_finite() {
            return None;
        }
        if beta <= target {
            return Some((x, iterations));
        }
        // A restart that gains less than a factor 2 means rounding has taken over.
        if beta > 0.5 * best || iterations >= MAX_ITERATIONS {
            return (beta <= 1e3 * target).then_some((x, iterations));
        }
        best = beta;
        // Krylov basis, column-major dim x (RESTART + 1).
        let mut v: Vec<C64> = Vec::with_capacity(dim * (RESTART + 1));
        v.extend(r.iter().map(|c| c / beta));
        let mut h = vec![[zero; RESTART + 1]; RESTART];
        let mut cs = [0.0; RESTART];
        let mut sn = [zero; RESTART];
        let mut g = [zero; RESTART + 1];
        g[0] = C64::new(beta, 0.0);
        let mut used = 0;
        for j in 0..RESTART {
            pc(&v[j * dim..(j + 1) * dim], &mut z, &mut buf);
            op(&z, &mut w, &mut buf);
            // Classical Gram-Schmidt twice (as accurate as modified, and matrix-vector products).
            let basis = MatRef::from_column_major_slice(&v[..(j + 1) * dim], dim, j + 1);
            let mut coef = [zero; RESTART + 1];
            for _ in 0..2 {
                let mut c = MatMut::from_column_major_slice_mut(&mut coef[..j + 1], j + 1, 1);
                let wm = MatRef::from_column_major_slice(&w, dim, 1);
                matmul(c.as_mut(), Accum::Replace, basis.adjoint(), wm, C64::new(1.0, 0.0), Par::Seq);
                let wm = MatMut::from_column_major_slice_mut(&mut w, dim, 1);
                matmul(wm, Accum::Add, basis, c.as_ref(), C64::new(-1.0, 0.0), Par::Seq);
                for i in 0..=j {
                    h[j][i] += coef[i];
                }
            }
            let hn = norm2(&w);
            h[j][j + 1] = C64::new(hn, 0.0);
            for i in 0..j {
                let (a, bb) = (h[j][i], h[j][i + 1]);
                h[j][i] = cs[i] * a + sn[i] * bb;
                h[j][i + 1] = -sn[i].conj() * a + cs[i] * bb;
            }
            let (a, bb) = (h[j][j], h[j][j + 1]);
            let t = (a.norm_sqr() + bb.norm_sqr()).sqrt();
            if t == 0.0 || !t.is_finite() {
                return None;
            }
            if a.norm() == 0.0 {
                cs[j] = 0.0;
                sn[j] = C64::new(1.0, 0.0);
            } else {
                cs[j] = a.norm() / t;
                sn[j] = a / a.norm() * bb.conj() / t;
            }
            h[j][j] = cs[j] * a + sn[j] * bb;
            h[j][j + 1] = zero;
            g[j + 1] = -sn[j].conj() * g[j];
            g[j] *= cs[j];
            used = j + 1;
            iterations += 1;
            if g[j + 1].norm() <= target || iterations >= MAX_ITERATIONS || hn == 0.0 {
                break;
            }
            v.extend(w.iter().map(|c| c / hn));
        }
        // y = H^-1 g (upper triangular), x += M^-1 V y.
        let mut y = [zero; RESTART];
        for i in (0..used).rev() {
            let mut s = g[i];
            for k in i + 1..used {
                s -= h[k][i] * y[k];
            }
            y[i] = s / h[i][i];
        }
        w.iter_mut().for_each(|c| *c = zero);
        for (i, vi) in v.chunks_exact(dim).enumerate().take(used) {
            w.iter_mut().zip(vi).for_each(|(wk, vk)| *wk += y[i] * vk);
        }
        pc(&w, &mut z, &mut buf);
        x.iter_mut().zip(&z).for_each(|(xk, zk)| *xk += zk);
        // True residual.
        op(&x, &mut w, &mut buf);
        r.iter_mut().zip(b.iter().zip(&w)).for_each(|(rk, (bk, wk))| *rk = bk - wk);
    }
}
