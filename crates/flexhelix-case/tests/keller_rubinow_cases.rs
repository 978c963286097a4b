//! `model = "keller-rubinow"` through the one run path: `resistance` honours it and says so,
//! and `theory = "nonlinear"` takes it on the deformed shape.

use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::{KrProblem, KrSolver};
use flexhelix_case::{parse_case, run};
use std::f64::consts::PI;
use std::path::Path;

fn case(text: &str) -> flexhelix_case::Case {
    parse_case(text, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

const FLUID: &str = "[elasticity]\nbending_stiffness = \"1e-24 N m^2\"\n[fluid]\nviscosity = \"1e-3 Pa s\"\n\
                     [load]\nkind = \"rotation\"\nangular_velocity = \"1 Hz\"\n";

#[test]
fn resistance_honours_keller_rubinow_and_states_it() {
    // Straight rod, L = 10 um, a = 0.01 um, caps of 5a: the rotlet gives the spin entry
    // 4 pi mu a^2 (L - 2 l/3) exactly (docs/sbt.md), which neither rft nor sbt has.
    let rod = "[filament]\nshape = \"straight\"\nlength = \"10 um\"\nfilament_radius = \"0.01 um\"\n";
    let kr = case(&format!("{rod}{FLUID}[hydrodynamics]\nmodel = \"keller-rubinow\"\n"));
    let r = run::resistance(&kr).unwrap();
    assert_eq!(r.model, "keller-rubinow");
    assert!(r.segments.is_none() && r.collocation.is_none());
    let k = r.keller_rubinow.as_ref().expect("keller_rubinow resolution");
    assert_eq!((k.ends, k.tolerance), ("cap", 1e-8));
    assert!((k.cap_length.unwrap() - 5e-8).abs() < 1e-20);
    let (mu, a, l, cap) = (1e-3, 1e-8, 1e-5, 5e-8);
    let spin = 4.0 * PI * mu * a * a * (l - 2.0 * cap / 3.0);
    assert!(
        (r.resistance_matrix[5][5] / spin - 1.0).abs() < 1e-10,
        "{} vs {spin:e}",
        r.resistance_matrix[5][5]
    );
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // The paper's method leaves the spin entry out and warns.
    let sbt = run::resistance(&case(&format!("{rod}{FLUID}[hydrodynamics]\nmodel = \"sbt\"\n"))).unwrap();
    assert_eq!(sbt.model, "sbt");
    assert!(sbt.keller_rubinow.is_none());
    assert!(sbt.warnings.iter().any(|w| w.contains("rotlet")), "{:?}", sbt.warnings);

    // A ring: the same matrix as the library's solver, no ends.
    let ring = "[filament]\nshape = \"ring\"\nradius = \"1 um\"\nfilament_radius = \"0.01 um\"\n";
    let r = run::resistance(&case(&format!("{ring}{FLUID}[hydrodynamics]\nmodel = \"keller-rubinow\"\n")))
        .unwrap();
    assert_eq!(r.keller_rubinow.as_ref().unwrap().ends, "none");
    let shape = Shape::Ring { radius: 1e-6, discretisation: CurveDiscretisation::Tangent };
    let p = KrProblem::builder(shape, a, mu).build().unwrap();
    let m = KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap();
    let scale = m.iter().flatten().fold(0.0_f64, |x, v| x.max(v.abs()));
    for i in 0..6 {
        for j in 0..6 {
            assert!((r.resistance_matrix[i][j] - m[i][j]).abs() <= 1e-12 * scale, "{i} {j}");
        }
    }
}

#[test]
fn nonlinear_theory_takes_keller_rubinow_on_the_deformed_shape() {
    // The open coil of Table I, 2 turns, in weak axial flow: the nonlinear answer is the linear
    // Keller-Rubinow one to the coupling's discretisation floor at the default rod mesh
    // (under 1 %, docs/sbt.md) plus the geometric nonlinearity (dz/L ~ 3e-5).
    let coil =
        "[filament]\nradius = \"0.22 um\"\npitch = \"2.4 um\"\nturns = 2\nfilament_radius = \"0.01 um\"\n";
    let text = format!(
        "{coil}[elasticity]\nbending_stiffness = \"1e-24 N m^2\"\ntheory = \"nonlinear\"\n[fluid]\n\
         viscosity = \"1e-3 Pa s\"\n[load]\nkind = \"axial-flow\"\nspeed = \"0.1 um/s\"\n\
         [hydrodynamics]\nmodel = \"keller-rubinow\"\ntolerance = 1e-6\n"
    );
    let r = run::solve(&case(&text)).unwrap().report;
    assert_eq!((r.theory, r.model.as_str()), ("nonlinear", "keller-rubinow"));
    assert!(r.keller_rubinow.is_some());
    let lin = r.linear.as_ref().unwrap().dz;
    let nl = r.extension.dz;
    assert!((nl / lin - 1.0).abs() < 1.5e-2, "{nl:e} vs {lin:e}");
    // The linear theory's own keller-rubinow solve gives that linear answer.
    let linear = run::solve(&case(&text.replace("theory = \"nonlinear\"\n", ""))).unwrap().report;
    assert!((linear.extension.dz / lin - 1.0).abs() < 1e-12, "{} vs {lin}", linear.extension.dz);
}
