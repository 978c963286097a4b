//! `flexhelix sweep --merge`: joins the output directories of shard runs into one table.

use crate::output::UserError;
use flexhelix_case::sweep::{FORMAT_VERSION, RESULTS, Row, SUMMARY, Shard, Summary, columns};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn user(msg: impl Into<String>) -> UserError {
    UserError(msg.into())
}

/// Compact list of case numbers: `1, 4, 7` or `1, 4, 7, ... (120 cases)`.
fn case_list(cases: &[usize]) -> String {
    let shown: Vec<String> = cases.iter().take(10).map(|c| c.to_string()).collect();
    if cases.len() > 10 {
        format!("{}, ... ({} cases)", shown.join(", "), cases.len())
    } else {
        shown.join(", ")
    }
}

/// One output directory of a sweep run, read back.
fn read_part(dir: &Path) -> Result<(Summary, Vec<Row>), UserError> {
    let json_path = dir.join(SUMMARY);
    let csv_path = dir.join(RESULTS);
    if !csv_path.is_file() {
        return Err(user(format!(
            "--merge {}: no {RESULTS} (not the --out of a flexhelix sweep)",
            dir.display()
        )));
    }
    let text = std::fs::read_to_string(&json_path)
        .map_err(|e| user(format!("--merge {}: cannot read {SUMMARY}: {e}", dir.display())))?;
    let summary: Summary = serde_json::from_str(&text).map_err(|e| {
        user(format!("--merge {}: {SUMMARY} is not a flexhelix sweep summary: {e}", dir.display()))
    })?;
    if summary.version != FORMAT_VERSION {
        return Err(user(format!(
            "--merge {}: {SUMMARY} has version {}, this flexhelix reads version {FORMAT_VERSION}",
            dir.display(),
            summary.version
        )));
    }
    let s = summary.shard;
    if s.count == 0 || s.index == 0 || s.index > s.count {
        return Err(user(format!(
            "--merge {}: {SUMMARY} has an invalid shard {}/{}",
            dir.display(),
            s.index,
            s.count
        )));
    }
    let bad = |why: String| user(format!("--merge {}: {RESULTS}: {why}", dir.display()));
    let mut rdr =
        csv::ReaderBuilder::new().has_headers(true).from_path(&csv_path).map_err(|e| bad(e.to_string()))?;
    let header: Vec<String> =
        rdr.headers().map_err(|e| bad(e.to_string()))?.iter().map(String::from).collect();
    let nk = summary.keys.len();
    let ok = header.len() >= nk + 2
        && header[0] == "case"
        && header[1..=nk] == summary.keys[..]
        && header.last().is_some_and(|h| h == "error");
    if !ok {
        return Err(bad(format!(
            "the header does not match {SUMMARY} (expected case, {}, ..., error)",
            summary.keys.join(", ")
        )));
    }
    let report_cols = &header[nk + 1..header.len() - 1];
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let case: usize =
            rec[0].parse().map_err(|_| bad(format!("case `{}` is not a case number", &rec[0])))?;
        if case >= summary.cases || !s.contains(case) {
            return Err(bad(format!(
                "case {case} does not belong to shard {}/{} of a {}-case sweep",
                s.index, s.count, summary.cases
            )));
        }
        let error = rec[rec.len() - 1].to_string();
        let report = if error.is_empty() {
            report_cols.iter().zip(rec.iter().skip(nk + 1)).map(|(k, v)| (k.clone(), v.to_string())).collect()
        } else {
            Vec::new()
        };
        rows.push(Row {
            case,
            values: rec.iter().skip(1).take(nk).map(String::from).collect(),
            report,
            error,
        });
    }
    Ok((summary, rows))
}

/// Joins the output directories of shard runs into one table in case order.
pub fn merge(dirs: &[PathBuf]) -> Result<(Summary, Vec<Row>), UserError> {
    let parts: Vec<(PathBuf, Summary, Vec<Row>)> =
        dirs.iter().map(|d| read_part(d).map(|(s, r)| (d.clone(), s, r))).collect::<Result<_, _>>()?;
    let (d0, s0, _) = &parts[0];
    for (d, s, _) in &parts[1..] {
        let differ = |what: &str, a: String, b: String| {
            user(format!("inconsistent shards: {} has {what} {a} but {} has {b}", d0.display(), d.display()))
        };
        if s.fingerprint != s0.fingerprint || s.base != s0.base || s.keys != s0.keys || s.zip != s0.zip {
            return Err(differ(
                "sweep",
                format!("(base {}, keys {}, fingerprint {})", s0.base, s0.keys.join(", "), s0.fingerprint),
                format!(
                    "(base {}, keys {}, fingerprint {}): they are not shards of one sweep",
                    s.base,
                    s.keys.join(", "),
                    s.fingerprint
                ),
            ));
        }
        if s.cases != s0.cases {
            return Err(differ("cases", s0.cases.to_string(), s.cases.to_string()));
        }
        if s.shard.count != s0.shard.count {
            return Err(differ(
                "shard count",
                format!("{}", s0.shard.count),
                format!("{} (shards of one split must share N)", s.shard.count),
            ));
        }
    }
    let mut by_index: BTreeMap<usize, &PathBuf> = BTreeMap::new();
    for (d, s, _) in &parts {
        if let Some(other) = by_index.insert(s.shard.index, d) {
            return Err(user(format!(
                "shard {}/{} is given twice: {} and {}",
                s.shard.index,
                s.shard.count,
                other.display(),
                d.display()
            )));
        }
    }
    let mut rows: Vec<Row> = Vec::new();
    let mut seen = vec![false; s0.cases];
    for (d, _, part) in &parts {
        for r in part {
            if std::mem::replace(&mut seen[r.case], true) {
                return Err(user(format!("case {} appears twice (again in {})", r.case, d.display())));
            }
            rows.push(r.clone());
        }
    }
    let missing: Vec<usize> = (0..s0.cases).filter(|&i| !seen[i]).collect();
    if !missing.is_empty() {
        let n = s0.shard.count;
        let absent: Vec<String> =
            (1..=n).filter(|k| !by_index.contains_key(k)).map(|k| format!("{k}/{n}")).collect();
        let shards = if absent.is_empty() {
            String::new()
        } else {
            format!(" (shards {} not given)", absent.join(", "))
        };
        return Err(user(format!(
            "missing cases {} of {}{shards}: merge needs every case of the sweep",
            case_list(&missing),
            s0.cases
        )));
    }
    rows.sort_by_key(|r| r.case);
    let summary = Summary {
        version: FORMAT_VERSION,
        base: s0.base.clone(),
        keys: s0.keys.clone(),
        zip: s0.zip,
        cases: s0.cases,
        shard: Shard::ALL,
        failed: rows.iter().filter(|r| !r.error.is_empty()).count(),
        fingerprint: s0.fingerprint.clone(),
        columns: columns(&rows),
    };
    Ok((summary, rows))
}
