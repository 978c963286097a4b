//! `continuation`: the equilibrium branch of a case's geometrically exact rod in the magnitude
//! of its load, from zero to a target (contract: the branch.csv columns and branch.json fields).

use crate::build::{self, problem_error};
use crate::case::{Case, FieldKind, Load};
use crate::run::Error;
use flexhelix::rod::nonlinear::{ContinuationOptions, CriticalKind, CriticalPoint};
use flexhelix::units::{self, Dimension, dimension_name};
use serde::Serialize;
use std::collections::BTreeMap;

/// The case-file key of the load's magnitude, its dimension and SI unit.
pub fn load_key(case: &Case) -> (&'static str, Dimension, &'static str) {
    match case.load {
        Load::AxialFlow { .. } => ("load.speed", Dimension::VELOCITY, "m/s"),
        Load::Rotation { .. } => ("load.angular_velocity", Dimension::ANGULAR_VELOCITY, "rad/s"),
        Load::Weight { .. } => ("load.force_per_length", Dimension::FORCE_PER_LENGTH, "N/m"),
        Load::Field { kind: FieldKind::Electric, .. } => ("load.field", Dimension::ELECTRIC_FIELD, "V/m"),
        Load::Field { kind: FieldKind::Magnetic, .. } => ("load.field", Dimension::MAGNETIC_FIELD, "T"),
        Load::EndForce { .. } => ("load.force", Dimension::FORCE, "N"),
    }
}

/// The target of `--to` in SI: a quantity of the load key's dimension (a bare number is SI).
///
/// # Errors
/// [`Error::Invalid`] naming `--to`, the value and the dimension wanted.
pub fn parse_target(case: &Case, text: &str) -> Result<f64, Error> {
    let (key, dim, unit) = load_key(case);
    let want = dimension_name(dim);
    let bad = |why: String| {
        Error::Invalid(format!(
            "--to {text:?}: {why}; the case's load is {key}, so give a {want} such as \"{}\" (bare numbers are SI, {unit})",
            example(dim)
        ))
    };
    let q = units::parse_quantity(text).map_err(|e| bad(crate::parse::unit_reason(&e)))?;
    if !units::is_bare_number(text) && q.dim != dim {
        return Err(bad(format!("that is a {}", dimension_name(q.dim))));
    }
    if !(q.value.is_finite() && q.value != 0.0) {
        return Err(bad("the target must be finite and nonzero".into()));
    }
    if matches!(case.load, Load::Field { .. }) && q.value < 0.0 {
        return Err(bad("the field strength is >= 0; set its sense with load.direction".into()));
    }
    Ok(q.value)
}

fn example(d: Dimension) -> &'static str {
    match d {
        d if d == Dimension::VELOCITY => "50 um/s",
        d if d == Dimension::ANGULAR_VELOCITY => "100 Hz",
        d if d == Dimension::FORCE_PER_LENGTH => "1 pN/um",
        d if d == Dimension::ELECTRIC_FIELD => "1e6 V/m",
        d if d == Dimension::MAGNETIC_FIELD => "10 mT",
        _ => "5 pN",
    }
}

/// One point of the branch (a row of branch.csv).
#[derive(Debug, Clone, Serialize)]
pub struct BranchRow {
    /// The load's magnitude, SI (`load_unit`).
    pub load: f64,
    /// z.(r(L) - r0(L)), m.
    pub dz: f64,
    /// r(L), m.
    pub tip_x: f64,
    pub tip_y: f64,
    pub tip_z: f64,
    /// rad.
    pub tip_rotation_angle: f64,
    /// The linear theory's dz at this load, m.
    pub linear_dz: Option<f64>,
    /// Stability index zero (energetic for conservative loads; see docs/nonlinear.md).
    pub stable: bool,
}

/// A located fold or bifurcation.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalReport {
    pub load: f64,
    pub dz: f64,
    /// Eigenvalues crossing zero (bifurcations; 0 for folds).
    pub multiplicity: usize,
    /// r(L), m.
    pub tip_position: [f64; 3],
}

/// The branch.json document.
#[derive(Debug, Clone, Serialize)]
pub struct BranchReport {
    pub points: Vec<BranchRow>,
    pub folds: Vec<CriticalReport>,
    pub bifurcations: Vec<CriticalReport>,
    /// The case-file key whose value is `load`.
    pub load_key: &'static str,
    pub load_unit: &'static str,
    /// Whether the branch reached the target (it can turn back at a fold).
    pub reached_target: bool,
    /// Whether every load is conservative (the stability flag is then energetic).
    pub conservative: bool,
    pub newton_iterations: usize,
    pub warnings: Vec<String>,
    pub units: BTreeMap<&'static str, &'static str>,
}

/// The branch of the case's load from 0 to `to` (SI) with about `steps` steps.
///
/// # Errors
/// The case's errors as for `solve`; a failed continuation, reworded with the keys.
pub fn continuation(case: &Case, to: f64, steps: usize) -> Result<BranchReport, Error> {
    let problem = build::nonlinear(case).map_err(Error::Invalid)?;
    if steps == 0 {
        return Err(Error::Invalid("--steps 0: give at least 1 step".into()));
    }
    let options = ContinuationOptions { steps, max_points: (20 * steps).max(2000), ..Default::default() };
    let branch = problem.continuation(to, options).map_err(|e| Error::Invalid(problem_error(case, &e)))?;
    let critical = |c: &CriticalPoint| CriticalReport {
        load: c.lambda,
        dz: c.dz,
        multiplicity: match c.kind {
            CriticalKind::Fold => 0,
            CriticalKind::Bifurcation { multiplicity } => multiplicity,
        },
        tip_position: c.tip_position,
    };
    let (key, _, unit) = load_key(case);
    let points: Vec<BranchRow> = branch
        .points
        .iter()
        .map(|p| BranchRow {
            load: p.lambda,
            dz: p.dz,
            tip_x: p.tip_position[0],
            tip_y: p.tip_position[1],
            tip_z: p.tip_position[2],
            tip_rotation_angle: p.tip_rotation_angle,
            linear_dz: p.linear_dz,
            stable: p.stable,
        })
        .collect();
    if let Some(p) = points.iter().find(|p| {
        ![p.load, p.dz, p.tip_x, p.tip_y, p.tip_z, p.tip_rotation_angle].iter().all(|v| v.is_finite())
    }) {
        return Err(Error::Internal(format!(
            "internal error: a branch point is not finite (load {:e}); please report this case",
            p.load
        )));
    }
    Ok(BranchReport {
        points,
        folds: branch.folds.iter().map(critical).collect(),
        bifurcations: branch.bifurcations.iter().map(critical).collect(),
        load_key: key,
        load_unit: unit,
        reached_target: branch.reached_target,
        conservative: branch.conservative,
        newton_iterations: branch.newton_iterations,
        warnings: branch.warnings.iter().map(|w| w.to_string()).collect(),
        units: BTreeMap::from([
            ("load", unit),
            ("dz, linear_dz, tip_x, tip_y, tip_z, tip_position", "m"),
            ("tip_rotation_angle", "rad"),
        ]),
    })
}

/// branch.csv: `load`, `dz`, `tip_x`, `tip_y`, `tip_z`, `tip_rotation_angle`, `linear_dz`
/// (empty when the loads do not scale alike), `stable` (true/false).
///
/// # Errors
/// Only if the CSV writer fails (it writes to memory).
pub fn branch_csv(r: &BranchReport) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["load", "dz", "tip_x", "tip_y", "tip_z", "tip_rotation_angle", "linear_dz", "stable"])?;
    for p in &r.points {
        let mut row: Vec<String> = [p.load, p.dz, p.tip_x, p.tip_y, p.tip_z, p.tip_rotation_angle]
            .iter()
            .map(|v| format!("{v:e}"))
            .collect();
        row.push(p.linear_dz.map_or(String::new(), |v| format!("{v:e}")));
        row.push(p.stable.to_string());
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
