//! `flexhelix reproduce` and `flexhelix stiffness` end to end, through the binary.

use flexhelix::{Helix, LinearRod, LoadCase, Problem, Rft, RftLambda, closed_form};
use serde_json::Value;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn flexhelix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexhelix")).args(args).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-repro-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

struct Run {
    dir: PathBuf,
    refused: Output,
    forced: Output,
}

/// One full reproduction, shared by the tests: first refused (non-empty directory), then with --force.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = scratch("full").join("out");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("keep.txt"), "user file").unwrap();
        let d = dir.to_str().unwrap();
        let refused = flexhelix(&["reproduce", "--out", d]);
        // stderr is a pipe here, so there must be no progress bar even without --quiet.
        let forced = flexhelix(&["reproduce", "--out", d, "--force", "--json"]);
        Run { dir, refused, forced }
    })
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r.records().map(|x| x.unwrap().iter().map(str::to_string).collect()).collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|e| panic!("`{s}`: {e}"))
}

// errata.md: the report links to it, so it is copied beside the report.
const FILES: [&str; 7] = [
    "report.md",
    "summary.json",
    "table1.csv",
    "table1_convergence.csv",
    "table1_converged.csv",
    "stiffness.csv",
    "errata.md",
];
const FIGS: [&str; 6] = ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8"];

#[test]
fn refuses_a_non_empty_directory_without_force() {
    let r = run();
    assert_eq!(r.refused.status.code(), Some(2), "{}", String::from_utf8_lossy(&r.refused.stderr));
    let err = String::from_utf8_lossy(&r.refused.stderr);
    assert!(err.contains("not empty") && err.contains("--force"), "{err}");
    // A file where the directory should be is refused too.
    let f = scratch("file").join("plain");
    std::fs::write(&f, "x").unwrap();
    let o = flexhelix(&["reproduce", "--out", f.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a directory"));
}

#[test]
fn writes_every_file_atomically_and_keeps_user_files() {
    let r = run();
    assert!(r.forced.status.success(), "{}", String::from_utf8_lossy(&r.forced.stderr));
    assert!(
        r.forced.stderr.is_empty(),
        "progress output on a non-terminal: {:?}",
        String::from_utf8_lossy(&r.forced.stderr)
    );
    for f in FILES {
        assert!(r.dir.join(f).is_file(), "{f}");
    }
    for fig in FIGS {
        for ext in ["csv", "svg", "png"] {
            let p = r.dir.join(format!("{fig}.{ext}"));
            assert!(std::fs::metadata(&p).map(|m| m.len() > 100).unwrap_or(false), "{}", p.display());
        }
        assert_eq!(&std::fs::read(r.dir.join(format!("{fig}.png"))).unwrap()[1..4], b"PNG");
        let svg = std::fs::read_to_string(r.dir.join(format!("{fig}.svg"))).unwrap();
        // No title in the image: the caption is in report.md.
        assert!(svg.starts_with("<svg") && !svg.contains("Fig. "), "{fig}");
    }
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    assert!(FIGS.iter().all(|f| report.contains(&format!("Fig. {}", &f[3..]))), "captions in report.md");
    assert_eq!(std::fs::read_to_string(r.dir.join("keep.txt")).unwrap(), "user file");
    let names: Vec<String> = std::fs::read_dir(&r.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
    assert_eq!(names.len(), FILES.len() + 3 * FIGS.len() + 1, "{names:?}");
}

#[test]
fn summary_json_contract() {
    let r = run();
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(r.dir.join("summary.json")).unwrap()).unwrap();
    // --json prints the same document.
    let printed: Value = serde_json::from_slice(&r.forced.stdout).unwrap();
    assert_eq!(printed, s);
    let t = &s["table1"];
    for coil in ["open", "close"] {
        for flow in ["axial", "rotational"] {
            assert!(t[coil][flow].is_f64(), "{coil} {flow}: {}", t[coil][flow]);
        }
        assert!(t["segments"][coil].is_u64());
    }
    assert_eq!(t["rft_lambda"], "turn");
    assert_eq!(t["collocation"], "point");
    let st = &s["stiffness"];
    for k in ["rft", "sbt"] {
        assert!(st["berg_bound"][k].as_f64().unwrap() > 0.0, "{k}");
    }
    for k in ["slope", "rft", "sbt"] {
        assert!(st["hoshikawa_kamiya"][k].as_f64().unwrap() > 0.0, "{k}");
    }
    for fig in FIGS {
        for ext in ["csv", "svg", "png"] {
            let name = s["figures"][fig][ext].as_str().unwrap();
            assert_eq!(name, format!("{fig}.{ext}"));
            assert!(r.dir.join(name).is_file());
        }
    }
    // Table I with the turn reading lands within 3% of the printed ratios (docs/errata.md#table-i).
    for (coil, flow, printed) in [
        ("open", "axial", 0.7869),
        ("close", "axial", 0.2362),
        ("open", "rotational", 0.9917),
        ("close", "rotational", 0.3742),
    ] {
        let ours = t[coil][flow].as_f64().unwrap();
        assert!((ours / printed - 1.0).abs() < 0.03, "{coil} {flow}: {ours}");
    }
    // The Hoshikawa-Kamiya slope: RFT (turn) at A = 1.4e-23 N m^2, computed here independently.
    let close = Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap();
    let p = Problem::new(close, LinearRod::isotropic(1.4e-23).unwrap(), LoadCase::AxialFlow { speed: 2e-5 })
        .with_viscosity(1e-3);
    let slope = p.solve().unwrap().extension.dz / 2e-5;
    let ours = st["hoshikawa_kamiya"]["slope"].as_f64().unwrap();
    assert!((ours / slope - 1.0).abs() < 1e-10, "{ours} vs {slope}");
    // A_SBT / A_RFT for one slope is the close-coil axial Table I ratio.
    let ratio =
        st["hoshikawa_kamiya"]["sbt"].as_f64().unwrap() / st["hoshikawa_kamiya"]["rft"].as_f64().unwrap();
    assert!((ratio / t["close"]["axial"].as_f64().unwrap() - 1.0).abs() < 1e-10);
    // Berg: A_min = A |dz(A)| / 0.2 um for the normal helix at 100 Hz.
    let normal = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
    let p = Problem::new(
        normal,
        LinearRod::isotropic(1e-22).unwrap(),
        LoadCase::Rotation { angular_velocity: 2.0 * PI * 100.0 },
    )
    .with_viscosity(1e-3);
    let bound = 1e-22 * p.solve().unwrap().extension.dz.abs() / 0.2e-6;
    let ours = st["berg_bound"]["rft"].as_f64().unwrap();
    assert!((ours / bound - 1.0).abs() < 1e-10, "{ours} vs {bound}");
    let sbt_ratio = st["berg_bound"]["sbt"].as_f64().unwrap() / ours;
    assert!((sbt_ratio / t["open"]["rotational"].as_f64().unwrap() - 1.0).abs() < 1e-10);
}

/// The solver's f for L/R = 50 at alpha, built here independently of the reproduction.
fn solver_f(fig: &str, alpha: f64) -> f64 {
    let r = 0.22e-6;
    let helix = Helix::new(r, 2.0 * PI * r / alpha.tan(), 50.0 * r, 0.5e-9).unwrap();
    let z = [0.0, 0.0, 1.0];
    let load = match fig {
        "fig3" => LoadCase::AxialFlow { speed: 3e-6 },
        "fig4" => LoadCase::Rotation { angular_velocity: 7.0 },
        "fig7" => LoadCase::Field { field: 2e5, susceptibility_anisotropy: 1e-24, direction: z },
        _ => LoadCase::Weight { force_per_length: 1e-10, direction: z },
    };
    let p = Problem::new(helix, LinearRod::isotropic(3e-24).unwrap(), load)
        .with_viscosity(2e-3)
        .with_rft_lambda(RftLambda::Radian);
    p.solve().unwrap().extension.f
}

#[test]
fn f_figures_have_the_contract_columns_and_do_not_drift() {
    let r = run();
    for fig in ["fig3", "fig4", "fig7", "fig8"] {
        let (header, rows) = read_csv(&r.dir.join(format!("{fig}.csv")));
        assert_eq!(header, ["alpha", "exact", "leading"]);
        assert!(rows.len() >= 400, "{fig}: {}", rows.len());
        let data: Vec<[f64; 3]> = rows.iter().map(|x| [num(&x[0]), num(&x[1]), num(&x[2])]).collect();
        assert!(data.iter().all(|d| d[0] > 0.0 && d[0] < PI / 2.0));
        assert!(data.windows(2).all(|w| w[1][0] > w[0][0]));
        // The row nearest the normal helix's alpha = 0.5222 rad: an independent solve.
        let near =
            data.iter().min_by(|a, b| (a[0] - 0.5222).abs().total_cmp(&(b[0] - 0.5222).abs())).unwrap();
        assert!((near[0] - 0.5222).abs() < 0.01);
        let f = solver_f(fig, near[0]);
        assert!((near[1] - f).abs() <= 1e-10 * f.abs(), "{fig}: {} vs {f}", near[1]);
        for d in &data {
            let (a, exact, leading) = (d[0], d[1], d[2]);
            let (cf, lead) = match fig {
                "fig3" => (closed_form::f_axial_flow(a, 50.0), 1.0),
                "fig4" => (closed_form::f_rotation(a, 50.0), 1.0 / a.tan()),
                "fig7" => (closed_form::f_field(a, 50.0), 2.0 * a.cos()),
                _ => (closed_form::f_weight(a, 50.0), 0.5),
            };
            assert!((leading - lead).abs() <= 1e-14 * lead.abs(), "{fig} leading at {a}");
            let cf = cf.unwrap();
            assert!(
                (exact - cf).abs() <= 1e-10 * cf.abs().max(lead.abs()).max(1e-3),
                "{fig} at {a}: {exact} vs {cf}"
            );
        }
    }
}

#[test]
fn force_figures_have_the_contract_columns() {
    let r = run();
    // RFT: K = zeta_par omega R (0, 2 cos a, -sin a) (rotation), zeta_par v (0, 2 sin a, cos a) (axial).
    for (fig, helix, rotation) in [
        ("fig5", Helix::with_turns(0.22e-6, -2.4e-6, 4.0, 0.01e-6).unwrap(), true),
        ("fig6", Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap(), false),
    ] {
        let (header, rows) = read_csv(&r.dir.join(format!("{fig}.csv")));
        assert_eq!(header, ["s_over_L", "sbt_k1", "sbt_k2", "sbt_k3", "rft_k1", "rft_k2", "rft_k3"]);
        let z = Rft::slender(1e-3, &helix, RftLambda::Turn).unwrap().zeta_par / 1e-3;
        let (sa, ca) = helix.pitch_angle().sin_cos();
        let expect = if rotation { [0.0, 2.0 * z * ca, -z * sa] } else { [0.0, 2.0 * z * sa, z * ca] };
        for row in &rows {
            let x = num(&row[0]);
            assert!(x > 0.0 && x < 1.0);
            for c in 0..3 {
                assert!((num(&row[4 + c]) - expect[c]).abs() < 1e-12 * z, "{fig} rft_k{}", c + 1);
                assert!(num(&row[1 + c]).is_finite(), "{fig} sbt_k{}", c + 1);
            }
        }
        // Away from the ends SBT's tangential and binormal parts are of the RFT size (same sign).
        let mid = &rows[rows.len() / 2];
        assert!(num(&mid[2]) / num(&mid[5]) > 0.1, "{fig}: {mid:?}");
    }
}

#[test]
fn tables_and_report() {
    let r = run();
    let (header, rows) = read_csv(&r.dir.join("stiffness.csv"));
    assert_eq!(header, ["quantity", "printed", "ours", "relative_difference", "note"]);
    let get = |q: &str| rows.iter().find(|x| x[0] == q).unwrap_or_else(|| panic!("{q}"));
    let field = get("field_estimate");
    assert!((num(&field[2]) - 0.2e-6f64.powi(2) * 5e-25 * 1e12 / 1e-24).abs() < 1e-15);
    let small = get("small_parameter");
    assert!((num(&small[2]) - 1e-3 * 1e-5 * 0.25e-12 * 1e-5 / 1e-24).abs() < 1e-15);
    for row in &rows {
        if !row[1].is_empty() && !row[2].is_empty() {
            let (p, o, d) = (num(&row[1]), num(&row[2]), num(&row[3]));
            assert!((d - (o - p) / p).abs() < 1e-12 * d.abs().max(1.0), "{row:?}");
        }
    }
    let (header, rows) = read_csv(&r.dir.join("table1.csv"));
    assert_eq!(
        header,
        [
            "flow",
            "coil",
            "rft_lambda",
            "printed",
            "ours",
            "relative_difference",
            "dz_rft_m",
            "dz_sbt_m",
            "segments",
            "collocation"
        ]
    );
    assert_eq!(rows.len(), 8);
    for row in &rows {
        assert!((num(&row[4]) - num(&row[7]) / num(&row[6])).abs() < 1e-12, "{row:?}");
    }
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    for needle in
        ["s** of wall time", "L/R = 50", "errata.md#berg-bound", "errata.md#small-parameter", "Table I"]
    {
        assert!(report.contains(needle), "report lacks {needle}");
    }
}

fn case_file(dir: &Path, name: &str, load: &str, bending: &str, twist: &str, pitch: &str) -> PathBuf {
    let text = format!(
        "[filament]\nradius = \"0.22 um\"\npitch = \"{pitch}\"\nturns = 4\nfilament_radius = \"0.01 um\"\n\n\
         [elasticity]\nbending_stiffness = \"{bending}\"\ntwist_stiffness = \"{twist}\"\n\n\
         [fluid]\nviscosity = \"1 mPa s\"\n\n[load]\n{load}\n"
    );
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn stiffness_round_trips_its_own_extension() {
    let dir = scratch("stiffness");
    for (name, load, per) in [
        ("rot.toml", "kind = \"rotation\"\nangular_velocity = \"100 Hz\"", 2.0 * PI * 100.0),
        ("axial.toml", "kind = \"axial-flow\"\nspeed = \"10 um/s\"", 10e-6),
    ] {
        let case = case_file(&dir, name, load, "3.5e-24 N m^2", "2e-24 N m^2", "-2.4 um");
        let c = case.to_str().unwrap();
        let dz = json(&flexhelix(&["solve", c, "--json"]))["extension"]["dz"].as_f64().unwrap();
        // Extension: the case's own |dz| gives back the case's A and C.
        let ext = format!("{:e} m", dz.abs());
        let r = json(&flexhelix(&["stiffness", c, "--extension", &ext, "--json"]));
        let (a, cc) = (r["bending_stiffness"].as_f64().unwrap(), r["twist_stiffness"].as_f64().unwrap());
        assert!((a / 3.5e-24 - 1.0).abs() < 1e-12, "{name}: {a}");
        assert!((cc / 2e-24 - 1.0).abs() < 1e-12, "{name}: {cc}");
        assert!((r["dz"].as_f64().unwrap() / dz - 1.0).abs() < 1e-12);
        // Half the extension: twice as stiff.
        let half = format!("{:e}", 0.5 * dz.abs());
        let r = json(&flexhelix(&["stiffness", c, "--extension", &half, "--json"]));
        assert!((r["bending_stiffness"].as_f64().unwrap() / 7e-24 - 1.0).abs() < 1e-12);
        // Slope: extension per unit load (s for axial flow, m s for rotation).
        let unit = if name == "rot.toml" { "m s" } else { "s" };
        let slope = format!("{:e} {unit}", dz.abs() / per);
        let r = json(&flexhelix(&["stiffness", c, "--slope", &slope, "--json"]));
        assert!((r["bending_stiffness"].as_f64().unwrap() / 3.5e-24 - 1.0).abs() < 1e-12, "{name} slope");
        assert_eq!(r["observed"], "slope");
    }
    // Rotation slope in um/Hz: micrometres per revolution per second.
    let case = case_file(
        &dir,
        "rot2.toml",
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "1e-22",
        "1e-22",
        "2.4 um",
    );
    let c = case.to_str().unwrap();
    let dz = json(&flexhelix(&["solve", c, "--json"]))["extension"]["dz"].as_f64().unwrap();
    let slope = format!("{:e} um/Hz", dz.abs() / 100.0 * 1e6);
    let r = json(&flexhelix(&["stiffness", c, "--slope", &slope, "--json"]));
    assert!((r["bending_stiffness"].as_f64().unwrap() / 1e-22 - 1.0).abs() < 1e-12);
    // Human output.
    let o = flexhelix(&["stiffness", c, "--extension", "0.2um"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("stiffness  A = "));
}

#[test]
fn stiffness_rejects_bad_observations_with_exit_2() {
    let dir = scratch("stiffness-bad");
    let rot = case_file(
        &dir,
        "rot.toml",
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "1e-22",
        "1e-22",
        "2.4 um",
    );
    let field = case_file(
        &dir,
        "field.toml",
        "kind = \"field\"\nfield = \"1e6 V/m\"\nsusceptibility_anisotropy = \"5e-25 C m/V\"",
        "1e-22",
        "1e-22",
        "2.4 um",
    );
    let (r, f) = (rot.to_str().unwrap(), field.to_str().unwrap());
    for (args, needle) in [
        (vec!["stiffness", r, "--extension", "-0.2 um"], "positive"),
        (vec!["stiffness", r, "--extension", "0.2 s"], "wrong dimension"),
        (vec!["stiffness", r, "--slope", "0.2 s"], "wrong dimension"),
        (vec!["stiffness", f, "--slope", "1e-3"], "--extension"),
        (vec!["stiffness", r], "--extension"),
        (vec!["stiffness", r, "--extension", "1um", "--slope", "1 m s"], "cannot be used"),
    ] {
        let o = flexhelix(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // A field case takes --extension.
    let o = json(&flexhelix(&["stiffness", f, "--extension", "10 nm", "--json"]));
    assert!(o["bending_stiffness"].as_f64().unwrap() > 0.0);
}

#[test]
fn table1_convergence_is_written_and_the_turn_reading_fits_the_printed_values() {
    let r = run();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(r.dir.join("summary.json")).unwrap()).unwrap();
    let rows = summary["table1_convergence"].as_array().unwrap();
    // 4 segment counts x 2 lambda readings x 2 collocation rules.
    assert_eq!(rows.len(), 16);
    let printed = [
        ("open", "axial", 0.7869),
        ("open", "rotational", 0.9917),
        ("close", "axial", 0.2362),
        ("close", "rotational", 0.3742),
    ];
    for row in rows {
        for (coil, flow, p) in printed {
            let ours = row[coil][flow].as_f64().unwrap();
            let rel = (ours - p).abs() / p;
            match row["rft_lambda"].as_str().unwrap() {
                "turn" => assert!(rel < 0.03, "{row}: {coil} {flow} {ours} vs {p}"),
                _ => assert!(rel > 0.25, "{row}: {coil} {flow} {ours} vs {p}"),
            }
        }
        let h = row["h_over_a"].as_array().unwrap();
        assert!(h.iter().all(|x| x.as_f64().unwrap() >= 2.5), "outside the stable range: {row}");
    }
    let (header, body) = read_csv(&r.dir.join("table1_convergence.csv"));
    assert_eq!(header[..2], ["collocation".to_string(), "rft_lambda".to_string()]);
    assert_eq!(body.len(), 16);
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    assert!(report.contains("Table I against the number of segments") && report.contains("Best fit"));
}

#[test]
fn converged_table_one_sits_beside_the_papers_method() {
    let r = run();
    let (header, rows) = read_csv(&r.dir.join("table1_converged.csv"));
    assert_eq!(
        header,
        [
            "ends",
            "open_axial",
            "open_rotational",
            "close_axial",
            "close_rotational",
            "resolution_open",
            "resolution_close"
        ]
    );
    let ends: Vec<&str> = rows.iter().map(|x| x[0].as_str()).collect();
    assert_eq!(ends, ["cap 5a", "cap 10a", "cap 20a", "spheroid"]);
    let v: Vec<[f64; 4]> = rows.iter().map(|x| [num(&x[1]), num(&x[2]), num(&x[3]), num(&x[4])]).collect();
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(r.dir.join("summary.json")).unwrap()).unwrap();
    let t = &s["table1"];
    let sbt = [
        t["open"]["axial"].as_f64().unwrap(),
        t["open"]["rotational"].as_f64().unwrap(),
        t["close"]["axial"].as_f64().unwrap(),
        t["close"]["rotational"].as_f64().unwrap(),
    ];
    let printed = [0.7869, 0.9917, 0.2362, 0.3742];
    // Keller-Rubinow, caps of 5a, measured by the library's own Table I test
    // (crates/flexhelix/tests/keller_rubinow_table.rs; force densities as 4096 segment means,
    // no rotlet): the CLI's path (panel interpolant, rotlet) agrees to the cap model's spread.
    let library = [0.7718, 0.9907, 0.2341, 0.3820];
    for i in 0..4 {
        let caps = [v[0][i], v[1][i], v[2][i]];
        assert!((caps[0] / library[i] - 1.0).abs() < 1e-3, "{i}: {} vs {}", caps[0], library[i]);
        assert!((caps[0] / sbt[i] - 1.0).abs() < 0.03, "{i}: KR {} vs sbt {}", caps[0], sbt[i]);
        assert!((caps[0] / printed[i] - 1.0).abs() < 0.05, "{i}: KR {} vs printed {}", caps[0], printed[i]);
        let (lo, hi) = caps.iter().fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!((hi - lo) / lo < 0.01, "{i}: {caps:?}");
        // The spheroid is a thinner body: less drag, a smaller ratio.
        assert!(v[3][i] < lo, "{i}: spheroid {} vs caps {caps:?}", v[3][i]);
    }
    let conv = s["table1_converged"].as_array().unwrap();
    assert_eq!(conv.len(), 4);
    assert_eq!(conv[0]["open"]["axial"].as_f64().unwrap(), v[0][0]);
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    let i = report.find("## Table I, converged (Keller-Rubinow").expect("converged section");
    let section = &report[i..];
    // The distances stated in per cent: printed and the paper's method from caps of 5a.
    let pct = |x: f64, base: f64| format!("{:+.2} %", 100.0 * (x / base - 1.0));
    assert!(section.contains(&format!("| open, axial | 0.7869 | {:.4} |", sbt[0])), "{section}");
    for i in 0..4 {
        assert!(section.contains(&pct(printed[i], v[0][i])), "{i}: {section}");
        assert!(section.contains(&pct(sbt[i], v[0][i])), "{i}: {section}");
    }
}
