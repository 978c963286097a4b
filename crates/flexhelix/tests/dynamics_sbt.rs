//! Slender-body theory on the current shape, iterated within each step: a helix in axial flow
//! switched on at t = 0 settles on the static SBT solution on the deformed shape.

use flexhelix::dynamics::{Drive, DynamicsBuilder, Hydro, Initial};
use flexhelix::hydro::sbt::Collocation;
use flexhelix::numerics::vec3::{norm, sub};
use flexhelix::rod::nonlinear::SbtDrag;
use flexhelix::{Helix, NonlinearRod, RestShape, Rft, RftLambda};
use std::sync::Arc;

#[test]
fn helix_in_axial_flow_settles_on_the_static_sbt_solution() {
    let helix = Helix::with_turns(0.2e-6, 2.0e-6, 2.0, 0.01e-6).unwrap();
    let rest = RestShape::helix(helix);
    let rod = NonlinearRod::new(1e-24, 0.8e-24).unwrap();
    let rft = Rft::slender(1e-3, &helix, RftLambda::Turn).unwrap();
    let sbt = Arc::new(SbtDrag::new(&rest, 1e-3, Some(60), Collocation::Point, rft).unwrap());
    let tau = rft.zeta_perp * helix.length().powi(4) / 1e-24;
    let p = DynamicsBuilder::new(rod, rest, Hydro::Nonlocal(sbt), 20.0 * tau)
        .viscosity(1e-3)
        .drive(Drive::Flow { velocity: [0.0, 0.0, 3e-4] })
        .initial(Initial::Rest)
        .tolerance(1e-4)
        .output_interval(5.0 * tau)
        .centreline_points(0)
        .build()
        .unwrap();
    let mut sim = p.simulate().unwrap();
    let mut last = None;
    for s in &mut sim {
        last = Some(s.unwrap());
    }
    let last = last.unwrap();
    let (loads, lambda) = p.static_loads();
    let sol = rod.solve(&rest, &loads, lambda).unwrap();
    let st = sol.tip_summary();
    let err = norm(sub(sim.tip_in_clamp_frame(), st.position)) / norm(st.displacement);
    println!(
        "SBT: static dz/L = {:.3e}, tip error / displacement {err:.2e} at t = {:.2e} s; {:?}",
        sol.dz() / helix.length(),
        last.t,
        sim.statistics()
    );
    assert!(norm(st.displacement) > 1e-2 * helix.length());
    assert!(err < 1e-6, "{err:e}");
    // Dissipation is positive while it moves.
    assert!(last.dissipation_rate >= 0.0);
}
