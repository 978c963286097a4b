//! The stage matrix of one collocation panel, factored by the structure of the Kirchhoff system.
//!
//! M = I - C with C = h (A x I) blockdiag(J_j), so block (i, j) of C_XY is h a_ij J_XY,j. The loads
//! depend on r and the frame only, and r' = d3(q), q' = q (0, Omega(q, M)) / 2, F' = -K(r, q),
//! M' = F x d3 - N(r, q): in the order (r, F, M | q) the (r, F, M) part of M is unit lower block
//! triangular,
//!
//! ```text
//! [ I      0      0    -C_rq     ]            W = L^-1 C_.q:  W_r = C_rq,
//! [ -C_Fr  I      0    -C_Fq     ]                            W_F = C_Fq + C_Fr W_r,
//! [ -C_Mr  -C_MF  I    -C_Mq     ]                            W_M = C_Mq + C_Mr W_r + C_MF W_F,
//! [ 0      0      -C_qM I - C_qq ]            S = I - C_qq - C_qM W_M        (4s x 4s),
//! ```
//!
//! so M x = b is y = L^-1 b_rFM, S x_q = b_q + C_qM y_M, x_rFM = y + W x_q, and det M = det S.
//! The Schur complement S takes a pivoted LU; the eliminated blocks have unit pivots, and their
//! growth is bounded by the products h |J| of the kinematic blocks (h nu <= 2). Each product
//! C_XY Z is formed as Sum_j h a_ij (J_XY,j Z_j): about a seventh of the flops of a dense LU of M.

use super::linalg::{dense_lu, dense_solve, with_columns};
use super::system::{Jac, NY};

/// Offsets of the groups in the state y = (r, q, F, M).
const R: usize = 0;
const Q: usize = 3;
const F: usize = 7;
const MM: usize = 10;

/// The factored stage matrix of one panel (s stages).
#[derive(Debug, Clone)]
pub(crate) struct StageLu {
    s: usize,
    /// h a_ij, s x s row-major.
    ha: Vec<f64>,
    /// Per stage: J_Fr, J_Mr, J_MF (3 x 3) and J_qM (4 x 3).
    jfr: Vec<[[f64; 3]; 3]>,
    jmr: Vec<[[f64; 3]; 3]>,
    jmf: Vec<[[f64; 3]; 3]>,
    jqm: Vec<[[f64; 3]; 4]>,
    /// Whether any load depends on r (J_Fr or J_Mr nonzero).
    on_r: bool,
    /// W, (9 s) x (4 s) row-major: rows 9 i + (r 0..3, F 3..6, M 6..9) of stage i.
    w: Vec<f64>,
    /// The panel-end weights d and Sum_i d_i W_i (9 x 4 s).
    d: Vec<f64>,
    dw: Vec<f64>,
    /// LU of S (4 s x 4 s) and its pivots.
    lu: Vec<f64>,
    piv: Vec<usize>,
}

/// The P x K block of J at rows r0.., columns c0...
fn block<const P: usize, const K: usize>(j: &Jac, r0: usize, c0: usize) -> [[f64; K]; P] {
    std::array::from_fn(|a| std::array::from_fn(|c| j[r0 + a][c0 + c]))
}

/// True when J has the zero blocks of the Kirchhoff system (loads depend on r and q only).
pub(crate) fn has_kirchhoff_structure(j: &Jac) -> bool {
    let zero = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| {
        rows.into_iter().all(|a| cols.clone().all(|c| j[a][c] == 0.0))
    };
    zero(R..Q, R..Q)
        && zero(R..Q, F..NY)
        && zero(Q..F, R..Q)
        && zero(Q..F, F..MM)
        && zero(F..MM, F..NY)
        && zero(MM..NY, MM..NY)
}

impl StageLu {
    /// Factors M = I - h (A x I) blockdiag(J_j) for the stage Jacobians `js` and the collocation
    /// matrix `a`, with the weights `d` of [`StageLu::weighted_sum`]; with the sign of det M, or
    /// None when S is singular (or not finite).
    pub fn factor(js: &[Jac], a: &[Vec<f64>], h: f64, d: &[f64]) -> Option<(Self, f64)> {
        let s = js.len();
        debug_assert!(js.iter().all(has_kirchhoff_structure));
        let nq = 4 * s;
        let ha: Vec<f64> = (0..s * s).map(|k| h * a[k / s][k % s]).collect();
        let jfr: Vec<[[f64; 3]; 3]> = js.iter().map(|j| block(j, F, R)).collect();
        let jmr: Vec<[[f64; 3]; 3]> = js.iter().map(|j| block(j, MM, R)).collect();
        let jmf: Vec<[[f64; 3]; 3]> = js.iter().map(|j| block(j, MM, F)).collect();
        let jqm: Vec<[[f64; 3]; 4]> = js.iter().map(|j| block(j, Q, MM)).collect();
        let on_r = jfr.iter().chain(&jmr).any(|b| b.iter().flatten().any(|v| *v != 0.0));
        let mut w = vec![0.0; 9 * s * nq];
        // T_k (rows of one group of stage k, 4 s columns), then W_X,i = Sum_k h a_ik T_k.
        let mut t = vec![0.0; s * 4 * nq];
        let combine = |t: &[f64], rows: usize, out: &mut [f64], out_row: usize, out_stride: usize| {
            for i in 0..s {
                for r in 0..rows {
                    let dst = &mut out[(out_stride * i + out_row + r) * nq..][..nq];
                    for k in 0..s {
                        let f = ha[i * s + k];
                        let src = &t[(rows * k + r) * nq..][..nq];
                        for (d, v) in dst.iter_mut().zip(src) {
                            *d += f * v;
                        }
                    }
                }
            }
        };
        // T_k, rows r of group X (offset x0 in y) of stage k: J_Xq,k in column block k plus
        // J_XY,k W_Y,k for the groups Y (W rows g, offset y0 in y) that X depends on.
        let build = |t: &mut [f64], w: &[f64], x0: usize, rows: usize, inputs: &[(usize, usize)]| {
            t.iter_mut().for_each(|v| *v = 0.0);
            for (k, j) in js.iter().enumerate() {
                for r in 0..rows {
                    let row = &mut t[(rows * k + r) * nq..][..nq];
                    row[4 * k..4 * k + 4].copy_from_slice(&j[x0 + r][Q..F]);
                    for &(g, y0) in inputs {
                        for m in 0..3 {
                            let f = j[x0 + r][y0 + m];
                            if f != 0.0 {
                                let src = &w[(9 * k + g + m) * nq..][..nq];
                                for (d, v) in row.iter_mut().zip(src) {
                                    *d += f * v;
                                }
                            }
                        }
                    }
                }
            }
        };
        // W_r = C_rq, W_F = C_Fq + C_Fr W_r, W_M = C_Mq + C_Mr W_r + C_MF W_F.
        for (g, x0, inputs) in [(0, R, &[][..]), (3, F, &[(0, R)][..]), (6, MM, &[(0, R), (3, F)][..])] {
            build(&mut t, &w, x0, 3, inputs);
            combine(&t, 3, &mut w, g, 9);
        }
        // S = I - C_qq - C_qM W_M.
        build(&mut t, &w, Q, 4, &[(6, MM)]);
        let mut lu = vec![0.0; nq * nq];
        combine(&t, 4, &mut lu, 0, 4);
        for (i, v) in lu.iter_mut().enumerate() {
            *v = if i / nq == i % nq { 1.0 } else { 0.0 } - *v;
        }
        let mut piv = vec![0; nq];
        let sign = dense_lu(&mut lu, nq, &mut piv)?;
        let mut dw = vec![0.0; 9 * nq];
        for (i, di) in d.iter().enumerate() {
            for (o, v) in dw.iter_mut().zip(&w[9 * i * nq..9 * (i + 1) * nq]) {
                *o += di * v;
            }
        }
        Some((StageLu { s, ha, jfr, jmr, jmf, jqm, on_r, w, d: d.to_vec(), dw, lu, piv }, sign))
    }

    /// Solves M X = B in place; B has 13 s rows in the state layout (row 13 i + component of
    /// stage i) and m columns, row-major.
    #[cfg(test)]
    pub fn solve(&self, b: &mut [f64], m: usize) {
        self.reduce(b, m);
        self.expand(b, m);
    }

    /// The reduced solution of M X = B in place: x_q in the q rows, y = L^-1 b_rFM in the
    /// others ([`StageLu::expand`] adds W x_q to them).
    pub fn reduce(&self, b: &mut [f64], m: usize) {
        with_columns!(m => self.reduce_in(b, m))
    }

    #[inline(always)]
    fn reduce_in(&self, b: &mut [f64], m: usize) {
        let s = self.s;
        let nq = 4 * s;
        let row = |i: usize, c: usize| (NY * i + c) * m;
        // t_k = J_XY,k y_Y,k for one group (3 or 4 rows), then rows X of stage i += Sum_k h a_ik t_k.
        let mut t = vec![0.0; 4 * s * m];
        let add = |b: &mut [f64], t: &[f64], rows: usize, x0: usize| {
            for i in 0..s {
                for r in 0..rows {
                    let dst = &mut b[row(i, x0 + r)..][..m];
                    for k in 0..s {
                        let f = self.ha[i * s + k];
                        for (d, v) in dst.iter_mut().zip(&t[(rows * k + r) * m..][..m]) {
                            *d += f * v;
                        }
                    }
                }
            }
        };
        // mat (P x 3) times the group at y0 of stage k into t rows P k.
        #[inline(always)]
        fn apply<const P: usize>(
            mat: &[[f64; 3]; P],
            b: &[f64],
            y: usize,
            m: usize,
            t: &mut [f64],
            tk: usize,
        ) {
            for r in 0..P {
                let dst = &mut t[(tk + r) * m..][..m];
                for (col, f) in mat[r].iter().enumerate() {
                    if *f != 0.0 {
                        for (d, v) in dst.iter_mut().zip(&b[y + col * m..y + (col + 1) * m]) {
                            *d += f * v;
                        }
                    }
                }
            }
        }
        if self.on_r {
            t.iter_mut().for_each(|v| *v = 0.0);
            for k in 0..s {
                apply(&self.jfr[k], b, row(k, R), m, &mut t, 3 * k);
            }
            add(b, &t, 3, F);
        }
        t.iter_mut().for_each(|v| *v = 0.0);
        for k in 0..s {
            apply(&self.jmf[k], b, row(k, F), m, &mut t, 3 * k);
            if self.on_r {
                apply(&self.jmr[k], b, row(k, R), m, &mut t, 3 * k);
            }
        }
        add(b, &t, 3, MM);
        t.iter_mut().for_each(|v| *v = 0.0);
        for k in 0..s {
            apply(&self.jqm[k], b, row(k, MM), m, &mut t, 4 * k);
        }
        add(b, &t, 4, Q);
        // S x_q = b_q.
        let mut xq = self.gather_q(b, m);
        dense_solve(&self.lu, nq, &self.piv, &mut xq, m);
        for k in 0..s {
            b[row(k, Q)..row(k, Q) + 4 * m].copy_from_slice(&xq[4 * k * m..(4 * k + 4) * m]);
        }
    }

    /// The q rows of the 13 s x m `b`, stage after stage (4 s x m).
    #[inline(always)]
    fn gather_q(&self, b: &[f64], m: usize) -> Vec<f64> {
        let mut xq = vec![0.0; 4 * self.s * m];
        for (k, dst) in xq.chunks_exact_mut(4 * m).enumerate() {
            dst.copy_from_slice(&b[(NY * k + Q) * m..(NY * k + Q + 4) * m]);
        }
        xq
    }

    /// x_rFM = y + W x_q: the solution from the reduced one.
    pub fn expand(&self, b: &mut [f64], m: usize) {
        with_columns!(m => self.expand_in(b, m))
    }

    #[inline(always)]
    fn expand_in(&self, b: &mut [f64], m: usize) {
        let s = self.s;
        let nq = 4 * s;
        let row = |i: usize, c: usize| (NY * i + c) * m;
        let xq = self.gather_q(b, m);
        for i in 0..s {
            for (g, x0) in [(0, R), (3, F), (6, MM)] {
                for r in 0..3 {
                    let wr = &self.w[(9 * i + g + r) * nq..][..nq];
                    let dst = &mut b[row(i, x0 + r)..][..m];
                    for (f, src) in wr.iter().zip(xq.chunks_exact(m)) {
                        for (d, v) in dst.iter_mut().zip(src) {
                            *d += f * v;
                        }
                    }
                }
            }
        }
    }

    /// Sum_i d_i X_i (13 x m, row-major) from the reduced solution of [`StageLu::reduce`], d the
    /// weights given to [`StageLu::factor`]: Sum_i d_i y_i + (Sum_i d_i W_i) x_q in the r, F, M
    /// rows.
    pub fn weighted_sum(&self, b: &[f64], m: usize) -> Vec<f64> {
        with_columns!(m => self.weighted_sum_in(b, m))
    }

    #[inline(always)]
    fn weighted_sum_in(&self, b: &[f64], m: usize) -> Vec<f64> {
        let nq = 4 * self.s;
        let mut out = vec![0.0; NY * m];
        for (i, di) in self.d.iter().enumerate() {
            for (o, v) in out.iter_mut().zip(&b[NY * i * m..NY * (i + 1) * m]) {
                *o += di * v;
            }
        }
        for (g, x0) in [(0, R), (3, F), (6, MM)] {
            for r in 0..3 {
                let dst = &mut out[(x0 + r) * m..][..m];
                for (k, f) in self.dw[(g + r) * nq..][..nq].iter().enumerate() {
                    // Column 4 k' + c of x_q is row 13 k' + 3 + c of b.
                    let src = &b[(NY * (k / 4) + Q + k % 4) * m..][..m];
                    for (o, v) in dst.iter_mut().zip(src) {
                        *o += f * v;
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::nonlinear::gauss::Tableau;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }

    /// A Jacobian with the Kirchhoff zero blocks; `load_r` scales dK/dr, dN/dr (0: loads that do
    /// not depend on r; 1e6: the drag of a short implicit time step).
    fn jacobian(seed: &mut u64, load_r: f64) -> Jac {
        let mut j = [[0.0; NY]; NY];
        let mut fill = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>, scale: f64| {
            for a in rows {
                for c in cols.clone() {
                    j[a][c] = scale * lcg(seed);
                }
            }
        };
        fill(R..Q, Q..F, 2.0);
        fill(Q..F, Q..F, 2.0);
        fill(Q..F, MM..NY, 2.0);
        fill(F..MM, R..Q, load_r);
        fill(F..MM, Q..F, 3.0);
        fill(MM..NY, R..Q, load_r);
        fill(MM..NY, Q..F, 3.0);
        fill(MM..NY, F..MM, 2.0);
        j
    }

    /// The dense stage matrix I - h (A x I) blockdiag(J_j), row-major.
    fn dense(js: &[Jac], a: &[Vec<f64>], h: f64) -> Vec<f64> {
        let s = js.len();
        let n = NY * s;
        let mut m = vec![0.0; n * n];
        for i in 0..s {
            for j in 0..s {
                for r in 0..NY {
                    for c in 0..NY {
                        m[(NY * i + r) * n + NY * j + c] = -h * a[i][j] * js[j][r][c];
                    }
                }
            }
        }
        for i in 0..n {
            m[i * n + i] += 1.0;
        }
        m
    }

    /// The structured factorisation solves like a dense pivoted LU of the assembled stage
    /// matrix (the oracle), with the same determinant sign, for loads with and without r
    /// dependence, stiff ones and several stage counts.
    #[test]
    fn structured_stage_solve_matches_the_dense_lu() {
        let mut seed = 5;
        for (stages, h, load_r) in
            [(6, 0.25, 0.0), (6, 0.25, 1.0), (6, 0.1, 1e6), (4, 0.4, 3.0), (1, 0.5, 1.0), (3, 0.02, 1e8)]
        {
            for _ in 0..4 {
                let tab = Tableau::gauss(stages);
                let js: Vec<Jac> = (0..stages).map(|_| jacobian(&mut seed, load_r)).collect();
                let n = NY * stages;
                let m = 15;
                let b: Vec<f64> = (0..n * m).map(|_| lcg(&mut seed)).collect();
                let mut lu = dense(&js, &tab.a, h);
                let mut piv = vec![0; n];
                let sign = dense_lu(&mut lu, n, &mut piv).unwrap();
                let mut x = b.clone();
                dense_solve(&lu, n, &piv, &mut x, m);
                let d: Vec<f64> = (0..stages).map(|_| lcg(&mut seed)).collect();
                let (f, fsign) = StageLu::factor(&js, &tab.a, h, &d).unwrap();
                let mut y = b.clone();
                f.solve(&mut y, m);
                assert_eq!(sign, fsign, "s = {stages}, h = {h}, load_r = {load_r}");
                let scale = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for i in 0..n * m {
                    assert!(
                        (x[i] - y[i]).abs() < 1e-11 * scale,
                        "s = {stages}, load_r = {load_r}, {i}: {} vs {}",
                        x[i],
                        y[i]
                    );
                }
                // The weighted sum of the stage blocks from the reduced solution.
                let mut red = b.clone();
                f.reduce(&mut red, m);
                let sum = f.weighted_sum(&red, m);
                for r in 0..NY * m {
                    let want: f64 = (0..stages).map(|i| d[i] * x[NY * i * m + r]).sum();
                    assert!((sum[r] - want).abs() < 1e-11 * scale, "weighted {r}: {} vs {want}", sum[r]);
                }
                // One right-hand side.
                let mut x1: Vec<f64> = (0..n).map(|i| b[m * i]).collect();
                let mut y1 = x1.clone();
                dense_solve(&lu, n, &piv, &mut x1, 1);
                f.solve(&mut y1, 1);
                for i in 0..n {
                    assert!((x1[i] - y1[i]).abs() < 1e-11 * scale, "{i}: {} vs {}", x1[i], y1[i]);
                }
            }
        }
    }

    #[test]
    fn singular_schur_complement_is_reported() {
        // J = 0 except q' = q / h-scaled so that I - C_qq is singular for one stage: a_11 = 1/2.
        let tab = Tableau::gauss(1);
        let mut j = [[0.0; NY]; NY];
        for c in 0..4 {
            j[Q + c][Q + c] = 2.0;
        }
        assert!(StageLu::factor(&[j], &tab.a, 1.0, &[1.0]).is_none());
        assert!(has_kirchhoff_structure(&j));
        j[R][F] = 1.0;
        assert!(!has_kirchhoff_structure(&j));
    }
}
