//! flexhelix case files: the schema and its key table, TOML (or any table of the same shape)
//! parsing with units, validation messages that name the keys, polyline files, sweep files, and
//! the one path from a case to a solved, serialisable report ([`run`]).
//!
//! The command line and the Python bindings both use this crate, so a case is read, checked and
//! solved the same way wherever it comes from.

mod build;
mod case;
pub mod continuation;
mod error;
mod parse;
mod polyline;
pub mod profile;
pub mod report;
pub mod run;
pub mod schema;
pub mod sweep;
mod table;
mod warning;

pub use build::{helix, load_case, model, nonlinear, problem, problem_error, sbt_error, shape};
pub use case::{Case, Elasticity, FieldKind, Filament, HelixExtent, Hydrodynamics, Load};
pub use error::{CaseError, Location};
pub use parse::{MAX_PLAUSIBLE_LENGTH, MIN_PLAUSIBLE_FILAMENT_RADIUS};
pub use parse::{parse_case, parse_case_table, parse_case_with};
pub use polyline::{parse_polyline, read_polyline};
pub use run::{Error, Options, Solved};
pub use schema::{CASE_KEYS, CaseKey, LOAD_KINDS, SHAPES, TABLES, ValueKind, case_reference};
pub use table::case_table;
pub use warning::{CaseWarning, bare_number};

use std::path::Path;

/// Reads and parses a case file.
///
/// # Errors
/// [`Error::Invalid`] when the file cannot be read, [`Error::File`] when it is not a valid case.
pub fn read_case(path: &Path) -> Result<Case, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Invalid(format!("cannot read case file {}: {e}", path.display())))?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_case(&text, base).map_err(|e| Error::File { path: path.to_path_buf(), source: Box::new(e) })
}
