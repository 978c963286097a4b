//! Love's helical spring: a helix loaded at its free end by the internal force and moment of a
//! uniform helical state stays a uniform helix (docs/nonlinear.md derives the state).
//!
//! Uniform state with body Darboux vector Omega = (0, kappa, tau), |Omega| = w: n_b and m_b
//! constant, so n_b x Omega = 0 and Omega x m_b + e3 x n_b = 0 with m_b = (0, A (kappa -
//! kappa0), C (tau - tau0)). Hence n_b = mu Omega (a force T = mu w along the helix axis) and
//! mu = C (tau - tau0) - A tau (kappa - kappa0) / kappa; the axial couple is
//! (A kappa (kappa - kappa0) + C tau (tau - tau0)) / w.

use flexhelix::Helix;
use flexhelix::numerics::vec3::{Vec3, add, cross, norm, scale, sub};
use flexhelix::rod::nonlinear::{EndLoad, LineOfAction, LoadSet, NonlinearRod, RestShape, Scaling, rotation};

/// (tip force, tip couple, expected tip position by two formulas) for a helix turned into the
/// uniform helix (kappa, tau) under clamped conditions at s = 0.
fn uniform_state(h: &Helix, a: f64, c: f64, kappa: f64, tau: f64) -> (Vec3, Vec3, Vec3, Vec3) {
    let (k0, t0) = (h.curvature(), h.torsion());
    let w = kappa.hypot(tau);
    let mu = c * (tau - t0) - a * tau * (kappa - k0) / kappa;
    let nb = [0.0, mu * kappa, mu * tau];
    let mb = [0.0, a * (kappa - k0), c * (tau - t0)];
    // Check the two moment-balance components: Omega x m_b + e3 x n_b = 0.
    let bal = add(cross([0.0, kappa, tau], mb), cross([0.0, 0.0, 1.0], nb));
    assert!(norm(bal) < 1e-12 * norm(mb) * w, "uniform balance {bal:?}");
    let f0 = h.frame(0.0);
    let to_lab0 = |v: Vec3| f0.to_lab(v);
    let l = h.length();
    let u_body = [0.0, kappa / w, tau / w];
    // R(L) = R0 exp(L [Omega]x): Rodrigues on body vectors.
    let rot = |v: Vec3, angle: f64| -> Vec3 {
        let (sn, cs) = angle.sin_cos();
        let uxv = cross(u_body, v);
        let udv = flexhelix::numerics::vec3::dot(u_body, v);
        add(add(scale(cs, v), scale(sn, uxv)), scale((1.0 - cs) * udv, u_body))
    };
    let force = to_lab0(nb);
    let couple = to_lab0(rot(mb, w * l));
    // Route 1: r(L) = r0 + R0 [L e3 + (1 - cos wL)/w (u x e3) + (wL - sin wL)/w u x (u x e3)].
    let e3 = [0.0, 0.0, 1.0];
    let uxe = cross(u_body, e3);
    let uuxe = cross(u_body, uxe);
    let body = add(
        add(scale(l, e3), scale((1.0 - (w * l).cos()) / w, uxe)),
        scale((w * l - (w * l).sin()) / w, uuxe),
    );
    let r0 = h.position(0.0);
    let tip1 = add(r0, to_lab0(body));
    // Route 2: the helix about its axis, r(s) = p0 + (s tau / w) u - rho n(s), rho = kappa / w^2.
    let rho = kappa / (w * w);
    let p0 = add(r0, scale(rho, f0.n));
    let n_l = to_lab0(rot([1.0, 0.0, 0.0], w * l));
    let tip2 = sub(add(p0, scale(l * tau / w, to_lab0(u_body))), scale(rho, n_l));
    (force, couple, tip1, tip2)
}

fn check(pitch: f64, turns: f64, c_over_a: f64, kappa_f: f64, tau_f: f64) -> f64 {
    let h = Helix::with_turns(0.4e-6, pitch, turns, 0.01e-6).unwrap();
    let a = 2e-24;
    let c = c_over_a * a;
    let (kappa, tau) = (kappa_f * h.curvature(), tau_f * h.torsion());
    let (force, couple, tip1, tip2) = uniform_state(&h, a, c, kappa, tau);
    assert!(norm(sub(tip1, tip2)) < 1e-12 * h.length(), "the two closed forms agree");
    let rod = NonlinearRod::new(a, c).unwrap();
    let end = EndLoad { force, line_of_action: LineOfAction::Tip, couple, scaling: Scaling::Linear };
    let sol = rod.solve(&RestShape::helix(h), &LoadSet::new().with_end(end), 1.0).unwrap();
    let tip = sol.tip_summary().position;
    let err = norm(sub(tip, tip1)) / h.length();
    // The whole rod is the uniform helix: curvature and torsion at mid-length.
    let o = sol.darboux(0.5 * h.length());
    assert!(
        (o[0]).abs() < 1e-8 * kappa.abs()
            && (o[1] / kappa - 1.0).abs() < 1e-8
            && (o[2] / tau - 1.0).abs() < 1e-8,
        "{o:?}"
    );
    eprintln!(
        "pitch {pitch:e} turns {turns} C/A {c_over_a} (kappa, tau)/(k0, t0) = ({kappa_f}, {tau_f}): tip error {err:.2e} L, \
         tip angle {:.3} rad, dz/L {:.3}, {:?}",
        sol.tip_summary().rotation_angle,
        sol.dz() / h.length(),
        sol.stats()
    );
    err
}

#[test]
fn love_spring_stretched_right_handed() {
    assert!(check(1.5e-6, 3.0, 0.7, 0.6, 1.3) <= 1e-9);
}

#[test]
fn love_spring_left_handed_twist_stiff() {
    assert!(check(-1.5e-6, 2.5, 1.4, 0.75, 1.25) <= 1e-9);
}

#[test]
fn love_spring_mildly_compressed() {
    assert!(check(1.2e-6, 2.0, 0.8, 1.1, 0.9) <= 1e-9);
}

#[test]
fn love_spring_strongly_untwisted_close_coil() {
    // Pitch reversal of a close coil: torsion changes sign through large rotations of the tip.
    assert!(check(0.3e-6, 4.0, 1.0, 0.9, -0.5) <= 1e-9);
}

#[test]
fn rotation_helpers_are_public() {
    let q = rotation::from_rotation_vector([0.0, 0.0, 1.0]);
    assert!((rotation::angle(q) - 1.0).abs() < 1e-15);
}
