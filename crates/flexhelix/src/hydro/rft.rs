//! Resistive-force theory, Eqs. (9)-(11).

use crate::error::InvalidParameter;
use crate::geometry::{Helix, Shape};
use crate::loads::{Basis, Distributed};
use crate::numerics::quadrature::gauss_legendre;
use crate::numerics::vec3::{Vec3, ZERO, add as add3, axpy, cross, dot, norm, scale, sub};
use std::f64::consts::PI;

/// Reading of the length lambda in ln(lambda/a), Eqs. (10)-(11).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RftLambda {
    /// lambda = 2 pi R / |sin alpha|: the arc length of one turn ("the periodicity of the helix
    /// measured along the arc length").
    Turn,
    /// lambda = R / |sin alpha|, as printed below Eq. (11).
    Radian,
}

impl RftLambda {
    /// Both readings, in the order of [`RftLambda::NAMES`].
    pub const ALL: [RftLambda; 2] = [RftLambda::Turn, RftLambda::Radian];
    /// The names, as written in case files.
    pub const NAMES: &'static [&'static str] = &["turn", "radian"];

    pub fn name(self) -> &'static str {
        match self {
            RftLambda::Turn => "turn",
            RftLambda::Radian => "radian",
        }
    }
    /// The reading of a name in [`RftLambda::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Invalid resistive-force input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RftError {
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error("a viscosity is required for the coefficients of Eqs. (10)-(11)")]
    MissingViscosity,
    #[error(
        "ln(lambda/a) = {log:.3} with lambda = {lambda:e} m and a = {filament_radius:e} m: resistive-force \
         theory needs lambda >> a (ln(lambda/a) > 0)"
    )]
    NotSlender { log: f64, lambda: f64, filament_radius: f64 },
}

/// Resistance coefficients per unit length, N s/m^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rft {
    pub zeta_perp: f64,
    pub zeta_par: f64,
}

impl Rft {
    /// User-given coefficients.
    pub fn new(zeta_perp: f64, zeta_par: f64) -> Result<Self, RftError> {
        InvalidParameter::positive("zeta_perp", zeta_perp, " N s/m^2")?;
        InvalidParameter::positive("zeta_par", zeta_par, " N s/m^2")?;
        Ok(Rft { zeta_perp, zeta_par })
    }

    /// lambda of Eqs. (10)-(11) for `helix` (infinite for a straight helix, alpha = 0).
    pub fn lambda(helix: &Helix, reading: RftLambda) -> f64 {
        let base = helix.radius() / helix.pitch_angle().sin().abs();
        match reading {
            RftLambda::Turn => 2.0 * PI * base,
            RftLambda::Radian => base,
        }
    }

    /// Eqs. (10)-(11): zeta_perp = 4 pi eta / ln(lambda/a), zeta_par = 2 pi eta / ln(lambda/a),
    /// with lambda read from the helix.
    ///
    /// # Errors
    /// A non-positive viscosity, or ln(lambda/a) <= 0.
    pub fn slender(viscosity: f64, helix: &Helix, reading: RftLambda) -> Result<Self, RftError> {
        Self::slender_lambda(viscosity, Self::lambda(helix, reading), helix.filament_radius())
    }

    /// Eqs. (10)-(11) for a given length lambda and filament radius a.
    ///
    /// # Errors
    /// A non-positive viscosity, or ln(lambda/a) <= 0.
    pub fn slender_lambda(viscosity: f64, lambda: f64, a: f64) -> Result<Self, RftError> {
        InvalidParameter::positive("viscosity", viscosity, " Pa s")?;
        let log = (lambda / a).ln();
        if !(log.is_finite() && log > 0.0) {
            return Err(RftError::NotSlender { log, lambda, filament_radius: a });
        }
        Self::new(4.0 * PI * viscosity / log, 2.0 * PI * viscosity / log)
    }

    /// Eq. (9): force per length on an element with unit tangent t moving at v relative to the
    /// fluid, K = -zeta_perp [v - (t.v) t] - zeta_par (t.v) t.
    pub fn force_density(&self, t: Vec3, v: Vec3) -> Vec3 {
        let tv = dot(t, v);
        axpy(scale(-self.zeta_perp, v), (self.zeta_perp - self.zeta_par) * tv, t)
    }

    /// Fluid streaming at `flow` past the clamped filament (filament velocity -flow relative to the
    /// fluid). Along the axis, frame components are constant (Eqs. A22-A24 corrected:
    /// K = zeta_par v (0, 2 sin alpha, cos alpha) for zeta_perp = 2 zeta_par).
    pub fn uniform_flow(&self, helix: &Helix, flow: Vec3) -> Distributed {
        let rft = *self;
        if flow[0] == 0.0 && flow[1] == 0.0 {
            let f0 = helix.frame(0.0);
            Distributed::constant(Basis::Frame, f0.to_frame(rft.force_density(f0.t, scale(-1.0, flow))))
        } else {
            let h = *helix;
            Distributed::function(Basis::Lab, move |s| rft.force_density(h.frame(s).t, scale(-1.0, flow)))
        }
    }

    /// Filament rotating at `omega` (rad/s) about the z axis, fluid at rest: v = omega z x r(s).
    /// Frame components are constant (Eqs. A25-A27: K = zeta_par omega R (0, 2 cos alpha, -sin alpha)).
    pub fn rotation(&self, helix: &Helix, omega: f64) -> Distributed {
        let f0 = helix.frame(0.0);
        let v = cross([0.0, 0.0, omega], helix.position(0.0));
        Distributed::constant(Basis::Frame, f0.to_frame(self.force_density(f0.t, v)))
    }
}

/// The 6 x 6 resistance matrix of Eq. (9) integrated over the centreline of `shape`, about the
/// point `about`: with K = -Z(t) v, Z = zeta_perp (I - t t) + zeta_par t t and
/// v = U + Omega x rho (rho = r - about),
///
/// ```text
/// R_FU = Int Z ds,   R_FW = -Int Z [rho]x ds,   R_TU = Int [rho]x Z ds,   R_TW = -Int [rho]x Z [rho]x ds
/// ```
///
/// so that (F, T) = -R (U, Omega). Symmetric (Z is), as reciprocity requires. Straight pieces
/// (rod, polyline edges) are integrated exactly by 2-point Gauss-Legendre (the integrand is
/// quadratic in s); helix and ring by 10-point panels of at most 1/16 turn.
pub fn resistance_matrix(rft: &Rft, shape: &Shape, about: Vec3) -> [[f64; 6]; 6] {
    let mut r = [[0.0; 6]; 6];
    let mut add_point = |w: f64, p: Vec3, t: Vec3| {
        let rho = sub(p, about);
        // Z and the cross-product matrix [rho]x (rows).
        let z = |i: usize, j: usize| {
            let d = if i == j { 1.0 } else { 0.0 };
            rft.zeta_perp * (d - t[i] * t[j]) + rft.zeta_par * t[i] * t[j]
        };
        let x = [[0.0, -rho[2], rho[1]], [rho[2], 0.0, -rho[0]], [-rho[1], rho[0], 0.0]];
        let mut zx = [[0.0; 3]; 3];
        let mut xz = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                zx[i][j] = (0..3).map(|k| z(i, k) * x[k][j]).sum();
                xz[i][j] = (0..3).map(|k| x[i][k] * z(k, j)).sum();
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                let xzx: f64 = (0..3).map(|k| xz[i][k] * x[k][j]).sum();
                r[i][j] += w * z(i, j);
                r[i][j + 3] -= w * zx[i][j];
                r[i + 3][j] += w * xz[i][j];
                r[i + 3][j + 3] -= w * xzx;
            }
        }
    };
    let straight = |a: Vec3, b: Vec3, add: &mut dyn FnMut(f64, Vec3, Vec3)| {
        let e = sub(b, a);
        let l = norm(e);
        let t = scale(1.0 / l, e);
        for x in [-1.0 / 3f64.sqrt(), 1.0 / 3f64.sqrt()] {
            add(0.5 * l, add3(a, scale(0.5 * (1.0 + x), e)), t);
        }
    };
    let curve = |length: f64,
                 turns: f64,
                 point: &dyn Fn(f64) -> (Vec3, Vec3),
                 add: &mut dyn FnMut(f64, Vec3, Vec3)| {
        let panels = ((16.0 * turns).ceil() as usize).max(1);
        let nodes = gauss_legendre(10);
        let h = length / panels as f64;
        for k in 0..panels {
            for &(x, w) in &nodes {
                let (p, t) = point(h * (k as f64 + 0.5 * (1.0 + x)));
                add(0.5 * h * w, p, t);
            }
        }
    };
    match shape {
        Shape::Helix { helix, .. } => {
            curve(helix.length(), helix.turns(), &|s| (helix.position(s), helix.frame(s).t), &mut add_point)
        }
        Shape::Ring { radius, .. } => {
            let ring = |s: f64| {
                let (sp, cp) = (s / radius).sin_cos();
                ([radius * cp, radius * sp, 0.0], [-sp, cp, 0.0])
            };
            curve(2.0 * PI * radius, 1.0, &ring, &mut add_point)
        }
        Shape::Straight { length } => straight(ZERO, [0.0, 0.0, *length], &mut add_point),
        Shape::Polyline { points, closed } => {
            let n = points.len();
            let m = if *closed { n } else { n.saturating_sub(1) };
            for i in 0..m {
                straight(points[i], points[(i + 1) % n], &mut add_point);
            }
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn paper_components_for_axial_flow_and_rotation() {
        for pitch in [2.4e-6, -2.4e-6, 0.5e-6] {
            let h = Helix::with_turns(0.22e-6, pitch, 4.0, 0.01e-6).unwrap();
            let rft = Rft::slender(1e-3, &h, RftLambda::Turn).unwrap();
            let (sa, ca) = h.pitch_angle().sin_cos();
            let zp = rft.zeta_par;
            let Distributed { profile: crate::loads::Profile::Constant(k), .. } =
                rft.uniform_flow(&h, [0.0, 0.0, 1e-5])
            else {
                panic!("axial flow is frame-constant")
            };
            for (a, b) in k.iter().zip([0.0, 2.0 * zp * 1e-5 * sa, zp * 1e-5 * ca]) {
                assert!((a - b).abs() < 1e-15 * zp * 1e-5);
            }
            let omega = 628.0;
            let v = omega * h.radius();
            let Distributed { profile: crate::loads::Profile::Constant(k), .. } = rft.rotation(&h, omega)
            else {
                panic!("rotation is frame-constant")
            };
            for (a, b) in k.iter().zip([0.0, 2.0 * zp * v * ca, -zp * v * sa]) {
                assert!((a - b).abs() < 1e-15 * zp * v);
            }
            // Frame components really are constant: compare against Eq. (9) at another s.
            let s = 0.37 * h.length();
            let f = h.frame(s);
            let direct = f.to_frame(rft.force_density(f.t, cross([0.0, 0.0, omega], h.position(s))));
            for i in 0..3 {
                assert!((direct[i] - k[i]).abs() < 1e-12 * zp * v);
            }
        }
    }

    #[test]
    fn coefficients_and_lambda_readings() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
        let turn = Rft::lambda(&h, RftLambda::Turn);
        assert_relative_eq!(turn, h.length() / h.turns(), max_relative = 1e-14);
        assert_relative_eq!(Rft::lambda(&h, RftLambda::Radian) * 2.0 * PI, turn, max_relative = 1e-15);
        let r = Rft::slender(1e-3, &h, RftLambda::Turn).unwrap();
        assert_relative_eq!(r.zeta_perp, 2.0 * r.zeta_par, max_relative = 1e-15);
        assert_relative_eq!(r.zeta_par, 2.0 * PI * 1e-3 / (turn / 0.01e-6).ln(), max_relative = 1e-15);
        assert!(Rft::slender(-1.0, &h, RftLambda::Turn).is_err());
        assert!(Rft::new(0.0, 1.0).is_err());
    }

    #[test]
    fn oblique_flow_is_eq9_pointwise() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 2.0, 0.01e-6).unwrap();
        let rft = Rft::new(2.0, 1.0).unwrap();
        let flow = [1.0, -2.0, 0.5];
        let k = rft.uniform_flow(&h, flow);
        let s = 0.3 * h.length();
        let t = h.frame(s).t;
        let tf = dot(t, flow);
        // Element moving at -flow: perpendicular part 2 flow_perp, parallel part 1 flow_par.
        let expect = axpy(scale(2.0, crate::numerics::vec3::sub(flow, scale(tf, t))), tf, t);
        let got = k.lab(&h, s);
        for i in 0..3 {
            assert!((got[i] - expect[i]).abs() < 1e-14);
        }
    }
}
