//! A static load case as a dynamics problem: the same rest shape, rod, hydrodynamic model and
//! loads as [`NonlinearProblem`] (no second mapping), with the hydrodynamic loads turned into
//! what drives the motion.

use super::problem::{Drive, DynamicsBuilder, Hydro};
use crate::hydro::Model;
use crate::problem::{LoadCase, NonlinearProblem, ProblemError};
use crate::rod::nonlinear::{KrDrag, SbtDrag};
use std::sync::Arc;

impl DynamicsBuilder {
    /// The dynamics of `problem` over `duration` seconds: `axial-flow` streams the fluid at
    /// U z past the clamp ([`Drive::Flow`]); `rotation` turns the clamp (the motor) about the
    /// lab z axis at the angular velocity, fluid at rest ([`Drive::Motor`]); the other loads
    /// (weight, field torque of Eq. (22), end force and couple) are applied loads on the deformed
    /// shape, exactly as in [`NonlinearProblem::loads`]. The drag of the motion is the problem's
    /// model: RFT with the rest shape's coefficients (Eqs. 10-11, or the given ones), or
    /// slender-body theory (the paper's or Keller-Rubinow) re-solved on the current shape
    /// ([`Hydro::Nonlocal`]); the spin drag is
    /// zeta_r = 4 pi mu a^2 with the problem's viscosity.
    ///
    /// # Errors
    /// [`ProblemError::MissingViscosity`] without a viscosity (every motion has a drag),
    /// and the errors of [`NonlinearProblem::loads`] and of the slender-body models.
    pub fn from_problem(problem: &NonlinearProblem, duration: f64) -> Result<Self, ProblemError> {
        let eta = problem.viscosity.ok_or(ProblemError::MissingViscosity("dynamics (drag of the motion)"))?;
        let rft = problem.rft()?;
        let hydro = match problem.model {
            Model::Rft | Model::RftCoefficients { .. } => Hydro::Rft(rft),
            Model::Sbt { segments, collocation } => {
                Hydro::Nonlocal(Arc::new(SbtDrag::new(&problem.rest, eta, segments, collocation, rft)?))
            }
            Model::KellerRubinow { .. } => {
                // Re-solved on the current shape like SBT (its rotlet is a spin drag of its own;
                // the dynamics' spin drag zeta_r is the same leading-order couple).
                let rest = crate::rod::nonlinear::kr::rest_shape(&problem.rest);
                let kr = problem.model.kr_problem(rest, problem.rest.filament_radius(), eta)?;
                Hydro::Nonlocal(Arc::new(KrDrag::new(&kr, rft)?))
            }
        };
        let builder = DynamicsBuilder::new(problem.rod, problem.rest, hydro, duration).viscosity(eta);
        Ok(match problem.load {
            LoadCase::AxialFlow { speed } => builder.drive(Drive::Flow { velocity: [0.0, 0.0, speed] }),
            LoadCase::Rotation { angular_velocity } => builder.drive(Drive::Motor { angular_velocity }),
            LoadCase::Weight { .. } | LoadCase::Field { .. } | LoadCase::EndForce { .. } => {
                let (loads, lambda) = problem.loads()?;
                builder.loads(loads, lambda)
            }
        })
    }
}
