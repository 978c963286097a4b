//! The planar elastica: the clamped-free column under a dead compressive tip force buckles at
//! the Euler load P_c = pi^2 A / (4 L^2); post-buckled, L sqrt(P/A) = K(sin(theta_tip/2)) with
//! K the complete elliptic integral of the first kind and theta_tip the tip angle from the load
//! direction.

use flexhelix::numerics::vec3::dot;
use flexhelix::rod::nonlinear::elliptic::complete_first_kind;
use flexhelix::rod::nonlinear::{
    ContinuationOptions, CriticalKind, EndLoad, LoadSet, NonlinearRod, RestShape,
};
use std::f64::consts::PI;

const L: f64 = 10e-6;
const A: f64 = 1e-24;

fn euler() -> f64 {
    PI * PI * A / (4.0 * L * L)
}

/// Tip angle of the elastica at load P, from K(sin(theta/2)) = L sqrt(P/A) by bisection.
fn elastica_tip_angle(p: f64) -> f64 {
    let target = L * (p / A).sqrt();
    let (mut lo, mut hi) = (0.0f64, 1.0 - 1e-16);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if complete_first_kind(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * (0.5 * (lo + hi)).asin()
}

#[test]
fn continuation_reports_the_euler_load() {
    let rest = RestShape::straight(L, 0.05e-6).unwrap();
    let rod = NonlinearRod::new(A, 0.7 * A).unwrap();
    let loads = LoadSet::new().with_end(EndLoad::tip_force([0.0, 0.0, -1.0]));
    let t0 = std::time::Instant::now();
    let branch = rod.continuation(&rest, &loads, 1.5 * euler(), ContinuationOptions::default()).unwrap();
    let dt = t0.elapsed();
    assert!(branch.reached_target && branch.folds.is_empty());
    assert_eq!(branch.bifurcations.len(), 1, "{:?}", branch.bifurcations);
    let b = branch.bifurcations[0];
    let rel = b.lambda / euler() - 1.0;
    eprintln!(
        "Euler load located at {:.12e} = P_c (1 {rel:+.2e}), {:?}, {} points, {dt:?}",
        b.lambda,
        b.kind,
        branch.points.len()
    );
    assert!(rel.abs() < 1e-6, "bifurcation at {} vs Euler {}", b.lambda, euler());
    // The isotropic column buckles in any plane: two eigenvalues cross together.
    assert_eq!(b.kind, CriticalKind::Bifurcation { multiplicity: 2 });
    // The straight branch is stable below P_c and unstable above.
    for p in &branch.points {
        assert_eq!(p.stable, p.lambda < b.lambda, "lambda {} stable {}", p.lambda, p.stable);
    }
}

#[test]
fn post_buckled_tip_angles_match_the_elliptic_integral_solution() {
    let rest = RestShape::straight(L, 0.05e-6).unwrap();
    let rod = NonlinearRod::new(A, 0.7 * A).unwrap();
    // Imperfect column (force tilted by 0.05 rad), followed up in load; then the perfect one
    // from each imperfect shape.
    let beta: f64 = 0.05;
    let tilted = LoadSet::new().with_end(EndLoad::tip_force([-beta.sin(), 0.0, -beta.cos()]));
    let mut imperfect = rod.solve(&rest, &tilted, 0.9 * euler()).unwrap();
    for ratio in [1.05, 1.3, 2.0, 3.0] {
        let p = ratio * euler();
        imperfect = rod.solve_from(&imperfect, &tilted, p).unwrap();
        let perfect = LoadSet::new().with_end(EndLoad::tip_force([0.0, 0.0, -1.0]));
        let sol = rod.solve_from(&imperfect, &perfect, p).unwrap();
        let t = sol.frame(L).t;
        let theta = dot(t, [0.0, 0.0, 1.0]).clamp(-1.0, 1.0).acos();
        let exact = elastica_tip_angle(p);
        let err = (theta - exact).abs();
        // Planar: no out-of-plane deflection, no twist.
        let tip = sol.tip_summary();
        eprintln!(
            "P/Pc = {ratio}: tip angle {theta:.12} vs elliptic {exact:.12} (error {err:.1e}), tip {:?}, {:?}",
            tip.position,
            sol.stats()
        );
        assert!(err < 1e-9, "P/Pc = {ratio}: {theta} vs {exact}");
        assert!(tip.position[1].abs() < 1e-12 * L);
        // Tip rotation angle = tip angle (rotation about y in the buckling plane).
        assert!((tip.rotation_angle - exact).abs() < 1e-9);
    }
}

/// `solve` along the straight branch past the Euler load ends on the unstable straight column:
/// the critical-point count at the solution (the double eigenvalue crossed) differs from the rest
/// state's, so the solution carries `PassedCriticalPoint`; below the Euler load it does not.
#[test]
fn solve_past_the_euler_load_warns_that_it_passed_a_critical_point() {
    use flexhelix::rod::nonlinear::NonlinearWarning;
    let rest = RestShape::straight(L, 0.05e-6).unwrap();
    let rod = NonlinearRod::new(A, 0.7 * A).unwrap();
    let loads = LoadSet::new().with_end(EndLoad::tip_force([0.0, 0.0, -1.0]));
    let below = rod.solve(&rest, &loads, 0.9 * euler()).unwrap();
    assert!(below.warnings().is_empty(), "{:?}", below.warnings());
    let above = rod.solve(&rest, &loads, 1.2 * euler()).unwrap();
    assert!(above.dz().abs() < 1e-12 * L, "the straight branch: dz = {}", above.dz());
    assert_eq!(
        above.warnings(),
        &[NonlinearWarning::PassedCriticalPoint { start_count: 0, end_count: 2 }],
        "{:?}",
        above.warnings()
    );
}
