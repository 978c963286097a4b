//! Table I with converged Keller–Rubinow force densities loading the linear rod: dz_KR / dz_RFT
//! for the open and close coils, axial flow and rotation, with the end-treatment sensitivity.

use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::*;
use flexhelix::{Helix, LinearRod, LoadCase, Model, Problem, RftLambda};

const MU: f64 = 1e-3;
const A: f64 = 0.01e-6;

/// dz_KR / dz_RFT (f always normalised with the RFT zeta_par of lambda = turn).
fn ratio(h: Helix, load: LoadCase, ends: Ends, tolerance: f64) -> f64 {
    ratio_with(h, load, ends, tolerance, 4096)
}

fn ratio_with(h: Helix, load: LoadCase, ends: Ends, tolerance: f64, segments: usize) -> f64 {
    let rft = Problem {
        helix: h,
        rod: LinearRod::isotropic(1e-22).unwrap(),
        viscosity: Some(MU),
        load,
        model: Model::Rft,
        rft_lambda: RftLambda::Turn,
    };
    let shape = Shape::Helix { helix: h, discretisation: CurveDiscretisation::Tangent };
    let p = KrProblem::builder(shape, A, MU).ends(ends).tolerance(tolerance).build().unwrap();
    let solver = KrSolver::new(&p).unwrap();
    // Filament velocity relative to the fluid at infinity.
    let (u, omega) = match load {
        LoadCase::AxialFlow { speed } => ([0.0, 0.0, -speed], [0.0; 3]),
        LoadCase::Rotation { angular_velocity } => ([0.0; 3], [0.0, 0.0, angular_velocity]),
        _ => unreachable!(),
    };
    let sol = solver.solve_rigid(u, omega, [0.0; 3]).unwrap();
    let kr = rft.solve_with(Some(sol.as_piecewise(segments))).unwrap();
    kr.extension.f / rft.solve().unwrap().extension.f
}

#[test]
fn table_one_converged_with_end_sensitivity() {
    let open = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, A).unwrap();
    let close = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, A).unwrap();
    let axial = LoadCase::AxialFlow { speed: 1e-5 };
    let rot = LoadCase::Rotation { angular_velocity: 628.3 };
    // Printed Table I, and the paper's method here (docs/sbt.md, lambda = turn, point collocation).
    let cases = [
        ("open axial", open, axial, 0.7869, 0.7676),
        ("open rotational", open, rot, 0.9917, 0.9893),
        ("close axial", close, axial, 0.2362, 0.2333),
        ("close rotational", close, rot, 0.3742, 0.3836),
    ];
    for (name, h, load, printed, sbt) in cases {
        let ends = [
            Ends::Cap { length: 5.0 * A },
            Ends::Cap { length: 10.0 * A },
            Ends::Cap { length: 20.0 * A },
            Ends::Spheroid,
        ];
        let r: Vec<f64> = ends.iter().map(|&e| ratio(h, load, e, 1e-6)).collect();
        // The resolution is converged: a tighter tolerance moves the default-cap ratio by < 1e-5.
        let tight = ratio(h, load, ends[0], 1e-8);
        let tight_spheroid = ratio(h, load, ends[3], 1e-8);
        let coarse_segments = ratio_with(h, load, ends[0], 1e-6, 2048);
        println!(
            "{name}: caps 5a {:.5} 10a {:.5} 20a {:.5} spheroid {:.5} | tol 1e-8: caps {:.6} spheroid {:.7} | 2048 segments {:.6} | printed {printed} sbt {sbt}",
            r[0], r[1], r[2], r[3], tight, tight_spheroid, coarse_segments
        );
        // Spheroidal ends converge spectrally; caps only to the cap model's spread (docs/sbt.md).
        assert!((tight_spheroid / r[3] - 1.0).abs() < 1e-6, "{name}: {tight_spheroid} vs {}", r[3]);
        assert!((tight / r[0] - 1.0).abs() < 5e-4, "{name}: {tight} vs {}", r[0]);
        assert!((coarse_segments / r[0] - 1.0).abs() < 1e-5, "{name}: {coarse_segments} vs {}", r[0]);
        // Within the paper's method's spread (a few %) of it and of the printed value.
        assert!((r[0] / sbt - 1.0).abs() < 0.03, "{name}: {} vs sbt {sbt}", r[0]);
        assert!((r[0] / printed - 1.0).abs() < 0.05, "{name}: {} vs printed {printed}", r[0]);
        // Cap length matters at the 1 % level at most; the spheroid is a thinner body.
        let (lo, hi) = r[..3].iter().fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!((hi - lo) / lo < 0.01, "{name}: {r:?}");
    }
}
