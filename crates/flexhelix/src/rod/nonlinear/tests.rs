//! Unit tests of the assembled solver (the integration tests are tests/nonlinear_*.rs).

use super::*;
use crate::geometry::Helix;

#[test]
fn zero_load_gives_the_rest_state() {
    let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    let sol = rod.solve(&rest, &LoadSet::new(), 0.0).unwrap();
    assert!(sol.dz().abs() < 1e-20);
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
        .solve(&h, &Loading::new().with_end_load(LinEnd { force: f, line_of_action: LinLoa::Tip, moment: [0.0; 3] }))
        .unwrap();
    let t0 = std::time::Instant::now();
    let sol = rod.solve(&rest, &loads, 1.0).unwrap();
    eprintln!("solve {:?} stats {:?}", t0.elapsed(), sol.stats());
    let own = rod.linear_tip_displacement(&rest, &loads, 1.0).unwrap();
    eprintln!("dz nl {:e} lin {:e} own-lin {:e}", sol.dz(), lin.dz(), own[2]);
    assert!((own[2] / lin.dz() - 1.0).abs() < 1e-9);
    for lam in [0.5, 0.25, 0.125] {
        let s2 = rod.solve(&rest, &loads, lam).unwrap();
        eprintln!("lam {lam} ratio-1 {:e} tip {:?} lin {:?}", s2.dz() / (lam * lin.dz()) - 1.0, s2.tip_summary().displacement, lin.tip().displacement);
    }
    assert!((sol.dz() / lin.dz() - 1.0).abs() < 1e-3);
}
