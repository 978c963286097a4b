//! flexhelix: deformation of a flexible helical filament by viscous flow and by
//! electric or magnetic fields, after Kim & Powers, Phys. Rev. E 71, 021914 (2005).
//!
//! SI units throughout.

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod closed_form;
pub mod expm;
pub mod field;
pub mod geometry;
pub mod loads;
pub mod problem;
pub mod rft;
pub mod rod;
pub mod sbt;
pub mod units;
pub mod vec3;

pub use geometry::{Frame, GeometryError, Helix};
pub use loads::{Basis, Distributed, EndLoad, LineOfAction, LoadError, Loading, Profile};
pub use problem::{Extension, LoadCase, Model, Problem, ProblemError, Solution, Warning};
pub use rft::{Rft, RftLambda};
pub use rod::nonlinear::{LoadSet, NonlinearError, NonlinearRod, NonlinearSolution, RestShape};
pub use rod::{LinearRod, RodError, RodSolution, RodState};
