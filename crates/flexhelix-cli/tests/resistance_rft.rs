//! `flexhelix resistance` with `model = "rft"` gives the resistive-force-theory matrix (Eq. 9
//! integrated over the centreline) and says which model produced it; a straight rod spun about
//! its own axis gets a warning for the torque neither model has. Issue 12, item 4: `resistance`
//! printed the slender-body matrix whatever the model.

use flexhelix::geometry::Shape;
use flexhelix::{Rft, RftLambda};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const HELIX: &str = r#"[filament]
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
"#;

const ROD: &str = r#"[filament]
shape = "straight"
length = "10 um"
filament_radius = "10 nm"

[elasticity]
bending_stiffness = "1e-24 N m^2"

[fluid]
viscosity = "1e-3 Pa s"

[load]
kind = "axial-flow"
speed = "10 um/s"
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-rrft-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `flexhelix resistance --json` of `text` plus `hydro` (the [hydrodynamics] table).
fn resistance(name: &str, text: &str, hydro: &str) -> (Value, flexhelix_case::Case) {
    let dir = scratch(name);
    let full = format!("{text}\n[hydrodynamics]\n{hydro}");
    std::fs::write(dir.join("case.toml"), &full).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexhelix"))
        .args(["resistance", "case.toml", "--json"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let case = flexhelix_case::parse_case(&full, Path::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (serde_json::from_slice(&out.stdout).unwrap(), case)
}

fn matrix(j: &Value) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    for (i, row) in j["resistance_matrix"].as_array().unwrap().iter().enumerate() {
        for (k, v) in row.as_array().unwrap().iter().enumerate() {
            m[i][k] = v.as_f64().unwrap();
        }
    }
    m
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Eq. (9) by composite Simpson over `n` intervals, column by column: for the unit rigid motion
/// (U, Omega) the filament at r(s) moves at v = U + Omega x r, feels K = -Z v with
/// Z = zeta_perp (I - t t) + zeta_par t t, and R's column is (Int Z v ds, Int r x Z v ds).
fn quadrature(
    rft: &Rft,
    length: f64,
    curve: &dyn Fn(f64) -> ([f64; 3], [f64; 3]),
    n: usize,
) -> [[f64; 6]; 6] {
    let mut r = [[0.0; 6]; 6];
    let h = length / n as f64;
    for k in 0..=n {
        let w = h / 3.0
            * if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
        let (p, t) = curve(k as f64 * h);
        for col in 0..6 {
            let mut u = [0.0; 3];
            let mut om = [0.0; 3];
            if col < 3 {
                u[col] = 1.0
            } else {
                om[col - 3] = 1.0
            }
            let wr = cross(om, p);
            let v = [u[0] + wr[0], u[1] + wr[1], u[2] + wr[2]];
            let tv = t[0] * v[0] + t[1] * v[1] + t[2] * v[2];
            let zv: Vec<f64> =
                (0..3).map(|i| rft.zeta_perp * (v[i] - t[i] * tv) + rft.zeta_par * t[i] * tv).collect();
            let zv = [zv[0], zv[1], zv[2]];
            let tq = cross(p, zv);
            for i in 0..3 {
                r[i][col] += w * zv[i];
                r[i + 3][col] += w * tq[i];
            }
        }
    }
    r
}

fn assert_close(a: &[[f64; 6]; 6], b: &[[f64; 6]; 6], rel: f64, what: &str) {
    for blk in [(0, 0), (0, 3), (3, 0), (3, 3)] {
        let scale = (0..3)
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .map(|(i, k)| b[blk.0 + i][blk.1 + k].abs())
            .fold(0.0, f64::max);
        for i in 0..3 {
            for k in 0..3 {
                let (x, y) = (a[blk.0 + i][blk.1 + k], b[blk.0 + i][blk.1 + k]);
                assert!(
                    (x - y).abs() <= rel * scale,
                    "{what}: R[{}][{}] = {x:e}, expected {y:e}",
                    blk.0 + i,
                    blk.1 + k
                );
            }
        }
    }
}

#[test]
fn rft_resistance_of_a_helix_is_eq_9_integrated_and_says_its_model() {
    let (j, case) = resistance("helix", HELIX, "model = \"rft\"\nrft_lambda = \"turn\"\n");
    assert_eq!(j["model"], "rft", "the JSON names the model");
    assert!(j["segments"].is_null() && j["collocation"].is_null(), "no slender-body discretisation: {j}");
    let m = matrix(&j);
    let (shape, _) = flexhelix_case::shape(&case).unwrap();
    let Shape::Helix { helix, .. } = &shape else { panic!("a helix") };
    let rft = Rft::slender(1e-3, helix, RftLambda::Turn).unwrap();
    let direct = quadrature(&rft, helix.length(), &|s| (helix.position(s), helix.frame(s).t), 20_000);
    assert_close(&m, &direct, 1e-9, "helix against a direct quadrature of Eq. (9)");
    // Reciprocity: symmetric.
    for i in 0..6 {
        for k in 0..6 {
            assert!((m[i][k] - m[k][i]).abs() <= 1e-12 * (m[i][i].abs() + m[k][k].abs()), "R not symmetric");
        }
    }
    // Not the slender-body matrix, which `resistance` printed before.
    let (sbt, _) = resistance("helix-sbt", HELIX, "model = \"sbt\"\n");
    assert_eq!(sbt["model"], "sbt");
    let s = matrix(&sbt);
    assert!((s[2][2] - m[2][2]).abs() > 0.01 * m[2][2].abs(), "rft {:e} vs sbt {:e}", m[2][2], s[2][2]);
}

#[test]
fn rft_resistance_of_a_straight_rod_is_the_closed_form_and_warns_of_the_missing_rotlet() {
    let (j, case) = resistance("rod", ROD, "model = \"rft\"\n");
    let m = matrix(&j);
    let l = 10e-6;
    let rft = Rft::slender_lambda(1e-3, l, case.filament.filament_radius()).unwrap();
    let (zp, zl) = (rft.zeta_perp, rft.zeta_par);
    // The rod lies on 0 <= z <= L: closed forms about the origin (its end).
    let mut exact = [[0.0; 6]; 6];
    exact[0][0] = zp * l;
    exact[1][1] = zp * l;
    exact[2][2] = zl * l;
    exact[0][4] = zp * l * l / 2.0;
    exact[4][0] = exact[0][4];
    exact[1][3] = -zp * l * l / 2.0;
    exact[3][1] = exact[1][3];
    exact[3][3] = zp * l.powi(3) / 3.0;
    exact[4][4] = zp * l.powi(3) / 3.0;
    assert_close(&m, &exact, 1e-12, "straight rod against the closed form");
    assert_eq!(m[5][5], 0.0);
    let w: Vec<&str> = j["warnings"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(
        w.iter().any(|x| x.contains("spinning about Wz is zero") && x.contains("no torque per length")),
        "the zero spin torque is explained: {w:?}"
    );
    // Slender-body theory: the same warning, naming the missing rotlet.
    let (s, _) = resistance("rod-sbt", ROD, "model = \"sbt\"\n");
    let w: Vec<&str> = s["warnings"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(w.iter().any(|x| x.contains("has no rotlet")), "{w:?}");
    // A helix spins with a torque: no such warning.
    let (h, _) = resistance("helix-nowarn", HELIX, "model = \"rft\"\n");
    assert!(h["warnings"].as_array().unwrap().iter().all(|v| !v.as_str().unwrap().contains("rotlet")));
}
