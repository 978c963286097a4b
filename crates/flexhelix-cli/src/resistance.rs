//! `flexhelix resistance`: the 6 x 6 slender-body resistance matrix of any centreline.

use crate::case::{Case, Filament};
use crate::output::{UserError, sig};
use crate::solve::{collocation, helix};
use flexhelix::sbt::{CurveDiscretisation, H_MIN_OVER_A, SbtError, SbtProblem, SbtSolver, Shape};
use serde::Serialize;
use std::fmt::Write as _;

/// The `--json` document (a contract: fields may be added, never renamed or dropped).
#[derive(Debug, Serialize)]
pub struct ResistanceReport {
    /// (F, T) = -R (U, Omega) for the filament moving through fluid at rest; F, T exerted by the
    /// fluid on the filament, T about `about`.
    pub resistance_matrix: [[f64; 6]; 6],
    pub order: [&'static str; 6],
    pub about: [f64; 3],
    pub segments: usize,
    pub collocation: String,
    pub units: [[&'static str; 2]; 2],
}

/// The slender-body shape of a case's filament.
pub fn shape(case: &Case) -> Result<(Shape, f64), UserError> {
    Ok(match &case.filament {
        Filament::Helix { filament_radius, .. } => (
            Shape::Helix { helix: helix(case)?, discretisation: CurveDiscretisation::Tangent },
            *filament_radius,
        ),
        Filament::Straight { length, filament_radius } => {
            (Shape::Straight { length: *length }, *filament_radius)
        }
        Filament::Ring { radius, filament_radius } => {
            (Shape::Ring { radius: *radius, discretisation: CurveDiscretisation::Tangent }, *filament_radius)
        }
        Filament::Polyline { points, closed, filament_radius } => {
            (Shape::Polyline { points: points.clone(), closed: *closed }, *filament_radius)
        }
    })
}

pub fn run(case: &Case) -> Result<ResistanceReport, UserError> {
    let eta = case
        .viscosity
        .ok_or_else(|| UserError(
            "fluid.viscosity is required for the resistance matrix; add [fluid] viscosity = \"1 mPa s\" or similar"
                .into(),
        ))?;
    let (shape, a) = shape(case)?;
    if let Filament::Polyline { points, closed, .. } = &case.filament {
        check_polyline(points, *closed, a)?;
    }
    check_sbt_scale(&shape, a)?;
    let mut builder =
        SbtProblem::builder(shape, a, eta).collocation(collocation(case.hydrodynamics.collocation));
    if let Some(n) = case.hydrodynamics.segments {
        builder = builder.segments(n);
    }
    let problem = builder.build().map_err(|e| UserError(sbt_error(case, &e)))?;
    check_segment_lengths(case, &problem, a)?;
    let solver = SbtSolver::new(&problem).map_err(|e| UserError(sbt_error(case, &e)))?;
    let about = [0.0; 3];
    let r = solver.resistance_matrix(about).map_err(|e| UserError(sbt_error(case, &e)))?;
    Ok(ResistanceReport {
        resistance_matrix: r,
        order: ["Ux", "Uy", "Uz", "Wx", "Wy", "Wz"],
        about,
        segments: problem.segments(),
        collocation: match case.hydrodynamics.collocation {
            crate::case::Collocation::Point => "point".into(),
            crate::case::Collocation::Averaged => {
                format!("averaged ({} points)", crate::solve::AVERAGED_POINTS)
            }
        },
        units: [["N s/m", "N s"], ["N s", "N m s"]],
    })
}

/// Thinnest filament slender-body theory takes, relative to the filament's size (its length or
/// its largest coordinate): collocation points lie at distance a from the centreline, and below
/// about eps |r| that distance is lost to rounding (a point on a segment, whose integrals diverge).
pub const MIN_SBT_RADIUS_RATIO: f64 = 1e-8;

/// a >= [`MIN_SBT_RADIUS_RATIO`] x (the larger of L and max |r|).
pub fn check_sbt_scale(shape: &Shape, a: f64) -> Result<(), UserError> {
    use flexhelix::vec3::norm;
    let extent = match shape {
        Shape::Helix { helix, .. } => helix.radius().hypot(norm(helix.position(helix.length()))),
        Shape::Ring { radius, .. } => *radius,
        Shape::Straight { length } => *length,
        Shape::Polyline { points, .. } => points.iter().map(|p| norm(*p)).fold(0.0, f64::max),
    };
    let size = extent.max(shape.length());
    if a >= MIN_SBT_RADIUS_RATIO * size {
        return Ok(());
    }
    Err(UserError(format!(
        "filament.filament_radius = {a:e} m is too thin for slender-body theory in double precision: it \
         must be at least {MIN_SBT_RADIUS_RATIO:e} of the filament's size {size:e} m (length or largest \
         coordinate), i.e. >= {:e} m, or the collocation points are lost to rounding",
        MIN_SBT_RADIUS_RATIO * size
    )))
}

/// Sharpest turn between consecutive polyline edges, degrees.
pub const MAX_POLYLINE_TURN_DEG: f64 = 135.0;

/// A polyline the slender-body solver can take: finite edge lengths of at least H_MIN_OVER_A a
/// (the stability limit; the library checks only the total length), no turn sharper than
/// [`MAX_POLYLINE_TURN_DEG`] and no two non-adjacent edges closer than the filament diameter 2a.
///
/// A collocation point lies at distance a from its own segment, so with non-adjacent edges at
/// least 2a apart it cannot lie on another one; on the neighbouring edge after a turn by theta it
/// can only when |cot theta| >= h/(2a) >= 1.25, i.e. theta >= 141 deg. (The solver's segment
/// integrals diverge for a collocation point on a segment.)
pub fn check_polyline(points: &[[f64; 3]], closed: bool, a: f64) -> Result<(), UserError> {
    use flexhelix::vec3::{dot, norm, scale, sub};
    let n = points.len();
    let m = if closed { n } else { n.saturating_sub(1) };
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    let mut dirs = Vec::with_capacity(m);
    for i in 0..m {
        let (p, q) = edge(i);
        let l = norm(sub(q, p));
        let (from, to) = (i + 1, (i + 1) % n + 1);
        if !l.is_finite() {
            return Err(UserError(format!(
                "filament.points: the distance from point {from} to point {to} is {l:e} m; coordinates \
                 must stay below about 1e150 m so that lengths are finite"
            )));
        }
        if l < H_MIN_OVER_A * a * (1.0 - 1e-12) {
            return Err(UserError(format!(
                "filament.points: the edge from point {from} to point {to} is {:.3} a long ({l:e} m), shorter \
                 than the slender-body stability limit {H_MIN_OVER_A} a (a = filament.filament_radius = \
                 {a:e} m); space the points at least {:e} m apart or use a thinner filament",
                l / a,
                H_MIN_OVER_A * a
            )));
        }
        dirs.push(scale(1.0 / l, sub(q, p)));
    }
    let pairs = if closed { m } else { m.saturating_sub(1) };
    for i in 0..pairs {
        let j = (i + 1) % m;
        let turn = dot(dirs[i], dirs[j]).clamp(-1.0, 1.0).acos().to_degrees();
        if turn > MAX_POLYLINE_TURN_DEG {
            return Err(UserError(format!(
                "filament.points: the polyline turns by {turn:.1} deg at point {}; at most \
                 {MAX_POLYLINE_TURN_DEG} deg is allowed (a sharper kink folds the filament onto itself)",
                j + 1
            )));
        }
    }
    for i in 0..m {
        for j in i + 2..m {
            if closed && i == 0 && j == m - 1 {
                continue;
            }
            let (p1, q1) = edge(i);
            let (p2, q2) = edge(j);
            let d = segment_distance(p1, q1, p2, q2);
            if d < 2.0 * a {
                return Err(UserError(format!(
                    "filament.points: the edges from point {} and from point {} come within {d:e} m, less \
                     than the filament diameter 2a = {:e} m (a = filament.filament_radius): the filament \
                     would pass through itself",
                    i + 1,
                    j + 1,
                    2.0 * a
                )));
            }
        }
    }
    Ok(())
}

/// Shortest distance between the segments p1-q1 and p2-q2 (Ericson, Real-Time Collision
/// Detection, 5.1.9).
pub fn segment_distance(p1: [f64; 3], q1: [f64; 3], p2: [f64; 3], q2: [f64; 3]) -> f64 {
    use flexhelix::vec3::{add, dot, norm, scale, sub};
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

/// Every segment at least H_MIN_OVER_A a long. The library's stable range bounds N by the total
/// length only, so a polyline edge cut into short pieces gets through it (short edges themselves
/// are refused by [`check_polyline`]).
fn check_segment_lengths(case: &Case, problem: &SbtProblem, a: f64) -> Result<(), UserError> {
    let limit = H_MIN_OVER_A * a * (1.0 - 1e-12);
    let h = problem.centreline().min_segment_length();
    if h >= limit {
        return Ok(());
    }
    Err(UserError(format!(
        "the shortest slender-body segment is {:.3} a, below the stability limit {H_MIN_OVER_A} a \
         (a = filament.filament_radius = {a:e} m, {} segments){}",
        h / a,
        problem.segments(),
        if case.hydrodynamics.segments.is_some() {
            ": give fewer hydrodynamics.segments"
        } else {
            ": give hydrodynamics.segments explicitly (fewer)"
        }
    )))
}

/// The message of a slender-body error, naming the case-file keys it is about.
pub fn sbt_error(case: &Case, e: &SbtError) -> String {
    match e {
        SbtError::SegmentsOutOfRange { n, min, max, reason } if case.hydrodynamics.segments.is_some() => {
            format!(
                "hydrodynamics.segments = {n}: outside the allowed range {min}..={max} for this filament and \
                 filament_radius ({reason})"
            )
        }
        SbtError::SegmentsOutOfRange { .. } => {
            format!("slender-body theory with filament.filament_radius = {:e} m: {e}", shape_radius(case))
        }
        SbtError::NoStableSegmentCount { reason } => format!(
            "slender-body theory: no segment count is stable for this filament ({reason}); use a thinner \
             filament.filament_radius"
        ),
        SbtError::TooThick { filament_radius, curvature_radius } => format!(
            "filament.filament_radius = {filament_radius:e} m is not smaller than the radius of curvature \
             {curvature_radius:e} m of the centreline{}: the filament must be thinner than its bend (a < R)",
            if matches!(case.filament, Filament::Ring { .. }) { " (filament.radius)" } else { "" }
        ),
        SbtError::BadPolyline { .. } => format!("filament.points: {e}"),
        e => format!("slender-body theory: {e}"),
    }
}

fn shape_radius(case: &Case) -> f64 {
    match case.filament {
        Filament::Helix { filament_radius, .. }
        | Filament::Straight { filament_radius, .. }
        | Filament::Ring { filament_radius, .. }
        | Filament::Polyline { filament_radius, .. } => filament_radius,
    }
}

pub fn check_finite(r: &ResistanceReport) -> anyhow::Result<()> {
    anyhow::ensure!(
        r.resistance_matrix.iter().flatten().all(|v| v.is_finite()),
        "internal error: the resistance matrix is not finite; please report this case"
    );
    Ok(())
}

pub fn summary(r: &ResistanceReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "resistance matrix R, (F, T) = -R (U, Omega), torque about the origin; {} segments, {} collocation",
        r.segments, r.collocation
    );
    let _ = writeln!(s, "blocks: F-U in N s/m, F-Omega and T-U in N s, T-Omega in N m s\n");
    let _ = writeln!(s, "{:>6} {}", "", r.order.iter().map(|o| format!("{o:>12}")).collect::<String>());
    for (i, row) in r.resistance_matrix.iter().enumerate() {
        let name = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"][i];
        let _ =
            writeln!(s, "{name:>6} {}", row.iter().map(|v| format!("{:>12}", sig(*v))).collect::<String>());
    }
    s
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
            .map(|(s, t)| {
                let a = flexhelix::vec3::add(p1, flexhelix::vec3::scale(s, flexhelix::vec3::sub(q1, p1)));
                let b = flexhelix::vec3::add(p2, flexhelix::vec3::scale(t, flexhelix::vec3::sub(q2, p2)));
                flexhelix::vec3::norm(flexhelix::vec3::sub(a, b))
            })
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
        let e = check_polyline(&cross, false, a).unwrap_err().0;
        assert!(e.contains("from point 1 and from point 3") && e.contains("pass through itself"), "{e}");
        // A hairpin.
        let hairpin = [um(0.0, 0.0), um(1.0, 0.0), um(0.0, 0.3)];
        let e = check_polyline(&hairpin, false, a).unwrap_err().0;
        assert!(e.contains("turns by 163.3 deg at point 2"), "{e}");
        // A square and an open zig-zag of right angles are fine; a closed one checks its closing edge.
        let square = [um(0.0, 0.0), um(1.0, 0.0), um(1.0, 1.0), um(0.0, 1.0)];
        check_polyline(&square, true, a).unwrap();
        check_polyline(&square, false, a).unwrap();
        let spike = [um(0.0, 0.0), um(1.0, 0.0), um(1.0, 1.0), um(0.9, -0.2)];
        assert!(check_polyline(&spike, true, a).is_err());
        // Lengths that overflow.
        let huge = [[0.0; 3], [1e200, 0.0, 0.0]];
        assert!(check_polyline(&huge, false, a).unwrap_err().0.contains("below about 1e150 m"));
    }
}
