//! The one path from a case to a solved result, shared by every command, the sweeps, the fuzz
//! entry and the Python bindings: the same checks, the same messages.

use crate::CaseError;
use crate::build::{self, kr_error, problem_error, sbt_error};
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
    /// [`Options::strict`]: the run produced warnings, and strict mode makes each an error.
    #[error("strict mode: {} warning{} treated as error{}: {}", .0.len(), plural(.0.len()), plural(.0.len()), .0.join("; "))]
    Strict(Vec<String>),
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// How a case is run, the same for the command line, sweeps and the Python bindings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Options {
    /// Every warning (the case's own, and the solver's) is an error ([`Error::Strict`]): the
    /// command line's `--strict`, Python's `strict=True`.
    pub strict: bool,
    /// The input is a program's (Python dicts and arrays): its floats are SI by convention, so
    /// the bare-number warnings of a hand-written case file are not given (sweeps).
    pub si_floats: bool,
}

impl Options {
    pub const STRICT: Options = Options { strict: true, si_floats: false };

    /// `Ok(())`, or in strict mode [`Error::Strict`] if there is any warning.
    ///
    /// # Errors
    /// [`Error::Strict`] with every warning.
    pub fn check(&self, warnings: &[String]) -> Result<(), Error> {
        if self.strict && !warnings.is_empty() {
            return Err(Error::Strict(warnings.to_vec()));
        }
        Ok(())
    }
}

/// The case's own warnings, as text, ahead of `more`.
pub(crate) fn with_case_warnings(case: &Case, more: Vec<String>) -> Vec<String> {
    case.warnings.iter().map(ToString::to_string).chain(more).collect()
}

/// |dz/L| above this is a warning of its own: the extension is longer than the filament.
pub const MAX_PLAUSIBLE_DZ_OVER_L: f64 = 1.0;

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
    solve_with(case, Options::default())
}

/// [`solve`] with [`Options`].
///
/// # Errors
/// As [`solve`], and [`Error::Strict`].
pub fn solve_with(case: &Case, options: Options) -> Result<Solved, Error> {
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
    let mut report = SolveReport::new(case, &solution);
    if let Some(v) = report.non_finite() {
        return Err(Error::Internal(format!(
            "internal error: a result is not finite ({v}); please report this case"
        )));
    }
    let mut more = Vec::new();
    let dz_l = report.extension.dz_over_length;
    if dz_l.abs() > MAX_PLAUSIBLE_DZ_OVER_L {
        more.push(format!(
            "dz/L = {}: the extension is longer than the filament, far outside linear theory (it needs \
             |dz/L| << 1); check the units of the inputs (a bare number is SI)",
            crate::sweep::shortest(dz_l)
        ));
    }
    more.append(&mut report.warnings);
    report.warnings = with_case_warnings(case, more);
    options.check(&report.warnings)?;
    Ok(Solved { problem, nonlinear, solution, report })
}

/// The slender-body resistance matrix of the case's filament (any shape), torque about the origin.
///
/// # Errors
/// As [`solve`].
pub fn resistance(case: &Case) -> Result<ResistanceReport, Error> {
    resistance_with(case, Options::default())
}

/// [`resistance`] with the torque about the point `about` (m).
///
/// # Errors
/// As [`solve`].
pub fn resistance_about(case: &Case, about: [f64; 3]) -> Result<ResistanceReport, Error> {
    resistance_about_with(case, about, Options::default())
}

/// [`resistance`] with [`Options`].
///
/// # Errors
/// As [`solve`], and [`Error::Strict`].
pub fn resistance_with(case: &Case, options: Options) -> Result<ResistanceReport, Error> {
    resistance_about_with(case, [0.0; 3], options)
}

/// [`resistance_about`] with [`Options`].
///
/// # Errors
/// As [`solve`], and [`Error::Strict`].
pub fn resistance_about_with(
    case: &Case,
    about: [f64; 3],
    options: Options,
) -> Result<ResistanceReport, Error> {
    let eta = case.viscosity.ok_or_else(|| {
        Error::Invalid(
            "fluid.viscosity is required for the resistance matrix; add [fluid] viscosity = \"1 mPa s\" or similar"
                .into(),
        )
    })?;
    let (shape, a) = build::shape(case).map_err(Error::Invalid)?;
    let h = &case.hydrodynamics;
    let model = build::model(case);
    let r = model.resistance_matrix(&shape, a, eta, h.rft_lambda, about).map_err(|e| {
        Error::Invalid(match e {
            flexhelix::hydro::HydroError::Sbt(e) => sbt_error(case, &e),
            flexhelix::hydro::HydroError::Geometry(e) => build::geometry_error(&e),
            flexhelix::hydro::HydroError::KellerRubinow(e) => kr_error(case, &e),
            e => e.to_string(),
        })
    })?;
    if r.matrix.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::Internal(
            "internal error: the resistance matrix is not finite; please report this case".into(),
        ));
    }
    let mut more = Vec::new();
    if let Some(w) = rotlet_warning(&r.matrix, &model) {
        more.push(w);
    }
    let report = ResistanceReport {
        resistance_matrix: r.matrix,
        order: ["Ux", "Uy", "Uz", "Wx", "Wy", "Wz"],
        about,
        segments: r.resolution.segments(),
        collocation: r.resolution.segments().map(|_| h.collocation.describe()),
        units: [["N s/m", "N s"], ["N s", "N m s"]],
        model: model.kind().name().into(),
        keller_rubinow: crate::report::KrReport::new(case, r.resolution),
        rft_lambda: h.rft_lambda.name().into(),
        warnings: with_case_warnings(case, more),
    };
    options.check(&report.warnings)?;
    Ok(report)
}

/// A rotational diagonal entry of R that is zero (relative to the largest one): the filament
/// spinning about an axis along which it is straight, e.g. a straight rod about its own axis.
/// Neither RFT nor the paper's slender-body theory has a rotlet, so that torque is missing, not
/// zero; say so.
fn rotlet_warning(m: &[[f64; 6]; 6], model: &Model) -> Option<String> {
    let largest = (3..6).map(|i| m[i][i].abs()).fold(0.0, f64::max);
    let axes = ["Wx", "Wy", "Wz"];
    let zero: Vec<&str> = (3..6).filter(|&i| m[i][i].abs() <= 1e-9 * largest).map(|i| axes[i - 3]).collect();
    if zero.is_empty() || largest == 0.0 {
        return None;
    }
    let which = match model.kind() {
        ModelKind::Rft => "resistive-force theory (Eq. 9) has no torque per length",
        ModelKind::Sbt => {
            "the paper's slender-body theory (Stokeslets and doublets, Eqs. 17-20) has no rotlet"
        }
        // Its rotlet gives the spin torque, so a zero entry is not expected; say what is missing.
        ModelKind::KellerRubinow => "the Keller-Rubinow model resolved no torque for it",
    };
    Some(format!(
        "the torque for spinning about {} is zero because {which}: the filament is straight along that \
         axis, so it feels only the rotlet torque of its own spin, 4 pi eta a^2 per length (a cylinder), \
         which this model leaves out; the entry is missing, not zero",
        zero.join(", ")
    ))
}

/// The bending stiffness for which the case's |dz(L)| matches an observation (C/A kept).
///
/// # Errors
/// As [`solve`], and the inverse problem's own ([`InverseError`], reworded).
pub fn stiffness(case: &Case, obs: Observation) -> Result<StiffnessReport, Error> {
    stiffness_with(case, obs, Options::default())
}

/// [`stiffness`] with [`Options`].
///
/// # Errors
/// As [`stiffness`], and [`Error::Strict`].
pub fn stiffness_with(case: &Case, obs: Observation, options: Options) -> Result<StiffnessReport, Error> {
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
    let mut r = StiffnessReport::new(case, &problem, obs, unit, &fit);
    if let Some(v) =
        [r.bending_stiffness, r.twist_stiffness, r.dz, r.small_parameter].into_iter().find(|v| !v.is_finite())
    {
        return Err(Error::Internal(format!("internal error: a result is not finite ({v})")));
    }
    r.warnings = with_case_warnings(case, std::mem::take(&mut r.warnings));
    options.check(&r.warnings)?;
    Ok(r)
}

/// Whether the case runs slender-body theory for its load.
pub fn uses_sbt(case: &Case) -> bool {
    case.hydrodynamics.model == ModelKind::Sbt && case.load.is_hydrodynamic()
}
