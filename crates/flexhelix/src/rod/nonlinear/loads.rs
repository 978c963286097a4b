//! Loads on the deformed configuration. All vectors are lab components, SI.
//!
//! A load is defined per unit load magnitude and scaled by g(lambda) ([`Scaling`]): lambda is
//! the continuation parameter. Local loads give K(s) and N(s) pointwise from the position r
//! and material frame (d1, d2, d3) of one cross-section, with their derivatives (the Newton
//! Jacobian is analytic for them); the end load gives F(L) and M(L).

use super::rest::RestShape;
use crate::hydro::rft::Rft;
use crate::numerics::vec3::{Mat3, Vec3, ZERO, add, cross, dot, scale, sub};
use std::fmt;

/// How a load's magnitude depends on the continuation parameter lambda.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scaling {
    /// g = lambda (drag, dead forces, end loads).
    #[default]
    Linear,
    /// g = lambda^2 (a field torque when lambda is the field strength).
    Quadratic,
    /// g = 1: held fixed while lambda varies.
    Fixed,
}

impl Scaling {
    /// (g(lambda), g'(lambda)).
    pub fn factor(self, lambda: f64) -> (f64, f64) {
        match self {
            Scaling::Linear => (lambda, 1.0),
            Scaling::Quadratic => (lambda * lambda, 2.0 * lambda),
            Scaling::Fixed => (1.0, 0.0),
        }
    }
}

/// One cross-section of the deformed rod, as handed to a load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Index of the material point in the discretisation (collocation node), or `usize::MAX`
    /// for a point between nodes. Lets a velocity-dependent load (implicit dynamics) look up the
    /// previous state of the same material point.
    pub index: usize,
    /// Arc length s (m).
    pub s: f64,
    /// Position r(s) (m).
    pub r: Vec3,
    /// Material frame d1, d2, d3 (d3 the tangent).
    pub d: [Vec3; 3],
}

/// K, N of a local load at one node and their derivatives (lab components, SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LocalValue {
    /// Force per length K (N/m).
    pub k: Vec3,
    /// Torque per length N (N).
    pub n: Vec3,
    /// dK/dr, row-major: dk_dr[i][j] = dK_i/dr_j.
    pub dk_dr: Mat3,
    /// dK/dd_m for m = 1, 2, 3.
    pub dk_dd: [Mat3; 3],
    pub dn_dr: Mat3,
    pub dn_dd: [Mat3; 3],
    /// dK/dlambda, dN/dlambda.
    pub dk_dlambda: Vec3,
    pub dn_dlambda: Vec3,
}

/// A load given pointwise on the deformed configuration.
pub trait LocalLoad: Send + Sync + fmt::Debug {
    /// Adds K, N and their derivatives at load parameter `lambda` and node `node` to `out`.
    fn add_to(&self, lambda: f64, node: &Node, out: &mut LocalValue);
    /// True when the load derives from a potential (dead forces, field torques), so that the
    /// stability index of the continuation has its energetic meaning.
    fn is_conservative(&self) -> bool;
}

/// How the filament moves relative to the fluid (far away at rest, or streaming).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Fluid streaming at `velocity` (m/s per unit lambda) past the clamped filament: each point
    /// moves at v = -velocity relative to it (`axial-flow`: velocity = U z).
    Flow { velocity: Vec3 },
    /// The filament turning rigidly at `omega` (rad/s per unit lambda, lab) about the axis
    /// through `centre`, fluid at rest: v = omega x (r - centre) of the deformed r (`rotation`,
    /// the steady shape in the co-rotating frame).
    Rotation { omega: Vec3, centre: Vec3 },
}

impl Motion {
    /// Velocity per unit lambda of a point at r relative to the fluid.
    pub fn velocity(&self, r: Vec3) -> Vec3 {
        match *self {
            Motion::Flow { velocity } => scale(-1.0, velocity),
            Motion::Rotation { omega, centre } => cross(omega, sub(r, centre)),
        }
    }
    /// d velocity / dr (per unit lambda).
    pub fn velocity_gradient(&self) -> Mat3 {
        match *self {
            Motion::Flow { .. } => [[0.0; 3]; 3],
            Motion::Rotation { omega, .. } => skew(omega),
        }
    }
}

/// [u]x, with [u]x v = u x v.
pub fn skew(u: Vec3) -> Mat3 {
    [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]]
}

/// Resistive-force drag on the deformed filament, Eq. (9):
/// K = -zeta_perp [v - (t.v) t] - zeta_par (t.v) t with t = d3 and v from the [`Motion`].
/// The coefficients stay those of the undeformed geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RftDrag {
    pub rft: Rft,
    pub motion: Motion,
    pub scaling: Scaling,
}

impl RftDrag {
    pub fn new(rft: Rft, motion: Motion) -> Self {
        RftDrag { rft, motion, scaling: Scaling::Linear }
    }
}

/// K and dK/dt, dK/dv of Eq. (9) at tangent t and velocity v.
pub(crate) fn rft_density(rft: &Rft, t: Vec3, v: Vec3) -> (Vec3, Mat3, Mat3) {
    let (zp, zl) = (rft.zeta_perp, rft.zeta_par);
    let tv = dot(t, v);
    let k = add(scale(-zp, v), scale((zp - zl) * tv, t));
    let c = zp - zl;
    let mut dt = [[0.0; 3]; 3];
    let mut dv = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let delta = if i == j { 1.0 } else { 0.0 };
            dt[i][j] = c * (tv * delta + t[i] * v[j]);
            dv[i][j] = -zp * delta + c * t[i] * t[j];
        }
    }
    (k, dt, dv)
}

impl LocalLoad for RftDrag {
    fn add_to(&self, lambda: f64, node: &Node, out: &mut LocalValue) {
        let (g, dg) = self.scaling.factor(lambda);
        let v1 = self.motion.velocity(node.r);
        let (k1, dt1, dv1) = rft_density(&self.rft, node.d[2], v1);
        let grad = self.motion.velocity_gradient();
        out.k = add(out.k, scale(g, k1));
        out.dk_dlambda = add(out.dk_dlambda, scale(dg, k1));
        for i in 0..3 {
            for j in 0..3 {
                out.dk_dd[2][i][j] += g * dt1[i][j];
                out.dk_dr[i][j] += g * (0..3).map(|m| dv1[i][m] * grad[m][j]).sum::<f64>();
            }
        }
    }
    fn is_conservative(&self) -> bool {
        false
    }
}

/// A dead force per length (`weight`), lab components, N/m per unit lambda.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadForce {
    pub per_length: Vec3,
    pub scaling: Scaling,
}

impl DeadForce {
    pub fn new(per_length: Vec3) -> Self {
        DeadForce { per_length, scaling: Scaling::Linear }
    }
}

impl LocalLoad for DeadForce {
    fn add_to(&self, lambda: f64, _node: &Node, out: &mut LocalValue) {
        let (g, dg) = self.scaling.factor(lambda);
        out.k = add(out.k, scale(g, self.per_length));
        out.dk_dlambda = add(out.dk_dlambda, scale(dg, self.per_length));
    }
    fn is_conservative(&self) -> bool {
        true
    }
}

/// Torque per length of a uniform field on the deformed tangent, Eq. (22):
/// N = chi_a (e3.E)(e3 x E). With the default [`Scaling::Quadratic`], lambda is the field
/// strength in units of |`field`|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldTorque {
    /// chi_a (C m/V or A m/T).
    pub susceptibility_anisotropy: f64,
    /// E (V/m) or B (T) at lambda = 1.
    pub field: Vec3,
    pub scaling: Scaling,
}

impl FieldTorque {
    pub fn new(susceptibility_anisotropy: f64, field: Vec3) -> Self {
        FieldTorque { susceptibility_anisotropy, field, scaling: Scaling::Quadratic }
    }
}

impl LocalLoad for FieldTorque {
    fn add_to(&self, lambda: f64, node: &Node, out: &mut LocalValue) {
        let (g, dg) = self.scaling.factor(lambda);
        let (chi, e, t) = (self.susceptibility_anisotropy, self.field, node.d[2]);
        let te = dot(t, e);
        let txe = cross(t, e);
        let n1 = scale(chi * te, txe);
        out.n = add(out.n, scale(g, n1));
        out.dn_dlambda = add(out.dn_dlambda, scale(dg, n1));
        // dN/dt = chi [(t x E) E^T - (t.E) [E]x].
        let ex = skew(e);
        for i in 0..3 {
            for j in 0..3 {
                out.dn_dd[2][i][j] += g * chi * (txe[i] * e[j] - te * ex[i][j]);
            }
        }
    }
    fn is_conservative(&self) -> bool {
        true
    }
}

pub use crate::loads::LineOfAction;

/// Dead loads at the free end s = L: a force along a line of action and a couple.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndLoad {
    /// Force F (N per unit lambda), lab.
    pub force: Vec3,
    pub line_of_action: LineOfAction,
    /// Dead couple (N m per unit lambda), lab.
    pub couple: Vec3,
    pub scaling: Scaling,
}

impl Default for EndLoad {
    fn default() -> Self {
        EndLoad { force: ZERO, line_of_action: LineOfAction::Tip, couple: ZERO, scaling: Scaling::Linear }
    }
}

/// F(L), M(L) of the end load and their derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EndValue {
    pub force: Vec3,
    pub moment: Vec3,
    pub dforce_dlambda: Vec3,
    pub dmoment_dlambda: Vec3,
    /// dM(L)/dr(L).
    pub dmoment_dr: Mat3,
}

impl EndLoad {
    /// A force at the tip.
    pub fn tip_force(force: Vec3) -> Self {
        EndLoad { force, ..Default::default() }
    }

    /// Arm p - r(L) and d(arm)/dr(L).
    fn arm(&self, rest: &RestShape, tip: Vec3) -> (Vec3, Mat3) {
        match self.line_of_action {
            LineOfAction::Tip => (ZERO, [[0.0; 3]; 3]),
            LineOfAction::Point(p) => (sub(p, tip), scale3(-1.0)),
            LineOfAction::Axis => {
                let (c, z) = (rest.axis_origin(), rest.axis());
                let p = add(c, scale(dot(z, sub(tip, c)), z));
                let mut d = scale3(-1.0);
                for i in 0..3 {
                    for j in 0..3 {
                        d[i][j] += z[i] * z[j];
                    }
                }
                (sub(p, tip), d)
            }
        }
    }

    /// F(L) and M(L) (about r(L)) at load parameter lambda for the tip at `tip`.
    pub(crate) fn value(&self, rest: &RestShape, lambda: f64, tip: Vec3) -> EndValue {
        let (g, dg) = self.scaling.factor(lambda);
        let (arm, darm) = self.arm(rest, tip);
        let m1 = add(self.couple, cross(arm, self.force));
        // d(arm x F)/dr = -[F]x darm.
        let fx = skew(self.force);
        let mut dm = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                dm[i][j] = -g * (0..3).map(|m| fx[i][m] * darm[m][j]).sum::<f64>();
            }
        }
        EndValue {
            force: scale(g, self.force),
            moment: scale(g, m1),
            dforce_dlambda: scale(dg, self.force),
            dmoment_dlambda: scale(dg, m1),
            dmoment_dr: dm,
        }
    }
}

fn scale3(k: f64) -> Mat3 {
    [[k, 0.0, 0.0], [0.0, k, 0.0], [0.0, 0.0, k]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Helix;
    use crate::numerics::vec3::norm;
    use crate::rod::nonlinear::rotation;

    fn node(q: rotation::Quat, r: Vec3) -> Node {
        Node { index: 0, s: 0.0, r, d: rotation::frame(q) }
    }

    /// Directional derivatives of each load against central differences in r and in the frame.
    #[test]
    fn local_load_derivatives_match_differences() {
        let rft = Rft::new(2.0, 1.2).unwrap();
        let loads: Vec<Box<dyn LocalLoad>> = vec![
            Box::new(RftDrag::new(rft, Motion::Flow { velocity: [0.3, -0.2, 1.0] })),
            Box::new(RftDrag::new(rft, Motion::Rotation { omega: [0.1, 0.4, 2.0], centre: [0.2, 0.0, 0.1] })),
            Box::new(FieldTorque::new(0.7, [0.3, 1.0, -0.5])),
            Box::new(DeadForce::new([1.0, 2.0, 3.0])),
        ];
        let q = rotation::normalized([0.8, 0.1, -0.3, 0.4]);
        let r = [0.3, -0.7, 1.1];
        let lambda = 1.3;
        for l in &loads {
            let mut v = LocalValue::default();
            l.add_to(lambda, &node(q, r), &mut v);
            let h = 1e-6;
            for j in 0..3 {
                let (mut rp, mut rm) = (r, r);
                rp[j] += h;
                rm[j] -= h;
                let (mut a, mut b) = (LocalValue::default(), LocalValue::default());
                l.add_to(lambda, &node(q, rp), &mut a);
                l.add_to(lambda, &node(q, rm), &mut b);
                for i in 0..3 {
                    assert!(((a.k[i] - b.k[i]) / (2.0 * h) - v.dk_dr[i][j]).abs() < 1e-7, "{l:?}");
                    assert!(((a.n[i] - b.n[i]) / (2.0 * h) - v.dn_dr[i][j]).abs() < 1e-7, "{l:?}");
                }
            }
            // Perturb the tangent only (loads here depend on d3 alone).
            for j in 0..3 {
                let mut dp = node(q, r);
                let mut dm = node(q, r);
                dp.d[2][j] += h;
                dm.d[2][j] -= h;
                let (mut a, mut b) = (LocalValue::default(), LocalValue::default());
                l.add_to(lambda, &dp, &mut a);
                l.add_to(lambda, &dm, &mut b);
                for i in 0..3 {
                    assert!(((a.k[i] - b.k[i]) / (2.0 * h) - v.dk_dd[2][i][j]).abs() < 1e-7, "{l:?}");
                    assert!(((a.n[i] - b.n[i]) / (2.0 * h) - v.dn_dd[2][i][j]).abs() < 1e-7, "{l:?}");
                }
            }
            let (mut a, mut b) = (LocalValue::default(), LocalValue::default());
            l.add_to(lambda + h, &node(q, r), &mut a);
            l.add_to(lambda - h, &node(q, r), &mut b);
            for i in 0..3 {
                assert!(((a.k[i] - b.k[i]) / (2.0 * h) - v.dk_dlambda[i]).abs() < 1e-7);
                assert!(((a.n[i] - b.n[i]) / (2.0 * h) - v.dn_dlambda[i]).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn end_moment_of_each_line_of_action() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.5, 0.01e-6).unwrap();
        let rest = RestShape::helix(h);
        let tip = [0.1e-6, -0.2e-6, 6.1e-6];
        let f = [0.0, 0.0, 1e-12];
        let axis = EndLoad { force: f, line_of_action: LineOfAction::Axis, ..Default::default() };
        let v = axis.value(&rest, 2.0, tip);
        // p = (0, 0, z_tip): M = (p - r) x F.
        let expect = scale(2.0, cross(sub([0.0, 0.0, tip[2]], tip), f));
        assert!(norm(sub(v.moment, expect)) < 1e-30);
        let pt =
            EndLoad { force: f, line_of_action: LineOfAction::Point([1e-6, 0.0, 0.0]), ..Default::default() };
        let w = pt.value(&rest, 1.0, tip);
        assert!(norm(sub(w.moment, cross(sub([1e-6, 0.0, 0.0], tip), f))) < 1e-30);
        let tipl = EndLoad { couple: [0.0, 0.0, 1e-19], ..EndLoad::tip_force(f) };
        assert_eq!(tipl.value(&rest, 3.0, tip).moment, [0.0, 0.0, 3e-19]);
    }
}
