//! flexhelix: deformation of a flexible helical filament by viscous flow and by
//! electric or magnetic fields, after Kim & Powers, Phys. Rev. E 71, 021914 (2005).
//!
//! SI units throughout.

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod closed_form;
pub mod dynamics;
pub mod error;
pub mod field;
pub mod geometry;
pub mod hydro;
pub mod inverse;
pub mod loads;
pub mod numerics;
pub mod problem;
pub mod rod;
pub mod units;

pub use error::InvalidParameter;
pub use geometry::{Frame, GeometryError, Helix};
pub use hydro::Model;
pub use hydro::rft::{Rft, RftLambda};
pub use loads::{Basis, Distributed, EndLoad, LineOfAction, LoadError, Loading, Profile};
pub use problem::{
    Extension, LoadCase, NonlinearProblem, NonlinearSummary, Problem, ProblemError, Solution, Theory, Warning,
};
pub use rod::nonlinear::{LoadSet, NonlinearError, NonlinearRod, NonlinearSolution, RestShape};
pub use rod::{Deformation, LinearRod, RodError, RodSolution, RodState};
