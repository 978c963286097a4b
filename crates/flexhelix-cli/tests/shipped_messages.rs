//! Issue 12, item 5: the shipped E. coli case is the paper's left-handed filament and does what its
//! comment says; the close-coil warning is worded per load; `flexhelix cases` prints whole first
//! sentences.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

fn flexhelix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexhelix")).args(args).current_dir(root()).output().unwrap()
}

fn solve_json(case: &str) -> serde_json::Value {
    let o = flexhelix(&["solve", case, "--json"]);
    assert!(o.status.success(), "{case}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn the_normal_e_coli_case_is_left_handed_and_compresses_as_its_comment_says() {
    let text = std::fs::read_to_string(root().join("cases/open-coil-rotation.toml")).unwrap();
    assert!(text.contains("pitch = \"-2.4 um\"") && text.contains("Left-handed"), "{text}");
    assert!(text.contains("compresses, by ~1.6 um"), "{text}");
    let j = solve_json("cases/open-coil-rotation.toml");
    let dz = j["extension"]["dz"].as_f64().unwrap();
    assert!((-1.8e-6..-1.4e-6).contains(&dz), "the comment promises a compression of ~1.6 um, dz = {dz:e}");
    // The slender-body version is the same filament.
    let sbt = std::fs::read_to_string(root().join("cases/open-coil-rotation-sbt.toml")).unwrap();
    assert!(sbt.contains("pitch = \"-2.4 um\""));
    assert!(solve_json("cases/open-coil-rotation-sbt.toml")["extension"]["dz"].as_f64().unwrap() < 0.0);
}

#[test]
fn the_close_coil_warning_is_worded_per_load() {
    let warning = |case: &str| {
        let j = solve_json(case);
        j["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_str().unwrap().to_string())
            .find(|w| w.contains("close-coiled helix"))
            .unwrap_or_else(|| panic!("{case}: no close-coil warning in {}", j["warnings"]))
    };
    let rot = warning("cases/close-coil-rotation.toml");
    assert!(rot.contains("under rotation") && !rot.contains("axial"), "{rot}");
    let axial = warning("cases/close-coil-axial-flow.toml");
    assert!(axial.contains("in axial flow") && !axial.contains("rotation"), "{axial}");
}

#[test]
fn cases_prints_whole_first_sentences() {
    let o = flexhelix(&["cases"]);
    let out = String::from_utf8_lossy(&o.stdout);
    // Each description (joined over its wrapped lines) ends with a full stop.
    let mut descriptions: Vec<String> = Vec::new();
    for line in out.lines().take_while(|l| !l.is_empty()) {
        let (name, rest) = line.split_at(28.min(line.len()));
        if name.trim().is_empty() {
            let last = descriptions.last_mut().unwrap();
            last.push(' ');
            last.push_str(rest.trim());
        } else {
            descriptions.push(rest.trim().to_string());
        }
    }
    assert!(descriptions.len() >= 10, "{out}");
    for d in &descriptions {
        assert!(d.ends_with('.'), "cut mid-sentence: `{d}`");
    }
}
