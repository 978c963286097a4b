//! Everything that can be wrong with a case file.

use std::fmt;
use std::path::PathBuf;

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

pub(crate) fn at_suffix(loc: &Option<Location>) -> String {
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

pub(crate) fn location(text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let col_start = before.rfind('\n').map_or(0, |i| i + 1);
    Location { line, column: before[col_start..].chars().count() + 1 }
}

impl CaseError {
    /// The same error without line/column locations (for cases generated from a table, whose
    /// text is not a file the user wrote).
    pub fn without_location(self) -> CaseError {
        match self {
            CaseError::Syntax { message, .. } => CaseError::Syntax { at: None, message },
            CaseError::UnknownKey { key, allowed, .. } => CaseError::UnknownKey { key, at: None, allowed },
            CaseError::InvalidValue { key, value, expected, .. } => {
                CaseError::InvalidValue { key, value, at: None, expected }
            }
            CaseError::WrongType { key, message, .. } => CaseError::WrongType { key, at: None, message },
            CaseError::NotApplicable { key, selector, allowed, .. } => {
                CaseError::NotApplicable { key, at: None, selector, allowed }
            }
            other => other,
        }
    }
}
