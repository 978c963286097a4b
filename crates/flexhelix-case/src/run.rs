//! The one path from a case to a solved result, shared by every command, the sweeps, the fuzz
//! entry and the Python bindings: the same checks, the same messages.

use crate::CaseError;
use crate::build::{self, problem_error, sbt_error};
use crate::case::{Case, Filament};
use crate::report::{ResistanceReport, SolveReport, StiffnessReport};
use flexhelix::hydro::{Model, ModelKind};
use flexhelix::inverse::{self, InverseError, Observation};
use flexhelix::{NonlinearProblem, Problem, Solution, Theory};

/// Why a case could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The case is not valid.
    #[error(transparent)]
    Case(Box<CaseError>),
    /// The case file at `path` is not valid.
    #[error("{}: {source}", .path.display())]
    File { path: std::path::PathBuf, source: Box<CaseError> },
    /// The library refused the case; the message names the case-file keys.
    #[error("{0}")]
    Invalid(String),
    /// A result that should not happen (a non-finite number): please report the case.
    #[error("{0}")]
    Internal(String),
}

impl From<CaseError> for Error {
    fn from(e: CaseError) -> Self {
        Error::Case(Box::new(e))
    }
}

impl Error {
    /// True for bad input (exit code 2 in the CLI), false for an internal failure.
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Internal(_))
    }
}

/// A solved case: the library problem(s), the solution and the report.
#[derive(Debug)]
pub struct Solved {
    /// The linear problem of a helix (None for a straight rod).
    pub problem: Option<Problem>,
    /// The geometrically exact rod's problem (`theory = "nonlinear"`, and straight rods).
    pub nonlinear: Option<NonlinearProblem>,
    pub solution: Solution,
    pub report: SolveReport,
}

/// Builds and solves a case.
///
/// # Errors
/// [`Error::Invalid`] with a keyed message for anything the library refuses;
/// [`Error::Internal`] for a non-finite result.
pub fn solve(case: &Case) -> Result<Solved, Error> {
    let straight = matches!(case.filament, Filament::Straight { .. });
    let problem = if straight { None } else { Some(build::problem(case).map_err(Error::Invalid)?) };
    let nonlinear = if straight || case.elasticity.theory == Theory::Nonlinear {
        Some(build::nonlinear(case).map_err(Error::Invalid)?)
    } else {
        None
    };
    let solution = match (&nonlinear, &problem, case.elasticity.theory) {
        (Some(n), _, Theory::Nonlinear) => n.solve(),
        (Some(n), _, Theory::Linear) => n.solve_linearised(),
        (None, Some(p), _) => p.solve(),
        (None, None, _) => return Err(Error::Internal("internal error: no rod problem was built".into())),
    }
    .map_err(|e| Error::Invalid(problem_error(case, &e)))?;
    let report = SolveReport::new(case, &solution);
    if let Some(v) = report.non_finite() {
        return Err(Error::Internal(format!(
            "internal error: a result is not finite ({v}); please report this case"
        )));
    }
    Ok(Solved { problem, nonlinear, solution, report })
}

/// The slender-body resistance matrix of the case's filament (any shape), torque about the origin.
///
/// # Errors
/// As [`solve`].
pub fn resistance(case: &Case) -> Result<ResistanceReport, Error> {
    resistance_about(case, [0.0; 3])
}

/// [`resistance`] with the torque about the point `about` (m).
///
/// # Errors
/// As [`solve`].
pub fn resistance_about(case: &Case, about: [f64; 3]) -> Result<ResistanceReport, Error> {
    let eta = case.viscosity.ok_or_else(|| {
        Error::Invalid(
            "fluid.viscosity is required for the resistance matrix; add [fluid] viscosity = \"1 mPa s\" or similar"
                .into(),
        )
    })?;
    let (shape, a) = build::shape(case).map_err(Error::Invalid)?;
    let h = &case.hydrodynamics;
    let model = Model::Sbt { segments: h.segments, collocation: h.collocation };
    let r = model.resistance_matrix(&shape, a, eta, h.rft_lambda, about).map_err(|e| {
        Error::Invalid(match e {
            flexhelix::hydro::HydroError::Sbt(e) => sbt_error(case, &e),
            e => e.to_string(),
        })
    })?;
    if r.matrix.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::Internal(
            "internal error: the resistance matrix is not finite; please report this case".into(),
        ));
    }
    Ok(ResistanceReport {
        resistance_matrix: r.matrix,
        order: ["Ux", "Uy", "Uz", "Wx", "Wy", "Wz"],
        about,
        segments: r.resolution.segments().unwrap_or(0),
        collocation: h.collocation.describe(),
        units: [["N s/m", "N s"], ["N s", "N m s"]],
    })
}

/// The bending stiffness for which the case's |dz(L)| matches an observation (C/A kept).
///
/// # Errors
/// As [`solve`], and the inverse problem's own ([`InverseError`], reworded).
pub fn stiffness(case: &Case, obs: Observation) -> Result<StiffnessReport, Error> {
    if case.elasticity.theory == Theory::Nonlinear {
        return Err(Error::Invalid(
            "elasticity.theory = \"nonlinear\": `flexhelix stiffness` fits the linear theory, in which dz(L) is \
             proportional to 1/A; remove the theory key (or set \"linear\"), or fit A with a sweep of \
             elasticity.bending_stiffness under the nonlinear theory"
                .into(),
        ));
    }
    let problem = build::problem(case).map_err(Error::Invalid)?;
    let unit = match obs {
        Observation::Extension(_) => "m",
        Observation::Slope(_) => {
            inverse::slope_unit(&problem.load).map_err(|e| Error::Invalid(e.to_string()))?.2
        }
    };
    let fit = inverse::stiffness_for(&problem, obs).map_err(|e| match e {
        InverseError::Case(p) => Error::Invalid(format!("solving the case: {}", problem_error(case, &p))),
        InverseError::AtFit { bending, source } => Error::Invalid(format!(
            "solving at the bending stiffness A = {bending:e} N m^2: {}",
            problem_error(case, &source)
        )),
        e @ InverseError::Mismatch { .. } => Error::Internal(e.to_string()),
        e => Error::Invalid(e.to_string()),
    })?;
    let r = StiffnessReport::new(case, &problem, obs, unit, &fit);
    if let Some(v) =
        [r.bending_stiffness, r.twist_stiffness, r.dz, r.small_parameter].into_iter().find(|v| !v.is_finite())
    {
        return Err(Error::Internal(format!("internal error: a result is not finite ({v})")));
    }
    Ok(r)
}

/// Whether the case runs slender-body theory for its load.
pub fn uses_sbt(case: &Case) -> bool {
    case.hydrodynamics.model == ModelKind::Sbt && case.load.is_hydrodynamic()
}
