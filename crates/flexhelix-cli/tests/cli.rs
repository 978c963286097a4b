//! The `flexhelix` binary end to end on the shipped cases and on bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn flexhelix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexhelix")).args(args).current_dir(root()).output().unwrap()
}

fn shipped_cases() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_shipped_case_solves_with_the_json_contract() {
    let cases = shipped_cases();
    assert!(cases.len() >= 10);
    for case in cases {
        if std::fs::read_to_string(&case).unwrap().contains("shape = \"straight\"") {
            continue; // resistance-only case, see resistance_matrix_contract
        }
        let out = flexhelix(&["solve", case.to_str().unwrap(), "--json"]);
        assert!(out.status.success(), "{}: {}", case.display(), String::from_utf8_lossy(&out.stderr));
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in ["pitch_angle", "contour_length", "curvature", "torsion", "turns"] {
            assert!(j["filament"][key].as_f64().unwrap().is_finite(), "{key}");
        }
        for key in ["dz", "dz_over_length", "f"] {
            assert!(j["extension"][key].as_f64().unwrap().is_finite(), "{key}");
        }
        assert!(j["small_parameter"].as_f64().unwrap() >= 0.0);
        for key in ["hydrodynamic_force", "hydrodynamic_torque"] {
            assert_eq!(j[key].as_array().unwrap().len(), 3);
        }
        assert!(j["warnings"].is_array());
        // The human summary states units.
        let human = flexhelix(&["solve", case.to_str().unwrap()]);
        let text = String::from_utf8(human.stdout).unwrap();
        assert!(text.contains("dz(L) =") && text.contains(" m "), "{text}");
    }
}

#[test]
fn paper_numbers_through_the_cli() {
    // Normal helix, many turns: f_r -> cot(alpha) with O(R/L) corrections; f for the two end
    // forces in ratio 2 (Eqs. 23-24) up to the boundary terms.
    let out = flexhelix(&["solve", "cases/open-coil-rotation.toml", "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let alpha = j["filament"]["pitch_angle"].as_f64().unwrap();
    let f = j["extension"]["f"].as_f64().unwrap();
    // The normal filament is left-handed: rotation compresses it (f_r < 0, Eq. 20).
    assert!(f < 0.0 && j["extension"]["dz"].as_f64().unwrap() < 0.0, "f_r = {f}");
    assert!((f.abs() - 1.0 / alpha.abs().tan()).abs() < 0.05 * f.abs(), "f_r = {f}");
    assert!(
        !j["warnings"].as_array().unwrap().is_empty(),
        "A = 1e-24 at 100 Hz is far outside linear theory"
    );
    let axis = flexhelix(&["solve", "cases/end-force-axis.toml", "--json"]);
    let tip = flexhelix(&["solve", "cases/end-force-tip.toml", "--json"]);
    let fa = serde_json::from_slice::<serde_json::Value>(&axis.stdout).unwrap()["extension"]["f"]
        .as_f64()
        .unwrap();
    let ft =
        serde_json::from_slice::<serde_json::Value>(&tip.stdout).unwrap()["extension"]["f"].as_f64().unwrap();
    assert!((ft / fa - 2.0).abs() < 0.05);
    // Left-handed rotating counterclockwise compresses (Sec. III A).
    let left = flexhelix(&["solve", "cases/left-handed-rotation.toml", "--json"]);
    let dz = serde_json::from_slice::<serde_json::Value>(&left.stdout).unwrap()["extension"]["dz"]
        .as_f64()
        .unwrap();
    assert!(dz < 0.0);
}

#[test]
fn profile_csv_is_written_and_consistent() {
    let dir = tempdir();
    let path = dir.join("profile.csv");
    let out = flexhelix(&[
        "solve",
        "cases/open-coil-axial-flow.toml",
        "--json",
        "--profile",
        path.to_str().unwrap(),
        "--samples",
        "50",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut rdr = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header[0], "s_m");
    assert!(header.contains(&"drz_m".to_string()) && header.contains(&"Kt_N_per_m".to_string()));
    let rows: Vec<Vec<f64>> =
        rdr.records().map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 51);
    let last = rows.last().unwrap();
    let dz_col = header.iter().position(|h| h == "drz_m").unwrap();
    let dz = j["extension"]["dz"].as_f64().unwrap();
    assert!((last[dz_col] - dz).abs() < 1e-12 * dz.abs());
    // Clamped end: no displacement or rotation at s = 0.
    let th = header.iter().position(|h| h == "thetax_rad").unwrap();
    assert!(rows[0][th..th + 3].iter().chain(&rows[0][dz_col - 2..=dz_col]).all(|v| *v == 0.0));
    // No temporary file left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

#[test]
fn bad_input_exits_2_with_a_message_naming_the_key() {
    let dir = tempdir();
    let good = std::fs::read_to_string(root().join("cases/open-coil-rotation.toml")).unwrap();
    let table = [
        (good.replace("radius = \"0.22 um\"", "radius = \"1 Pa\""), "filament.radius"),
        (good.replace("radius = \"0.22 um\"", "raduis = \"0.22 um\""), "raduis"),
        (good.replace("filament_radius = \"0.01 um\"", "filament_radius = \"0.3 um\""), "filament_radius"),
        (good.replace("pitch = \"-2.4 um\"", "pitch = \"-0.01 um\""), "overlap"),
        (good.replace("viscosity = \"1e-3 Pa s\"", ""), "viscosity"),
        (
            good.replace("bending_stiffness = \"1e-24 N m^2\"", "bending_stiffness = \"-1e-24 N m^2\""),
            "bending_stiffness",
        ),
        (good.replace("angular_velocity = \"100 Hz\"", "speed = \"1 um/s\""), "speed"),
        (good.replace("model = \"rft\"", "model = \"rft\"\nzeta_perp = \"2 mPa s\""), "zeta_par"),
    ];
    for (i, (text, needle)) in table.iter().enumerate() {
        let p = dir.join(format!("bad{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let out = flexhelix(&["solve", p.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle), "message for {needle}: {err}");
        assert!(out.stdout.is_empty());
    }
    let missing = flexhelix(&["solve", "no/such/case.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    let unwritable = flexhelix(&["solve", "cases/weight.toml", "--profile", "/nonexistent-dir/x.csv"]);
    assert_eq!(unwritable.status.code(), Some(2), "{}", String::from_utf8_lossy(&unwritable.stderr));
}

fn tempdir() -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "flexhelix-cli-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn resistance_matrix_contract() {
    for case in ["cases/straight-rod-sbt.toml", "cases/open-coil-rotation-sbt.toml"] {
        let out = flexhelix(&["resistance", case, "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let r: Vec<Vec<f64>> = j["resistance_matrix"]
            .as_array()
            .unwrap()
            .iter()
            .map(|row| row.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect())
            .collect();
        assert_eq!(r.len(), 6);
        assert!(r.iter().all(|row| row.len() == 6));
        let order: Vec<&str> = j["order"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
        assert_eq!(order, ["Ux", "Uy", "Uz", "Wx", "Wy", "Wz"]);
        assert_eq!(j["about"].as_array().unwrap().len(), 3);
        assert!(j["segments"].as_u64().unwrap() > 10);
        // Drag resists translation: positive translational diagonal.
        for i in 0..3 {
            assert!(r[i][i] > 0.0);
        }
    }
    // Straight rod, averaged collocation: broadside drag between once and twice the axial drag,
    // and the matrix is symmetric to well under a per cent.
    let out = flexhelix(&["resistance", "cases/straight-rod-sbt.toml", "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = |i: usize, k: usize| j["resistance_matrix"][i][k].as_f64().unwrap();
    assert!(r(0, 0) > r(2, 2) && r(0, 0) < 2.0 * r(2, 2));
    assert!((r(0, 4) - r(4, 0)).abs() < 1e-3 * r(0, 4).abs());
}

#[test]
fn slender_body_solve_reports_segments_and_beats_rft_for_the_close_coil() {
    let sbt = flexhelix(&["solve", "cases/close-coil-axial-flow-sbt.toml", "--json"]);
    assert!(sbt.status.success(), "{}", String::from_utf8_lossy(&sbt.stderr));
    let js: serde_json::Value = serde_json::from_slice(&sbt.stdout).unwrap();
    assert_eq!(js["segments"].as_u64(), Some(800));
    let rft = flexhelix(&["solve", "cases/close-coil-axial-flow.toml", "--json"]);
    let jr: serde_json::Value = serde_json::from_slice(&rft.stdout).unwrap();
    assert!(jr["segments"].is_null());
    let ratio = js["extension"]["f"].as_f64().unwrap() / jr["extension"]["f"].as_f64().unwrap();
    // Table I prints 0.2362 for this ratio.
    assert!((ratio - 0.2362).abs() < 0.01, "ratio {ratio}");
    // The profile lists K per segment: N midpoints plus the two ends.
    let dir = tempdir();
    let path = dir.join("p.csv");
    let out =
        flexhelix(&["solve", "cases/close-coil-axial-flow-sbt.toml", "--profile", path.to_str().unwrap()]);
    assert!(out.status.success());
    let rows = csv::Reader::from_path(&path).unwrap().records().count();
    assert_eq!(rows, 802);
    // A segment count outside the stable range is refused with the allowed range.
    let text = std::fs::read_to_string(root().join("cases/close-coil-axial-flow-sbt.toml")).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text.replace("segments = 800", "segments = 5000")).unwrap();
    let out = flexhelix(&["solve", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("5000") && err.contains("allowed"), "{err}");
}

#[test]
fn every_subcommand_help_teaches_with_an_example() {
    for sub in ["solve", "resistance", "cases", "case-reference", "reproduce", "stiffness", "sweep"] {
        let out = flexhelix(&[sub, "--help"]);
        assert!(out.status.success(), "{sub}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("Example"), "{sub} --help has no worked example:\n{text}");
        assert!(text.contains(&format!("flexhelix {sub}")), "{sub}: the example does not run {sub}");
    }
}

#[test]
fn output_is_byte_identical_whatever_the_thread_count() {
    let dir = tempdir();
    let run = |threads: &str, case: &str, csv: &str| {
        let path = dir.join(csv);
        let out = Command::new(env!("CARGO_BIN_EXE_flexhelix"))
            .args(["solve", case, "--json", "--profile", path.to_str().unwrap()])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        (out.stdout, std::fs::read(&path).unwrap())
    };
    for case in ["cases/open-coil-rotation-sbt.toml", "cases/twist-stiff-flagellum.toml"] {
        let (j1, c1) = run("1", case, "one.csv");
        let (j2, c2) = run("2", case, "two.csv");
        assert!(j1 == j2, "{case}: JSON differs between 1 and 2 threads");
        assert!(c1 == c2, "{case}: profile CSV differs between 1 and 2 threads");
    }
}
