//! The structured (block-Toeplitz GMRES) solver against its oracle, the dense LU.

use super::*;
use crate::geometry::{CurveDiscretisation, Helix, Shape};
use crate::numerics::vec3::{Vec3, ZERO};

const ETA: f64 = 1e-3;

/// max |R_structured - R_dense| / max |R_dense| over the 6 x 6 resistance matrix, the largest
/// GMRES iteration count, and max relative difference of K for one rigid motion.
fn compare(shape: Shape, a: f64, n: Option<usize>, c: Collocation, vp: VelocityPoint) -> (f64, usize, f64) {
    let mut b = SbtProblem::builder(shape, a, ETA).collocation(c).velocity_point(vp);
    if let Some(n) = n {
        b = b.segments(n);
    }
    let p = b.build().unwrap();
    let s = SbtSolver::structured(&p).unwrap();
    assert_eq!(s.method(), SolverMethod::Structured);
    let d = SbtSolver::dense(&p).unwrap();
    let about = [1e-7, -2e-7, 3e-7];
    let (rs, rd) = (s.resistance_matrix(about).unwrap(), d.resistance_matrix(about).unwrap());
    let scale = rd.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let err = rs.iter().flatten().zip(rd.iter().flatten()).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let (u, w): (Vec3, Vec3) = ([0.3, -0.2, 1.0], [0.0, 0.0, 600.0]);
    let (ks, kd) = (s.solve_rigid(u, w).unwrap(), d.solve_rigid(u, w).unwrap());
    let kscale = kd.force_density().iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let kerr = ks
        .force_density()
        .iter()
        .flatten()
        .zip(kd.force_density().iter().flatten())
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    (err / scale, s.gmres_iterations(), kerr / kscale)
}

fn helix(h: Helix, kind: CurveDiscretisation) -> Shape {
    Shape::Helix { helix: h, discretisation: kind }
}

#[test]
fn helices_match_the_dense_solver() {
    let open = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let left = Helix::with_turns(0.22e-6, -2.4e-6, 4.0, 0.01e-6).unwrap();
    let close = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap();
    let short = Helix::with_turns(0.3e-6, 1.0e-6, 0.4, 0.02e-6).unwrap();
    let cases = [
        (open, CurveDiscretisation::Tangent, None, Collocation::Point, VelocityPoint::Centreline),
        (
            left,
            CurveDiscretisation::Tangent,
            None,
            Collocation::Averaged { points: 8 },
            VelocityPoint::Centreline,
        ),
        (
            open,
            CurveDiscretisation::Chord,
            Some(150),
            Collocation::Averaged { points: 3 },
            VelocityPoint::Surface,
        ),
        (open, CurveDiscretisation::Tangent, Some(140), Collocation::Point, VelocityPoint::Surface),
        (close, CurveDiscretisation::Tangent, Some(700), Collocation::Point, VelocityPoint::Centreline),
        (
            close,
            CurveDiscretisation::Tangent,
            Some(450),
            Collocation::Averaged { points: 8 },
            VelocityPoint::Centreline,
        ),
        (short, CurveDiscretisation::Tangent, None, Collocation::Point, VelocityPoint::Centreline),
    ];
    for (h, kind, n, c, vp) in cases {
        let (err, iters, kerr) = compare(helix(h, kind), h.filament_radius(), n, c, vp);
        eprintln!(
            "P = {:e}, {kind:?}, {n:?}, {c:?}: R {err:.2e}, K {kerr:.2e}, {iters} iterations",
            h.pitch()
        );
        assert!(err < 1e-10 && kerr < 1e-10, "{err:e} {kerr:e}");
        assert!(iters < 60, "{iters}");
    }
}

#[test]
fn rod_and_ring_match_the_dense_solver() {
    for c in [Collocation::Point, Collocation::Averaged { points: 4 }] {
        let (err, iters, kerr) =
            compare(Shape::Straight { length: 200.0 }, 1.0, Some(50), c, VelocityPoint::Centreline);
        assert!(err < 1e-10 && kerr < 1e-10 && iters < 60, "rod {c:?}: {err:e} {kerr:e} {iters}");
        let ring = Shape::Ring { radius: 20.0, discretisation: CurveDiscretisation::Chord };
        let (err, iters, kerr) = compare(ring, 1.0, Some(30), c, VelocityPoint::Centreline);
        // A closed ring is block circulant: the preconditioner is exact.
        assert!(err < 1e-10 && kerr < 1e-10 && iters <= 2, "ring {c:?}: {err:e} {kerr:e} {iters}");
    }
}

#[test]
fn only_screw_symmetric_centrelines_take_the_structured_path() {
    let pts = vec![[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 30.0, 0.0]];
    let p = SbtProblem::builder(Shape::Polyline { points: pts, closed: false }, 1.0, ETA)
        .segments(12)
        .build()
        .unwrap();
    assert!(!is_screw_symmetric(p.centreline()));
    assert_eq!(SbtSolver::structured(&p).unwrap_err(), SbtError::NotScrewSymmetric);
    assert_eq!(SbtSolver::new(&p).unwrap().method(), SolverMethod::Dense);
    // A collinear polyline cut into equal pieces is a straight rod: structured.
    let pts = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 30.0]];
    let p = SbtProblem::builder(Shape::Polyline { points: pts, closed: false }, 1.0, ETA)
        .segments(10)
        .build()
        .unwrap();
    assert_eq!(SbtSolver::new(&p).unwrap().method(), SolverMethod::Structured);
    let h = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let p = SbtProblem::builder(helix(h, CurveDiscretisation::Tangent), 0.01e-6, ETA).build().unwrap();
    assert_eq!(SbtSolver::new(&p).unwrap().method(), SolverMethod::Structured);
    let _ = ZERO;
}

#[test]
fn condition_estimates_agree_between_the_solvers() {
    let h = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let p = SbtProblem::builder(helix(h, CurveDiscretisation::Tangent), 0.01e-6, ETA)
        .segments(140)
        .build()
        .unwrap();
    let s = SbtSolver::structured(&p).unwrap().condition_estimate().unwrap();
    let d = SbtSolver::dense(&p).unwrap().condition_estimate().unwrap();
    // 1-norms of Q and of R^T Q R differ by at most a factor 3 each way.
    assert!(s > d / 10.0 && s < d * 10.0, "{s} {d}");
}

mod random {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]
        /// Random helices (either hand, open to close coiled, fractions of a turn), both
        /// discretisations, every collocation rule and velocity point: R and K within 1e-10.
        #[test]
        fn random_helices_match_the_dense_solver(
            radius in 0.1e-6..1.0e-6_f64,
            pitch_over_radius in 1.5..20.0_f64,
            left in any::<bool>(),
            turns in 0.3..6.0_f64,
            chord in any::<bool>(),
            points in 0usize..9,
            surface in any::<bool>(),
            segments_per_auto in 0.7..1.0_f64,
        ) {
            let pitch = if left { -pitch_over_radius * radius } else { pitch_over_radius * radius };
            let a = 0.02 * radius;
            let Ok(h) = Helix::with_turns(radius, pitch, turns, a) else { return Ok(()) };
            let kind = if chord { CurveDiscretisation::Chord } else { CurveDiscretisation::Tangent };
            let shape = helix(h, kind);
            let Ok(range) = stable_segment_range(&shape, a) else { return Ok(()) };
            // Keep the dense oracle cheap: at most 300 segments.
            let n = ((*range.end() as f64 * segments_per_auto) as usize).clamp(*range.start(), 300.max(*range.start()));
            if n > 300 {
                return Ok(());
            }
            let c = if points < 2 { Collocation::Point } else { Collocation::Averaged { points } };
            let vp = if surface { VelocityPoint::Surface } else { VelocityPoint::Centreline };
            let (err, iters, kerr) = compare(shape, a, Some(n), c, vp);
            prop_assert!(err < 1e-10 && kerr < 1e-10, "R {err:e}, K {kerr:e}, N = {n}");
            prop_assert!(iters < 80, "{iters}");
        }
    }
}
