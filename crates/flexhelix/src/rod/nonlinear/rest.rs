//! The stress-free rest shape: a helix (Eq. 1, material frame (e1, e2, e3) = (n, b, t), rest
//! Darboux vector Omega0 = (0, kappa0, tau0)) or a straight rod along +z (frame (x, y, z),
//! Omega0 = 0), optionally placed by a rigid motion (rotation about the origin, then translation).

use super::NonlinearError;
use super::rotation::{self, Quat};
use crate::geometry::{Frame, Helix};
use crate::numerics::vec3::{Vec3, add};

/// Which rest curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RestCurve {
    Helix(Helix),
    /// Straight rod of `length` along +z from the origin, filament radius a.
    Straight {
        length: f64,
        filament_radius: f64,
    },
}

/// The rest shape and its placement in the lab.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestShape {
    curve: RestCurve,
    /// Rotation of the placement (unit quaternion).
    rotation: Quat,
    /// Translation of the placement.
    origin: Vec3,
    /// Body frame at s = 0 before placement.
    q_start: Quat,
}

impl RestShape {
    /// The helix of Eq. (1), clamped at r(0) = (R, 0, 0).
    pub fn helix(helix: Helix) -> Self {
        let f = helix.frame(0.0);
        RestShape {
            curve: RestCurve::Helix(helix),
            rotation: rotation::IDENTITY,
            origin: [0.0; 3],
            q_start: rotation::from_frame([f.n, f.b, f.t]),
        }
    }

    /// A straight rod of `length` along +z from the origin, filament radius a.
    pub fn straight(length: f64, filament_radius: f64) -> Result<Self, NonlinearError> {
        for (name, value) in [("length", length), ("filament_radius", filament_radius)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(NonlinearError::NotPositive { name, value });
            }
        }
        if filament_radius >= 0.5 * length {
            return Err(NonlinearError::NotSlender { length, filament_radius });
        }
        Ok(RestShape {
            curve: RestCurve::Straight { length, filament_radius },
            rotation: rotation::IDENTITY,
            origin: [0.0; 3],
            q_start: rotation::IDENTITY,
        })
    }

    /// The same shape moved rigidly: first rotated by `rotation` (rotation vector, rad) about
    /// the origin, then translated by `translation`.
    pub fn placed(mut self, rotation: Vec3, translation: Vec3) -> Self {
        let q = rotation::from_rotation_vector(rotation);
        self.origin = add(rotation::rotate(q, self.origin), translation);
        self.rotation = rotation::mul(q, self.rotation);
        self
    }

    pub fn curve(&self) -> &RestCurve {
        &self.curve
    }
    /// Contour length L.
    pub fn length(&self) -> f64 {
        match self.curve {
            RestCurve::Helix(h) => h.length(),
            RestCurve::Straight { length, .. } => length,
        }
    }
    /// Filament radius a.
    pub fn filament_radius(&self) -> f64 {
        match self.curve {
            RestCurve::Helix(h) => h.filament_radius(),
            RestCurve::Straight { filament_radius, .. } => filament_radius,
        }
    }
    /// Rest Darboux vector in body components (0, kappa0, tau0).
    pub fn darboux(&self) -> Vec3 {
        match self.curve {
            RestCurve::Helix(h) => h.darboux_frame(),
            RestCurve::Straight { .. } => [0.0; 3],
        }
    }
    /// Unit direction of the (placed) helix axis, z for the unplaced shape.
    pub fn axis(&self) -> Vec3 {
        rotation::rotate(self.rotation, [0.0, 0.0, 1.0])
    }
    /// The (placed) origin: a point of the helix axis (the straight rod's clamped end).
    pub fn axis_origin(&self) -> Vec3 {
        self.origin
    }
    /// Rest centreline r0(s).
    pub fn position(&self, s: f64) -> Vec3 {
        let p = match self.curve {
            RestCurve::Helix(h) => h.position(s),
            RestCurve::Straight { .. } => [0.0, 0.0, s],
        };
        add(rotation::rotate(self.rotation, p), self.origin)
    }
    /// Rest material frame at s as a unit quaternion, continuous in s:
    /// q0(s) = placement q0(0) exp(s Omega0 / 2).
    pub fn quaternion(&self, s: f64) -> Quat {
        let o = self.darboux();
        let local = rotation::from_rotation_vector([s * o[0], s * o[1], s * o[2]]);
        rotation::mul(rotation::mul(self.rotation, self.q_start), local)
    }
    /// Rest material frame (e1, e2, e3) at s.
    pub fn frame(&self, s: f64) -> Frame {
        let [n, b, t] = rotation::frame(self.quaternion(s));
        Frame { n, b, t }
    }
    /// Length unit of the internal scaling: 1/|Omega0| for a helix, L for a straight rod.
    pub(crate) fn length_unit(&self) -> f64 {
        match self.curve {
            RestCurve::Helix(h) => (1.0 / h.sigma().abs()).min(h.length()),
            RestCurve::Straight { length, .. } => length,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::vec3::{norm, sub};

    #[test]
    fn quaternion_frame_is_the_frenet_frame() {
        for pitch in [2.4e-6, -2.4e-6, 0.5e-6] {
            let h = Helix::with_turns(0.22e-6, pitch, 3.3, 0.01e-6).unwrap();
            let rest = RestShape::helix(h);
            for i in 0..=20 {
                let s = h.length() * i as f64 / 20.0;
                let (f, g) = (h.frame(s), rest.frame(s));
                for (a, b) in [(f.n, g.n), (f.b, g.b), (f.t, g.t)] {
                    assert!(norm(sub(a, b)) < 1e-12, "s = {s}: {a:?} vs {b:?}");
                }
                assert!(norm(sub(h.position(s), rest.position(s))) < 1e-18);
            }
        }
    }

    #[test]
    fn placement_moves_the_frame_rigidly() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 1.5, 0.01e-6).unwrap();
        let (rot, tr) = ([0.3, -1.2, 0.7], [1e-6, 2e-6, -3e-6]);
        let placed = RestShape::helix(h).placed(rot, tr);
        let q = rotation::from_rotation_vector(rot);
        let s = 0.7 * h.length();
        let expect = add(rotation::rotate(q, h.position(s)), tr);
        assert!(norm(sub(placed.position(s), expect)) < 1e-18);
        assert!(norm(sub(placed.frame(s).t, rotation::rotate(q, h.frame(s).t))) < 1e-12);
        assert!(norm(sub(placed.axis(), rotation::rotate(q, [0.0, 0.0, 1.0]))) < 1e-15);
    }
}
