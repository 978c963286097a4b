//! Nonlinear rod solves of the paper's close coil (R = 0.6 um, P = 0.5 um, 11.5 turns,
//! a = 0.01 um, A = C = 3.2e-24 N m^2, eta = 1e-3 Pa s) in axial flow at dz/L about 10 %.

use criterion::{Criterion, criterion_group, criterion_main};
use flexhelix::hydro::sbt::Collocation;
use flexhelix::rod::nonlinear::{
    ContinuationOptions, LoadSet, Motion, NonlinearRod, NonlocalLoad, RestShape, RftDrag, SbtDrag,
};
use flexhelix::{Helix, Rft, RftLambda};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

const A: f64 = 3.2e-24;
const ETA: f64 = 1e-3;

fn setup() -> (Helix, RestShape, NonlinearRod, Rft, f64) {
    let h = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(A, A).unwrap();
    let rft = Rft::slender(ETA, &h, RftLambda::Turn).unwrap();
    // Flow speed for dz/L = 10 % in linear theory.
    let loads = flow(rft);
    let dz1 = flexhelix::numerics::vec3::dot(
        [0.0, 0.0, 1.0],
        rod.linear_tip_displacement(&rest, &loads, 1.0).unwrap(),
    );
    (h, rest, rod, rft, 0.1 * h.length() / dz1)
}

fn flow(rft: Rft) -> LoadSet {
    LoadSet::new().with_local(RftDrag::new(rft, Motion::Flow { velocity: [0.0, 0.0, 1.0] }))
}

fn benches(c: &mut Criterion) {
    let (h, rest, rod, rft, speed) = setup();
    let loads = flow(rft);
    let sol = rod.solve(&rest, &loads, speed).unwrap();
    eprintln!(
        "close coil RFT: U = {speed:.4e} m/s, dz/L = {:.4} (linear 0.1), {:?}",
        sol.dz() / h.length(),
        sol.stats()
    );
    c.bench_function("nonlinear/close_coil_rft_axial_flow_solve", |b| {
        b.iter(|| black_box(rod.solve(&rest, black_box(&loads), speed).unwrap().dz()))
    });
    let opts = ContinuationOptions { steps: 100, max_step_growth: 1.0, ..Default::default() };
    let br = rod.continuation(&rest, &loads, speed, opts).unwrap();
    eprintln!("continuation: {} points, {} Newton iterations", br.points.len(), br.newton_iterations);
    let mut g = c.benchmark_group("nonlinear_continuation");
    g.sample_size(10);
    g.bench_function("close_coil_rft_axial_flow_continuation_100", |b| {
        b.iter(|| black_box(rod.continuation(&rest, black_box(&loads), speed, opts).unwrap().points.len()))
    });
    g.finish();
    // N = 300 segments (h = 14.6 a): the automatic N = 1094 takes minutes per solve (docs/nonlinear.md).
    // Everything SBT runs inside the closure, so that a filter leaving it out skips it.
    let mut g = c.benchmark_group("nonlinear_sbt");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("close_coil_sbt_axial_flow_solve", |b| {
        // The slender-body RFT stand-in, as a case file builds the load: the solver refits it to
        // the slender-body density at every fresh linearisation.
        let sbt = Arc::new(SbtDrag::new(&rest, ETA, Some(300), Collocation::Point, rft).unwrap());
        let sbt_loads = LoadSet::new()
            .with_nonlocal(NonlocalLoad { hydro: sbt, motion: Motion::Flow { velocity: [0.0, 0.0, 1.0] } });
        let sol = rod.solve(&rest, &sbt_loads, speed).unwrap();
        eprintln!("close coil SBT N = 300: dz/L = {:.5}, {:?}", sol.dz() / h.length(), sol.stats());
        b.iter(|| black_box(rod.solve(&rest, black_box(&sbt_loads), speed).unwrap().dz()))
    });
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
