//! The close coil of the speed targets (issue 11): the fast paths against the reference
//! discretisation and the full-Newton solver.

use flexhelix::numerics::vec3::{norm, sub};
use flexhelix::rod::nonlinear::{Discretisation, LoadSet, Motion, NonlinearRod, RestShape, RftDrag};
use flexhelix::{Helix, Rft, RftLambda};
use std::time::Instant;

const A: f64 = 3.2e-24;
const ETA: f64 = 1e-3;

fn setup() -> (Helix, RestShape, LoadSet, f64) {
    let h = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rft = Rft::slender(ETA, &h, RftLambda::Turn).unwrap();
    let loads = LoadSet::new().with_local(RftDrag::new(rft, Motion::Flow { velocity: [0.0, 0.0, 1.0] }));
    let rod = NonlinearRod::new(A, A).unwrap();
    let dz1 = rod.linear_tip_displacement(&rest, &loads, 1.0).unwrap()[2];
    (h, rest, loads, 0.1 * h.length() / dz1)
}

/// Tip error against max_turning (measurement; run with --ignored --nocapture in release).
#[test]
#[ignore]
fn measure_error_vs_max_turning() {
    let (h, rest, loads, speed) = setup();
    let reference = NonlinearRod::new(A, A)
        .unwrap()
        .with_discretisation(Discretisation::fixed(800, 6))
        .unwrap()
        .solve(&rest, &loads, speed)
        .unwrap();
    let tip_ref = reference.tip_summary().position;
    let dz = reference.dz();
    eprintln!("reference dz/L = {:.6}", dz / h.length());
    for (stages, mt) in
        [4, 5, 6].into_iter().flat_map(|s| [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0].map(|m| (s, m)))
    {
        let d = Discretisation { max_turning: mt, stages, ..Default::default() };
        let rod = NonlinearRod::new(A, A).unwrap().with_discretisation(d).unwrap();
        let t = Instant::now();
        let sol = rod.solve(&rest, &loads, speed).unwrap();
        let el = t.elapsed();
        let e = norm(sub(sol.tip_summary().position, tip_ref));
        eprintln!(
            "stages {stages} max_turning {mt}: tip error {:.2e} of dz, {:?}, {:.1} ms, {:?}",
            e / dz,
            sol.stats(),
            el.as_secs_f64() * 1e3,
            sol.warnings()
        );
    }
    for panels in [60, 80, 100, 120, 150, 200, 250] {
        let rod =
            NonlinearRod::new(A, A).unwrap().with_discretisation(Discretisation::fixed(panels, 6)).unwrap();
        let sol = rod.solve(&rest, &loads, speed).unwrap();
        let e = norm(sub(sol.tip_summary().position, tip_ref));
        eprintln!("panels {panels}: tip error {:.2e} of dz, turning {:.3}", e / dz, sol.stats().turning);
    }
}

/// Timings of the bench cases (measurement; release, --ignored --nocapture).
#[test]
#[ignore]
fn measure_timings() {
    use flexhelix::hydro::sbt::Collocation;
    use flexhelix::rod::nonlinear::{ContinuationOptions, NonlocalLoad, SbtDrag};
    use std::sync::Arc;
    let (h, rest, loads, speed) = setup();
    let rod = NonlinearRod::new(A, A).unwrap();
    for _ in 0..5 {
        let t = Instant::now();
        let sol = rod.solve(&rest, &loads, speed).unwrap();
        eprintln!("solve {:.1} ms {:?}", t.elapsed().as_secs_f64() * 1e3, sol.stats());
    }
    let opts = ContinuationOptions { steps: 100, max_step_growth: 1.0, ..Default::default() };
    let t = Instant::now();
    let br = rod.continuation(&rest, &loads, speed, opts).unwrap();
    eprintln!(
        "continuation {:.1} ms: {} points, {} iterations, last dz/L {:.6}",
        t.elapsed().as_secs_f64() * 1e3,
        br.points.len(),
        br.newton_iterations,
        br.last.dz() / h.length()
    );
    let n: usize = std::env::var("NL_SBT_N").ok().and_then(|v| v.parse().ok()).unwrap_or(300);
    let motion = Motion::Flow { velocity: [0.0, 0.0, 1.0] };
    let t = Instant::now();
    // The slender-body RFT stand-in, as a case file builds it (the solver refits it).
    let slender = Rft::slender(ETA, &h, RftLambda::Turn).unwrap();
    let sbt = Arc::new(SbtDrag::new(&rest, ETA, Some(n), Collocation::Point, slender).unwrap());
    let _ = motion;
    eprintln!("sbt setup {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let sbt_loads = LoadSet::new()
        .with_nonlocal(NonlocalLoad { hydro: sbt, motion: Motion::Flow { velocity: [0.0, 0.0, 1.0] } });
    let t = Instant::now();
    let sol = rod.solve(&rest, &sbt_loads, speed).unwrap();
    eprintln!(
        "sbt N = {n}: {:.1} ms, dz/L {:.8}, {:?}",
        t.elapsed().as_secs_f64() * 1e3,
        sol.dz() / h.length(),
        sol.stats()
    );
}

/// The fast default path (h nu <= 1.5, chord Newton, mesh chosen from the predictor) against
/// the reference discretisation (400 panels, h nu = 0.29): tip within 1e-8 of dz.
#[test]
fn close_coil_default_matches_the_reference() {
    let (_, rest, loads, speed) = setup();
    let reference = NonlinearRod::new(A, A)
        .unwrap()
        .with_discretisation(Discretisation::fixed(400, 6))
        .unwrap()
        .solve(&rest, &loads, speed)
        .unwrap();
    let sol = NonlinearRod::new(A, A).unwrap().solve(&rest, &loads, speed).unwrap();
    let e = norm(sub(sol.tip_summary().position, reference.tip_summary().position));
    assert!(e < 1e-8 * reference.dz(), "tip error {:e} of dz", e / reference.dz());
    assert!(sol.warnings().is_empty(), "{:?}", sol.warnings());
}

/// SBT on the deformed close coil converges from the slender-body RFT stand-in (as a case file
/// builds the load; it diverged before the solver refitted the stand-in) to the same discrete
/// solution as from the stand-in fitted to the undeformed shape.
#[test]
fn close_coil_sbt_converges_from_either_stand_in() {
    use flexhelix::hydro::sbt::Collocation;
    use flexhelix::rod::nonlinear::{NonlocalLoad, SbtDrag};
    use std::sync::Arc;
    let (h, rest, _, speed) = setup();
    let rod = NonlinearRod::new(A, A).unwrap();
    let motion = Motion::Flow { velocity: [0.0, 0.0, 1.0] };
    let n = 150;
    let solve = |stand_in: Rft| {
        let sbt = Arc::new(SbtDrag::new(&rest, ETA, Some(n), Collocation::Point, stand_in).unwrap());
        rod.solve(&rest, &LoadSet::new().with_nonlocal(NonlocalLoad { hydro: sbt, motion }), speed).unwrap()
    };
    let slender = solve(Rft::slender(ETA, &h, RftLambda::Turn).unwrap());
    let fitted = solve(SbtDrag::fitted_surrogate(&rest, ETA, n, motion).unwrap());
    let dz = fitted.dz();
    assert!(dz > 0.01 * h.length(), "a large deformation: dz/L = {}", dz / h.length());
    let e = norm(sub(slender.tip_summary().position, fitted.tip_summary().position));
    assert!(e < 1e-8 * dz, "tip {:e} of dz apart", e / dz);
    eprintln!("sbt N = {n}: {:?} / {:?}", slender.stats(), fitted.stats());
}
