//! `flexhelix sweep`: runs a sweep file's cases in parallel (optionally one interleaved shard),
//! writes results.csv, sweep.json and the dz plot; `--merge` joins shard runs. The sweep file, its
//! cases and the results table are `flexhelix_case::sweep`.

pub(crate) mod chart;
mod merge;

pub use chart::dz_chart;
pub use merge::merge;

use crate::output::{UserError, progress, write_atomic};
use crate::plot;
use anyhow::Context;
use flexhelix_case::sweep::{
    FORMAT_VERSION, RESULTS, Row, SUMMARY, Shard, Summary, columns, load_sweep, parse_shard, results_csv,
};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Command-line arguments of `flexhelix sweep`.
#[derive(Debug, Clone)]
pub struct SweepArgs {
    /// The sweep file (absent with `--merge`).
    pub sweep: Option<PathBuf>,
    /// Output directories of earlier (sharded) runs to join.
    pub merge: Vec<PathBuf>,
    pub out: PathBuf,
    /// `K/N`, 1-based.
    pub shard: Option<String>,
    pub force: bool,
    pub quiet: bool,
    /// `--strict`: a case with a warning fails (its message in the `error` column).
    pub options: flexhelix_case::Options,
}

fn user(msg: impl Into<String>) -> UserError {
    UserError(msg.into())
}

/// Writes results.csv, sweep.json, dz.svg and dz.png into `dir`.
fn write_outputs(dir: &Path, summary: &Summary, rows: &[Row]) -> anyhow::Result<()> {
    let csv = results_csv(&summary.keys, &summary.columns, rows)?;
    write_atomic(&dir.join(RESULTS), &csv)?;
    let mut json = serde_json::to_string_pretty(summary)?;
    json.push('\n');
    write_atomic(&dir.join(SUMMARY), json.as_bytes())?;
    let chart = dz_chart(&summary.keys, summary.zip, rows);
    plot::line_chart(&chart, &dir.join("dz.svg"), &dir.join("dz.png"))
}

/// Runs the sweep (or the merge) of `args`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let (summary, rows) = match (&args.sweep, args.merge.is_empty()) {
        (Some(path), true) => {
            let shard = match &args.shard {
                Some(s) => parse_shard(s).map_err(|e| user(e.to_string()))?,
                None => Shard::ALL,
            };
            let mut sweep = load_sweep(path).map_err(|e| user(e.to_string()))?;
            sweep.options = args.options;
            crate::output::prepare_dir(&args.out, args.force)?;
            let total = sweep.cases();
            let indices: Vec<usize> = (0..total).filter(|i| shard.contains(*i)).collect();
            let pb = progress(
                args.quiet,
                indices.len() as u64,
                "sweep [{bar:40}] {pos}/{len} {elapsed} (eta {eta})",
            );
            // The global rayon pool: the slender-body assembly and LU inside each case use it too,
            // so the threads never exceed RAYON_NUM_THREADS (default: the cores).
            let rows: Vec<Row> = indices
                .par_iter()
                .map(|&i| {
                    let r = sweep.run_case(i);
                    pb.inc(1);
                    r
                })
                .collect();
            pb.finish_and_clear();
            let summary = Summary {
                version: FORMAT_VERSION,
                base: sweep.base.clone(),
                keys: sweep.keys.iter().map(|k| k.key.clone()).collect(),
                zip: sweep.zip,
                cases: total,
                shard,
                failed: rows.iter().filter(|r| !r.error.is_empty()).count(),
                fingerprint: sweep.fingerprint.clone(),
                columns: columns(&rows),
            };
            (summary, rows)
        }
        (None, false) => {
            if args.shard.is_some() {
                return Err(user("--shard applies to a sweep run, not to --merge").into());
            }
            let merged = merge(&args.merge)?;
            crate::output::prepare_dir(&args.out, args.force)?;
            merged
        }
        _ => {
            return Err(user("give either a sweep file or --merge DIR..., not both and not neither").into());
        }
    };
    write_outputs(&args.out, &summary, &rows).with_context(|| format!("--out {}", args.out.display()))?;
    let what = if summary.shard == Shard::ALL {
        format!("{} cases", rows.len())
    } else {
        format!(
            "{} of {} cases, shard {}/{}",
            rows.len(),
            summary.cases,
            summary.shard.index,
            summary.shard.count
        )
    };
    println!(
        "wrote {RESULTS} ({what}), {SUMMARY}, dz.svg and dz.png to {} in {:.2} s",
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    let warned: Vec<&str> = rows
        .iter()
        .filter_map(|r| r.report.iter().find(|(k, _)| k == "warnings").map(|(_, v)| v.as_str()))
        .filter(|w| !w.is_empty())
        .collect();
    if !warned.is_empty() {
        let mut distinct: Vec<&str> = Vec::new();
        for w in warned.iter().flat_map(|w| w.split("; ")) {
            if !distinct.contains(&w) {
                distinct.push(w);
            }
        }
        eprintln!(
            "{} of {} cases have warnings (column `warnings` of {}){}",
            warned.len(),
            rows.len(),
            args.out.join(RESULTS).display(),
            if args.options.strict { "" } else { "; --strict makes them errors" }
        );
        for w in distinct.iter().take(5) {
            eprintln!("WARNING: {w}");
        }
        if distinct.len() > 5 {
            eprintln!("... and {} more distinct warnings", distinct.len() - 5);
        }
    }
    if summary.failed > 0 {
        eprintln!(
            "{} of {} cases failed; their messages are in the `error` column of {}",
            summary.failed,
            rows.len(),
            args.out.join(RESULTS).display()
        );
    }
    let strict_failures = rows.iter().filter(|r| r.error.starts_with("strict mode:")).count();
    if strict_failures > 0 {
        return Err(user(format!(
            "--strict: {strict_failures} of {} cases had warnings, which strict mode makes errors (the `error` \
             column of {})",
            rows.len(),
            args.out.join(RESULTS).display()
        ))
        .into());
    }
    Ok(())
}
