//! `flexhelix stiffness CASE.toml --extension LEN | --slope VALUE`: the bending stiffness A for which
//! the case's extension |dz(L)| equals an observed one, with C/A held at the case's ratio
//! (`flexhelix::inverse`). `--slope` is an observed extension per unit of the load: s (metres per
//! m/s) for axial flow, m s (metres per rad/s; `um/Hz` is metres per revolution per second) for
//! rotation, m^2/N for a weight, m/N for an end force. A field load takes `--extension` only.

use crate::output::{UserError, case_error, read_case, si, sig};
use flexhelix::LoadCase;
use flexhelix::inverse::{Observation, slope_unit};
use flexhelix::units::{Dimension, is_bare_number, parse_as};
use flexhelix_case::report::StiffnessReport;
use flexhelix_case::{Case, CaseWarning, bare_number};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `flexhelix stiffness`.
#[derive(Debug, Clone)]
pub struct StiffnessArgs {
    pub case: PathBuf,
    /// Observed |dz(L)|, a length with units (bare number: metres).
    pub extension: Option<String>,
    /// Observed extension per unit load (see the module docs for the units).
    pub slope: Option<String>,
    pub json: bool,
    pub options: flexhelix_case::Options,
}

/// Dimension and unit name of `--slope` for `load`.
pub fn slope_dimension(load: &LoadCase) -> Result<(Dimension, &'static str), UserError> {
    slope_unit(load).map(|(_, d, u)| (d, u)).map_err(|_| {
        UserError("--slope is not defined for a field load (dz grows as E^2); use --extension".into())
    })
}

/// Read `--extension` or `--slope` for `load`.
pub fn parse_observation(
    extension: Option<&str>,
    slope: Option<&str>,
    load: &LoadCase,
) -> Result<Observation, UserError> {
    parse_observation_warn(extension, slope, load).map(|(o, _)| o)
}

/// [`parse_observation`], and the warning for a bare number (read as SI).
pub fn parse_observation_warn(
    extension: Option<&str>,
    slope: Option<&str>,
    load: &LoadCase,
) -> Result<(Observation, Option<CaseWarning>), UserError> {
    let obs = parse_observation_inner(extension, slope, load)?;
    let warning = match (extension, slope, obs) {
        (Some(t), _, Observation::Extension(v)) if is_bare_number(t) => {
            Some(bare_number("--extension", t, v, Dimension::LENGTH, None))
        }
        (_, Some(t), Observation::Slope(v)) if is_bare_number(t) => {
            Some(bare_number("--slope", t, v, slope_dimension(load)?.0, None))
        }
        _ => None,
    };
    Ok((obs, warning.map(|w| CaseWarning { subject: w.subject.replace(" = ", " "), ..w })))
}

fn parse_observation_inner(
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

/// Human-readable summary.
pub fn summary(c: &Case, r: &StiffnessReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "load       {}", crate::solve::describe(&c.load));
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
    let mut c = read_case(&args.case)?;
    let problem =
        flexhelix_case::problem(&c).map_err(|e| UserError(format!("{}: {e}", args.case.display())))?;
    let (obs, warning) =
        parse_observation_warn(args.extension.as_deref(), args.slope.as_deref(), &problem.load)?;
    // A warning about the observation is a warning about this run's input, like the case's own.
    c.warnings.extend(warning);
    let r =
        flexhelix_case::run::stiffness_with(&c, obs, args.options).map_err(|e| case_error(&args.case, e))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", summary(&c, &r));
    }
    Ok(())
}
