//! What the integration reports: the state at each output time and the step statistics.

use crate::numerics::vec3::Vec3;

/// The rod at one output time (SI, lab frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Time t (s).
    pub t: f64,
    /// Tip position r(L, t), lab.
    pub tip_position: Vec3,
    /// r(L, t) minus the rest tip carried by the clamp (lab).
    pub tip_displacement: Vec3,
    /// Axial extension z.(r(L) - r0(L)) (m).
    pub dz: f64,
    /// Angle (rad, in [0, pi]) of the rotation taking the rest tip frame, carried by the clamp,
    /// to the tip frame: the deformation's tip rotation, in the frame of the clamp.
    pub tip_rotation_angle: f64,
    /// E = (1/2) Int A (O1^2 + (O2 - kappa0)^2) + C (O3 - tau0)^2 ds (J).
    pub elastic_energy: f64,
    /// D = -Int (K.v + N.w) ds = Int v.zeta.v + zeta_r w_t^2 ds (W), v the velocity relative to the
    /// fluid; in passive relaxation dE/dt = -D.
    pub dissipation_rate: f64,
    /// Centreline at equally spaced s (lab), `centreline_points + 1` points.
    pub centreline: Vec<Vec3>,
}

/// Counts and sizes of the steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Statistics {
    /// Accepted steps.
    pub steps: usize,
    /// Steps rejected by the error estimate.
    pub rejected: usize,
    /// Steps whose Newton iteration failed (retried with a quarter of the step).
    pub newton_failures: usize,
    /// Newton iterations (each one residual of the collocation equations).
    pub newton_iterations: usize,
    /// Fresh Jacobians factorised; the other iterations are chord iterations with a Jacobian
    /// of an earlier iterate or step.
    pub factorisations: usize,
    pub smallest_step: f64,
    pub largest_step: f64,
    /// The explicit stability limit zeta_perp ds^4 / A (s), ds the mean node spacing L / (P s).
    pub explicit_limit: f64,
    /// Largest h nu of the collocation over the accepted steps (see `Discretisation::max_turning`).
    pub turning: f64,
}

impl Statistics {
    /// Steps an explicit method at its stability limit would need for `duration`.
    pub fn explicit_steps(&self, duration: f64) -> f64 {
        duration / self.explicit_limit
    }
}

/// The outputs of a finished (or stopped) run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub snapshots: Vec<Snapshot>,
    pub statistics: Statistics,
    /// False when the output callback stopped the run before the end.
    pub completed: bool,
}
