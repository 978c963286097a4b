//! SBT benchmarks at N = 250, 500, 1000, 2000 segments: the dense path (assembly of Q, its LU
//! factorisation, six solves) and the structured path (2N - 1 Toeplitz blocks, FFT-GMRES), each
//! from the problem to the 6 x 6 resistance matrix.
//!
//! Geometry: the close coil of Fig. 6 (R = 0.6 um, P = 0.5 um, 11.5 turns) with a = 5 nm, so
//! that N = 2000 (h = 4.4 a) lies inside the stable range. Short measurement times: the whole
//! bench runs in a few minutes on 2 cores.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use flexhelix::Helix;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::sbt::{Collocation, SbtProblem, SbtSolver, assemble_matrix};
use std::hint::black_box;
use std::time::Duration;

const SIZES: [usize; 4] = [250, 500, 1000, 2000];

fn problem(n: usize) -> SbtProblem {
    let a = 5e-9;
    let helix = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, a).expect("valid helix");
    SbtProblem::builder(Shape::Helix { helix, discretisation: CurveDiscretisation::Tangent }, a, 1e-3)
        .segments(n)
        .collocation(Collocation::Point)
        .build()
        .expect("N inside the stable range")
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("sbt_structured_resistance");
    g.sample_size(10).warm_up_time(Duration::from_millis(300));
    for n in SIZES {
        let p = problem(n);
        g.measurement_time(Duration::from_secs(2));
        g.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| {
                let s = SbtSolver::structured(p).expect("screw-symmetric helix");
                black_box(s.resistance_matrix([0.0; 3]).expect("finite"))
            })
        });
    }
    g.finish();
    if std::env::var_os("FLEXHELIX_BENCH_STRUCTURED_ONLY").is_some() {
        return;
    }

    let mut g = c.benchmark_group("sbt_assemble");
    g.sample_size(10).warm_up_time(Duration::from_millis(500));
    for n in SIZES {
        let p = problem(n);
        g.measurement_time(Duration::from_secs(if n >= 1000 { 8 } else { 3 }));
        g.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| {
                black_box(assemble_matrix(
                    p.centreline(),
                    p.filament_radius(),
                    p.viscosity(),
                    p.collocation(),
                    p.kernel(),
                ))
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("sbt_lu");
    g.sample_size(10).warm_up_time(Duration::from_millis(500));
    for n in SIZES {
        let p = problem(n);
        let q =
            assemble_matrix(p.centreline(), p.filament_radius(), p.viscosity(), p.collocation(), p.kernel());
        g.measurement_time(Duration::from_secs(if n >= 1000 { 20 } else { 3 }));
        g.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter_batched(
                || q.clone(),
                |q| black_box(SbtSolver::from_matrix(p, q).expect("regular Q")),
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();

    let mut g = c.benchmark_group("sbt_resistance_6rhs");
    g.sample_size(10).warm_up_time(Duration::from_millis(300));
    for n in SIZES {
        let p = problem(n);
        let s = SbtSolver::dense(&p).expect("regular Q");
        g.measurement_time(Duration::from_secs(2));
        g.bench_with_input(BenchmarkId::from_parameter(n), &s, |b, s| {
            b.iter(|| black_box(s.resistance_matrix([0.0; 3]).expect("finite")))
        });
    }
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
