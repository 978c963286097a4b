//! `flexhelix run` end to end: the files and their contract, the long-time limit against
//! `solve`, relaxation, the VTK frames, Ctrl-C, bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn flexhelix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexhelix")).args(args).current_dir(root()).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const COLUMNS: [&str; 8] =
    ["t", "tip_x", "tip_y", "tip_z", "dz", "tip_rotation_angle", "elastic_energy", "dissipation_rate"];

/// trajectory.csv as columns of numbers (panics on a malformed file).
fn trajectory(dir: &Path) -> Vec<[f64; 8]> {
    let mut r = csv::Reader::from_path(dir.join("trajectory.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, COLUMNS);
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            assert_eq!(rec.len(), 8);
            let mut row = [0.0; 8];
            for (i, v) in rec.iter().enumerate() {
                row[i] = v.parse().unwrap();
            }
            row
        })
        .collect()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

/// No temporary file of an atomic write is left anywhere under `dir`.
fn assert_no_partial_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        assert!(!p.to_string_lossy().ends_with(".tmp"), "left over: {}", p.display());
        if p.is_dir() {
            assert_no_partial_files(&p);
        }
    }
}

/// The text between `<tag ...>` and `</DataArray>` of the first DataArray after `after`.
fn data_array<'a>(xml: &'a str, after: &str) -> &'a str {
    let start = xml.find(after).unwrap_or_else(|| panic!("no {after}"));
    let rest = &xml[start..];
    let open = rest.find('>').unwrap() + 1;
    let close = rest.find("</DataArray>").unwrap();
    &rest[open..close]
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

#[test]
fn relaxation_writes_every_file_and_decays_at_the_slowest_beam_mode() {
    let out = scratch("relax");
    let o = flexhelix(&[
        "run",
        "cases/relaxation.toml",
        "--out",
        out.to_str().unwrap(),
        "--vtk",
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["trajectory.csv", "summary.json", "tip.svg", "tip.png", "frames.pvd"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert_no_partial_files(&out);
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = summary(&out);
    assert_eq!(printed, s, "--json prints summary.json");
    assert_eq!(s["completed"], true);
    assert_eq!(s["interrupted"], false);
    assert!(s["steps"].as_u64().unwrap() > 10);
    assert!(s["rejected"].as_u64().is_some());
    assert!(s["wall_time"].as_f64().unwrap() > 0.0);
    // Units of every column are stated.
    let units = s["units"].as_object().unwrap();
    for c in COLUMNS {
        assert!(units.iter().any(|(k, _)| k.split(", ").any(|n| n == c)), "no unit for {c}");
    }
    let rows = trajectory(&out);
    assert_eq!(rows.len() as u64, s["outputs"].as_u64().unwrap());
    assert_eq!(rows.len(), 31, "t = 0 and 30 outputs");
    let last = rows.last().unwrap();
    assert!((last[0] - 0.3).abs() < 1e-12);

    // Starts from the static deflection of the same case (`solve`, theory = "nonlinear").
    let st = flexhelix(&["solve", "cases/relaxation.toml", "--json"]);
    let st: serde_json::Value = serde_json::from_slice(&st.stdout).unwrap();
    let tip0 = st["tip"]["position"][0].as_f64().unwrap();
    assert!((rows[0][1] - tip0).abs() < 1e-6 * tip0.abs(), "{} vs {tip0}", rows[0][1]);

    // Energy never increases; dz decays towards 0.
    for w in rows.windows(2) {
        assert!(w[1][6] <= w[0][6] * (1.0 + 1e-12), "E rose at t = {}: {} -> {}", w[1][0], w[0][6], w[1][6]);
    }
    assert!(rows[0][4] < 0.0 && last[4].abs() < 0.01 * rows[0][4].abs(), "dz {} -> {}", rows[0][4], last[4]);
    // Late-time rate of ln|tip_x| over t in [0.2, 0.3] s against lambda_1^4 / tau.
    let tau = s["bending_time"].as_f64().unwrap();
    let at = |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap()[1];
    let rate = (at(0.2).abs() / at(0.3).abs()).ln() / 0.1;
    let lambda1: f64 = 1.875_104_068_711_961;
    let want = lambda1.powi(4) / tau;
    println!("decay rate {rate} 1/s, slowest mode {want} 1/s, relative {:.2e}", (rate / want - 1.0).abs());
    assert!((rate / want - 1.0).abs() < 1e-2, "rate {rate} vs {want}");

    // VTK: one frame per row, the pvd times equal the CSV's, each frame a polyline of its points.
    let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
    let times: Vec<f64> =
        pvd.split("timestep=\"").skip(1).map(|x| x.split('"').next().unwrap().parse().unwrap()).collect();
    assert_eq!(times, rows.iter().map(|r| r[0]).collect::<Vec<_>>());
    let length = s["length"].as_f64().unwrap();
    for (i, row) in rows.iter().enumerate() {
        let file = pvd.split("file=\"").nth(i + 1).unwrap().split('"').next().unwrap();
        assert_eq!(file, format!("frames/frame_{i:05}.vtp"));
        let vtp = std::fs::read_to_string(out.join(file)).unwrap();
        let n: usize =
            vtp.split("NumberOfPoints=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
        let points = numbers(data_array(&vtp, "NumberOfComponents=\"3\""));
        assert_eq!(points.len(), 3 * n);
        let arc = numbers(data_array(&vtp, "Name=\"arc_length\""));
        assert_eq!(arc.len(), n);
        assert!((arc[n - 1] - length).abs() < 1e-12 * length);
        let conn = numbers(data_array(&vtp, "Name=\"connectivity\""));
        assert_eq!(conn.len(), n);
        // The clamp at the origin, the last point the tip of the CSV row.
        assert!(points[..3].iter().all(|c| c.abs() < 1e-15));
        assert!((points[3 * n - 3] - row[1]).abs() < 1e-9 * length, "frame {i} tip_x");
        assert!((points[3 * n - 1] - row[3]).abs() < 1e-9 * length, "frame {i} tip_z");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn long_time_dz_in_axial_flow_equals_the_static_solution() {
    // 2-turn helix in axial flow switched on at t = 0, 30 bending times (tau = 1.03 s): the
    // steady state is a fixed point of the time stepping and is reached to the Newton tolerance
    // (docs/dynamics.md: 8.8e-17 of the tip displacement in the library test); both runs use
    // the same mesh refinement rule, so 1e-6 of dz leaves room only for the meshes.
    let dir = scratch("flow");
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("flow.toml");
    std::fs::write(
        &case,
        r#"
[filament]
radius = "0.2 um"
pitch = "2 um"
turns = 2
filament_radius = "0.01 um"
[elasticity]
bending_stiffness = "1 pN um^2"
twist_stiffness = "0.8 pN um^2"
theory = "nonlinear"
[fluid]
viscosity = "1 mPa s"
[load]
kind = "axial-flow"
speed = "300 um/s"
[dynamics]
duration = "30 s"
output_interval = "7.5 s"
tolerance = 1e-4
"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = flexhelix(&["run", case.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = trajectory(&out);
    let dz_run = rows.last().unwrap()[4];
    let st = flexhelix(&["solve", case.to_str().unwrap(), "--json"]);
    assert!(st.status.success());
    let text = String::from_utf8_lossy(&flexhelix(&["solve", case.to_str().unwrap()]).stdout).into_owned();
    assert!(text.contains("[dynamics] table is not used by `solve`"), "{text}");
    let st: serde_json::Value = serde_json::from_slice(&st.stdout).unwrap();
    let dz = st["extension"]["dz"].as_f64().unwrap();
    let l = summary(&out)["length"].as_f64().unwrap();
    println!(
        "dz run {dz_run:e}, solve {dz:e}, relative {:.2e}, dz/L {:.2e}",
        (dz_run / dz - 1.0).abs(),
        dz / l
    );
    assert!(dz.abs() > 1e-2 * l, "too small a deformation to test");
    assert!((dz_run - dz).abs() < 1e-6 * dz.abs(), "{dz_run:e} vs {dz:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_leaves_a_valid_truncated_trajectory() {
    let dir = scratch("sigint");
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("long.toml");
    let text = std::fs::read_to_string(root().join("cases/relaxation.toml"))
        .unwrap()
        .replace("duration = \"0.3 s\"", "duration = \"100 s\"")
        .replace("output_interval = \"0.01 s\"", "output_interval = \"0.001 s\"")
        .replace("tolerance = 1e-6", "tolerance = 1e-10");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexhelix"))
        .args(["run", case.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--vtk"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The rows are rewritten every second: wait for the first ones.
    let started = std::time::Instant::now();
    while !out.join("trajectory.csv").exists() {
        assert!(started.elapsed().as_secs() < 120, "no trajectory.csv after 120 s");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it was interrupted");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", String::from_utf8_lossy(&o.stderr));
    assert_no_partial_files(&out);
    let rows = trajectory(&out);
    let s = summary(&out);
    assert_eq!(s["interrupted"], true);
    assert_eq!(s["completed"], false);
    assert_eq!(rows.len() as u64, s["outputs"].as_u64().unwrap());
    assert!(rows.len() >= 2);
    for w in rows.windows(2) {
        assert!((w[1][0] - w[0][0] - 0.001).abs() < 1e-9, "output times {} {}", w[0][0], w[1][0]);
    }
    assert!(rows.last().unwrap()[0] < 100.0);
    let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), rows.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_naming_the_key_and_writes_nothing() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(root().join("cases/relaxation.toml")).unwrap();
    for (from, to, key) in [
        ("tolerance = 1e-6", "tolerance = 0.5", "dynamics.tolerance"),
        ("tolerance = 1e-6", "tolerance = 1e-6\ntime_step = \"1 ms\"", "dynamics.time_step"),
        ("\ninitial = \"static\"\n", "\ninitial = \"moving\"\n", "dynamics.initial"),
        ("output_interval = \"0.01 s\"", "output_interval = \"1 s\"", "dynamics.output_interval"),
        ("duration = \"0.3 s\"", "duration = \"0.3 m\"", "dynamics.duration"),
        ("\ninitial = \"static\"\n", "\ninitial = \"static\"\nperturbation = 0.2\n", "dynamics.perturbation"),
    ] {
        let case = dir.join("bad.toml");
        std::fs::write(&case, base.replace(from, to)).unwrap();
        let out = dir.join("out");
        let o = flexhelix(&["run", case.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(key), "{to}: {err}");
        assert!(!out.exists(), "{to}: bad input created the output directory");
    }
    // A case without [dynamics].
    let o = flexhelix(&["run", "cases/weight.toml", "--out", dir.join("out").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("[dynamics]"));
    let _ = std::fs::remove_dir_all(&dir);
}
