//! Long-time limits: a helix in axial flow switched on at t = 0, and a helix driven by a
//! rotating clamp (in the co-rotating frame), settle on the static nonlinear solution of the
//! same case (the rotation case with the spin drag of the rigid rotation added).

use flexhelix::dynamics::{Drive, DynamicsBuilder, DynamicsProblem, Hydro, Initial};
use flexhelix::numerics::vec3::{norm, sub};
use flexhelix::{Helix, NonlinearRod, RestShape, Rft};

fn helix_problem(drive: Drive, duration_in_tau: f64) -> DynamicsProblem {
    let helix = Helix::with_turns(0.2e-6, 2.0e-6, 2.0, 0.01e-6).unwrap();
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    let rft = Rft::new(2e-3, 1e-3).unwrap();
    let probe = DynamicsBuilder::new(rod, RestShape::helix(helix), Hydro::Rft(rft), 1.0)
        .viscosity(1e-3)
        .build()
        .unwrap();
    let tau = probe.bending_time();
    DynamicsBuilder::new(rod, RestShape::helix(helix), Hydro::Rft(rft), duration_in_tau * tau)
        .viscosity(1e-3)
        .drive(drive)
        .initial(Initial::Rest)
        // The steady state is a fixed point of the stepping: it is reached to the Newton
        // tolerance whatever the error tolerance of the transient.
        .tolerance(1e-4)
        .output_interval(duration_in_tau * tau / 4.0)
        .build()
        .unwrap()
}

/// Runs to the end; returns the tip in the frame of the computation and the static tip.
fn limit(p: &DynamicsProblem) -> (f64, f64) {
    let mut sim = p.simulate().unwrap();
    let mut last = None;
    for s in &mut sim {
        last = Some(s.unwrap());
    }
    let last = last.unwrap();
    let tip = sim.tip_in_clamp_frame();
    let (loads, lambda) = p.static_loads();
    let sol = p.rod().solve(p.rest(), &loads, lambda).unwrap();
    let st = sol.tip_summary();
    let disp = norm(st.displacement);
    let err = norm(sub(tip, st.position)) / disp;
    println!(
        "t = {:.3e} s, static |dr_tip|/L = {:.3e}, dz/L = {:.3e}, tip error / |dr_tip| = {err:.2e}; {:?}",
        last.t,
        disp / p.rest().length(),
        sol.dz() / p.rest().length(),
        sim.statistics()
    );
    (err, disp / p.rest().length())
}

#[test]
fn helix_in_axial_flow_settles_on_the_static_solution() {
    let p = helix_problem(Drive::Flow { velocity: [0.0, 0.0, 3e-4] }, 30.0);
    let (err, size) = limit(&p);
    assert!(size > 1e-2, "deformation too small to test: {size:e}");
    assert!(err < 1e-6, "long-time error {err:e}");
}

#[test]
fn helix_driven_by_a_rotating_clamp_settles_in_the_co_rotating_frame() {
    let p = helix_problem(Drive::Motor { angular_velocity: 2.0 * std::f64::consts::PI * 200.0 }, 20.0);
    let (err, size) = limit(&p);
    assert!(size > 1e-2, "deformation too small to test: {size:e}");
    assert!(err < 1e-6, "long-time error {err:e}");
}
