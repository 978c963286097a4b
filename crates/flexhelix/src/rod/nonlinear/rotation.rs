//! Unit quaternions q = (w, x, y, z) for the material frame: d_i = R(q) E_i, with the
//! homogeneous rotation matrix R(q) = (w^2 - v.v) I + 2 v v^T + 2 w [v]x (v = (x, y, z)), which is
//! |q|^2 times a rotation. The frame equation d_i' = Omega x d_i (Omega = Omega_j d_j) reads
//! q' = (1/2) q (0, Omega_b) in body components. No singularity at any angle.

use crate::numerics::vec3::{Mat3, Vec3, cross, dot, norm, scale};

pub type Quat = [f64; 4];

pub const IDENTITY: Quat = [1.0, 0.0, 0.0, 0.0];

/// Hamilton product a b.
#[inline]
pub fn mul(a: Quat, b: Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

#[inline]
pub fn conj(q: Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}

#[inline]
pub fn vec_part(q: Quat) -> Vec3 {
    [q[1], q[2], q[3]]
}

pub fn normalized(q: Quat) -> Quat {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    q.map(|c| c / n)
}

/// R(q) u.
#[inline]
pub fn rotate(q: Quat, u: Vec3) -> Vec3 {
    let (w, v) = (q[0], vec_part(q));
    let k = w * w - dot(v, v);
    let vu = 2.0 * dot(v, u);
    let c = cross(v, u);
    [
        k * u[0] + vu * v[0] + 2.0 * w * c[0],
        k * u[1] + vu * v[1] + 2.0 * w * c[1],
        k * u[2] + vu * v[2] + 2.0 * w * c[2],
    ]
}

/// R(q)^T u.
#[inline]
pub fn rotate_t(q: Quat, u: Vec3) -> Vec3 {
    rotate(conj(q), u)
}

/// The columns d_1, d_2, d_3 of R(q).
pub fn frame(q: Quat) -> [Vec3; 3] {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    [
        [w * w + x * x - y * y - z * z, 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)],
        [2.0 * (x * y - w * z), w * w - x * x + y * y - z * z, 2.0 * (y * z + w * x)],
        [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), w * w - x * x - y * y + z * z],
    ]
}

/// d(R(q) u)/dq, 3 x 4: [2(w u + v x u) | 2((v.u) I + v u^T - u v^T - w [u]x)].
pub fn d_rotate(q: Quat, u: Vec3) -> [[f64; 4]; 3] {
    let (w, v) = (q[0], vec_part(q));
    let c = cross(v, u);
    let vu = dot(v, u);
    let mut d = [[0.0; 4]; 3];
    for i in 0..3 {
        d[i][0] = 2.0 * (w * u[i] + c[i]);
        for j in 0..3 {
            let delta = if i == j { vu } else { 0.0 };
            d[i][1 + j] = 2.0 * (delta + v[i] * u[j] - u[i] * v[j]);
        }
    }
    // -2 w [u]x: [u]x = [[0, -u3, u2], [u3, 0, -u1], [-u2, u1, 0]].
    d[0][2] += 2.0 * w * u[2];
    d[0][3] -= 2.0 * w * u[1];
    d[1][1] -= 2.0 * w * u[2];
    d[1][3] += 2.0 * w * u[0];
    d[2][1] += 2.0 * w * u[1];
    d[2][2] -= 2.0 * w * u[0];
    d
}

/// d(R(q)^T u)/dq, 3 x 4 (the derivative of R(q*) u, with dq*/dq = diag(1, -1, -1, -1)).
pub fn d_rotate_t(q: Quat, u: Vec3) -> [[f64; 4]; 3] {
    let mut d = d_rotate(conj(q), u);
    for row in &mut d {
        for c in &mut row[1..] {
            *c = -*c;
        }
    }
    d
}

/// exp(theta/2): the unit quaternion of the rotation vector theta.
pub fn from_rotation_vector(theta: Vec3) -> Quat {
    let a = norm(theta);
    if a < 1e-8 {
        // Taylor series, exact to rounding below 1e-8.
        let s = 0.5 - a * a / 48.0;
        return normalized([1.0 - a * a / 8.0, s * theta[0], s * theta[1], s * theta[2]]);
    }
    let (sh, ch) = (0.5 * a).sin_cos();
    let k = sh / a;
    [ch, k * theta[0], k * theta[1], k * theta[2]]
}

/// Rotation vector of a quaternion, angle in [0, 2 pi] (not sign-normalised: continuous along
/// a continuous path of quaternions).
pub fn to_rotation_vector(q: Quat) -> Vec3 {
    let v = vec_part(q);
    let s = norm(v);
    if s < 1e-300 {
        return [0.0; 3];
    }
    let angle = 2.0 * s.atan2(q[0]);
    scale(angle / s, v)
}

/// Angle in [0, pi] of the rotation of a (not necessarily unit) quaternion.
pub fn angle(q: Quat) -> f64 {
    2.0 * norm(vec_part(q)).atan2(q[0].abs())
}

/// The unit quaternion of a rotation matrix with columns `d` (Shepperd's method), w >= 0.
pub fn from_frame(d: [Vec3; 3]) -> Quat {
    // m[i][j] = d_j[i].
    let m = |i: usize, j: usize| d[j][i];
    let tr = m(0, 0) + m(1, 1) + m(2, 2);
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [0.25 * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s]
    } else if m(0, 0) > m(1, 1) && m(0, 0) > m(2, 2) {
        let s = 2.0 * (1.0 + m(0, 0) - m(1, 1) - m(2, 2)).sqrt();
        [(m(2, 1) - m(1, 2)) / s, 0.25 * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s]
    } else if m(1, 1) > m(2, 2) {
        let s = 2.0 * (1.0 + m(1, 1) - m(0, 0) - m(2, 2)).sqrt();
        [(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, 0.25 * s, (m(1, 2) + m(2, 1)) / s]
    } else {
        let s = 2.0 * (1.0 + m(2, 2) - m(0, 0) - m(1, 1)).sqrt();
        [(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, 0.25 * s]
    };
    let q = normalized(q);
    if q[0] < 0.0 { q.map(|c| -c) } else { q }
}

/// R(q) as a row-major matrix.
pub fn matrix(q: Quat) -> Mat3 {
    let d = frame(q);
    [[d[0][0], d[1][0], d[2][0]], [d[0][1], d[1][1], d[2][1]], [d[0][2], d[1][2], d[2][2]]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::vec3::sub;

    fn q0() -> Quat {
        [0.3, -0.5, 0.7, 0.2]
    }

    #[test]
    fn rotate_matches_the_sandwich_product_and_frame() {
        let q = q0();
        let u = [0.4, -1.1, 2.0];
        let p = mul(mul(q, [0.0, u[0], u[1], u[2]]), conj(q));
        let r = rotate(q, u);
        for i in 0..3 {
            assert!((r[i] - p[i + 1]).abs() < 1e-14);
        }
        let d = frame(q);
        for (k, e) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].iter().enumerate() {
            assert!(norm(sub(rotate(q, *e), d[k])) < 1e-14);
        }
        let back = rotate_t(q, r);
        let n2 = dot(q, q);
        for i in 0..3 {
            assert!((back[i] - n2 * n2 * u[i]).abs() < 1e-13);
        }
    }

    fn dot(a: Quat, b: Quat) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    #[test]
    fn derivatives_match_central_differences() {
        let q = q0();
        let u = [0.4, -1.1, 2.0];
        let (d, dt) = (d_rotate(q, u), d_rotate_t(q, u));
        for k in 0..4 {
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let fd = scale(0.5 / h, sub(rotate(qp, u), rotate(qm, u)));
            let fdt = scale(0.5 / h, sub(rotate_t(qp, u), rotate_t(qm, u)));
            for i in 0..3 {
                assert!((fd[i] - d[i][k]).abs() < 1e-8, "d_rotate[{i}][{k}]");
                assert!((fdt[i] - dt[i][k]).abs() < 1e-8, "d_rotate_t[{i}][{k}]");
            }
        }
    }

    #[test]
    fn rotation_vector_round_trip_and_frame_inverse() {
        for theta in [[0.1, 0.2, -0.3], [2.0, -1.0, 0.5], [1e-10, 0.0, 0.0], [0.0, 0.0, 3.0]] {
            let q = from_rotation_vector(theta);
            let t = to_rotation_vector(q);
            assert!(norm(sub(t, theta)) < 1e-12, "{theta:?} -> {t:?}");
            let back = from_frame(frame(q));
            let s = if back[0] * q[0] < 0.0 { -1.0 } else { 1.0 };
            for i in 0..4 {
                assert!((back[i] - s * q[i]).abs() < 1e-12);
            }
            assert!((angle(q) - norm(theta).min(2.0 * std::f64::consts::PI - norm(theta))).abs() < 1e-12);
        }
    }
}
