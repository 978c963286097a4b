//! The exact solver against the closed forms (C = A), on a grid of pitch angles of both signs and
//! of L/R including non-integer turns; and the leading-order limits as R/L -> 0.

use flexhelix::closed_form as cf;
use flexhelix::{Helix, LineOfAction, LinearRod, LoadCase, Problem};

const Z: [f64; 3] = [0.0, 0.0, 1.0];

type Exact = fn(f64, f64) -> cf::Result<f64>;
type Leading = fn(f64) -> cf::Result<f64>;

fn loads() -> [(&'static str, LoadCase, Exact, Leading); 6] {
    [
        ("axial-flow", LoadCase::AxialFlow { speed: 1e-5 }, cf::f_axial_flow, cf::f_axial_flow_leading),
        ("rotation", LoadCase::Rotation { angular_velocity: 600.0 }, cf::f_rotation, cf::f_rotation_leading),
        (
            "weight",
            LoadCase::Weight { force_per_length: 1e-6, direction: Z },
            cf::f_weight,
            cf::f_weight_leading,
        ),
        (
            "field",
            LoadCase::Field { field: 1e6, susceptibility_anisotropy: 5e-25, direction: Z },
            cf::f_field,
            cf::f_field_leading,
        ),
        (
            "end-force axis",
            LoadCase::EndForce {
                force: 1e-12,
                line_of_action: LineOfAction::Axis,
                direction: Z,
                moment: [0.0; 3],
            },
            cf::f_end_force_axis,
            cf::f_end_force_axis_leading,
        ),
        (
            "end-force tip",
            LoadCase::EndForce {
                force: 1e-12,
                line_of_action: LineOfAction::Tip,
                direction: Z,
                moment: [0.0; 3],
            },
            cf::f_end_force_tip,
            cf::f_end_force_tip_leading,
        ),
    ]
}

fn solve_f(alpha: f64, l_over_r: f64, load: LoadCase) -> f64 {
    solve_f_ratio(alpha, l_over_r, load, 1.0)
}

fn solve_f_ratio(alpha: f64, l_over_r: f64, load: LoadCase, c_over_a: f64) -> f64 {
    let r = 1e-6;
    let pitch = 2.0 * std::f64::consts::PI * r / alpha.tan();
    let p = Problem::new(
        Helix::new(r, pitch, l_over_r * r, 1e-3 * r).unwrap(),
        LinearRod::new(1e-24, c_over_a * 1e-24).unwrap(),
        load,
    )
    .with_viscosity(1e-3);
    p.solve().unwrap().extension.f
}

#[test]
fn solver_matches_closed_forms_on_a_grid() {
    let mut worst: f64 = 0.0;
    for alpha in [0.05, 0.3, 0.5222, 0.9, 1.2, 1.45] {
        for sign in [1.0, -1.0] {
            for l_over_r in [3.3, 10.0, 50.0, 137.5] {
                for (name, load, exact, _) in loads() {
                    let a = sign * alpha;
                    let (num, cl) = (solve_f(a, l_over_r, load), exact(a, l_over_r).unwrap());
                    let err = (num - cl).abs() / cl.abs().max(1e-2);
                    worst = worst.max(err);
                    assert!(
                        err < 1e-10,
                        "{name} alpha={a} L/R={l_over_r}: solver {num} closed form {cl} (rel {err:e})"
                    );
                }
            }
        }
    }
    eprintln!("solver vs closed forms: worst relative difference {worst:.2e}");
}

#[test]
fn leading_order_limits_as_r_over_l_vanishes() {
    // The relative error of the leading-order form oscillates (sin(u)/u) inside an envelope that
    // falls like R/L: below 4/|u| + 8/u^2 with u = (L/R) sin(alpha), and below 1e-4 at L/R = 1e5.
    for alpha in [0.3, 0.5222, -0.9] {
        for (name, load, _, leading) in loads() {
            let lead = leading(alpha).unwrap();
            for l_over_r in [1e2, 1e3, 1e4, 1e5] {
                let u = (l_over_r * alpha.sin()).abs();
                let e = (solve_f(alpha, l_over_r, load) - lead).abs() / lead.abs();
                assert!(e < 4.0 / u + 8.0 / (u * u), "{name} alpha={alpha} L/R={l_over_r}: error {e:e}");
                if l_over_r == 1e5 {
                    assert!(e < 1e-4, "{name} alpha={alpha}: {e:e}");
                }
            }
        }
    }
}

#[test]
fn nearly_straight_and_very_long_helices() {
    // (F, M) are integrated backward from the free end and (J, D, Z) forward, in steps of at most
    // 4 R: nothing large cancels. Measured: 2.5e-13 at (alpha, L/R) = (0.05, 500), 9.0e-11 at
    // (0.3, 1e4) and 8.9e-9 at (0.3, 1e5) (25 000 steps). Forward shooting from the clamp had
    // lost digits like (L/R)^3 (2e-10 at (0.05, 137.5), 8e-4 at (0.3, 1e5)).
    for (alpha, l_over_r, bound) in
        [(0.02, 137.5, 1e-12), (0.05, 500.0, 1e-12), (0.2, 500.0, 1e-12), (0.3, 1e4, 1e-9), (0.3, 1e5, 1e-7)]
    {
        for (name, load, exact, _) in loads() {
            let (num, cl) = (solve_f(alpha, l_over_r, load), exact(alpha, l_over_r).unwrap());
            let err = (num - cl).abs() / cl.abs().max(1e-2);
            assert!(err < bound, "{name} alpha={alpha} L/R={l_over_r}: rel {err:e} > {bound:e}");
        }
    }
}

#[test]
fn solver_matches_general_closed_forms_for_independent_twist_stiffness() {
    use cf::LoadKind as L;
    let kinds = [
        (L::AxialFlow, loads()[0].1),
        (L::Rotation, loads()[1].1),
        (L::Weight, loads()[2].1),
        (L::Field, loads()[3].1),
        (L::EndForceAxis, loads()[4].1),
        (L::EndForceTip, loads()[5].1),
    ];
    let mut worst: f64 = 0.0;
    for c_over_a in [0.3, 2.0 / 3.0, 22.7] {
        for alpha in [-1.2, -0.5222, 0.2, 0.9, 1.45] {
            for l_over_r in [4.1, 50.0] {
                for (kind, load) in kinds {
                    let num = solve_f_ratio(alpha, l_over_r, load, c_over_a);
                    let cl = cf::extension_factor(kind, alpha, l_over_r, c_over_a).unwrap();
                    let err = (num - cl).abs() / cl.abs().max(1e-2);
                    worst = worst.max(err);
                    assert!(
                        err < 1e-10,
                        "{kind:?} C/A={c_over_a} alpha={alpha} L/R={l_over_r}: {num} vs {cl}"
                    );
                }
            }
        }
    }
    eprintln!("solver vs general closed forms: worst relative difference {worst:.2e}");
}
