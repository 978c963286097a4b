//! The Serret-Frenet frame.

use crate::numerics::vec3::{Vec3, add, dot, scale};

/// The Serret-Frenet frame (n, b, t) at a point; the material frame (e1, e2, e3) of the
/// undeformed rod (Sec. II B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub n: Vec3,
    pub b: Vec3,
    pub t: Vec3,
}

impl Frame {
    /// Lab vector from frame components (c1 n + c2 b + c3 t).
    #[inline]
    pub fn to_lab(&self, c: Vec3) -> Vec3 {
        add(add(scale(c[0], self.n), scale(c[1], self.b)), scale(c[2], self.t))
    }
    /// Frame components (v.n, v.b, v.t) of a lab vector.
    #[inline]
    pub fn to_frame(&self, v: Vec3) -> Vec3 {
        [dot(v, self.n), dot(v, self.b), dot(v, self.t)]
    }
}
