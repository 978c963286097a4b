//! The fast rod solver (block-triangular exponential in the (n, w, z) basis, pruned load blocks,
//! equal steps) against the reference propagator (25 frame components, dense Pade), which shares
//! with it only the helix geometry and the load evaluation; against itself with another step; and
//! against the closed forms. Random helices of both handednesses, alpha in [0.02, 1.5],
//! C/A in [0.3, 3], every load kind.
//!
//! Up to L/R = 100 the two propagators agree to 1e-12 (measured 4e-13). Beyond, the reference's
//! own rounding grows (against the closed forms: 1.3e-11 in dz at alpha = 0.02, L/R = 825, and
//! 9e-11 at alpha = 0.3, L/R = 1e4, where the fast solver is within 1e-14 and 2e-13; measured
//! difference 3.4e-11 at L/R <= 1e3), so the tolerance against it grows like (L / 100 R)^2.5,
//! while the fast solver is held to 1e-12 against itself at a different step and against the
//! closed forms up to L/R = 1e4.

use flexhelix::closed_form::{self as cf, LoadKind as Cf};
use flexhelix::field::field_torque;
use flexhelix::loads::uniform_force;
use flexhelix::numerics::vec3::{Vec3, norm, sub};
use flexhelix::{
    Basis, Distributed, EndLoad, Helix, LineOfAction, LinearRod, LoadCase, Loading, Problem, Rft, RftLambda,
    RodState,
};
use proptest::prelude::*;

const SAMPLES: usize = 16;
const BENDING: f64 = 1e-23;

/// Largest difference of each block (F, M, theta, dr) over the samples, relative to the block's
/// largest size, floored at 1e-3 of the largest block in units of (A/R^2, A/R, 1, R): a block
/// that vanishes exactly (F under a pure torque) carries rounding noise of the others.
fn profile_error(a: &[RodState], b: &[RodState], r: f64) -> f64 {
    let blocks: [fn(&RodState) -> Vec3; 4] = [|s| s.force, |s| s.moment, |s| s.rotation, |s| s.displacement];
    let units = [BENDING / (r * r), BENDING / r, 1.0, r];
    let sizes: Vec<f64> = blocks.iter().map(|f| b.iter().map(|s| norm(f(s))).fold(0.0, f64::max)).collect();
    let floor = 1e-3 * sizes.iter().zip(units).map(|(s, u)| s / u).fold(1e-300, f64::max);
    blocks
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let size = sizes[k].max(floor * units[k]);
            a.iter().zip(b).map(|(x, y)| norm(sub(f(x), f(y)))).fold(0.0, f64::max) / size
        })
        .fold(0.0, f64::max)
}

/// dz difference relative to the largest |z . dr| along the rod (dz itself may vanish).
fn dz_error(a: f64, b: f64, profile: &[RodState]) -> f64 {
    let scale = profile.iter().map(|s| s.displacement[2].abs()).fold(b.abs(), f64::max);
    (a - b).abs() / scale.max(1e-300)
}

fn loading(kind: usize, helix: &Helix, dir: Vec3, segments: usize) -> Loading {
    let rft = Rft::slender(1e-3, helix, RftLambda::Turn).unwrap();
    let end = |force: Vec3, line_of_action, moment| EndLoad { force, line_of_action, moment };
    match kind {
        // RFT rotation and axial flow: frame-constant force densities.
        0 => Loading::new().with_force_density(rft.rotation(helix, 600.0)),
        1 => Loading::new().with_force_density(rft.uniform_flow(helix, [0.0, 0.0, 1e-5])),
        // Weight along a random direction: constant in the lab, turning in the frame.
        2 => Loading::new().with_force_density(uniform_force(1e-7, dir)),
        // Axial field: frame-constant torque density.
        3 => Loading::new().with_torque_density(field_torque(helix, 5e-25, [0.0, 0.0, 1e6])),
        4 => Loading::new().with_end_load(end(dir, LineOfAction::Axis, [0.0; 3])),
        5 => Loading::new().with_end_load(end(dir, LineOfAction::Tip, [0.0; 3])),
        6 => Loading::new().with_end_load(end([0.0; 3], LineOfAction::Tip, dir)),
        // Piecewise lab force (the form of slender-body loads) plus a frame torque.
        7 => Loading::new()
            .with_force_density(Distributed::piecewise(
                Basis::Lab,
                (0..segments)
                    .map(|k| [dir[0], dir[1] * (k % 3) as f64, dir[2] * (1.0 - 0.1 * k as f64)])
                    .collect(),
            ))
            .with_torque_density(Distributed::constant(Basis::Frame, [1e-14, -2e-14, 0.5e-14])),
        // An oblique field: the torque density is a function of s (Duhamel quadrature).
        _ => Loading::new().with_torque_density(field_torque(helix, 5e-25, [1e6 * dir[0], 0.0, 1e6])),
    }
}

fn helix(alpha: f64, left: bool, l_over_r: f64) -> Helix {
    let r = 1e-6;
    let alpha = if left { -alpha } else { alpha };
    Helix::new(r, 2.0 * std::f64::consts::PI * r / alpha.tan(), r * l_over_r, 1e-3 * r).unwrap()
}

fn direction(kind: usize, (dx, dy, dz): (f64, f64, f64)) -> Vec3 {
    let scale = if (4..7).contains(&kind) { 1e-13 } else { 1e-7 };
    [scale * dx, scale * dy, scale * dz]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    #[test]
    fn fast_solver_matches_the_reference_propagator(
        alpha in 0.02f64..1.5,
        left in any::<bool>(),
        log_l in 0.0f64..3.0,
        log_ratio in -0.52f64..0.48,
        kind in 0usize..9,
        d in (-1.0f64..1.0, -1.0f64..1.0, 0.2f64..1.0),
        segments in 1usize..40,
    ) {
        let h = helix(alpha, left, 10f64.powf(log_l));
        let rod = LinearRod::new(BENDING, BENDING * 10f64.powf(log_ratio)).unwrap();
        let load = loading(kind, &h, direction(kind, d), segments);
        let reference = rod.solve_reference(&h, &load).unwrap();
        let expected = reference.sample(SAMPLES);
        let tol = 1e-12 * (10f64.powf(log_l) / 100.0).max(1.0).powf(2.5);
        for grid in [1, 64] {
            let fast = rod.solve_with_grid(&h, &load, grid).unwrap();
            let dz = dz_error(fast.dz(), reference.dz(), &expected);
            prop_assert!(dz <= tol, "grid {grid}: dz {} vs {} (rel {dz:e})", fast.dz(), reference.dz());
            let prof = profile_error(&fast.sample(SAMPLES), &expected, h.radius());
            prop_assert!(prof <= tol, "grid {grid}: profile rel {prof:e}");
            let tip = profile_error(&[fast.tip()], &[reference.tip()], h.radius());
            prop_assert!(tip <= tol, "grid {grid}: tip rel {tip:e}");
        }
    }

    #[test]
    fn fast_solver_is_independent_of_the_step(
        alpha in 0.02f64..1.5,
        left in any::<bool>(),
        log_l in 0.0f64..3.0,
        log_ratio in -0.52f64..0.48,
        kind in 0usize..9,
        d in (-1.0f64..1.0, -1.0f64..1.0, 0.2f64..1.0),
        segments in 1usize..40,
    ) {
        // Steps of at most 4R (grid 1) against steps of L/448 and the cuts of both grids.
        let h = helix(alpha, left, 10f64.powf(log_l));
        let rod = LinearRod::new(BENDING, BENDING * 10f64.powf(log_ratio)).unwrap();
        let load = loading(kind, &h, direction(kind, d), segments);
        let (a, b) = (rod.solve(&h, &load).unwrap(), rod.solve_with_grid(&h, &load, 448).unwrap());
        let (sa, sb) = (a.sample(SAMPLES), b.sample(SAMPLES));
        let dz = dz_error(a.dz(), b.dz(), &sb);
        prop_assert!(dz <= 1e-12, "dz rel {dz:e}");
        let prof = profile_error(&sa, &sb, h.radius());
        prop_assert!(prof <= 1e-12, "profile rel {prof:e}");
    }

    #[test]
    fn fast_solver_matches_the_closed_forms_up_to_l_over_r_1e4(
        alpha in 0.02f64..1.5,
        left in any::<bool>(),
        log_l in 0.0f64..4.0,
        log_ratio in -0.52f64..0.48,
        kind in 0usize..6,
    ) {
        let z = [0.0, 0.0, 1.0];
        let (load, cf_kind) = match kind {
            0 => (LoadCase::AxialFlow { speed: 1e-5 }, Cf::AxialFlow),
            1 => (LoadCase::Rotation { angular_velocity: 600.0 }, Cf::Rotation),
            2 => (LoadCase::Weight { force_per_length: 1e-7, direction: z }, Cf::Weight),
            3 => (LoadCase::Field { field: 1e6, susceptibility_anisotropy: 5e-25, direction: z }, Cf::Field),
            4 => (LoadCase::EndForce { force: 1e-13, line_of_action: LineOfAction::Axis, direction: z, moment: [0.0; 3] }, Cf::EndForceAxis),
            _ => (LoadCase::EndForce { force: 1e-13, line_of_action: LineOfAction::Tip, direction: z, moment: [0.0; 3] }, Cf::EndForceTip),
        };
        let h = helix(alpha, left, 10f64.powf(log_l));
        let ratio = 10f64.powf(log_ratio);
        let p = Problem::new(h, LinearRod::new(BENDING, BENDING * ratio).unwrap(), load).with_viscosity(1e-3);
        let f = p.solve().unwrap().extension.f;
        let exact = cf::extension_factor(cf_kind, h.pitch_angle(), h.length() / h.radius(), ratio).unwrap();
        let err = (f - exact).abs() / exact.abs().max(1e-2);
        prop_assert!(err <= 1e-12, "f = {f} vs closed form {exact} (rel {err:e})");
    }
}
