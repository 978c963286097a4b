//! From a case to library problems, and library errors reworded with the case-file keys.

use crate::case::{Case, Filament, HelixExtent, Load};
use flexhelix::geometry::{CurveDiscretisation, GeometryError, Helix, Shape};
use flexhelix::hydro::sbt::{H_MIN_OVER_A, SbtError};
use flexhelix::hydro::{Model, ModelKind};
use flexhelix::{LinearRod, LoadCase, NonlinearProblem, NonlinearRod, Problem, ProblemError, RestShape};

/// The case's helix (an error naming the shape for other shapes).
///
/// # Errors
/// The helix's geometry errors, naming the keys.
pub fn helix(case: &Case) -> Result<Helix, String> {
    match &case.filament {
        Filament::Helix { radius, pitch, extent, filament_radius } => match extent {
            HelixExtent::Turns(n) => Helix::with_turns(*radius, *pitch, *n, *filament_radius),
            HelixExtent::Length(l) => Helix::new(*radius, *pitch, *l, *filament_radius),
        }
        .map_err(|e| match e {
            GeometryError::Overlap { .. } => format!(
                "filament.pitch = {pitch:e} m with filament.filament_radius = {filament_radius:e} m: {e}"
            ),
            GeometryError::Invalid(flexhelix::InvalidParameter { name: "length", value, .. }) => match extent
            {
                HelixExtent::Turns(n) => format!(
                    "filament.turns = {n:e} with filament.radius = {radius:e} m and filament.pitch = \
                     {pitch:e} m: the contour length L = turns x sqrt((2 pi R)^2 + P^2) = {value:e} m \
                     must be positive and finite"
                ),
                HelixExtent::Length(_) => format!("[filament] {e}"),
            },
            GeometryError::TooThick { filament_radius, radius } => format!(
                "filament.filament_radius = {filament_radius:e} m is not smaller than filament.radius = \
                 {radius:e} m: the filament must be thinner than the coil (a < R)"
            ),
            e => format!("[filament] {e}"),
        }),
        other => Err(format!(
            "filament.shape = \"{}\": the linear rod solver handles helices only (straight rods go through the \
             nonlinear rod's linearisation); use `flexhelix resistance` for other shapes",
            other.shape_name()
        )),
    }
}

/// The hydrodynamic model of the case.
pub fn model(case: &Case) -> Model {
    let h = &case.hydrodynamics;
    match h.model {
        ModelKind::Rft => match h.rft_coefficients {
            Some((zeta_perp, zeta_par)) => Model::RftCoefficients { zeta_perp, zeta_par },
            None => Model::Rft,
        },
        ModelKind::Sbt => Model::Sbt { segments: h.segments, collocation: h.collocation },
        ModelKind::KellerRubinow => {
            Model::KellerRubinow { ends: h.ends, tolerance: h.tolerance, panels: h.panels, order: h.order }
        }
    }
}

/// The library load case of a case.
pub fn load_case(case: &Case) -> LoadCase {
    match case.load {
        Load::AxialFlow { speed } => LoadCase::AxialFlow { speed },
        Load::Rotation { angular_velocity } => LoadCase::Rotation { angular_velocity },
        Load::Weight { force_per_length, direction } => LoadCase::Weight { force_per_length, direction },
        Load::Field { field, susceptibility_anisotropy, direction, .. } => {
            LoadCase::Field { field, susceptibility_anisotropy, direction }
        }
        Load::EndForce { force, line_of_action, direction, moment } => {
            LoadCase::EndForce { force, line_of_action, direction, moment }
        }
    }
}

/// The library problem of a case (the linear theory on a helix).
///
/// # Errors
/// The helix's and the rod's parameter errors, naming the keys.
pub fn problem(case: &Case) -> Result<Problem, String> {
    let helix = helix(case)?;
    let rod = LinearRod::new(case.elasticity.bending_stiffness, case.elasticity.twist_stiffness)
        .map_err(|e| format!("[elasticity] {e}"))?;
    Ok(Problem {
        helix,
        rod,
        viscosity: case.viscosity,
        load: load_case(case),
        model: model(case),
        rft_lambda: case.hydrodynamics.rft_lambda,
    })
}

/// The geometrically exact rod's problem of a case: a helix or a straight rod (used for
/// `theory = "nonlinear"`, and for the straight rod's linear theory).
///
/// # Errors
/// The shape's and the rod's parameter errors, naming the keys.
pub fn nonlinear(case: &Case) -> Result<NonlinearProblem, String> {
    let rest = match &case.filament {
        Filament::Straight { length, filament_radius } => RestShape::straight(*length, *filament_radius)
            .map_err(|e| {
                format!(
                    "filament.length = {length:e} m, filament.filament_radius = {filament_radius:e} m: {e}"
                )
            })?,
        Filament::Helix { .. } => RestShape::helix(helix(case)?),
        other => {
            return Err(format!(
                "filament.shape = \"{}\": the rod solvers take helices and straight rods; use `flexhelix resistance` for other shapes",
                other.shape_name()
            ));
        }
    };
    let rod = NonlinearRod::new(case.elasticity.bending_stiffness, case.elasticity.twist_stiffness)
        .map_err(|e| format!("[elasticity] {e}"))?;
    Ok(NonlinearProblem {
        rest,
        rod,
        viscosity: case.viscosity,
        load: load_case(case),
        model: model(case),
        rft_lambda: case.hydrodynamics.rft_lambda,
    })
}

/// The centreline shape of the case's filament and its radius a.
///
/// # Errors
/// The helix's geometry errors, naming the keys.
pub fn shape(case: &Case) -> Result<(Shape, f64), String> {
    Ok(match &case.filament {
        Filament::Helix { filament_radius, .. } => (
            Shape::Helix { helix: helix(case)?, discretisation: CurveDiscretisation::Tangent },
            *filament_radius,
        ),
        Filament::Straight { length, filament_radius } => {
            (Shape::Straight { length: *length }, *filament_radius)
        }
        Filament::Ring { radius, filament_radius } => {
            (Shape::Ring { radius: *radius, discretisation: CurveDiscretisation::Tangent }, *filament_radius)
        }
        Filament::Polyline { points, closed, filament_radius } => {
            (Shape::Polyline { points: points.clone(), closed: *closed }, *filament_radius)
        }
    })
}

/// The message of a library problem error, naming the case-file keys it is about.
pub fn problem_error(case: &Case, e: &ProblemError) -> String {
    match e {
        // One wording for every command: `resistance` reports the same errors through sbt_error.
        ProblemError::Sbt(e) => sbt_error(case, e),
        ProblemError::Nonlinear(flexhelix::NonlinearError::Sbt(e)) => sbt_error(case, e),
        ProblemError::Nonlinear(e) => format!("elasticity.theory = \"nonlinear\": {e}"),
        e @ ProblemError::NotOnDeformedShape { .. } => format!(
            "hydrodynamics.model = \"{}\" with elasticity.theory = \"nonlinear\": {e}",
            case.hydrodynamics.model.name()
        ),
        ProblemError::TooLong { .. } => match &case.filament {
            Filament::Helix { extent: HelixExtent::Turns(n), .. } => format!("filament.turns = {n}: {e}"),
            Filament::Helix { extent: HelixExtent::Length(l), .. } => {
                format!("filament.length = {l:e} m: {e}")
            }
            _ => e.to_string(),
        },
        e => e.to_string(),
    }
}

/// The message of a slender-body error, naming the case-file keys it is about.
pub fn sbt_error(case: &Case, e: &SbtError) -> String {
    let a = case.filament.filament_radius();
    match e {
        SbtError::SegmentsOutOfRange { n, min, max, reason } if case.hydrodynamics.segments.is_some() => {
            format!(
                "hydrodynamics.segments = {n}: outside the allowed range {min}..={max} for this filament and \
                 filament_radius ({reason})"
            )
        }
        SbtError::SegmentsOutOfRange { .. } => {
            format!("slender-body theory with filament.filament_radius = {a:e} m: {e}")
        }
        SbtError::NoStableSegmentCount { reason } => {
            format!("hydrodynamics.model = \"sbt\": no segment count is allowed for this filament: {reason}")
        }
        SbtError::TooThick { filament_radius, curvature_radius } => format!(
            "filament.filament_radius = {filament_radius:e} m is not smaller than the radius of curvature \
             {curvature_radius:e} m of the centreline{}: the filament must be thinner than its bend \
             (a < 1/kappa)",
            if matches!(case.filament, Filament::Ring { .. }) { " (filament.radius)" } else { "" }
        ),
        SbtError::TooThin { filament_radius, size } => format!(
            "filament.filament_radius = {filament_radius:e} m is too thin for slender-body theory in double \
             precision: it must be at least {:e} of the filament's size {size:e} m (length or largest \
             coordinate), i.e. >= {:e} m, or the collocation points are lost to rounding; use a thicker \
             filament.filament_radius or hydrodynamics.model = \"rft\"",
            flexhelix::hydro::sbt::MIN_RADIUS_RATIO,
            flexhelix::hydro::sbt::MIN_RADIUS_RATIO * size
        ),
        SbtError::ShortEdge { from, to, length, filament_radius } => format!(
            "filament.points: the edge from point {from} to point {to} is {:.3} a long ({length:e} m), shorter \
             than the slender-body stability limit {H_MIN_OVER_A} a (a = filament.filament_radius = \
             {filament_radius:e} m); space the points at least {:e} m apart or use a thinner filament",
            length / filament_radius,
            H_MIN_OVER_A * filament_radius
        ),
        SbtError::ShortSegment { shortest, filament_radius, segments, given } => format!(
            "the shortest slender-body segment is {:.3} a, below the stability limit {H_MIN_OVER_A} a \
             (a = filament.filament_radius = {filament_radius:e} m, {segments} segments){}",
            shortest / filament_radius,
            match (&case.filament, *given) {
                (Filament::Polyline { points, closed, .. }, _) => format!(
                    ": give fewer hydrodynamics.segments, e.g. {} (one per edge, each edge is long enough)",
                    if *closed { points.len() } else { points.len() - 1 }
                ),
                (_, true) => ": give fewer hydrodynamics.segments".to_string(),
                (_, false) => ": give hydrodynamics.segments explicitly (fewer)".to_string(),
            }
        ),
        SbtError::Geometry(GeometryError::PolylineSelfCrossing { first, second, distance, diameter }) => {
            format!(
                "filament.points: the edges from point {first} and from point {second} come within \
                 {distance:e} m, less than the filament diameter 2a = {diameter:e} m (a = \
                 filament.filament_radius): the filament would pass through itself"
            )
        }
        SbtError::Geometry(
            g @ (GeometryError::PolylineKink { .. }
            | GeometryError::PolylineTooLarge { .. }
            | GeometryError::BadPolyline { .. }),
        ) => format!("filament.points: {g}"),
        e => format!("slender-body theory: {e}"),
    }
}
