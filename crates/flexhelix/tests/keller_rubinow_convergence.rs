//! Keller–Rubinow: spectral convergence, reciprocity, structured against dense, and the paper's
//! slender-body method within its own spread.

use flexhelix::Helix;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::*;
use flexhelix::hydro::sbt::{SbtProblem, SbtSolver};

const MU: f64 = 1e-3;
const A: f64 = 0.01e-6;

fn open_coil(pitch: f64) -> Shape {
    Shape::Helix {
        helix: Helix::with_turns(0.22e-6, pitch, 4.0, A).unwrap(),
        discretisation: CurveDiscretisation::Tangent,
    }
}

fn resistance(shape: &Shape, ends: Ends, panels: usize, order: usize) -> [[f64; 6]; 6] {
    let p = KrProblem::builder(shape.clone(), A, MU).ends(ends).panels(panels).order(order).build().unwrap();
    KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap()
}

#[test]
fn spectral_convergence_in_order_and_panels() {
    // Open coil with spheroidal ends, against 16 panels of order 14. Measured (normalised max
    // entry error): 8 panels, q = 6, 8, 10, 12: 5.5e-6, 1.7e-7, 3.4e-9, 4.3e-11;
    // q = 10, panels 4, 6, 8, 12: 1.3e-6, 1.7e-8, 3.4e-9, 2.9e-12.
    let shape = open_coil(2.4e-6);
    let reference = resistance(&shape, Ends::Spheroid, 16, 14);
    let by_order: Vec<f64> = [6, 8, 10, 12]
        .iter()
        .map(|&q| normalised_difference(&resistance(&shape, Ends::Spheroid, 8, q), &reference))
        .collect();
    for w in by_order.windows(2) {
        assert!(w[1] < w[0] / 15.0, "order: {by_order:?}");
    }
    assert!(by_order[3] < 1e-10, "{by_order:?}");
    let by_panels: Vec<f64> = [4, 8, 12]
        .iter()
        .map(|&n| normalised_difference(&resistance(&shape, Ends::Spheroid, n, 10), &reference))
        .collect();
    for w in by_panels.windows(2) {
        assert!(w[1] < w[0] / 20.0, "panels: {by_panels:?}");
    }
}

#[test]
fn automatic_resolution_meets_its_tolerance_for_spheroidal_ends() {
    for pitch in [2.4e-6, -2.4e-6, 0.9e-6] {
        let shape = open_coil(pitch);
        for tol in [1e-6, 1e-8] {
            let p =
                KrProblem::builder(shape.clone(), A, MU).ends(Ends::Spheroid).tolerance(tol).build().unwrap();
            assert!(p.resolution().automatic);
            let r = KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap();
            let refined = p.refined().unwrap();
            let rr = KrSolver::new(&refined).unwrap().resistance_matrix([0.0; 3]).unwrap();
            let err = normalised_difference(&r, &rr);
            assert!(err < tol, "pitch {pitch} tol {tol}: {err:e} {:?}", p.resolution());
        }
    }
}

fn asymmetry(r: &[[f64; 6]; 6]) -> f64 {
    // Normalised as in normalised_difference.
    let mut t = *r;
    for i in 0..6 {
        for j in 0..6 {
            t[i][j] = r[j][i];
        }
    }
    normalised_difference(r, &t)
}

#[test]
fn resistance_matrix_is_symmetric() {
    // Reciprocity. Measured: spheroidal ends 8.7e-15 (converged), caps 1.5e-6 (the spread of
    // the cap model, docs/sbt.md), ring 1.7e-16.
    let shape = open_coil(2.4e-6);
    let r = resistance(&shape, Ends::Spheroid, 12, 12);
    println!("asymmetry: spheroid {:e}", asymmetry(&r));
    assert!(asymmetry(&r) < 1e-11, "{:e}", asymmetry(&r));
    let r = resistance(&shape, Ends::default_cap(A), 12, 10);
    println!("asymmetry: caps {:e}", asymmetry(&r));
    assert!(asymmetry(&r) < 1e-4, "{:e}", asymmetry(&r));
    let ring = Shape::Ring { radius: 1e-6, discretisation: CurveDiscretisation::Tangent };
    let r = resistance(&ring, Ends::Spheroid, 8, 10);
    println!("asymmetry: ring {:e}", asymmetry(&r));
    assert!(asymmetry(&r) < 1e-13, "{:e}", asymmetry(&r));
}

#[test]
fn structured_solver_matches_dense() {
    let shapes = [
        (open_coil(2.4e-6), Ends::Spheroid),
        (open_coil(-2.4e-6), Ends::default_cap(A)),
        (open_coil(0.9e-6), Ends::Cap { length: 10.0 * A }),
        (Shape::Straight { length: 5e-6 }, Ends::default_cap(A)),
        (Shape::Straight { length: 5e-6 }, Ends::Spheroid),
        (Shape::Ring { radius: 1e-6, discretisation: CurveDiscretisation::Tangent }, Ends::Spheroid),
    ];
    for (shape, ends) in shapes {
        let p = KrProblem::builder(shape.clone(), A, MU).ends(ends).panels(8).order(8).build().unwrap();
        let s = KrSolver::structured(&p).unwrap();
        let d = KrSolver::dense(&p).unwrap();
        assert_eq!((s.method(), d.method()), (KrMethod::Structured, KrMethod::Dense));
        let (rs, rd) = (s.resistance_matrix([0.0; 3]).unwrap(), d.resistance_matrix([0.0; 3]).unwrap());
        let diff = normalised_difference(&rs, &rd);
        assert!(diff < 1e-10, "{shape:?} {ends:?}: {diff:e}");
        assert!(!s.fell_back_to_dense());
        // Force densities of one motion agree node by node.
        let (ks, kd) = (
            s.solve_rigid([1e-6, 0.0, 2e-6], [0.0, 0.0, 10.0], [0.0; 3]).unwrap(),
            d.solve_rigid([1e-6, 0.0, 2e-6], [0.0, 0.0, 10.0], [0.0; 3]).unwrap(),
        );
        let big = kd.force_density().iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        let worst = ks
            .force_density()
            .iter()
            .flatten()
            .zip(kd.force_density().iter().flatten())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(worst < 1e-9 * big, "{shape:?}: {worst:e} of {big:e}");
    }
}

#[test]
fn paper_method_agrees_within_its_spread() {
    // docs/sbt.md: the paper's method moves by a few % with N and with the collocation rule
    // (reciprocity error ~ a/R, 4.5 % for the open coil). Compare totals: axial drag and
    // rotation torque of the open and close coils.
    for helix in [
        Helix::with_turns(0.22e-6, 2.4e-6, 4.0, A).unwrap(),
        Helix::with_turns(0.6e-6, 0.5e-6, 11.5, A).unwrap(),
    ] {
        let shape = Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent };
        let kr = KrProblem::builder(shape.clone(), A, MU).tolerance(1e-6).build().unwrap();
        let kr = KrSolver::new(&kr).unwrap().resistance_matrix([0.0; 3]).unwrap();
        let sbt = SbtProblem::builder(shape, A, MU).build().unwrap();
        let sbt = SbtSolver::new(&sbt).unwrap().resistance_matrix([0.0; 3]).unwrap();
        for (i, j) in [(2, 2), (5, 5), (2, 5)] {
            let rel = kr[i][j] / sbt[i][j] - 1.0;
            assert!(rel.abs() < 0.05, "R{i}{j}: KR {:e} SBT {:e} ({rel:+.4})", kr[i][j], sbt[i][j]);
            println!("R{i}{j}: KR {:e} SBT {:e} ({rel:+.4})", kr[i][j], sbt[i][j]);
        }
    }
}
