//! Relaxation of a straight clamped-free rod in RFT from a small static deflection: the late
//! decay rate is the slowest beam mode's, lambda_1^4 A / (zeta_perp L^4); energy decreases
//! monotonically and dE/dt = -dissipation.

use flexhelix::dynamics::{DynamicsBuilder, Hydro, Initial, Method, Snapshot};
use flexhelix::rod::nonlinear::{DeadForce, LoadSet};
use flexhelix::{NonlinearRod, RestShape, Rft};

const LAMBDA1: f64 = 1.875_104_068_7;
const A: f64 = 1e-24;
const L: f64 = 5e-6;
const ZP: f64 = 2e-3;

fn straight_relaxation(method: Method, tol: f64, duration: f64, interval: f64) -> Vec<Snapshot> {
    let rod = NonlinearRod::new(A, 0.8 * A).unwrap();
    let rest = RestShape::straight(L, 0.01e-6).unwrap();
    // A uniform transverse load deflecting the tip by about 1e-3 L (linear regime: corrections of order 1e-6).
    let w = 1e-3 * L * 8.0 * A / L.powi(4);
    let loads = LoadSet::new().with_local(DeadForce::new([w, 0.0, 0.0]));
    let p = DynamicsBuilder::new(rod, rest, Hydro::Rft(Rft::new(ZP, 0.5 * ZP).unwrap()), duration)
        .viscosity(1e-3)
        .loads(loads, 1.0)
        .initial(Initial::Static)
        .method(method)
        .tolerance(tol)
        .output_interval(interval)
        .centreline_points(0)
        .build()
        .unwrap();
    let traj = p.run(|_| std::ops::ControlFlow::Continue(())).unwrap();
    println!("{method:?}: {:?}", traj.statistics);
    traj.snapshots
}

/// Least-squares slope of ln|x| against t over the snapshots with t in [t0, t1].
fn decay_rate(s: &[Snapshot], t0: f64, t1: f64) -> f64 {
    let pts: Vec<(f64, f64)> = s
        .iter()
        .filter(|p| p.t >= t0 && p.t <= t1)
        .map(|p| (p.t, p.tip_displacement[0].abs().ln()))
        .collect();
    let n = pts.len() as f64;
    let (mt, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    -num / den
}

#[test]
fn slowest_beam_mode_decay_rate() {
    let tau = ZP * L.powi(4) / A;
    let expected = LAMBDA1.powi(4) / tau;
    let s = straight_relaxation(Method::Bdf2, 1e-11, 0.3 * tau, 0.01 * tau);
    assert!(s[0].tip_displacement[0] > 0.9e-3 * L && s[0].tip_displacement[0] < 1.1e-3 * L);
    let rate = decay_rate(&s, 0.1 * tau, 0.3 * tau);
    let err = (rate - expected).abs() / expected;
    println!("decay rate {rate:.10e} 1/s, expected {expected:.10e}, relative error {err:.2e}");
    assert!(err < 1e-4, "decay rate error {err:e}");
}

#[test]
fn energy_decreases_and_its_rate_is_minus_the_dissipation() {
    let tau = ZP * L.powi(4) / A;
    for (method, bound) in [(Method::BackwardEuler, 1e-2), (Method::Bdf2, 1e-3)] {
        let s = straight_relaxation(method, 1e-9, 0.2 * tau, 0.002 * tau);
        let mut worst = 0.0f64;
        for w in s.windows(2) {
            assert!(
                w[1].elastic_energy <= w[0].elastic_energy,
                "{method:?}: energy increased at t = {}",
                w[1].t
            );
        }
        // Central difference of E against the mean dissipation at the midpoint (interior
        // outputs, second order in the output spacing).
        for w in s.windows(3).skip(5) {
            let de = (w[2].elastic_energy - w[0].elastic_energy) / (w[2].t - w[0].t);
            let d = w[1].dissipation_rate;
            worst = worst.max((de + d).abs() / d);
        }
        println!("{method:?}: max |dE/dt + D| / D = {worst:.2e}");
        assert!(worst < bound, "{method:?}: {worst:e}");
    }
}
