//! Hydrodynamic force models: the loads the fluid puts on a filament that moves through it.
//!
//! [`Model`] is the seam: every model gives the force density for a rigid motion of the rest
//! shape (the loads of the linear theory, Sec. III) and the 6 x 6 resistance matrix of any
//! centreline. Resistive-force theory ([`rft`], local, Eq. 9), the paper's slender-body theory
//! ([`sbt`], Stokeslets and doublets on straight segments, Eqs. 17-20) and the converged
//! Keller-Rubinow/Johnson slender-body theory ([`keller_rubinow`], spectral panels) sit behind it;
//! a new model is a new module and a new variant, and every `match` on [`Model`] is exhaustive (the
//! enums are deliberately not `#[non_exhaustive]`: a new variant is a compile error wherever it
//! must be handled).

pub mod keller_rubinow;
pub mod rft;
pub mod sbt;

use crate::geometry::{CurveDiscretisation, GeometryError, Helix, Shape};
use crate::loads::{Basis, Distributed};
use crate::numerics::vec3::{Vec3, ZERO};
use keller_rubinow::{Ends, KrError, KrProblem, KrSolver};
use rft::{Rft, RftError, RftLambda};
use sbt::{Collocation, SbtError, SbtProblem, SbtSolver};

/// The model names of the case file's `hydrodynamics.model`, defined once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Resistive-force theory, Eq. (9).
    Rft,
    /// The paper's slender-body theory, Eqs. (17)-(20).
    Sbt,
    /// Keller-Rubinow/Johnson slender-body theory on spectral panels.
    KellerRubinow,
}

impl ModelKind {
    /// Every model, in the order of [`ModelKind::NAMES`].
    pub const ALL: [ModelKind; 3] = [ModelKind::Rft, ModelKind::Sbt, ModelKind::KellerRubinow];
    /// The names, as written in case files.
    pub const NAMES: &'static [&'static str] = &["rft", "sbt", "keller-rubinow"];

    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Rft => "rft",
            ModelKind::Sbt => "sbt",
            ModelKind::KellerRubinow => "keller-rubinow",
        }
    }
    /// The model of a name in [`ModelKind::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// How hydrodynamic loads are computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    /// Resistive-force theory with Eqs. (10)-(11).
    Rft,
    /// Resistive-force theory, Eq. (9), with user-given coefficients per length (N s/m^2).
    RftCoefficients { zeta_perp: f64, zeta_par: f64 },
    /// Slender-body theory (Eqs. 17-20) for the rigid helix: the force density, constant on each
    /// of N equal tangent segments, loads the rod (Sec. III B). `segments: None` chooses N
    /// inside the stable range.
    Sbt { segments: Option<usize>, collocation: Collocation },
    /// Keller-Rubinow/Johnson slender-body theory (module [`keller_rubinow`]): `ends` None means
    /// caps of 5 a; the resolution is automatic for `tolerance` unless `panels`/`order` give it.
    KellerRubinow { ends: Option<Ends>, tolerance: f64, panels: Option<usize>, order: Option<usize> },
}

/// A hydrodynamic load of the linear theory: the rest shape moving rigidly through the fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RigidMotion {
    /// Fluid streaming at `speed` along +z past the clamped filament: filament velocity -speed z
    /// relative to the fluid (Eq. 25).
    AxialFlow { speed: f64 },
    /// The filament turning at `angular_velocity` about +z, fluid at rest (Eq. 26).
    Rotation { angular_velocity: f64 },
}

impl RigidMotion {
    /// Filament velocity U and angular velocity Omega (about the origin) relative to the fluid.
    pub fn velocities(&self) -> (Vec3, Vec3) {
        match *self {
            RigidMotion::AxialFlow { speed } => ([0.0, 0.0, -speed], ZERO),
            RigidMotion::Rotation { angular_velocity } => (ZERO, [0.0, 0.0, angular_velocity]),
        }
    }
}

/// A force density (and, for models with a rotlet, a torque density) and the resolution used.
#[derive(Debug, Clone)]
pub struct ForceDensity {
    /// Force per length the fluid exerts on the filament, N/m.
    pub density: Distributed,
    /// Torque per length the fluid exerts on the filament (the rotlet of spin about the
    /// tangent), N; None for models without one.
    pub torque_density: Option<Distributed>,
    pub resolution: Resolution,
}

/// How finely a model resolved the filament.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// A local model: nothing to resolve.
    Local,
    /// Straight segments of the paper's slender-body theory.
    Segments(usize),
    /// Gauss-Legendre panels of the Keller-Rubinow model: count and nodes per panel.
    Panels { panels: usize, order: usize },
}

impl Resolution {
    /// Slender-body segments, if any.
    pub fn segments(&self) -> Option<usize> {
        match *self {
            Resolution::Segments(n) => Some(n),
            Resolution::Local | Resolution::Panels { .. } => None,
        }
    }
}

/// The 6 x 6 resistance matrix R, (F, T) = -R (U, Omega), of a filament moving rigidly through
/// fluid at rest; F and T (about `about`) are exerted by the fluid on the filament.
#[derive(Debug, Clone, PartialEq)]
pub struct Resistance {
    pub matrix: [[f64; 6]; 6],
    pub about: Vec3,
    pub resolution: Resolution,
}

/// Errors of a hydrodynamic model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HydroError {
    #[error(transparent)]
    Rft(#[from] RftError),
    #[error("slender-body theory: {0}")]
    Sbt(#[from] SbtError),
    #[error("Keller-Rubinow slender-body theory: {0}")]
    KellerRubinow(#[from] KrError),
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

impl Model {
    /// The name of the model's kind.
    pub fn kind(&self) -> ModelKind {
        match self {
            Model::Rft | Model::RftCoefficients { .. } => ModelKind::Rft,
            Model::Sbt { .. } => ModelKind::Sbt,
            Model::KellerRubinow { .. } => ModelKind::KellerRubinow,
        }
    }

    /// The resistive-force coefficients of this model: the user's, or Eqs. (10)-(11) with
    /// `viscosity` and `lambda` (the slender-body model uses them for the f normalisation).
    ///
    /// # Errors
    /// Non-positive coefficients or viscosity, no viscosity for Eqs. (10)-(11), or
    /// ln(lambda/a) <= 0.
    pub fn rft(&self, viscosity: Option<f64>, helix: &Helix, lambda: RftLambda) -> Result<Rft, RftError> {
        match *self {
            Model::RftCoefficients { zeta_perp, zeta_par } => Rft::new(zeta_perp, zeta_par),
            Model::Rft | Model::Sbt { .. } | Model::KellerRubinow { .. } => {
                Rft::slender(viscosity.ok_or(RftError::MissingViscosity)?, helix, lambda)
            }
        }
    }

    /// Force per length on the rest `helix` moving rigidly relative to the fluid (viscosity eta):
    /// RFT, Eq. (9), frame-constant (Eqs. A22-A27); slender-body theory, one value per tangent
    /// segment (lab components).
    ///
    /// # Errors
    /// The model's own (coefficients, stability of the segment count, a singular system).
    pub fn force_density(
        &self,
        helix: &Helix,
        viscosity: f64,
        lambda: RftLambda,
        motion: RigidMotion,
    ) -> Result<ForceDensity, HydroError> {
        match *self {
            Model::Rft | Model::RftCoefficients { .. } => {
                let rft = self.rft(Some(viscosity), helix, lambda)?;
                let density = match motion {
                    RigidMotion::AxialFlow { speed } => rft.uniform_flow(helix, [0.0, 0.0, speed]),
                    RigidMotion::Rotation { angular_velocity } => rft.rotation(helix, angular_velocity),
                };
                Ok(ForceDensity { density, torque_density: None, resolution: Resolution::Local })
            }
            Model::Sbt { segments, collocation } => {
                let shape = Shape::Helix { helix: *helix, discretisation: CurveDiscretisation::Tangent };
                let problem = sbt_problem(shape, helix.filament_radius(), viscosity, segments, collocation)?;
                let solver = SbtSolver::new(&problem)?;
                let (u, omega) = motion.velocities();
                let sol = solver.solve_rigid(u, omega)?;
                Ok(ForceDensity {
                    density: Distributed::piecewise(Basis::Lab, sol.force_density().to_vec()),
                    torque_density: None,
                    resolution: Resolution::Segments(problem.segments()),
                })
            }
            Model::KellerRubinow { .. } => {
                let shape = Shape::Helix { helix: *helix, discretisation: CurveDiscretisation::Tangent };
                let problem = self.kr_problem(shape, helix.filament_radius(), viscosity)?;
                let (u, omega) = motion.velocities();
                let sol = KrSolver::new(&problem)?.solve_rigid(u, omega, ZERO)?;
                let breaks = sol.breakpoints();
                let (k, n) = (sol.clone(), sol);
                Ok(ForceDensity {
                    density: Distributed::panels(Basis::Lab, breaks.clone(), move |s| k.force_density_at(s)),
                    torque_density: Some(Distributed::panels(Basis::Lab, breaks, move |s| {
                        n.torque_density_at(s)
                    })),
                    resolution: resolution_of(&problem),
                })
            }
        }
    }

    /// The Keller-Rubinow problem of a shape for this model (`self` must be
    /// [`Model::KellerRubinow`]).
    pub(crate) fn kr_problem(
        &self,
        shape: Shape,
        filament_radius: f64,
        viscosity: f64,
    ) -> Result<KrProblem, KrError> {
        let mut b = KrProblem::builder(shape, filament_radius, viscosity);
        if let Model::KellerRubinow { ends, tolerance, panels, order } = *self {
            b = b.tolerance(tolerance);
            if let Some(e) = ends {
                b = b.ends(e);
            }
            if let Some(p) = panels {
                b = b.panels(p);
            }
            if let Some(q) = order {
                b = b.order(q);
            }
        }
        b.build()
    }
}

fn resolution_of(problem: &KrProblem) -> Resolution {
    let r = problem.resolution();
    Resolution::Panels { panels: r.panels, order: r.order }
}

impl Model {
    /// The resistance matrix of `shape` (filament radius a, viscosity eta), torque about `about`.
    /// RFT integrates Eq. (9) over the centreline ([`rft::resistance_matrix`]) with the helix's
    /// lambda reading, or lambda = L for the other shapes; slender-body theory solves Eq. (20)
    /// for the six rigid modes.
    ///
    /// # Errors
    /// The model's own, as for [`Model::force_density`].
    pub fn resistance_matrix(
        &self,
        shape: &Shape,
        filament_radius: f64,
        viscosity: f64,
        lambda: RftLambda,
        about: Vec3,
    ) -> Result<Resistance, HydroError> {
        let local = |rft: Rft| Resistance {
            matrix: rft::resistance_matrix(&rft, shape, about),
            about,
            resolution: Resolution::Local,
        };
        if self.kind() == ModelKind::Rft {
            // The slender-body builders check the centreline themselves.
            if let Shape::Polyline { points, closed } = shape {
                crate::geometry::check_polyline(points, *closed, filament_radius)?;
            }
            shape.validate()?;
            let kappa = shape.max_curvature();
            if filament_radius * kappa >= 1.0 {
                return Err(GeometryError::TooThick { filament_radius, radius: 1.0 / kappa }.into());
            }
        }
        match *self {
            Model::RftCoefficients { zeta_perp, zeta_par } => Ok(local(Rft::new(zeta_perp, zeta_par)?)),
            Model::Rft => Ok(local(match shape {
                Shape::Helix { helix, .. } => Rft::slender(viscosity, helix, lambda)?,
                _ => Rft::slender_lambda(viscosity, shape.length(), filament_radius)?,
            })),
            Model::Sbt { segments, collocation } => {
                let problem = sbt_problem(shape.clone(), filament_radius, viscosity, segments, collocation)?;
                let solver = SbtSolver::new(&problem)?;
                let matrix = solver.resistance_matrix(about)?;
                Ok(Resistance { matrix, about, resolution: Resolution::Segments(problem.segments()) })
            }
            Model::KellerRubinow { .. } => {
                let problem = self.kr_problem(shape.clone(), filament_radius, viscosity)?;
                let matrix = KrSolver::new(&problem)?.resistance_matrix(about)?;
                Ok(Resistance { matrix, about, resolution: resolution_of(&problem) })
            }
        }
    }
}

/// The slender-body problem of a shape with the case's discretisation choices.
///
/// # Errors
/// Everything [`sbt::SbtProblemBuilder::build`] refuses.
pub fn sbt_problem(
    shape: Shape,
    filament_radius: f64,
    viscosity: f64,
    segments: Option<usize>,
    collocation: Collocation,
) -> Result<SbtProblem, SbtError> {
    let mut builder = SbtProblem::builder(shape, filament_radius, viscosity).collocation(collocation);
    if let Some(n) = segments {
        builder = builder.segments(n);
    }
    builder.build()
}
