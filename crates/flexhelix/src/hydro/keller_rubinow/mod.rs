//! Keller–Rubinow / Johnson slender-body theory, discretised on Gauss–Legendre panels.
//!
//! The filament moves with velocity U(s) relative to the fluid at infinity; K(s) is the force per
//! length the **fluid exerts on the filament** (the sign of [`crate::hydro::sbt`]). With F = -K (force on the
//! fluid), the leading-order operator of Keller & Rubinow (1976) in Johnson's (1980) form is
//!
//! ```text
//! 8 pi mu U(s) = [Lambda(s) (I + t t) + (I - 3 t t)] F(s)
//!              + Int [ (I + R R^T/|R|^2)/|R| F(s') - (I + t t)/|s - s'| F(s) ] ds',
//! R = r(s) - r(s'),  Lambda(s) = ln(4 s (L - s) / a(s)^2)          (open filament),
//! Lambda = ln(L^2 / a^2), |s - s'| < L/2 (periodic window)          (closed loop),
//! ```
//!
//! plus the rotlet couple: spin omega_t about the tangent costs the torque per length
//! N(s) = -4 pi mu a(s)^2 omega_t t (on the filament). Ends are modelled, not resolved
//! ([`Ends`]): the operator is ill-posed at scales below the radius (docs/sbt.md).
//!
//! Workflow: [`KrProblem::builder`] -> [`KrProblem`] -> [`KrSolver::new`] ->
//! [`KrSolver::solve_rigid`] / [`KrSolver::solve_velocities`] / [`KrSolver::resistance_matrix`]
//! -> [`KrSolution`].

mod curve;
mod ends;
mod operator;
mod panels;
mod problem;
mod product;
mod results;
mod solver;
mod spline;
mod structured;

pub use curve::{ArcLengthCurve, CURVATURE_SAMPLES, MAX_EDGE_RATIO, MAX_SPLINE_POINTS, MAX_TURNING_ANGLE};
pub use ends::{DEFAULT_CAP_OVER_RADIUS, Ends};
pub use panels::{MAX_ORDER, MIN_CAP_OVER_RADIUS, MIN_ORDER, MIN_SPACING_OVER_RADIUS, Panel};
pub use problem::{DEFAULT_TOLERANCE, KrProblem, KrProblemBuilder, Resolution};
pub use results::KrSolution;
pub use solver::{KrMethod, KrSolver, assemble_matrix, normalised_difference};

/// Errors of the Keller–Rubinow solver. Every variant names the offending input and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KrError {
    #[error(transparent)]
    Invalid(#[from] crate::error::InvalidParameter),
    #[error("{name} = {value:e}: {reason}")]
    BadEnds { name: &'static str, value: f64, reason: String },
    #[error(
        "{what}: a panel of {panel:e} m with {order} nodes has a mean node spacing of {spacing:.3} \
         filament radii (a = {radius:e} m), below the minimum {min_spacing} a; the Keller-Rubinow \
         operator is ill-posed at scales below the radius (its symbol changes sign), so finer \
         resolution is refused: use fewer `panels` or a lower `order`"
    )]
    TooFine { what: String, panel: f64, order: usize, spacing: f64, min_spacing: f64, radius: f64 },
    #[error("order = {order}: must be in {min}..={max} Gauss-Legendre nodes per panel")]
    BadOrder { order: usize, min: usize, max: usize },
    #[error("panels = {panels}: {reason}")]
    BadPanels { panels: usize, reason: String },
    #[error("tolerance = {value:e}: must be in [1e-12, 1e-2]")]
    BadTolerance { value: f64 },
    #[error("invalid polyline for the Keller-Rubinow spline: {reason}")]
    BadPolyline { reason: String },
    #[error(
        "filament radius a = {radius:e} m is not small against the radius of curvature \
         {curvature_radius:e} m of the centreline (need a < {max_fraction} x radius of curvature)"
    )]
    TooThick { radius: f64, curvature_radius: f64, max_fraction: f64 },
    #[error("{given} {what} given, {expected} needed (one per node, in `KrProblem::nodes` order)")]
    Count { what: &'static str, given: usize, expected: usize },
    #[error("{what} is not finite")]
    NonFinite { what: String },
    #[error("the structured solver needs a uniform helix, straight rod or ring (screw symmetry)")]
    NotScrewSymmetric,
    #[error("the Keller-Rubinow matrix is singular or not finite (pivot {index} = {pivot:e})")]
    Singular { index: usize, pivot: f64 },
    #[error(
        "GMRES stopped after {iterations} iterations at relative residual {residual:e} (> {tolerance:e})"
    )]
    NoConvergence { iterations: usize, residual: f64, tolerance: f64 },
}
