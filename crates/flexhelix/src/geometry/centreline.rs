//! Centrelines cut into straight segments (Sec. II D: "a series of short straight segments").
//! Each segment carries a constant force per length K_beta in slender-body theory.

use super::shape::edges;
use super::{CurveDiscretisation, Frame, Helix};
use crate::numerics::vec3::{Vec3, add, cross, dot, norm, normalize, scale, sub};
use std::f64::consts::PI;

/// One straight segment with uniform force per length. (normal, binormal, tangent) is a
/// right-handed orthonormal frame with `tangent` along the segment; for the helix `normal` is
/// the principal normal n(s_beta), for the ring the inward radial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub start: Vec3,
    pub end: Vec3,
    /// Segment midpoint (start + end)/2: the centre of the collocation circle and the point whose
    /// rigid-body velocity is prescribed.
    pub mid: Vec3,
    /// Arc length s_beta of the midpoint along the centreline.
    pub s_mid: f64,
    /// Segment length h_beta.
    pub length: f64,
    pub tangent: Vec3,
    pub normal: Vec3,
    pub binormal: Vec3,
}

impl Segment {
    fn new(start: Vec3, end: Vec3, s_mid: f64, normal_hint: Vec3) -> Self {
        let e = sub(end, start);
        let length = norm(e);
        let tangent = scale(1.0 / length, e);
        let normal = perpendicular(tangent, normal_hint);
        Segment {
            start,
            end,
            mid: scale(0.5, add(start, end)),
            s_mid,
            length,
            tangent,
            normal,
            binormal: cross(tangent, normal),
        }
    }

    /// The segment frame as (n, b, t).
    pub fn frame(&self) -> Frame {
        Frame { n: self.normal, b: self.binormal, t: self.tangent }
    }

    /// Point on the filament surface at angle psi around the circumference:
    /// mid + a (cos psi n + sin psi b). psi = 0 is the paper's x_alpha = r(s_alpha) + a n.
    pub fn surface_point(&self, filament_radius: f64, psi: f64) -> Vec3 {
        let (sp, cp) = psi.sin_cos();
        add(
            self.mid,
            add(scale(filament_radius * cp, self.normal), scale(filament_radius * sp, self.binormal)),
        )
    }
}

/// A centreline cut into straight segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Centreline {
    segments: Vec<Segment>,
    closed: bool,
}

impl Centreline {
    /// Helix of Eq. (1) cut into `n` segments of equal arc length h = L/n, s_beta = (beta+1/2) h.
    pub fn helix(helix: &Helix, n: usize, kind: CurveDiscretisation) -> Self {
        let h = *helix;
        Self::from_curve(helix.length(), n, kind, false, |s| h.position(s), |s| h.frame(s))
    }

    /// Straight rod of `length` along +z from the origin, `n` equal segments. Normal = x,
    /// binormal = y (a fixed rule: the rod has no curvature direction).
    pub fn straight(length: f64, n: usize) -> Self {
        let h = length / n as f64;
        let segments = (0..n)
            .map(|k| {
                Segment::new(
                    [0.0, 0.0, k as f64 * h],
                    [0.0, 0.0, (k + 1) as f64 * h],
                    (k as f64 + 0.5) * h,
                    [1.0, 0.0, 0.0],
                )
            })
            .collect();
        Centreline { segments, closed: false }
    }

    /// Closed circle of centreline radius `radius` in the xy plane, centred on the origin,
    /// r(s) = radius (cos(s/radius), sin(s/radius), 0); normal = inward radial, binormal = z.
    pub fn ring(radius: f64, n: usize, kind: CurveDiscretisation) -> Self {
        let pos = move |s: f64| {
            let (sp, cp) = (s / radius).sin_cos();
            [radius * cp, radius * sp, 0.0]
        };
        let frame = move |s: f64| {
            let (sp, cp) = (s / radius).sin_cos();
            Frame { n: [-cp, -sp, 0.0], b: [0.0, 0.0, 1.0], t: [-sp, cp, 0.0] }
        };
        Self::from_curve(2.0 * PI * radius, n, kind, true, pos, frame)
    }

    /// Straight edges through `points` (closed: an extra edge back to the first point), `n`
    /// segments in all: edge e gets a share of n proportional to its length (at least one;
    /// largest remainders), cut into equal pieces. Normal of a segment: the discrete curvature
    /// direction t_next - t_prev of its edge (neighbouring edge directions), made perpendicular
    /// to the edge; where that vanishes (straight runs, single edge) the fixed rule of
    /// [`perpendicular`] (x, or y for edges within 25 deg of x). Needs n >= number of edges;
    /// use [`Shape::discretise`] for a checked version.
    pub fn polyline(points: &[Vec3], closed: bool, n: usize) -> Self {
        let edges = edges(points, closed);
        let lengths: Vec<f64> = edges.iter().map(|(p, q)| norm(sub(*q, *p))).collect();
        let total: f64 = lengths.iter().sum();
        let counts = apportion(&lengths, total, n);
        let dirs: Vec<Vec3> =
            edges.iter().zip(&lengths).map(|((p, q), l)| scale(1.0 / l, sub(*q, *p))).collect();
        let m = edges.len();
        let mut segments = Vec::with_capacity(n);
        let mut s_start = 0.0;
        for e in 0..m {
            let prev = if e > 0 {
                dirs[e - 1]
            } else if closed {
                dirs[m - 1]
            } else {
                dirs[e]
            };
            let next = if e + 1 < m {
                dirs[e + 1]
            } else if closed {
                dirs[0]
            } else {
                dirs[e]
            };
            let t = dirs[e];
            let curv = sub(next, prev);
            let curv_perp = sub(curv, scale(dot(curv, t), t));
            let hint = if norm(curv_perp) > 1e-8 { curv_perp } else { fixed_perpendicular(t) };
            let (p, q) = edges[e];
            let k = counts[e];
            let piece = lengths[e] / k as f64;
            for i in 0..k {
                let a = add(p, scale(i as f64 / k as f64, sub(q, p)));
                let b = add(p, scale((i + 1) as f64 / k as f64, sub(q, p)));
                segments.push(Segment::new(a, b, s_start + (i as f64 + 0.5) * piece, hint));
            }
            s_start += lengths[e];
        }
        Centreline { segments, closed }
    }

    pub(crate) fn from_curve(
        length: f64,
        n: usize,
        kind: CurveDiscretisation,
        closed: bool,
        pos: impl Fn(f64) -> Vec3,
        frame: impl Fn(f64) -> Frame,
    ) -> Self {
        let h = length / n as f64;
        let segments = (0..n)
            .map(|k| {
                let s_mid = (k as f64 + 0.5) * h;
                let f = frame(s_mid);
                match kind {
                    CurveDiscretisation::Tangent => {
                        let r = pos(s_mid);
                        Segment::new(add(r, scale(-0.5 * h, f.t)), add(r, scale(0.5 * h, f.t)), s_mid, f.n)
                    }
                    CurveDiscretisation::Chord => {
                        let end = if closed && k + 1 == n { pos(0.0) } else { pos((k + 1) as f64 * h) };
                        Segment::new(pos(k as f64 * h), end, s_mid, f.n)
                    }
                }
            })
            .collect();
        Centreline { segments, closed }
    }

    /// The segments, in order along the centreline.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
    /// Number of segments N.
    pub fn len(&self) -> usize {
        self.segments.len()
    }
    /// True when there are no segments.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }
    /// Whether the centreline is a closed loop.
    pub fn is_closed(&self) -> bool {
        self.closed
    }
    /// Sum of the segment lengths.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }
    /// Shortest segment length.
    pub fn min_segment_length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).fold(f64::INFINITY, f64::min)
    }
    /// Longest segment length.
    pub fn max_segment_length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).fold(0.0, f64::max)
    }
}

/// Unit vector perpendicular to unit `t`: `hint` with its t-component removed, or the fixed
/// rule when `hint` is (nearly) parallel to t.
pub fn perpendicular(t: Vec3, hint: Vec3) -> Vec3 {
    let p = sub(hint, scale(dot(hint, t), t));
    if norm(p) > 1e-8 * norm(hint).max(f64::MIN_POSITIVE) { normalize(p) } else { fixed_perpendicular(t) }
}

/// Fixed rule: x with its t-component removed, or y when t is within about 25 deg of x.
fn fixed_perpendicular(t: Vec3) -> Vec3 {
    let e = if t[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    normalize(sub(e, scale(dot(e, t), t)))
}

/// Splits n (>= number of edges) into per-edge counts proportional to length (quota n l/L),
/// each >= 1: floors first, then largest remainders; surplus from the >= 1 rule is taken from
/// the largest counts.
fn apportion(lengths: &[f64], total: f64, n: usize) -> Vec<usize> {
    let m = lengths.len();
    let quotas: Vec<f64> = lengths.iter().map(|l| n as f64 * l / total).collect();
    let mut counts: Vec<usize> = quotas.iter().map(|q| (q.floor() as usize).max(1)).collect();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| {
        let (ri, rj) = (quotas[i] - quotas[i].floor(), quotas[j] - quotas[j].floor());
        rj.total_cmp(&ri).then(i.cmp(&j))
    });
    let mut k = 0;
    while counts.iter().sum::<usize>() < n {
        counts[order[k % m]] += 1;
        k += 1;
    }
    while counts.iter().sum::<usize>() > n {
        let (i, _) = counts
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(&a.0)))
            .expect("at least one edge");
        counts[i] -= 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{GeometryError, Shape};
    use approx::assert_relative_eq;

    #[test]
    fn helix_segments_tangent_and_chord() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
        for kind in [CurveDiscretisation::Tangent, CurveDiscretisation::Chord] {
            let c = Centreline::helix(&h, 100, kind);
            assert_eq!(c.len(), 100);
            for s in c.segments() {
                assert!(dot(s.normal, s.tangent).abs() < 1e-14);
                assert!(norm(sub(cross(s.tangent, s.normal), s.binormal)) < 1e-14);
                // n(s_mid) of the curve is perpendicular to the chord by the helix's symmetry.
                let f = h.frame(s.s_mid);
                assert!(norm(sub(s.normal, f.n)) < 1e-12);
            }
            match kind {
                CurveDiscretisation::Tangent => {
                    assert_relative_eq!(c.length(), h.length(), max_relative = 1e-13);
                    for s in c.segments() {
                        assert!(norm(sub(s.mid, h.position(s.s_mid))) < 1e-18);
                    }
                }
                CurveDiscretisation::Chord => {
                    // Joined polygon, slightly shorter than the helix.
                    for w in c.segments().windows(2) {
                        assert!(norm(sub(w[0].end, w[1].start)) < 1e-20);
                    }
                    let hseg = h.length() / 100.0;
                    let sag = h.radius() * (1.0 - (h.sigma() * hseg / 2.0).cos());
                    for s in c.segments() {
                        let d = norm(sub(s.mid, h.position(s.s_mid)));
                        assert_relative_eq!(d, sag, max_relative = 1e-6);
                    }
                }
            }
        }
    }

    #[test]
    fn ring_straight_polyline() {
        let r = Centreline::ring(2.0, 12, CurveDiscretisation::Chord);
        assert!(r.is_closed());
        assert!(norm(sub(r.segments()[11].end, r.segments()[0].start)) < 1e-15);
        for s in r.segments() {
            // inward radial normal
            let radial = normalize([s.mid[0], s.mid[1], 0.0]);
            assert!(norm(add(s.normal, radial)) < 1e-14);
            assert!(norm(sub(s.binormal, [0.0, 0.0, 1.0])) < 1e-14);
        }
        let st = Centreline::straight(3.0, 6);
        assert_relative_eq!(st.length(), 3.0);
        assert_eq!(st.segments()[0].normal, [1.0, 0.0, 0.0]);
        assert_eq!(st.segments()[0].binormal, [0.0, 1.0, 0.0]);
        let pts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 3.0, 0.0]];
        let p = Centreline::polyline(&pts, false, 8);
        assert_eq!(p.len(), 8);
        assert_eq!(p.segments().iter().filter(|s| s.tangent[0] > 0.5).count(), 2);
        assert_relative_eq!(p.length(), 4.0, max_relative = 1e-14);
        // Curvature direction of the first edge points toward the turn (+y).
        assert!(p.segments()[0].normal[1] > 0.99);
        let closed = Centreline::polyline(&pts, true, 12);
        assert!(closed.is_closed());
        assert_relative_eq!(closed.length(), 4.0 + 10f64.sqrt(), max_relative = 1e-14);
        assert!(matches!(
            Shape::Polyline { points: vec![[0.0; 3], [0.0; 3]], closed: false }.discretise(4),
            Err(GeometryError::BadPolyline { .. })
        ));
    }
}
