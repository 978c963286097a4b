//! Slender-body force densities loading the rod: Table I of the paper.

use flexhelix::hydro::sbt::Collocation;
use flexhelix::{Helix, LinearRod, LoadCase, Model, Problem, RftLambda};

fn ratio(
    h: Helix,
    load: LoadCase,
    lambda: RftLambda,
    collocation: Collocation,
    segments: Option<usize>,
) -> f64 {
    let rft = Problem::new(h, LinearRod::isotropic(1e-22).unwrap(), load)
        .with_viscosity(1e-3)
        .with_rft_lambda(lambda);
    let sbt = Problem { model: Model::Sbt { segments, collocation }, ..rft }.solve().unwrap();
    // f always uses the RFT zeta_par, so f_sbt / f_rft is the Table I ratio.
    let f_rft = rft.solve().unwrap().extension.f;
    assert!((sbt.extension.f / f_rft - sbt.extension.dz / rft.solve().unwrap().extension.dz).abs() < 1e-12);
    sbt.extension.f / f_rft
}

#[test]
fn table_one_with_the_turn_reading_of_lambda() {
    // Printed Table I: open axial 0.7869, open rotational 0.9917, close axial 0.2362, close
    // rotational 0.3742. With lambda = 2 pi R / sin(alpha) and one collocation point per segment
    // (automatic N: 277 and 1093) we get 0.768, 0.989, 0.233, 0.384: within 3 %. With
    // lambda = R / sin(alpha) (as printed below Eq. 11) the ratios are 0.52, 0.67, 0.16, 0.26.
    let open = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let close = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap();
    let axial = LoadCase::AxialFlow { speed: 1e-5 };
    let rot = LoadCase::Rotation { angular_velocity: 628.3 };
    for (h, load, printed) in
        [(open, axial, 0.7869), (open, rot, 0.9917), (close, axial, 0.2362), (close, rot, 0.3742)]
    {
        let turn = ratio(h, load, RftLambda::Turn, Collocation::Point, None);
        assert!((turn / printed - 1.0).abs() < 0.03, "turn: {turn} vs printed {printed}");
        let radian = ratio(h, load, RftLambda::Radian, Collocation::Point, None);
        assert!((radian / printed - 1.0).abs() > 0.25, "radian: {radian} vs printed {printed}");
    }
}

#[test]
fn open_coil_ratio_converges_with_segments() {
    let open = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let axial = LoadCase::AxialFlow { speed: 1e-5 };
    let r: Vec<f64> = [140, 200, 280, 400]
        .iter()
        .map(|&n| ratio(open, axial, RftLambda::Turn, Collocation::Point, Some(n)))
        .collect();
    // Inside the stable range (h from 7.9a down to 2.8a) the ratio moves by 0.2 %: measured
    // 0.7669, 0.7671, 0.7676, 0.7688. One-point collocation does not converge monotonically as h
    // approaches the stability limit 2.5a (docs/sbt.md), so the spread is what is asserted.
    let (lo, hi) = r.iter().fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
    assert!((hi - lo) / lo < 0.005, "{r:?}");
}

#[test]
fn sbt_mirror_helix_gives_the_same_axial_extension_and_opposite_rotation() {
    let right = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let left = Helix::with_turns(0.22e-6, -2.4e-6, 4.0, 0.01e-6).unwrap();
    for (load, parity) in
        [(LoadCase::AxialFlow { speed: 1e-5 }, 1.0), (LoadCase::Rotation { angular_velocity: 628.3 }, -1.0)]
    {
        let a = ratio(right, load, RftLambda::Turn, Collocation::Point, Some(200));
        let b = ratio(left, load, RftLambda::Turn, Collocation::Point, Some(200));
        // f_rft flips sign for rotation too, so the ratios agree.
        assert!((a - b).abs() < 1e-9 * a.abs(), "{load:?} {parity}: {a} vs {b}");
    }
}
