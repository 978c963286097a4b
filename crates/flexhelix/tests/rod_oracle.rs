//! The exact propagator against a generic ODE integrator of a different formulation.
//!
//! The oracle integrates the lab-frame equations
//!   F' = -K,  M' = -t x F - N,  theta' = W(s) M,  dr' = theta x t,
//! W = (n n^T + b b^T)/A + t t^T/C, with classical RK4 plus Richardson extrapolation, and meets
//! the end conditions by linear shooting on F(0), M(0). It shares nothing with the propagator
//! except the helix geometry and the load evaluation.

use flexhelix::numerics::vec3::{Vec3, add, cross, dot, norm, scale, sub};
use flexhelix::{Basis, Distributed, EndLoad, Helix, LineOfAction, LinearRod, Loading};

type Y = [f64; 12];

fn rhs(h: &Helix, rod: &LinearRod, loads: &Loading, s: f64, s_load: f64, y: &Y, with_loads: bool) -> Y {
    let f = [y[0], y[1], y[2]];
    let m = [y[3], y[4], y[5]];
    let th = [y[6], y[7], y[8]];
    let fr = h.frame(s);
    let (k, n) = if with_loads {
        (loads.force_density_lab(h, s_load), loads.torque_density_lab(h, s_load))
    } else {
        ([0.0; 3], [0.0; 3])
    };
    let df = scale(-1.0, k);
    let dm = sub(scale(-1.0, cross(fr.t, f)), n);
    let (a, c) = (rod.bending_stiffness(), rod.twist_stiffness());
    let dth =
        add(add(scale(dot(fr.n, m) / a, fr.n), scale(dot(fr.b, m) / a, fr.b)), scale(dot(fr.t, m) / c, fr.t));
    let dr = cross(th, fr.t);
    let mut out = [0.0; 12];
    for (k, v) in [df, dm, dth, dr].iter().enumerate() {
        out[3 * k..3 * k + 3].copy_from_slice(v);
    }
    out
}

/// RK4 over `steps` equal steps; piecewise loads are sampled inside the current step so that
/// their jumps fall on step boundaries.
fn integrate(
    h: &Helix,
    rod: &LinearRod,
    loads: &Loading,
    y0: Y,
    steps: usize,
    with_loads: bool,
    until: f64,
) -> Y {
    let dh = until / steps as f64;
    let mut y = y0;
    let eps = 1e-9 * dh;
    for i in 0..steps {
        let (a, b) = (i as f64 * dh, (i + 1) as f64 * dh);
        let clamp = |s: f64| s.clamp(a + eps, b - eps);
        let f = |s: f64, y: &Y| rhs(h, rod, loads, s, clamp(s), y, with_loads);
        let k1 = f(a, &y);
        let k2 = f(a + dh / 2.0, &lin(&y, dh / 2.0, &k1));
        let k3 = f(a + dh / 2.0, &lin(&y, dh / 2.0, &k2));
        let k4 = f(b, &lin(&y, dh, &k3));
        for j in 0..12 {
            y[j] += dh / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    y
}

fn lin(y: &Y, c: f64, k: &Y) -> Y {
    let mut o = *y;
    for j in 0..12 {
        o[j] += c * k[j];
    }
    o
}

/// Richardson-extrapolated RK4.
fn richardson(
    h: &Helix,
    rod: &LinearRod,
    loads: &Loading,
    y0: Y,
    steps: usize,
    with_loads: bool,
    until: f64,
) -> Y {
    let coarse = integrate(h, rod, loads, y0, steps, with_loads, until);
    let fine = integrate(h, rod, loads, y0, 2 * steps, with_loads, until);
    let mut o = [0.0; 12];
    for j in 0..12 {
        o[j] = (16.0 * fine[j] - coarse[j]) / 15.0;
    }
    o
}

/// Oracle state (F, M, theta, dr) at `s_out`, lab frame.
fn oracle(h: &Helix, rod: &LinearRod, loads: &Loading, steps: usize, s_out: f64) -> Y {
    let l = h.length();
    let part = richardson(h, rod, loads, [0.0; 12], steps, true, l);
    let mut a = [[0.0; 6]; 6];
    for c in 0..6 {
        let mut e = [0.0; 12];
        e[c] = 1.0;
        let col = richardson(h, rod, loads, e, steps, false, l);
        for r in 0..6 {
            a[r][c] = col[r];
        }
    }
    let (fe, me) = loads.end.at_tip(h);
    let target = [fe[0], fe[1], fe[2], me[0], me[1], me[2]];
    let mut b = [0.0; 6];
    for r in 0..6 {
        b[r] = target[r] - part[r];
    }
    let z = gauss(a, b);
    let mut y0 = [0.0; 12];
    y0[..6].copy_from_slice(&z);
    // Same step size on [0, s_out] (s_out chosen on the step grid).
    let n_out = ((s_out / l) * steps as f64).round() as usize;
    if n_out == 0 {
        return y0;
    }
    richardson(h, rod, loads, y0, n_out, true, l * n_out as f64 / steps as f64)
}

fn gauss(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> [f64; 6] {
    for c in 0..6 {
        let p = (c..6).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..6 {
            let f = a[r][c] / a[c][c];
            for k in c..6 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    for c in (0..6).rev() {
        let mut v = b[c];
        for k in c + 1..6 {
            v -= a[c][k] * b[k];
        }
        b[c] = v / a[c][c];
    }
    b
}

fn compare(h: &Helix, rod: &LinearRod, loads: &Loading, steps: usize, tol: f64) {
    let sol = rod.solve(h, loads).unwrap();
    let l = h.length();
    // Errors relative to each block's largest size along the rod (F and M vanish at a free end).
    let fracs = [0.0, 0.25, 0.5, 1.0];
    let ys: Vec<Y> = fracs.iter().map(|&f| oracle(h, rod, loads, steps, f * l)).collect();
    let size = |o: usize| ys.iter().map(|y| norm([y[o], y[o + 1], y[o + 2]])).fold(1e-300, f64::max);
    let mut worst: f64 = 0.0;
    for (frac, y) in fracs.iter().zip(&ys) {
        let st = sol.state(frac * l);
        for (o, v) in [(0, st.force), (3, st.moment), (6, st.rotation), (9, st.displacement)] {
            let yo = [y[o], y[o + 1], y[o + 2]];
            let err = norm(sub(v, yo)) / size(o);
            worst = worst.max(err);
            assert!(err < tol, "block {o} at s/L = {frac}: rel error {err:e}; exact {v:?} oracle {yo:?}");
        }
    }
    eprintln!("max relative difference exact vs oracle: {worst:.2e}");
}

fn helices() -> Vec<Helix> {
    vec![
        Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap(),
        Helix::with_turns(0.22e-6, -2.4e-6, 2.7, 0.01e-6).unwrap(),
        Helix::with_turns(0.6e-6, 0.5e-6, 3.3, 0.01e-6).unwrap(),
        Helix::with_turns(1.0, -9.0, 0.6, 0.05).unwrap(),
    ]
}

fn rods() -> Vec<LinearRod> {
    vec![LinearRod::isotropic(1e-24).unwrap(), LinearRod::new(3e-24, 0.7e-24).unwrap()]
}

const STEPS: usize = 1600;
const TOL: f64 = 1e-10;

#[test]
fn frame_constant_force_and_torque() {
    for h in helices() {
        for rod in rods() {
            let loads = Loading::new()
                .with_force_density(Distributed::constant(Basis::Frame, [0.3e-6, -1e-6, 0.5e-6]))
                .with_torque_density(Distributed::constant(Basis::Frame, [1e-13, 0.0, -2e-13]));
            compare(&h, &rod, &loads, STEPS, TOL);
        }
    }
}

#[test]
fn lab_constant_and_end_loads() {
    for h in helices() {
        for rod in rods() {
            for line in [LineOfAction::Axis, LineOfAction::Tip] {
                let loads = Loading::new()
                    .with_force_density(Distributed::constant(Basis::Lab, [0.2e-6, 0.1e-6, 1e-6]))
                    .with_end_load(EndLoad {
                        force: [1e-13, -3e-13, 1e-12],
                        line_of_action: line,
                        moment: [0.0, 2e-19, 1e-19],
                    });
                compare(&h, &rod, &loads, STEPS, TOL);
            }
        }
    }
}

#[test]
fn piecewise_loads_in_both_bases() {
    let h = Helix::with_turns(0.22e-6, -2.4e-6, 3.5, 0.01e-6).unwrap();
    for rod in rods() {
        let lab: Vec<Vec3> =
            (0..40).map(|i| [((i * 7) % 5) as f64 * 1e-7, 3e-7 - i as f64 * 1e-8, 1e-6]).collect();
        let frame: Vec<Vec3> = (0..16).map(|i| [1e-7, ((i * 3) % 4) as f64 * 1e-7, -2e-7]).collect();
        let loads = Loading::new()
            .with_force_density(Distributed::piecewise(Basis::Lab, lab))
            .with_force_density(Distributed::piecewise(Basis::Frame, frame))
            .with_torque_density(Distributed::piecewise(
                Basis::Lab,
                vec![[1e-13, 0.0, 0.0], [0.0, 0.0, -1e-13]],
            ));
        // 1600 steps put every jump (40, 16 and 2 pieces) on a step boundary.
        compare(&h, &rod, &loads, STEPS, TOL);
    }
}

#[test]
fn smooth_function_loads() {
    for h in helices() {
        let l = h.length();
        let loads = Loading::new()
            .with_force_density(Distributed::function(Basis::Lab, move |s| {
                [1e-7 * (3.0 * s / l).sin(), 0.0, 1e-6 * (1.0 - s / l)]
            }))
            .with_torque_density(Distributed::function(Basis::Frame, move |s| {
                [2e-13 * (s / l).powi(2), 0.0, 1e-13]
            }));
        compare(&h, &rods()[1], &loads, STEPS, TOL);
    }
}
