//! `run`: the overdamped motion of a case's geometrically exact rod (`[dynamics]`, issue 15),
//! through the one mapping of a case to the nonlinear rod ([`crate::nonlinear`]) and
//! [`DynamicsBuilder::from_problem`]. Contract: the trajectory.csv columns
//! ([`TRAJECTORY_COLUMNS`]) and the summary.json fields ([`RunReport`]).

use crate::build::{self, problem_error};
use crate::case::Case;
use crate::run::{Error, Options, with_case_warnings};
use crate::sweep::shortest;
use flexhelix::ProblemError;
use flexhelix::dynamics::{Drive, DynamicsBuilder, DynamicsError, DynamicsProblem, Snapshot, Stepping};
use serde::Serialize;
use std::collections::BTreeMap;
use std::ops::ControlFlow;

/// The columns of trajectory.csv, in order (SI units: [`RunReport::units`]).
pub const TRAJECTORY_COLUMNS: [&str; 8] =
    ["t", "tip_x", "tip_y", "tip_z", "dz", "tip_rotation_angle", "elastic_energy", "dissipation_rate"];

/// The case's dynamics problem: its rod, rest shape, hydrodynamics and loads as for `solve`
/// with `theory = "nonlinear"`, driven and integrated as its `[dynamics]` table says.
///
/// # Errors
/// [`Error::Invalid`] without a `[dynamics]` table, and the library's errors reworded with the
/// case-file keys.
pub fn problem(case: &Case) -> Result<DynamicsProblem, Error> {
    let d = case.dynamics.as_ref().ok_or_else(|| {
        Error::Invalid(
            "the case has no [dynamics] table: add one with at least duration = \"1 s\" (docs/case-file.md)"
                .into(),
        )
    })?;
    let rod = build::nonlinear(case).map_err(Error::Invalid)?;
    let mut builder = DynamicsBuilder::from_problem(&rod, d.duration)
        .map_err(|e| Error::Invalid(problem_error(case, &e)))?
        .initial(d.initial)
        .perturbation(d.perturbation)
        .method(d.method)
        .stepping(d.stepping);
    if let Some(dt) = d.output_interval {
        builder = builder.output_interval(dt);
    }
    builder.build().map_err(|e| Error::Invalid(dynamics_error(case, &e)))
}

/// The keys of `[dynamics]` that the library's `DynamicsError::Invalid` names.
const DYNAMICS_KEYS: &[&str] = &["duration", "output_interval", "time_step", "tolerance", "perturbation"];

/// A dynamics error in the case's terms: the key, the value and what is allowed.
pub fn dynamics_error(case: &Case, e: &DynamicsError) -> String {
    match e {
        DynamicsError::Invalid { name, value, allowed } if DYNAMICS_KEYS.contains(name) => {
            let unit = if matches!(*name, "tolerance" | "perturbation") { "" } else { " s" };
            format!("dynamics.{name} = {}{unit}: allowed {allowed}", shortest(*value))
        }
        DynamicsError::Initial(n) => format!(
            "dynamics.initial = \"static\": the static equilibrium under the load: {}",
            problem_error(case, &ProblemError::Nonlinear(n.clone()))
        ),
        DynamicsError::Rod(n) => {
            format!("[dynamics] {}", problem_error(case, &ProblemError::Nonlinear(n.clone())))
        }
        e => format!("[dynamics] {e}"),
    }
}

/// One row of trajectory.csv (SI, lab frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectoryRow {
    pub t: f64,
    pub tip_x: f64,
    pub tip_y: f64,
    pub tip_z: f64,
    pub dz: f64,
    pub tip_rotation_angle: f64,
    pub elastic_energy: f64,
    pub dissipation_rate: f64,
}

impl TrajectoryRow {
    pub fn new(s: &Snapshot) -> Self {
        let [tip_x, tip_y, tip_z] = s.tip_position;
        TrajectoryRow {
            t: s.t,
            tip_x,
            tip_y,
            tip_z,
            dz: s.dz,
            tip_rotation_angle: s.tip_rotation_angle,
            elastic_energy: s.elastic_energy,
            dissipation_rate: s.dissipation_rate,
        }
    }
    /// The values in the order of [`TRAJECTORY_COLUMNS`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.t,
            self.tip_x,
            self.tip_y,
            self.tip_z,
            self.dz,
            self.tip_rotation_angle,
            self.elastic_energy,
            self.dissipation_rate,
        ]
    }
}

/// trajectory.csv: a header of [`TRAJECTORY_COLUMNS`], one row per output time, every value
/// in Rust's shortest round-trip form (`{:e}`: reading it back gives the same f64).
///
/// # Errors
/// Only if the CSV writer fails (it writes to memory).
pub fn trajectory_csv(rows: &[TrajectoryRow]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(TRAJECTORY_COLUMNS)?;
    for r in rows {
        w.write_record(r.values().iter().map(|v| format!("{v:e}")))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// The state at the last output, as in `solve --json` where it applies.
#[derive(Debug, Clone, Serialize)]
pub struct FinalState {
    pub t: f64,
    pub dz: f64,
    pub dz_over_length: f64,
    /// r(L), r(L) - r0(L) (rest tip carried by the clamp), m; the tip rotation angle, rad.
    pub tip: crate::report::TipReport,
    pub elastic_energy: f64,
    pub dissipation_rate: f64,
}

/// summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    /// The run reached `duration`.
    pub completed: bool,
    /// Stopped by the user (Ctrl-C) or the output callback before `duration`.
    pub interrupted: bool,
    /// Rows of trajectory.csv (t = 0 and every output time reached).
    pub outputs: usize,
    pub duration: f64,
    pub output_interval: f64,
    /// "bdf2" or "backward-euler".
    pub method: &'static str,
    /// "adaptive" or "fixed".
    pub stepping: &'static str,
    /// The adaptive tolerance (null for fixed steps) and the fixed step (null when adaptive).
    pub tolerance: Option<f64>,
    pub time_step: Option<f64>,
    /// "rest" or "static".
    pub initial: &'static str,
    /// "flow" (axial-flow), "motor" (rotation: the clamp turns about lab z) or "applied load".
    pub drive: &'static str,
    /// Accepted steps, steps rejected by the error estimate, Newton iterations and failures.
    pub steps: usize,
    pub rejected: usize,
    pub newton_iterations: usize,
    pub newton_failures: usize,
    pub smallest_step: f64,
    pub largest_step: f64,
    /// zeta_perp ds^4 / A, and the steps an explicit method would need for the time simulated.
    pub explicit_limit: f64,
    pub explicit_steps: f64,
    /// zeta_perp L^4 / A.
    pub bending_time: f64,
    /// Wall-clock time of the integration.
    pub wall_time: f64,
    pub length: f64,
    #[serde(rename = "final")]
    pub final_state: Option<FinalState>,
    pub warnings: Vec<String>,
    pub units: BTreeMap<&'static str, &'static str>,
    /// The case as read (SI values, defaults filled in).
    pub case: Case,
}

/// A finished or stopped run: every output state and the report.
#[derive(Debug, Clone)]
pub struct Run {
    pub snapshots: Vec<Snapshot>,
    pub rows: Vec<TrajectoryRow>,
    pub report: RunReport,
}

/// Runs the case's `[dynamics]`, calling `on_output` at t = 0 and every output time with the
/// new state and the states so far; `ControlFlow::Break` stops the run there (a valid,
/// truncated trajectory, `interrupted` in the report).
///
/// # Errors
/// As [`problem`]; a step that cannot be completed, reworded; strict mode with warnings.
pub fn run(
    case: &Case,
    options: Options,
    mut on_output: impl FnMut(&Snapshot, &[TrajectoryRow]) -> ControlFlow<()>,
) -> Result<Run, Error> {
    let warnings = with_case_warnings(case, Vec::new());
    options.check(&warnings)?;
    let p = problem(case)?;
    let started = std::time::Instant::now();
    let mut rows = Vec::new();
    let trajectory = p
        .run(|s| {
            rows.push(TrajectoryRow::new(s));
            on_output(s, &rows)
        })
        .map_err(|e| Error::Invalid(dynamics_error(case, &e)))?;
    let wall_time = started.elapsed().as_secs_f64();
    if let Some(r) = rows.iter().find(|r| !r.values().iter().all(|v| v.is_finite())) {
        return Err(Error::Internal(format!(
            "internal error: a state is not finite at t = {:e} s; please report this case",
            r.t
        )));
    }
    let st = trajectory.statistics;
    let length = p.rest().length();
    let final_state = trajectory.snapshots.last().map(|s| FinalState {
        t: s.t,
        dz: s.dz,
        dz_over_length: s.dz / length,
        tip: crate::report::TipReport {
            position: s.tip_position,
            displacement: s.tip_displacement,
            rotation_angle: s.tip_rotation_angle,
        },
        elastic_energy: s.elastic_energy,
        dissipation_rate: s.dissipation_rate,
    });
    let simulated = final_state.as_ref().map_or(0.0, |f| f.t);
    let (stepping, tolerance, time_step) = match p.stepping() {
        Stepping::Adaptive { tolerance, .. } => ("adaptive", Some(tolerance), None),
        Stepping::Fixed { time_step } => ("fixed", None, Some(time_step)),
    };
    let report = RunReport {
        completed: trajectory.completed,
        interrupted: !trajectory.completed,
        outputs: rows.len(),
        duration: p.duration(),
        output_interval: p.output_interval(),
        method: p.method().name(),
        stepping,
        tolerance,
        time_step,
        initial: p.initial().name(),
        drive: match p.drive() {
            Drive::None => "applied load",
            Drive::Flow { .. } => "flow",
            Drive::Motor { .. } => "motor",
        },
        steps: st.steps,
        rejected: st.rejected,
        newton_iterations: st.newton_iterations,
        newton_failures: st.newton_failures,
        smallest_step: st.smallest_step,
        largest_step: st.largest_step,
        explicit_limit: st.explicit_limit,
        explicit_steps: st.explicit_steps(simulated),
        bending_time: p.bending_time(),
        wall_time,
        length,
        final_state,
        warnings,
        units: BTreeMap::from([
            (
                "t, duration, output_interval, time_step, smallest_step, largest_step, explicit_limit, bending_time, wall_time",
                "s",
            ),
            ("tip_x, tip_y, tip_z, dz, length, tip.position, tip.displacement", "m"),
            ("tip_rotation_angle, tip.rotation_angle", "rad"),
            ("elastic_energy", "J"),
            ("dissipation_rate", "W"),
            ("tolerance, perturbation, dz_over_length, explicit_steps", "1"),
        ]),
        case: case.clone(),
    };
    Ok(Run { snapshots: trajectory.snapshots, rows, report })
}
