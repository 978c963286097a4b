//! Small dense LU (the stage systems of one panel) and a banded LU (the condensed global
//! system), both with partial pivoting, plus the sign of the determinant.

/// Dense n x n LU in place, row-major, partial pivoting. Returns the sign of det(A), or None
/// when a pivot is zero or not finite.
pub(crate) fn dense_lu(a: &mut [f64], n: usize, piv: &mut [usize]) -> Option<f64> {
    let mut sign = 1.0;
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best.is_finite() && best > 0.0) {
            return None;
        }
        piv[k] = p;
        if p != k {
            sign = -sign;
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let d = a[k * n + k];
        if d < 0.0 {
            sign = -sign;
        }
        let inv = 1.0 / d;
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let row_k = &top[k * n + k + 1..k * n + n];
        for i in 0..n - k - 1 {
            let row = &mut bottom[i * n..(i + 1) * n];
            let m = row[k] * inv;
            row[k] = m;
            if m != 0.0 {
                for (x, y) in row[k + 1..].iter_mut().zip(row_k) {
                    *x -= m * y;
                }
            }
        }
    }
    Some(sign)
}

/// Evaluates `$e` with `$m` bound to a literal when it is one of the column counts of the
/// collocation's stage solves (1 and 15), so that the `#[inline(always)]` loops it calls are
/// specialised to them.
macro_rules! with_columns {
    ($m:ident => $e:expr) => {
        match $m {
            1 => {
                let $m = 1;
                $e
            }
            15 => {
                let $m = 15;
                $e
            }
            _ => $e,
        }
    };
}
pub(crate) use with_columns;

/// Solves A X = B in place for the LU of [`dense_lu`]; B is n x m row-major.
pub(crate) fn dense_solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], m: usize) {
    with_columns!(m => dense_solve_in(lu, n, piv, b, m))
}

#[inline(always)]
fn dense_solve_in(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], m: usize) {
    for k in 0..n {
        if piv[k] != k {
            for j in 0..m {
                b.swap(k * m + j, piv[k] * m + j);
            }
        }
    }
    // L y = b (unit lower).
    for i in 0..n {
        let (done, rest) = b.split_at_mut(i * m);
        let bi = &mut rest[..m];
        for k in 0..i {
            let l = lu[i * n + k];
            if l != 0.0 {
                for (x, y) in bi.iter_mut().zip(&done[k * m..(k + 1) * m]) {
                    *x -= l * y;
                }
            }
        }
    }
    // U x = y.
    for i in (0..n).rev() {
        let (head, tail) = b.split_at_mut((i + 1) * m);
        let bi = &mut head[i * m..];
        for k in i + 1..n {
            let u = lu[i * n + k];
            if u != 0.0 {
                for (x, y) in bi.iter_mut().zip(&tail[(k - i - 1) * m..(k - i) * m]) {
                    *x -= u * y;
                }
            }
        }
        let inv = 1.0 / lu[i * n + i];
        for x in bi.iter_mut() {
            *x *= inv;
        }
    }
}

/// A banded matrix with kl sub- and ku super-diagonals in LAPACK band storage with room for
/// the fill of partial pivoting: entry (i, j) at column j, row kl + ku + i - j.
#[derive(Debug, Clone)]
pub(crate) struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    ld: usize,
    ab: Vec<f64>,
    piv: Vec<usize>,
}

impl Banded {
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let ld = 2 * kl + ku + 1;
        Banded { n, kl, ku, ld, ab: vec![0.0; ld * n], piv: vec![0; n] }
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(i + self.ku >= j && j + self.kl >= i, "({i}, {j}) outside the band");
        j * self.ld + self.kl + self.ku + i - j
    }

    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.ab[k] = v;
    }

    /// LU with partial pivoting in place; the sign of det, or None when singular.
    pub fn factor(&mut self) -> Option<f64> {
        let (n, kl, ku, ld) = (self.n, self.kl, self.ku, self.ld);
        let kv = kl + ku;
        let mut sign = 1.0;
        let mut singular = false;
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let col = j * ld + kv;
            let mut jp = 0;
            let mut best = self.ab[col].abs();
            for ii in 1..=km {
                let v = self.ab[col + ii].abs();
                if v > best {
                    best = v;
                    jp = ii;
                }
            }
            self.piv[j] = j + jp;
            if !(best.is_finite() && best > 0.0) {
                singular = true;
                continue;
            }
            ju = ju.max((j + ku + jp).min(n - 1));
            if jp != 0 {
                sign = -sign;
                for c in j..=ju {
                    let a = c * ld + kv + j - c;
                    self.ab.swap(a, a + jp);
                }
            }
            let d = self.ab[col];
            if d < 0.0 {
                sign = -sign;
            }
            let inv = 1.0 / d;
            // The multipliers, copied so that the column updates below are plain axpys.
            let mut l = [0.0; 64];
            let l = if km <= 64 { &mut l[..km] } else { &mut vec![0.0; km][..] };
            for (li, a) in l.iter_mut().zip(&mut self.ab[col + 1..=col + km]) {
                *a *= inv;
                *li = *a;
            }
            for c in j + 1..=ju {
                let base = c * ld + kv + j - c;
                let u = self.ab[base];
                if u != 0.0 {
                    for (a, li) in self.ab[base + 1..=base + km].iter_mut().zip(&*l) {
                        *a -= li * u;
                    }
                }
            }
        }
        if singular { None } else { Some(sign) }
    }

    /// Solves A x = b in place after [`Banded::factor`].
    pub fn solve(&self, b: &mut [f64]) {
        let (n, kl, ku, ld) = (self.n, self.kl, self.ku, self.ld);
        let kv = kl + ku;
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let km = kl.min(n - 1 - j);
            let bj = b[j];
            if bj != 0.0 {
                let col = &self.ab[j * ld + kv + 1..=j * ld + kv + km];
                for (x, l) in b[j + 1..=j + km].iter_mut().zip(col) {
                    *x -= l * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= self.ab[j * ld + kv];
            let bj = b[j];
            let top = j.saturating_sub(kv);
            let col = &self.ab[j * ld + kv + top - j..j * ld + kv];
            for (x, u) in b[top..j].iter_mut().zip(col) {
                *x -= u * bj;
            }
        }
    }

    /// Solves A^T x = b in place after [`Banded::factor`].
    #[cfg(test)]
    pub fn solve_transpose(&self, b: &mut [f64]) {
        let (n, kl, ku, ld) = (self.n, self.kl, self.ku, self.ld);
        let kv = kl + ku;
        // U^T y = b.
        for j in 0..n {
            let top = j.saturating_sub(kv);
            let mut s = b[j];
            for i in top..j {
                s -= self.ab[j * ld + kv + i - j] * b[i];
            }
            b[j] = s / self.ab[j * ld + kv];
        }
        // L^T x = y, then the row interchanges in reverse.
        for j in (0..n).rev() {
            let km = kl.min(n - 1 - j);
            let mut s = b[j];
            for ii in 1..=km {
                s -= self.ab[j * ld + kv + ii] * b[j + ii];
            }
            b[j] = s;
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }

    #[test]
    fn dense_lu_solves_and_signs() {
        let mut seed = 7;
        let n = 9;
        let a: Vec<f64> = (0..n * n).map(|_| lcg(&mut seed)).collect();
        let x: Vec<f64> = (0..n * 2).map(|_| lcg(&mut seed)).collect();
        let mut b = vec![0.0; n * 2];
        for i in 0..n {
            for c in 0..2 {
                b[i * 2 + c] = (0..n).map(|k| a[i * n + k] * x[k * 2 + c]).sum();
            }
        }
        let mut lu = a.clone();
        let mut piv = vec![0; n];
        let sign = dense_lu(&mut lu, n, &mut piv).unwrap();
        dense_solve(&lu, n, &piv, &mut b, 2);
        for i in 0..2 * n {
            assert!((b[i] - x[i]).abs() < 1e-11);
        }
        // det by the product of pivots with signs from a 2x2 example.
        let mut m = vec![0.0, 1.0, 1.0, 0.0];
        assert_eq!(dense_lu(&mut m, 2, &mut [0; 2]), Some(-1.0));
        assert!(sign.abs() == 1.0);
    }

    #[test]
    fn banded_lu_matches_dense_and_transpose() {
        let mut seed = 3;
        let (n, kl, ku) = (40, 5, 3);
        let mut dense = vec![0.0; n * n];
        let mut band = Banded::zeros(n, kl, ku);
        for i in 0..n {
            for j in i.saturating_sub(kl)..(i + ku + 1).min(n) {
                let v = lcg(&mut seed) + if i == j { 0.1 } else { 0.0 };
                dense[i * n + j] = v;
                band.set(i, j, v);
            }
        }
        let x: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
        let b: Vec<f64> = (0..n).map(|i| (0..n).map(|k| dense[i * n + k] * x[k]).sum()).collect();
        let bt: Vec<f64> = (0..n).map(|i| (0..n).map(|k| dense[k * n + i] * x[k]).sum()).collect();
        let sign = band.factor().unwrap();
        let mut y = b.clone();
        band.solve(&mut y);
        let mut yt = bt.clone();
        band.solve_transpose(&mut yt);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-9, "{i}: {} vs {}", y[i], x[i]);
            assert!((yt[i] - x[i]).abs() < 1e-9, "T {i}: {} vs {}", yt[i], x[i]);
        }
        let mut lu = dense.clone();
        let dsign = dense_lu(&mut lu, n, &mut vec![0; n]).unwrap();
        assert_eq!(sign, dsign);
    }
}
