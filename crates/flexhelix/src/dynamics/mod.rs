//! Elastohydrodynamics: overdamped motion of the geometrically exact rod in viscous flow
//! (issue 15), by implicit time stepping of the rod statics of [`crate::rod::nonlinear`].
//!
//! Inertia is negligible at these Reynolds numbers, so at every instant the rod is in force
//! and moment balance with the drag of its own motion and the applied loads:
//!
//! ```text
//! F' + K_drag(v) + K = 0,     M' + d3 x F + N_drag(w_t) + N = 0,     r' = d3,
//! K_drag = -zeta_perp [v - (t.v) t] - zeta_par (t.v) t      (RFT, Eq. 9; or SBT on the shape)
//! N_drag = -zeta_r (w.t) t,  zeta_r = 4 pi mu a^2            (spin about the tangent)
//! ```
//!
//! with v = dr/dt - u_fluid the velocity of the cross-section relative to the fluid and w its
//! angular velocity; the clamp holds r(0) and the frame at s = 0, the free end carries the
//! applied end load. The configuration lives at the fixed material points of the collocation
//! (panel ends and Gauss nodes), and an implicit step is the static problem with the extra
//! local load [`drag`] of the discrete velocity (backward Euler or BDF2, [`integrator`]),
//! solved by Newton on the collocation residual and its analytic Jacobian. No step-size limit
//! follows from the stiffness: the explicit limit zeta ds^4/A plays no role (measured in
//! docs/dynamics.md). A motor turning the clamp at Omega about the lab z axis is integrated in
//! the frame co-rotating with it (v = dr/dt + Omega z x r, w.t = spin + Omega z.t), where a steady
//! state is a fixed point of the time stepping and equals the static `rotation` solution with
//! the spin drag added.
//!
//! Nonlocal drag ([`Hydro::Nonlocal`], slender-body theory on the current shape) is *iterated*
//! within each step: every Newton iterate re-solves the slender-body problem on the iterate's
//! shape with the iterate's velocities (so the step is fully implicit in the mobility), with the
//! resistive-force Jacobian as the stand-in of its derivative.
//!
//! Builder -> problem -> simulation -> trajectory:
//!
//! ```no_run
//! use flexhelix::dynamics::{DynamicsBuilder, Drive, Hydro, Initial};
//! use flexhelix::{Helix, NonlinearRod, RestShape, Rft};
//! let helix = Helix::with_turns(0.2e-6, 2.0e-6, 4.0, 0.01e-6).unwrap();
//! let rod = NonlinearRod::new(3.5e-24, 3.5e-24).unwrap();
//! let rft = Rft::new(2.0e-3, 1.0e-3).unwrap();
//! let problem = DynamicsBuilder::new(rod, RestShape::helix(helix), Hydro::Rft(rft), 1.0)
//!     .viscosity(1e-3)
//!     .drive(Drive::Flow { velocity: [0.0, 0.0, 20e-6] })
//!     .initial(Initial::Static)
//!     .tolerance(1e-6)
//!     .build()
//!     .unwrap();
//! for snapshot in problem.simulate().unwrap() {
//!     let s = snapshot.unwrap();
//!     println!("{} {} {}", s.t, s.dz, s.elastic_energy);
//! }
//! ```

pub mod drag;
pub mod integrator;
pub mod output;
pub mod problem;
pub mod solver;

pub use drag::SpinDrag;
pub use integrator::{Method, Stepping};
pub use output::{Snapshot, Statistics, Trajectory};
pub use problem::{Drive, DynamicsBuilder, DynamicsProblem, Hydro, Initial};
pub use solver::Simulation;

use crate::rod::nonlinear::NonlinearError;

/// Errors of the dynamics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    #[error("dynamics: {name} = {value:e}: allowed {allowed}")]
    Invalid { name: &'static str, value: f64, allowed: &'static str },
    #[error(
        "dynamics: the rotational drag zeta_r of the spin needs the viscosity (zeta_r = 4 pi mu a^2) or \
         rotational_drag"
    )]
    MissingRotationalDrag,
    #[error("dynamics: not supported: {what}")]
    Unsupported { what: &'static str },
    #[error("dynamics: the initial static equilibrium: {0}")]
    Initial(NonlinearError),
    #[error("dynamics: {0}")]
    Rod(#[from] NonlinearError),
    #[error(
        "dynamics: the implicit step from t = {t:e} s with dt = {step:e} s did not converge (Newton \
         residual {residual:e} after {iterations} iterations); use a smaller time_step or the adaptive \
         tolerance"
    )]
    StepFailed { t: f64, step: f64, residual: f64, iterations: usize },
    #[error(
        "dynamics: the step fell to {step:e} s at t = {t:e} s ({reason}): the motion is faster than the \
         tolerance can follow, or the rod has no nearby equilibrium path"
    )]
    StepTooSmall { t: f64, step: f64, reason: &'static str },
    #[error("dynamics: more than {max} steps before t = {t:e} s (max_steps)")]
    TooManySteps { t: f64, max: usize },
}
