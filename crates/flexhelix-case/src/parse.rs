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

use crate::case::{Case, Elasticity, FieldKind, Filament, HelixExtent, Hydrodynamics, Load};
use crate::error::{CaseError, Location, at_suffix, location};
use crate::polyline::parse_polyline_warn;
use crate::schema::{LOAD_KINDS, SHAPES, TABLES, case_key, keys_of_table, quoted_list, short};
use crate::warning::{CaseWarning, bare_number};
use flexhelix::hydro::ModelKind;
use flexhelix::hydro::keller_rubinow::Ends;
use flexhelix::hydro::sbt::Collocation;
use flexhelix::units::{self, Dimension, UnitError, dimension_name};
use flexhelix::{LineOfAction, RftLambda, Theory};
use serde::Deserialize;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

use Dimension as D;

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
raw_table!(RawElasticity { bending_stiffness, twist_stiffness, theory });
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
    direction,
    moment
});
raw_table!(RawHydrodynamics {
    model,
    rft_lambda,
    segments,
    collocation,
    zeta_perp,
    zeta_par,
    ends,
    cap_length,
    panels,
    order,
    tolerance
});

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

struct Entry<'a> {
    key: String,
    /// Where warnings about this entry go.
    warnings: &'a RefCell<Vec<CaseWarning>>,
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

    /// A positive integer (a count).
    fn count(&self) -> Result<usize, CaseError> {
        match self.value {
            toml::Value::Integer(n) if *n >= 1 => {
                usize::try_from(*n).map_err(|_| self.invalid("expected an integer >= 1 that fits in memory"))
            }
            _ => Err(self.invalid("expected an integer >= 1")),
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
                    self.warn_bare(q.value, dims[0]);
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
                let v = self.number().unwrap_or(f64::NAN);
                self.warn_bare(v, dims[0]);
                (v, dims[0])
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

    /// An array of three quantities of dimension `d` (lab components), e.g.
    /// `["0 um", "0 um", "2 um"]`; bare numbers are SI.
    fn quantity_vector(&self, d: Dimension) -> Result<[f64; 3], CaseError> {
        let expected = format!(
            "expected an array of three {}s [x, y, z], each a string with a unit such as \"{}\" or a bare number in SI",
            dimension_name(d),
            example_unit(d)
        );
        let toml::Value::Array(items) = self.value else { return Err(self.invalid(expected)) };
        if items.len() != 3 {
            return Err(self.invalid(expected));
        }
        let mut v = [0.0; 3];
        for (i, item) in items.iter().enumerate() {
            let component = Entry {
                key: self.key.clone(),
                warnings: self.warnings,
                written: self.written,
                at: self.at,
                key_at: self.key_at,
                value: item,
            };
            v[i] = component.quantity1(d).map_err(|_| self.invalid(expected.clone()))?;
        }
        Ok(v)
    }

    /// A bare number for a dimensional key is SI (the contract), but say so: it is the most
    /// common way to get a value off by 10^6.
    fn warn_bare(&self, value: f64, d: Dimension) {
        if value.is_finite() && d != D::DIMENSIONLESS {
            self.warnings.borrow_mut().push(bare_number(&self.key, self.written, value, d, self.at));
        }
    }

    /// A warning about this entry's value.
    fn warn(&self, message: String) {
        self.warnings.borrow_mut().push(CaseWarning {
            key: self.key.clone(),
            subject: format!("{} = {}", self.key, self.written),
            at: self.at,
            message,
        });
    }

    fn quantity1(&self, d: Dimension) -> Result<f64, CaseError> {
        self.quantity(&[d]).map(|(v, _)| v)
    }

    fn positive(&self, d: Dimension) -> Result<f64, CaseError> {
        let v = self.quantity1(d)?;
        if v > 0.0 { Ok(v) } else { Err(self.invalid(format!("must be a positive {}", dimension_name(d)))) }
    }

    /// One of the names of a library enum, read into it.
    fn named<T>(
        &self,
        names: &'static [&'static str],
        from: impl Fn(&str) -> Option<T>,
    ) -> Result<T, CaseError> {
        let name = self.choice(names)?;
        from(name).ok_or_else(|| self.invalid(format!("expected one of {}", quoted_list(names))))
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

pub(crate) fn unit_reason(e: &UnitError) -> String {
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
        warnings: &'a RefCell<Vec<CaseWarning>>,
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
                (
                    k,
                    Entry {
                        key,
                        warnings,
                        written,
                        key_at,
                        at: Some(location(text, span.start)),
                        value: v.get_ref(),
                    },
                )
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

// parse_case.

/// Parses and validates a case file. `base_dir` is the case file's directory (relative
/// polyline paths are resolved against it).
///
/// # Errors
/// [`CaseError`]: the key, the value as written, its line and column, and what is allowed.
pub fn parse_case(text: &str, base_dir: &Path) -> Result<Case, CaseError> {
    parse_case_with(text, base_dir, &|p: &Path| std::fs::read_to_string(p))
}

/// [`parse_case`] of a TOML table of the same tables (e.g. built from a Python dict or a sweep):
/// it is written as TOML and parsed, so every check is the same; locations, which would refer to
/// the written text, are dropped from the errors.
///
/// # Errors
/// As [`parse_case`].
pub fn parse_case_table(table: &toml::Table, base_dir: &Path) -> Result<Case, CaseError> {
    let text = toml::to_string(table).map_err(|e| CaseError::Syntax {
        at: None,
        message: format!("the case cannot be written as TOML: {e}"),
    })?;
    let mut case = parse_case(&text, base_dir).map_err(CaseError::without_location)?;
    case.warnings = case.warnings.into_iter().map(CaseWarning::without_location).collect();
    Ok(case)
}

/// [`parse_case`] with the polyline file read by `read_file` (given the resolved path) instead
/// of the file system, e.g. from memory when fuzzing.
///
/// # Errors
/// As [`parse_case`].
pub fn parse_case_with(
    text: &str,
    base_dir: &Path,
    read_file: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Case, CaseError> {
    let (raw, keys) = deserialize_raw(text)?;
    let warnings = RefCell::new(Vec::new());
    fn table_of<'a>(
        name: &'static str,
        entries: Option<Vec<(&'static str, &'a Spanned<toml::Value>)>>,
        text: &'a str,
        keys: &KeySpans,
        warnings: &'a RefCell<Vec<CaseWarning>>,
    ) -> Table<'a> {
        Table::new(name, entries.unwrap_or_default(), text, keys, warnings)
    }
    let table = |name, entries| table_of(name, entries, text, &keys, &warnings);
    let need = |name: &str, present: bool, why: &str| -> Result<(), CaseError> {
        if present { Ok(()) } else { Err(CaseError::MissingTable { table: name.into(), why: why.into() }) }
    };
    need("filament", raw.filament.is_some(), "every case needs the filament geometry")?;
    need("elasticity", raw.elasticity.is_some(), "every case needs the bending stiffness")?;
    need("load", raw.load.is_some(), "every case needs a load")?;

    let fil = table("filament", raw.filament.as_ref().map(|t| t.get_ref().entries()));
    let ela = table("elasticity", raw.elasticity.as_ref().map(|t| t.get_ref().entries()));
    let flu = table("fluid", raw.fluid.as_ref().map(|t| t.get_ref().entries()));
    let lod = table("load", raw.load.as_ref().map(|t| t.get_ref().entries()));
    let hyd = table("hydrodynamics", raw.hydrodynamics.as_ref().map(|t| t.get_ref().entries()));

    let filament = parse_filament(&fil, base_dir, read_file)?;

    let bending_stiffness = ela
        .require("bending_stiffness", "the bending stiffness A is required")?
        .positive(D::BENDING_STIFFNESS)?;
    let twist_stiffness = match ela.get("twist_stiffness") {
        Some(e) => e.positive(D::BENDING_STIFFNESS)?,
        None => bending_stiffness,
    };

    let theory = match ela.get("theory") {
        Some(e) => e.named(Theory::NAMES, Theory::from_name)?,
        None => Theory::Linear,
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
    check_ranges(&fil, &filament);
    Ok(Case {
        filament,
        elasticity: Elasticity { bending_stiffness, twist_stiffness, theory },
        viscosity,
        load,
        hydrodynamics,
        warnings: std::mem::take(&mut *warnings.borrow_mut()),
    })
}

/// Largest helix radius, pitch or filament length taken without a warning: a filament above a
/// metre is almost surely a unit mistake (a bare number read as metres).
pub const MAX_PLAUSIBLE_LENGTH: f64 = 1.0;
/// Thinnest filament radius taken without a warning (below the size of an atom).
pub const MIN_PLAUSIBLE_FILAMENT_RADIUS: f64 = 1e-12;

/// Warnings for values far outside the physical range of a filament.
fn check_ranges(t: &Table<'_>, f: &Filament) {
    let a = f.filament_radius();
    if let Some(e) = t.get("filament_radius") {
        if a < MIN_PLAUSIBLE_FILAMENT_RADIUS {
            e.warn(format!(
                "a filament radius of {} m is below {MIN_PLAUSIBLE_FILAMENT_RADIUS:e} m, smaller than an \
                 atom; check the unit (e.g. \"10 nm\")",
                crate::sweep::json_number(a)
            ));
        } else if a > MAX_PLAUSIBLE_LENGTH {
            e.warn(format!(
                "a filament radius of {} m is above {MAX_PLAUSIBLE_LENGTH} m; check the unit (e.g. \"10 nm\")",
                crate::sweep::json_number(a)
            ));
        }
    }
    let lengths: Vec<(&str, &str, f64)> = match *f {
        Filament::Helix { radius, pitch, extent, .. } => {
            let mut v = vec![("radius", "helix radius", radius), ("pitch", "pitch", pitch.abs())];
            if let HelixExtent::Length(l) = extent {
                v.push(("length", "contour length", l));
            }
            v
        }
        Filament::Straight { length, .. } => vec![("length", "rod length", length)],
        Filament::Ring { radius, .. } => vec![("radius", "ring radius", radius)],
        Filament::Polyline { .. } => Vec::new(),
    };
    for (k, what, v) in lengths {
        if let Some(e) = t.get(k)
            && v > MAX_PLAUSIBLE_LENGTH
        {
            e.warn(format!(
                "a {what} of {} m is above {MAX_PLAUSIBLE_LENGTH} m, far outside the range of a filament \
                 (a flagellum is micrometres, a spring millimetres); check the unit (e.g. \"0.22 um\")",
                crate::sweep::json_number(v)
            ));
        }
    }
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
            let (points, warning) = parse_polyline_warn(&text, &path)?;
            if let Some(w) = warning {
                pe.warn(w);
            }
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
        return Ok(flexhelix::numerics::vec3::EZ);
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
    let d = flexhelix::numerics::vec3::scale(1.0 / big, d);
    Ok(flexhelix::numerics::vec3::scale(1.0 / flexhelix::numerics::vec3::norm(d), d))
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
            line_of_action: {
                let e = t.require(
                    "line_of_action",
                    &why(
                        "`line_of_action = \"axis\"` (along the helix axis), \"tip\" (through r(L)) or a lab \
                         point [\"x um\", \"y um\", \"z um\"]",
                    ),
                )?;
                match e.value {
                    toml::Value::Array(_) => LineOfAction::Point(e.quantity_vector(D::LENGTH)?),
                    _ => e.named(LineOfAction::NAMES, LineOfAction::from_name).map_err(|_| {
                        e.invalid(format!(
                            "expected one of {} or a lab point [\"0 um\", \"0 um\", \"2 um\"] (three lengths)",
                            quoted_list(LineOfAction::NAMES)
                        ))
                    })?,
                }
            },
            direction: parse_direction(t)?,
            moment: match t.get("moment") {
                Some(e) => e.quantity_vector(D::TORQUE)?,
                None => [0.0; 3],
            },
        },
    })
}

fn parse_hydrodynamics(t: &Table<'_>) -> Result<Hydrodynamics, CaseError> {
    let mut h = Hydrodynamics::default();
    if let Some(e) = t.get("model") {
        h.model = e.named(ModelKind::NAMES, ModelKind::from_name)?;
    }
    if let Some(e) = t.get("rft_lambda") {
        h.rft_lambda = e.named(RftLambda::NAMES, RftLambda::from_name)?;
    }
    if let Some(e) = t.get("collocation") {
        h.collocation = e.named(Collocation::NAMES, Collocation::from_name)?;
    }
    if let Some(e) = t.get("segments") {
        h.segments = Some(e.count()?);
    }
    if let Some(e) = t.get("panels") {
        h.panels = Some(e.count()?);
    }
    if let Some(e) = t.get("order") {
        h.order = Some(e.count()?);
    }
    if let Some(e) = t.get("tolerance") {
        h.tolerance = match e.number() {
            Some(x) if (1e-12..=1e-2).contains(&x) => x,
            _ => return Err(e.invalid("expected a number in [1e-12, 1e-2]")),
        };
    }
    let cap = t.get("cap_length").map(|e| e.positive(D::LENGTH).map(|l| (l, e))).transpose()?;
    h.ends = match (t.get("ends").map(|e| e.choice(&["cap", "spheroid"])).transpose()?, cap) {
        (Some("spheroid"), Some((_, e))) => {
            return Err(e.invalid("applies to ends = \"cap\" only, not ends = \"spheroid\""));
        }
        (Some("spheroid"), None) => Some(Ends::Spheroid),
        (_, Some((length, _))) => Some(Ends::Cap { length }),
        _ => None,
    };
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
    use crate::schema::CASE_KEYS;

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
