//! Structured solver for screw-symmetric centrelines (uniform helix, straight rod, ring).
//!
//! A screw motion S (rotation sigma h about z with translation h cos(alpha); a translation; a
//! rotation) maps interior panel k onto k + 1 and the frame R(s) = [n b t] onto R(s + h). The
//! Stokeslet is invariant under rigid motions, so in frame components B_ij = R_i^T A_ij R_j the
//! interior-interior part is block Toeplitz in the panel index, with (3q x 3q) blocks
//! T_d (d = -(m-1)..m-1), block circulant for a closed ring. The rest is small:
//!
//! ```text
//! B = T (interior, FFT products through a block-circulant embedding of length P >= 2m - 1)
//!   + Delta (diagonal: local-coefficient changes where a(s) varies, spheroidal ends)
//!   + E (dense rows and columns of the graded end panels; caps only).
//! ```
//!
//! B kappa = R^T b is solved by GMRES, right-preconditioned by Strang's block-circulant
//! approximation of T (c_k = T_k for k <= m/2, T_{k-m} beyond; exact for a ring), inverted
//! frequency by frequency, on the interior, overwritten near each open end by the exact solve of
//! B restricted to the end panels and the first `OVERLAP` interior panels (restricted additive
//! Schwarz); K = R kappa.

use super::KrError;
use super::operator::Operator;
use super::solver::gmres;
use crate::geometry::Frame;
use crate::numerics::vec3::Mat3;
use faer::Mat;
use rayon::prelude::*;
use rustfft::num_complex::Complex64 as C64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// Interior panels added to each end region of the preconditioner.
const OVERLAP: usize = 3;

pub(crate) struct Structured {
    n: usize,
    q: usize,
    /// Interior panel run.
    run: std::ops::Range<usize>,
    frames: Vec<Frame>,
    /// Embedding length.
    p: usize,
    /// DFT of the embedded block sequence: hat[f][e1 * b + e2].
    hat: Vec<Vec<C64>>,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// Local-coefficient correction Delta_i (times diag(1, 1, 2) in frame components) per node.
    delta: Vec<f64>,
    /// End nodes (not in the interior run).
    end_nodes: Vec<usize>,
    /// B rows of the end nodes, (3 n_e) x (3 n), row-major.
    end_rows: Vec<f64>,
    /// B columns of the end nodes for interior rows, (3 n_int) x (3 n_e), row-major.
    end_cols: Vec<f64>,
    /// End regions of the preconditioner: panels, how many of them (from the end) take the
    /// region's solution, and the inverse of B restricted to them (row-major).
    regions: Vec<(Vec<usize>, Vec<usize>, Vec<f64>)>,
    /// Inverse DFT blocks of the Strang circulant, per frequency (b x b row-major).
    strang: Vec<Vec<C64>>,
    fwd_m: Arc<dyn Fft<f64>>,
    inv_m: Arc<dyn Fft<f64>>,
}

/// Inverse of a complex b x b matrix (row-major) by Gauss–Jordan with partial pivoting.
fn invert_complex(a: &[C64], b: usize) -> Option<Vec<C64>> {
    let mut m = a.to_vec();
    let mut inv = vec![C64::new(0.0, 0.0); b * b];
    for i in 0..b {
        inv[i * b + i] = C64::new(1.0, 0.0);
    }
    let scale = m.iter().map(|z| z.norm()).fold(0.0, f64::max);
    for col in 0..b {
        let piv = (col..b).max_by(|&x, &y| m[x * b + col].norm().total_cmp(&m[y * b + col].norm()))?;
        if m[piv * b + col].norm().is_nan() || m[piv * b + col].norm() <= 1e-14 * scale {
            return None;
        }
        if piv != col {
            for k in 0..b {
                m.swap(piv * b + k, col * b + k);
                inv.swap(piv * b + k, col * b + k);
            }
        }
        let d = C64::new(1.0, 0.0) / m[col * b + col];
        for k in 0..b {
            m[col * b + k] *= d;
            inv[col * b + k] *= d;
        }
        for r in 0..b {
            if r != col {
                let f = m[r * b + col];
                if f.norm() != 0.0 {
                    for k in 0..b {
                        let (mc, ic) = (m[col * b + k], inv[col * b + k]);
                        m[r * b + k] -= f * mc;
                        inv[r * b + k] -= f * ic;
                    }
                }
            }
        }
    }
    Some(inv)
}

impl std::fmt::Debug for Structured {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Structured")
            .field("n", &self.n)
            .field("q", &self.q)
            .field("p", &self.p)
            .finish_non_exhaustive()
    }
}

/// R_i^T A R_j.
fn to_frames(fi: &Frame, a: &Mat3, fj: &Frame) -> Mat3 {
    let ci = [fi.n, fi.b, fi.t];
    let cj = [fj.n, fj.b, fj.t];
    let mut out = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            let mut s = 0.0;
            for k in 0..3 {
                for l in 0..3 {
                    s += ci[r][k] * a[k][l] * cj[c][l];
                }
            }
            out[r][c] = s;
        }
    }
    out
}

impl Structured {
    pub(crate) fn new(op: &Operator) -> Result<Structured, KrError> {
        let q = op.order();
        let b = 3 * q;
        let n = op.len();
        let np = op.panels.len();
        let run = op.interior.clone();
        let m = run.len();
        let p0 = run.start;
        let frames: Vec<Frame> = op.nodes.s.iter().map(|&s| op.curve.frame(s)).collect();
        // Panel block B(P, Q) in frame components, b x b row-major.
        let panel_block = |pt: usize, ps: usize| -> Vec<f64> {
            let mut out = vec![[[0.0; 3]; 3]; q];
            let mut blk = vec![0.0; b * b];
            for li in 0..q {
                let i = pt * q + li;
                op.block(i, ps, &mut out, true);
                for (lj, a) in out.iter().enumerate() {
                    let j = ps * q + lj;
                    let f = to_frames(&frames[i], a, &frames[j]);
                    for r in 0..3 {
                        for c in 0..3 {
                            blk[(3 * li + r) * b + 3 * lj + c] = f[r][c];
                        }
                    }
                }
            }
            blk
        };
        // T_d: index d + m - 1.
        let t: Vec<Vec<f64>> = (0..2 * m - 1)
            .into_par_iter()
            .map(|k| {
                let d = k as isize - (m as isize - 1);
                if d >= 0 { panel_block(p0 + d as usize, p0) } else { panel_block(p0, p0 + (-d) as usize) }
            })
            .collect();
        let p = (2 * m - 1).next_power_of_two();
        let mut planner = FftPlanner::new();
        let fwd = planner.plan_fft_forward(p);
        let inv = planner.plan_fft_inverse(p);
        // DFT of each entry sequence.
        let mut hat = vec![vec![C64::new(0.0, 0.0); b * b]; p];
        let entries: Vec<Vec<C64>> = (0..b * b)
            .into_par_iter()
            .map(|e| {
                let mut seq = vec![C64::new(0.0, 0.0); p];
                for d in 0..m {
                    seq[d] = C64::new(t[d + m - 1][e], 0.0);
                    if d > 0 {
                        seq[p - d] = C64::new(t[m - 1 - d][e], 0.0);
                    }
                }
                fwd.process(&mut seq);
                seq
            })
            .collect();
        for (e, seq) in entries.iter().enumerate() {
            for f in 0..p {
                hat[f][e] = seq[f];
            }
        }
        // Local-coefficient correction against panel p0 (T_0 was assembled there).
        let delta: Vec<f64> = (0..n)
            .map(|i| {
                let pi = i / q;
                if run.contains(&pi) { op.nodes.c[i] - op.nodes.c[p0 * q + i % q] } else { 0.0 }
            })
            .collect();
        // Strang circulant, corrected to the local coefficients of the middle panel.
        let mid = p0 + m / 2;
        let mut t0_mid = t[m - 1].clone();
        for li in 0..q {
            let dl = delta[mid * q + li];
            for (c, k) in [(0, 1.0), (1, 1.0), (2, 2.0)] {
                t0_mid[(3 * li + c) * b + 3 * li + c] += k * dl;
            }
        }
        let fwd_m = planner.plan_fft_forward(m);
        let inv_m = planner.plan_fft_inverse(m);
        let cols_hat: Vec<Vec<C64>> = (0..b * b)
            .into_par_iter()
            .map(|e| {
                let mut seq: Vec<C64> = (0..m)
                    .map(|k| {
                        let blk = if k == 0 {
                            &t0_mid
                        } else if 2 * k <= m {
                            &t[m - 1 + k]
                        } else {
                            &t[m - 1 - (m - k)]
                        };
                        C64::new(blk[e], 0.0)
                    })
                    .collect();
                fwd_m.process(&mut seq);
                seq
            })
            .collect();
        let strang: Vec<Vec<C64>> = (0..m)
            .into_par_iter()
            .map(|f| {
                let blk: Vec<C64> = (0..b * b).map(|e| cols_hat[e][f]).collect();
                invert_complex(&blk, b).ok_or(KrError::Singular { index: f, pivot: 0.0 })
            })
            .collect::<Result<_, _>>()?;
        let end_panels: Vec<usize> = (0..np).filter(|pp| !run.contains(pp)).collect();
        let end_nodes: Vec<usize> = end_panels.iter().flat_map(|&pp| pp * q..(pp + 1) * q).collect();
        let ne = end_nodes.len();
        // End rows: all panels.
        let rows: Vec<Vec<f64>> = end_panels
            .par_iter()
            .map(|&pt| {
                let mut r = vec![0.0; b * 3 * n];
                for ps in 0..np {
                    let blk = panel_block(pt, ps);
                    for row in 0..b {
                        r[row * 3 * n + ps * b..row * 3 * n + (ps + 1) * b]
                            .copy_from_slice(&blk[row * b..(row + 1) * b]);
                    }
                }
                r
            })
            .collect();
        let end_rows: Vec<f64> = rows.concat();
        // End columns for interior rows.
        let cols: Vec<Vec<f64>> = run
            .clone()
            .into_par_iter()
            .map(|pt| {
                let mut r = vec![0.0; b * 3 * ne];
                for (k, &ps) in end_panels.iter().enumerate() {
                    let blk = panel_block(pt, ps);
                    for row in 0..b {
                        r[row * 3 * ne + k * b..row * 3 * ne + (k + 1) * b]
                            .copy_from_slice(&blk[row * b..(row + 1) * b]);
                    }
                }
                r
            })
            .collect();
        let end_cols: Vec<f64> = cols.concat();
        // End regions: end panels plus OVERLAP interior panels, exact dense inverse.
        let invert = |panels: &[usize]| -> Result<Vec<f64>, KrError> {
            let k = panels.len();
            let dim = k * b;
            let blocks: Vec<Vec<Vec<f64>>> =
                panels.par_iter().map(|&pt| panels.iter().map(|&ps| panel_block(pt, ps)).collect()).collect();
            let a = Mat::<f64>::from_fn(dim, dim, |r, c| blocks[r / b][c / b][(r % b) * b + c % b]);
            let lu = a.partial_piv_lu();
            let u = lu.U();
            for i in 0..dim {
                if !(u[(i, i)].is_finite() && u[(i, i)] != 0.0) {
                    return Err(KrError::Singular { index: i, pivot: u[(i, i)] });
                }
            }
            let inv = faer::linalg::solvers::DenseSolveCore::inverse(&lu);
            Ok((0..dim * dim).map(|x| inv[(x / dim, x % dim)]).collect())
        };
        let mut regions = Vec::new();
        if !op.closed() {
            let over = OVERLAP.min(m / 2);
            let left: Vec<usize> = (0..run.start + over).collect();
            let right: Vec<usize> = (run.end - over..np).collect();
            for (panels, keep) in [
                (left.clone(), left[..left.len() - usize::from(over > 0 && !left.is_empty())].to_vec()),
                (right.clone(), right[usize::from(over > 0 && !right.is_empty())..].to_vec()),
            ] {
                if !keep.is_empty() {
                    let inv = invert(&panels)?;
                    regions.push((panels, keep, inv));
                }
            }
        }
        Ok(Structured {
            n,
            q,
            run,
            frames,
            p,
            hat,
            fwd,
            inv,
            delta,
            end_nodes,
            end_rows,
            end_cols,
            regions,
            strang,
            fwd_m,
            inv_m,
        })
    }

    /// y = B x (frame components, node-major).
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let (q, b, p) = (self.q, 3 * self.q, self.p);
        let m = self.run.len();
        let off = self.run.start * b;
        y.iter_mut().for_each(|v| *v = 0.0);
        // Toeplitz interior.
        let zero = C64::new(0.0, 0.0);
        let mut buf = vec![zero; b * p];
        for k in 0..m {
            for e in 0..b {
                buf[e * p + k] = C64::new(x[off + k * b + e], 0.0);
            }
        }
        let mut scratch =
            vec![zero; self.fwd.get_inplace_scratch_len().max(self.inv.get_inplace_scratch_len())];
        for e in 0..b {
            self.fwd.process_with_scratch(&mut buf[e * p..(e + 1) * p], &mut scratch);
        }
        let mut xf = vec![zero; b];
        for f in 0..p {
            for e in 0..b {
                xf[e] = buf[e * p + f];
            }
            let h = &self.hat[f];
            for e1 in 0..b {
                let row = &h[e1 * b..(e1 + 1) * b];
                let mut s = zero;
                for e2 in 0..b {
                    s += row[e2] * xf[e2];
                }
                buf[e1 * p + f] = s;
            }
        }
        for e in 0..b {
            self.inv.process_with_scratch(&mut buf[e * p..(e + 1) * p], &mut scratch);
        }
        let scale = 1.0 / p as f64;
        for k in 0..m {
            for e in 0..b {
                y[off + k * b + e] = buf[e * p + k].re * scale;
            }
        }
        // Diagonal correction.
        for (i, d) in self.delta.iter().enumerate() {
            if *d != 0.0 {
                y[3 * i] += d * x[3 * i];
                y[3 * i + 1] += d * x[3 * i + 1];
                y[3 * i + 2] += 2.0 * d * x[3 * i + 2];
            }
        }
        // End rows and columns.
        let ne = self.end_nodes.len();
        if ne > 0 {
            let dim = 3 * self.n;
            let xe: Vec<f64> =
                self.end_nodes.iter().flat_map(|&i| [x[3 * i], x[3 * i + 1], x[3 * i + 2]]).collect();
            for (k, row) in self.end_cols.chunks_exact(3 * ne).enumerate() {
                y[off + k] += row.iter().zip(&xe).map(|(a, v)| a * v).sum::<f64>();
            }
            for (k, &i) in self.end_nodes.iter().enumerate() {
                for c in 0..3 {
                    let row = &self.end_rows[(3 * k + c) * dim..(3 * k + c + 1) * dim];
                    y[3 * i + c] = row.iter().zip(x).map(|(a, v)| a * v).sum();
                }
            }
        }
        let _ = q;
    }

    fn precondition(&self, x: &[f64], y: &mut [f64]) {
        let b = 3 * self.q;
        let m = self.run.len();
        let off = self.run.start * b;
        let zero = C64::new(0.0, 0.0);
        y.iter_mut().for_each(|v| *v = 0.0);
        let mut buf = vec![zero; b * m];
        for k in 0..m {
            for e in 0..b {
                buf[e * m + k] = C64::new(x[off + k * b + e], 0.0);
            }
        }
        let mut scratch =
            vec![zero; self.fwd_m.get_inplace_scratch_len().max(self.inv_m.get_inplace_scratch_len())];
        for e in 0..b {
            self.fwd_m.process_with_scratch(&mut buf[e * m..(e + 1) * m], &mut scratch);
        }
        let mut xf = vec![zero; b];
        for (f, h) in self.strang.iter().enumerate() {
            for e in 0..b {
                xf[e] = buf[e * m + f];
            }
            for e1 in 0..b {
                let row = &h[e1 * b..(e1 + 1) * b];
                buf[e1 * m + f] = row.iter().zip(&xf).fold(zero, |acc, (a, v)| acc + a * v);
            }
        }
        for e in 0..b {
            self.inv_m.process_with_scratch(&mut buf[e * m..(e + 1) * m], &mut scratch);
        }
        let scale = 1.0 / m as f64;
        for k in 0..m {
            for e in 0..b {
                y[off + k * b + e] = buf[e * m + k].re * scale;
            }
        }
        for (panels, keep, inv) in &self.regions {
            let xs: Vec<f64> =
                panels.iter().flat_map(|&pp| x[pp * b..(pp + 1) * b].iter().copied()).collect();
            let dim = xs.len();
            for (k, &pp) in panels.iter().enumerate() {
                if keep.contains(&pp) {
                    for r in 0..b {
                        let row = k * b + r;
                        y[pp * b + r] =
                            inv[row * dim..(row + 1) * dim].iter().zip(&xs).map(|(a, v)| a * v).sum();
                    }
                }
            }
        }
    }

    /// Solves A x = rhs in place (lab components, node-major); returns the GMRES iterations.
    pub(crate) fn solve(&self, rhs: &mut [f64]) -> Result<usize, KrError> {
        let w: Vec<f64> = (0..self.n)
            .flat_map(|i| {
                let f = &self.frames[i];
                f.to_frame([rhs[3 * i], rhs[3 * i + 1], rhs[3 * i + 2]])
            })
            .collect();
        let (kappa, it) = gmres(&w, |x, y| self.apply(x, y), |x, y| self.precondition(x, y))?;
        for i in 0..self.n {
            let v = self.frames[i].to_lab([kappa[3 * i], kappa[3 * i + 1], kappa[3 * i + 2]]);
            rhs[3 * i..3 * i + 3].copy_from_slice(&v);
        }
        Ok(it)
    }
}
