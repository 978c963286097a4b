//! Python values to TOML values: a case dict becomes the table the case-file parser reads, so
//! a dict and a file go through one parser with one set of messages.

use crate::errors;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A Python value as TOML: str, bool, int, float, os.PathLike (as its path), dict (str keys),
/// list/tuple, and anything with `tolist()` (numpy arrays and scalars). `at` names the value.
pub fn value(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if obj.cast::<PyInt>().is_ok() {
        return match obj.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(errors::invalid(format!("{at} = {obj}: the integer does not fit in 64 bits"))),
        };
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return table(d, at).map(toml::Value::Table);
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            items.push(value(&item?, &format!("{at}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    if obj.hasattr("__fspath__")? {
        let os = obj.py().import("os")?;
        let p = os.call_method1("fspath", (obj,))?;
        return value(&p, at);
    }
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return value(&plain, at);
        }
    }
    let ty = obj.get_type().name()?;
    Err(errors::invalid(format!(
        "{at} = {obj}: a {ty} is not a case value; expected a str (e.g. \"0.5 um\"), a number, a bool, a list or a dict"
    )))
}

/// A dict of str keys as a TOML table; `at` is the dotted path of the dict ("" at the top).
pub fn table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(k) = k.cast::<PyString>() else {
            let where_ = if at.is_empty() { "the case" } else { at };
            return Err(errors::invalid(format!(
                "{where_}: key {k} is not a str; keys are table and key names such as \"filament\", \"pitch\""
            )));
        };
        let k = k.to_cow()?.into_owned();
        let path = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
        if v.is_none() {
            // None = not given (the default applies).
            continue;
        }
        t.insert(k, value(&v, &path)?);
    }
    Ok(t)
}
