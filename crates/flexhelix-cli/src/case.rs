//! Case files: TOML in, a validated plain-data [`Case`] in SI units out.
//!
//! ```toml
//! [filament]
//! shape = "helix"               # helix | straight | ring | polyline   (default "helix")
//! radius = "0.22 um"            # helix radius R (ring: radius of the centre circle)
//! pitch = "-2.4 um"             # helix: signed, negative = left-handed
//! turns = 4                     # helix: or `length = "11.08 um"`; exactly one of the two
//! filament_radius = "0.01 um"   # a, all shapes
//! # straight: length = "10 um"; polyline: points = "path.csv", closed = false
//!
//! [elasticity]
//! bending_stiffness = "1e-24 N m^2"   # A
//! twist_stiffness = "1e-24 N m^2"     # C, optional, default A
//!
//! [fluid]
//! viscosity = "1e-3 Pa s"             # required for axial-flow and rotation
//!
//! [load]
//! kind = "rotation"                   # axial-flow | rotation | weight | field | end-force
//! angular_velocity = "100 Hz"         # Hz = revolutions per second: omega = 2 pi f
//!
//! [hydrodynamics]                     # optional table
//! model = "rft"                       # rft (default) | sbt
//! rft_lambda = "turn"                 # turn (default) | radian
//! segments = 400                      # sbt: optional
//! collocation = "point"               # point (default) | averaged
//! zeta_perp = "2 mPa s"               # optional user-given RFT coefficients (N s/m^2), with zeta_par
//! zeta_par = "1.5 mPa s"
//! ```
//!
//! Rules (see [`CASE_KEYS`] for every key, its value and where it applies):
//! * Every dimensional value is a string with a unit (see [`flexhelix::units`]) or a bare
//!   number, taken as SI. The field strength `load.field` must carry a unit (`V/m` or `T`),
//!   since its unit decides between an electric and a magnetic field.
//! * Unknown keys, and keys that do not belong to the chosen `filament.shape` or `load.kind`,
//!   are errors. `[hydrodynamics]` keys are accepted with either model, so one file can be
//!   run under both.
//! * `load.direction = [x, y, z]` (weight, field, end-force; default `[0, 0, 1]`) is
//!   normalised; a zero vector is an error. Loads without it act along +z.
//! * Axial flow is fluid moving at +speed z past the clamped filament; rotation is the filament
//!   turning at `angular_velocity` about +z, fluid at rest.
//! * End force `line_of_action`: `"axis"` = the line of action is the helix axis (the force
//!   carries a moment R F at s = L, Eq. (23)); `"tip"` = it passes through the free end r(L),
//!   no end moment (Eq. (24)).
//! * Geometry checks that need the filament model (a < R, overlapping turns) are left to the
//!   library.
//!
//! Polyline files: see [`read_polyline`].

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use flexhelix::units::{self, Dimension, UnitError, dimension_name};
use serde::Deserialize;
use toml::Spanned;

// ---------------------------------------------------------------------------------------------
// Output: plain data, SI.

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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineOfAction {
    /// Along the helix axis: moment R F at s = L (Eq. 23).
    Axis,
    /// Through the free end r(L): no end moment (Eq. 24).
    Tip,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// Resistive-force theory, Eq. (9).
    Rft,
    /// Slender-body theory, Eqs. (17)-(19).
    Sbt,
}

/// lambda in ln(lambda/a) of the RFT drag coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RftLambda {
    /// lambda = 2 pi R/|sin alpha|, the arc length of one turn.
    Turn,
    /// lambda = R/|sin alpha|, as printed.
    Radian,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Collocation {
    /// One collocation point per segment (the paper).
    Point,
    /// Velocity averaged over each segment.
    Averaged,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrodynamics {
    pub model: Model,
    pub rft_lambda: RftLambda,
    /// SBT segment count; `None` = chosen automatically.
    pub segments: Option<usize>,
    pub collocation: Collocation,
    /// User-given RFT coefficients (zeta_perp, zeta_par), N s/m^2; `None` = Eqs. (10)-(11).
    pub rft_coefficients: Option<(f64, f64)>,
}

impl Default for Hydrodynamics {
    fn default() -> Self {
        Hydrodynamics {
            model: Model::Rft,
            rft_lambda: RftLambda::Turn,
            segments: None,
            collocation: Collocation::Point,
            rft_coefficients: None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The key list: single source of truth for applicability and for the reference doc.

/// What a key's value must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// A unit string or bare SI number of one of these dimensions.
    Quantity(&'static [Dimension]),
    /// A plain TOML number (integer or float).
    Number,
    /// A TOML integer.
    Integer,
    Bool,
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// A file path string, relative to the case file's directory.
    Path,
    /// An array of three numbers.
    Vector,
}

impl ValueKind {
    /// Human description, e.g. `length (m)`, `one of "rft", "sbt"`.
    pub fn describe(&self) -> String {
        match self {
            ValueKind::Quantity(dims) => {
                dims.iter().map(|d| dimension_name(*d)).collect::<Vec<_>>().join(" or ")
            }
            ValueKind::Number => "number".into(),
            ValueKind::Integer => "integer".into(),
            ValueKind::Bool => "boolean".into(),
            ValueKind::Choice(c) => format!("one of {}", quoted_list(c)),
            ValueKind::Path => "file path".into(),
            ValueKind::Vector => "array of 3 numbers".into(),
        }
    }
}

/// One key of the case file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CaseKey {
    /// `table.key`, as written in the file.
    pub key: &'static str,
    pub value: ValueKind,
    /// Shapes (for `[filament]`) or load kinds (for `[load]`) the key belongs to; empty = all.
    pub applies_to: &'static [&'static str],
    /// Default when absent, if any.
    pub default: Option<&'static str>,
    pub description: &'static str,
}

/// Values of `filament.shape`.
pub const SHAPES: &[&str] = &["helix", "straight", "ring", "polyline"];
/// Values of `load.kind`.
pub const LOAD_KINDS: &[&str] = &["axial-flow", "rotation", "weight", "field", "end-force"];
/// The tables of a case file.
pub const TABLES: &[&str] = &["filament", "elasticity", "fluid", "load", "hydrodynamics"];

const fn key(
    key: &'static str,
    value: ValueKind,
    applies_to: &'static [&'static str],
    default: Option<&'static str>,
    description: &'static str,
) -> CaseKey {
    CaseKey { key, value, applies_to, default, description }
}

use Dimension as D;
use ValueKind as V;

/// Every key a case file may contain (the parser accepts exactly these; tested).
pub const CASE_KEYS: &[CaseKey] = &[
    key("filament.shape", V::Choice(SHAPES), &[], Some("helix"), "centreline shape"),
    key(
        "filament.radius",
        V::Quantity(&[D::LENGTH]),
        &["helix", "ring"],
        None,
        "helix radius R (ring: radius of the centre circle); required",
    ),
    key(
        "filament.pitch",
        V::Quantity(&[D::LENGTH]),
        &["helix"],
        None,
        "signed helix pitch P, nonzero; negative = left-handed; required",
    ),
    key(
        "filament.turns",
        V::Number,
        &["helix"],
        None,
        "number of turns, positive; exactly one of `turns` and `length`",
    ),
    key(
        "filament.length",
        V::Quantity(&[D::LENGTH]),
        &["helix", "straight"],
        None,
        "contour length L (helix: exactly one of `turns` and `length`; straight: required)",
    ),
    key(
        "filament.filament_radius",
        V::Quantity(&[D::LENGTH]),
        &[],
        None,
        "filament (cross-section) radius a; required",
    ),
    key(
        "filament.points",
        V::Path,
        &["polyline"],
        None,
        "CSV file of centreline points, header x,y,z or with a length unit such as x_um; required",
    ),
    key("filament.closed", V::Bool, &["polyline"], Some("false"), "whether the polyline closes on itself"),
    key(
        "elasticity.bending_stiffness",
        V::Quantity(&[D::BENDING_STIFFNESS]),
        &[],
        None,
        "bending stiffness A, positive; required",
    ),
    key(
        "elasticity.twist_stiffness",
        V::Quantity(&[D::BENDING_STIFFNESS]),
        &[],
        Some("= bending_stiffness"),
        "twist stiffness C, positive",
    ),
    key(
        "fluid.viscosity",
        V::Quantity(&[D::VISCOSITY]),
        &[],
        None,
        "fluid viscosity eta, positive; required for axial-flow and rotation",
    ),
    key("load.kind", V::Choice(LOAD_KINDS), &[], None, "the load; required"),
    key(
        "load.speed",
        V::Quantity(&[D::VELOCITY]),
        &["axial-flow"],
        None,
        "fluid speed along +z past the clamped filament (any sign); required",
    ),
    key(
        "load.angular_velocity",
        V::Quantity(&[D::ANGULAR_VELOCITY]),
        &["rotation"],
        None,
        "filament angular velocity about +z (any sign; Hz = revolutions per second); required",
    ),
    key(
        "load.force_per_length",
        V::Quantity(&[D::FORCE_PER_LENGTH]),
        &["weight"],
        None,
        "uniform force per length along `direction` (any sign); required",
    ),
    key(
        "load.field",
        V::Quantity(&[D::ELECTRIC_FIELD, D::MAGNETIC_FIELD]),
        &["field"],
        None,
        "field strength, >= 0, with a unit: V/m = electric, T = magnetic; required",
    ),
    key(
        "load.susceptibility_anisotropy",
        V::Quantity(&[D::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH, D::MAGNETIC_SUSCEPTIBILITY_PER_LENGTH]),
        &["field"],
        None,
        "chi_a of Eq. (22), any sign; C m/V for an electric field, A m/T for a magnetic one; required",
    ),
    key(
        "load.force",
        V::Quantity(&[D::FORCE]),
        &["end-force"],
        None,
        "end force along `direction` (any sign); required",
    ),
    key(
        "load.line_of_action",
        V::Choice(&["axis", "tip"]),
        &["end-force"],
        None,
        "axis: along the helix axis (end moment R F, Eq. 23); tip: through r(L), no end moment (Eq. 24); required",
    ),
    key(
        "load.direction",
        V::Vector,
        &["weight", "field", "end-force"],
        Some("[0, 0, 1]"),
        "direction of the load, normalised; must not be zero",
    ),
    key(
        "hydrodynamics.model",
        V::Choice(&["rft", "sbt"]),
        &[],
        Some("rft"),
        "rft: resistive-force theory, Eq. (9); sbt: slender-body theory",
    ),
    key(
        "hydrodynamics.rft_lambda",
        V::Choice(&["turn", "radian"]),
        &[],
        Some("turn"),
        "lambda in ln(lambda/a): turn = 2 pi R/|sin alpha|, radian = R/|sin alpha|",
    ),
    key("hydrodynamics.segments", V::Integer, &[], Some("automatic"), "number of SBT segments, >= 1"),
    key(
        "hydrodynamics.collocation",
        V::Choice(&["point", "averaged"]),
        &[],
        Some("point"),
        "SBT collocation: point (the paper) or averaged over each segment",
    ),
    key(
        "hydrodynamics.zeta_perp",
        V::Quantity(&[D::VISCOSITY]),
        &[],
        Some("4 pi eta / ln(lambda/a)"),
        "user-given RFT perpendicular drag coefficient per length (N s/m^2); with `zeta_par`",
    ),
    key(
        "hydrodynamics.zeta_par",
        V::Quantity(&[D::VISCOSITY]),
        &[],
        Some("2 pi eta / ln(lambda/a)"),
        "user-given RFT parallel drag coefficient per length (N s/m^2); with `zeta_perp`; f still uses Eq. (11)",
    ),
];

fn case_key(path: &str) -> Option<&'static CaseKey> {
    CASE_KEYS.iter().find(|k| k.key == path)
}

fn keys_of_table(table: &str) -> impl Iterator<Item = &'static CaseKey> {
    let prefix = format!("{table}.");
    CASE_KEYS.iter().filter(move |k| k.key.starts_with(&prefix))
}

fn short(k: &CaseKey) -> &'static str {
    k.key.split_once('.').map_or(k.key, |(_, s)| s)
}

fn quoted_list(items: &[&str]) -> String {
    items.iter().map(|s| format!("\"{s}\"")).collect::<Vec<_>>().join(", ")
}

// ---------------------------------------------------------------------------------------------
// Errors.

/// Line and column (1-based, columns in characters) in the case file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

fn at_suffix(loc: &Option<Location>) -> String {
    loc.map(|l| format!(" ({l})")).unwrap_or_default()
}

/// Everything that can be wrong with a case file. Keys are written `table.key`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("case file is not valid TOML{}: {message}", at_suffix(.at))]
    Syntax { at: Option<Location>, message: String },
    #[error("unknown key `{key}`{}; allowed keys {allowed}", at_suffix(.at))]
    UnknownKey {
        key: String,
        at: Option<Location>,
        /// E.g. `in [filament]: shape, radius, ...`.
        allowed: String,
    },
    #[error("missing table [{table}]: {why}")]
    MissingTable { table: String, why: String },
    #[error("missing key `{key}`: {why}")]
    MissingKey { key: String, why: String },
    #[error("{key} = {value}{}: {expected}", at_suffix(.at))]
    InvalidValue {
        key: String,
        /// As written in the file.
        value: String,
        at: Option<Location>,
        expected: String,
    },
    #[error("`{key}`{}: {message}", at_suffix(.at))]
    WrongType { key: String, at: Option<Location>, message: String },
    #[error("key `{key}`{} does not apply to {selector}; keys for it: {allowed}", at_suffix(.at))]
    NotApplicable {
        key: String,
        at: Option<Location>,
        /// E.g. `filament.shape = "ring"`.
        selector: String,
        allowed: String,
    },
    #[error("{message}")]
    Conflict { keys: Vec<String>, message: String },
    #[error("cannot read polyline file `{}`: {message}", .path.display())]
    PolylineFile { path: PathBuf, message: String },
    #[error("polyline file `{}`, header: {message}", .path.display())]
    PolylineHeader { path: PathBuf, message: String },
    #[error("polyline file `{}`, line {line}, column {column}: `{value}` {message}", .path.display())]
    PolylineValue { path: PathBuf, line: u64, column: String, value: String, message: String },
    #[error("polyline file `{}`: {message}", .path.display())]
    PolylineShape { path: PathBuf, message: String },
}

fn location(text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let col_start = before.rfind('\n').map_or(0, |i| i + 1);
    Location { line, column: before[col_start..].chars().count() + 1 }
}

// ---------------------------------------------------------------------------------------------
// Raw (serde) layer: structure and unknown keys only; every value is checked by hand below.

type RawValue = Option<Spanned<toml::Value>>;

macro_rules! raw_table {
    ($name:ident { $($field:ident),* $(,)? }) => {
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields, expecting = "a table")]
        struct $name {
            $($field: RawValue,)*
        }
        impl $name {
            fn entries(&self) -> Vec<(&'static str, &Spanned<toml::Value>)> {
                let mut v = Vec::new();
                $(if let Some(x) = &self.$field {
                    v.push((stringify!($field), x));
                })*
                v
            }
        }
    };
}

raw_table!(RawFilament { shape, radius, pitch, turns, length, filament_radius, points, closed });
raw_table!(RawElasticity { bending_stiffness, twist_stiffness });
raw_table!(RawFluid { viscosity });
raw_table!(RawLoad {
    kind,
    speed,
    angular_velocity,
    force_per_length,
    field,
    susceptibility_anisotropy,
    force,
    line_of_action,
    direction
});
raw_table!(RawHydrodynamics { model, rft_lambda, segments, collocation, zeta_perp, zeta_par });

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the tables of a case file")]
struct RawCase {
    filament: Option<Spanned<RawFilament>>,
    elasticity: Option<Spanned<RawElasticity>>,
    fluid: Option<Spanned<RawFluid>>,
    load: Option<Spanned<RawLoad>>,
    hydrodynamics: Option<Spanned<RawHydrodynamics>>,
}

/// Every key of the document: (dotted path, key name, key span, value span, value type).
type KeySpans = Vec<(String, String, std::ops::Range<usize>, std::ops::Range<usize>, &'static str)>;

fn collect_keys(table: &toml::de::DeTable<'_>, prefix: &str, out: &mut KeySpans) {
    for (k, v) in table.iter() {
        let name = k.get_ref().to_string();
        let path = if prefix.is_empty() { name.clone() } else { format!("{prefix}.{name}") };
        out.push((path.clone(), name, k.span(), v.span(), v.get_ref().type_str()));
        match v.get_ref() {
            toml::de::DeValue::Table(t) => collect_keys(t, &path, out),
            toml::de::DeValue::Array(a) => {
                for item in a.iter() {
                    if let Some(t) = item.get_ref().as_table() {
                        collect_keys(t, &path, out);
                    }
                }
            }
            _ => {}
        }
    }
}

/// Dotted path of the key an error at `span` refers to: the key named `name` (if given) nearest
/// to the span, else the deepest key whose key or value span contains the span's start.
fn key_path_at(keys: &KeySpans, span: &std::ops::Range<usize>, name: Option<&str>) -> Option<String> {
    let pos = span.start;
    let contains = |r: &std::ops::Range<usize>| r.contains(&pos) || r.start == pos;
    if let Some(name) = name {
        return keys
            .iter()
            .filter(|(_, n, _, _, _)| n == name)
            .min_by_key(|(_, _, ks, _, _)| {
                if contains(ks) || (span.start <= ks.start && ks.end <= span.end) {
                    0
                } else {
                    1 + ks.start.abs_diff(pos)
                }
            })
            .map(|(p, _, _, _, _)| p.clone());
    }
    keys.iter()
        .filter(|(_, _, ks, vs, _)| contains(ks) || contains(vs))
        .max_by_key(|(p, _, _, _, _)| p.matches('.').count())
        .map(|(p, _, _, _, _)| p.clone())
}

fn allowed_in(table: &str) -> String {
    if table.is_empty() {
        return format!(
            "at the top level: the tables {}",
            TABLES.iter().map(|t| format!("[{t}]")).collect::<Vec<_>>().join(", ")
        );
    }
    format!("in [{table}]: {}", keys_of_table(table).map(short).collect::<Vec<_>>().join(", "))
}

fn deserialize_raw(text: &str) -> Result<(RawCase, KeySpans), CaseError> {
    let doc = toml::de::DeTable::parse(text).map_err(|e| CaseError::Syntax {
        at: e.span().map(|s| location(text, s.start)),
        message: e.message().trim().to_string(),
    })?;
    let mut keys = KeySpans::new();
    collect_keys(doc.get_ref(), "", &mut keys);
    let raw = toml::from_str::<RawCase>(text).map_err(|e| {
        let msg = e.message().trim().to_string();
        let span = e.span();
        let unknown =
            msg.strip_prefix("unknown field `").map(|rest| rest.split('`').next().unwrap_or("").to_string());
        let path = span.as_ref().and_then(|s| key_path_at(&keys, s, unknown.as_deref()));
        // Locate the key itself when it is known.
        let loc = path
            .as_ref()
            .and_then(|p| keys.iter().find(|(kp, _, _, _, _)| kp == p))
            .filter(|_| unknown.is_some())
            .map(|(_, _, ks, _, _)| location(text, ks.start))
            .or_else(|| span.as_ref().map(|s| location(text, s.start)));
        if let Some(name) = unknown {
            let full = path.unwrap_or(name);
            let table = match full.rsplit_once('.') {
                Some((t, _)) => t.to_string(),
                None => String::new(),
            };
            CaseError::UnknownKey { key: full, at: loc, allowed: allowed_in(&table) }
        } else {
            let found = path.as_ref().and_then(|p| keys.iter().find(|(kp, _, _, _, _)| kp == p));
            let message = match found {
                // The only typed values are the tables themselves.
                Some((p, _, _, _, ty)) if TABLES.contains(&p.as_str()) => {
                    format!("expected a table [{p}], found {ty}")
                }
                _ => msg,
            };
            CaseError::WrongType { key: path.unwrap_or_else(|| "(case file)".into()), at: loc, message }
        }
    })?;
    Ok((raw, keys))
}

// ---------------------------------------------------------------------------------------------
// Value checks.

struct Entry<'a> {
    key: String,
    written: &'a str,
    /// Where the value starts.
    at: Option<Location>,
    /// Where the key starts.
    key_at: Option<Location>,
    value: &'a toml::Value,
}

impl Entry<'_> {
    fn invalid(&self, expected: impl Into<String>) -> CaseError {
        CaseError::InvalidValue {
            key: self.key.clone(),
            value: self.written.to_string(),
            at: self.at,
            expected: expected.into(),
        }
    }

    fn number(&self) -> Option<f64> {
        match self.value {
            toml::Value::Integer(i) => Some(*i as f64),
            toml::Value::Float(x) => Some(*x),
            _ => None,
        }
    }

    /// A quantity of one of `dims`; a bare number is SI of `dims[0]` if there is only one.
    fn quantity(&self, dims: &[Dimension]) -> Result<(f64, Dimension), CaseError> {
        let want = dims.iter().map(|d| a_dim(*d)).collect::<Vec<_>>().join(" or ");
        let bare_ambiguous =
            || self.invalid(format!("expected {want}; a bare number is ambiguous here, so give a unit"));
        let (v, d) = match self.value {
            toml::Value::String(s) => match units::parse_quantity(s) {
                Ok(q) if units::is_bare_number(s) => {
                    if dims.len() != 1 {
                        return Err(bare_ambiguous());
                    }
                    (q.value, dims[0])
                }
                Ok(q) => {
                    if !dims.contains(&q.dim) {
                        return Err(self.invalid(format!("expected {want}, got {}", dimension_name(q.dim))));
                    }
                    (q.value, q.dim)
                }
                Err(e) => return Err(self.invalid(format!("expected {want}: {}", unit_reason(&e)))),
            },
            toml::Value::Integer(_) | toml::Value::Float(_) => {
                if dims.len() != 1 {
                    return Err(bare_ambiguous());
                }
                (self.number().unwrap_or(f64::NAN), dims[0])
            }
            other => {
                return Err(self.invalid(format!(
                    "expected {want}: a string with a unit such as \"{}\" or a bare number in SI, not {}",
                    example_unit(dims[0]),
                    a_type(other.type_str())
                )));
            }
        };
        if !v.is_finite() {
            return Err(self.invalid(format!("expected {want}, a finite value")));
        }
        Ok((v, d))
    }

    fn quantity1(&self, d: Dimension) -> Result<f64, CaseError> {
        self.quantity(&[d]).map(|(v, _)| v)
    }

    fn positive(&self, d: Dimension) -> Result<f64, CaseError> {
        let v = self.quantity1(d)?;
        if v > 0.0 { Ok(v) } else { Err(self.invalid(format!("must be a positive {}", dimension_name(d)))) }
    }

    fn choice(&self, allowed: &[&'static str]) -> Result<&'static str, CaseError> {
        match self.value {
            toml::Value::String(s) => allowed
                .iter()
                .find(|a| **a == s.as_str())
                .copied()
                .ok_or_else(|| self.invalid(format!("expected one of {}", quoted_list(allowed)))),
            _ => Err(self.invalid(format!("expected one of the strings {}", quoted_list(allowed)))),
        }
    }
}

fn a_type(t: &str) -> String {
    let article = if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("{article} {t}")
}

fn a_dim(d: Dimension) -> String {
    let name = dimension_name(d);
    if !name.contains('(') {
        return format!("a quantity in {name}");
    }
    let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("{article} {name}")
}

fn example_unit(d: Dimension) -> &'static str {
    match d {
        D::LENGTH => "0.22 um",
        D::VELOCITY => "10 um/s",
        D::ANGULAR_VELOCITY => "100 Hz",
        D::VISCOSITY => "1 mPa s",
        D::FORCE => "1 pN",
        D::FORCE_PER_LENGTH => "1 pN/um",
        D::BENDING_STIFFNESS => "1e-24 N m^2",
        D::ELECTRIC_FIELD => "1e6 V/m",
        D::MAGNETIC_FIELD => "10 mT",
        D::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH => "5e-25 C m/V",
        D::MAGNETIC_SUSCEPTIBILITY_PER_LENGTH => "1e-20 A m/T",
        _ => "1",
    }
}

fn unit_reason(e: &UnitError) -> String {
    match e {
        UnitError::WrongDimension { got, .. } => format!("got {}", dimension_name(*got)),
        e => e.to_string(),
    }
}

/// One table's entries, by short key.
struct Table<'a> {
    name: &'static str,
    entries: BTreeMap<&'static str, Entry<'a>>,
}

impl<'a> Table<'a> {
    fn new(
        name: &'static str,
        raw: Vec<(&'static str, &'a Spanned<toml::Value>)>,
        text: &'a str,
        keys: &KeySpans,
    ) -> Self {
        let entries = raw
            .into_iter()
            .map(|(k, v)| {
                let span = v.span();
                let written = text.get(span.clone()).unwrap_or("").trim();
                let key = format!("{name}.{k}");
                let key_at = keys
                    .iter()
                    .find(|(p, _, _, _, _)| *p == key)
                    .map(|(_, _, ks, _, _)| location(text, ks.start));
                (k, Entry { key, written, key_at, at: Some(location(text, span.start)), value: v.get_ref() })
            })
            .collect();
        Table { name, entries }
    }

    fn get(&self, k: &str) -> Option<&Entry<'a>> {
        self.entries.get(k)
    }

    fn require(&self, k: &str, why: &str) -> Result<&Entry<'a>, CaseError> {
        self.get(k)
            .ok_or_else(|| CaseError::MissingKey { key: format!("{}.{k}", self.name), why: why.to_string() })
    }

    /// Keys that do not belong to `selector_value` (a shape or a load kind) are errors.
    fn check_applicable(
        &self,
        selector_key: &str,
        selector_value: &str,
        defaulted: bool,
    ) -> Result<(), CaseError> {
        for (k, e) in &self.entries {
            let Some(ck) = case_key(&e.key) else {
                continue;
            };
            if !ck.applies_to.is_empty() && !ck.applies_to.contains(&selector_value) {
                let allowed = keys_of_table(self.name)
                    .filter(|c| c.applies_to.is_empty() || c.applies_to.contains(&selector_value))
                    .map(short)
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(CaseError::NotApplicable {
                    key: format!("{}.{k}", self.name),
                    at: e.key_at.or(e.at),
                    selector: format!(
                        "{}.{selector_key} = \"{selector_value}\"{}",
                        self.name,
                        if defaulted { " (the default)" } else { "" }
                    ),
                    allowed,
                });
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// parse_case.

/// Parses and validates a case file. `base_dir` is the case file's directory (relative
/// polyline paths are resolved against it).
pub fn parse_case(text: &str, base_dir: &Path) -> Result<Case, CaseError> {
    parse_case_with(text, base_dir, &|p: &Path| std::fs::read_to_string(p))
}

/// [`parse_case`] with the polyline file read by `read_file` (given the resolved path) instead
/// of the file system, e.g. from memory when fuzzing.
pub fn parse_case_with(
    text: &str,
    base_dir: &Path,
    read_file: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Case, CaseError> {
    let (raw, keys) = deserialize_raw(text)?;
    fn table<'a>(
        name: &'static str,
        entries: Option<Vec<(&'static str, &'a Spanned<toml::Value>)>>,
        text: &'a str,
        keys: &KeySpans,
    ) -> Table<'a> {
        Table::new(name, entries.unwrap_or_default(), text, keys)
    }
    let need = |name: &str, present: bool, why: &str| -> Result<(), CaseError> {
        if present { Ok(()) } else { Err(CaseError::MissingTable { table: name.into(), why: why.into() }) }
    };
    need("filament", raw.filament.is_some(), "every case needs the filament geometry")?;
    need("elasticity", raw.elasticity.is_some(), "every case needs the bending stiffness")?;
    need("load", raw.load.is_some(), "every case needs a load")?;

    let fil = table("filament", raw.filament.as_ref().map(|t| t.get_ref().entries()), text, &keys);
    let ela = table("elasticity", raw.elasticity.as_ref().map(|t| t.get_ref().entries()), text, &keys);
    let flu = table("fluid", raw.fluid.as_ref().map(|t| t.get_ref().entries()), text, &keys);
    let lod = table("load", raw.load.as_ref().map(|t| t.get_ref().entries()), text, &keys);
    let hyd = table("hydrodynamics", raw.hydrodynamics.as_ref().map(|t| t.get_ref().entries()), text, &keys);

    let filament = parse_filament(&fil, base_dir, read_file)?;

    let bending_stiffness = ela
        .require("bending_stiffness", "the bending stiffness A is required")?
        .positive(D::BENDING_STIFFNESS)?;
    let twist_stiffness = match ela.get("twist_stiffness") {
        Some(e) => e.positive(D::BENDING_STIFFNESS)?,
        None => bending_stiffness,
    };

    let viscosity = match flu.get("viscosity") {
        Some(e) => Some(e.positive(D::VISCOSITY)?),
        None => None,
    };

    let load = parse_load(&lod)?;
    if matches!(load, Load::AxialFlow { .. } | Load::Rotation { .. }) && viscosity.is_none() {
        let kind = if matches!(load, Load::AxialFlow { .. }) { "axial-flow" } else { "rotation" };
        return Err(CaseError::MissingKey {
            key: "fluid.viscosity".into(),
            why: format!(
                "load.kind = \"{kind}\" is a viscous load, proportional to the viscosity; add [fluid] viscosity = \"1 mPa s\" or similar"
            ),
        });
    }

    let hydrodynamics = parse_hydrodynamics(&hyd)?;
    Ok(Case {
        filament,
        elasticity: Elasticity { bending_stiffness, twist_stiffness },
        viscosity,
        load,
        hydrodynamics,
    })
}

fn parse_filament(
    t: &Table<'_>,
    base_dir: &Path,
    read_file: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Filament, CaseError> {
    let (shape, defaulted) = match t.get("shape") {
        Some(e) => (e.choice(SHAPES)?, false),
        None => ("helix", true),
    };
    t.check_applicable("shape", shape, defaulted)?;
    let why = |what: &str| format!("filament.shape = \"{shape}\" needs {what}");
    let filament_radius = t.require("filament_radius", &why("the filament radius a"))?.positive(D::LENGTH)?;
    Ok(match shape {
        "helix" => {
            let radius = t.require("radius", &why("the helix radius R"))?.positive(D::LENGTH)?;
            let p = t.require("pitch", &why("the signed pitch P"))?;
            let pitch = p.quantity1(D::LENGTH)?;
            if pitch == 0.0 {
                return Err(p.invalid("the pitch must be nonzero (negative = left-handed)"));
            }
            let extent = match (t.get("turns"), t.get("length")) {
                (Some(a), Some(b)) => {
                    return Err(CaseError::Conflict {
                        keys: vec!["filament.turns".into(), "filament.length".into()],
                        message: format!(
                            "`filament.turns`{} and `filament.length`{}: give exactly one of them for a helix, not both",
                            at_suffix(&a.key_at),
                            at_suffix(&b.key_at)
                        ),
                    });
                }
                (None, None) => {
                    return Err(CaseError::MissingKey {
                        key: "filament.turns".into(),
                        why: why("exactly one of `filament.turns` and `filament.length`"),
                    });
                }
                (Some(e), None) => match e.number() {
                    Some(n) if n.is_finite() && n > 0.0 => HelixExtent::Turns(n),
                    _ => return Err(e.invalid("expected a positive number of turns")),
                },
                (None, Some(e)) => HelixExtent::Length(e.positive(D::LENGTH)?),
            };
            Filament::Helix { radius, pitch, extent, filament_radius }
        }
        "straight" => Filament::Straight {
            length: t.require("length", &why("the rod length"))?.positive(D::LENGTH)?,
            filament_radius,
        },
        "ring" => Filament::Ring {
            radius: t.require("radius", &why("the ring radius"))?.positive(D::LENGTH)?,
            filament_radius,
        },
        _ => {
            let pe = t.require("points", &why("a CSV file of points"))?;
            let file = match pe.value {
                toml::Value::String(s) if !s.trim().is_empty() => s.clone(),
                _ => return Err(pe.invalid("expected a file path string such as \"path.csv\"")),
            };
            let closed = match t.get("closed") {
                Some(e) => match e.value {
                    toml::Value::Boolean(b) => *b,
                    _ => return Err(e.invalid("expected true or false")),
                },
                None => false,
            };
            let path = base_dir.join(&file);
            let text = read_file(&path)
                .map_err(|e| CaseError::PolylineFile { path: path.clone(), message: e.to_string() })?;
            let points = parse_polyline(&text, &path)?;
            if closed {
                let written = t.get("closed").map_or("true", |e| e.written);
                let bad = |msg: String| CaseError::InvalidValue {
                    key: "filament.closed".into(),
                    value: written.to_string(),
                    at: t.get("closed").and_then(|e| e.at),
                    expected: msg,
                };
                if points.len() < 3 {
                    return Err(bad(format!(
                        "a closed polyline needs at least 3 points; `{}` has {}",
                        path.display(),
                        points.len()
                    )));
                }
                if points.first() == points.last() {
                    return Err(bad(format!(
                        "the last point of `{}` repeats the first; a closed polyline closes itself, so omit it",
                        path.display()
                    )));
                }
            }
            Filament::Polyline { points, closed, filament_radius }
        }
    })
}

fn parse_direction(t: &Table<'_>) -> Result<[f64; 3], CaseError> {
    let Some(e) = t.get("direction") else {
        return Ok(flexhelix::vec3::EZ);
    };
    let expected = "expected an array of three finite numbers [x, y, z], not all zero";
    let toml::Value::Array(items) = e.value else {
        return Err(e.invalid(expected));
    };
    if items.len() != 3 {
        return Err(e.invalid(expected));
    }
    let mut d = [0.0; 3];
    for (i, item) in items.iter().enumerate() {
        d[i] = match item {
            toml::Value::Integer(n) => *n as f64,
            toml::Value::Float(x) if x.is_finite() => *x,
            _ => return Err(e.invalid(expected)),
        };
    }
    let big = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if big == 0.0 {
        return Err(e.invalid("the direction must not be the zero vector"));
    }
    let d = flexhelix::vec3::scale(1.0 / big, d);
    Ok(flexhelix::vec3::scale(1.0 / flexhelix::vec3::norm(d), d))
}

fn parse_load(t: &Table<'_>) -> Result<Load, CaseError> {
    let kind = t
        .require("kind", &format!("the load kind is required, one of {}", quoted_list(LOAD_KINDS)))?
        .choice(LOAD_KINDS)?;
    t.check_applicable("kind", kind, false)?;
    let why = |what: &str| format!("load.kind = \"{kind}\" needs {what}");
    Ok(match kind {
        "axial-flow" => {
            Load::AxialFlow { speed: t.require("speed", &why("the flow speed"))?.quantity1(D::VELOCITY)? }
        }
        "rotation" => Load::Rotation {
            angular_velocity: t
                .require("angular_velocity", &why("the angular velocity"))?
                .quantity1(D::ANGULAR_VELOCITY)?,
        },
        "weight" => Load::Weight {
            force_per_length: t
                .require("force_per_length", &why("the force per length"))?
                .quantity1(D::FORCE_PER_LENGTH)?,
            direction: parse_direction(t)?,
        },
        "field" => {
            let fe = t.require("field", &why("the field strength, in V/m or T"))?;
            let (field, fdim) = fe.quantity(&[D::ELECTRIC_FIELD, D::MAGNETIC_FIELD])?;
            if field < 0.0 {
                return Err(
                    fe.invalid("the field strength must be >= 0; set its sense with `load.direction`")
                );
            }
            let (fkind, sdim, what) = if fdim == D::ELECTRIC_FIELD {
                (FieldKind::Electric, D::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH, "electric")
            } else {
                (FieldKind::Magnetic, D::MAGNETIC_SUSCEPTIBILITY_PER_LENGTH, "magnetic")
            };
            let se = t.require(
                "susceptibility_anisotropy",
                &why("the susceptibility anisotropy chi_a of Eq. (22)"),
            )?;
            let susceptibility_anisotropy = match se.quantity(&[sdim]) {
                Ok((v, _)) => v,
                Err(CaseError::InvalidValue { expected, .. }) => {
                    return Err(se.invalid(format!("load.field = {} is {what}, so {expected}", fe.written)));
                }
                Err(e) => return Err(e),
            };
            Load::Field { field, susceptibility_anisotropy, kind: fkind, direction: parse_direction(t)? }
        }
        _ => Load::EndForce {
            force: t.require("force", &why("the end force"))?.quantity1(D::FORCE)?,
            line_of_action: match t
                .require(
                    "line_of_action",
                    &why("`line_of_action = \"axis\"` (along the helix axis) or \"tip\" (through r(L))"),
                )?
                .choice(&["axis", "tip"])?
            {
                "axis" => LineOfAction::Axis,
                _ => LineOfAction::Tip,
            },
            direction: parse_direction(t)?,
        },
    })
}

fn parse_hydrodynamics(t: &Table<'_>) -> Result<Hydrodynamics, CaseError> {
    let mut h = Hydrodynamics::default();
    if let Some(e) = t.get("model") {
        h.model = match e.choice(&["rft", "sbt"])? {
            "rft" => Model::Rft,
            _ => Model::Sbt,
        };
    }
    if let Some(e) = t.get("rft_lambda") {
        h.rft_lambda = match e.choice(&["turn", "radian"])? {
            "turn" => RftLambda::Turn,
            _ => RftLambda::Radian,
        };
    }
    if let Some(e) = t.get("collocation") {
        h.collocation = match e.choice(&["point", "averaged"])? {
            "point" => Collocation::Point,
            _ => Collocation::Averaged,
        };
    }
    if let Some(e) = t.get("segments") {
        h.segments = match e.value {
            toml::Value::Integer(n) if *n >= 1 => Some(
                usize::try_from(*n).map_err(|_| e.invalid("expected an integer >= 1 that fits in memory"))?,
            ),
            _ => return Err(e.invalid("expected an integer >= 1")),
        };
    }
    match (t.get("zeta_perp"), t.get("zeta_par")) {
        (Some(p), Some(q)) => {
            h.rft_coefficients = Some((p.positive(D::VISCOSITY)?, q.positive(D::VISCOSITY)?))
        }
        (None, None) => {}
        (one, _) => {
            let (given, missing) =
                if one.is_some() { ("zeta_perp", "zeta_par") } else { ("zeta_par", "zeta_perp") };
            return Err(CaseError::Conflict {
                keys: vec![format!("hydrodynamics.{given}"), format!("hydrodynamics.{missing}")],
                message: format!(
                    "`hydrodynamics.{given}` is given without `hydrodynamics.{missing}`: give both RFT coefficients or neither"
                ),
            });
        }
    }
    Ok(h)
}

// ---------------------------------------------------------------------------------------------
// Polyline files.

/// 1-based line of the record csv places at byte `b`: csv's own line count and byte offset
/// include the blank and comment lines it skipped before the record, so skip them here.
fn record_line(text: &str, b: usize) -> u64 {
    let mut b = b.min(text.len());
    while b < text.len() {
        let end = text[b..].find('\n').map_or(text.len(), |i| b + i + 1);
        let l = text[b..end].trim_end_matches(['\n', '\r']);
        if !(l.is_empty() || l.starts_with('#')) {
            break;
        }
        b = end;
    }
    text.as_bytes()[..b].iter().filter(|c| **c == b'\n').count() as u64 + 1
}

/// Reads polyline points (metres) from a CSV file.
///
/// Format: a header of exactly three columns `x,y,z`, each optionally suffixed by `_` and a
/// length unit (`x_um,y_um,z_um`, `x_nm,...`; names case-insensitive, units as in
/// [`flexhelix::units`]); without a suffix the column is in metres. Then one point per line.
/// Blank lines and lines whose first character is `#` are ignored; fields are trimmed.
/// Errors: unreadable file, missing or bad header, a row without three values, a value that is
/// not a finite number (naming line and column), fewer than 2 points, a point equal to the one
/// before it.
pub fn read_polyline(path: &Path) -> Result<Vec<[f64; 3]>, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::PolylineFile { path: path.to_path_buf(), message: e.to_string() })?;
    parse_polyline(&text, path)
}

/// [`read_polyline`] on the text of the file; `path` only names it in errors.
pub fn parse_polyline(text: &str, path: &Path) -> Result<Vec<[f64; 3]>, CaseError> {
    let header_err = |message: String| CaseError::PolylineHeader { path: path.to_path_buf(), message };
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = rdr.headers().map_err(|e| header_err(e.to_string()))?.clone();
    if header.is_empty() || header.iter().all(|h| h.is_empty()) {
        return Err(header_err(
            "the file is empty; expected a header line `x,y,z` (or `x_um,y_um,z_um`) and points".into(),
        ));
    }
    if header.len() != 3 {
        return Err(header_err(format!(
            "expected 3 columns x, y, z, found {}: `{}`",
            header.len(),
            header.iter().collect::<Vec<_>>().join(",")
        )));
    }
    let mut units_of: Vec<Option<String>> = Vec::new();
    for (h, want) in header.iter().zip(["x", "y", "z"]) {
        let (name, unit) = match h.split_once('_') {
            Some((n, u)) => (n, Some(u.trim())),
            None => (h, None),
        };
        if !name.trim().eq_ignore_ascii_case(want) {
            return Err(header_err(format!(
                "column `{h}` should be `{want}` or `{want}_<length unit>` (columns x, y, z in this order)"
            )));
        }
        if let Some(u) = unit {
            match units::parse_as(&format!("1 {u}"), D::LENGTH) {
                Ok(_) if !u.is_empty() && !units::is_bare_number(&format!("1 {u}")) => {}
                Ok(_) => {
                    return Err(header_err(format!(
                        "column `{h}`: expected a length unit after `_`, such as `{want}_um`"
                    )));
                }
                Err(e) => {
                    return Err(header_err(format!(
                        "column `{h}`: `{u}` is not a length unit ({})",
                        unit_reason(&e)
                    )));
                }
            }
        }
        units_of.push(unit.map(str::to_string));
    }

    let mut points: Vec<[f64; 3]> = Vec::new();
    let mut prev_line = 0u64;
    for rec in rdr.records() {
        let rec =
            rec.map_err(|e| CaseError::PolylineFile { path: path.to_path_buf(), message: e.to_string() })?;
        let line = rec.position().map_or(0, |p| record_line(text, p.byte() as usize));
        if rec.iter().all(|f| f.is_empty()) {
            continue;
        }
        if rec.len() != 3 {
            return Err(CaseError::PolylineShape {
                path: path.to_path_buf(),
                message: format!("line {line}: expected 3 values (x, y, z), found {}", rec.len()),
            });
        }
        let mut p = [0.0; 3];
        for i in 0..3 {
            let cell = &rec[i];
            let bad = |message: &str| CaseError::PolylineValue {
                path: path.to_path_buf(),
                line,
                column: header[i].to_string(),
                value: cell.to_string(),
                message: message.to_string(),
            };
            let x: f64 = cell.parse().map_err(|_| bad("is not a number"))?;
            if !x.is_finite() {
                return Err(bad("is not a finite number"));
            }
            p[i] = match &units_of[i] {
                // Fold the unit into the decimal number so that 0.22 um is the f64 nearest 2.2e-7.
                Some(u) => units::parse_as(&format!("{cell} {u}"), D::LENGTH)
                    .map_err(|_| bad("overflows when converted to metres"))?,
                None => x,
            };
        }
        if points.last() == Some(&p) {
            return Err(CaseError::PolylineShape {
                path: path.to_path_buf(),
                message: format!(
                    "line {line} repeats the point on line {prev_line}; consecutive points must differ"
                ),
            });
        }
        points.push(p);
        prev_line = line;
    }
    if points.len() < 2 {
        return Err(CaseError::PolylineShape {
            path: path.to_path_buf(),
            message: format!("a polyline needs at least 2 points, found {}", points.len()),
        });
    }
    Ok(points)
}

#[cfg(test)]
fn serde_fields_of(table: &str) -> Vec<String> {
    // deny_unknown_fields lists the fields serde knows; used to check CASE_KEYS against it.
    let text =
        if table.is_empty() { "zzz_bogus = 1\n".to_string() } else { format!("[{table}]\nzzz_bogus = 1\n") };
    let err = toml::from_str::<RawCase>(&text).expect_err("bogus key accepted");
    let msg = err.message().to_string();
    let list =
        msg.split("expected one of").nth(1).unwrap_or_else(|| msg.split("expected").nth(1).unwrap_or(""));
    // serde writes `a`, `a` or `b`, or one of `a`, `b`, `c`.
    list.replace(" or ", ",")
        .split(',')
        .map(|s| s.trim().trim_matches('`').to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parser (serde's field lists) and CASE_KEYS / TABLES name exactly the same keys.
    #[test]
    fn case_keys_match_the_parser() {
        assert_eq!(serde_fields_of(""), TABLES);
        for table in TABLES {
            let ours: Vec<&str> = keys_of_table(table).map(short).collect();
            let serde = serde_fields_of(table);
            assert_eq!(serde, ours, "[{table}]");
        }
        let all: usize = TABLES.iter().map(|t| keys_of_table(t).count()).sum();
        assert_eq!(all, CASE_KEYS.len(), "a CASE_KEYS entry outside the known tables");
        // Applicability lists name real shapes / kinds.
        for k in CASE_KEYS {
            let selectors = if k.key.starts_with("filament.") { SHAPES } else { LOAD_KINDS };
            for a in k.applies_to {
                assert!(selectors.contains(a), "{}: {a}", k.key);
            }
            if !k.applies_to.is_empty() {
                assert!(k.key.starts_with("filament.") || k.key.starts_with("load."));
            }
        }
    }

    #[test]
    fn locations_count_lines_and_characters() {
        let t = "ab\nµx = 1\n";
        assert_eq!(location(t, 0), Location { line: 1, column: 1 });
        assert_eq!(location(t, 3), Location { line: 2, column: 1 });
        // µ is two bytes but one column.
        assert_eq!(location(t, 5), Location { line: 2, column: 2 });
        assert_eq!(location(t, 4), Location { line: 2, column: 1 });
        assert_eq!(location(t, 999), Location { line: 3, column: 1 });
    }
}
