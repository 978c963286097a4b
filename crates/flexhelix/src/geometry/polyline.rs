//! Polylines a filament of radius a can follow: finite edges, no fold, no self-crossing.

use super::GeometryError;
use crate::numerics::vec3::{Vec3, add, dot, norm, scale, sub};

/// Sharpest turn between consecutive polyline edges, degrees.
pub const MAX_POLYLINE_TURN_DEG: f64 = 135.0;

/// Checks that a filament of radius `a` can follow the polyline through `points` (closed: an edge
/// back to the first point): every edge of finite length, no turn sharper than
/// [`MAX_POLYLINE_TURN_DEG`], and no two non-adjacent edges closer than the diameter 2a.
///
/// A point at distance a from its own edge cannot then lie on another edge: on the neighbouring
/// edge after a turn by theta it can only when |cot theta| >= h/(2a), i.e. for theta >= 141 deg
/// at the slender-body stability limit h = 2.5 a. Points are numbered from 1 in errors.
///
/// # Errors
/// [`GeometryError::PolylineTooLarge`], [`GeometryError::PolylineKink`] or
/// [`GeometryError::PolylineSelfCrossing`].
pub fn check_polyline(points: &[Vec3], closed: bool, a: f64) -> Result<(), GeometryError> {
    let n = points.len();
    let m = if closed { n } else { n.saturating_sub(1) };
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    let mut dirs = Vec::with_capacity(m);
    for i in 0..m {
        let (p, q) = edge(i);
        let length = norm(sub(q, p));
        if !length.is_finite() {
            return Err(GeometryError::PolylineTooLarge { from: i + 1, to: (i + 1) % n + 1, length });
        }
        dirs.push(scale(1.0 / length, sub(q, p)));
    }
    let pairs = if closed { m } else { m.saturating_sub(1) };
    for i in 0..pairs {
        let j = (i + 1) % m;
        let turn = dot(dirs[i], dirs[j]).clamp(-1.0, 1.0).acos().to_degrees();
        if turn > MAX_POLYLINE_TURN_DEG {
            return Err(GeometryError::PolylineKink { turn_deg: turn, point: j + 1 });
        }
    }
    for i in 0..m {
        for j in i + 2..m {
            if closed && i == 0 && j == m - 1 {
                continue;
            }
            let (p1, q1) = edge(i);
            let (p2, q2) = edge(j);
            let distance = segment_distance(p1, q1, p2, q2);
            if distance < 2.0 * a {
                return Err(GeometryError::PolylineSelfCrossing {
                    first: i + 1,
                    second: j + 1,
                    distance,
                    diameter: 2.0 * a,
                });
            }
        }
    }
    Ok(())
}

/// Shortest distance between the segments p1-q1 and p2-q2 (Ericson, Real-Time Collision
/// Detection, 5.1.9).
pub fn segment_distance(p1: Vec3, q1: Vec3, p2: Vec3, q2: Vec3) -> f64 {
    let (d1, d2, r) = (sub(q1, p1), sub(q2, p2), sub(p1, p2));
    let (aa, ee, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    let c = dot(d1, r);
    let b = dot(d1, d2);
    let denom = aa * ee - b * b;
    let mut s = if denom > 0.0 { ((b * f - c * ee) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / ee;
    if t < 0.0 {
        t = 0.0;
        s = (-c / aa).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / aa).clamp(0.0, 1.0);
    }
    norm(sub(add(p1, scale(s, d1)), add(p2, scale(t, d2))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_against_hand_values() {
        let d = segment_distance;
        // Crossing in a point, skew at height 2, parallel offset, collinear gap, end to interior.
        assert_eq!(d([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0]), 0.0);
        assert!((d([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, -1.0, 2.0], [1.0, 1.0, 2.0]) - 2.0).abs() < 1e-15);
        assert!((d([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 3.0, 0.0], [4.0, 3.0, 0.0]) - 3.0).abs() < 1e-15);
        assert!((d([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.5, 0.0, 0.0], [5.0, 0.0, 0.0]) - 2.5).abs() < 1e-15);
        assert!((d([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, -1.0, 0.0], [3.0, 1.0, 0.0]) - 2.0).abs() < 1e-15);
        // Symmetric in its two segments, and brute force agrees on a skew pair.
        let (p1, q1, p2, q2) = ([0.1, 0.2, 0.3], [1.7, -0.4, 0.9], [0.5, 1.5, -0.2], [1.1, -0.8, 1.4]);
        let brute = (0..=400)
            .flat_map(|i| (0..=400).map(move |j| (i as f64 / 400.0, j as f64 / 400.0)))
            .map(|(s, t)| norm(sub(add(p1, scale(s, sub(q1, p1))), add(p2, scale(t, sub(q2, p2))))))
            .fold(f64::INFINITY, f64::min);
        let exact = d(p1, q1, p2, q2);
        assert!(exact <= brute + 1e-15 && brute - exact < 1e-4, "{exact} vs {brute}");
        assert!((d(p2, q2, p1, q1) - exact).abs() < 1e-15);
    }

    #[test]
    fn self_crossing_or_folded_polylines_are_refused() {
        let a = 0.01e-6;
        let um = |x: f64, y: f64| [x * 1e-6, y * 1e-6, 0.0];
        // Found while building the bad-input table: edge 4 crosses edge 1 at the midpoint of a
        // segment, so a collocation point lay on a segment (a debug-assertion panic in the SBT
        // assembly, a non-finite Q in release).
        let cross = [um(0.0, 0.0), um(1.0, 0.0), um(0.5, 0.5), um(0.5, -0.5)];
        let e = check_polyline(&cross, false, a).unwrap_err();
        assert!(matches!(e, GeometryError::PolylineSelfCrossing { first: 1, second: 3, .. }), "{e}");
        assert!(e.to_string().contains("pass through itself"), "{e}");
        // A hairpin.
        let hairpin = [um(0.0, 0.0), um(1.0, 0.0), um(0.0, 0.3)];
        let e = check_polyline(&hairpin, false, a).unwrap_err();
        assert!(e.to_string().contains("turns by 163.3 deg at point 2"), "{e}");
        // A square and an open zig-zag of right angles are fine; a closed one checks its closing edge.
        let square = [um(0.0, 0.0), um(1.0, 0.0), um(1.0, 1.0), um(0.0, 1.0)];
        check_polyline(&square, true, a).unwrap();
        check_polyline(&square, false, a).unwrap();
        let spike = [um(0.0, 0.0), um(1.0, 0.0), um(1.0, 1.0), um(0.9, -0.2)];
        assert!(check_polyline(&spike, true, a).is_err());
        // Lengths that overflow.
        let huge = [[0.0; 3], [1e200, 0.0, 0.0]];
        let e = check_polyline(&huge, false, a).unwrap_err();
        assert!(e.to_string().contains("below about 1e150 m"), "{e}");
    }
}
