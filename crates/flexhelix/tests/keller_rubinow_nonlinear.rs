//! Keller-Rubinow theory on the deformed shape (`theory = "nonlinear"`, `KrDrag` through the
//! nonlocal seam, rotlet as a local torque): its small-load limit is the linear theory's
//! Keller-Rubinow answer, and at large load it follows the paper's method on the deformed shape
//! within that method's spread.

use flexhelix::dynamics::{Drive, DynamicsBuilder, Hydro, Initial};
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::{Ends, KrProblem};
use flexhelix::hydro::sbt::Collocation;
use flexhelix::numerics::vec3::{norm, sub};
use flexhelix::rod::nonlinear::{Discretisation, KrDrag};
use flexhelix::{Helix, LoadCase, Model, NonlinearProblem, NonlinearRod, RestShape, Rft, RftLambda};
use std::sync::Arc;

const ETA: f64 = 1e-3;
const A: f64 = 0.01e-6;

fn kr() -> Model {
    Model::KellerRubinow { ends: None, tolerance: 1e-6, panels: None, order: None }
}

fn sbt() -> Model {
    Model::Sbt { segments: None, collocation: Collocation::Point }
}

/// The open coil of Table I, 2 turns (keeps the dense deformed solves small).
fn coil() -> Helix {
    Helix::with_turns(0.22e-6, 2.4e-6, 2.0, A).unwrap()
}

fn problem(model: Model, load: LoadCase) -> NonlinearProblem {
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    NonlinearProblem::new(RestShape::helix(coil()), rod, load).with_viscosity(ETA).with_model(model)
}

/// (nonlinear dz, linear-theory dz) of a problem.
fn dz(p: &NonlinearProblem) -> (f64, f64) {
    let s = p.solve().unwrap();
    (s.extension.dz, s.nonlinear.as_ref().unwrap().linear.dz)
}

#[test]
fn small_load_limit_is_the_linear_keller_rubinow_answer() {
    // nonlinear/linear - 1 = c lambda + floor: the geometric nonlinearity, linear in the load, and
    // the coupling's discretisation floor (the rod's collocation mesh does not cut at the
    // Keller-Rubinow panel breakpoints, so the force spike of the 5a caps is integrated to a
    // fraction of a per cent). Three loads halving: the two Richardson estimates of the floor
    // agree (the remainder is linear in the load), and the floor is small.
    let fine = Discretisation { max_turning: 0.25, ..Default::default() };
    for load in [LoadCase::AxialFlow { speed: 2e-7 }, LoadCase::Rotation { angular_velocity: 0.2 }] {
        let r: Vec<f64> = [1.0, 0.5, 0.25]
            .iter()
            .map(|k| {
                let mut p = problem(kr(), load.with_magnitude(k * load.magnitude()));
                p.rod = p.rod.with_discretisation(fine).unwrap();
                let (nl, lin) = dz(&p);
                nl / lin - 1.0
            })
            .collect();
        let floor = [2.0 * r[1] - r[0], 2.0 * r[2] - r[1]];
        println!("{load:?}: nonlinear/linear KR - 1 = {r:?}; extrapolated to zero load {floor:?}");
        assert!(r.iter().all(|x| x.abs() < 2e-2), "{load:?}: {r:?}");
        assert!(floor.iter().all(|f| f.abs() < 1e-2), "{load:?}: {floor:?}");
        assert!((floor[0] - floor[1]).abs() < 0.2 * floor[0].abs().max(1.5e-3), "{load:?}: {floor:?}");
    }
}

#[test]
fn rotlet_torque_enters_the_rotating_rod() {
    // Rotation without the rotlet (force only) differs from the full model by the rotlet's
    // share of the twist, of order (a/R)^2 ln: small but resolved.
    let load = LoadCase::Rotation { angular_velocity: 1.0 };
    let p = problem(kr(), load);
    let (loads, lambda) = p.loads().unwrap();
    assert_eq!(loads.local.len(), 1, "one rotlet load");
    let rod = p.rod;
    let rest = p.rest;
    let with = rod.solve(&rest, &loads, lambda).unwrap().dz();
    let mut bare = loads.clone();
    bare.local.clear();
    let without = rod.solve(&rest, &bare, lambda).unwrap().dz();
    let share = (with / without - 1.0).abs();
    println!("rotlet share of dz: {share:.3e}");
    assert!(share > 1e-6 && share < 2e-2, "{share:e}");
}

#[test]
fn large_load_follows_the_papers_method_on_the_deformed_shape() {
    // Axial flow strong enough to stretch the coil well beyond linear theory.
    let load = LoadCase::AxialFlow { speed: 4e-4 };
    let (kr_nl, kr_lin) = dz(&problem(kr(), load));
    let (sbt_nl, sbt_lin) = dz(&problem(sbt(), load));
    let l = coil().length();
    println!(
        "dz/L: KR {:.4} (linear {:.4}), SBT {:.4} (linear {:.4}); nonlinear/linear KR {:.4} SBT {:.4}",
        kr_nl / l,
        kr_lin / l,
        sbt_nl / l,
        sbt_lin / l,
        kr_nl / kr_lin,
        sbt_nl / sbt_lin
    );
    // Far from the linear regime.
    assert!((kr_nl / kr_lin - 1.0).abs() > 0.05, "{kr_nl} vs {kr_lin}");
    // Within the paper's method's spread (a few per cent: N dependence, reciprocity 4.5 %).
    assert!((kr_nl / sbt_nl - 1.0).abs() < 0.05, "KR {kr_nl} vs SBT {sbt_nl}");
    // The geometric nonlinearity itself is model independent to well within that spread.
    assert!(((kr_nl / kr_lin) / (sbt_nl / sbt_lin) - 1.0).abs() < 0.02);
}

#[test]
fn dynamics_takes_keller_rubinow_through_the_same_seam() {
    let helix = Helix::with_turns(0.2e-6, 2.0e-6, 2.0, A).unwrap();
    let rest = RestShape::helix(helix);
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    let rft = Rft::slender(ETA, &helix, RftLambda::Turn).unwrap();
    let shape = Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent };
    let rest_kr =
        KrProblem::builder(shape, A, ETA).ends(Ends::default_cap(A)).tolerance(1e-6).build().unwrap();
    let drag = Arc::new(KrDrag::new(&rest_kr, rft).unwrap());
    let tau = rft.zeta_perp * helix.length().powi(4) / 1e-24;
    let p = DynamicsBuilder::new(rod, rest, Hydro::Nonlocal(drag), 20.0 * tau)
        .viscosity(ETA)
        .drive(Drive::Flow { velocity: [0.0, 0.0, 3e-4] })
        .initial(Initial::Rest)
        .tolerance(1e-4)
        .output_interval(5.0 * tau)
        .centreline_points(0)
        .build()
        .unwrap();
    let mut sim = p.simulate().unwrap();
    for s in &mut sim {
        s.unwrap();
    }
    let (loads, lambda) = p.static_loads();
    let st = rod.solve(&rest, &loads, lambda).unwrap().tip_summary();
    let err = norm(sub(sim.tip_in_clamp_frame(), st.position)) / norm(st.displacement);
    println!("KR dynamics: tip error / displacement {err:.2e}; {:?}", sim.statistics());
    assert!(norm(st.displacement) > 1e-2 * helix.length());
    assert!(err < 1e-5, "{err:e}");
}
