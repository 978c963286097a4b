//! Sweeps from Python: a base case (file or dict) and a grid of dotted keys, checked and run by
//! `flexhelix_case::sweep` as `flexhelix sweep` runs a sweep file. Cases run in any order and in
//! chunks (on threads here, or on Dask workers that rebuild the same `Sweep`); `results_csv`
//! joins the rows into the CLI's results.csv.

use crate::{compute, convert, cwd, errors};
use flexhelix_case::sweep::{self as fs, Row, SweepBase, sweep_of};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;
use std::path::PathBuf;

/// A row as Python sees it: (case, swept values, [(column, text)], error).
type PyRow = (usize, Vec<String>, Vec<(String, String)>, String);

fn to_py(r: Row) -> PyRow {
    (r.case, r.values, r.report, r.error)
}

fn from_py(r: PyRow) -> Row {
    Row { case: r.0, values: r.1, report: r.2, error: r.3 }
}

/// A checked sweep.
#[derive(Debug)]
#[pyclass(frozen, module = "flexhelix._core")]
pub struct Sweep {
    sweep: fs::Sweep,
}

fn read_base(path: PathBuf) -> PyResult<SweepBase> {
    let text = std::fs::read_to_string(&path)
        .map_err(|e| errors::case(format!("cannot read case file {}: {e}", path.display()), None))?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        errors::case(format!("{}: case file is not valid TOML: {}", path.display(), e.message().trim()), None)
    })?;
    let base_dir = path.parent().map_or_else(|| PathBuf::from("."), PathBuf::from);
    Ok(SweepBase { base: path.display().to_string(), base_path: path, base_dir, text, table })
}

#[pymethods]
impl Sweep {
    /// `base`: a case path or dict; `grid`: (dotted key, values) pairs in loop order;
    /// `base_dir`: where a dict's relative paths point (default: the current directory);
    /// `strict`: a case with a warning fails (the CLI's `--strict sweep`).
    #[new]
    #[pyo3(signature = (base, grid, zip, base_dir=None, strict=false))]
    fn new(
        py: Python<'_>,
        base: &Bound<'_, PyAny>,
        grid: Vec<(String, Bound<'_, PyAny>)>,
        zip: bool,
        base_dir: Option<PathBuf>,
        strict: bool,
    ) -> PyResult<Self> {
        let mut entries = Vec::new();
        for (key, values) in &grid {
            let v = convert::value(values, key)?;
            let v = match v {
                v @ (toml::Value::Array(_) | toml::Value::Table(_)) => v,
                v => toml::Value::Array(vec![v]),
            };
            entries.push((key.clone(), v));
        }
        let base = if let Ok(d) = base.cast::<PyDict>() {
            let table = convert::table(d, "")?;
            let dir = match base_dir {
                Some(d) => d,
                None => cwd()?,
            };
            let text = toml::to_string(&table).map_err(|e| errors::case(format!("case: {e}"), None))?;
            SweepBase { base: "<dict>".into(), base_path: dir.clone(), base_dir: dir, text, table }
        } else if base.cast::<PyString>().is_ok() || base.hasattr("__fspath__")? {
            read_base(base.extract::<PathBuf>()?)?
        } else {
            let ty = base.get_type().name()?;
            return Err(errors::case(
                format!("case: a {ty} is not a case; give the path of a case file or a dict of its tables"),
                None,
            ));
        };
        let mut sweep = compute(py, || sweep_of(base, entries, zip).map_err(|e| errors::run(e, None)))?;
        // Python's floats (dicts, numpy grids) are SI by the package's convention (docs/python.md).
        sweep.options.si_floats = true;
        sweep.options.strict = strict;
        Ok(Sweep { sweep })
    }

    /// Number of cases.
    fn cases(&self) -> usize {
        self.sweep.cases()
    }

    /// The swept keys in order.
    fn keys(&self) -> Vec<String> {
        self.sweep.keys.iter().map(|k| k.key.clone()).collect()
    }

    /// Runs the cases `indices` in parallel (the CLI's pool: RAYON_NUM_THREADS, default the
    /// cores); failed cases carry their message.
    fn run(&self, py: Python<'_>, indices: Vec<usize>) -> PyResult<Vec<PyRow>> {
        let n = self.sweep.cases();
        if let Some(i) = indices.iter().find(|i| **i >= n) {
            return Err(errors::case(
                format!("case index {i}: the sweep has {n} cases (0 to {})", n - 1),
                None,
            ));
        }
        compute(py, || Ok(indices.par_iter().map(|&i| to_py(self.sweep.run_case(i))).collect()))
    }

    /// results.csv of `rows` (in the order given): case, the swept keys, the report columns, error.
    fn results_csv(&self, py: Python<'_>, rows: Vec<PyRow>) -> PyResult<String> {
        let keys = self.keys();
        compute(py, || {
            let rows: Vec<Row> = rows.into_iter().map(from_py).collect();
            let columns = fs::columns(&rows);
            let bytes = fs::results_csv(&keys, &columns, &rows)
                .map_err(|e| errors::internal(format!("internal error writing results.csv: {e}")))?;
            String::from_utf8(bytes).map_err(|e| errors::internal(format!("internal error: {e}")))
        })
    }
}
