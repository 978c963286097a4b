//! Writing results: atomic files, numbers with units.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::Path;

/// Bad input or an unusable output path: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UserError(pub String);

/// Write `bytes` to `path` through a temporary file in the same directory and a rename, so that
/// an interrupted run never leaves a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| UserError(format!("output path {} has no file name", path.display())))?;
    let tmp = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(UserError(format!("cannot write {}: {e}", path.display()))).context("writing output");
    }
    Ok(())
}

/// A number in engineering form with its unit, e.g. `-1.593e-6 m`.
pub fn si(value: f64, unit: &str) -> String {
    format!("{} {unit}", sig(value))
}

/// Four significant digits, plain for moderate magnitudes and exponent form otherwise.
pub fn sig(value: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    if !value.is_finite() {
        return format!("{value}");
    }
    let e = format!("{value:.3e}");
    let exp: i32 = e.rsplit('e').next().and_then(|x| x.parse().ok()).unwrap_or(0);
    if (-3..4).contains(&exp) {
        let digits = (3 - exp).max(0) as usize;
        format!("{value:.digits$}")
    } else {
        e
    }
}

pub fn vec(v: [f64; 3], unit: &str) -> String {
    let s = format!("({}, {}, {})", sig(v[0]), sig(v[1]), sig(v[2]));
    if unit.is_empty() { s } else { format!("{s} {unit}") }
}

/// Creates the `--out` directory, or checks that it is empty unless `force`.
pub fn prepare_dir(dir: &Path, force: bool) -> anyhow::Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(UserError(format!("--out {}: exists and is not a directory", dir.display())).into());
        }
        let mut entries = std::fs::read_dir(dir)
            .map_err(|e| UserError(format!("--out {}: cannot read directory: {e}", dir.display())))?;
        if entries.next().is_some() && !force {
            return Err(UserError(format!(
                "--out {}: directory is not empty; use --force to write into it (files of the same names are replaced)",
                dir.display()
            ))
            .into());
        }
    } else {
        std::fs::create_dir_all(dir)
            .map_err(|e| UserError(format!("--out {}: cannot create directory: {e}", dir.display())))?;
    }
    Ok(())
}

/// A case-crate error as a command's error: bad input (exit 2) prefixed with the case file, or an
/// internal failure (exit 1).
pub fn case_error(path: &Path, e: flexhelix_case::Error) -> anyhow::Error {
    match e {
        e @ flexhelix_case::Error::File { .. } => UserError(e.to_string()).into(),
        e if e.is_input() => UserError(format!("{}: {e}", path.display())).into(),
        e => anyhow::anyhow!(e.to_string()),
    }
}

/// Reads and parses a case file (errors name the file; exit code 2).
pub fn read_case(path: &Path) -> anyhow::Result<flexhelix_case::Case> {
    flexhelix_case::read_case(path).map_err(|e| match e {
        e @ flexhelix_case::Error::File { .. } => UserError(e.to_string()).into(),
        e => UserError(e.to_string()).into(),
    })
}

/// A progress bar on stderr with `template` ({bar}, {pos}, {len}, {msg}, ...), hidden with
/// `quiet` or when stderr is not a terminal.
/// A spinner on stderr for a long computation without a known count (hidden when quiet or not a
/// terminal).
pub fn spinner(quiet: bool, message: &'static str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new_spinner();
    pb.set_message(message);
    pb
}

pub fn progress(quiet: bool, total: u64, template: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(template) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}
