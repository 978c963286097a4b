//! Which segment counts N give a well-posed collocation system (measured; docs/sbt.md).
//!
//! Collocating at distance a from straight segments gives a first-kind integral equation: the
//! kernel smooths over a length ~a, so once h is short compared with a the zig-zag modes of K
//! are barely seen by Q and the condition number grows exponentially.

use super::SbtError;
use crate::geometry::{Centreline, Shape};
use crate::numerics::vec3::{Vec3, norm, sub};

/// Shortest allowed segment, in units of the filament radius: h >= H_MIN_OVER_A a.
pub const H_MIN_OVER_A: f64 = 2.5;
/// Segment length aimed at when N is chosen automatically, in units of a.
pub const H_AUTO_OVER_A: f64 = 4.0;
/// Largest allowed N (memory: Q, factored in place, takes 8 (3N)^2 bytes = 1.15 GB at N = 4000).
pub const MAX_SEGMENTS: usize = 4000;
/// Largest N chosen automatically (a 4500 x 4500 LU: about 3 s on 2 cores).
pub const MAX_AUTO_SEGMENTS: usize = 1500;
/// Largest allowed turning angle h kappa of one segment on a curved centreline.
pub const MAX_H_KAPPA: f64 = 0.5;

/// Allowed N for `shape` with filament radius a: h = L/N must satisfy h >= H_MIN_OVER_A a
/// (stability), h kappa <= MAX_H_KAPPA (resolution of the curvature), N <= MAX_SEGMENTS, and
/// N >= the number of polyline edges.
pub fn stable_segment_range(
    shape: &Shape,
    filament_radius: f64,
) -> Result<std::ops::RangeInclusive<usize>, SbtError> {
    let (min, max) = bounds(shape, filament_radius);
    if min > max {
        return Err(SbtError::NoStableSegmentCount { reason: no_stable_reason(shape, filament_radius) });
    }
    Ok(min..=max)
}

/// N for h close to H_AUTO_OVER_A a, inside [`stable_segment_range`] and at most
/// MAX_AUTO_SEGMENTS.
pub fn auto_segments(shape: &Shape, filament_radius: f64) -> Result<usize, SbtError> {
    let range = stable_segment_range(shape, filament_radius)?;
    let target = (shape.length() / (H_AUTO_OVER_A * filament_radius)).round();
    let target =
        if target.is_finite() { target.min(MAX_AUTO_SEGMENTS as f64) as usize } else { MAX_AUTO_SEGMENTS };
    Ok(target.clamp(*range.start(), *range.end()))
}

fn bounds(shape: &Shape, a: f64) -> (usize, usize) {
    let l = shape.length();
    let stable = (l / (H_MIN_OVER_A * a) * (1.0 + 1e-12)).floor();
    let max = if stable.is_finite() { stable.min(MAX_SEGMENTS as f64) as usize } else { MAX_SEGMENTS };
    let kappa = shape.max_curvature();
    let resolve = (l * kappa / MAX_H_KAPPA * (1.0 - 1e-12)).ceil() as usize;
    let min = shape.min_pieces().max(resolve).max(1);
    (min, max)
}

/// The largest N the stability limit h >= H_MIN_OVER_A a allows (before the memory cap).
fn stable_max(shape: &Shape, a: f64) -> f64 {
    (shape.length() / (H_MIN_OVER_A * a) * (1.0 + 1e-12)).floor()
}

/// The smallest N that resolves the curvature, h kappa <= MAX_H_KAPPA.
fn resolving_min(shape: &Shape) -> usize {
    (shape.length() * shape.max_curvature() / MAX_H_KAPPA * (1.0 - 1e-12)).ceil() as usize
}

/// Why N lies outside the allowed range (text for [`SbtError::SegmentsOutOfRange`]). Each bound
/// has its own reason: the stability limit and the memory cap bound N from above, the curvature
/// and the polyline's edges from below.
pub(super) fn range_reason(shape: &Shape, a: f64, n: usize) -> String {
    let (min, max) = bounds(shape, a);
    let l = shape.length();
    let h = l / n as f64;
    let kappa = shape.max_curvature();
    if n > max && (n as f64) > stable_max(shape, a) {
        format!(
            "h = L/N = {:.3} a is shorter than the stability limit {H_MIN_OVER_A} a \
             (ill-conditioned first-kind system); give at most N = {max}",
            h / a
        )
    } else if n > max {
        format!("N > {MAX_SEGMENTS} would need more than {:.2} GB for Q; give at most N = {max}", mem_gb(n))
    } else if n < shape.min_pieces() {
        format!("the polyline has {} edges, and each needs at least one segment", shape.min_pieces())
    } else if n < min {
        format!(
            "h kappa = {:.3} exceeds {MAX_H_KAPPA}: segments too long to follow the curvature \
             (h = {:.3} a); give at least N = {min}",
            h * kappa,
            h / a
        )
    } else {
        format!("N = {n} is inside {min}..={max}")
    }
}

/// Why no N is allowed (text for [`SbtError::NoStableSegmentCount`]), with advice that works:
/// a filament too thick for its curvature needs a thinner one, but one too long for the memory
/// cap does not get better with a thinner filament, only with a shorter one.
pub(super) fn no_stable_reason(shape: &Shape, a: f64) -> String {
    let l = shape.length();
    let kappa = shape.max_curvature();
    let stable = stable_max(shape, a);
    let resolve = resolving_min(shape);
    let pieces = shape.min_pieces();
    let mut why = Vec::new();
    if (resolve as f64) > stable {
        why.push(format!(
            "following the curvature (h kappa <= {MAX_H_KAPPA}) needs N >= {resolve}, but the stability \
             limit h >= {H_MIN_OVER_A} a allows at most N = {stable}: the filament is too thick for its \
             curvature (a kappa = {:.3}, allowed up to {:.1}); use a filament radius below {:e} m or model \
             = \"rft\"",
            a * kappa,
            MAX_H_KAPPA / H_MIN_OVER_A,
            MAX_H_KAPPA / (H_MIN_OVER_A * kappa)
        ));
    }
    if resolve > MAX_SEGMENTS {
        let max_length = MAX_SEGMENTS as f64 * MAX_H_KAPPA / kappa;
        let shorter = match shape {
            Shape::Helix { helix, .. } => format!(
                "at most {:.0} turns ({max_length:.3e} m) of this helix",
                (max_length / l * helix.turns()).floor()
            ),
            _ => format!("at most {max_length:.3e} m long"),
        };
        why.push(format!(
            "following the curvature (h kappa <= {MAX_H_KAPPA}) along L = {l:.4e} m needs N >= {resolve} \
             segments, more than the cap N <= {MAX_SEGMENTS} ({:.2} GB for Q at N = {resolve}); a thinner \
             filament does not help: use a shorter filament, {shorter}, or model = \"rft\"",
            mem_gb(resolve)
        ));
    }
    if pieces > MAX_SEGMENTS {
        why.push(format!(
            "the polyline has {pieces} edges, each needs a segment, and N is capped at {MAX_SEGMENTS} \
             (memory); use fewer points"
        ));
    } else if (pieces as f64) > stable {
        why.push(format!(
            "the polyline has {pieces} edges, each needs a segment of at least {H_MIN_OVER_A} a, but its \
             length allows only {stable}; space the points further apart or use a thinner filament"
        ));
    }
    if why.is_empty() {
        let (min, max) = bounds(shape, a);
        why.push(format!("the allowed range {min}..={max} is empty"));
    }
    why.join("; and ")
}

fn mem_gb(n: usize) -> f64 {
    8.0 * (3.0 * n as f64).powi(2) / 1e9
}

/// Checks a prebuilt centreline: every segment at least H_MIN_OVER_A a, N <= MAX_SEGMENTS.
pub(super) fn check_centreline(c: &Centreline, a: f64) -> Result<(), SbtError> {
    let n = c.len();
    let hmin = c.min_segment_length();
    let max_stable = (c.length() / (H_MIN_OVER_A * a)).floor() as usize;
    if n == 0 {
        return Err(SbtError::SegmentsOutOfRange {
            n,
            min: 1,
            max: MAX_SEGMENTS.min(max_stable),
            reason: "empty centreline".into(),
        });
    }
    if n > MAX_SEGMENTS {
        return Err(SbtError::SegmentsOutOfRange {
            n,
            min: 1,
            max: MAX_SEGMENTS,
            reason: format!("N > {MAX_SEGMENTS} would need {:.2} GB for Q", mem_gb(n)),
        });
    }
    if hmin < H_MIN_OVER_A * a * (1.0 - 1e-12) {
        return Err(SbtError::SegmentsOutOfRange {
            n,
            min: 1,
            max: MAX_SEGMENTS.min(max_stable),
            reason: format!(
                "the shortest segment is {:.3} a, below the stability limit {H_MIN_OVER_A} a",
                hmin / a
            ),
        });
    }
    Ok(())
}

/// Thinnest filament slender-body theory takes, relative to the filament's size (its length or
/// its largest coordinate): collocation points lie at distance a from the centreline, and below
/// about eps |r| that distance is lost to rounding (a point on a segment, whose integrals diverge).
pub const MIN_RADIUS_RATIO: f64 = 1e-8;

/// a >= [`MIN_RADIUS_RATIO`] x (the larger of L and max |r|).
pub(super) fn check_scale(shape: &Shape, a: f64) -> Result<(), SbtError> {
    let extent = match shape {
        Shape::Helix { helix, .. } => helix.radius().hypot(norm(helix.position(helix.length()))),
        Shape::Ring { radius, .. } => *radius,
        Shape::Straight { length } => *length,
        Shape::Polyline { points, .. } => points.iter().map(|p| norm(*p)).fold(0.0, f64::max),
    };
    let size = extent.max(shape.length());
    if a >= MIN_RADIUS_RATIO * size {
        return Ok(());
    }
    Err(SbtError::TooThin { filament_radius: a, size })
}

/// Every polyline edge finite and at least H_MIN_OVER_A a long (the stability limit; the segment
/// range bounds only the total length), edge by edge.
pub(super) fn check_edges(points: &[Vec3], closed: bool, a: f64) -> Result<(), SbtError> {
    let n = points.len();
    let m = if closed { n } else { n.saturating_sub(1) };
    for i in 0..m {
        let length = norm(sub(points[(i + 1) % n], points[i]));
        if !length.is_finite() {
            let e =
                crate::geometry::GeometryError::PolylineTooLarge { from: i + 1, to: (i + 1) % n + 1, length };
            return Err(e.into());
        }
        if length < H_MIN_OVER_A * a * (1.0 - 1e-12) {
            return Err(SbtError::ShortEdge { from: i + 1, to: (i + 1) % n + 1, length, filament_radius: a });
        }
    }
    Ok(())
}

/// Every segment of a discretised shape at least H_MIN_OVER_A a long; `given`: N was given.
pub(super) fn check_segments(c: &Centreline, a: f64, given: bool) -> Result<(), SbtError> {
    let shortest = c.min_segment_length();
    if shortest >= H_MIN_OVER_A * a * (1.0 - 1e-12) {
        return Ok(());
    }
    Err(SbtError::ShortSegment { shortest, filament_radius: a, segments: c.len(), given })
}
