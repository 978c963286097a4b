//! The key table: every key a case file may contain, its value, where it applies and its
//! default. The parser, the sweep-file parser and docs/case-file.md all read it.

use flexhelix::hydro::ModelKind;
use flexhelix::hydro::sbt::Collocation;
use flexhelix::units::{Dimension, dimension_name};
use flexhelix::{LineOfAction, RftLambda, Theory};
use std::fmt::Write as _;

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
    /// An array of three quantities of one of these dimensions (lab components).
    QuantityVector(&'static [Dimension]),
    /// One of these strings, or an array of three lengths (a lab point).
    ChoiceOrPoint(&'static [&'static str]),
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
            ValueKind::QuantityVector(dims) => format!(
                "array of 3 {}",
                dims.iter().map(|d| dimension_name(*d)).collect::<Vec<_>>().join(" or ")
            ),
            ValueKind::ChoiceOrPoint(c) => format!("one of {}, or an array of 3 lengths (m)", quoted_list(c)),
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
        "elasticity.theory",
        V::Choice(Theory::NAMES),
        &[],
        Some("linear"),
        "linear: the paper's first-order rod theory (loads on the rest shape); nonlinear: the geometrically exact Kirchhoff rod (every load on the deformed shape, any size)",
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
        V::ChoiceOrPoint(LineOfAction::NAMES),
        &["end-force"],
        None,
        "axis: along the helix axis (end moment R F, Eq. 23); tip: through r(L), no end moment (Eq. 24); [x, y, z]: through that fixed lab point (end moment (p - r(L)) x F); required",
    ),
    key(
        "load.direction",
        V::Vector,
        &["weight", "field", "end-force"],
        Some("[0, 0, 1]"),
        "direction of the load, normalised; must not be zero",
    ),
    key(
        "load.moment",
        V::QuantityVector(&[D::TORQUE]),
        &["end-force"],
        Some("[0, 0, 0]"),
        "dead end couple at s = L, lab components, e.g. [\"0 pN um\", \"0 pN um\", \"0.1 pN um\"]; scales with `force` in continuation",
    ),
    key(
        "hydrodynamics.model",
        V::Choice(ModelKind::NAMES),
        &[],
        Some("rft"),
        "rft: resistive-force theory, Eq. (9); sbt: the paper's slender-body theory (segments, Eqs. 17-20); keller-rubinow: converged Keller-Rubinow/Johnson slender-body theory (spectral panels)",
    ),
    key(
        "hydrodynamics.rft_lambda",
        V::Choice(RftLambda::NAMES),
        &[],
        Some("turn"),
        "lambda in ln(lambda/a): turn = 2 pi R/|sin alpha|, radian = R/|sin alpha|",
    ),
    key("hydrodynamics.segments", V::Integer, &[], Some("automatic"), "number of SBT segments, >= 1"),
    key(
        "hydrodynamics.collocation",
        V::Choice(Collocation::NAMES),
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
    key(
        "hydrodynamics.ends",
        V::Choice(&["cap", "spheroid"]),
        &[],
        Some("cap"),
        "keller-rubinow: cap = radius a with ellipsoidal caps of `cap_length`; spheroid = the whole filament a prolate spheroid of largest radius a",
    ),
    key(
        "hydrodynamics.cap_length",
        V::Quantity(&[D::LENGTH]),
        &[],
        Some("5 filament_radius"),
        "keller-rubinow, ends = \"cap\": length of each ellipsoidal end cap, >= 2 filament_radius",
    ),
    key(
        "hydrodynamics.panels",
        V::Integer,
        &[],
        Some("automatic"),
        "keller-rubinow: number of interior Gauss-Legendre panels, >= 1 (overrides the automatic choice)",
    ),
    key(
        "hydrodynamics.order",
        V::Integer,
        &[],
        Some("automatic"),
        "keller-rubinow: Gauss-Legendre nodes per panel (overrides the automatic choice)",
    ),
    key(
        "hydrodynamics.tolerance",
        V::Number,
        &[],
        Some("1e-8"),
        "keller-rubinow: relative accuracy the automatic resolution aims at, in [1e-12, 1e-2]",
    ),
];

pub(crate) fn case_key(path: &str) -> Option<&'static CaseKey> {
    CASE_KEYS.iter().find(|k| k.key == path)
}

pub(crate) fn keys_of_table(table: &str) -> impl Iterator<Item = &'static CaseKey> {
    let prefix = format!("{table}.");
    CASE_KEYS.iter().filter(move |k| k.key.starts_with(&prefix))
}

pub(crate) fn short(k: &CaseKey) -> &'static str {
    k.key.split_once('.').map_or(k.key, |(_, s)| s)
}

pub(crate) fn quoted_list(items: &[&str]) -> String {
    items.iter().map(|s| format!("\"{s}\"")).collect::<Vec<_>>().join(", ")
}

/// Markdown reference of every case-file key.
pub fn case_reference() -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Case-file reference\n");
    let _ = writeln!(
        s,
        "Generated from the parser's key table (`flexhelix case-reference > docs/case-file.md`); a test \
         fails if this file and the parser disagree.\n"
    );
    let _ = writeln!(
        s,
        "A case file is TOML with the tables {}. Every dimensional value is a string with units \
         (`\"0.22 um\"`, `\"1 mPa s\"`, `\"100 Hz\"`, `\"3.5 pN um^2\"`) or a bare number in SI. `Hz` means \
         revolutions per second (omega = 2 pi f). Unknown keys, missing keys, keys that do not belong to \
         the chosen shape or load kind, and values of the wrong dimension are errors that name the key \
         (exit code 2).\n\n\
         Warnings (in the human output, the JSON `warnings` and a sweep's `warnings` column): every bare \
         number for a dimensional key, which is read as SI (`filament.radius = 0.2: read as 0.2 m ...; \
         write \"0.2 um\" if you meant micrometres`); a helix radius, pitch or length above 1 m or a \
         filament radius below 1e-12 m; a polyline file without units whose coordinates look like \
         micrometres; a result with |dz/L| > 1. `flexhelix --strict` (Python: `strict=True`) makes every \
         warning an error (exit code 2).\n",
        TABLES.iter().map(|t| format!("`[{t}]`")).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(s, "Shapes: {}. Load kinds: {}.\n", list(SHAPES), list(LOAD_KINDS));
    for table in TABLES {
        let _ = writeln!(s, "## [{table}]\n");
        let _ = writeln!(s, "| key | value | applies to | default | meaning |");
        let _ = writeln!(s, "| --- | --- | --- | --- | --- |");
        for k in CASE_KEYS.iter().filter(|k| k.key.split('.').next() == Some(table)) {
            let name = k.key.split_once('.').map_or(k.key, |(_, n)| n);
            let applies = if k.applies_to.is_empty() { "all".to_string() } else { k.applies_to.join(", ") };
            let default = k.default.map_or("—".to_string(), |d| format!("`{d}`"));
            let _ = writeln!(
                s,
                "| `{name}` | {} | {applies} | {default} | {} |",
                k.value.describe(),
                k.description
            );
        }
        let _ = writeln!(s);
    }
    s
}

fn list(v: &[&str]) -> String {
    v.iter().map(|x| format!("`{x}`")).collect::<Vec<_>>().join(", ")
}
