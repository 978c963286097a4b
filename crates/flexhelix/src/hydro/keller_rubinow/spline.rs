//! Cubic spline through polyline points, parametrised by arc length.
//!
//! Each component is a C^2 cubic spline in the cumulative chord length u (knots u_k at the
//! points), not-a-knot at the ends of an open polyline, periodic for a closed one (moment form,
//! de Boor 1978, ch. IV). The true arc length s(u) = Int |r'(u)| du is tabulated at the knots with
//! 20-point Gauss–Legendre per interval and inverted by Newton's method, so r(s) is an
//! arc-length parametrisation (|dr/ds| = 1 to rounding).

use super::KrError;
use crate::numerics::vec3::{Vec3, add, dot, norm, scale, sub};

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Spline {
    points: Vec<Vec3>,
    /// Chord-length knots u_0 = 0 .. u_n.
    u: Vec<f64>,
    /// Second derivatives d^2 r / du^2 at the knots.
    m: Vec<Vec3>,
    /// Arc length at the knots.
    s: Vec<f64>,
    closed: bool,
}

const ARC_NODES: usize = 20;

impl Spline {
    /// `points` without repetition of the first for a closed loop; at least 2 (open) or 3 points.
    pub(crate) fn new(points: &[Vec3], closed: bool) -> Result<Spline, KrError> {
        let mut p = points.to_vec();
        if closed {
            p.push(points[0]);
        }
        let n = p.len() - 1;
        let mut u = vec![0.0];
        for k in 0..n {
            u.push(u[k] + norm(sub(p[k + 1], p[k])));
        }
        let h: Vec<f64> = (0..n).map(|k| u[k + 1] - u[k]).collect();
        let slope = |k: usize| scale(1.0 / h[k], sub(p[k + 1], p[k]));
        let m = if closed { periodic_moments(&h, &slope) } else { not_a_knot_moments(&h, &slope) };
        let mut spline = Spline { points: p, u, m, s: vec![0.0], closed };
        for k in 0..n {
            let len = spline.arc(k, spline.u[k + 1]);
            spline.s.push(spline.s[k] + len);
        }
        if spline.s.iter().any(|x| !x.is_finite()) {
            return Err(KrError::BadPolyline { reason: "the spline's arc length is not finite".into() });
        }
        Ok(spline)
    }

    pub(crate) fn length(&self) -> f64 {
        *self.s.last().unwrap()
    }
    pub(crate) fn closed(&self) -> bool {
        self.closed
    }
    /// Arc lengths of the interior knots (the polyline's points).
    pub(crate) fn knots(&self) -> &[f64] {
        &self.s[1..self.s.len() - 1]
    }

    fn interval(&self, k: usize, u: f64) -> (f64, f64, f64) {
        let h = self.u[k + 1] - self.u[k];
        ((self.u[k + 1] - u) / h, (u - self.u[k]) / h, h)
    }

    /// r(u) on interval k.
    fn eval(&self, k: usize, u: f64) -> Vec3 {
        let (a, b, h) = self.interval(k, u);
        let c = h * h / 6.0;
        let lin = add(scale(a, self.points[k]), scale(b, self.points[k + 1]));
        add(lin, add(scale((a * a * a - a) * c, self.m[k]), scale((b * b * b - b) * c, self.m[k + 1])))
    }

    /// dr/du on interval k.
    fn deriv(&self, k: usize, u: f64) -> Vec3 {
        let (a, b, h) = self.interval(k, u);
        let chord = scale(1.0 / h, sub(self.points[k + 1], self.points[k]));
        add(
            chord,
            add(
                scale(-(3.0 * a * a - 1.0) * h / 6.0, self.m[k]),
                scale((3.0 * b * b - 1.0) * h / 6.0, self.m[k + 1]),
            ),
        )
    }

    /// d^2 r/du^2 on interval k.
    fn deriv2(&self, k: usize, u: f64) -> Vec3 {
        let (a, b, _) = self.interval(k, u);
        add(scale(a, self.m[k]), scale(b, self.m[k + 1]))
    }

    /// Int_{u_k}^{u} |r'| du.
    fn arc(&self, k: usize, u: f64) -> f64 {
        let rule = gauss();
        let (lo, half) = (self.u[k], 0.5 * (u - self.u[k]));
        rule.iter().map(|(x, w)| w * half * norm(self.deriv(k, lo + half * (x + 1.0)))).sum()
    }

    /// Interval and chord parameter u of arc length s.
    fn locate(&self, s: f64) -> (usize, f64) {
        let n = self.u.len() - 1;
        let s = s.clamp(0.0, self.length());
        let k = match self.s.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(k) => k.min(n - 1),
            Err(k) => (k.max(1) - 1).min(n - 1),
        };
        let target = s - self.s[k];
        let (s_len, h) = (self.s[k + 1] - self.s[k], self.u[k + 1] - self.u[k]);
        let mut u = self.u[k] + h * target / s_len;
        for _ in 0..30 {
            let du = (self.arc(k, u) - target) / norm(self.deriv(k, u));
            u = (u - du).clamp(self.u[k], self.u[k + 1]);
            if du.abs() <= 1e-15 * h {
                break;
            }
        }
        (k, u)
    }

    pub(crate) fn position(&self, s: f64) -> Vec3 {
        let (k, u) = self.locate(s);
        self.eval(k, u)
    }

    pub(crate) fn tangent(&self, s: f64) -> Vec3 {
        let (k, u) = self.locate(s);
        let d = self.deriv(k, u);
        scale(1.0 / norm(d), d)
    }

    /// Curvature |r' x r''| / |r'|^3 at s.
    pub(crate) fn curvature(&self, s: f64) -> f64 {
        let (k, u) = self.locate(s);
        let (d1, d2) = (self.deriv(k, u), self.deriv2(k, u));
        let n1 = norm(d1);
        norm(crate::numerics::vec3::cross(d1, d2)) / (n1 * n1 * n1)
    }

    /// Smallest |dr/du| over the intervals (1 for a straight chord; near 0 means the spline
    /// nearly stops or doubles back between two points).
    pub(crate) fn min_speed(&self) -> f64 {
        let mut v = f64::INFINITY;
        for k in 0..self.u.len() - 1 {
            for j in 0..=8 {
                let u = self.u[k] + (self.u[k + 1] - self.u[k]) * j as f64 / 8.0;
                v = v.min(norm(self.deriv(k, u)));
            }
        }
        v
    }

    /// Largest angle between r'(u) and the chord of its interval.
    pub(crate) fn max_chord_angle(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for k in 0..self.u.len() - 1 {
            let chord = sub(self.points[k + 1], self.points[k]);
            for j in 0..=8 {
                let u = self.u[k] + (self.u[k + 1] - self.u[k]) * j as f64 / 8.0;
                let d = self.deriv(k, u);
                let c = (dot(d, chord) / (norm(d) * norm(chord))).clamp(-1.0, 1.0);
                worst = worst.max(c.acos());
            }
        }
        worst
    }
}

fn gauss() -> &'static [(f64, f64)] {
    use std::sync::OnceLock;
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| crate::numerics::quadrature::gauss_legendre(ARC_NODES))
}

/// Thomas algorithm for a tridiagonal system (sub, diag, sup; sub[0], sup[n-1] unused).
fn thomas(sub_: &[f64], diag: &[f64], sup: &[f64], rhs: &[Vec3]) -> Vec<Vec3> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![[0.0; 3]; n];
    c[0] = sup[0] / diag[0];
    d[0] = scale(1.0 / diag[0], rhs[0]);
    for i in 1..n {
        let den = diag[i] - sub_[i] * c[i - 1];
        c[i] = if i + 1 < n { sup[i] / den } else { 0.0 };
        d[i] = scale(1.0 / den, sub(rhs[i], scale(sub_[i], d[i - 1])));
    }
    for i in (0..n - 1).rev() {
        d[i] = sub(d[i], scale(c[i], d[i + 1]));
    }
    d
}

/// Second derivatives of the not-a-knot spline: continuity of r' at the interior knots and of
/// r''' at u_1 and u_{n-1}, with M_0 and M_n eliminated (the reduced system is tridiagonal and
/// diagonally dominant). Two points: a straight line; three: the parabola.
fn not_a_knot_moments(h: &[f64], slope: &dyn Fn(usize) -> Vec3) -> Vec<Vec3> {
    let n = h.len();
    if n == 1 {
        return vec![[0.0; 3]; 2];
    }
    if n == 2 {
        // One parabola: M constant, 6 (slope_1 - slope_0) = 3 (h0 + h1) M.
        let m = scale(2.0 / (h[0] + h[1]), sub(slope(1), slope(0)));
        return vec![m; 3];
    }
    // Unknowns M_1 .. M_{n-1}.
    let k = n - 1;
    let mut a = vec![0.0; k];
    let mut b = vec![0.0; k];
    let mut c = vec![0.0; k];
    let mut r = vec![[0.0; 3]; k];
    for i in 1..n {
        let row = i - 1;
        a[row] = h[i - 1];
        b[row] = 2.0 * (h[i - 1] + h[i]);
        c[row] = h[i];
        r[row] = scale(6.0, sub(slope(i), slope(i - 1)));
    }
    // M_0 = ((h0 + h1) M_1 - h0 M_2) / h1.
    let (h0, h1) = (h[0], h[1]);
    b[0] += a[0] * (h0 + h1) / h1;
    c[0] -= a[0] * h0 / h1;
    // M_n = ((h_{n-1} + h_{n-2}) M_{n-1} - h_{n-1} M_{n-2}) / h_{n-2}.
    let (hl, hm) = (h[n - 1], h[n - 2]);
    b[k - 1] += c[k - 1] * (hl + hm) / hm;
    if k >= 2 {
        a[k - 1] -= c[k - 1] * hl / hm;
    } else {
        // n = 2 handled above; k = 1 cannot happen here.
        unreachable!("not-a-knot with three intervals has k >= 2");
    }
    let inner = thomas(&a, &b, &c, &r);
    let mut m = vec![[0.0; 3]; n + 1];
    m[1..n].copy_from_slice(&inner);
    m[0] = scale(1.0 / h1, sub(scale(h0 + h1, m[1]), scale(h0, m[2])));
    m[n] = scale(1.0 / hm, sub(scale(hl + hm, m[n - 1]), scale(hl, m[n - 2])));
    m
}

/// Second derivatives of the periodic spline (cyclic tridiagonal, Sherman–Morrison).
fn periodic_moments(h: &[f64], slope: &dyn Fn(usize) -> Vec3) -> Vec<Vec3> {
    let n = h.len();
    let prev = |i: usize| (i + n - 1) % n;
    let mut a = vec![0.0; n];
    let mut b = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut r = vec![[0.0; 3]; n];
    for i in 0..n {
        a[i] = h[prev(i)];
        b[i] = 2.0 * (h[prev(i)] + h[i]);
        c[i] = h[i];
        r[i] = scale(6.0, sub(slope(i), slope(prev(i))));
    }
    // A = T + u v^T with u = (gamma, 0.., c_{n-1}), v = (1, 0.., a_0 / gamma).
    let (alpha, beta) = (c[n - 1], a[0]);
    let gamma = -b[0];
    let mut bb = b.clone();
    bb[0] -= gamma;
    bb[n - 1] -= alpha * beta / gamma;
    let x = thomas(&a, &bb, &c, &r);
    let mut uvec = vec![[0.0; 3]; n];
    uvec[0] = [gamma; 3];
    uvec[n - 1] = [alpha; 3];
    let z = thomas(&a, &bb, &c, &uvec);
    let mut m = vec![[0.0; 3]; n + 1];
    for comp in 0..3 {
        let vx = x[0][comp] + beta / gamma * x[n - 1][comp];
        let vz = z[0][comp] + beta / gamma * z[n - 1][comp];
        let f = vx / (1.0 + vz);
        for i in 0..n {
            m[i][comp] = x[i][comp] - f * z[i][comp];
        }
    }
    m[n] = m[0];
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn periodic_spline_through_a_circle_has_unit_speed_and_converges_at_fourth_order() {
        let mut errs = Vec::new();
        for n in [16, 32, 64] {
            let pts: Vec<Vec3> = (0..n)
                .map(|k| (2.0 * PI * k as f64 / n as f64).sin_cos())
                .map(|(s, c)| [c, s, 0.0])
                .collect();
            let sp = Spline::new(&pts, true).unwrap();
            assert!((sp.length() - 2.0 * PI).abs() < 1e-3);
            let mut e: f64 = 0.0;
            for j in 0..200 {
                let s = sp.length() * j as f64 / 200.0;
                let r = sp.position(s);
                e = e.max((norm(r) - 1.0).abs());
                // Unit speed: finite difference of the arc-length parametrisation.
                let d = 1e-6;
                let v = norm(sub(sp.position((s + d).min(sp.length())), sp.position((s - d).max(0.0))));
                let span = (s + d).min(sp.length()) - (s - d).max(0.0);
                assert!((v / span - 1.0).abs() < 1e-6, "speed {}", v / span);
            }
            errs.push(e);
        }
        for w in errs.windows(2) {
            assert!(w[0] / w[1] > 12.0, "{errs:?}");
        }
    }

    #[test]
    fn not_a_knot_spline_interpolates_and_keeps_straight_lines_straight() {
        // Points on the planar cubic y = x^3 - x: not-a-knot reproduces cubics in the chord
        // parameter only if it is linear in x; check the weaker property of interpolation and
        // a straight line exactly.
        let line: Vec<Vec3> = (0..6).map(|k| [k as f64, 2.0 * k as f64, 0.0]).collect();
        let sp = Spline::new(&line, false).unwrap();
        assert!((sp.length() - 5.0 * 5f64.sqrt()).abs() < 1e-12);
        let r = sp.position(1.3 * 5f64.sqrt());
        assert!(norm(sub(r, [1.3, 2.6, 0.0])) < 1e-12);
        let pts: Vec<Vec3> = (0..7).map(|k| k as f64 * 0.3).map(|x| [x, x * x * x - x, 0.0]).collect();
        let sp = Spline::new(&pts, false).unwrap();
        for k in 0..7 {
            assert!(norm(sub(sp.position(sp.s[k]), pts[k])) < 1e-12);
        }
    }
}
