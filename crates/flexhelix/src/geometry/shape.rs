//! Centreline shapes: helix, straight rod, ring and polyline, before discretisation.

use super::{Centreline, GeometryError, Helix};
use crate::error::InvalidParameter;
use crate::numerics::vec3::{Vec3, norm, sub};
use std::f64::consts::PI;

/// How a smooth curve (helix, ring) is cut into straight segments of equal arc length h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CurveDiscretisation {
    /// Segment beta is the tangent line r(s_beta) +/- (h/2) t(s_beta), centred on the curve:
    /// the collocation centre r(s_beta) lies on the true centreline (the paper's x_alpha). The
    /// segments do not join exactly (gaps of order h^2 kappa). Chosen as default: see docs/sbt.md.
    #[default]
    Tangent,
    /// Segment beta is the chord r(s_k) -> r(s_k+1): a closed polygon inscribed in the curve. Its
    /// midpoint lies a sagitta R(1 - cos(sigma h/2)) inside the curve.
    Chord,
}

/// The undiscretised centreline, from which [`Centreline`] is built for a number of segments.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// The helix of Eq. (1), s in [0, L].
    Helix { helix: Helix, discretisation: CurveDiscretisation },
    /// A straight rod of `length` along +z from the origin.
    Straight { length: f64 },
    /// A closed circle of centreline radius `radius` in the xy plane, centred on the origin.
    Ring { radius: f64, discretisation: CurveDiscretisation },
    /// Straight edges through `points` (closed: back to the first point).
    Polyline { points: Vec<Vec3>, closed: bool },
}

impl Shape {
    /// Total arc length L.
    pub fn length(&self) -> f64 {
        match self {
            Shape::Helix { helix, .. } => helix.length(),
            Shape::Straight { length } => *length,
            Shape::Ring { radius, .. } => 2.0 * PI * radius,
            Shape::Polyline { points, closed } => {
                edges(points, *closed).iter().map(|(p, q)| norm(sub(*q, *p))).sum()
            }
        }
    }

    /// Largest curvature of the smooth centreline (0 for straight pieces and polylines).
    pub fn max_curvature(&self) -> f64 {
        match self {
            Shape::Helix { helix, .. } => helix.curvature(),
            Shape::Ring { radius, .. } => 1.0 / radius,
            Shape::Straight { .. } | Shape::Polyline { .. } => 0.0,
        }
    }

    /// Smallest number of segments the shape can be cut into (one per polyline edge).
    pub fn min_pieces(&self) -> usize {
        match self {
            Shape::Polyline { points, closed } => edges(points, *closed).len(),
            Shape::Ring { .. } => 3,
            _ => 1,
        }
    }

    /// Checks the shape's own parameters.
    ///
    /// # Errors
    /// A non-positive length or radius, or a polyline with too few points or a zero-length edge.
    pub fn validate(&self) -> Result<(), GeometryError> {
        match self {
            Shape::Helix { .. } => Ok(()),
            Shape::Straight { length } => positive("length", *length),
            Shape::Ring { radius, .. } => positive("radius", *radius),
            Shape::Polyline { points, closed } => {
                let needed = if *closed { 3 } else { 2 };
                if points.len() < needed || points.iter().any(|p| !crate::numerics::vec3::is_finite(*p)) {
                    return Err(GeometryError::BadPolyline {
                        reason: format!(
                            "{} points given; need at least {needed} finite points for a{} polyline",
                            points.len(),
                            if *closed { " closed" } else { "n open" }
                        ),
                    });
                }
                let total = self.length();
                let n = points.len();
                for (k, (p, q)) in edges(points, *closed).iter().enumerate() {
                    let length = norm(sub(*q, *p));
                    if !total.is_finite() || !length.is_finite() {
                        return Err(GeometryError::PolylineTooLarge {
                            from: k + 1,
                            to: (k + 1) % n + 1,
                            length,
                        });
                    }
                    if length <= 1e-12 * total {
                        return Err(GeometryError::BadPolyline {
                            reason: format!(
                                "the edge from point {} to point {} is {length:e} m long, less than 1e-12 of \
                                 the polyline's length {total:e} m (a repeated point)",
                                k + 1,
                                (k + 1) % n + 1
                            ),
                        });
                    }
                }
                Ok(())
            }
        }
    }

    /// Cuts the shape into `n` straight segments.
    ///
    /// # Errors
    /// [`Shape::validate`]'s errors, or fewer segments than [`Shape::min_pieces`].
    pub fn discretise(&self, n: usize) -> Result<Centreline, GeometryError> {
        self.validate()?;
        if n < self.min_pieces() {
            return Err(GeometryError::TooFewSegments { n, min: self.min_pieces() });
        }
        Ok(match self {
            Shape::Helix { helix, discretisation } => Centreline::helix(helix, n, *discretisation),
            Shape::Straight { length } => Centreline::straight(*length, n),
            Shape::Ring { radius, discretisation } => Centreline::ring(*radius, n, *discretisation),
            Shape::Polyline { points, closed } => Centreline::polyline(points, *closed, n),
        })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), GeometryError> {
    InvalidParameter::positive(name, value, " m")?;
    Ok(())
}

pub(super) fn edges(points: &[Vec3], closed: bool) -> Vec<(Vec3, Vec3)> {
    let mut e: Vec<(Vec3, Vec3)> = points.windows(2).map(|w| (w[0], w[1])).collect();
    if closed && points.len() > 2 {
        e.push((points[points.len() - 1], points[0]));
    }
    e
}
