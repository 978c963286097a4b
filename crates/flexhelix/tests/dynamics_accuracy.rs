//! Order of accuracy of the time integrators (halving dt) and the same answer far beyond the
//! explicit limit zeta ds^4 / A: a straight clamped-free rod relaxing from a static deflection
//! (dz/L = -2.5e-3, tip deflection 0.07 L: nonlinear), RFT.

use flexhelix::dynamics::{DynamicsBuilder, DynamicsProblem, Hydro, Initial, Method, Statistics, Stepping};
use flexhelix::numerics::vec3::{norm, sub};
use flexhelix::rod::nonlinear::{DeadForce, LoadSet};
use flexhelix::{NonlinearRod, RestShape, Rft};

const A: f64 = 1e-24;
const L: f64 = 5e-6;
const ZP: f64 = 2e-3;

fn problem(method: Method, time_step: f64, duration: f64) -> DynamicsProblem {
    let rod = NonlinearRod::new(A, 0.8 * A).unwrap();
    let rest = RestShape::straight(L, 0.01e-6).unwrap();
    let w = 0.07 * L * 8.0 * A / L.powi(4);
    let loads = LoadSet::new().with_local(DeadForce::new([w, 0.0, 0.3 * w]));
    DynamicsBuilder::new(rod, rest, Hydro::Rft(Rft::new(ZP, 0.5 * ZP).unwrap()), duration)
        .viscosity(1e-3)
        .loads(loads, 1.0)
        .initial(Initial::Static)
        .method(method)
        .stepping(Stepping::Fixed { time_step })
        .output_interval(duration)
        .centreline_points(0)
        .build()
        .unwrap()
}

fn tip_at_end(p: &DynamicsProblem) -> ([f64; 3], Statistics) {
    let traj = p.run(|_| std::ops::ControlFlow::Continue(())).unwrap();
    (traj.snapshots.last().unwrap().tip_position, traj.statistics)
}

fn tau() -> f64 {
    ZP * L.powi(4) / A
}

#[test]
fn orders_of_accuracy_when_halving_the_step() {
    let t_end = 0.05 * tau();
    let (r_ref, _) = tip_at_end(&problem(Method::Bdf2, t_end / 4096.0, t_end));
    for (method, expect) in [(Method::BackwardEuler, 1.0), (Method::Bdf2, 2.0)] {
        let mut errors = Vec::new();
        for n in [16usize, 32, 64, 128] {
            let (r, _) = tip_at_end(&problem(method, t_end / n as f64, t_end));
            errors.push(norm(sub(r, r_ref)) / L);
        }
        let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("{method:?}: errors / L at dt = T/16 .. T/128: {errors:?}, orders {orders:.3?}");
        let last = *orders.last().unwrap();
        assert!((last - expect).abs() < 0.15, "{method:?}: order {last}");
    }
}

#[test]
fn same_answer_at_a_hundred_times_the_explicit_limit() {
    let probe = problem(Method::Bdf2, 1.0, 1.0).simulate().unwrap();
    let limit = probe.statistics().explicit_limit;
    let dt = 100.0 * limit;
    let duration = 300.0 * dt;
    let (r_ref, _) = tip_at_end(&problem(Method::Bdf2, dt / 32.0, duration));
    let rest_tip = [0.0, 0.0, L];
    for method in [Method::BackwardEuler, Method::Bdf2] {
        let (r, s) = tip_at_end(&problem(method, dt, duration));
        let err = norm(sub(r, r_ref)) / norm(sub(r_ref, rest_tip));
        println!(
            "{method:?}: dt = {dt:.3e} s = 100 x explicit limit {limit:.3e} s ({} steps over {duration:.3e} s = \
             {:.3} bending times): tip error / displacement {err:.2e}",
            s.steps,
            duration / tau()
        );
        assert!(err < 1e-2, "{method:?}: {err:e}");
    }
}
