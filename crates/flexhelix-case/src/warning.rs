//! Warnings: input that runs, but may not say what the user meant (a bare number read as SI, a
//! value far outside the physical range of a filament). They travel with the [`crate::Case`] into
//! every report's `warnings`; [`crate::run::Options::strict`] turns them into an error.

use crate::error::{Location, at_suffix};
use flexhelix::units::Dimension;
use std::fmt;

/// A warning about one key of a case (or a command-line value).
#[derive(Debug, Clone, PartialEq)]
pub struct CaseWarning {
    /// `table.key`, or an option such as `--extension`.
    pub key: String,
    /// What it is about, e.g. `filament.radius = 0.2`.
    pub subject: String,
    /// Where the value is in the case file (none for generated cases).
    pub at: Option<Location>,
    /// Why, and what to write instead.
    pub message: String,
}

impl fmt::Display for CaseWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}: {}", self.subject, at_suffix(&self.at), self.message)
    }
}

impl CaseWarning {
    /// The same warning without its location (generated cases, sweeps).
    pub fn without_location(self) -> CaseWarning {
        CaseWarning { at: None, ..self }
    }

    /// Whether this is the warning that a bare number was read as SI ([`bare_number`]).
    pub fn is_bare_number(&self) -> bool {
        self.message.contains(BARE_IS_SI)
    }
}

/// The words that mark a bare-number warning.
const BARE_IS_SI: &str = "(a bare number is SI)";

/// SI unit name of a dimension, and the unit a user of this field most likely meant instead
/// (with its name), for the bare-number warning.
pub(crate) fn si_and_usual(d: Dimension) -> (&'static str, Option<(&'static str, &'static str)>) {
    use Dimension as D;
    match d {
        D::LENGTH => ("m", Some(("um", "micrometres"))),
        D::VELOCITY => ("m/s", Some(("um/s", "micrometres per second"))),
        D::ANGULAR_VELOCITY => ("rad/s", Some(("Hz", "revolutions per second"))),
        D::VISCOSITY => ("Pa s", Some(("mPa s", "millipascal seconds"))),
        D::FORCE => ("N", Some(("pN", "piconewtons"))),
        D::FORCE_PER_LENGTH => ("N/m", Some(("pN/um", "piconewtons per micrometre"))),
        D::BENDING_STIFFNESS => ("N m^2", Some(("pN um^2", "piconewton square micrometres"))),
        D::ELECTRIC_FIELD => ("V/m", Some(("kV/cm", "kilovolts per centimetre"))),
        D::MAGNETIC_FIELD => ("T", Some(("mT", "millitesla"))),
        D::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH => ("C m/V", None),
        D::MAGNETIC_SUSCEPTIBILITY_PER_LENGTH => ("A m/T", None),
        D::TIME => ("s", None),
        _ => ("(SI)", None),
    }
}

/// The warning for a bare number `written` (value `value`, SI) given for `key` of dimension `d`:
/// `filament.radius = 0.2: read as 0.2 m; write "0.2 um" if you meant micrometres`.
pub fn bare_number(key: &str, written: &str, value: f64, d: Dimension, at: Option<Location>) -> CaseWarning {
    let (si, usual) = si_and_usual(d);
    let shown = written.trim().trim_matches('"');
    // Shortest round-trip digits (2e-7, not 0.0000002).
    let value = crate::sweep::shortest(value);
    let message = match usual {
        Some((u, name)) => format!(
            "read as {value} {si} {BARE_IS_SI}; write \"{shown} {u}\" if you meant {name}, or \
             \"{shown} {si}\" to confirm SI"
        ),
        None => format!("read as {value} {si} {BARE_IS_SI}; write \"{shown} {si}\" to confirm SI"),
    };
    CaseWarning { key: key.to_string(), subject: format!("{key} = {}", written.trim()), at, message }
}
