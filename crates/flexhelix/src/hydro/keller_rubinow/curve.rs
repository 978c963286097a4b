//! Smooth centrelines parametrised by arc length: helix, straight rod, ring, the cubic spline
//! through a polyline ([`crate::geometry::Shape`] is the input type), and any open centreline
//! given by the caller ([`ArcLengthCurve`]: the deformed rod).

use super::KrError;
use super::spline::Spline;
use crate::geometry::Shape;
use crate::geometry::{Frame, Helix};
use crate::numerics::vec3::{Vec3, cross, dot, norm, normalize, sub};
use std::f64::consts::PI;

/// Largest turning angle between consecutive polyline edges (rad): a kink beyond this is refused.
pub const MAX_TURNING_ANGLE: f64 = PI / 6.0;
/// Largest length ratio of consecutive polyline edges.
pub const MAX_EDGE_RATIO: f64 = 4.0;
/// Most polyline points accepted.
pub const MAX_SPLINE_POINTS: usize = 100_000;
/// a must be below this fraction of the smallest radius of curvature.
const MAX_THICKNESS: f64 = 0.5;

/// An open centreline parametrised by arc length, given by the caller (e.g. the deformed
/// centreline of the nonlinear rod): it takes the dense solver.
pub trait ArcLengthCurve: Send + Sync + std::fmt::Debug {
    /// Contour length L (m).
    fn length(&self) -> f64;
    /// r(s), 0 <= s <= L.
    fn position(&self, s: f64) -> Vec3;
    /// Unit tangent t(s) = dr/ds.
    fn tangent(&self, s: f64) -> Vec3;
    /// Largest curvature |dt/ds|; by default sampled by central differences of the tangent at
    /// [`CURVATURE_SAMPLES`] points.
    fn max_curvature(&self) -> f64 {
        let l = self.length();
        let h = l / CURVATURE_SAMPLES as f64;
        (1..CURVATURE_SAMPLES)
            .map(|i| {
                let s = h * i as f64;
                norm(sub(self.tangent(s + 0.5 * h), self.tangent(s - 0.5 * h))) / h
            })
            .fold(0.0, f64::max)
    }
}

/// Samples of the default [`ArcLengthCurve::max_curvature`].
pub const CURVATURE_SAMPLES: usize = 2048;

#[derive(Debug, Clone)]
pub(crate) enum Curve {
    Helix(Helix),
    Straight { length: f64 },
    Ring { radius: f64 },
    Spline(Spline),
    General(std::sync::Arc<dyn ArcLengthCurve>),
}

fn positive(name: &'static str, value: f64) -> Result<(), KrError> {
    crate::error::InvalidParameter::positive(name, value, " m")?;
    Ok(())
}

impl Curve {
    pub(crate) fn from_shape(shape: &Shape, radius: f64) -> Result<Curve, KrError> {
        Self::checked(
            match shape {
                Shape::Helix { helix, .. } => Curve::Helix(*helix),
                Shape::Straight { length } => {
                    positive("length", *length)?;
                    Curve::Straight { length: *length }
                }
                Shape::Ring { radius: r, .. } => {
                    positive("radius", *r)?;
                    Curve::Ring { radius: *r }
                }
                Shape::Polyline { points, closed } => Curve::Spline(polyline_spline(points, *closed)?),
            },
            radius,
        )
    }

    /// A caller's centreline, checked: positive finite length, finite unit tangents.
    pub(crate) fn general(curve: std::sync::Arc<dyn ArcLengthCurve>, radius: f64) -> Result<Curve, KrError> {
        positive("length", curve.length())?;
        let l = curve.length();
        for i in 0..=64 {
            let s = l * i as f64 / 64.0;
            let (r, t) = (curve.position(s), curve.tangent(s));
            if !crate::numerics::vec3::is_finite(r) || !crate::numerics::vec3::is_finite(t) {
                return Err(KrError::NonFinite {
                    what: format!("centreline position or tangent at s = {s:e} m"),
                });
            }
            if (norm(t) - 1.0).abs() > 1e-6 {
                return Err(KrError::NonFinite {
                    what: format!("centreline tangent at s = {s:e} m (|t| = {} is not 1)", norm(t)),
                });
            }
        }
        Self::checked(Curve::General(curve), radius)
    }

    fn checked(curve: Curve, radius: f64) -> Result<Curve, KrError> {
        let kappa = curve.max_curvature();
        if radius * kappa >= MAX_THICKNESS {
            return Err(KrError::TooThick {
                radius,
                curvature_radius: 1.0 / kappa,
                max_fraction: MAX_THICKNESS,
            });
        }
        Ok(curve)
    }

    pub(crate) fn length(&self) -> f64 {
        match self {
            Curve::Helix(h) => h.length(),
            Curve::Straight { length } => *length,
            Curve::Ring { radius } => 2.0 * PI * radius,
            Curve::Spline(s) => s.length(),
            Curve::General(c) => c.length(),
        }
    }

    pub(crate) fn closed(&self) -> bool {
        match self {
            Curve::Ring { .. } => true,
            Curve::Spline(s) => s.closed(),
            _ => false,
        }
    }

    /// True for the curves that one screw motion maps onto themselves shifted in s.
    pub(crate) fn screw_symmetric(&self) -> bool {
        !matches!(self, Curve::Spline(_) | Curve::General(_))
    }

    /// Spline knots (interior, ascending), which become panel breakpoints.
    pub(crate) fn knots(&self) -> &[f64] {
        match self {
            Curve::Spline(s) => s.knots(),
            _ => &[],
        }
    }

    pub(crate) fn position(&self, s: f64) -> Vec3 {
        match self {
            Curve::Helix(h) => h.position(s),
            Curve::Straight { .. } => [0.0, 0.0, s],
            Curve::Ring { radius } => {
                let (sn, cs) = (s / radius).sin_cos();
                [radius * cs, radius * sn, 0.0]
            }
            Curve::Spline(sp) => sp.position(s),
            Curve::General(c) => c.position(s),
        }
    }

    /// Frame with t = dr/ds. For the screw-symmetric curves it is carried by the symmetry
    /// (helix: Frenet; straight: (x, y, z); ring: (inward radial, z, tangent)).
    pub(crate) fn frame(&self, s: f64) -> Frame {
        match self {
            Curve::Helix(h) => h.frame(s),
            Curve::Straight { .. } => Frame { n: [1.0, 0.0, 0.0], b: [0.0, 1.0, 0.0], t: [0.0, 0.0, 1.0] },
            Curve::Ring { radius } => {
                let (sn, cs) = (s / radius).sin_cos();
                Frame { n: [-cs, -sn, 0.0], b: [0.0, 0.0, 1.0], t: [-sn, cs, 0.0] }
            }
            Curve::Spline(_) | Curve::General(_) => {
                let t = self.tangent(s);
                let pick = if t[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
                let n = normalize(sub(pick, crate::numerics::vec3::scale(dot(pick, t), t)));
                Frame { n, b: cross(t, n), t }
            }
        }
    }

    pub(crate) fn tangent(&self, s: f64) -> Vec3 {
        match self {
            Curve::Spline(sp) => sp.tangent(s),
            Curve::General(c) => c.tangent(s),
            _ => self.frame(s).t,
        }
    }

    /// Largest curvature (the spline's sampled at 16 points per knot interval).
    pub(crate) fn max_curvature(&self) -> f64 {
        match self {
            Curve::Helix(h) => h.curvature(),
            Curve::Straight { .. } => 0.0,
            Curve::Ring { radius } => 1.0 / radius,
            Curve::Spline(sp) => {
                let mut edges = vec![0.0];
                edges.extend_from_slice(sp.knots());
                edges.push(sp.length());
                let mut k: f64 = 0.0;
                for w in edges.windows(2) {
                    for j in 0..=16 {
                        k = k.max(sp.curvature(w[0] + (w[1] - w[0]) * j as f64 / 16.0));
                    }
                }
                k
            }
            Curve::General(c) => c.max_curvature(),
        }
    }

    /// Closest approach of two points of the centreline that are not local neighbours, when
    /// known in closed form (helix: the neighbouring turn).
    pub(crate) fn neighbour_distance(&self) -> Option<f64> {
        match self {
            Curve::Helix(h) => h.neighbour_distance(),
            _ => None,
        }
    }
}

fn polyline_spline(points: &[Vec3], closed: bool) -> Result<Spline, KrError> {
    let bad = |reason: String| Err(KrError::BadPolyline { reason });
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed || points.len() > MAX_SPLINE_POINTS {
        return bad(format!(
            "{} points given; need {needed}..={MAX_SPLINE_POINTS} for a{} polyline",
            points.len(),
            if closed { " closed" } else { "n open" }
        ));
    }
    if let Some(k) = points.iter().position(|p| !crate::numerics::vec3::is_finite(*p)) {
        return bad(format!("point {k} is not finite"));
    }
    let m = points.len();
    let n_edges = if closed { m } else { m - 1 };
    let edge = |k: usize| sub(points[(k + 1) % m], points[k]);
    let total: f64 = (0..n_edges).map(|k| norm(edge(k))).sum();
    for k in 0..n_edges {
        if norm(edge(k)) <= 1e-12 * total {
            return bad(format!("edge {k} has zero length (repeated point)"));
        }
    }
    let pairs = if closed { n_edges } else { n_edges - 1 };
    for k in 0..pairs {
        let (e1, e2) = (edge(k), edge((k + 1) % n_edges));
        let angle = (dot(e1, e2) / (norm(e1) * norm(e2))).clamp(-1.0, 1.0).acos();
        if angle > MAX_TURNING_ANGLE {
            return bad(format!(
                "the polyline turns by {:.1} deg at point {} (edges {k} and {}), more than the {:.0} deg \
                 a smooth spline interpolant allows: the polyline is kinked or too coarse; add points",
                angle.to_degrees(),
                (k + 1) % m,
                (k + 1) % n_edges,
                MAX_TURNING_ANGLE.to_degrees()
            ));
        }
        let ratio = norm(e1).max(norm(e2)) / norm(e1).min(norm(e2));
        if ratio > MAX_EDGE_RATIO {
            return bad(format!(
                "edges {k} and {} differ in length by a factor {ratio:.2} (at most {MAX_EDGE_RATIO}): \
                 the spline would overshoot; resample the polyline more evenly",
                (k + 1) % n_edges
            ));
        }
    }
    let spline = Spline::new(points, closed)?;
    let angle = spline.max_chord_angle();
    if spline.min_speed() < 0.5 || angle > 2.0 * MAX_TURNING_ANGLE {
        return bad(format!(
            "the spline through the points deviates from the chords by up to {:.1} deg: the polyline is \
             too coarse for a smooth interpolant",
            angle.to_degrees()
        ));
    }
    Ok(spline)
}
