//! The linear rod solve with resistive-force loads (the inner loop of every sweep).

use criterion::{Criterion, criterion_group, criterion_main};
use flexhelix::{Helix, LinearRod, LoadCase, Problem};
use std::hint::black_box;

/// The E. coli normal helix (R = 0.22 um, P = 2.4 um, 4 turns, a = 10 nm) rotating at 100 Hz.
fn normal() -> Problem {
    Problem::new(
        Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap(),
        LinearRod::isotropic(1e-22).unwrap(),
        LoadCase::Rotation { angular_velocity: 628.3 },
    )
    .with_viscosity(1e-3)
}

fn benches(c: &mut Criterion) {
    let p = normal();
    let loading = p.loading().unwrap();
    c.bench_function("rod/solve_rft_rotation", |b| {
        b.iter(|| black_box(p.rod.solve(&p.helix, black_box(&loading)).unwrap().dz()))
    });
    c.bench_function("problem/solve_rft_rotation", |b| {
        b.iter(|| black_box(black_box(&p).solve().unwrap().extension.f))
    });
    // The paper's close coil (cases/close-coil-axial-flow.toml): R = 0.6 um, P = 0.5 um,
    // 11.5 turns (L/R = 72), A = 1.4e-23 N m^2, 10 um/s.
    let close = Problem {
        helix: Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap(),
        rod: LinearRod::isotropic(1.4e-23).unwrap(),
        load: LoadCase::AxialFlow { speed: 1e-5 },
        ..p
    };
    c.bench_function("problem/solve_rft_axial_flow_close_coil", |b| {
        b.iter(|| black_box(black_box(&close).solve().unwrap().extension.f))
    });
    // A lab-constant load: its frame components turn along the rod.
    let weight = Problem {
        load: LoadCase::Weight { force_per_length: 1e-7, direction: [0.0, 0.0, 1.0] },
        viscosity: None,
        ..p
    };
    c.bench_function("problem/solve_weight", |b| {
        b.iter(|| black_box(black_box(&weight).solve().unwrap().extension.f))
    });
    // C != A (C/A = 2/3, Poisson ratio 1/2).
    let twist = Problem { rod: LinearRod::new(1e-22, 2.0 / 3.0 * 1e-22).unwrap(), ..p };
    c.bench_function("problem/solve_rft_rotation_c_ne_a", |b| {
        b.iter(|| black_box(black_box(&twist).solve().unwrap().extension.f))
    });
}

criterion_group! {
    name = group;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = benches
}
criterion_main!(group);
