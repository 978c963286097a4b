//! The flow kernel: the velocity a uniform force density on one straight segment induces at a
//! point. Free space (Stokeslet + potential doublet, Eqs. 17-19) is one kernel; a wall (image
//! system) would be another type behind the same trait.

use super::segment::segment_integrals;
use crate::geometry::Segment;
use crate::numerics::vec3::{Mat3, Vec3, dot};
use std::fmt;

/// Velocity at a point per unit force density on a segment.
pub trait Kernel: Send + Sync + fmt::Debug {
    /// Short name, e.g. `"free-space"`.
    fn name(&self) -> &'static str;
    /// Velocity at `x` per unit uniform force density on `src` (lab components), times
    /// -8 pi eta: u(x) = -(1/(8 pi eta)) influence K (Eq. 19).
    fn influence(&self, src: &Segment, x: Vec3, filament_radius: f64) -> Mat3;
    /// True when every rigid motion of source and target together leaves the influence unchanged
    /// in their own frames: then a screw-symmetric centreline has a block-Toeplitz matrix and the
    /// structured solver applies. A wall breaks it.
    fn is_screw_invariant(&self) -> bool;
}

/// Unbounded fluid: S_int + (a^2/2) D_int (I - e e^T) of Eqs. (17)-(19), with the potential
/// doublet D = I/r^3 - 3 y y^T/r^5 (the printed Eq. (18) has the wrong sign; docs/errata.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSpace {
    /// +1; -1 gives the printed doublet (tests only: the evidence for the sign).
    doublet_sign: f64,
}

impl Default for FreeSpace {
    fn default() -> Self {
        FreeSpace { doublet_sign: 1.0 }
    }
}

impl FreeSpace {
    /// The kernel with the printed (wrong) doublet sign, for the tests that show it wrong.
    #[cfg(test)]
    pub(crate) fn printed_doublet() -> Self {
        FreeSpace { doublet_sign: -1.0 }
    }
}

impl Kernel for FreeSpace {
    fn name(&self) -> &'static str {
        "free-space"
    }

    #[inline]
    fn influence(&self, src: &Segment, x: Vec3, filament_radius: f64) -> Mat3 {
        let half_a2 = self.doublet_sign * 0.5 * filament_radius * filament_radius;
        let si = segment_integrals(x, src.start, src.end);
        let e = src.tangent;
        let mut m = si.stokeslet;
        for i in 0..3 {
            let de = dot(si.doublet[i], e);
            for j in 0..3 {
                m[i][j] += half_a2 * (si.doublet[i][j] - de * e[j]);
            }
        }
        m
    }

    fn is_screw_invariant(&self) -> bool {
        true
    }
}
