//! Dynamics: a 4-turn helix (R = 0.2 um, P = 2.3 um, a = 0.01 um, A = C = 3.5e-24 N m^2,
//! eta = 1e-3 Pa s, RFT of Eqs. 10-11) released from its static shape in axial flow at
//! dz/L about 5 %: 1 s of relaxation at tolerance 1e-6 (BDF2), against the explicit limit.

use criterion::{Criterion, criterion_group, criterion_main};
use flexhelix::dynamics::{Drive, DynamicsBuilder, DynamicsProblem, Hydro, Initial};
use flexhelix::rod::nonlinear::{LoadSet, Motion, RftDrag};
use flexhelix::{Helix, NonlinearRod, RestShape, Rft, RftLambda};
use std::hint::black_box;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

const A: f64 = 3.5e-24;
const ETA: f64 = 1e-3;

fn problem() -> DynamicsProblem {
    let h = Helix::with_turns(0.2e-6, 2.3e-6, 4.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(h);
    let rod = NonlinearRod::new(A, A).unwrap();
    let rft = Rft::slender(ETA, &h, RftLambda::Turn).unwrap();
    // Flow speed for dz/L = 5 % in linear theory.
    let unit = LoadSet::new().with_local(RftDrag::new(rft, Motion::Flow { velocity: [0.0, 0.0, 1.0] }));
    let dz1 = rod.linear_tip_displacement(&rest, &unit, 1.0).unwrap()[2];
    let speed = 0.05 * h.length() / dz1;
    DynamicsBuilder::new(rod, rest, Hydro::Rft(rft), 1.0)
        .viscosity(ETA)
        .drive(Drive::Flow { velocity: [0.0, 0.0, speed] })
        .initial(Initial::Static)
        .tolerance(1e-6)
        .output_interval(0.1)
        .centreline_points(0)
        .build()
        .unwrap()
}

fn benches(c: &mut Criterion) {
    let p = problem();
    let t0 = Instant::now();
    let traj = p.run(|_| ControlFlow::Continue(())).unwrap();
    let wall = t0.elapsed();
    let st = traj.statistics;
    let (first, last) = (&traj.snapshots[0], traj.snapshots.last().unwrap());
    eprintln!(
        "4-turn helix relaxation, 1 s: dz/L {:.4} -> {:.3e}, E {:.3e} -> {:.3e} J, bending time {:.3e} s; \
         {} steps ({} rejected, {} Newton iterations, {} factorisations), steps {:.3e} .. {:.3e} s; explicit limit {:.3e} s \
         ({:.3e} explicit steps); wall {:.3} s",
        first.dz / p.rest().length(),
        last.dz / p.rest().length(),
        first.elastic_energy,
        last.elastic_energy,
        p.bending_time(),
        st.steps,
        st.rejected,
        st.newton_iterations,
        st.factorisations,
        st.smallest_step,
        st.largest_step,
        st.explicit_limit,
        st.explicit_steps(1.0),
        wall.as_secs_f64()
    );
    let mut g = c.benchmark_group("dynamics");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("helix_4_turns_rft_relaxation_1s_tol_1e-6", |b| {
        b.iter(|| black_box(p.run(|_| ControlFlow::Continue(())).unwrap().statistics.steps))
    });
    g.finish();
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
