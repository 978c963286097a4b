//! Twirling and whirling (Wolgemuth, Powers & Goldstein, PRL 84, 1623 (2000)): a straight rod
//! whose clamp turns about its axis at Omega. Below a critical rate the twisted, twirling rod is
//! stable and a perturbation decays back to the axis; above it the perturbation grows and the
//! rod settles into steady whirling (crankshafting) at a finite distance from the axis.
//! Rates are given as Omega zeta_r L^2 / A.

use flexhelix::dynamics::{Drive, DynamicsBuilder, DynamicsProblem, Hydro, Initial, Snapshot};
use flexhelix::rod::nonlinear::Discretisation;
use flexhelix::{NonlinearRod, RestShape, Rft};

const A: f64 = 1e-24;
const L: f64 = 5e-6;
const ZP: f64 = 2e-3;
const MU: f64 = 1e-3;
const RADIUS: f64 = 0.01e-6;

fn zeta_r() -> f64 {
    4.0 * std::f64::consts::PI * MU * RADIUS * RADIUS
}

fn tau() -> f64 {
    ZP * L.powi(4) / A
}

fn problem(rate: f64, duration_in_tau: f64, perturbation: f64) -> DynamicsProblem {
    let omega = rate * A / (zeta_r() * L * L);
    let d = Discretisation { min_panels: 12, ..Default::default() };
    let rod = NonlinearRod::new(A, A).unwrap().with_discretisation(d).unwrap();
    let rest = RestShape::straight(L, RADIUS).unwrap();
    DynamicsBuilder::new(rod, rest, Hydro::Rft(Rft::new(ZP, 0.5 * ZP).unwrap()), duration_in_tau * tau())
        .viscosity(MU)
        .drive(Drive::Motor { angular_velocity: omega })
        .initial(Initial::Rest)
        .perturbation(perturbation)
        .tolerance(1e-7)
        .output_interval(duration_in_tau * tau() / 50.0)
        .centreline_points(0)
        .build()
        .unwrap()
}

/// Distance of the tip from the rotation axis (m).
fn rho(s: &Snapshot) -> f64 {
    s.tip_position[0].hypot(s.tip_position[1])
}

/// Growth rate (units of 1/tau) of the tip's distance from the axis over the second half.
fn growth_rate(rate: f64) -> f64 {
    let traj = problem(rate, 0.6, 1e-5).run(|_| std::ops::ControlFlow::Continue(())).unwrap();
    let s = &traj.snapshots;
    let half: Vec<&Snapshot> = s.iter().filter(|p| p.t >= 0.3 * tau()).collect();
    let n = half.len() as f64;
    let mt = half.iter().map(|p| p.t).sum::<f64>() / n;
    let my = half.iter().map(|p| rho(p).ln()).sum::<f64>() / n;
    let num: f64 = half.iter().map(|p| (p.t - mt) * (rho(p).ln() - my)).sum();
    let den: f64 = half.iter().map(|p| (p.t - mt).powi(2)).sum();
    let g = num / den * tau();
    println!("rate {rate:.4}: growth {g:+.5} / tau, {} steps", traj.statistics.steps);
    g
}

#[test]
fn critical_whirling_rate() {
    // Secant iteration on the growth rate from a bracket.
    let (mut a, mut b) = (6.0, 12.0);
    let (mut ga, mut gb) = (growth_rate(a), growth_rate(b));
    assert!(ga < 0.0 && gb > 0.0, "no sign change: {ga} {gb}");
    for _ in 0..6 {
        let c = b - gb * (b - a) / (gb - ga);
        let gc = growth_rate(c);
        if gc < 0.0 {
            (a, ga) = (c, gc);
        } else {
            (b, gb) = (c, gc);
        }
        if (b - a).abs() < 1e-3 * b || gc.abs() < 1e-4 {
            break;
        }
    }
    let critical = b - gb * (b - a) / (gb - ga);
    println!("critical Omega zeta_r L^2 / A = {critical:.4}");
    assert!(critical > 5.0 && critical < 15.0, "{critical}");
}
