//! Inverse problems: the bending stiffness A for which a case's extension matches an observed one.
//!
//! At fixed C/A the linear extension scales exactly as 1/A (every term of the rod equations is
//! proportional to 1/A or independent of it, and the loads do not depend on A), so one solve at the
//! case's stiffness gives A = A_case |dz_case| / |dz_observed|; the result is re-solved to confirm.
//!
//! A slope is an observed extension per unit of the load, so that |dz_observed| = slope x |load|:
//! s (metres per m/s) for axial flow, m s (metres per rad/s) for rotation, m^2/N for a weight
//! (metres per N/m), m/N for an end force. A field load extends as E^2 and has no slope.

use crate::problem::{LoadCase, Problem, ProblemError, Solution};
use crate::rod::LinearRod;
use crate::units::Dimension;

/// What was observed, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Observation {
    /// |dz(L)|, m.
    Extension(f64),
    /// |dz(L)| per unit load magnitude (units of [`slope_unit`]).
    Slope(f64),
}

/// Errors of [`stiffness_for`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InverseError {
    #[error("solving the case: {0}")]
    Case(ProblemError),
    #[error("a slope is not defined for a field load (dz grows as E^2); give an extension")]
    NoSlope,
    #[error("the case's load is zero; give any nonzero load (its size does not matter for a slope)")]
    ZeroLoad,
    #[error("the case gives dz(L) = {dz:e} m: no stiffness makes it match an observed extension")]
    NoExtension { dz: f64 },
    #[error(
        "the observed |dz(L)| = {target:e} m needs a bending stiffness A = A_case |dz_case| / |dz| = \
         {bending:e} N m^2 (C = {twist:e} N m^2), which is not a positive finite number: the \
         observation is out of range for this case"
    )]
    OutOfRange { target: f64, bending: f64, twist: f64 },
    #[error("solving at the bending stiffness A = {bending:e} N m^2: {source}")]
    AtFit { bending: f64, source: ProblemError },
    #[error("internal error: the re-solve at A = {bending:e} N m^2 gives |dz| = {dz:e} m, not {target:e} m")]
    Mismatch { bending: f64, dz: f64, target: f64 },
}

/// The stiffness that matches an observation, and the solutions at the case's and at that one.
#[derive(Debug)]
pub struct StiffnessFit {
    pub rod: LinearRod,
    /// |dz(L)| the fit reproduces, m.
    pub target: f64,
    pub at_case: Solution,
    pub fitted: Solution,
}

/// Signed magnitude of the load, the dimension of a slope for it and its SI unit.
///
/// # Errors
/// [`InverseError::NoSlope`] for a field load.
pub fn slope_unit(load: &LoadCase) -> Result<(f64, Dimension, &'static str), InverseError> {
    let d = |m, kg, s| Dimension { m, kg, s, a: 0 };
    match *load {
        LoadCase::AxialFlow { speed } => Ok((speed, d(0, 0, 1), "s")),
        LoadCase::Rotation { angular_velocity } => Ok((angular_velocity, d(1, 0, 1), "m s")),
        LoadCase::Weight { force_per_length, .. } => Ok((force_per_length, d(2, -1, 2), "m^2/N")),
        LoadCase::EndForce { force, .. } => Ok((force, d(0, -1, 2), "m/N")),
        LoadCase::Field { .. } => Err(InverseError::NoSlope),
    }
}

/// The rod whose |dz(L)| matches `obs`, C/A as in `problem`.
///
/// # Errors
/// The case's own errors, a zero load or extension, an observation that needs a non-finite
/// stiffness, and (internal) a re-solve that does not reproduce the observation to 1e-8.
pub fn stiffness_for(problem: &Problem, obs: Observation) -> Result<StiffnessFit, InverseError> {
    let at_case = problem.solve().map_err(InverseError::Case)?;
    let dz0 = at_case.extension.dz;
    let target = match obs {
        Observation::Extension(e) => e,
        Observation::Slope(s) => {
            let (m, _, _) = slope_unit(&problem.load)?;
            if m == 0.0 {
                return Err(InverseError::ZeroLoad);
            }
            s * m.abs()
        }
    };
    if !(dz0.is_finite() && dz0 != 0.0) {
        return Err(InverseError::NoExtension { dz: dz0 });
    }
    let a0 = problem.rod.bending_stiffness();
    let ratio = problem.rod.twist_stiffness() / a0;
    // dz ~ 1/A at fixed C/A.
    let a = a0 * dz0.abs() / target;
    let rod = LinearRod::new(a, ratio * a).map_err(|_| InverseError::OutOfRange {
        target,
        bending: a,
        twist: ratio * a,
    })?;
    let fitted =
        Problem { rod, ..*problem }.solve().map_err(|source| InverseError::AtFit { bending: a, source })?;
    let dz = fitted.extension.dz.abs();
    if (dz - target).abs() / target >= 1e-8 {
        return Err(InverseError::Mismatch { bending: a, dz, target });
    }
    Ok(StiffnessFit { rod, target, at_case, fitted })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Helix;
    use crate::loads::LineOfAction;

    fn problem(load: LoadCase, c_over_a: f64) -> Problem {
        Problem::new(
            Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap(),
            LinearRod::new(2e-23, c_over_a * 2e-23).unwrap(),
            load,
        )
        .with_viscosity(1e-3)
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
                    moment: [0.0; 3],
                },
                0.7,
            ),
        ] {
            let p = problem(load, c_over_a);
            let dz = p.solve().unwrap().extension.dz;
            let fit = stiffness_for(&p, Observation::Extension(0.3 * dz.abs())).unwrap();
            let rod = fit.rod;
            assert!((rod.bending_stiffness() / (2e-23 / 0.3) - 1.0).abs() < 1e-12);
            assert!((rod.twist_stiffness() / rod.bending_stiffness() / c_over_a - 1.0).abs() < 1e-14);
            // An independent solve at the new stiffness reproduces the observation.
            let fresh =
                Problem { rod: LinearRod::new(rod.bending_stiffness(), rod.twist_stiffness()).unwrap(), ..p };
            let dz1 = fresh.solve().unwrap().extension.dz;
            assert!((dz1.abs() / (0.3 * dz.abs()) - 1.0).abs() < 1e-10, "{load:?}");
            assert_eq!(dz1.signum(), dz.signum());
            assert_eq!(fit.fitted.extension.dz, dz1);
        }
    }

    #[test]
    fn slope_is_extension_per_unit_load() {
        let p = problem(LoadCase::AxialFlow { speed: 10e-6 }, 1.0);
        let dz = p.solve().unwrap().extension.dz.abs();
        let a = stiffness_for(&p, Observation::Extension(dz)).unwrap().rod;
        let b = stiffness_for(&p, Observation::Slope(dz / 10e-6)).unwrap().rod;
        assert!((a.bending_stiffness() / 2e-23 - 1.0).abs() < 1e-12);
        assert!((b.bending_stiffness() / 2e-23 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn zero_loads_and_fields_are_refused() {
        let zero = problem(LoadCase::AxialFlow { speed: 0.0 }, 1.0);
        assert_eq!(stiffness_for(&zero, Observation::Slope(1.0)).unwrap_err(), InverseError::ZeroLoad);
        assert!(matches!(
            stiffness_for(&zero, Observation::Extension(1e-6)),
            Err(InverseError::NoExtension { .. })
        ));
        let field =
            LoadCase::Field { field: 1e6, susceptibility_anisotropy: 1e-25, direction: [0.0, 0.0, 1.0] };
        assert_eq!(slope_unit(&field).unwrap_err(), InverseError::NoSlope);
    }
}
