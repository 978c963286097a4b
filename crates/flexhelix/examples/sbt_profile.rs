//! Times the structured SBT solve from problem to resistance matrix (for profiling).
use flexhelix::Helix;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::sbt::{Collocation, SbtProblem, SbtSolver};
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let a = 5e-9;
    let helix = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, a).unwrap();
    let p =
        SbtProblem::builder(Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent }, a, 1e-3)
            .segments(n)
            .collocation(Collocation::Point)
            .build()
            .unwrap();
    let t = std::time::Instant::now();
    let mut it = 0;
    for _ in 0..20 {
        let s = SbtSolver::structured(&p).unwrap();
        std::hint::black_box(s.resistance_matrix([0.0; 3]).unwrap());
        it = s.gmres_iterations();
    }
    eprintln!("{:?} per solve, {it} iterations", t.elapsed() / 20);
}
