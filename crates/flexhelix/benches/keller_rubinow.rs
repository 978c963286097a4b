//! Keller–Rubinow benchmarks (release): the Table I coils converged to 1e-6 and the resistance
//! matrix of a 20-turn helix converged to 1e-8, problem set-up included.

use criterion::{Criterion, criterion_group, criterion_main};
use flexhelix::Helix;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::{Ends, KrProblem, KrSolver};
use std::hint::black_box;

const MU: f64 = 1e-3;
const A: f64 = 0.01e-6;

fn shape(radius: f64, pitch: f64, turns: f64) -> Shape {
    Shape::Helix {
        helix: Helix::with_turns(radius, pitch, turns, A).unwrap(),
        discretisation: CurveDiscretisation::Tangent,
    }
}

/// Axial-flow force density: build, solver, one solve.
fn axial(shape: &Shape, ends: Ends, tolerance: f64) -> f64 {
    let p = KrProblem::builder(shape.clone(), A, MU).ends(ends).tolerance(tolerance).build().unwrap();
    let s = KrSolver::new(&p).unwrap();
    s.solve_rigid([0.0, 0.0, -1e-5], [0.0; 3], [0.0; 3]).unwrap().total_force()[2]
}

fn resistance(shape: &Shape, ends: Ends, tolerance: f64) -> f64 {
    let p = KrProblem::builder(shape.clone(), A, MU).ends(ends).tolerance(tolerance).build().unwrap();
    KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap()[5][5]
}

fn benches(c: &mut Criterion) {
    let close = shape(0.6e-6, 0.5e-6, 11.5);
    let open = shape(0.22e-6, 2.4e-6, 4.0);
    let long = shape(0.22e-6, 2.4e-6, 20.0);
    let mut g = c.benchmark_group("keller_rubinow");
    g.sample_size(10);
    for (name, ends) in [("caps", Ends::default_cap(A)), ("spheroid", Ends::Spheroid)] {
        g.bench_function(format!("close_coil_axial_1e-6_{name}"), |b| {
            b.iter(|| black_box(axial(&close, ends, 1e-6)))
        });
        g.bench_function(format!("open_coil_axial_1e-6_{name}"), |b| {
            b.iter(|| black_box(axial(&open, ends, 1e-6)))
        });
        g.bench_function(format!("close_coil_resistance_1e-6_{name}"), |b| {
            b.iter(|| black_box(resistance(&close, ends, 1e-6)))
        });
        g.bench_function(format!("open_coil_resistance_1e-6_{name}"), |b| {
            b.iter(|| black_box(resistance(&open, ends, 1e-6)))
        });
        g.bench_function(format!("helix_20_turns_resistance_1e-8_{name}"), |b| {
            b.iter(|| black_box(resistance(&long, ends, 1e-8)))
        });
    }
    g.finish();
}

criterion_group!(kr, benches);
criterion_main!(kr);
