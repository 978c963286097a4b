//! Small-load limit: nonlinear / linear axial extension -> 1 linearly in the load, for every
//! load kind, resistive-force and slender-body drag, C != A and both handednesses, against
//! `LinearRod::solve` on the same loads.

use flexhelix::field::field_torque;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::sbt::{Collocation, SbtProblem, SbtSolver};
use flexhelix::loads::uniform_force;
use flexhelix::loads::{Basis, Distributed, EndLoad as LinEnd, LineOfAction as LinLoa, Loading};
use flexhelix::numerics::vec3::Vec3;
use flexhelix::rod::nonlinear::{
    CubicSpline, DeadForce, Discretisation, EndLoad, FieldTorque, LineOfAction, LoadSet, Motion,
    NonlinearRod, NonlocalLoad, RestShape, RftDrag, SbtDrag,
};
use flexhelix::{Helix, LinearRod, Rft, RftLambda};
use std::sync::Arc;

const A: f64 = 1e-24;
const C: f64 = 0.7e-24;
const ETA: f64 = 1e-3;

struct Case {
    name: &'static str,
    nonlinear: LoadSet,
    linear: Loading,
    /// The load is lambda^exponent times the unit load.
    exponent: i32,
}

fn end(force: Vec3, loa: LineOfAction, couple: Vec3) -> EndLoad {
    EndLoad { force, line_of_action: loa, couple, scaling: Default::default() }
}

fn lin_end(force: Vec3, loa: LinLoa, moment: Vec3) -> Loading {
    Loading::new().with_end_load(LinEnd { force, line_of_action: loa, moment })
}

/// Rigid-helix slender-body force density for the filament velocity u + omega x r, as a
/// smooth function of s (the same spline of frame components the nonlinear SBT load uses).
fn sbt_rigid(h: &Helix, u: Vec3, omega: Vec3) -> Distributed {
    let shape = Shape::Helix { helix: *h, discretisation: CurveDiscretisation::Tangent };
    let p = SbtProblem::builder(shape, h.filament_radius(), ETA).build().unwrap();
    let sol = SbtSolver::new(&p).unwrap().solve_rigid(u, omega).unwrap();
    let s = sol.arc_lengths();
    let kb: Vec<Vec3> = s.iter().zip(sol.force_density()).map(|(&si, k)| h.frame(si).to_frame(*k)).collect();
    let spline = CubicSpline::new(&s, &kb);
    Distributed::function(Basis::Frame, move |s| spline.eval(s))
}

fn cases(h: &Helix) -> Vec<Case> {
    let rft = Rft::slender(ETA, h, RftLambda::Turn).unwrap();
    let rest = RestShape::helix(*h);
    let r = h.radius();
    let chi = 1e-25;
    let oblique = [0.3, -0.4, (1.0f64 - 0.25).sqrt()];
    let flow = Motion::Flow { velocity: [0.0, 0.0, 1.0] };
    let spin = Motion::Rotation { omega: [0.0, 0.0, 1.0], centre: [0.0; 3] };
    let sbt = Arc::new(SbtDrag::new(&rest, ETA, None, Collocation::Point, rft).unwrap());
    vec![
        Case {
            name: "axial-flow rft",
            nonlinear: LoadSet::new().with_local(RftDrag::new(rft, flow)),
            linear: Loading::new().with_force_density(rft.uniform_flow(h, [0.0, 0.0, 1.0])),
            exponent: 1,
        },
        Case {
            name: "rotation rft",
            nonlinear: LoadSet::new().with_local(RftDrag::new(rft, spin)),
            linear: Loading::new().with_force_density(rft.rotation(h, 1.0)),
            exponent: 1,
        },
        Case {
            name: "axial-flow sbt",
            nonlinear: LoadSet::new().with_nonlocal(NonlocalLoad { hydro: sbt.clone(), motion: flow }),
            linear: Loading::new().with_force_density(sbt_rigid(h, [0.0, 0.0, -1.0], [0.0; 3])),
            exponent: 1,
        },
        Case {
            name: "rotation sbt",
            nonlinear: LoadSet::new().with_nonlocal(NonlocalLoad { hydro: sbt, motion: spin }),
            linear: Loading::new().with_force_density(sbt_rigid(h, [0.0; 3], [0.0, 0.0, 1.0])),
            exponent: 1,
        },
        Case {
            name: "weight oblique",
            nonlinear: LoadSet::new().with_local(DeadForce::new(oblique)),
            linear: Loading::new().with_force_density(uniform_force(1.0, oblique)),
            exponent: 1,
        },
        Case {
            name: "field axial",
            nonlinear: LoadSet::new().with_local(FieldTorque::new(chi, [0.0, 0.0, 1.0])),
            linear: Loading::new().with_torque_density(field_torque(h, chi, [0.0, 0.0, 1.0])),
            exponent: 2,
        },
        Case {
            name: "field oblique",
            nonlinear: LoadSet::new().with_local(FieldTorque::new(chi, oblique)),
            linear: Loading::new().with_torque_density(field_torque(h, chi, oblique)),
            exponent: 2,
        },
        Case {
            name: "end-force tip",
            nonlinear: LoadSet::new().with_end(end([0.0, 0.0, 1.0], LineOfAction::Tip, [0.0; 3])),
            linear: lin_end([0.0, 0.0, 1.0], LinLoa::Tip, [0.0; 3]),
            exponent: 1,
        },
        Case {
            name: "end-force axis",
            nonlinear: LoadSet::new().with_end(end([0.0, 0.0, 1.0], LineOfAction::Axis, [0.0; 3])),
            linear: lin_end([0.0, 0.0, 1.0], LinLoa::Axis, [0.0; 3]),
            exponent: 1,
        },
        Case {
            // Through the fixed point of the axis at the rest tip height: linear limit = axis.
            name: "end-force point",
            nonlinear: LoadSet::new().with_end(end(
                [0.0, 0.0, 1.0],
                LineOfAction::Point([0.0, 0.0, h.axial_length()]),
                [0.0; 3],
            )),
            linear: lin_end([0.0, 0.0, 1.0], LinLoa::Axis, [0.0; 3]),
            exponent: 1,
        },
        Case {
            name: "end-force oblique tip with couple",
            nonlinear: LoadSet::new().with_end(end(oblique, LineOfAction::Tip, [0.2 * r, -0.1 * r, 0.5 * r])),
            linear: lin_end(oblique, LinLoa::Tip, [0.2 * r, -0.1 * r, 0.5 * r]),
            exponent: 1,
        },
    ]
}

#[test]
fn nonlinear_over_linear_extension_tends_to_one_linearly() {
    let mut worst: f64 = 0.0;
    for pitch in [2.4e-6, -2.4e-6] {
        let h = Helix::with_turns(0.22e-6, pitch, 2.0, 0.01e-6).unwrap();
        let rest = RestShape::helix(h);
        let rod = NonlinearRod::new(A, C).unwrap();
        // The slender-body density has end effects over a few segments: a finer mesh
        // integrates its spline to 2e-5 (1.5e-4 at the default mesh; docs/nonlinear.md).
        let fine =
            rod.with_discretisation(Discretisation { max_turning: 0.25, ..Default::default() }).unwrap();
        let linear = LinearRod::new(A, C).unwrap();
        for case in cases(&h) {
            let unit = linear.solve(&h, &case.linear).unwrap();
            let dz1 = unit.dz();
            // Load with the largest rotation (rad) or displacement / L 2e-4 in linear theory.
            let (rot, disp) = unit.max_deflection(64);
            let lam = (2e-4 / rot.max(disp / h.length())).powf(1.0 / case.exponent as f64);
            let rod = if case.name.ends_with("sbt") { &fine } else { &rod };
            let ratio = |l: f64| {
                let sol = rod.solve(&rest, &case.nonlinear, l).unwrap();
                sol.dz() / (dz1 * l.powi(case.exponent))
            };
            let half = lam * 0.5f64.powf(1.0 / case.exponent as f64);
            let (r1, r2) = (ratio(lam) - 1.0, ratio(half) - 1.0);
            eprintln!(
                "{:>34} pitch {pitch:+.1e}: ratio - 1 = {r1:+.4e} (load), {r2:+.4e} (half load), quotient {:.4}",
                case.name,
                r1 / r2
            );
            assert!(r1.abs() < 0.05, "{}: ratio {}", case.name, 1.0 + r1);
            if r1.abs() > 1e-6 {
                assert!((r1 / r2 - 2.0).abs() < 0.1, "{}: {r1} vs {r2} not linear in the load", case.name);
            } else {
                assert!(r2.abs() < 1e-6);
            }
            worst = worst.max((r1 / r2 - 2.0).abs());
        }
    }
    eprintln!("largest |quotient - 2| = {worst:.2e}");
}
