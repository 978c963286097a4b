//! The validated case: plain data in SI units, produced by [`crate::parse_case`].

use flexhelix::LineOfAction;
use flexhelix::RftLambda;
use flexhelix::hydro::ModelKind;
use flexhelix::hydro::keller_rubinow::{DEFAULT_TOLERANCE, Ends};
use flexhelix::hydro::sbt::Collocation;

/// A validated case, all values SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub filament: Filament,
    pub elasticity: Elasticity,
    /// Fluid viscosity eta (Pa s); always present for axial-flow and rotation.
    pub viscosity: Option<f64>,
    pub load: Load,
    pub hydrodynamics: Hydrodynamics,
}

/// Filament centreline and cross-section radius a.
#[derive(Debug, Clone, PartialEq)]
pub enum Filament {
    /// Eq. (1): radius R, signed pitch P (P < 0 left-handed).
    Helix {
        radius: f64,
        pitch: f64,
        extent: HelixExtent,
        filament_radius: f64,
    },
    Straight {
        length: f64,
        filament_radius: f64,
    },
    Ring {
        radius: f64,
        filament_radius: f64,
    },
    /// Points in metres; consecutive points differ; closed ones have at least 3 points and do not
    /// repeat the first point at the end.
    Polyline {
        points: Vec<[f64; 3]>,
        closed: bool,
        filament_radius: f64,
    },
}

/// How long a helix is: number of turns or contour length L (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HelixExtent {
    Turns(f64),
    Length(f64),
}

/// Bending stiffness A and twist stiffness C (N m^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elasticity {
    pub bending_stiffness: f64,
    pub twist_stiffness: f64,
}

/// The load; `direction` is a unit vector (default +z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    /// Fluid moving at +speed z past the clamped filament (m/s; may be negative).
    AxialFlow { speed: f64 },
    /// Filament rotating at omega about +z, fluid at rest (rad/s; may be negative).
    Rotation { angular_velocity: f64 },
    /// Uniform force per length K = w direction (N/m; may be negative).
    Weight { force_per_length: f64, direction: [f64; 3] },
    /// Field of strength `field` >= 0 (V/m or T) along `direction`; torque per length
    /// N = chi_a (t.E)(t x E), Eq. (22), with chi_a = `susceptibility_anisotropy`
    /// (C m/V or A m/T, either sign).
    Field { field: f64, susceptibility_anisotropy: f64, kind: FieldKind, direction: [f64; 3] },
    /// Force F direction at the free end (N; may be negative).
    EndForce { force: f64, line_of_action: LineOfAction, direction: [f64; 3] },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// `load.field` in V/m, chi_a in C m/V.
    Electric,
    /// `load.field` in T, chi_a in A m/T.
    Magnetic,
}

/// The `[hydrodynamics]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrodynamics {
    pub model: ModelKind,
    pub rft_lambda: RftLambda,
    /// SBT segment count; `None` = chosen automatically.
    pub segments: Option<usize>,
    /// `point` or `averaged` (over [`Collocation::AVERAGED_POINTS`] points).
    pub collocation: Collocation,
    /// User-given RFT coefficients (zeta_perp, zeta_par), N s/m^2; `None` = Eqs. (10)-(11).
    pub rft_coefficients: Option<(f64, f64)>,
    /// Keller-Rubinow end treatment; `None` = caps of 5 a.
    pub ends: Option<Ends>,
    /// Keller-Rubinow panels and nodes per panel; `None` = automatic.
    pub panels: Option<usize>,
    pub order: Option<usize>,
    /// Keller-Rubinow target accuracy of the automatic resolution.
    pub tolerance: f64,
}

impl Default for Hydrodynamics {
    fn default() -> Self {
        Hydrodynamics {
            model: ModelKind::Rft,
            rft_lambda: RftLambda::Turn,
            segments: None,
            collocation: Collocation::Point,
            rft_coefficients: None,
            ends: None,
            panels: None,
            order: None,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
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
    /// The cross-section radius a.
    pub fn filament_radius(&self) -> f64 {
        match *self {
            Filament::Helix { filament_radius, .. }
            | Filament::Straight { filament_radius, .. }
            | Filament::Ring { filament_radius, .. }
            | Filament::Polyline { filament_radius, .. } => filament_radius,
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
}
