//! Twirling and whirling (Wolgemuth, Powers & Goldstein, PRL 84, 1623 (2000)): a straight rod
//! whose clamp turns about its axis at Omega. Below a critical rate the twisted, twirling rod is
//! stable and a perturbation decays back to the axis; above it the perturbation grows and the
//! rod settles into steady whirling (crankshafting) at a finite distance from the axis.
//! Rates are given as Omega zeta_r L^2 / A; growth rates in units of 1/tau, tau = zeta_perp L^4/A.

use flexhelix::dynamics::{Drive, DynamicsBuilder, DynamicsProblem, Hydro, Initial, Snapshot};
use flexhelix::rod::nonlinear::Discretisation;
use flexhelix::{NonlinearRod, RestShape, Rft};

const A: f64 = 1e-24;
const L: f64 = 5e-6;
const ZP: f64 = 2e-3;
const RADIUS: f64 = 0.01e-6;

/// A rotational drag 0.05 zeta_perp L^2 (a fat rod): the motor rate near the critical one is then
/// about 200 / tau instead of 4e5 / tau for L/a = 500, so that steps below 1/Omega stay affordable.
fn zeta_r() -> f64 {
    0.05 * ZP * L * L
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
        .rotational_drag(zeta_r())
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
    let t0 = std::time::Instant::now();
    let traj = problem(rate, 0.6, 1e-3).run(|_| std::ops::ControlFlow::Continue(())).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let s = &traj.snapshots;
    let half: Vec<&Snapshot> = s.iter().filter(|p| p.t >= 0.3 * tau()).collect();
    let n = half.len() as f64;
    let mt = half.iter().map(|p| p.t).sum::<f64>() / n;
    let my = half.iter().map(|p| rho(p).ln()).sum::<f64>() / n;
    let num: f64 = half.iter().map(|p| (p.t - mt) * (rho(p).ln() - my)).sum();
    let den: f64 = half.iter().map(|p| (p.t - mt).powi(2)).sum();
    let g = num / den * tau();
    println!("rate {rate:.4}: growth {g:+.5} / tau, {} steps, {wall:.2} s", traj.statistics.steps);
    g
}

/// Below the critical rate the perturbed twirling rod returns to the axis, above it the
/// perturbation grows (and saturates at a finite distance: whirling). Measured (tolerance 1e-7,
/// perturbation 1e-3 L, zeta_r = 0.05 zeta_perp L^2): growth -7.2/tau at Omega zeta_r L^2/A = 6,
/// +15.0/tau at 12 (the tip then saturates at 0.66 L from the axis by t = 0.55 tau). Ignored in
/// the default run: the co-rotating frame needs steps below 1/Omega (about 4 minutes for both
/// rates); run with `--ignored`.
#[test]
#[ignore]
fn twirling_below_and_whirling_above_the_critical_rate() {
    let below = growth_rate(6.0);
    let above = growth_rate(12.0);
    assert!(below < -1.0, "growth {below} at rate 6");
    assert!(above > 1.0, "growth {above} at rate 12");
}
