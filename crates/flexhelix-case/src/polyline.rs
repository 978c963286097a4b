//! Polyline files: CSV of centreline points.

use crate::CaseError;
use crate::parse::unit_reason;
use flexhelix::units::{self, Dimension as D};
use std::path::Path;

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
    parse_polyline_warn(text, path).map(|(p, _)| p)
}

/// Smallest and largest |coordinate| of a unitless polyline that look like micrometres.
const MICRON_LIKE: (f64, f64) = (1e-3, 1e4);

/// [`parse_polyline`], and a warning when the header gives no unit but every coordinate looks
/// like micrometres: all nonzero |x| between 1e-3 and 1e4, written without a decimal exponent.
pub(crate) fn parse_polyline_warn(
    text: &str,
    path: &Path,
) -> Result<(Vec<[f64; 3]>, Option<String>), CaseError> {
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
    let unitless = units_of.iter().all(Option::is_none);
    let mut exponent_written = false;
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
            exponent_written |= cell.contains(['e', 'E']);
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
    let warning = (unitless && !exponent_written).then(|| micron_like(&points, path)).flatten();
    Ok((points, warning))
}

/// The warning for unitless coordinates that look like micrometres, if they do.
fn micron_like(points: &[[f64; 3]], path: &Path) -> Option<String> {
    let mags: Vec<f64> = points.iter().flatten().map(|x| x.abs()).filter(|x| *x > 0.0).collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().copied().fold(0.0, f64::max);
    (!mags.is_empty() && lo >= MICRON_LIKE.0 && hi <= MICRON_LIKE.1).then(|| {
        format!(
            "`{}` has no unit in its header (x,y,z), so its coordinates are read as metres ({} m to {} m); \
             if they are micrometres, name the columns x_um,y_um,z_um (or x_m,y_m,z_m to confirm metres)",
            path.display(),
            crate::sweep::json_number(lo),
            crate::sweep::json_number(hi)
        )
    })
}
