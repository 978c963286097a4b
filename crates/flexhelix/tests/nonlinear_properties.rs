//! Convergence in the discretisation, mirror symmetry, objectivity and self-contact.

use flexhelix::numerics::vec3::{Vec3, add, norm, scale, sub};
use flexhelix::rod::nonlinear::{
    DeadForce, Discretisation, EndLoad, FieldTorque, LineOfAction, LoadSet, Motion, NonlinearError,
    NonlinearRod, RestShape, RftDrag, Scaling, rotation,
};
use flexhelix::{Helix, Rft, RftLambda};

const A: f64 = 2e-24;

fn coil(pitch: f64) -> Helix {
    Helix::with_turns(0.4e-6, pitch, 3.0, 0.01e-6).unwrap()
}

/// Axial flow with dz/L about 10 %.
fn flow_loads(h: &Helix) -> (LoadSet, f64) {
    let rft = Rft::slender(1e-3, h, RftLambda::Turn).unwrap();
    (LoadSet::new().with_local(RftDrag::new(rft, Motion::Flow { velocity: [0.0, 0.0, 1.0] })), 2.5e-4)
}

#[test]
fn convergence_in_the_number_of_panels() {
    let h = coil(1.5e-6);
    let rest = RestShape::helix(h);
    let (loads, speed) = flow_loads(&h);
    let solve = |panels: usize, stages: usize| {
        let rod = NonlinearRod::new(A, 0.8 * A)
            .unwrap()
            .with_discretisation(Discretisation::fixed(panels, stages))
            .unwrap();
        let sol = rod.solve(&rest, &loads, speed).unwrap();
        (sol.tip_summary().position, sol.position(0.37 * h.length()), sol.dz() / h.length())
    };
    let (tip_ref, mid_ref, dz) = solve(160, 6);
    eprintln!("dz/L = {dz:.4}");
    assert!(dz > 0.05, "a large deformation: dz/L = {dz}");
    for stages in [2, 3, 4, 6] {
        let mut prev: Option<(usize, f64)> = None;
        let mut orders = Vec::new();
        for panels in [12, 17, 24, 34, 48] {
            let (tip, mid, _) = solve(panels, stages);
            let e = norm(sub(tip, tip_ref)) / h.length();
            let em = norm(sub(mid, mid_ref)) / h.length();
            let order = prev.map(|(p0, e0)| (e0 / e).ln() / (panels as f64 / p0 as f64).ln());
            eprintln!(
                "stages {stages} panels {panels}: tip error {e:.2e} L, s = 0.37 L error {em:.2e} L, order {order:?}"
            );
            if e > 1e-13 {
                if let Some(o) = order {
                    orders.push(o);
                }
                prev = Some((panels, e));
            }
        }
        // Order 2s at the panel ends (the last pairs, in the asymptotic range).
        let best = orders.iter().rev().take(2).fold(f64::INFINITY, |m, o| m.min(*o));
        assert!(best > 2.0 * stages as f64 - 1.0, "stages {stages}: orders {orders:?}");
    }
}

/// y -> -y: vectors v -> M v, pseudo-vectors (couples, angular velocities) -> -M v.
fn mirror(v: Vec3) -> Vec3 {
    [v[0], -v[1], v[2]]
}

fn mixed_loads(
    h: &Helix,
    m: impl Fn(Vec3) -> Vec3,
    pm: impl Fn(Vec3) -> Vec3,
    r: impl Fn(Vec3) -> Vec3,
) -> LoadSet {
    let rft = Rft::slender(1e-3, h, RftLambda::Turn).unwrap();
    let hr = h.radius();
    LoadSet::new()
        .with_local(RftDrag::new(rft, Motion::Flow { velocity: m([0.1, 0.0, 1.0]) }))
        .with_local(RftDrag::new(rft, Motion::Rotation { omega: pm([0.0, 0.0, 2e2]), centre: r([0.0; 3]) }))
        .with_local(DeadForce::new(m([3e-8, 1e-8, -2e-8])))
        .with_local(FieldTorque {
            susceptibility_anisotropy: 1e-25,
            field: m([2e5, -1e5, 3e5]),
            scaling: Scaling::Linear,
        })
        .with_end(EndLoad {
            force: m([1e-14, -2e-14, 3e-14]),
            line_of_action: LineOfAction::Point(r([0.5 * hr, 0.2 * hr, 8e-6])),
            couple: pm([1e-21, 0.0, 2e-21]),
            scaling: Scaling::Linear,
        })
}

#[test]
fn left_handed_helix_is_the_mirror_image_of_the_right_handed_one() {
    let (right, left) = (coil(1.5e-6), coil(-1.5e-6));
    let rod = NonlinearRod::new(A, 0.7 * A).unwrap();
    let id = |v: Vec3| v;
    let pseudo = |v: Vec3| scale(-1.0, mirror(v));
    let sr = rod.solve(&RestShape::helix(right), &mixed_loads(&right, id, id, id), 1.0).unwrap();
    let sl = rod.solve(&RestShape::helix(left), &mixed_loads(&left, mirror, pseudo, mirror), 1.0).unwrap();
    let (tr, tl) = (sr.tip_summary(), sl.tip_summary());
    let err = norm(sub(tl.position, mirror(tr.position))) / right.length();
    let ferr = norm(sub(sl.force(0.0), mirror(sr.force(0.0)))) / norm(sr.force(0.0));
    let merr = norm(sub(sl.moment(0.0), pseudo(sr.moment(0.0)))) / norm(sr.moment(0.0));
    eprintln!(
        "mirror: tip {err:.1e} L, F(0) {ferr:.1e}, M(0) {merr:.1e}; dz/L {:.3}, tip angle {:.3} vs {:.3}",
        sr.dz() / right.length(),
        tr.rotation_angle,
        tl.rotation_angle
    );
    assert!(sr.dz().abs() > 0.01 * right.length() && tr.rotation_angle > 0.1, "a large deformation");
    assert!(err < 1e-11 && ferr < 1e-10 && merr < 1e-10);
    assert!((tr.rotation_angle - tl.rotation_angle).abs() < 1e-10);
}

#[test]
fn rotating_the_whole_problem_rotates_the_answer() {
    let h = coil(1.5e-6);
    // A Newton tolerance below the default 1e-10 (at which the two solves stop 1.1e-10 apart), so
    // that the comparison sees the symmetry of the discrete equations (8e-16 measured).
    let rod = NonlinearRod::new(A, 1.3 * A).unwrap().with_tolerance(1e-13).unwrap();
    let (rv, tr) = ([0.4, -1.1, 2.3], [1e-6, -2e-6, 0.5e-6]);
    let q = rotation::from_rotation_vector(rv);
    let rot = |v: Vec3| rotation::rotate(q, v);
    let place = |v: Vec3| add(rotation::rotate(q, v), tr);
    let id = |v: Vec3| v;
    let base = rod.solve(&RestShape::helix(h), &mixed_loads(&h, id, id, id), 1.0).unwrap();
    let moved =
        rod.solve(&RestShape::helix(h).placed(rv, tr), &mixed_loads(&h, rot, rot, place), 1.0).unwrap();
    let mut worst: f64 = 0.0;
    for s in [0.0, 0.21, 0.5, 0.77, 1.0].map(|f| f * h.length()) {
        worst = worst.max(norm(sub(moved.position(s), place(base.position(s)))) / h.length());
        worst = worst.max(norm(sub(moved.frame(s).t, rot(base.frame(s).t))));
        worst = worst.max(norm(sub(moved.force(s), rot(base.force(s)))) / norm(base.force(0.0)));
    }
    let axis_case = |p: &dyn Fn(Vec3) -> Vec3| {
        LoadSet::new().with_end(EndLoad {
            force: p([0.0, 0.0, 5e-13]),
            line_of_action: LineOfAction::Axis,
            ..Default::default()
        })
    };
    let b2 = rod.solve(&RestShape::helix(h), &axis_case(&id), 1.0).unwrap();
    let m2 = rod.solve(&RestShape::helix(h).placed(rv, tr), &axis_case(&rot), 1.0).unwrap();
    worst = worst.max(norm(sub(m2.tip_summary().position, place(b2.tip_summary().position))) / h.length());
    eprintln!(
        "objectivity: worst relative difference {worst:.1e}; dz/L {:.3} and {:.3}",
        base.dz() / h.length(),
        b2.dz() / h.length()
    );
    assert!(worst < 1e-12);
    assert!((moved.dz() - base.dz()).abs() < 1e-12 * h.length());
}

#[test]
fn self_contact_is_reported() {
    // A pure end couple curls a straight rod into a circular arc of angle M L / A; past 2 pi
    // the tip runs into the rod near the clamp.
    let (l, a) = (10e-6, 0.1e-6);
    let rest = RestShape::straight(l, a).unwrap();
    let rod = NonlinearRod::new(A, A).unwrap();
    let couple = |turn: f64| {
        LoadSet::new().with_end(EndLoad {
            couple: [0.0, turn * 2.0 * std::f64::consts::PI * A / l, 0.0],
            ..Default::default()
        })
    };
    let open = rod.solve(&rest, &couple(0.9), 1.0).unwrap();
    assert!(
        (open.tip_summary().rotation_angle
            - (2.0 * std::f64::consts::PI * 0.9 - 2.0 * std::f64::consts::PI).abs())
        .abs()
            < 1e-9
    );
    match rod.solve(&rest, &couple(1.0), 1.0) {
        Err(NonlinearError::SelfContact { s1, s2, distance, diameter }) => {
            eprintln!("contact between s = {s1:e} and {s2:e} m at {distance:e} m < {diameter:e} m");
            assert!(distance < diameter && (s2 - s1).abs() > 3.0 * a);
        }
        other => panic!("expected self-contact, got {other:?}"),
    }
    // The check can be turned off: the closed circle is then returned.
    let closed = rod.without_contact_check().solve(&rest, &couple(1.0), 1.0).unwrap();
    assert!(norm(closed.tip_summary().displacement) > 0.99 * l);
    assert!(norm(sub(closed.tip_summary().position, [0.0; 3])) < 1e-9 * l);
}
