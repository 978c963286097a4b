//! Errors as the Python exceptions of `flexhelix._errors` (one class per kind of failure).

use flexhelix_case::{CASE_KEYS, CaseError};
use pyo3::PyErr;

mod py {
    pyo3::import_exception!(flexhelix._errors, CaseError);
    pyo3::import_exception!(flexhelix._errors, InternalError);
    pyo3::import_exception!(flexhelix._errors, OutputError);
}

/// The case key a message names first (the messages name keys as `table.key`).
fn named_key(message: &str) -> Option<String> {
    CASE_KEYS
        .iter()
        .filter_map(|k| message.find(k.key).map(|at| (at, k.key)))
        .min()
        .map(|(_, k)| k.to_string())
}

fn case_error_key(e: &CaseError) -> Option<String> {
    match e {
        CaseError::UnknownKey { key, .. }
        | CaseError::MissingKey { key, .. }
        | CaseError::InvalidValue { key, .. }
        | CaseError::WrongType { key, .. }
        | CaseError::NotApplicable { key, .. } => Some(key.clone()),
        CaseError::MissingTable { table, .. } => Some(table.clone()),
        CaseError::Conflict { keys, .. } => keys.first().cloned(),
        CaseError::PolylineFile { .. }
        | CaseError::PolylineHeader { .. }
        | CaseError::PolylineValue { .. }
        | CaseError::PolylineShape { .. } => Some("filament.points".into()),
        CaseError::Syntax { .. } => None,
    }
}

/// `flexhelix.CaseError(message, key)`.
pub fn case(message: String, key: Option<String>) -> PyErr {
    py::CaseError::new_err((message, key))
}

/// Bad input with the key found in the message.
pub fn invalid(message: String) -> PyErr {
    let key = named_key(&message);
    case(message, key)
}

pub fn internal(message: String) -> PyErr {
    py::InternalError::new_err(message)
}

pub fn output(message: String) -> PyErr {
    py::OutputError::new_err(message)
}

/// A case-crate error; `path` is the case file, if the case came from one (the CLI prefixes
/// its messages with it the same way).
pub fn run(e: flexhelix_case::Error, path: Option<&std::path::Path>) -> PyErr {
    use flexhelix_case::Error as E;
    match e {
        E::Internal(m) => internal(m),
        E::File { ref source, .. } => {
            let key = case_error_key(source);
            case(e.to_string(), key)
        }
        E::Case(c) => {
            let key = case_error_key(&c);
            case(c.to_string(), key)
        }
        e => {
            let m = e.to_string();
            let key = named_key(&m);
            let m = match path {
                Some(p) => format!("{}: {m}", p.display()),
                None => m,
            };
            case(m, key)
        }
    }
}

/// A case that failed to parse from a table (no path).
pub fn parse(e: CaseError) -> PyErr {
    let key = case_error_key(&e);
    case(e.to_string(), key)
}

/// A panic inside a computation.
pub fn panic(p: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_default();
    internal(format!("internal error (panic: {msg}); please report this case"))
}
