//! Unit tests of the assembled solver (the integration tests are tests/nonlinear_*.rs).

use super::*;
use crate::geometry::Helix;

#[test]
fn zero_load_gives_the_rest_state() {
    let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    let sol = rod.solve(&rest, &LoadSet::new(), 0.0).unwrap();
    // The unloaded discrete solution is the collocation approximation of the helix: it differs
    // from the exact rest shape by the discretisation error (measured 2.6e-14 L and 2.4e-14 rad
    // at h |Omega0| = 1.4), far inside the stated tolerance.
    assert!(sol.dz().abs() < 1e-12 * h.length(), "dz = {:e} L", sol.dz() / h.length());
    assert!(sol.tip_summary().rotation_angle < 1e-12);
}

#[test]
fn small_end_force_matches_the_linear_rod() {
    use crate::loads::{EndLoad as LinEnd, LineOfAction as LinLoa, Loading};
    let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let (a, c) = (1e-24, 0.8e-24);
    let rod = NonlinearRod::new(a, c).unwrap();
    let f = [0.0, 0.0, 1e-14];
    let loads = LoadSet::new().with_end(EndLoad::tip_force(f));
    let lin = crate::rod::LinearRod::new(a, c)
        .unwrap()
        .solve(
            &h,
            &Loading::new().with_end_load(LinEnd { force: f, line_of_action: LinLoa::Tip, moment: [0.0; 3] }),
        )
        .unwrap();
    let sol = rod.solve(&rest, &loads, 1.0).unwrap();
    let own = rod.linear_tip_displacement(&rest, &loads, 1.0).unwrap();
    // The linear theory of this discretisation is the exact linear solver's.
    assert!((own[2] / lin.dz() - 1.0).abs() < 1e-9);
    // A tip force off the axis turns the helix: dz has a 7 % correction at dz/L = 1e-3, linear in the load.
    assert!((sol.dz() / lin.dz() - 1.0).abs() < 0.08);
    let r1 = rod.solve(&rest, &loads, 0.1).unwrap().dz() / (0.1 * lin.dz()) - 1.0;
    let r2 = rod.solve(&rest, &loads, 0.05).unwrap().dz() / (0.05 * lin.dz()) - 1.0;
    assert!((r1 / r2 - 2.0).abs() < 0.05, "{r1} {r2}");
}

/// The determinant sign of the collocation Jacobian and the parity of the shooting-matrix
/// eigenvalue count agree along the Euler column (two ways of seeing singularity).
#[test]
fn determinant_sign_and_eigenvalue_count_agree() {
    use super::collocation::{Extra, Linearisation, State};
    let rest = RestShape::straight(1e-5, 5e-8).unwrap();
    let rod = NonlinearRod::new(1e-24, 0.7e-24).unwrap();
    let loads = LoadSet::new().with_end(EndLoad::tip_force([0.0, 0.0, -1.0]));
    let setup = rod.setup(&rest, &loads);
    let mesh = rod.initial_mesh(&setup).unwrap();
    let pc = std::f64::consts::PI.powi(2) * 1e-24 / (4.0 * 1e-10);
    let mut product = None;
    let mut counts = Vec::new();
    for f in [0.3, 0.9, 1.1, 3.0, 8.5, 9.5, 12.0] {
        let mut st = State::rest(&setup.model, &mesh);
        st.lambda = f * pc;
        for y in st.joints.iter_mut().chain(st.stages.iter_mut()) {
            y[9] = -f * pc / setup.model.units.force;
        }
        let extra = Extra { k_nonlocal: None, loads: &[], jacobian_at_zero_load: false };
        let lin = Linearisation::new(&setup.model, &mesh, &st, &extra).unwrap();
        assert!(lin.residual < 1e-12, "the compressed straight column is an equilibrium");
        let (count, _) = lin.shooting_count().unwrap();
        let parity = if count % 2 == 0 { 1.0 } else { -1.0 };
        let p = lin.det_sign * parity;
        assert!(product.is_none_or(|q| q == p), "det sign x parity changed at {f} P_c");
        product = Some(p);
        counts.push(count);
    }
    // Two eigenvalues cross at P_c and two more at 9 P_c (the second Euler mode).
    assert_eq!(counts[1].abs_diff(counts[2]), 2, "{counts:?}");
    assert_eq!(counts[4].abs_diff(counts[5]), 2, "{counts:?}");
    assert_eq!(counts[0], counts[1]);
}

/// Chord Newton (factorisations of the rest state reused, refactored on slow contraction) and
/// full Newton (a fresh Jacobian every iteration, the reference) converge to the same discrete
/// solution; the chord residual update equals a fresh linearisation's residual.
#[test]
fn chord_newton_matches_full_newton() {
    use super::collocation::{Extra, Linearisation, State};
    use super::loads::{Motion, RftDrag};
    let h = Helix::with_turns(0.4e-6, 1.5e-6, 3.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(2e-24, 1.6e-24).unwrap();
    let rft = crate::Rft::slender(1e-3, &h, crate::RftLambda::Turn).unwrap();
    let loads = LoadSet::new().with_local(RftDrag::new(rft, Motion::Flow { velocity: [0.0, 0.0, 1.0] }));
    let setup = rod.setup(&rest, &loads);
    let mesh = rod.initial_mesh(&setup).unwrap();
    let extra = Extra { k_nonlocal: None, loads: &[], jacobian_at_zero_load: false };
    let rest_state = State::rest(&setup.model, &mesh);
    let rest_lin = Linearisation::new(&setup.model, &mesh, &rest_state, &extra).unwrap();
    // Linear predictor to the load, then both Newton variants from it.
    let mut pred = rest_state.clone();
    let t = rest_lin.solve();
    rest_lin.apply(&mesh, &mut pred, &t, 2.5e-4);
    // The chord residual update is the residual of a fresh linearisation.
    let mut chord_lin = rest_lin.clone();
    chord_lin.refresh(&setup.model, &mesh, &pred, &extra).unwrap();
    let fresh = Linearisation::new(&setup.model, &mesh, &pred, &extra).unwrap();
    assert!((chord_lin.residual - fresh.residual).abs() <= 1e-12 * fresh.residual);
    assert!((chord_lin.turning - fresh.turning).abs() <= 1e-12 * fresh.turning);
    let mut full = pred.clone();
    let mut full_its = 0;
    for _ in 0..30 {
        let lin = Linearisation::new(&setup.model, &mesh, &full, &extra).unwrap();
        let c = lin.solve();
        lin.apply(&mesh, &mut full, &c, 0.0);
        full_its += 1;
        if c.a.iter().fold(0.0f64, |m, v| m.max(v.abs())) < 1e-14 {
            break;
        }
    }
    let mut chord = pred.clone();
    // The rest Jacobian is far from the loaded one: its first chord step diverges, is
    // discarded, and the iteration refactors (before the fix it kept the divergent step).
    let conv = match rod.newton_with(&setup, &mesh, &mut chord, None, &[], Some(rest_lin), false) {
        Ok(c) => c,
        Err(f) => panic!(
            "chord Newton failed: residual {:e}, {} iterations, {:?}",
            f.residual, f.iterations, f.error
        ),
    };
    assert!(conv.factorisations < full_its, "{} factorisations, full Newton {full_its}", conv.factorisations);
    let dz = full.joints[mesh.panels][2] - rest_state.joints[mesh.panels][2];
    assert!(dz > 0.05, "a large deformation: {dz}");
    let err = full
        .joints
        .iter()
        .zip(&chord.joints)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);
    assert!(err < 1e-9 * dz, "chord vs full Newton: {err:e} (dz {dz})");
}

/// SBT on the deformed shape: GMRES preconditioned by the undeformed structured solver (the
/// fast path above `hydro::DENSE_MAX` segments) against the dense LU of the deformed matrix.
#[test]
fn sbt_gmres_on_the_deformed_shape_matches_the_dense_solve() {
    use super::hydro::{DENSE_MAX, NonlocalLoad, SbtDrag};
    use super::loads::Motion;
    use crate::hydro::sbt::Collocation;
    use std::sync::Arc;
    let h = Helix::with_turns(0.6e-6, 0.5e-6, 3.5, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(3.2e-24, 3.2e-24).unwrap();
    let rft = crate::Rft::slender(1e-3, &h, crate::RftLambda::Turn).unwrap();
    let n = 2 * DENSE_MAX;
    let fast = SbtDrag::new(&rest, 1e-3, Some(n), Collocation::Point, rft).unwrap();
    assert!(fast.rest_solver.is_some());
    let mut dense = SbtDrag::new(&rest, 1e-3, Some(n), Collocation::Point, rft).unwrap();
    dense.rest_solver = None;
    let motion = Motion::Flow { velocity: [0.0, 0.0, 1.0] };
    let solve = |d: SbtDrag, speed: f64| {
        rod.solve(&rest, &LoadSet::new().with_nonlocal(NonlocalLoad { hydro: Arc::new(d), motion }), speed)
            .unwrap()
    };
    let a = solve(fast, 1e-4);
    let b = solve(dense, 1e-4);
    let dz = b.dz();
    assert!(dz > 0.01 * h.length(), "a large deformation: dz/L = {}", dz / h.length());
    let e = crate::numerics::vec3::norm(crate::numerics::vec3::sub(
        a.tip_summary().position,
        b.tip_summary().position,
    ));
    assert!(e < 1e-9 * dz, "GMRES vs dense: tip {:e} of dz apart", e / dz);
}
