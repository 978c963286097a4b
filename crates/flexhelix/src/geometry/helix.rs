//! The undeformed helix, Eq. (1), and its Serret-Frenet frame, Eq. (2).
//!
//! r(s) = (R cos phi, R sin phi, z), phi = 2 pi z / P = sigma s, z = s cos(alpha),
//! tan(alpha) = 2 pi R / P with the signed pitch P (P < 0: left-handed, alpha < 0).

use super::{Frame, GeometryError};
use crate::error::InvalidParameter;
use crate::numerics::vec3::Vec3;
use std::f64::consts::PI;

/// A uniform circular helix about the z axis, clamped end at r(0) = (R, 0, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helix {
    radius: f64,
    pitch: f64,
    length: f64,
    filament_radius: f64,
    alpha: f64,
}

impl Helix {
    /// Helix of radius `radius` (R), signed `pitch` (P), contour `length` (L) and
    /// `filament_radius` (a). Rejects non-positive sizes, a >= R and overlapping turns.
    pub fn new(radius: f64, pitch: f64, length: f64, filament_radius: f64) -> Result<Self, GeometryError> {
        positive("radius", radius)?;
        positive("length", length)?;
        positive("filament_radius", filament_radius)?;
        if !(pitch.is_finite() && pitch != 0.0) {
            return Err(GeometryError::BadPitch { value: pitch });
        }
        if filament_radius >= radius {
            return Err(GeometryError::TooThick { filament_radius, radius });
        }
        let helix =
            Helix { radius, pitch, length, filament_radius, alpha: (2.0 * PI * radius / pitch).atan() };
        if let Some(distance) = helix.neighbour_distance()
            && distance < 2.0 * filament_radius
        {
            return Err(GeometryError::Overlap { distance, diameter: 2.0 * filament_radius });
        }
        Ok(helix)
    }

    /// Helix with a given number of turns instead of a contour length: L = 2 pi R n / |sin alpha|.
    pub fn with_turns(
        radius: f64,
        pitch: f64,
        turns: f64,
        filament_radius: f64,
    ) -> Result<Self, GeometryError> {
        if !(turns.is_finite() && turns > 0.0) {
            return Err(GeometryError::BadTurns { value: turns });
        }
        positive("radius", radius)?;
        if !(pitch.is_finite() && pitch != 0.0) {
            return Err(GeometryError::BadPitch { value: pitch });
        }
        let per_turn = (2.0 * PI * radius).hypot(pitch);
        Self::new(radius, pitch, turns * per_turn, filament_radius)
    }

    /// Helix radius R.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Signed pitch P.
    pub fn pitch(&self) -> f64 {
        self.pitch
    }
    /// Contour length L.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Filament radius a.
    pub fn filament_radius(&self) -> f64 {
        self.filament_radius
    }
    /// Signed pitch angle alpha, tan(alpha) = 2 pi R / P.
    pub fn pitch_angle(&self) -> f64 {
        self.alpha
    }
    /// Curvature kappa0 = sin^2(alpha) / R.
    pub fn curvature(&self) -> f64 {
        self.alpha.sin().powi(2) / self.radius
    }
    /// Signed torsion tau0 = sin(alpha) cos(alpha) / R.
    pub fn torsion(&self) -> f64 {
        self.alpha.sin() * self.alpha.cos() / self.radius
    }
    /// Signed sigma = sin(alpha) / R: the Darboux vector is Omega0 = kappa0 b + tau0 t = sigma z.
    pub fn sigma(&self) -> f64 {
        self.alpha.sin() / self.radius
    }
    /// Number of turns |sigma| L / (2 pi).
    pub fn turns(&self) -> f64 {
        self.sigma().abs() * self.length / (2.0 * PI)
    }
    /// Axial extent z(L) = L cos(alpha).
    pub fn axial_length(&self) -> f64 {
        self.length * self.alpha.cos()
    }
    /// Darboux vector in frame components, (0, kappa0, tau0).
    pub fn darboux_frame(&self) -> Vec3 {
        [0.0, self.curvature(), self.torsion()]
    }

    /// Centreline r(s), Eq. (1).
    pub fn position(&self, s: f64) -> Vec3 {
        let phi = self.sigma() * s;
        [self.radius * phi.cos(), self.radius * phi.sin(), s * self.alpha.cos()]
    }

    /// Frenet frame at s: n = -rho_hat, b = -cos(alpha) phi_hat + sin(alpha) z,
    /// t = cos(alpha) z + sin(alpha) phi_hat.
    pub fn frame(&self, s: f64) -> Frame {
        let (sp, cp) = (self.sigma() * s).sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        let phi_hat = [-sp, cp, 0.0];
        Frame {
            n: [-cp, -sp, 0.0],
            b: [-ca * phi_hat[0], -ca * phi_hat[1], sa],
            t: [sa * phi_hat[0], sa * phi_hat[1], ca],
        }
    }

    /// Closest approach of the centreline to its neighbouring turn, or `None` when the helix has
    /// no neighbouring turn (too short, or so open that no pair of points beyond the local
    /// neighbourhood is at a local minimum of distance).
    ///
    /// For a phase difference x the squared chord is g(x) = 2R^2 (1 - cos x) + c^2 x^2 with
    /// c = P / (2 pi). Pairs that are not local neighbours start past the first local maximum x_a
    /// of g; the neighbouring turn is the local minimum x_b (both in (pi, 2 pi), roots of
    /// g'(x)/2 = R^2 sin x + c^2 x). A helix shorter than x_b in phase ends before it: then the
    /// closest non-local pair is at its full phase extent.
    pub fn neighbour_distance(&self) -> Option<f64> {
        let r2 = self.radius * self.radius;
        let c = self.pitch / (2.0 * PI);
        let c2 = c * c;
        let k = c2 / r2;
        if k >= 1.0 {
            return None;
        }
        let dg = |x: f64| r2 * x.sin() + c2 * x;
        let g = |x: f64| 2.0 * r2 * (1.0 - x.cos()) + c2 * x * x;
        // g'' = 0 at x_m = pi + acos(k): the minimum of g' on (pi, 2 pi).
        let xm = PI + k.acos();
        if dg(xm) >= 0.0 {
            return None;
        }
        let xa = bisect(dg, PI, xm);
        let xb = bisect(dg, xm, 2.0 * PI);
        let extent = self.sigma().abs() * self.length;
        if extent <= xa { None } else { Some(g(extent.min(xb)).sqrt()) }
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), GeometryError> {
    InvalidParameter::positive(name, value, " m")?;
    Ok(())
}

/// Root of a continuous f with a sign change on [lo, hi], to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::vec3::{add, cross, dot, norm, scale, sub};
    use approx::assert_relative_eq;

    fn normal() -> Helix {
        Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap()
    }

    #[test]
    fn frame_is_orthonormal_right_handed_and_matches_derivatives() {
        for pitch in [2.4e-6, -2.4e-6, 0.5e-6, -0.3e-6] {
            let h = Helix::with_turns(0.22e-6, pitch, 2.3, 0.005e-6).unwrap();
            for i in 0..20 {
                let s = h.length() * i as f64 / 19.0;
                let f = h.frame(s);
                assert_relative_eq!(norm(f.n), 1.0, epsilon = 1e-14);
                assert_relative_eq!(norm(f.t), 1.0, epsilon = 1e-14);
                assert!(dot(f.n, f.t).abs() < 1e-14 && dot(f.n, f.b).abs() < 1e-14);
                let tn = cross(f.t, f.n);
                assert!(norm(sub(tn, f.b)) < 1e-14, "b = t x n");
                // t = dr/ds and Frenet equations, by central differences.
                let hstep = 1e-4 * h.radius();
                let d = |g: &dyn Fn(f64) -> Vec3| scale(0.5 / hstep, sub(g(s + hstep), g(s - hstep)));
                let dr = d(&|x| h.position(x));
                assert!(norm(sub(dr, f.t)) < 1e-7);
                let (k, tau) = (h.curvature(), h.torsion());
                let dt = d(&|x| h.frame(x).t);
                assert!(norm(sub(dt, scale(k, f.n))) < 1e-7 * k.max(1.0 / h.radius()));
                let db = d(&|x| h.frame(x).b);
                assert!(norm(sub(db, scale(-tau, f.n))) < 1e-7 / h.radius());
                let dn = d(&|x| h.frame(x).n);
                let expect = add(scale(-k, f.t), scale(tau, f.b));
                assert!(norm(sub(dn, expect)) < 1e-7 / h.radius());
            }
        }
    }

    #[test]
    fn derived_quantities() {
        let h = normal();
        let alpha = (2.0 * PI * 0.22 / 2.4_f64).atan();
        assert_relative_eq!(h.pitch_angle(), alpha, max_relative = 1e-15);
        assert_relative_eq!(h.turns(), 4.0, max_relative = 1e-14);
        assert_relative_eq!(h.axial_length(), 4.0 * 2.4e-6, max_relative = 1e-14);
        assert_relative_eq!(h.curvature().hypot(h.torsion()), h.sigma(), max_relative = 1e-14);
        let left = Helix::with_turns(0.22e-6, -2.4e-6, 4.0, 0.01e-6).unwrap();
        assert!(left.pitch_angle() < 0.0 && left.torsion() < 0.0 && left.sigma() < 0.0);
        assert!(left.curvature() > 0.0);
        // End of a left-handed helix is the mirror image (y -> -y) of the right-handed one.
        let (p, q) = (h.position(h.length()), left.position(left.length()));
        assert!(norm(sub(p, [q[0], -q[1], q[2]])) < 1e-18);
    }

    #[test]
    fn neighbour_distance_against_brute_force() {
        for (r, p, turns) in
            [(0.6e-6, 0.5e-6, 11.5), (0.22e-6, 2.4e-6, 4.0), (1.0, 0.3, 1.2), (1.0, -0.3, 0.9)]
        {
            let h = Helix::with_turns(r, p, turns, 1e-3 * r).unwrap();
            // Brute force over phase differences past the first local maximum of the chord.
            let extent = h.sigma().abs() * h.length();
            let chord = |x: f64| norm(sub(h.position(0.0), h.position(x / h.sigma().abs())));
            let n = 200_000;
            let mut best: Option<f64> = None;
            let mut rising = true;
            let mut prev = 0.0;
            for i in 1..=n {
                let x = extent.min(4.0 * PI) * i as f64 / n as f64;
                let d = chord(x);
                if rising && d < prev {
                    rising = false;
                }
                if !rising {
                    best = Some(best.map_or(d, |b: f64| b.min(d)));
                }
                prev = d;
            }
            match (h.neighbour_distance(), best) {
                (Some(a), Some(b)) => assert_relative_eq!(a, b, max_relative = 1e-8),
                (None, None) => {}
                other => panic!("{other:?} for {r} {p} {turns}"),
            }
        }
        // Open helix: no local minimum at all.
        assert_eq!(Helix::with_turns(1.0, 20.0, 3.0, 0.1).unwrap().neighbour_distance(), None);
    }

    #[test]
    fn invalid_geometry_is_rejected() {
        assert!(matches!(
            Helix::new(-1.0, 1.0, 1.0, 0.1),
            Err(GeometryError::Invalid(InvalidParameter { name: "radius", .. }))
        ));
        assert!(matches!(Helix::new(1.0, 0.0, 1.0, 0.1), Err(GeometryError::BadPitch { .. })));
        assert!(matches!(Helix::new(1.0, f64::NAN, 1.0, 0.1), Err(GeometryError::BadPitch { .. })));
        assert!(matches!(Helix::new(1.0, 1.0, f64::INFINITY, 0.1), Err(GeometryError::Invalid(_))));
        assert!(matches!(Helix::new(1.0, 1.0, 1.0, 1.0), Err(GeometryError::TooThick { .. })));
        assert!(matches!(Helix::with_turns(1.0, 1.0, 0.0, 0.1), Err(GeometryError::BadTurns { .. })));
        // Pitch 0.1, a = 0.06: turns 0.1 apart, diameter 0.12 -> overlap.
        assert!(matches!(Helix::with_turns(1.0, 0.1, 3.0, 0.06), Err(GeometryError::Overlap { .. })));
        assert!(Helix::with_turns(1.0, 0.1, 3.0, 0.04).is_ok());
        // Less than one turn of the same tight coil cannot overlap itself.
        assert!(Helix::with_turns(1.0, 0.1, 0.5, 0.06).is_ok());
    }
}
