//! Random valid (and invalid) problems: either a clean error or finite results that satisfy the
//! solver's own identities (here: agreement with the closed forms for any C/A, and the mirror
//! parity). Bounded so that it runs in CI in a few seconds.

use flexhelix::closed_form::{self as cf, LoadKind as Cf};
use flexhelix::{Helix, LineOfAction, LinearRod, LoadCase, Problem};
use proptest::prelude::*;

const Z: [f64; 3] = [0.0, 0.0, 1.0];

fn load(kind: usize) -> (LoadCase, Cf) {
    match kind {
        0 => (LoadCase::AxialFlow { speed: 1e-5 }, Cf::AxialFlow),
        1 => (LoadCase::Rotation { angular_velocity: 300.0 }, Cf::Rotation),
        2 => (LoadCase::Weight { force_per_length: 1e-6, direction: Z }, Cf::Weight),
        3 => (LoadCase::Field { field: 1e5, susceptibility_anisotropy: 1e-25, direction: Z }, Cf::Field),
        4 => (
            LoadCase::EndForce {
                force: 1e-13,
                line_of_action: LineOfAction::Axis,
                direction: Z,
                moment: [0.0; 3],
            },
            Cf::EndForceAxis,
        ),
        _ => (
            LoadCase::EndForce {
                force: 1e-13,
                line_of_action: LineOfAction::Tip,
                direction: Z,
                moment: [0.0; 3],
            },
            Cf::EndForceTip,
        ),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_problems_give_a_clean_error_or_consistent_finite_results(
        log_r in -7.0f64..-5.0,
        pitch_ratio in 0.05f64..20.0,
        left in any::<bool>(),
        turns in 0.1f64..15.0,
        log_a_over_r in -3.0f64..-0.3,
        log_twist in -0.6f64..1.5,
        kind in 0usize..6,
    ) {
        let r = 10f64.powf(log_r);
        let pitch = if left { -1.0 } else { 1.0 } * pitch_ratio * 2.0 * std::f64::consts::PI * r;
        let a = r * 10f64.powf(log_a_over_r);
        let helix = match Helix::with_turns(r, pitch, turns, a) {
            Ok(h) => h,
            Err(e) => {
                // Overlapping turns or a too thick filament: a sentence, never a panic.
                prop_assert!(!e.to_string().is_empty());
                return Ok(());
            }
        };
        let c_over_a = 10f64.powf(log_twist);
        let (load, cf_kind) = load(kind);
        let p = Problem::new(helix, LinearRod::new(1e-23, c_over_a * 1e-23).unwrap(), load).with_viscosity(1e-3);
        let sol = match p.solve() {
            Ok(s) => s,
            Err(e) => {
                prop_assert!(!e.to_string().is_empty());
                return Ok(());
            }
        };
        let x = sol.extension;
        prop_assert!(x.dz.is_finite() && x.f.is_finite() && sol.small_parameter.is_finite());
        prop_assert!(sol.hydrodynamic_force.iter().chain(&sol.hydrodynamic_torque).all(|v| v.is_finite()));
        let exact = cf::extension_factor(cf_kind, helix.pitch_angle(), helix.length() / r, c_over_a).unwrap();
        let err = (x.f - exact).abs() / exact.abs().max(1e-2);
        prop_assert!(err < 1e-9, "f = {} vs closed form {} (rel {:e})", x.f, exact, err);
        // Mirror image: f_r odd, every other f even.
        let mirror = Problem { helix: Helix::new(r, -pitch, helix.length(), a).unwrap(), ..p };
        let fm = mirror.solve().unwrap().extension.f;
        let parity = if kind == 1 { -1.0 } else { 1.0 };
        prop_assert!((fm - parity * x.f).abs() <= 1e-9 * x.f.abs().max(1e-2));
    }
}
