//! Geometrically exact (nonlinear) Kirchhoff rod statics of the clamped-free filament.
//!
//! Inextensible, unshearable rod with isotropic bending stiffness A, twist stiffness C and the
//! rest shape stress-free ([`RestShape`]: the helix of Eq. (1) or a straight rod). Clamped at
//! s = 0 (r and the material frame at rest), free at s = L:
//!
//! ```text
//! F' + K = 0,  M' + d3 x F + N = 0,  r' = d3,  d_i' = Omega x d_i,
//! M = A (O1 d1 + (O2 - kappa0) d2) + C (O3 - tau0) d3,
//! ```
//!
//! every load acting on the deformed configuration ([`loads`]). The frame is a unit
//! quaternion ([`rotation`]), so any rotation is fine. Discretisation: Gauss-Legendre
//! collocation with s points on P equal panels ([`Discretisation`]), order 2s at the panel
//! ends; the state lives at fixed material points (the collocation nodes). Newton with the
//! analytic Jacobian (local loads) or a local surrogate of it (nonlocal drag), the linear
//! system condensed panel by panel and solved as a banded system. Load continuation from the
//! rest state ([`NonlinearRod::solve`]), pseudo-arclength continuation with fold and
//! bifurcation detection ([`NonlinearRod::continuation`]). docs/nonlinear.md gives the method,
//! its tolerance and the measured errors.

pub mod collocation;
pub mod contact;
pub mod continuation;
mod deformation;
pub mod elliptic;
pub mod gauss;
pub mod hydro;
pub mod kr;
mod linalg;
mod linearised;
pub mod loads;
pub mod rest;
pub mod rotation;
pub mod solution;
pub mod solver;
mod stage;
pub(crate) mod system;

pub use collocation::Discretisation;
pub use continuation::{Branch, BranchPoint, ContinuationOptions, CriticalKind, CriticalPoint};
pub use hydro::{CubicSpline, NonlocalHydro, NonlocalLoad, SbtDrag, ShapeView};
pub use kr::{KrDrag, RotletTorque};
pub use loads::{
    DeadForce, EndLoad, FieldTorque, LineOfAction, LocalLoad, LocalValue, Motion, Node, RftDrag, Scaling,
};
pub use rest::{RestCurve, RestShape};
pub use solution::{NonlinearSolution, NonlinearWarning, SolverStats, TipState};
pub use solver::{LoadSet, NonlinearRod};

/// Errors of the nonlinear rod.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NonlinearError {
    #[error("{name} = {value:e}: must be positive and finite")]
    NotPositive { name: &'static str, value: f64 },
    #[error(
        "straight rod of length {length:e} m with filament radius {filament_radius:e} m: the rod must be \
         slender (a < L/2)"
    )]
    NotSlender { length: f64, filament_radius: f64 },
    #[error("discretisation {name} = {value}: allowed {allowed}")]
    BadDiscretisation { name: &'static str, value: f64, allowed: &'static str },
    #[error("{name} = {value:e}: {reason}")]
    BadInput { name: &'static str, value: f64, reason: &'static str },
    #[error(
        "the Newton Jacobian is singular at load parameter {lambda:e} (exactly at a fold or bifurcation)"
    )]
    SingularJacobian { lambda: f64 },
    #[error("{what} is not finite at s = {s:e} m: the iterate diverged")]
    NotFinite { what: &'static str, s: f64 },
    #[error("the eigenvalues of the shooting matrix did not converge")]
    Eigenvalues,
    #[error(
        "no equilibrium found: load continuation reached load parameter {reached:e} of {target:e} \
         (step {step:e} too small; last Newton residual {residual:e} after {iterations} iterations); \
         the load may exceed a fold (limit load) of the branch: use continuation"
    )]
    NoConvergence { target: f64, reached: f64, step: f64, residual: f64, iterations: usize },
    #[error(
        "continuation stopped at load parameter {reached:e} (target {target:e}) after {points} points: \
         the corrector failed with arclength step {step:e}"
    )]
    ContinuationFailed { target: f64, reached: f64, points: usize, step: f64 },
    #[error(
        "self-contact: the points s = {s1:e} m and s = {s2:e} m are {distance:e} m apart, less than the \
         filament diameter {diameter:e} m (no contact model)"
    )]
    SelfContact { s1: f64, s2: f64, distance: f64, diameter: f64 },
    #[error(
        "the deformed rod needs {needed} panels for the discretisation tolerance, more than the allowed \
         {max} (Discretisation::max_panels)"
    )]
    TooManyPanels { needed: usize, max: usize },
    #[error("slender-body theory on the deformed shape: {0}")]
    Sbt(#[from] crate::hydro::sbt::SbtError),
    #[error("Keller-Rubinow slender-body theory on the deformed shape: {0}")]
    KellerRubinow(#[from] crate::hydro::keller_rubinow::KrError),
}

#[cfg(test)]
mod tests;
