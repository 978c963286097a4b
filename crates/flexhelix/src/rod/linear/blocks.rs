//! Block lower-triangular matrices of 3 x 3 blocks and their exponential.
//!
//! The rod generator G is block lower triangular in the dependency order
//! loads -> F -> M -> J -> D, and so are all its powers and the Pade quotient. Only the lower
//! blocks are stored, with a mask of the blocks that are structurally nonzero; products skip the
//! zero blocks (whole 3 x 3 blocks, so the inner loops have no data-dependent branches).
//!
//! Every diagonal block commutes with the generator of rotations about z (the diagonal blocks
//! of G are -[Omega0]x h = sigma h [[0, 1, 0], [-1, 0, 0], [0, 0, 0]] in the (n, w, z) basis, or
//! zero): it has the form [[a, b, 0], [-b, a, 0], [0, 0, c]]. Such matrices form a commutative
//! algebra closed under sums, products and inverses, so all diagonal blocks met below keep the
//! form, and products with them cost 6 or 15 multiplications instead of 27.
//!
//! exp(A) is Higham's scaling and squaring with the [m/m] Pade approximant, m in {3, 5, 7, 9, 13}
//! chosen from ||A||_1 (Higham, SIAM J. Matrix Anal. Appl. 26, 1179 (2005), Table 2.3). The
//! denominator V - U is block lower triangular with well-conditioned diagonal blocks (polynomials
//! in the skew block -[Omega0]x h of bounded norm), so it is solved by block forward substitution.

pub(crate) type M3 = [[f64; 3]; 3];
pub(crate) const ZERO3: M3 = [[0.0; 3]; 3];
pub(crate) const ID3: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Index of block (i, j), j <= i, in the packed lower triangle.
#[inline(always)]
const fn tri(i: usize, j: usize) -> usize {
    i * (i + 1) / 2 + j
}

/// acc += a b.
#[inline(always)]
fn mac(acc: &mut M3, a: &M3, b: &M3) {
    for i in 0..3 {
        for k in 0..3 {
            let aik = a[i][k];
            for j in 0..3 {
                acc[i][j] += aik * b[k][j];
            }
        }
    }
}

/// Whether m = [[a, b, 0], [-b, a, 0], [0, 0, c]] (the form of every diagonal block).
pub(crate) fn is_axial(m: &M3) -> bool {
    m[0][0] == m[1][1]
        && m[0][1] == -m[1][0]
        && m[0][2] == 0.0
        && m[1][2] == 0.0
        && m[2][0] == 0.0
        && m[2][1] == 0.0
}

/// x y for x, y of the axial form.
#[inline(always)]
fn axial_mul(x: &M3, y: &M3) -> M3 {
    let (a1, b1, c1) = (x[0][0], x[0][1], x[2][2]);
    let (a2, b2, c2) = (y[0][0], y[0][1], y[2][2]);
    let (a, b) = (a1 * a2 - b1 * b2, a1 * b2 + b1 * a2);
    [[a, b, 0.0], [-b, a, 0.0], [0.0, 0.0, c1 * c2]]
}

/// Inverse of the axial form.
#[inline(always)]
fn axial_inv(x: &M3) -> M3 {
    let (a, b, c) = (x[0][0], x[0][1], x[2][2]);
    let d = a * a + b * b;
    let (a, b) = (a / d, -b / d);
    [[a, b, 0.0], [-b, a, 0.0], [0.0, 0.0, 1.0 / c]]
}

/// acc += d x for d of the axial form.
#[inline(always)]
fn mac_left(acc: &mut M3, d: &M3, x: &M3) {
    let (a, b, c) = (d[0][0], d[0][1], d[2][2]);
    for j in 0..3 {
        acc[0][j] += a * x[0][j] + b * x[1][j];
        acc[1][j] += a * x[1][j] - b * x[0][j];
        acc[2][j] += c * x[2][j];
    }
}

/// acc += x d for d of the axial form.
#[inline(always)]
fn mac_right(acc: &mut M3, x: &M3, d: &M3) {
    let (a, b, c) = (d[0][0], d[0][1], d[2][2]);
    for i in 0..3 {
        acc[i][0] += x[i][0] * a - x[i][1] * b;
        acc[i][1] += x[i][0] * b + x[i][1] * a;
        acc[i][2] += x[i][2] * c;
    }
}

/// A block lower-triangular matrix of NB x NB blocks of size 3; T = NB (NB + 1) / 2.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockTri<const NB: usize, const T: usize> {
    /// Bit tri(i, j) set when block (i, j) may be nonzero.
    nz: u64,
    b: [M3; T],
}

impl<const NB: usize, const T: usize> BlockTri<NB, T> {
    pub(crate) fn zero() -> Self {
        debug_assert_eq!(T, NB * (NB + 1) / 2);
        BlockTri { nz: 0, b: [ZERO3; T] }
    }

    pub(crate) fn set(&mut self, i: usize, j: usize, m: M3) {
        debug_assert!(i != j || is_axial(&m), "diagonal block {m:?} is not of the axial form");
        self.b[tri(i, j)] = m;
        self.nz |= 1 << tri(i, j);
    }

    /// Block (i, j), j <= i, or None when structurally zero.
    pub(crate) fn get(&self, i: usize, j: usize) -> Option<&M3> {
        if self.has(i, j) { Some(&self.b[tri(i, j)]) } else { None }
    }

    #[inline(always)]
    fn has(&self, i: usize, j: usize) -> bool {
        (self.nz >> tri(i, j)) & 1 == 1
    }

    fn mul(&self, o: &Self) -> Self {
        let mut c = Self::zero();
        self.mul_into(o, &mut c);
        c
    }

    /// c = self o (every block of c is written).
    fn mul_into(&self, o: &Self, c: &mut Self) {
        c.nz = 0;
        for i in 0..NB {
            let mut acc = ZERO3;
            if self.has(i, i) && o.has(i, i) {
                acc = axial_mul(&self.b[tri(i, i)], &o.b[tri(i, i)]);
                c.nz |= 1 << tri(i, i);
            }
            c.b[tri(i, i)] = acc;
            for j in 0..i {
                let mut acc = ZERO3;
                let mut any = false;
                if o.has(j, j) && self.has(i, j) {
                    mac_right(&mut acc, &self.b[tri(i, j)], &o.b[tri(j, j)]);
                    any = true;
                }
                for k in j + 1..i {
                    if self.has(i, k) && o.has(k, j) {
                        mac(&mut acc, &self.b[tri(i, k)], &o.b[tri(k, j)]);
                        any = true;
                    }
                }
                if self.has(i, i) && o.has(i, j) {
                    mac_left(&mut acc, &self.b[tri(i, i)], &o.b[tri(i, j)]);
                    any = true;
                }
                c.b[tri(i, j)] = acc;
                if any {
                    c.nz |= 1 << tri(i, j);
                }
            }
        }
    }

    /// out = sum_k c_k M_k + d I (out zero on entry). Blocks outside a mask are zero, so whole
    /// matrices are combined without looking at the masks.
    fn combine_into(ms: &[&Self], c: &[f64], d: f64, out: &mut Self) {
        for (m, &x) in ms.iter().zip(c) {
            for (bo, bm) in out.b.iter_mut().zip(&m.b) {
                for i in 0..3 {
                    for j in 0..3 {
                        bo[i][j] += x * bm[i][j];
                    }
                }
            }
            out.nz |= m.nz;
        }
        for i in 0..NB {
            let p = tri(i, i);
            for k in 0..3 {
                out.b[p][k][k] += d;
            }
            out.nz |= 1 << p;
        }
    }

    /// (v, u) = (v - u, v + u).
    fn minus_plus(v: &mut Self, u: &mut Self) {
        for (bv, bu) in v.b.iter_mut().zip(u.b.iter_mut()) {
            for i in 0..3 {
                for j in 0..3 {
                    let (a, b) = (bv[i][j], bu[i][j]);
                    bv[i][j] = a - b;
                    bu[i][j] = a + b;
                }
            }
        }
        v.nz |= u.nz;
        u.nz = v.nz;
    }

    fn norm1(&self) -> f64 {
        let mut best: f64 = 0.0;
        for j in 0..NB {
            let mut col = [0.0f64; 3];
            for i in j..NB {
                if self.has(i, j) {
                    for r in 0..3 {
                        for c in 0..3 {
                            col[c] += self.b[tri(i, j)][r][c].abs();
                        }
                    }
                }
            }
            best = col.iter().fold(best, |a, &v| a.max(v));
        }
        best
    }

    /// sum_{k = j..i-1} self_ik x_kj (x_jj of the axial form), or None if structurally zero.
    #[inline(always)]
    fn row_sum(&self, x: &Self, i: usize, j: usize) -> Option<M3> {
        let mut acc = ZERO3;
        let mut any = false;
        if self.has(i, j) && x.has(j, j) {
            mac_right(&mut acc, &self.b[tri(i, j)], &x.b[tri(j, j)]);
            any = true;
        }
        for k in j + 1..i {
            if self.has(i, k) && x.has(k, j) {
                mac(&mut acc, &self.b[tri(i, k)], &x.b[tri(k, j)]);
                any = true;
            }
        }
        any.then_some(acc)
    }

    /// P^{-1} Q by block forward substitution.
    fn solve(p: &Self, q: &Self) -> Self {
        let inv: [M3; NB] = std::array::from_fn(|i| axial_inv(&p.b[tri(i, i)]));
        let mut x = Self::zero();
        for j in 0..NB {
            if q.has(j, j) {
                x.set(j, j, axial_mul(&inv[j], &q.b[tri(j, j)]));
            }
            for i in j + 1..NB {
                let mut r = q.b[tri(i, j)];
                let mut any = q.has(i, j);
                if let Some(sub) = p.row_sum(&x, i, j) {
                    for a in 0..3 {
                        for c in 0..3 {
                            r[a][c] -= sub[a][c];
                        }
                    }
                    any = true;
                }
                if any {
                    let mut v = ZERO3;
                    mac_left(&mut v, &inv[i], &r);
                    x.set(i, j, v);
                }
            }
        }
        x
    }

    /// Inverse of the leading principal block submatrix of the first `nl` block rows and
    /// columns (block forward substitution; other blocks of the result are zero).
    pub(crate) fn inverse_leading(&self, nl: usize) -> Self {
        let mut x = Self::zero();
        let inv: [M3; NB] =
            std::array::from_fn(|i| if i < nl { axial_inv(&self.b[tri(i, i)]) } else { ZERO3 });
        for j in 0..nl {
            x.set(j, j, inv[j]);
            for i in j + 1..nl {
                if let Some(r) = self.row_sum(&x, i, j) {
                    let mut v = ZERO3;
                    mac_left(&mut v, &inv[i], &r);
                    v.iter_mut().flatten().for_each(|e| *e = -*e);
                    x.set(i, j, v);
                }
            }
        }
        x
    }

    /// exp(self).
    pub(crate) fn expm(&self) -> Self {
        const THETA: [f64; 5] = [
            1.495585217958292e-2,
            2.53939833006323e-1,
            9.504178996162932e-1,
            2.097847961257068e0,
            5.371920351148152e0,
        ];
        let nrm = self.norm1();
        // [m/m] Pade, m = 3, 5, 7, 9: U = A (b1 I + b3 A^2 + ...), V = b0 I + b2 A^2 + ...
        const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
        const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
        const B7: [f64; 8] = [17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0];
        const B9: [f64; 10] = [
            17643225600.0,
            8821612800.0,
            2075673600.0,
            302702400.0,
            30270240.0,
            2162160.0,
            110880.0,
            3960.0,
            90.0,
            1.0,
        ];
        const B13: [f64; 14] = crate::numerics::expm::PADE13;
        let (mut u, mut v) = (Self::zero(), Self::zero());
        let mut squarings = 0;
        // pw = A^2, A^4, A^6, A^8 (as needed), of the scaled A for m = 13.
        let mut pw = [Self::zero(), Self::zero(), Self::zero(), Self::zero()];
        let mut inner = Self::zero();
        if nrm <= THETA[3] {
            let (k, b): (usize, &[f64]) = if nrm <= THETA[0] {
                (1, &B3)
            } else if nrm <= THETA[1] {
                (2, &B5)
            } else if nrm <= THETA[2] {
                (3, &B7)
            } else {
                (4, &B9)
            };
            self.mul_into(self, &mut pw[0]);
            let [p2, p4, p6, p8] = &mut pw;
            if k >= 2 {
                p2.mul_into(p2, p4);
            }
            if k >= 3 {
                p4.mul_into(p2, p6);
            }
            if k >= 4 {
                p4.mul_into(p4, p8);
            }
            let ms = [&*p2, &*p4, &*p6, &*p8];
            let cu: [f64; 4] = std::array::from_fn(|i| b.get(2 * i + 3).copied().unwrap_or(0.0));
            let cv: [f64; 4] = std::array::from_fn(|i| b.get(2 * i + 2).copied().unwrap_or(0.0));
            Self::combine_into(&ms[..k], &cu[..k], b[1], &mut inner);
            Self::combine_into(&ms[..k], &cv[..k], b[0], &mut v);
            self.mul_into(&inner, &mut u);
        } else {
            squarings = (nrm / THETA[4]).log2().ceil().max(0.0) as i32;
            let mut a = *self;
            let sc = 0.5_f64.powi(squarings);
            a.b.iter_mut().flatten().flatten().for_each(|x| *x *= sc);
            a.mul_into(&a, &mut pw[0]);
            let [p2, p4, p6, w] = &mut pw;
            p2.mul_into(p2, p4);
            p4.mul_into(p2, p6);
            let b = &B13;
            // U = A (A^6 (b13 A^6 + b11 A^4 + b9 A^2) + b7 A^6 + b5 A^4 + b3 A^2 + b1 I), V alike.
            let (mut iu, mut iv) = (Self::zero(), Self::zero());
            Self::combine_into(&[&*p2, &*p4, &*p6], &[b[9], b[11], b[13]], 0.0, &mut iu);
            Self::combine_into(&[&*p2, &*p4, &*p6], &[b[8], b[10], b[12]], 0.0, &mut iv);
            p6.mul_into(&iu, w);
            Self::combine_into(&[&*p2, &*p4, &*p6, &*w], &[b[3], b[5], b[7], 1.0], b[1], &mut inner);
            a.mul_into(&inner, &mut u);
            p6.mul_into(&iv, w);
            Self::combine_into(&[&*p2, &*p4, &*p6, &*w], &[b[2], b[4], b[6], 1.0], b[0], &mut v);
        }
        Self::minus_plus(&mut v, &mut u);
        let mut r = Self::solve(&v, &u);
        for _ in 0..squarings {
            r = r.mul(&r);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::expm::{Square, expm};

    fn dense<const NB: usize, const T: usize, const N: usize>(m: &BlockTri<NB, T>) -> Square<N> {
        let mut d = [[0.0; N]; N];
        for i in 0..NB {
            for j in 0..=i {
                if let Some(b) = m.get(i, j) {
                    for r in 0..3 {
                        for c in 0..3 {
                            d[3 * i + r][3 * j + c] = b[r][c];
                        }
                    }
                }
            }
        }
        d
    }

    /// A block lower-triangular test matrix with skew diagonal blocks, scaled by h.
    fn sample(h: f64) -> BlockTri<4, 10> {
        let mut m = BlockTri::<4, 10>::zero();
        for i in 0..4 {
            let w = 0.3 + 0.2 * i as f64;
            m.set(i, i, [[0.0, h * w, 0.0], [-h * w, 0.0, 0.0], [0.0, 0.0, 0.0]]);
        }
        for (i, j) in [(1, 0), (2, 1), (3, 2), (3, 0)] {
            let mut b = ZERO3;
            for r in 0..3 {
                for c in 0..3 {
                    b[r][c] = h * (((r * 3 + c + i * 5 + j) % 7) as f64 * 0.3 - 0.8);
                }
            }
            m.set(i, j, b);
        }
        m
    }

    #[test]
    fn block_expm_matches_dense_pade_for_every_degree() {
        // Norms from 1e-3 (m = 3) to 40 (m = 13 with squarings).
        for h in [1e-3, 0.03, 0.2, 0.5, 1.5, 4.0, 40.0] {
            let m = sample(h);
            let e = dense::<4, 10, 12>(&m.expm());
            let r = expm(&dense::<4, 10, 12>(&m));
            let scale = r.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..12 {
                for j in 0..12 {
                    assert!(
                        (e[i][j] - r[i][j]).abs() < 2e-14 * scale,
                        "h={h} ({i},{j}): {} vs {}",
                        e[i][j],
                        r[i][j]
                    );
                }
            }
            // Upper blocks stay structurally zero.
            assert!(e.iter().enumerate().all(|(i, row)| row[3 * (i / 3 + 1)..].iter().all(|&v| v == 0.0)));
        }
    }

    #[test]
    fn inverse_of_the_leading_blocks_is_the_exponential_of_minus_the_matrix() {
        let m = sample(0.9);
        let inv = m.expm().inverse_leading(3);
        let mut neg = BlockTri::<4, 10>::zero();
        for i in 0..3 {
            for j in 0..=i {
                if let Some(b) = m.get(i, j) {
                    let mut c = *b;
                    c.iter_mut().flatten().for_each(|v| *v = -*v);
                    neg.set(i, j, c);
                }
            }
        }
        let (a, b) = (dense::<4, 10, 12>(&inv), dense::<4, 10, 12>(&neg.expm()));
        for i in 0..9 {
            for j in 0..9 {
                assert!((a[i][j] - b[i][j]).abs() < 5e-15 * (1.0 + b[i][j].abs()), "({i},{j})");
            }
        }
    }

    #[test]
    fn semigroup() {
        let (a, b) = (sample(0.7).expm(), sample(1.4).expm());
        let aa = dense::<4, 10, 12>(&a.mul(&a));
        let bb = dense::<4, 10, 12>(&b);
        for i in 0..12 {
            for j in 0..12 {
                assert!((aa[i][j] - bb[i][j]).abs() < 5e-15 * (1.0 + bb[i][j].abs()));
            }
        }
    }
}
