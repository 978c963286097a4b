//! `flexhelix solve`: a case file in, the extension and totals out.

use crate::case::{self, Case, Filament, HelixExtent, Load};
use crate::output::{UserError, si, sig, vec};
use flexhelix::sbt::SbtError;
use flexhelix::{
    GeometryError, Helix, LineOfAction, LinearRod, LoadCase, Model, Problem, ProblemError, RftLambda,
    Solution,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The `--json` document (a contract: fields may be added, never renamed or dropped).
#[derive(Debug, Serialize)]
pub struct SolveReport {
    pub filament: FilamentReport,
    pub extension: ExtensionReport,
    pub small_parameter: f64,
    pub hydrodynamic_force: [f64; 3],
    pub hydrodynamic_torque: [f64; 3],
    pub warnings: Vec<String>,
    pub load: String,
    pub model: String,
    pub rft_lambda: String,
    /// Slender-body segments (null for RFT and non-hydrodynamic loads).
    pub segments: Option<usize>,
    /// Slender-body collocation, "point" or "averaged" (null unless SBT was used).
    pub collocation: Option<String>,
    pub units: BTreeMap<&'static str, &'static str>,
}

#[derive(Debug, Serialize)]
pub struct FilamentReport {
    pub pitch_angle: f64,
    pub contour_length: f64,
    pub curvature: f64,
    pub torsion: f64,
    pub turns: f64,
    pub radius: f64,
    pub pitch: f64,
    pub filament_radius: f64,
}

#[derive(Debug, Serialize)]
pub struct ExtensionReport {
    pub dz: f64,
    pub dz_over_length: f64,
    pub f: f64,
}

/// The helix of a case (an error naming the shape for other shapes).
pub fn helix(case: &Case) -> Result<Helix, UserError> {
    match &case.filament {
        Filament::Helix { radius, pitch, extent, filament_radius } => match extent {
            HelixExtent::Turns(n) => Helix::with_turns(*radius, *pitch, *n, *filament_radius),
            HelixExtent::Length(l) => Helix::new(*radius, *pitch, *l, *filament_radius),
        }
        .map_err(|e| {
            UserError(match e {
                GeometryError::Overlap { .. } => format!(
                    "filament.pitch = {pitch:e} m with filament.filament_radius = {filament_radius:e} m: {e}"
                ),
                GeometryError::NotPositive { name: "length", value } => match extent {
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
            })
        }),
        other => Err(UserError(format!(
            "filament.shape = \"{}\": the rod solver handles helices only; use `flexhelix resistance` for other shapes",
            other.shape_name()
        ))),
    }
}

/// Build the library problem from a parsed case.
pub fn problem(case: &Case) -> Result<Problem, UserError> {
    let helix = helix(case)?;
    let rod = LinearRod::new(case.elasticity.bending_stiffness, case.elasticity.twist_stiffness)
        .map_err(|e| UserError(format!("[elasticity] {e}")))?;
    let load = match case.load {
        Load::AxialFlow { speed } => LoadCase::AxialFlow { speed },
        Load::Rotation { angular_velocity } => LoadCase::Rotation { angular_velocity },
        Load::Weight { force_per_length, direction } => LoadCase::Weight { force_per_length, direction },
        Load::Field { field, susceptibility_anisotropy, direction, .. } => {
            LoadCase::Field { field, susceptibility_anisotropy, direction }
        }
        Load::EndForce { force, line_of_action, direction } => LoadCase::EndForce {
            force,
            line_of_action: match line_of_action {
                case::LineOfAction::Axis => LineOfAction::Axis,
                case::LineOfAction::Tip => LineOfAction::Tip,
            },
            direction,
        },
    };
    let rft_lambda = match case.hydrodynamics.rft_lambda {
        case::RftLambda::Turn => RftLambda::Turn,
        case::RftLambda::Radian => RftLambda::Radian,
    };
    let model = match case.hydrodynamics.model {
        case::Model::Rft => match case.hydrodynamics.rft_coefficients {
            Some((zeta_perp, zeta_par)) => Model::RftCoefficients { zeta_perp, zeta_par },
            None => Model::Rft,
        },
        case::Model::Sbt => Model::Sbt {
            segments: case.hydrodynamics.segments,
            collocation: collocation(case.hydrodynamics.collocation),
        },
    };
    Ok(Problem { helix, rod, viscosity: case.viscosity, load, model, rft_lambda })
}

/// Solve `p` (built from `case` by [`problem`]), with errors that name the case-file keys.
pub fn solve_case(case: &Case, p: &Problem) -> Result<Solution, UserError> {
    if case.hydrodynamics.model == case::Model::Sbt && case.load.is_hydrodynamic() {
        let shape = flexhelix::sbt::Shape::Helix {
            helix: p.helix,
            discretisation: flexhelix::sbt::CurveDiscretisation::Tangent,
        };
        crate::resistance::check_sbt_scale(&shape, p.helix.filament_radius())?;
    }
    p.solve().map_err(|e| UserError(problem_error(case, &e)))
}

/// The message of a library error, naming the case-file key it is about where there is one.
pub fn problem_error(case: &Case, e: &ProblemError) -> String {
    match e {
        ProblemError::Sbt(SbtError::SegmentsOutOfRange { n, min, max, reason }) => {
            match case.hydrodynamics.segments {
                Some(_) => format!(
                    "hydrodynamics.segments = {n}: outside the allowed range {min}..={max} for this helix and \
                     filament_radius ({reason})"
                ),
                None => format!("hydrodynamics.model = \"sbt\": {e}"),
            }
        }
        ProblemError::Sbt(SbtError::NoStableSegmentCount { reason }) => format!(
            "hydrodynamics.model = \"sbt\": no segment count is stable for this helix ({reason}); use a \
             thinner filament_radius or model = \"rft\""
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

/// Points averaged around the circumference for `collocation = "averaged"`.
pub const AVERAGED_POINTS: usize = 8;

pub fn collocation(c: case::Collocation) -> flexhelix::sbt::Collocation {
    match c {
        case::Collocation::Point => flexhelix::sbt::Collocation::Point,
        case::Collocation::Averaged => flexhelix::sbt::Collocation::Averaged { points: AVERAGED_POINTS },
    }
}

pub fn report(case: &Case, p: &Problem, sol: &Solution) -> SolveReport {
    let h = &p.helix;
    let units = BTreeMap::from([
        ("lengths", "m"),
        ("angles", "rad"),
        ("curvature, torsion", "1/m"),
        ("force", "N"),
        ("torque", "N m"),
        ("f, small_parameter, dz_over_length, turns", "1"),
    ]);
    SolveReport {
        filament: FilamentReport {
            pitch_angle: h.pitch_angle(),
            contour_length: h.length(),
            curvature: h.curvature(),
            torsion: h.torsion(),
            turns: h.turns(),
            radius: h.radius(),
            pitch: h.pitch(),
            filament_radius: h.filament_radius(),
        },
        extension: ExtensionReport {
            dz: sol.extension.dz,
            dz_over_length: sol.extension.dz_over_length,
            f: sol.extension.f,
        },
        small_parameter: sol.small_parameter,
        hydrodynamic_force: sol.hydrodynamic_force,
        hydrodynamic_torque: sol.hydrodynamic_torque,
        warnings: sol.warnings.iter().map(|w| w.to_string()).collect(),
        load: case.load.kind_name().into(),
        model: case.hydrodynamics.model.name().into(),
        rft_lambda: case.hydrodynamics.rft_lambda.name().into(),
        segments: sol.segments,
        collocation: sol.segments.map(|_| match case.hydrodynamics.collocation {
            case::Collocation::Point => "point".to_string(),
            case::Collocation::Averaged => format!("averaged ({AVERAGED_POINTS} points)"),
        }),
        units,
    }
}

/// Every number in the report must be finite; otherwise it is an internal failure.
pub fn check_finite(r: &SolveReport) -> anyhow::Result<()> {
    let f = &r.filament;
    let all =
        [f.pitch_angle, f.contour_length, f.curvature, f.torsion, f.turns, r.extension.dz, r.extension.f]
            .into_iter()
            .chain([r.small_parameter, r.extension.dz_over_length])
            .chain(r.hydrodynamic_force)
            .chain(r.hydrodynamic_torque);
    for v in all {
        anyhow::ensure!(
            v.is_finite(),
            "internal error: a result is not finite ({v}); please report this case"
        );
    }
    Ok(())
}

/// Human-readable summary.
pub fn summary(case: &Case, p: &Problem, r: &SolveReport) -> String {
    let h = &p.helix;
    let mut s = String::new();
    let hand = if h.pitch() > 0.0 { "right-handed" } else { "left-handed" };
    let _ = writeln!(
        s,
        "helix      R = {}, P = {} ({hand}), L = {} ({} turns), a = {}",
        si(h.radius(), "m"),
        si(h.pitch(), "m"),
        si(h.length(), "m"),
        sig(h.turns()),
        si(h.filament_radius(), "m")
    );
    let _ = writeln!(
        s,
        "           alpha = {} ({} deg), kappa0 = {}, tau0 = {}",
        si(h.pitch_angle(), "rad"),
        sig(h.pitch_angle().to_degrees()),
        si(h.curvature(), "1/m"),
        si(h.torsion(), "1/m")
    );
    let _ = writeln!(
        s,
        "rod        A = {}, C = {}",
        si(p.rod.bending_stiffness(), "N m^2"),
        si(p.rod.twist_stiffness(), "N m^2")
    );
    let _ = writeln!(s, "load       {}", case.load.describe());
    if case.load.is_hydrodynamic() {
        match (r.segments, &r.collocation) {
            (Some(n), Some(c)) => {
                let _ = writeln!(
                    s,
                    "model      sbt, {n} segments, {c} collocation (f uses RFT rft_lambda = {})",
                    r.rft_lambda
                );
            }
            _ => {
                let _ = writeln!(s, "model      {} (rft_lambda = {})", r.model, r.rft_lambda);
            }
        }
    }
    let _ = writeln!(
        s,
        "extension  dz(L) = {}   dz/L = {}   f = {}",
        si(r.extension.dz, "m"),
        sig(r.extension.dz_over_length),
        sig(r.extension.f)
    );
    let _ = writeln!(s, "           small parameter = {}", sig(r.small_parameter));
    if case.load.is_hydrodynamic() {
        let _ = writeln!(s, "fluid on filament: force {}", vec(r.hydrodynamic_force, "N"));
        let _ =
            writeln!(s, "                   torque about the origin {}", vec(r.hydrodynamic_torque, "N m"));
    }
    for w in &r.warnings {
        let _ = writeln!(s, "WARNING: {w}");
    }
    s
}

/// The `--profile` CSV: s and, in lab components, K, N, F, M, theta, dr (plus K in frame components).
/// With slender-body loads the rows are the segment midpoints (K per segment) and the two ends.
pub fn profile_csv(sol: &Solution, samples: usize) -> anyhow::Result<Vec<u8>> {
    let h = sol.rod.helix();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["s_m".to_string()];
    for (name, unit, axes) in [
        ("K", "N_per_m", ["x", "y", "z"]),
        ("K", "N_per_m", ["n", "b", "t"]),
        ("N", "N", ["x", "y", "z"]),
        ("F", "N", ["x", "y", "z"]),
        ("M", "N_m", ["x", "y", "z"]),
        ("theta", "rad", ["x", "y", "z"]),
        ("dr", "m", ["x", "y", "z"]),
    ] {
        header.extend(axes.iter().map(|a| format!("{name}{a}_{unit}")));
    }
    w.write_record(&header)?;
    let l = h.length();
    let points: Vec<f64> = match sol.segments {
        Some(n) => {
            std::iter::once(0.0).chain((0..n).map(|k| l * (k as f64 + 0.5) / n as f64)).chain([l]).collect()
        }
        None => (0..=samples).map(|i| l * i as f64 / samples as f64).collect(),
    };
    for s in points {
        let st = sol.rod.state(s);
        let k = sol.loading.force_density_lab(h, s);
        let kf = st.frame.to_frame(k);
        let n = sol.loading.torque_density_lab(h, s);
        let mut row = vec![s];
        for v in [k, kf, n, st.force, st.moment, st.rotation, st.displacement] {
            row.extend(v);
        }
        w.write_record(row.iter().map(|x| format!("{x:e}")))?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

impl Filament {
    pub fn shape_name(&self) -> &'static str {
        match self {
            Filament::Helix { .. } => "helix",
            Filament::Straight { .. } => "straight",
            Filament::Ring { .. } => "ring",
            Filament::Polyline { .. } => "polyline",
        }
    }
}

impl Load {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Load::AxialFlow { .. } => "axial-flow",
            Load::Rotation { .. } => "rotation",
            Load::Weight { .. } => "weight",
            Load::Field { .. } => "field",
            Load::EndForce { .. } => "end-force",
        }
    }

    pub fn is_hydrodynamic(&self) -> bool {
        matches!(self, Load::AxialFlow { .. } | Load::Rotation { .. })
    }

    /// One line with the load and its units.
    pub fn describe(&self) -> String {
        match *self {
            Load::AxialFlow { speed } => {
                format!("axial flow: fluid at {} along +z past the clamped filament", si(speed, "m/s"))
            }
            Load::Rotation { angular_velocity } => format!(
                "rotation about +z at {} ({}), fluid at rest",
                si(angular_velocity, "rad/s"),
                si(angular_velocity / (2.0 * std::f64::consts::PI), "Hz")
            ),
            Load::Weight { force_per_length, direction } => {
                format!(
                    "uniform force per length {} along {}",
                    si(force_per_length, "N/m"),
                    vec(direction, "")
                )
            }
            Load::Field { field, susceptibility_anisotropy, kind, direction } => {
                let (fu, cu) = match kind {
                    case::FieldKind::Electric => ("V/m", "C m/V"),
                    case::FieldKind::Magnetic => ("T", "A m/T"),
                };
                format!(
                    "field {} along {}, chi_a = {}",
                    si(field, fu),
                    vec(direction, ""),
                    si(susceptibility_anisotropy, cu)
                )
            }
            Load::EndForce { force, line_of_action, direction } => format!(
                "end force {} along {}, line of action {}",
                si(force, "N"),
                vec(direction, ""),
                match line_of_action {
                    case::LineOfAction::Axis => "the helix axis (Eq. 23)",
                    case::LineOfAction::Tip => "through the tip, no end moment (Eq. 24)",
                }
            ),
        }
    }
}

impl case::Model {
    pub fn name(&self) -> &'static str {
        match self {
            case::Model::Rft => "rft",
            case::Model::Sbt => "sbt",
        }
    }
}

impl case::RftLambda {
    pub fn name(&self) -> &'static str {
        match self {
            case::RftLambda::Turn => "turn",
            case::RftLambda::Radian => "radian",
        }
    }
}
