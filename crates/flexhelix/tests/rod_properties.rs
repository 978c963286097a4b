//! Identities the linear rod must satisfy whatever the closed forms say.

use flexhelix::numerics::vec3::{Vec3, dot, norm, scale, sub};
use flexhelix::{Basis, Distributed, EndLoad, Helix, LineOfAction, LinearRod, LoadCase, Loading, Problem};
use std::f64::consts::PI;

/// Composite Gauss-Legendre (10 points on each of n panels) of g over [0, L].
fn integrate(l: f64, n: usize, g: impl Fn(f64) -> f64) -> f64 {
    let x =
        [0.1488743389816312, 0.4333953941292472, 0.6794095682990244, 0.8650633666889845, 0.9739065285171717];
    let w =
        [0.2955242247147529, 0.2692667193099963, 0.219086362515982, 0.1494513491505806, 0.0666713443086881];
    let mut sum = 0.0;
    for i in 0..n {
        let (a, b) = (l * i as f64 / n as f64, l * (i + 1) as f64 / n as f64);
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        for k in 0..5 {
            sum += h * w[k] * (g(c - h * x[k]) + g(c + h * x[k]));
        }
    }
    sum
}

#[test]
fn maxwell_betti_reciprocity() {
    // dz(L) under (K, N) equals Int (K . u + N . theta) ds, where (u, theta) is the response to a
    // unit force z at the tip with no end moment.
    for (pitch, turns) in [(2.4e-6, 4.0), (-2.4e-6, 3.3), (0.5e-6, 6.5)] {
        let h = Helix::with_turns(0.22e-6, pitch, turns, 0.01e-6).unwrap();
        for rod in [LinearRod::isotropic(1e-24).unwrap(), LinearRod::new(2e-24, 0.6e-24).unwrap()] {
            let unit = Loading::new().with_end_load(EndLoad {
                force: [0.0, 0.0, 1.0],
                line_of_action: LineOfAction::Tip,
                moment: [0.0; 3],
            });
            let green = rod.solve(&h, &unit).unwrap();
            let l = h.length();
            let k = Distributed::function(Basis::Lab, move |s| {
                [1e-7 * (s / l), -2e-7, 1e-6 * (2.0 * s / l).cos()]
            });
            let n = Distributed::constant(Basis::Frame, [3e-14, -1e-14, 2e-14]);
            let loads = Loading::new().with_force_density(k).with_torque_density(n);
            let dz = rod.solve(&h, &loads).unwrap().dz();
            let work = integrate(l, 400, |s| {
                let st = green.state(s);
                dot(loads.force_density_lab(&h, s), st.displacement)
                    + dot(loads.torque_density_lab(&h, s), st.rotation)
            });
            assert!((dz - work).abs() < 1e-10 * dz.abs(), "dz {dz:e} vs work {work:e}");
        }
    }
}

#[test]
fn linearity() {
    let h = Helix::with_turns(0.22e-6, -1.7e-6, 2.25, 0.01e-6).unwrap();
    let rod = LinearRod::new(1e-24, 1.3e-24).unwrap();
    let k1 = Distributed::constant(Basis::Frame, [1e-7, 2e-7, 0.0]);
    let k2 =
        Distributed::piecewise(Basis::Lab, vec![[0.0, 1e-7, 1e-6], [1e-7, 0.0, -1e-6], [0.0, 0.0, 5e-7]]);
    let end =
        EndLoad { force: [0.0, 1e-13, 1e-12], line_of_action: LineOfAction::Axis, moment: [1e-19, 0.0, 0.0] };
    let s1 = rod.solve(&h, &Loading::new().with_force_density(k1.clone())).unwrap();
    let s2 = rod.solve(&h, &Loading::new().with_force_density(k2.clone()).with_end_load(end)).unwrap();
    let scaled = |d: &Distributed, c: f64| d.scaled(c);
    let end3 = EndLoad { force: scale(-0.5, end.force), moment: scale(-0.5, end.moment), ..end };
    let both = Loading::new()
        .with_force_density(scaled(&k1, 3.0))
        .with_force_density(scaled(&k2, -0.5))
        .with_end_load(end3);
    let s3 = rod.solve(&h, &both).unwrap();
    for frac in [0.0, 0.3, 0.77, 1.0] {
        let s = frac * h.length();
        let (a, b, c) = (s1.state(s), s2.state(s), s3.state(s));
        let comb = |x: Vec3, y: Vec3| flexhelix::numerics::vec3::add(scale(3.0, x), scale(-0.5, y));
        for (x, y, z) in [
            (a.force, b.force, c.force),
            (a.moment, b.moment, c.moment),
            (a.rotation, b.rotation, c.rotation),
            (a.displacement, b.displacement, c.displacement),
        ] {
            let e = comb(x, y);
            assert!(norm(sub(e, z)) <= 1e-12 * (norm(scale(3.0, x)) + norm(scale(0.5, y))) + 1e-300);
        }
    }
}

fn problem(pitch: f64, load: LoadCase, twist_ratio: f64) -> Problem {
    Problem::new(
        Helix::with_turns(0.22e-6, pitch, 3.6, 0.01e-6).unwrap(),
        LinearRod::new(1e-24, twist_ratio * 1e-24).unwrap(),
        load,
    )
    .with_viscosity(1e-3)
}

#[test]
fn mirror_symmetry_of_the_dimensionless_extensions() {
    // Reflection y -> -y maps a helix to its mirror image; f_t, f_w, f_f, f_end are even in alpha
    // and f_r is odd, for any C/A.
    let z = [0.0, 0.0, 1.0];
    let loads = [
        (LoadCase::AxialFlow { speed: 1e-5 }, 1.0),
        (LoadCase::Rotation { angular_velocity: 2.0 * PI * 100.0 }, -1.0),
        (LoadCase::Weight { force_per_length: 1e-6, direction: z }, 1.0),
        (LoadCase::Field { field: 1e6, susceptibility_anisotropy: 5e-25, direction: z }, 1.0),
        (
            LoadCase::EndForce {
                force: 1e-12,
                line_of_action: LineOfAction::Axis,
                direction: z,
                moment: [0.0; 3],
            },
            1.0,
        ),
        (
            LoadCase::EndForce {
                force: 1e-12,
                line_of_action: LineOfAction::Tip,
                direction: z,
                moment: [0.0; 3],
            },
            1.0,
        ),
    ];
    for ratio in [1.0, 0.7, 22.7] {
        for (load, parity) in loads {
            let right = problem(2.4e-6, load, ratio).solve().unwrap().extension.f;
            let left = problem(-2.4e-6, load, ratio).solve().unwrap().extension.f;
            assert!(
                (left - parity * right).abs() < 1e-12 * right.abs(),
                "{load:?} C/A={ratio}: {right} vs {left}"
            );
        }
    }
}

#[test]
fn straight_limit_has_no_extension() {
    // As alpha -> 0 an inextensible rod cannot extend to first order (Eq. 23 and text).
    let z = [0.0, 0.0, 1.0];
    let h = Helix::new(0.22e-6, 1e3, 10e-6, 0.01e-6).unwrap();
    let p = Problem {
        helix: h,
        ..problem(
            2.4e-6,
            LoadCase::EndForce {
                force: 1e-12,
                line_of_action: LineOfAction::Axis,
                direction: z,
                moment: [0.0; 3],
            },
            1.0,
        )
    };
    let f = p.solve().unwrap().extension.f;
    assert!(f.abs() < 1e-6, "f = {f}");
}
