//! The validated case: plain data in SI units, produced by [`crate::parse_case`].

use crate::warning::CaseWarning;
use flexhelix::LineOfAction;
use flexhelix::RftLambda;
use flexhelix::Theory;
use flexhelix::hydro::ModelKind;
use flexhelix::hydro::keller_rubinow::{DEFAULT_TOLERANCE, Ends};
use flexhelix::hydro::sbt::Collocation;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// A validated case, all values SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub filament: Filament,
    pub elasticity: Elasticity,
    /// Fluid viscosity eta (Pa s); always present for axial-flow and rotation.
    pub viscosity: Option<f64>,
    pub load: Load,
    pub hydrodynamics: Hydrodynamics,
    /// What reading the case noticed (bare numbers read as SI, implausible values); every
    /// report of this case repeats them in its `warnings`.
    pub warnings: Vec<CaseWarning>,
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
    /// Linear (the paper's, default) or geometrically exact rod theory.
    pub theory: Theory,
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
    /// Force F direction at the free end (N; may be negative) along its line of action, plus a
    /// dead end couple `moment` (N m, lab).
    EndForce { force: f64, line_of_action: LineOfAction, direction: [f64; 3], moment: [f64; 3] },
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

// The case as read, for `solve --json` (`case`) and the Python `load_case`: the tables of the
// case file with SI values and every default filled in.

impl Serialize for Case {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(5))?;
        m.serialize_entry("filament", &self.filament)?;
        m.serialize_entry(
            "elasticity",
            &Ordered(vec![
                ("bending_stiffness", V::Num(self.elasticity.bending_stiffness)),
                ("twist_stiffness", V::Num(self.elasticity.twist_stiffness)),
                ("theory", V::Str(self.elasticity.theory.name())),
            ]),
        )?;
        m.serialize_entry("fluid", &Ordered(vec![("viscosity", self.viscosity)]))?;
        m.serialize_entry("load", &self.load)?;
        // The default end treatment (caps of 5 a) depends on the filament: fill it in here.
        let mut hydrodynamics = self.hydrodynamics;
        hydrodynamics.ends =
            Some(hydrodynamics.ends.unwrap_or_else(|| Ends::default_cap(self.filament.filament_radius())));
        m.serialize_entry("hydrodynamics", &hydrodynamics)?;
        m.end()
    }
}

/// A map with its keys in the given order.
struct Ordered<T>(Vec<(&'static str, T)>);

impl<T> FromIterator<(&'static str, T)> for Ordered<T> {
    fn from_iter<I: IntoIterator<Item = (&'static str, T)>>(iter: I) -> Self {
        Ordered(iter.into_iter().collect())
    }
}

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// A JSON-like value of the case tables.
#[derive(Debug, Clone, serde::Serialize)]
#[serde(untagged)]
enum V {
    Num(f64),
    Int(usize),
    Str(&'static str),
    Bool(bool),
    Vec3([f64; 3]),
    Points(Vec<[f64; 3]>),
    Null,
}

impl Serialize for Filament {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut v: Vec<(&str, V)> = vec![("shape", V::Str(self.shape_name()))];
        match self {
            Filament::Helix { radius, pitch, extent, .. } => {
                v.push(("radius", V::Num(*radius)));
                v.push(("pitch", V::Num(*pitch)));
                match extent {
                    HelixExtent::Turns(n) => v.push(("turns", V::Num(*n))),
                    HelixExtent::Length(l) => v.push(("length", V::Num(*l))),
                }
            }
            Filament::Straight { length, .. } => v.push(("length", V::Num(*length))),
            Filament::Ring { radius, .. } => v.push(("radius", V::Num(*radius))),
            Filament::Polyline { points, closed, .. } => {
                v.push(("points", V::Points(points.clone())));
                v.push(("closed", V::Bool(*closed)));
            }
        }
        v.push(("filament_radius", V::Num(self.filament_radius())));
        Ordered(v).serialize(s)
    }
}

impl Serialize for Load {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut v: Vec<(&str, V)> = vec![("kind", V::Str(self.kind_name()))];
        match *self {
            Load::AxialFlow { speed } => v.push(("speed", V::Num(speed))),
            Load::Rotation { angular_velocity } => v.push(("angular_velocity", V::Num(angular_velocity))),
            Load::Weight { force_per_length, direction } => {
                v.push(("force_per_length", V::Num(force_per_length)));
                v.push(("direction", V::Vec3(direction)));
            }
            Load::Field { field, susceptibility_anisotropy, kind, direction } => {
                v.push(("field", V::Num(field)));
                v.push((
                    "field_kind",
                    V::Str(match kind {
                        FieldKind::Electric => "electric",
                        FieldKind::Magnetic => "magnetic",
                    }),
                ));
                v.push(("susceptibility_anisotropy", V::Num(susceptibility_anisotropy)));
                v.push(("direction", V::Vec3(direction)));
            }
            Load::EndForce { force, line_of_action, direction, moment } => {
                v.push(("force", V::Num(force)));
                v.push((
                    "line_of_action",
                    match line_of_action {
                        LineOfAction::Point(p) => V::Vec3(p),
                        other => V::Str(other.name()),
                    },
                ));
                v.push(("direction", V::Vec3(direction)));
                v.push(("moment", V::Vec3(moment)));
            }
        }
        Ordered(v).serialize(s)
    }
}

impl Serialize for Hydrodynamics {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (ends, cap_length) = match self.ends {
            None => ("cap", V::Null),
            Some(Ends::Cap { length }) => ("cap", V::Num(length)),
            Some(Ends::Spheroid) => ("spheroid", V::Null),
        };
        let (zp, zq) = match self.rft_coefficients {
            Some((p, q)) => (V::Num(p), V::Num(q)),
            None => (V::Null, V::Null),
        };
        Ordered(vec![
            ("model", V::Str(self.model.name())),
            ("rft_lambda", V::Str(self.rft_lambda.name())),
            ("segments", self.segments.map_or(V::Null, V::Int)),
            ("collocation", V::Str(self.collocation.name())),
            ("zeta_perp", zp),
            ("zeta_par", zq),
            // Keller-Rubinow: the end treatment with its default filled in (caps of 5 a).
            ("ends", V::Str(ends)),
            ("cap_length", cap_length),
            ("panels", self.panels.map_or(V::Null, V::Int)),
            ("order", self.order.map_or(V::Null, V::Int)),
            ("tolerance", V::Num(self.tolerance)),
        ])
        .serialize(s)
    }
}
