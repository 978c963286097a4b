//! `flexhelix stiffness CASE.toml --extension LEN | --slope VALUE`: the bending stiffness A for which
//! the case's extension |dz(L)| equals an observed one, with C/A held at the case's ratio.
//!
//! At fixed C/A the linear extension scales exactly as 1/A (every term of the rod equations is
//! proportional to 1/A or independent of it, and the loads do not depend on A), so one solve at the
//! case's stiffness gives A = A_case |dz_case| / |dz_observed|; the result is re-solved to confirm.
//!
//! `--slope` is an observed extension per unit of the load, so that |dz_observed| = slope x |load|:
//! s (metres per m/s) for axial flow, m s (metres per rad/s; `um/Hz` is metres per revolution per
//! second) for rotation, m^2/N for a weight (metres per N/m), m/N for an end force. A field load
//! extends as E^2 and takes `--extension` only.

use crate::case::{self, Case};
use crate::output::{UserError, si, sig};
use crate::solve;
use flexhelix::units::{Dimension, parse_as};
use flexhelix::{LinearRod, LoadCase, Problem, Solution};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Options of `flexhelix stiffness`.
#[derive(Debug, Clone)]
pub struct StiffnessArgs {
    pub case: PathBuf,
    /// Observed |dz(L)|, a length with units (bare number: metres).
    pub extension: Option<String>,
    /// Observed extension per unit load (see the module docs for the units).
    pub slope: Option<String>,
    pub json: bool,
}

/// What was observed, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Observation {
    /// |dz(L)|, m.
    Extension(f64),
    /// |dz(L)| per unit load magnitude (units of [`slope_dimension`]).
    Slope(f64),
}

/// The `--json` document (a contract: `bending_stiffness`, `twist_stiffness` in N m^2; fields may be
/// added, never renamed or dropped).
#[derive(Debug, Serialize)]
pub struct StiffnessReport {
    pub bending_stiffness: f64,
    pub twist_stiffness: f64,
    /// "extension" or "slope".
    pub observed: &'static str,
    /// The observed value in SI (`observed_unit`).
    pub observed_value: f64,
    pub observed_unit: &'static str,
    /// |dz(L)| the result reproduces, m.
    pub target_extension: f64,
    /// dz(L) at the result (signed: negative is compression), m.
    pub dz: f64,
    /// dz(L) at the case's own stiffness, m.
    pub dz_at_case_stiffness: f64,
    pub case_bending_stiffness: f64,
    pub case_twist_stiffness: f64,
    pub small_parameter: f64,
    pub load: String,
    pub model: String,
    pub rft_lambda: String,
    /// Warnings of the solve at the result (e.g. a deflection too large for linear theory).
    pub warnings: Vec<String>,
}

/// Signed magnitude of the load and the SI unit of a slope for it, or why there is none.
fn load_magnitude(load: &LoadCase) -> Result<(f64, Dimension, &'static str), UserError> {
    let d = |m, kg, s| Dimension { m, kg, s, a: 0 };
    match *load {
        LoadCase::AxialFlow { speed } => Ok((speed, d(0, 0, 1), "s")),
        LoadCase::Rotation { angular_velocity } => Ok((angular_velocity, d(1, 0, 1), "m s")),
        LoadCase::Weight { force_per_length, .. } => Ok((force_per_length, d(2, -1, 2), "m^2/N")),
        LoadCase::EndForce { force, .. } => Ok((force, d(0, -1, 2), "m/N")),
        LoadCase::Field { .. } => Err(UserError(
            "--slope is not defined for a field load (dz grows as E^2); use --extension".into(),
        )),
    }
}

/// Dimension and unit name of `--slope` for `load`.
pub fn slope_dimension(load: &LoadCase) -> Result<(Dimension, &'static str), UserError> {
    load_magnitude(load).map(|(_, d, u)| (d, u))
}

/// Read `--extension` or `--slope` for `load`.
pub fn parse_observation(
    extension: Option<&str>,
    slope: Option<&str>,
    load: &LoadCase,
) -> Result<Observation, UserError> {
    let positive = |name: &str, text: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(UserError(format!("{name} {text}: must be positive and finite (a magnitude)")))
        }
    };
    match (extension, slope) {
        (Some(t), None) => {
            let v = parse_as(t, Dimension::LENGTH).map_err(|e| UserError(format!("--extension: {e}")))?;
            Ok(Observation::Extension(positive("--extension", t, v)?))
        }
        (None, Some(t)) => {
            let (dim, unit) = slope_dimension(load)?;
            let v = parse_as(t, dim).map_err(|e| {
                UserError(format!(
                    "--slope: {e} (for this load the slope is an extension per unit load, in {unit})"
                ))
            })?;
            Ok(Observation::Slope(positive("--slope", t, v)?))
        }
        _ => Err(UserError("give exactly one of --extension and --slope".into())),
    }
}

/// The rod whose |dz(L)| matches `obs`, C/A as in `problem`, and the solution at it.
pub fn stiffness_for(
    problem: &Problem,
    obs: Observation,
) -> anyhow::Result<(LinearRod, f64, Solution, Solution)> {
    let at_case = problem.solve().map_err(|e| UserError(format!("solving the case: {e}")))?;
    let dz0 = at_case.extension.dz;
    let target = match obs {
        Observation::Extension(e) => e,
        Observation::Slope(s) => {
            let (m, _, _) = load_magnitude(&problem.load)?;
            if m == 0.0 {
                return Err(UserError(
                    "the case's load is zero; give any nonzero load (its size does not matter for --slope)"
                        .into(),
                )
                .into());
            }
            s * m.abs()
        }
    };
    if !(dz0.is_finite() && dz0 != 0.0) {
        return Err(UserError(format!(
            "the case gives dz(L) = {dz0:e} m: no stiffness makes it match an observed extension"
        ))
        .into());
    }
    let a0 = problem.rod.bending_stiffness();
    let ratio = problem.rod.twist_stiffness() / a0;
    // dz ~ 1/A at fixed C/A.
    let a = a0 * dz0.abs() / target;
    let rod = LinearRod::new(a, ratio * a).map_err(|_| {
        UserError(format!(
            "the observed |dz(L)| = {target:e} m needs a bending stiffness A = A_case |dz_case| / |dz| = {a:e} N m^2 \
             (C = {:e} N m^2), which is not a positive finite number: the observation is out of range for this case",
            ratio * a
        ))
    })?;
    let sol = Problem { rod, ..*problem }
        .solve()
        .map_err(|e| UserError(format!("solving at the bending stiffness A = {a:e} N m^2: {e}")))?;
    let rel = (sol.extension.dz.abs() - target).abs() / target;
    anyhow::ensure!(
        rel < 1e-8,
        "internal error: the re-solve at A = {a:e} N m^2 gives |dz| = {:e} m, not {target:e} m",
        sol.extension.dz.abs()
    );
    Ok((rod, target, at_case, sol))
}

fn read_case(path: &Path) -> anyhow::Result<Case> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| UserError(format!("cannot read case file {}: {e}", path.display())))?;
    let base = path.parent().unwrap_or(Path::new("."));
    case::parse_case(&text, base).map_err(|e| UserError(format!("{}: {e}", path.display())).into())
}

/// Build the report for `case` and an observation.
pub fn report(c: &Case, problem: &Problem, obs: Observation) -> anyhow::Result<StiffnessReport> {
    let (rod, target, at_case, sol) = stiffness_for(problem, obs)?;
    let (observed, observed_value, observed_unit) = match obs {
        Observation::Extension(e) => ("extension", e, "m"),
        Observation::Slope(s) => ("slope", s, slope_dimension(&problem.load)?.1),
    };
    let r = StiffnessReport {
        bending_stiffness: rod.bending_stiffness(),
        twist_stiffness: rod.twist_stiffness(),
        observed,
        observed_value,
        observed_unit,
        target_extension: target,
        dz: sol.extension.dz,
        dz_at_case_stiffness: at_case.extension.dz,
        case_bending_stiffness: problem.rod.bending_stiffness(),
        case_twist_stiffness: problem.rod.twist_stiffness(),
        small_parameter: sol.small_parameter,
        load: c.load.kind_name().into(),
        model: c.hydrodynamics.model.name().into(),
        rft_lambda: c.hydrodynamics.rft_lambda.name().into(),
        warnings: sol.warnings.iter().map(|w| w.to_string()).collect(),
    };
    for v in [r.bending_stiffness, r.twist_stiffness, r.dz, r.small_parameter] {
        anyhow::ensure!(v.is_finite(), "internal error: a result is not finite ({v})");
    }
    Ok(r)
}

/// Human-readable summary.
pub fn summary(c: &Case, r: &StiffnessReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "load       {}", c.load.describe());
    if c.load.is_hydrodynamic() {
        let _ = writeln!(s, "model      {} (rft_lambda = {})", r.model, r.rft_lambda);
    }
    match r.observed {
        "slope" => {
            let _ = writeln!(
                s,
                "observed   slope {} {}, i.e. |dz(L)| = {} at the case's load",
                sig(r.observed_value),
                r.observed_unit,
                si(r.target_extension, "m")
            );
        }
        _ => {
            let _ = writeln!(s, "observed   |dz(L)| = {}", si(r.target_extension, "m"));
        }
    }
    let _ = writeln!(
        s,
        "case       A = {}, C = {}: dz(L) = {}",
        si(r.case_bending_stiffness, "N m^2"),
        si(r.case_twist_stiffness, "N m^2"),
        si(r.dz_at_case_stiffness, "m")
    );
    let _ = writeln!(
        s,
        "stiffness  A = {}, C = {} (C/A = {}): dz(L) = {}, small parameter {}",
        si(r.bending_stiffness, "N m^2"),
        si(r.twist_stiffness, "N m^2"),
        sig(r.twist_stiffness / r.bending_stiffness),
        si(r.dz, "m"),
        sig(r.small_parameter)
    );
    for w in &r.warnings {
        let _ = writeln!(s, "WARNING: {w}");
    }
    s
}

/// Run `flexhelix stiffness`.
pub fn run(args: &StiffnessArgs) -> anyhow::Result<()> {
    let c = read_case(&args.case)?;
    let problem = solve::problem(&c).map_err(|e| UserError(format!("{}: {e}", args.case.display())))?;
    let obs = parse_observation(args.extension.as_deref(), args.slope.as_deref(), &problem.load)?;
    let r = report(&c, &problem, obs).map_err(|e| {
        if e.downcast_ref::<UserError>().is_some() {
            e.context(format!("{}", args.case.display()))
        } else {
            e
        }
    })?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", summary(&c, &r));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexhelix::{Helix, LineOfAction, Model, RftLambda};

    fn problem(load: LoadCase, c_over_a: f64) -> Problem {
        Problem {
            helix: Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap(),
            rod: LinearRod::new(2e-23, c_over_a * 2e-23).unwrap(),
            viscosity: Some(1e-3),
            load,
            model: Model::Rft,
            rft_lambda: RftLambda::Turn,
        }
    }

    #[test]
    fn rescaling_matches_a_fresh_solve_and_keeps_c_over_a() {
        for (load, c_over_a) in [
            (LoadCase::AxialFlow { speed: 10e-6 }, 1.0),
            (LoadCase::Rotation { angular_velocity: -300.0 }, 22.7),
            (
                LoadCase::EndForce {
                    force: 1e-12,
                    line_of_action: LineOfAction::Tip,
                    direction: [0.0, 0.0, 1.0],
                },
                0.7,
            ),
        ] {
            let p = problem(load, c_over_a);
            let dz = p.solve().unwrap().extension.dz;
            let (rod, _, _, sol) = stiffness_for(&p, Observation::Extension(0.3 * dz.abs())).unwrap();
            assert!((rod.bending_stiffness() / (2e-23 / 0.3) - 1.0).abs() < 1e-12);
            assert!((rod.twist_stiffness() / rod.bending_stiffness() / c_over_a - 1.0).abs() < 1e-14);
            // An independent solve at the new stiffness reproduces the observation.
            let fresh =
                Problem { rod: LinearRod::new(rod.bending_stiffness(), rod.twist_stiffness()).unwrap(), ..p };
            let dz1 = fresh.solve().unwrap().extension.dz;
            assert!((dz1.abs() / (0.3 * dz.abs()) - 1.0).abs() < 1e-10, "{load:?}");
            assert_eq!(dz1.signum(), dz.signum());
            assert_eq!(sol.extension.dz, dz1);
        }
    }

    #[test]
    fn slope_is_extension_per_unit_load() {
        let p = problem(LoadCase::AxialFlow { speed: 10e-6 }, 1.0);
        let dz = p.solve().unwrap().extension.dz.abs();
        let (a, _, _, _) = stiffness_for(&p, Observation::Extension(dz)).unwrap();
        let (b, _, _, _) = stiffness_for(&p, Observation::Slope(dz / 10e-6)).unwrap();
        assert!((a.bending_stiffness() / 2e-23 - 1.0).abs() < 1e-12);
        assert!((b.bending_stiffness() / 2e-23 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn observation_units_and_errors() {
        let axial = LoadCase::AxialFlow { speed: 1e-5 };
        let rot = LoadCase::Rotation { angular_velocity: 1.0 };
        assert_eq!(parse_observation(Some("0.2 um"), None, &axial).unwrap(), Observation::Extension(0.2e-6));
        assert_eq!(parse_observation(None, Some("0.05 s"), &axial).unwrap(), Observation::Slope(0.05));
        // um/Hz: micrometres per revolution per second = 1e-6 / (2 pi) m per rad/s.
        let Observation::Slope(v) = parse_observation(None, Some("1 um/Hz"), &rot).unwrap() else { panic!() };
        assert!((v - 1e-6 / (2.0 * std::f64::consts::PI)).abs() < 1e-22);
        assert!(parse_observation(None, Some("0.05 s"), &rot).is_err());
        assert!(parse_observation(Some("0.2 s"), None, &axial).is_err());
        assert!(parse_observation(Some("-0.2 um"), None, &axial).is_err());
        assert!(parse_observation(Some("0 um"), None, &axial).is_err());
        assert!(parse_observation(None, None, &axial).is_err());
        let field =
            LoadCase::Field { field: 1e6, susceptibility_anisotropy: 1e-25, direction: [0.0, 0.0, 1.0] };
        assert!(parse_observation(None, Some("1"), &field).is_err());
        assert!(parse_observation(Some("1 nm"), None, &field).is_ok());
        let zero = problem(LoadCase::AxialFlow { speed: 0.0 }, 1.0);
        assert!(stiffness_for(&zero, Observation::Slope(1.0)).is_err());
        assert!(stiffness_for(&zero, Observation::Extension(1e-6)).is_err());
    }
}
