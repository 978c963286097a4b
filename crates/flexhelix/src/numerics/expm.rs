//! Matrix exponential of a small dense matrix: scaling and squaring with the [13/13] Pade
//! approximant (Higham, SIAM J. Matrix Anal. Appl. 26, 1179 (2005)).

/// A dense N x N matrix, row-major.
pub type Square<const N: usize> = [[f64; N]; N];

pub fn identity<const N: usize>() -> Square<N> {
    let mut m = [[0.0; N]; N];
    for i in 0..N {
        m[i][i] = 1.0;
    }
    m
}

pub fn mul<const N: usize>(a: &Square<N>, b: &Square<N>) -> Square<N> {
    let mut c = [[0.0; N]; N];
    for i in 0..N {
        for k in 0..N {
            let aik = a[i][k];
            if aik != 0.0 {
                for j in 0..N {
                    c[i][j] += aik * b[k][j];
                }
            }
        }
    }
    c
}

pub fn mul_vec<const N: usize>(a: &Square<N>, x: &[f64; N]) -> [f64; N] {
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = a[i].iter().zip(x).map(|(p, q)| p * q).sum();
    }
    y
}

/// Linear combination sum_k c_k M_k.
fn combine<const N: usize>(terms: &[(f64, &Square<N>)]) -> Square<N> {
    let mut out = [[0.0; N]; N];
    for (c, m) in terms {
        for i in 0..N {
            for j in 0..N {
                out[i][j] += c * m[i][j];
            }
        }
    }
    out
}

fn norm1<const N: usize>(a: &Square<N>) -> f64 {
    (0..N).map(|j| (0..N).map(|i| a[i][j].abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Solve P X = Q by Gaussian elimination with partial pivoting (P is well conditioned here:
/// the Pade denominator after scaling).
fn solve<const N: usize>(mut p: Square<N>, mut q: Square<N>) -> Square<N> {
    for c in 0..N {
        let piv = (c..N).max_by(|&i, &j| p[i][c].abs().total_cmp(&p[j][c].abs())).unwrap_or(c);
        p.swap(c, piv);
        q.swap(c, piv);
        let d = p[c][c];
        for r in c + 1..N {
            let f = p[r][c] / d;
            if f != 0.0 {
                for k in c..N {
                    p[r][k] -= f * p[c][k];
                }
                for k in 0..N {
                    q[r][k] -= f * q[c][k];
                }
            }
        }
    }
    for c in (0..N).rev() {
        for k in 0..N {
            let mut v = q[c][k];
            for j in c + 1..N {
                v -= p[c][j] * q[j][k];
            }
            q[c][k] = v / p[c][c];
        }
    }
    q
}

/// Coefficients b_0..b_13 of the [13/13] Pade approximant of exp (Higham 2005, Table 2.3).
pub const PADE13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// exp(A).
pub fn expm<const N: usize>(a: &Square<N>) -> Square<N> {
    const B: [f64; 14] = PADE13;
    const THETA13: f64 = 5.371920351148152;
    let nrm = norm1(a);
    if !nrm.is_finite() {
        // No number of squarings helps; the callers check the result for finiteness.
        return [[f64::NAN; N]; N];
    }
    let squarings = if nrm > THETA13 { (nrm / THETA13).log2().ceil() as i32 } else { 0 };
    let scale = 0.5_f64.powi(squarings);
    let a = combine(&[(scale, a)]);
    let id = identity::<N>();
    let a2 = mul(&a, &a);
    let a4 = mul(&a2, &a2);
    let a6 = mul(&a2, &a4);
    let u_inner = combine(&[(B[13], &a6), (B[11], &a4), (B[9], &a2)]);
    let u =
        mul(&a, &combine(&[(1.0, &mul(&a6, &u_inner)), (B[7], &a6), (B[5], &a4), (B[3], &a2), (B[1], &id)]));
    let v_inner = combine(&[(B[12], &a6), (B[10], &a4), (B[8], &a2)]);
    let v = combine(&[(1.0, &mul(&a6, &v_inner)), (B[6], &a6), (B[4], &a4), (B[2], &a2), (B[0], &id)]);
    let mut r = solve(combine(&[(1.0, &v), (-1.0, &u)]), combine(&[(1.0, &v), (1.0, &u)]));
    for _ in 0..squarings {
        r = mul(&r, &r);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_generator() {
        for theta in [1e-8, 0.3, 2.0, 40.0, 1234.5] {
            let a = [[0.0, -theta, 0.0], [theta, 0.0, 0.0], [0.0, 0.0, 0.0]];
            let e = expm(&a);
            let (s, c) = theta.sin_cos();
            let exact = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
            for i in 0..3 {
                for j in 0..3 {
                    // Squaring amplifies rounding by about the number of squarings times theta.
                    assert!((e[i][j] - exact[i][j]).abs() < 1e-15 * (1.0 + theta), "{theta} {i}{j}");
                }
            }
        }
    }

    #[test]
    fn nilpotent_and_diagonal() {
        // Jordan block: exp(t N) = I + tN + t^2 N^2/2 + t^3 N^3 / 6.
        let t = 7.5;
        let mut a = [[0.0; 4]; 4];
        for i in 0..3 {
            a[i][i + 1] = t;
        }
        let e = expm(&a);
        let expect = [1.0, t, t * t / 2.0, t * t * t / 6.0];
        for j in 0..4 {
            assert!((e[0][j] - expect[j]).abs() < 1e-14 * expect[j].abs().max(1.0));
        }
        let d = [[-3.0, 0.0], [0.0, 2.5]];
        let e = expm(&d);
        assert!((e[0][0] / (-3.0f64).exp() - 1.0).abs() < 1e-14);
        assert!((e[1][1] / 2.5f64.exp() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn semigroup_property() {
        let mut a = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                a[i][j] = ((i * 7 + j * 3) % 5) as f64 * 0.37 - 0.6;
            }
        }
        let half = combine(&[(0.5, &a)]);
        let e = expm(&a);
        let h = expm(&half);
        let e2 = mul(&h, &h);
        for i in 0..6 {
            for j in 0..6 {
                assert!((e[i][j] - e2[i][j]).abs() < 1e-12 * norm1(&e));
            }
        }
    }

    #[test]
    fn non_finite_input_returns_at_once() {
        let mut a = [[0.0; 3]; 3];
        a[0][1] = f64::INFINITY;
        assert!(expm(&a).iter().flatten().all(|v| v.is_nan()));
    }
}
