//! Keller–Rubinow: spline centrelines, flow field, prescribed velocities, rod coupling and the
//! errors for bad input.

use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::*;
use flexhelix::numerics::vec3::{Vec3, norm, sub};
use flexhelix::{Helix, LinearRod, Loading};
use std::f64::consts::PI;

const MU: f64 = 1e-3;

fn ring_polyline(n: usize, r: f64) -> Shape {
    let points =
        (0..n).map(|k| 2.0 * PI * k as f64 / n as f64).map(|t| [r * t.cos(), r * t.sin(), 0.0]).collect();
    Shape::Polyline { points, closed: true }
}

#[test]
fn periodic_spline_through_a_ring_converges_to_the_ring() {
    let (r, a) = (1e-6, 1e-8);
    let ring = Shape::Ring { radius: r, discretisation: CurveDiscretisation::Tangent };
    let exact = KrSolver::new(&KrProblem::builder(ring, a, MU).build().unwrap())
        .unwrap()
        .resistance_matrix([0.0; 3])
        .unwrap();
    let mut prev = f64::INFINITY;
    // Measured: 24, 48, 96 points: 1.7e-5, 1.1e-6, 2.9e-8 (fourth order or better).
    for n in [24, 48, 96] {
        let p = KrProblem::builder(ring_polyline(n, r), a, MU).build().unwrap();
        let s = KrSolver::new(&p).unwrap();
        assert_eq!(s.method(), KrMethod::Dense);
        let m = s.resistance_matrix([0.0; 3]).unwrap();
        let err = normalised_difference(&m, &exact);
        println!("ring polyline {n} points: {err:e}");
        assert!(err < prev / 10.0 && err < 2e-3, "{n}: {err:e}");
        prev = err;
    }
}

#[test]
fn open_spline_through_helix_points_approaches_the_helix() {
    let a = 0.01e-6;
    let helix = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, a).unwrap();
    let shape = Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent };
    let exact = KrSolver::new(&KrProblem::builder(shape, a, MU).build().unwrap())
        .unwrap()
        .resistance_matrix([0.0; 3])
        .unwrap();
    let n = 64;
    let points = (0..=n).map(|k| helix.position(helix.length() * k as f64 / n as f64)).collect();
    let p = KrProblem::builder(Shape::Polyline { points, closed: false }, a, MU).build().unwrap();
    assert!((p.length() / helix.length() - 1.0).abs() < 1e-5);
    let m = KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap();
    let err = normalised_difference(&m, &exact);
    assert!(err < 1e-3, "{err:e}");
}

#[test]
fn kinked_coarse_or_self_touching_polylines_are_refused() {
    let a = 1e-8;
    let kinked = Shape::Polyline {
        points: vec![[0.0; 3], [1e-6, 0.0, 0.0], [1e-6, 1e-6, 0.0], [2e-6, 1e-6, 0.0]],
        closed: false,
    };
    let e = KrProblem::builder(kinked, a, MU).build().unwrap_err();
    assert!(matches!(&e, KrError::BadPolyline { reason } if reason.contains("turns by 90.0 deg")), "{e}");
    let coarse = ring_polyline(6, 1e-6);
    assert!(matches!(KrProblem::builder(coarse, a, MU).build(), Err(KrError::BadPolyline { .. })));
    let uneven =
        Shape::Polyline { points: vec![[0.0; 3], [1e-6, 0.0, 0.0], [1.1e-6, 0.0, 0.0]], closed: false };
    assert!(
        matches!(KrProblem::builder(uneven, a, MU).build(), Err(KrError::BadPolyline { reason }) if reason.contains("factor"))
    );
    let repeated = Shape::Polyline { points: vec![[0.0; 3], [0.0; 3], [1e-6, 0.0, 0.0]], closed: false };
    assert!(matches!(KrProblem::builder(repeated, a, MU).build(), Err(KrError::BadPolyline { .. })));
    // A flat closed loop whose sides nearly touch (refused for its curvature at the tips).
    let n = 200;
    let points = (0..n)
        .map(|k| 2.0 * PI * k as f64 / n as f64)
        .map(|t| [1e-6 * t.cos(), 1.2e-8 * t.sin() + 1e-8 * (3.0 * t).sin() * 0.0, 0.0])
        .collect();
    let e = KrProblem::builder(Shape::Polyline { points, closed: true }, a, MU).build();
    assert!(e.is_err(), "{e:?}");
}

#[test]
fn resolution_finer_than_the_radius_is_refused() {
    let a = 1e-8;
    let shape = Shape::Straight { length: 1e-6 };
    // 1 um / 20 panels = 5a per panel with 10 nodes: spacing 0.5 a.
    let e = KrProblem::builder(shape.clone(), a, MU)
        .ends(Ends::Spheroid)
        .panels(20)
        .order(10)
        .build()
        .unwrap_err();
    assert!(matches!(e, KrError::TooFine { order: 10, .. }), "{e}");
    assert!(e.to_string().contains("ill-posed") && e.to_string().contains("`panels`"));
    assert!(
        KrProblem::builder(shape.clone(), a, MU).ends(Ends::Spheroid).panels(10).order(10).build().is_ok()
    );
    let e = KrProblem::builder(shape.clone(), a, MU).ends(Ends::Cap { length: a }).build().unwrap_err();
    assert!(matches!(e, KrError::BadEnds { name: "cap_length", .. }), "{e}");
    assert!(matches!(
        KrProblem::builder(shape.clone(), a, MU).order(40).build(),
        Err(KrError::BadOrder { order: 40, .. })
    ));
    assert!(matches!(
        KrProblem::builder(shape.clone(), -a, MU).build(),
        Err(KrError::Invalid(flexhelix::InvalidParameter { name: "filament_radius", .. }))
    ));
    assert!(matches!(
        KrProblem::builder(shape.clone(), a, f64::NAN).build(),
        Err(KrError::Invalid(flexhelix::InvalidParameter { name: "viscosity", .. }))
    ));
    assert!(matches!(
        KrProblem::builder(shape, a, MU).tolerance(0.5).build(),
        Err(KrError::BadTolerance { .. })
    ));
    let ring = Shape::Ring { radius: 1e-6, discretisation: CurveDiscretisation::Tangent };
    assert!(matches!(
        KrProblem::builder(ring.clone(), a, MU).panels(3).build(),
        Err(KrError::BadPanels { panels: 3, .. })
    ));
    assert!(matches!(KrProblem::builder(ring, 0.6e-6, MU).build(), Err(KrError::TooThick { .. })));
}

#[test]
fn prescribed_velocities_are_reproduced_and_the_flow_matches_them_on_the_surface() {
    let a = 0.01e-6;
    let helix = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, a).unwrap();
    let shape = Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent };
    let p = KrProblem::builder(shape, a, MU).ends(Ends::Spheroid).build().unwrap();
    let s = KrSolver::new(&p).unwrap();
    // An arbitrary smooth velocity field along the centreline.
    let v = |x: f64, _r: Vec3| -> Vec3 {
        [1e-6 * (3.0 * x / helix.length()).sin(), 2e-7, -5e-7 * x / helix.length()]
    };
    let sol = s.solve_velocity_field(v, |_, _| 0.0).unwrap();
    let back = s.velocities_of(sol.force_density()).unwrap();
    for (i, (x, r)) in p.nodes().iter().zip(p.node_positions()).enumerate() {
        let want = v(*x, *r);
        assert!(norm(sub(back[i], want)) < 1e-9 * 1e-6, "node {i}");
    }
    // Flow on the surface at mid-length (distance a from the centreline) ~ the body velocity,
    // to the theory's O(a/R) (docs/sbt.md). Measured 1.7e-3.
    let sm = 0.5 * helix.length();
    let f = helix.frame(sm);
    let mut worst: f64 = 0.0;
    for k in 0..8 {
        let (sn, cs) = (2.0 * PI * k as f64 / 8.0).sin_cos();
        let x = [0, 1, 2].map(|c| f.t[c] * 0.0 + helix.position(sm)[c] + a * (cs * f.n[c] + sn * f.b[c]));
        let u = sol.flow(x).unwrap();
        worst = worst.max(norm(sub(u, v(sm, x))) / norm(v(sm, x)));
    }
    println!("surface flow: worst relative deviation {worst:e}");
    assert!(worst < 0.1, "{worst}");
    // Far field: a Stokeslet of the total force on the fluid (-sum K).
    let total = sol.total_force();
    let far = [0.0, 0.0, 1000.0 * helix.length()];
    let u = sol.flow(far).unwrap();
    assert!(sol.flow(helix.position(0.3 * helix.length())).is_err());
    let d = norm(far);
    let expect = [0, 1, 2].map(|c| -total[c] / (8.0 * PI * MU * d) * if c == 2 { 2.0 } else { 1.0 });
    assert!(norm(sub(u, expect)) < 2e-3 * norm(expect), "{u:?} vs {expect:?}");
}

#[test]
fn force_density_loads_the_linear_rod() {
    let a = 0.01e-6;
    let helix = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, a).unwrap();
    let shape = Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent };
    let p = KrProblem::builder(shape, a, MU).build().unwrap();
    let sol = KrSolver::new(&p).unwrap().solve_rigid([0.0, 0.0, -1e-5], [0.0; 3], [0.0; 3]).unwrap();
    // Breakpoints: 0, the caps, the graded end panels, L.
    let b = p.breakpoints();
    assert_eq!((b[0], *b.last().unwrap()), (0.0, helix.length()));
    assert!((b[1] - 5.0 * a).abs() < 1e-20);
    let rod = LinearRod::isotropic(1e-22).unwrap();
    let piecewise = rod.solve(&helix, &Loading::new().with_force_density(sol.as_piecewise(4096))).unwrap();
    let smooth = rod.solve(&helix, &Loading::new().with_force_density(sol.as_distributed())).unwrap();
    // Totals of the piecewise load are exact.
    let means = sol.segment_means(4096);
    let sum: Vec3 =
        means.iter().fold([0.0; 3], |acc, m| [0, 1, 2].map(|c| acc[c] + m[c] * helix.length() / 4096.0));
    assert!(norm(sub(sum, sol.total_force())) < 1e-12 * norm(sol.total_force()));
    // The rod quadrature of the interpolant does not see the panel breakpoints: within 1 %.
    assert!((smooth.dz() / piecewise.dz() - 1.0).abs() < 1e-2, "{} {}", smooth.dz(), piecewise.dz());
    // Segment means interpolate: K at mid-length.
    let k = sol.force_density_at(0.5 * helix.length());
    let m = means[2048];
    assert!(norm(sub(k, m)) < 1e-3 * norm(k));
}
