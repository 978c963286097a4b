//! The load kinds of the paper.

use crate::hydro::RigidMotion;
use crate::loads::LineOfAction;
use crate::numerics::vec3::Vec3;

/// The load kinds of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadCase {
    /// Fluid streaming at `speed` (m/s) along +z past the clamped filament (Eq. 25).
    AxialFlow { speed: f64 },
    /// Filament rotating at `angular_velocity` (rad/s) about +z, fluid at rest (Eq. 26).
    Rotation { angular_velocity: f64 },
    /// Uniform force per length (N/m) along `direction` (Eq. A37).
    Weight { force_per_length: f64, direction: Vec3 },
    /// Uniform field (V/m or T) along `direction`; chi_a in C m/V or A m/T (Eqs. 22, 27).
    Field { field: f64, susceptibility_anisotropy: f64, direction: Vec3 },
    /// End force (N) along `direction` (Eqs. 23-24), plus a dead end couple `moment` (N m, lab).
    EndForce { force: f64, line_of_action: LineOfAction, direction: Vec3, moment: Vec3 },
}

impl LoadCase {
    pub fn is_hydrodynamic(&self) -> bool {
        self.rigid_motion().is_some()
    }
    /// The rigid motion relative to the fluid of a hydrodynamic load.
    pub fn rigid_motion(&self) -> Option<RigidMotion> {
        match *self {
            LoadCase::AxialFlow { speed } => Some(RigidMotion::AxialFlow { speed }),
            LoadCase::Rotation { angular_velocity } => Some(RigidMotion::Rotation { angular_velocity }),
            LoadCase::Weight { .. } | LoadCase::Field { .. } | LoadCase::EndForce { .. } => None,
        }
    }
    /// Signed magnitude of the load (its main key: speed, angular velocity, force per length,
    /// field or force).
    pub fn magnitude(&self) -> f64 {
        match *self {
            LoadCase::AxialFlow { speed } => speed,
            LoadCase::Rotation { angular_velocity } => angular_velocity,
            LoadCase::Weight { force_per_length, .. } => force_per_length,
            LoadCase::Field { field, .. } => field,
            LoadCase::EndForce { force, .. } => force,
        }
    }
    /// The same load with magnitude `m`.
    pub fn with_magnitude(&self, m: f64) -> LoadCase {
        let mut c = *self;
        match &mut c {
            LoadCase::AxialFlow { speed } => *speed = m,
            LoadCase::Rotation { angular_velocity } => *angular_velocity = m,
            LoadCase::Weight { force_per_length, .. } => *force_per_length = m,
            LoadCase::Field { field, .. } => *field = m,
            LoadCase::EndForce { force, .. } => *force = m,
        }
        c
    }
}
