//! One validation for every command: a bad slender-body case fed to `solve`, `sweep`, `stiffness`
//! and `resistance` is refused by each with exit code 2 and the same message (the one path is
//! `flexhelix_case::run`). Issue 12, item 3: `stiffness` used to accept a filament too thin for
//! slender-body theory that `solve` refused, and 75000 turns were refused for the wrong reason.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BASE: &str = r#"[filament]
radius = "0.22 um"
pitch = "-2.4 um"
turns = 4
filament_radius = "0.01 um"

[elasticity]
bending_stiffness = "1e-22 N m^2"

[fluid]
viscosity = "1 mPa s"

[load]
kind = "rotation"
angular_velocity = "100 Hz"

[hydrodynamics]
model = "sbt"
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-one-validation-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn flexhelix(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexhelix")).args(args).current_dir(dir).output().unwrap()
}

/// The error line of each command on `case`, after checking it exits 2 and prints no result.
fn refusals(name: &str, case: &str) -> Vec<(&'static str, String)> {
    let dir = scratch(name);
    std::fs::write(dir.join("case.toml"), case).unwrap();
    // A one-case sweep over a key the bad value does not depend on.
    std::fs::write(
        dir.join("sweep.toml"),
        "base = \"case.toml\"\n[sweep]\n\"elasticity.bending_stiffness\" = [\"1e-22 N m^2\"]\n",
    )
    .unwrap();
    let runs: [(&str, Vec<&str>); 4] = [
        ("solve", vec!["solve", "case.toml"]),
        ("resistance", vec!["resistance", "case.toml"]),
        ("stiffness", vec!["stiffness", "case.toml", "--extension", "0.1 um"]),
        ("sweep", vec!["sweep", "sweep.toml", "--out", "out", "--quiet"]),
    ];
    let mut out = Vec::new();
    for (cmd, args) in runs {
        let o = flexhelix(&args, &dir);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{name}: `{cmd}` must refuse the case (exit 2):\n{err}");
        assert!(!err.contains("panicked") && !err.contains("internal error"), "{name}: {cmd}: {err}");
        out.push((cmd, err));
    }
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// Every command's message contains `message`, the one `solve` gives.
fn same_message(name: &str, case: &str, needles: &[&str]) {
    let all = refusals(name, case);
    let solve = &all[0].1;
    for n in needles {
        assert!(solve.contains(n), "{name}: solve's message lacks `{n}`:\n{solve}");
    }
    // The message proper: what follows the `case.toml:` or `error:` prefix of solve's first line.
    let line = solve.lines().find(|l| !l.trim().is_empty()).unwrap();
    let message = line.rsplit_once(": ").map_or(line, |(_, m)| m).trim();
    let core = &message[..message.len().min(60)];
    for (cmd, err) in &all {
        assert!(err.contains(core), "{name}: `{cmd}` says something else than solve (`{core}`):\n{err}");
        for n in needles {
            assert!(err.contains(n), "{name}: `{cmd}` lacks `{n}`:\n{err}");
        }
    }
}

#[test]
fn a_filament_too_thin_for_slender_body_theory_is_refused_by_every_command() {
    same_message(
        "thin",
        &BASE.replace("filament_radius = \"0.01 um\"", "filament_radius = \"1e-30 m\""),
        &["filament.filament_radius = 1e-30 m", "too thin for slender-body theory"],
    );
}

#[test]
fn seventy_five_thousand_turns_are_refused_for_the_segment_cap_by_every_command() {
    let case = BASE.replace("turns = 4", "turns = 75000");
    same_message("turns", &case, &["more than the cap N <= 4000", "a thinner filament does not help"]);
    for (cmd, err) in refusals("turns-wrong", &case) {
        assert!(!err.contains("shorter than the stability limit"), "{cmd}: the wrong reason: {err}");
        assert!(!err.contains("thinner filament_radius"), "{cmd}: advice that does not work: {err}");
    }
}
