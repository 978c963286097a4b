//! Slender-body theory (SBT) of the paper, Sec. II D, Eqs. (17)-(20).
//!
//! The filament is a line of Stokeslets and potential doublets along its centreline, cut into N
//! straight segments with uniform force per length K_beta (the force the fluid exerts on the
//! filament). The flow is (Eq. 19 with the ERRATA's doublet)
//!
//! u(x) = -(1/(8 pi eta)) Sum_beta [ S_int(beta) K_beta + (a^2/2) D_int(beta) (I - e_beta e_beta^T) K_beta ],
//!
//! S_int = Int_beta [I/|y| + y y^T/|y|^3] ds (Eq. 17), D_int = Int_beta [I/|y|^3 - 3 y y^T/|y|^5] ds
//! (the divergence-free potential doublet; the printed Eq. (18) has the wrong sign), y = x - r(s).
//! No-slip at the collocation points x_alpha = r(s_alpha) + a n(s_alpha) (or averaged around the
//! circumference) gives the 3N x 3N system v = Q K of Eq. (20), solved by LU.
//!
//! Workflow: [`SbtProblem::builder`] -> [`SbtProblem`] -> [`SbtSolver::new`] (assembles and
//! factors Q once) -> [`SbtSolver::solve_rigid`] / [`SbtSolver::solve_velocities`] /
//! [`SbtSolver::resistance_matrix`] -> [`SbtSolution`].

pub mod kernel;
pub mod problem;
pub mod segment;
pub mod solver;
pub mod stability;
pub mod structured;

pub use kernel::{FreeSpace, Kernel};
pub use problem::{Collocation, SbtProblem, SbtProblemBuilder, VelocityPoint};
pub use solver::{SbtSolution, SbtSolver, SolverMethod, assemble_matrix};
pub use stability::{
    H_AUTO_OVER_A, H_MIN_OVER_A, MAX_SEGMENTS, MIN_RADIUS_RATIO, auto_segments, stable_segment_range,
};
pub use structured::is_screw_symmetric;

use crate::error::InvalidParameter;
use crate::geometry::GeometryError;

/// Errors of the SBT solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SbtError {
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error("N = {n} segments is outside the allowed range {min}..={max}: {reason}")]
    SegmentsOutOfRange { n: usize, min: usize, max: usize, reason: String },
    #[error("no segment count is allowed for this shape: {reason}")]
    NoStableSegmentCount { reason: String },
    #[error("collocation over {points} circumference points: need 2..=64 (or Collocation::Point)")]
    BadCollocation { points: usize },
    #[error(
        "filament radius a = {filament_radius:e} m is not smaller than the radius of curvature \
         {curvature_radius:e} m of the centreline"
    )]
    TooThick { filament_radius: f64, curvature_radius: f64 },
    #[error(
        "filament radius a = {filament_radius:e} m is too thin for slender-body theory in double \
         precision: it must be at least {MIN_RADIUS_RATIO:e} of the filament's size {size:e} m \
         (length or largest coordinate), i.e. >= {:e} m, or the collocation points are lost to \
         rounding", MIN_RADIUS_RATIO * size
    )]
    TooThin { filament_radius: f64, size: f64 },
    #[error(
        "the edge from point {from} to point {to} is {:.3} a long ({length:e} m), shorter than the \
         slender-body stability limit {H_MIN_OVER_A} a (a = {filament_radius:e} m); space the points \
         at least {:e} m apart or use a thinner filament", length / filament_radius,
        H_MIN_OVER_A * filament_radius
    )]
    ShortEdge { from: usize, to: usize, length: f64, filament_radius: f64 },
    #[error(
        "the shortest slender-body segment is {:.3} a, below the stability limit {H_MIN_OVER_A} a \
         (a = {filament_radius:e} m, {segments} segments)", shortest / filament_radius
    )]
    ShortSegment { shortest: f64, filament_radius: f64, segments: usize, given: bool },
    #[error("{given} velocities given, one per segment needed: {expected}")]
    VelocityCount { given: usize, expected: usize },
    #[error("{what} is not finite")]
    NonFinite { what: String },
    #[error("the structured solver needs a centreline that a screw motion maps segment to segment")]
    NotScrewSymmetric,
    #[error(
        "the collocation matrix Q is singular or not finite (pivot {index} = {pivot:e}); \
         a collocation point probably lies on another segment"
    )]
    Singular { index: usize, pivot: f64 },
}

#[cfg(test)]
mod structured_tests;
#[cfg(test)]
mod tests;
