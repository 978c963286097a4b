//! The JSON documents of `solve`, `resistance` and `stiffness` (contracts: fields may be added,
//! never renamed or dropped).

use crate::case::Case;
use flexhelix::hydro::Resolution;
use flexhelix::hydro::keller_rubinow::Ends;
use flexhelix::inverse::{Observation, StiffnessFit};
use flexhelix::numerics::vec3::{add, norm};
use flexhelix::{Extension, Problem, Solution};
use serde::Serialize;
use std::collections::BTreeMap;

/// The `solve --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct SolveReport {
    pub filament: FilamentReport,
    pub extension: Extension,
    pub small_parameter: f64,
    pub hydrodynamic_force: [f64; 3],
    pub hydrodynamic_torque: [f64; 3],
    pub warnings: Vec<String>,
    pub load: String,
    pub model: String,
    pub rft_lambda: String,
    /// Slender-body segments (null for RFT and non-hydrodynamic loads).
    pub segments: Option<usize>,
    /// Slender-body collocation, "point" or "averaged (8 points)" (null unless SBT was used).
    pub collocation: Option<String>,
    pub units: BTreeMap<&'static str, &'static str>,
    /// Keller-Rubinow resolution and end treatment (null unless that model was used).
    pub keller_rubinow: Option<KrReport>,
    /// The case as read: the tables of the case file, SI values, defaults filled in.
    pub case: Case,
    /// "linear" or "nonlinear" (`[elasticity] theory`).
    pub theory: &'static str,
    /// The free end, deformed, lab frame.
    pub tip: TipReport,
    /// The linear theory's answer for the same case (nonlinear theory only, else null).
    pub linear: Option<LinearReport>,
    /// max over s of a |Omega - Omega0|, the largest surface strain (nonlinear only, else null).
    pub max_strain: Option<f64>,
    /// How the nonlinear solve went (nonlinear only, else null).
    pub solver: Option<SolverReport>,
}

/// The free end.
#[derive(Debug, Clone, Serialize)]
pub struct TipReport {
    /// r(L), m.
    pub position: [f64; 3],
    /// r(L) - r0(L), m.
    pub displacement: [f64; 3],
    /// Angle of the rotation taking the rest tip frame to the deformed one, rad.
    pub rotation_angle: f64,
}

/// The linear theory's extension.
#[derive(Debug, Clone, Serialize)]
pub struct LinearReport {
    pub dz: f64,
    pub f: f64,
}

/// Newton and continuation statistics of a nonlinear solve.
#[derive(Debug, Clone, Serialize)]
pub struct SolverReport {
    pub newton_iterations: usize,
    pub continuation_steps: usize,
    /// Largest residual of the collocation equations at the end, in the rod's internal units.
    pub residual: f64,
}

/// How the Keller-Rubinow model resolved the filament.
#[derive(Debug, Clone, Serialize)]
pub struct KrReport {
    /// Interior Gauss-Legendre panels and nodes per panel.
    pub panels: usize,
    pub order: usize,
    /// "cap" or "spheroid".
    pub ends: &'static str,
    /// Length of each end cap, m (null for spheroidal ends).
    pub cap_length: Option<f64>,
    /// Target accuracy of the automatic resolution.
    pub tolerance: f64,
}

impl KrReport {
    /// The report of a resolution, with the case's end treatment (caps of 5 a by default).
    pub fn new(case: &Case, resolution: Resolution) -> Option<Self> {
        let Resolution::Panels { panels, order } = resolution else { return None };
        let h = &case.hydrodynamics;
        let ends = h.ends.unwrap_or_else(|| Ends::default_cap(case.filament.filament_radius()));
        let (ends, cap_length) = match ends {
            Ends::Cap { length } => ("cap", Some(length)),
            Ends::Spheroid => ("spheroid", None),
        };
        Some(KrReport { panels, order, ends, cap_length, tolerance: h.tolerance })
    }
}

/// The helix as solved (a straight rod: its length, zeros for the helix parameters).
#[derive(Debug, Clone, Serialize)]
pub struct FilamentReport {
    /// "helix" or "straight".
    pub shape: &'static str,
    pub pitch_angle: f64,
    pub contour_length: f64,
    pub curvature: f64,
    pub torsion: f64,
    pub turns: f64,
    pub radius: f64,
    pub pitch: f64,
    pub filament_radius: f64,
}

impl SolveReport {
    /// The report of `sol`, the solution of `case`.
    pub fn new(case: &Case, sol: &Solution) -> Self {
        let units = BTreeMap::from([
            ("lengths", "m"),
            ("angles", "rad"),
            ("curvature, torsion", "1/m"),
            ("force", "N"),
            ("torque", "N m"),
            ("f, small_parameter, dz_over_length, turns", "1"),
            ("case", "SI: m, m/s, rad/s, Pa s, N, N/m, N m^2, V/m or T, C m/V or A m/T"),
        ]);
        SolveReport {
            filament: match sol.rod.rest_helix() {
                Some(h) => FilamentReport {
                    shape: "helix",
                    pitch_angle: h.pitch_angle(),
                    contour_length: h.length(),
                    curvature: h.curvature(),
                    torsion: h.torsion(),
                    turns: h.turns(),
                    radius: h.radius(),
                    pitch: h.pitch(),
                    filament_radius: h.filament_radius(),
                },
                None => FilamentReport {
                    shape: "straight",
                    pitch_angle: 0.0,
                    contour_length: sol.rod.length(),
                    curvature: 0.0,
                    torsion: 0.0,
                    turns: 0.0,
                    radius: 0.0,
                    pitch: 0.0,
                    filament_radius: case.filament.filament_radius(),
                },
            },
            extension: sol.extension,
            small_parameter: sol.small_parameter,
            hydrodynamic_force: sol.hydrodynamic_force,
            hydrodynamic_torque: sol.hydrodynamic_torque,
            warnings: sol.warnings.iter().map(|w| w.to_string()).collect(),
            load: case.load.kind_name().into(),
            model: case.hydrodynamics.model.name().into(),
            rft_lambda: case.hydrodynamics.rft_lambda.name().into(),
            segments: sol.resolution.segments(),
            collocation: sol.resolution.segments().map(|_| case.hydrodynamics.collocation.describe()),
            units,
            keller_rubinow: KrReport::new(case, sol.resolution),
            theory: case.elasticity.theory.name(),
            tip: {
                let t = sol.rod.tip();
                TipReport {
                    position: add(sol.rod.rest_position(t.s), t.displacement),
                    displacement: t.displacement,
                    rotation_angle: norm(t.rotation),
                }
            },
            linear: sol.nonlinear.as_ref().map(|n| LinearReport { dz: n.linear.dz, f: n.linear.f }),
            max_strain: sol.nonlinear.as_ref().map(|n| n.max_strain),
            solver: sol.nonlinear.as_ref().map(|n| SolverReport {
                newton_iterations: n.stats.newton_iterations,
                continuation_steps: n.stats.continuation_steps,
                residual: n.stats.residual,
            }),
            case: case.clone(),
        }
    }

    /// The first number of the report that is not finite, if any.
    pub fn non_finite(&self) -> Option<f64> {
        let f = &self.filament;
        let e = &self.extension;
        [f.pitch_angle, f.contour_length, f.curvature, f.torsion, f.turns, e.dz, e.f]
            .into_iter()
            .chain([self.small_parameter, e.dz_over_length])
            .chain(self.hydrodynamic_force)
            .chain(self.hydrodynamic_torque)
            .chain(self.tip.position)
            .chain([self.tip.rotation_angle])
            .chain(self.linear.iter().flat_map(|l| [l.dz, l.f]))
            .chain(self.max_strain)
            .find(|v| !v.is_finite())
    }
}

/// The `resistance --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct ResistanceReport {
    /// (F, T) = -R (U, Omega) for the filament moving through fluid at rest; F, T exerted by the
    /// fluid on the filament, T about `about`.
    pub resistance_matrix: [[f64; 6]; 6],
    pub order: [&'static str; 6],
    pub about: [f64; 3],
    /// Slender-body segments (null for RFT).
    pub segments: Option<usize>,
    /// Slender-body collocation (null for RFT).
    pub collocation: Option<String>,
    pub units: [[&'static str; 2]; 2],
    /// The model that produced the matrix: "rft" or "sbt" (`hydrodynamics.model`).
    pub model: String,
    /// lambda reading of the RFT coefficients (used by "rft"; helices only).
    pub rft_lambda: String,
    /// The case's warnings, and a note when an entry is zero only because the model leaves it
    /// out (a straight filament spinning about its own axis).
    pub warnings: Vec<String>,
}

/// The `stiffness --json` document (`bending_stiffness`, `twist_stiffness` in N m^2).
#[derive(Debug, Clone, Serialize)]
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

impl StiffnessReport {
    /// The report of a fit of `problem` (built from `case`) to `obs`; `observed_unit` is the SI
    /// unit of the observation.
    pub fn new(
        case: &Case,
        problem: &Problem,
        obs: Observation,
        unit: &'static str,
        fit: &StiffnessFit,
    ) -> Self {
        let (observed, observed_value) = match obs {
            Observation::Extension(e) => ("extension", e),
            Observation::Slope(s) => ("slope", s),
        };
        StiffnessReport {
            bending_stiffness: fit.rod.bending_stiffness(),
            twist_stiffness: fit.rod.twist_stiffness(),
            observed,
            observed_value,
            observed_unit: unit,
            target_extension: fit.target,
            dz: fit.fitted.extension.dz,
            dz_at_case_stiffness: fit.at_case.extension.dz,
            case_bending_stiffness: problem.rod.bending_stiffness(),
            case_twist_stiffness: problem.rod.twist_stiffness(),
            small_parameter: fit.fitted.small_parameter,
            load: case.load.kind_name().into(),
            model: case.hydrodynamics.model.name().into(),
            rft_lambda: case.hydrodynamics.rft_lambda.name().into(),
            warnings: fit.fitted.warnings.iter().map(|w| w.to_string()).collect(),
        }
    }
}
