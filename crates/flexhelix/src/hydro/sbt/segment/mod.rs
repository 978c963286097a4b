//! Stokeslet and potential-doublet integrals over a straight segment.
//!
//! Slender-body theory (Sec. II D, Eqs. 17-20) discretises the centreline into straight
//! segments p0 -> p1 (length l, unit tangent e). For a field point x, with y(s) = x - p0 - e s,
//!
//! - `S_int = Int_0^l S(y) ds`, `S(y) = I/|y| + y y^T/|y|^3` (Eq. 17, the Stokeslet);
//! - `D_int = Int_0^l D(y) ds`, `D(y) = I/|y|^3 - 3 y y^T/|y|^5` (the potential doublet;
//!   Eq. 18 as printed has the wrong sign on the second term, see ERRATA.md).
//!
//! Closed forms after Higdon, J. Fluid Mech. 90, 685 (1979), rewritten so that no difference
//! of nearly equal numbers is formed; `docs/sbt-integrals.md` has the derivation.

use crate::numerics::vec3::{Mat3, Vec3, axpy, dot, is_finite, norm, scale, sub};
use thiserror::Error;

/// The two segment integrals for one field point (both symmetric 3x3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentIntegrals {
    /// `Int_0^l S(x - p0 - e s) ds`, Eq. (17) (units 1).
    pub stokeslet: Mat3,
    /// `Int_0^l D(x - p0 - e s) ds` with `D = I/r^3 - 3 y y^T/r^5` (units 1/length^2).
    pub doublet: Mat3,
}

/// Why [`try_segment_integrals`] refused its input.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SegmentError {
    /// An input coordinate is NaN or infinite.
    #[error("{name} = {value:?} is not finite; all coordinates must be finite")]
    NonFinite { name: &'static str, value: Vec3 },
    /// p0 == p1: the segment has no direction.
    #[error("segment endpoints coincide at {p0:?}; the segment length must be > 0")]
    ZeroLength { p0: Vec3 },
    /// The field point lies on the segment (rho = 0, 0 <= xi <= l): the integrals diverge.
    #[error(
        "field point lies on the segment (rho = 0, xi = {xi}, length = {length}); \
         need rho > 0 or xi outside [0, length]"
    )]
    OnSegment { xi: f64, length: f64 },
    /// The integrals overflow (field point too close to the segment for f64, or huge inputs).
    #[error(
        "segment integrals are not finite for rho = {rho}, xi = {xi}, length = {length}; \
         the field point is too close to the segment (or the coordinates too large)"
    )]
    NonFiniteResult { rho: f64, xi: f64, length: f64 },
}

/// Segment geometry relative to the field point.
///
/// `t = xi - s` runs from `t0 = xi` (at p0) down to `t1 = xi - l` (at p1); `r` is the
/// perpendicular offset `rho_vec` of x from the segment's line, `rho2 = |r|^2`.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    l: f64,
    e: Vec3,
    t0: f64,
    t1: f64,
    r: Vec3,
    rho2: f64,
    /// `R0^2 = |x - p0|^2`, `R1^2 = |x - p1|^2`.
    rr0: f64,
    rr1: f64,
}

#[inline(always)]
fn geometry(x: Vec3, p0: Vec3, p1: Vec3) -> Geometry {
    let dp = sub(p1, p0);
    let l = norm(dp);
    let e = scale(1.0 / l, dp);
    let d0 = sub(x, p0);
    let d1 = sub(x, p1);
    let rr0 = dot(d0, d0);
    let rr1 = dot(d1, d1);
    // xi and rho_vec from the nearer endpoint (rounding error eps |x - p_near|), and
    // t0 - t1 = l exactly, so that (d.e)'s absolute error eps |d| does not alter the length.
    let (t0, t1, r) = if rr0 <= rr1 {
        let t0 = dot(d0, e);
        (t0, t0 - l, axpy(d0, -t0, e))
    } else {
        let t1 = dot(d1, e);
        (t1 + l, t1, axpy(d1, -t1, e))
    };
    // Second Gram-Schmidt pass: remove the O(eps |d|) component of r along e.
    let r = axpy(r, -dot(r, e), e);
    Geometry { l, e, t0, t1, r, rho2: dot(r, r), rr0, rr1 }
}

#[inline(always)]
fn integrals(g: &Geometry) -> SegmentIntegrals {
    let Geometry { l, e, t0, t1, r, rho2, rr0, rr1 } = *g;
    let big_r0 = rr0.sqrt();
    let big_r1 = rr1.sqrt();
    // z = sinh(J1) = (t0 R1 - t1 R0)/rho^2. Ends on the same side of x: rationalised,
    // (t0^2 R1^2 - t1^2 R0^2) = rho^2 l (t0 + t1), no cancellation and finite as rho -> 0.
    let z = if t0 * t1 > 0.0 {
        l * (t0 + t1) / (t0 * big_r1 + t1 * big_r0)
    } else {
        (t0 * big_r1 - t1 * big_r0) / rho2
    };
    // J1 = Int dt/R = asinh z = log1p(z + z^2/(1 + sqrt(1 + z^2))).
    let j1 = (z + z * z / (1.0 + (1.0 + z * z).sqrt())).ln_1p();
    let sum_r = big_r0 + big_r1;
    let inv_r01_sum = 1.0 / (big_r0 * big_r1 * sum_r);
    let inv_r01 = inv_r01_sum * sum_r;
    // J3 = Int dt/R^3 = (u0 - u1)/rho^2 = z/(R0 R1), u = t/R.
    let j3 = z * inv_r01;
    // T3 = Int t dt/R^3 = 1/R1 - 1/R0 = l (t0 + t1)/(R0 R1 (R0 + R1)).
    let t3 = l * (t0 + t1) * inv_r01_sum;
    let u0 = t0 * big_r1 * inv_r01;
    let u1 = t1 * big_r0 * inv_r01;
    let inv_rr0 = rr1 * inv_r01 * inv_r01;
    let inv_rr1 = rr0 * inv_r01 * inv_r01;
    // J5 = Int dt/R^5 = [(3u - u^3)/(3 rho^4)], with 1 - u^2 = rho^2/R^2.
    let j5 = j3 * (3.0 * (inv_rr0 + inv_rr1) + rho2 * j3 * j3) * (1.0 / 6.0);
    // T5 = Int t dt/R^5 = (1/R1^3 - 1/R0^3)/3.
    let t5 = t3 * (inv_rr0 + inv_r01 + inv_rr1) * (1.0 / 3.0);
    // e.S_int.e = J1 + Q3 with Q3 = Int t^2 dt/R^3 = J1 - rho^2 J3 (sum 2 J1 - rho^2 J3 >= J1).
    let s_ee = 2.0 * j1 - rho2 * j3;
    // e.D_int.e = J3 - 3 Q5 = Int (rho^2 - 2 t^2)/R^5 = [t/R^3]: a sum of two positive terms
    // when x is beside the segment; otherwise J3 (1 - u0^2 - u0 u1 - u1^2), using
    // Q5 = Int t^2 dt/R^5 = (u0^3 - u1^3)/(3 rho^2).
    let d_ee =
        if t0 * t1 > 0.0 { j3 * (1.0 - (u0 * u0 + u0 * u1 + u1 * u1)) } else { u0 * inv_rr0 - u1 * inv_rr1 };

    // y y^T = r r^T + t (r e^T + e r^T) + t^2 e e^T; split I = (I - e e^T) + e e^T.
    let mut stokeslet = [[0.0; 3]; 3];
    let mut doublet = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let rr = r[i] * r[j];
            let re = r[i] * e[j] + e[i] * r[j];
            let ee = e[i] * e[j];
            let perp = if i == j { 1.0 - ee } else { -ee };
            let s = j1 * perp + s_ee * ee + j3 * rr + t3 * re;
            let d = j3 * perp + d_ee * ee - 3.0 * (j5 * rr + t5 * re);
            stokeslet[i][j] = s;
            stokeslet[j][i] = s;
            doublet[i][j] = d;
            doublet[j][i] = d;
        }
    }
    SegmentIntegrals { stokeslet, doublet }
}

/// Eq. (17) and the potential doublet integrated over the straight segment p0 -> p1, field
/// point x: `Int_0^l S(x - p0 - e s) ds` and `Int_0^l D(x - p0 - e s) ds`.
///
/// Contract (checked only by `debug_assert`): `p0 != p1`, all coordinates finite, and x not on
/// the segment, i.e. `rho > 0` or `xi = (x - p0).e` outside `[0, l]`. Use
/// [`try_segment_integrals`] when the input is not known to satisfy it.
///
/// Accurate to a few ulps relative to the matrix norm for distant, collinear and near-end
/// points (the forms avoid cancellation). Beside the segment at `rho << l` the result is
/// backward stable: rounding perturbs rho by ~`eps |x - p_near|`, as one ulp of x would.
/// No allocation; 3 sqrt, 1 log1p, 4 divisions.
#[inline]
pub fn segment_integrals(x: Vec3, p0: Vec3, p1: Vec3) -> SegmentIntegrals {
    let g = geometry(x, p0, p1);
    debug_assert!(g.l > 0.0, "segment_integrals: zero-length segment");
    debug_assert!(g.rho2 > 0.0 || g.t0 * g.t1 > 0.0, "segment_integrals: field point on the segment");
    integrals(&g)
}

/// Checked [`segment_integrals`]: refuses non-finite input, a zero-length segment, a field
/// point on the segment (`rho = 0`, `0 <= xi <= l`), and inputs whose integrals overflow.
pub fn try_segment_integrals(x: Vec3, p0: Vec3, p1: Vec3) -> Result<SegmentIntegrals, SegmentError> {
    for (name, value) in [("x", x), ("p0", p0), ("p1", p1)] {
        if !is_finite(value) {
            return Err(SegmentError::NonFinite { name, value });
        }
    }
    if p0 == p1 {
        return Err(SegmentError::ZeroLength { p0 });
    }
    let g = geometry(x, p0, p1);
    if g.l == 0.0 {
        // p0 != p1 but |p1 - p0|^2 underflows.
        return Err(SegmentError::ZeroLength { p0 });
    }
    if g.rho2 == 0.0 && g.t0 >= 0.0 && g.t1 <= 0.0 {
        return Err(SegmentError::OnSegment { xi: g.t0, length: g.l });
    }
    let out = integrals(&g);
    let finite = out.stokeslet.iter().chain(out.doublet.iter()).all(|row| is_finite(*row));
    if !finite {
        return Err(SegmentError::NonFiniteResult { rho: g.rho2.sqrt(), xi: g.t0, length: g.l });
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
