//! Case-file schema: valid cases to SI numbers, and every kind of bad input naming its key.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use flexhelix::hydro::ModelKind as Model;
use flexhelix::hydro::sbt::Collocation;
use flexhelix::units::Dimension;
use flexhelix::{LineOfAction, RftLambda};
use flexhelix_case::*;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

const HELIX_ROTATION: &str = r#"
[filament]
shape = "helix"
radius = "0.22 um"
pitch = "-2.4 um"
turns = 4
filament_radius = "0.01 um"

[elasticity]
bending_stiffness = "3.5 pN um^2"

[fluid]
viscosity = "1 mPa s"

[load]
kind = "rotation"
angular_velocity = "100 Hz"
"#;

/// A scratch directory unique to this test process and `name`.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-case-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn parse(text: &str) -> Result<Case, CaseError> {
    parse_case(text, Path::new("."))
}

/// `text` with `line` inserted right after the `[table]` header.
fn with_line(text: &str, table: &str, line: &str) -> String {
    let h = format!("[{table}]\n");
    assert!(text.contains(&h), "no [{table}]");
    text.replacen(&h, &format!("{h}{line}\n"), 1)
}

fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` not in case");
    text.replacen(from, to, 1)
}

#[test]
fn helix_rotation_to_si() {
    let c = parse(HELIX_ROTATION).unwrap();
    let Filament::Helix { radius, pitch, extent, filament_radius } = c.filament else {
        panic!("{:?}", c.filament)
    };
    assert!(rel(radius, 2.2e-7) <= 1e-15);
    assert!(rel(pitch, -2.4e-6) <= 1e-15);
    assert!(rel(filament_radius, 1e-8) <= 1e-15);
    assert_eq!(extent, HelixExtent::Turns(4.0));
    assert!(rel(c.elasticity.bending_stiffness, 3.5e-24) <= 1e-15);
    // Twist stiffness defaults to the bending stiffness.
    assert_eq!(c.elasticity.twist_stiffness, c.elasticity.bending_stiffness);
    assert!(rel(c.viscosity.unwrap(), 1e-3) <= 1e-15);
    let Load::Rotation { angular_velocity } = c.load else { panic!("{:?}", c.load) };
    // 100 Hz = 100 revolutions per second.
    assert!(rel(angular_velocity, 628.318_530_717_958_6) <= 1e-15);
    assert!(rel(angular_velocity, 2.0 * PI * 100.0) <= 1e-15);
    assert_eq!(
        c.hydrodynamics,
        Hydrodynamics {
            model: Model::Rft,
            rft_lambda: RftLambda::Turn,
            segments: None,
            collocation: Collocation::Point,
            rft_coefficients: None,
            ..Hydrodynamics::default()
        }
    );
}

#[test]
fn shape_defaults_to_helix_and_bare_numbers_are_si() {
    let text = r#"
[filament]
radius = 2.2e-7
pitch = -2.4e-6
length = "11.08 um"
filament_radius = 1e-8
[elasticity]
bending_stiffness = 1e-24
twist_stiffness = "2e-24 N m^2"
[fluid]
viscosity = 1e-3
[load]
kind = "rotation"
angular_velocity = 628
[hydrodynamics]
model = "sbt"
rft_lambda = "radian"
segments = 400
collocation = "averaged"
"#;
    let c = parse(text).unwrap();
    assert_eq!(
        c.filament,
        Filament::Helix {
            radius: 2.2e-7,
            pitch: -2.4e-6,
            extent: HelixExtent::Length(11.08e-6),
            filament_radius: 1e-8
        }
    );
    assert_eq!(
        c.elasticity,
        Elasticity { bending_stiffness: 1e-24, twist_stiffness: 2e-24, theory: flexhelix::Theory::Linear }
    );
    assert_eq!(c.load, Load::Rotation { angular_velocity: 628.0 });
    assert_eq!(
        c.hydrodynamics,
        Hydrodynamics {
            model: Model::Sbt,
            rft_lambda: RftLambda::Radian,
            segments: Some(400),
            collocation: Collocation::Averaged { points: Collocation::AVERAGED_POINTS },
            rft_coefficients: None,
            ..Hydrodynamics::default()
        }
    );
}

#[test]
fn loads_to_si() {
    let base = replace(HELIX_ROTATION, "kind = \"rotation\"\nangular_velocity = \"100 Hz\"\n", "");
    let load = |lines: &str| parse(&with_line(&base, "load", lines)).unwrap().load;

    assert_eq!(load("kind = \"axial-flow\"\nspeed = \"10 um/s\""), Load::AxialFlow { speed: 1e-5 });
    let Load::AxialFlow { speed } = load("kind = \"axial-flow\"\nspeed = \"-3 mm/min\"") else { panic!() };
    assert!(rel(speed, -5e-5) <= 1e-15);
    let Load::Rotation { angular_velocity } = load("kind = \"rotation\"\nangular_velocity = \"-6000 rpm\"")
    else {
        panic!()
    };
    assert!(rel(angular_velocity, -2.0 * PI * 100.0) <= 1e-15);
    assert_eq!(
        load("kind = \"weight\"\nforce_per_length = \"1 pN/um\""),
        Load::Weight { force_per_length: 1e-6, direction: [0.0, 0.0, 1.0] }
    );
    let Load::Weight { direction, .. } =
        load("kind = \"weight\"\nforce_per_length = \"-2 pN/um\"\ndirection = [3, 0, -4]")
    else {
        panic!()
    };
    let want = [0.6, 0.0, -0.8];
    for i in 0..3 {
        assert!((direction[i] - want[i]).abs() <= 1e-15, "{direction:?}");
    }
    // Tiny components are normalised without underflow.
    let Load::Weight { direction, .. } =
        load("kind = \"weight\"\nforce_per_length = 0\ndirection = [1e-300, 0, 1e-300]")
    else {
        panic!()
    };
    assert!((direction[0] - 0.5f64.sqrt()).abs() < 1e-15 && direction[1] == 0.0);

    assert_eq!(
        load("kind = \"field\"\nfield = \"1e6 V/m\"\nsusceptibility_anisotropy = \"5e-25 C m/V\""),
        Load::Field {
            field: 1e6,
            susceptibility_anisotropy: 5e-25,
            kind: FieldKind::Electric,
            direction: [0.0, 0.0, 1.0]
        }
    );
    assert_eq!(
        load("kind = \"field\"\nfield = \"1 MV/m\"\nsusceptibility_anisotropy = -5e-25"),
        Load::Field {
            field: 1e6,
            susceptibility_anisotropy: -5e-25,
            kind: FieldKind::Electric,
            direction: [0.0, 0.0, 1.0]
        }
    );
    assert_eq!(
        load(
            "kind = \"field\"\nfield = \"10 mT\"\nsusceptibility_anisotropy = \"1e-20 A m/T\"\ndirection = [0, 2, 0]"
        ),
        Load::Field {
            field: 1e-2,
            susceptibility_anisotropy: 1e-20,
            kind: FieldKind::Magnetic,
            direction: [0.0, 1.0, 0.0]
        }
    );
    assert_eq!(
        load("kind = \"field\"\nfield = \"100 G\"\nsusceptibility_anisotropy = 1e-20"),
        Load::Field {
            field: 1e-2,
            susceptibility_anisotropy: 1e-20,
            kind: FieldKind::Magnetic,
            direction: [0.0, 0.0, 1.0]
        }
    );
    assert_eq!(
        load("kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"axis\""),
        Load::EndForce {
            force: 1e-12,
            line_of_action: LineOfAction::Axis,
            direction: [0.0, 0.0, 1.0],
            moment: [0.0; 3]
        }
    );
    assert_eq!(
        load("kind = \"end-force\"\nforce = \"-2 pN\"\nline_of_action = \"tip\"\ndirection = [0, 0, -1]"),
        Load::EndForce {
            force: -2e-12,
            line_of_action: LineOfAction::Tip,
            direction: [0.0, 0.0, -1.0],
            moment: [0.0; 3]
        }
    );
}

#[test]
fn fluid_is_optional_for_static_loads() {
    let text = replace(
        &replace(HELIX_ROTATION, "[fluid]\nviscosity = \"1 mPa s\"\n", ""),
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "kind = \"weight\"\nforce_per_length = \"1 pN/um\"",
    );
    assert_eq!(parse(&text).unwrap().viscosity, None);
    // Given anyway, it is kept.
    let text = replace(
        HELIX_ROTATION,
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "kind = \"end-force\"\nforce = 1e-12\nline_of_action = \"tip\"",
    );
    assert_eq!(parse(&text).unwrap().viscosity, Some(1e-3));
}

#[test]
fn straight_and_ring() {
    let straight = replace(
        HELIX_ROTATION,
        "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
        "shape = \"straight\"\nlength = \"10 um\"\n",
    );
    assert_eq!(
        parse(&straight).unwrap().filament,
        Filament::Straight { length: 1e-5, filament_radius: 1e-8 }
    );
    let ring = replace(
        HELIX_ROTATION,
        "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
        "shape = \"ring\"\nradius = \"5 um\"\n",
    );
    assert_eq!(parse(&ring).unwrap().filament, Filament::Ring { radius: 5e-6, filament_radius: 1e-8 });
}

fn polyline_case(file: &str, extra: &str) -> String {
    replace(
        HELIX_ROTATION,
        "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
        &format!("shape = \"polyline\"\npoints = \"{file}\"\n{extra}"),
    )
}

#[test]
fn polyline_with_unit_header_relative_to_base_dir() {
    let dir = scratch("poly-ok");
    std::fs::write(
        dir.join("path.csv"),
        "x_um, y_um, z_um\n# a comment\n0.22, 0, 0\n\n0, 0.22, 1\n-0.22,0,2\n",
    )
    .unwrap();
    let c = parse_case(&polyline_case("path.csv", "closed = true\n"), &dir).unwrap();
    let Filament::Polyline { points, closed, filament_radius } = c.filament else { panic!() };
    assert!(closed);
    assert_eq!(filament_radius, 1e-8);
    // 0.22 um is the f64 nearest 2.2e-7, not 0.22 * 1e-6.
    assert_eq!(points, vec![[2.2e-7, 0.0, 0.0], [0.0, 2.2e-7, 1e-6], [-2.2e-7, 0.0, 2e-6]]);
    // Relative to base_dir: from elsewhere the file is not found.
    let e = parse_case(&polyline_case("path.csv", ""), Path::new("/nonexistent-dir")).unwrap_err();
    assert!(matches!(e, CaseError::PolylineFile { .. }), "{e}");
    assert!(e.to_string().contains("path.csv"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn polyline_reader() {
    let dir = scratch("poly-reader");
    let write = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    // Metres by default; mixed units per column; case-insensitive names.
    let p = write("m.csv", "x,y,z\n1,2,3\n4,5,6.5\n");
    assert_eq!(read_polyline(&p).unwrap(), vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.5]]);
    let p = write("mixed.csv", "X_nm,y_mm,z\n1,2,3\n4,5,6\n");
    assert_eq!(read_polyline(&p).unwrap(), vec![[1e-9, 2e-3, 3.0], [4e-9, 5e-3, 6.0]]);

    // (file body, what the message must contain)
    let bad: &[(&str, &[&str])] = &[
        ("", &["empty", "header"]),
        ("a,b,c\n1,2,3\n0,0,0\n", &["header", "`a`", "x"]),
        ("x,y\n1,2\n3,4\n", &["header", "3 columns", "x,y"]),
        ("x,y,z,w\n1,2,3,4\n", &["header", "3 columns"]),
        ("x_Pa,y,z\n1,2,3\n4,5,6\n", &["header", "x_Pa", "Pa", "pressure"]),
        ("x_,y,z\n1,2,3\n4,5,6\n", &["header", "x_"]),
        ("x_qq,y,z\n1,2,3\n4,5,6\n", &["header", "qq"]),
        ("x,y,z\n1,2,3\n4,abc,6\n", &["line 3", "column y", "`abc`", "not a number"]),
        ("x,y,z\n1,2,3\n4,5,inf\n", &["line 3", "column z", "`inf`", "finite"]),
        ("x,y,z\n1,2,NaN\n4,5,6\n", &["line 2", "column z", "`NaN`"]),
        ("x,y,z\n# c\n\n1,2,3\n# c\n4,x,6\n", &["line 6", "column y", "`x`"]),
        ("x,y,z\n1,2,3\n # not a comment\n4,5,6\n", &["line 3", "found 1"]),
        ("x_km,y_km,z_km\n1,2,1e306\n4,5,6\n", &["line 2", "column z_km", "overflows"]),
        ("x,y,z\n1,2,3\n4,5\n", &["line 3", "3 values", "found 2"]),
        ("x,y,z\n1,2,3\n", &["at least 2 points", "found 1"]),
        ("x,y,z\n", &["at least 2 points", "found 0"]),
        ("x,y,z\n1,2,3\n1,2,3\n", &["line 3 repeats the point on line 2"]),
        ("x,y,z\n0,0,0\n1,0,0\n\n1.0,0,0\n", &["line 5 repeats the point on line 3"]),
    ];
    for (i, (body, needles)) in bad.iter().enumerate() {
        let name = format!("bad{i}.csv");
        let p = write(&name, body);
        let e = read_polyline(&p).expect_err(body);
        let msg = e.to_string();
        assert!(msg.contains(&name), "{body:?}: {msg}");
        for n in *needles {
            assert!(msg.contains(n), "{body:?}: `{n}` not in: {msg}");
        }
    }
    let e = read_polyline(&dir.join("missing.csv")).unwrap_err();
    assert!(matches!(e, CaseError::PolylineFile { .. }) && e.to_string().contains("missing.csv"));

    // Closed polylines: at least 3 points, no repeated closing point.
    write("two.csv", "x,y,z\n0,0,0\n1,0,0\n");
    write("loop.csv", "x,y,z\n0,0,0\n1,0,0\n0,1,0\n0,0,0\n");
    for (file, needle) in [("two.csv", "at least 3 points"), ("loop.csv", "repeats the first")] {
        let e = parse_case(&polyline_case(file, "closed = true\n"), &dir).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("filament.closed = true") && msg.contains(needle), "{msg}");
        // Open, both are fine.
        parse_case(&polyline_case(file, "closed = false\n"), &dir).unwrap();
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad values: each message names the key (with its table) and the value as written.
#[test]
fn bad_values_name_key_and_value() {
    let h = HELIX_ROTATION;
    let field = replace(
        h,
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "kind = \"field\"\nfield = \"1e6 V/m\"\nsusceptibility_anisotropy = \"5e-25 C m/V\"",
    );
    let flow = replace(
        h,
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "kind = \"axial-flow\"\nspeed = \"10 um/s\"",
    );
    let force = replace(
        h,
        "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
        "kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"axis\"",
    );
    let rad = "radius = \"0.22 um\"";
    // (case, from, to, key, value as written, other needles)
    type BadValue<'a> = (&'a str, &'a str, &'a str, &'a str, &'a str, &'a [&'a str]);
    let cases: Vec<BadValue> = vec![
        (h, rad, "radius = \"1 Pa\"", "filament.radius", "\"1 Pa\"", &["length (m)", "pressure (Pa)"]),
        (h, rad, "radius = \"-0.22 um\"", "filament.radius", "\"-0.22 um\"", &["positive"]),
        (h, rad, "radius = 0", "filament.radius", "= 0", &["positive"]),
        (h, rad, "radius = \"0.22 xyz\"", "filament.radius", "\"0.22 xyz\"", &["unknown unit `xyz`"]),
        (h, rad, "radius = \"0.22 GPa\"", "filament.radius", "\"0.22 GPa\"", &["giga"]),
        (h, rad, "radius = true", "filament.radius", "true", &["length (m)", "boolean"]),
        (h, rad, "radius = inf", "filament.radius", "inf", &["finite"]),
        (h, rad, "radius = \"1e400 m\"", "filament.radius", "\"1e400 m\"", &["finite"]),
        (h, rad, "radius = \"\"", "filament.radius", "\"\"", &["empty"]),
        (h, "pitch = \"-2.4 um\"", "pitch = \"0 um\"", "filament.pitch", "\"0 um\"", &["nonzero"]),
        (h, "pitch = \"-2.4 um\"", "pitch = \"2.4 s\"", "filament.pitch", "\"2.4 s\"", &["time (s)"]),
        (h, "turns = 4", "turns = 0", "filament.turns", "0", &["positive number of turns"]),
        (h, "turns = 4", "turns = -1.5", "filament.turns", "-1.5", &["positive"]),
        (h, "turns = 4", "turns = nan", "filament.turns", "nan", &["positive"]),
        (h, "turns = 4", "turns = \"4\"", "filament.turns", "\"4\"", &["number"]),
        (h, "turns = 4", "turns = [4]", "filament.turns", "[4]", &["number"]),
        (
            h,
            "filament_radius = \"0.01 um\"",
            "filament_radius = \"-1 nm\"",
            "filament.filament_radius",
            "\"-1 nm\"",
            &["positive"],
        ),
        (
            h,
            "shape = \"helix\"",
            "shape = \"spiral\"",
            "filament.shape",
            "\"spiral\"",
            &["\"helix\", \"straight\", \"ring\", \"polyline\""],
        ),
        (h, "shape = \"helix\"", "shape = 1", "filament.shape", "1", &["\"helix\""]),
        (
            h,
            "bending_stiffness = \"3.5 pN um^2\"",
            "bending_stiffness = \"1e-24 N m\"",
            "elasticity.bending_stiffness",
            "\"1e-24 N m\"",
            &["bending stiffness (N m^2)", "torque"],
        ),
        (
            h,
            "bending_stiffness = \"3.5 pN um^2\"",
            "bending_stiffness = \"3.5 pN um^2\"\ntwist_stiffness = -1",
            "elasticity.twist_stiffness",
            "-1",
            &["positive"],
        ),
        (
            h,
            "viscosity = \"1 mPa s\"",
            "viscosity = \"1 Pa\"",
            "fluid.viscosity",
            "\"1 Pa\"",
            &["viscosity (Pa s)", "pressure"],
        ),
        (h, "viscosity = \"1 mPa s\"", "viscosity = 0", "fluid.viscosity", "0", &["positive"]),
        (
            h,
            "kind = \"rotation\"",
            "kind = \"spin\"",
            "load.kind",
            "\"spin\"",
            &["\"axial-flow\", \"rotation\", \"weight\", \"field\", \"end-force\""],
        ),
        (
            h,
            "angular_velocity = \"100 Hz\"",
            "angular_velocity = \"100 m/s\"",
            "load.angular_velocity",
            "\"100 m/s\"",
            &["angular velocity (rad/s)", "velocity (m/s)"],
        ),
        (
            h,
            "angular_velocity = \"100 Hz\"",
            "angular_velocity = \"1e400 Hz\"",
            "load.angular_velocity",
            "\"1e400 Hz\"",
            &["finite"],
        ),
        (
            &flow,
            "speed = \"10 um/s\"",
            "speed = \"10 um\"",
            "load.speed",
            "\"10 um\"",
            &["velocity (m/s)", "length (m)"],
        ),
        (&field, "field = \"1e6 V/m\"", "field = 1e6", "load.field", "1e6", &["ambiguous", "unit"]),
        (&field, "field = \"1e6 V/m\"", "field = \"1e6\"", "load.field", "\"1e6\"", &["ambiguous"]),
        (
            &field,
            "field = \"1e6 V/m\"",
            "field = \"1 N\"",
            "load.field",
            "\"1 N\"",
            &["electric field (V/m) or a magnetic field (T)", "force (N)"],
        ),
        (
            &field,
            "field = \"1e6 V/m\"",
            "field = \"-1e6 V/m\"",
            "load.field",
            "\"-1e6 V/m\"",
            &[">= 0", "load.direction"],
        ),
        (
            &field,
            "\"5e-25 C m/V\"",
            "\"1e-20 A m/T\"",
            "load.susceptibility_anisotropy",
            "\"1e-20 A m/T\"",
            &["electric", "C m/V", "A m/T"],
        ),
        (
            &field,
            "field = \"1e6 V/m\"",
            "field = \"10 mT\"",
            "load.susceptibility_anisotropy",
            "\"5e-25 C m/V\"",
            &["magnetic", "A m/T"],
        ),
        (
            &field,
            "kind = \"field\"",
            "kind = \"field\"\ndirection = [0, 0, 0]",
            "load.direction",
            "[0, 0, 0]",
            &["zero"],
        ),
        (
            &field,
            "kind = \"field\"",
            "kind = \"field\"\ndirection = [1, 0]",
            "load.direction",
            "[1, 0]",
            &["three"],
        ),
        (
            &field,
            "kind = \"field\"",
            "kind = \"field\"\ndirection = [1, \"a\", 0]",
            "load.direction",
            "[1, \"a\", 0]",
            &["three"],
        ),
        (
            &field,
            "kind = \"field\"",
            "kind = \"field\"\ndirection = [nan, 0, 1]",
            "load.direction",
            "[nan, 0, 1]",
            &["finite"],
        ),
        (
            &force,
            "line_of_action = \"axis\"",
            "line_of_action = \"middle\"",
            "load.line_of_action",
            "\"middle\"",
            &["\"axis\", \"tip\""],
        ),
        (
            &force,
            "force = \"1 pN\"",
            "force = \"1 pN/um\"",
            "load.force",
            "\"1 pN/um\"",
            &["force (N)", "force per length"],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\nmodel = \"bem\"\n[load]",
            "hydrodynamics.model",
            "\"bem\"",
            &["\"rft\", \"sbt\""],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\nrft_lambda = \"arc\"\n[load]",
            "hydrodynamics.rft_lambda",
            "\"arc\"",
            &["\"turn\", \"radian\""],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\ncollocation = \"avg\"\n[load]",
            "hydrodynamics.collocation",
            "\"avg\"",
            &["\"point\", \"averaged\""],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\nsegments = 0\n[load]",
            "hydrodynamics.segments",
            "0",
            &["integer >= 1"],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\nsegments = 10.5\n[load]",
            "hydrodynamics.segments",
            "10.5",
            &["integer >= 1"],
        ),
        (
            h,
            "[load]",
            "[hydrodynamics]\nsegments = \"400\"\n[load]",
            "hydrodynamics.segments",
            "\"400\"",
            &["integer"],
        ),
    ];
    for (base, from, to, key, value, needles) in cases {
        let text = replace(base, from, to);
        let e = parse(&text).expect_err(to);
        let msg = e.to_string();
        assert!(matches!(e, CaseError::InvalidValue { .. }), "{to}: not an InvalidValue: {msg}");
        assert!(msg.starts_with(key), "{to}: key `{key}` not first in: {msg}");
        assert!(msg.contains(value), "{to}: value `{value}` not in: {msg}");
        assert!(msg.contains("(line "), "{to}: no line in: {msg}");
        for n in needles {
            assert!(msg.contains(n), "{to}: `{n}` not in: {msg}");
        }
    }
}

#[test]
fn the_example_message_reads_well() {
    let text = replace(HELIX_ROTATION, "radius = \"0.22 um\"", "radius = \"1 Pa\"");
    assert_eq!(
        parse(&text).unwrap_err().to_string(),
        "filament.radius = \"1 Pa\" (line 4, column 10): expected a length (m), got pressure (Pa)"
    );
}

#[test]
fn unknown_keys_name_table_and_allowed_keys() {
    type Unknown<'a> = (&'a str, &'a str, &'a str, (usize, usize), &'a [&'a str]);
    let cases: &[Unknown] = &[
        // (from, to, key, (line, column), other needles)
        ("radius = ", "raduis = ", "filament.raduis", (4, 1), &["in [filament]: shape, radius, pitch"]),
        ("[fluid]", "[fluidx]", "fluidx", (12, 2), &["top level", "[fluid]", "[hydrodynamics]"]),
        ("[filament]", "foo = 1\n[filament]", "foo", (2, 1), &["top level"]),
        ("turns = 4", "turns = 4\nextra.deep = 1", "filament.extra", (7, 1), &["in [filament]"]),
        ("[elasticity]", "[filament.sub]\na = 1\n[elasticity]", "filament.sub", (9, 11), &["in [filament]"]),
        (
            "[elasticity]\n",
            "[elasticity]\ninline = { a = 1 }\n",
            "elasticity.inline",
            (10, 1),
            &["in [elasticity]: bending_stiffness, twist_stiffness"],
        ),
        ("[load]\n", "[load]\nSpeed = 1\n", "load.Speed", (16, 1), &["in [load]: kind, speed"]),
        (
            "[load]",
            "[hydrodynamics]\nmodle = \"sbt\"\n[load]",
            "hydrodynamics.modle",
            (16, 1),
            &["model, rft_lambda, segments, collocation"],
        ),
    ];
    for (from, to, key, (line, col), needles) in cases {
        let e = parse(&replace(HELIX_ROTATION, from, to)).unwrap_err();
        let msg = e.to_string();
        let CaseError::UnknownKey { key: k, at, .. } = &e else { panic!("{to}: {msg}") };
        assert_eq!(k, key, "{msg}");
        assert_eq!(*at, Some(Location { line: *line, column: *col }), "{msg}");
        assert!(
            msg.starts_with(&format!("unknown key `{key}` (line {line}, column {col}); allowed keys")),
            "{msg}"
        );
        for n in *needles {
            assert!(msg.contains(n), "{to}: `{n}` not in: {msg}");
        }
    }
}

#[test]
fn keys_of_other_shapes_and_kinds_are_errors() {
    let ring = replace(
        HELIX_ROTATION,
        "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
        "shape = \"ring\"\nradius = \"5 um\"\npitch = \"1 um\"\n",
    );
    let msg = parse(&ring).unwrap_err().to_string();
    assert_eq!(
        msg,
        "key `filament.pitch` (line 5, column 1) does not apply to filament.shape = \"ring\"; keys for it: shape, radius, filament_radius"
    );
    let msg =
        parse(&replace(HELIX_ROTATION, "shape = \"helix\"\n", "closed = true\n")).unwrap_err().to_string();
    assert!(msg.contains("`filament.closed`") && msg.contains("shape = \"helix\" (the default)"), "{msg}");
    let msg = parse(&with_line(HELIX_ROTATION, "load", "speed = \"1 um/s\"")).unwrap_err().to_string();
    assert!(msg.contains("`load.speed`") && msg.contains("load.kind = \"rotation\""), "{msg}");
    let msg = parse(&with_line(HELIX_ROTATION, "load", "direction = [1, 0, 0]")).unwrap_err().to_string();
    assert!(msg.contains("`load.direction`") && msg.contains("kind, angular_velocity"), "{msg}");
}

/// One valid case per shape and load kind, together using every key of CASE_KEYS.
fn valid_cases(dir: &Path) -> Vec<String> {
    std::fs::write(dir.join("p.csv"), "x_um,y_um,z_um\n0,0,0\n1,0,0\n1,1,0\n").unwrap();
    let h = HELIX_ROTATION;
    let shape_block = "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n";
    let load_block = "kind = \"rotation\"\nangular_velocity = \"100 Hz\"";
    let hydro = "[hydrodynamics]\nmodel = \"sbt\"\nrft_lambda = \"radian\"\nsegments = 10\ncollocation = \"averaged\"\n";
    vec![
        format!("{h}{hydro}"),
        replace(h, "turns = 4", "length = \"11.08 um\""),
        replace(h, shape_block, "shape = \"straight\"\nlength = \"10 um\"\n"),
        replace(h, shape_block, "shape = \"ring\"\nradius = \"5 um\"\n"),
        replace(h, shape_block, "shape = \"polyline\"\npoints = \"p.csv\"\nclosed = true\n"),
        replace(
            &with_line(h, "elasticity", "twist_stiffness = \"1e-24 N m^2\""),
            load_block,
            "kind = \"axial-flow\"\nspeed = \"10 um/s\"",
        ),
        replace(h, load_block, "kind = \"weight\"\nforce_per_length = \"1 pN/um\"\ndirection = [1, 0, 0]"),
        format!("{h}\n[hydrodynamics]\nzeta_perp = \"2 mPa s\"\nzeta_par = \"1.5e-3 N s/m^2\"\n"),
        format!(
            "{h}\n[dynamics]\nduration = \"1 s\"\noutput_interval = \"0.1 s\"\ntolerance = 1e-6\n\
             initial = \"rest\"\nperturbation = 0.01\nmethod = \"bdf2\"\n"
        ),
        format!("{h}\n[dynamics]\nduration = \"1 s\"\ntime_step = \"1 ms\"\n"),
        format!(
            "{h}\n[hydrodynamics]\nmodel = \"keller-rubinow\"\nends = \"cap\"\ncap_length = \"0.1 um\"\n\
             panels = 12\norder = 8\ntolerance = 1e-6\n"
        ),
        replace(
            h,
            load_block,
            "kind = \"field\"\nfield = \"1e6 V/m\"\nsusceptibility_anisotropy = \"5e-25 C m/V\"\ndirection = [0, 1, 0]",
        ),
        replace(
            h,
            load_block,
            "kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"tip\"\ndirection = [0, 0, 1]",
        ),
        replace(
            &with_line(h, "elasticity", "theory = \"nonlinear\""),
            load_block,
            "kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = [\"0 um\", \"0 um\", \"2 um\"]\n\
             moment = [\"0 pN um\", \"0 pN um\", \"0.1 pN um\"]",
        ),
    ]
}

#[test]
fn every_listed_key_is_used_by_a_valid_case() {
    let dir = scratch("all-keys");
    let cases = valid_cases(&dir);
    let parsed: Vec<Case> =
        cases.iter().map(|t| parse_case(t, &dir).unwrap_or_else(|e| panic!("{e}\n{t}"))).collect();
    assert_eq!(parsed.len(), cases.len());
    for k in CASE_KEYS {
        let (table, short) = k.key.split_once('.').unwrap();
        let found = cases.iter().any(|t| {
            let doc: toml::Table = t.parse().unwrap();
            doc.get(table).and_then(|v| v.as_table()).is_some_and(|tb| tb.contains_key(short))
        });
        assert!(found, "no valid case uses `{}`", k.key);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A value of the right kind for `k`, to insert into cases.
fn sample(k: &CaseKey) -> String {
    match k.value {
        ValueKind::Quantity(dims) => match dims[0] {
            d if d == Dimension::LENGTH => "\"1 um\"".into(),
            d if d == Dimension::VELOCITY => "\"1 um/s\"".into(),
            d if d == Dimension::ANGULAR_VELOCITY => "\"1 Hz\"".into(),
            d if d == Dimension::FORCE_PER_LENGTH => "\"1 pN/um\"".into(),
            d if d == Dimension::FORCE => "\"1 pN\"".into(),
            d if d == Dimension::ELECTRIC_FIELD => "\"1 V/m\"".into(),
            d if d == Dimension::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH => "\"1e-25 C m/V\"".into(),
            _ => "1".into(),
        },
        ValueKind::Number | ValueKind::Integer => "3".into(),
        ValueKind::Bool => "false".into(),
        ValueKind::Choice(c) => format!("\"{}\"", c[0]),
        ValueKind::Path => "\"p.csv\"".into(),
        ValueKind::Vector => "[0, 0, 1]".into(),
        ValueKind::QuantityVector(_) => "[\"0 pN um\", \"0 pN um\", \"0.1 pN um\"]".into(),
        ValueKind::ChoiceOrPoint(c) => format!("\"{}\"", c[0]),
    }
}

/// Each shape- or kind-specific key, added to a case of every other shape or kind, is refused
/// naming that key and the selector.
#[test]
fn applicability_follows_case_keys() {
    let dir = scratch("applicability");
    let cases = valid_cases(&dir);
    let selector_of = |t: &str, table: &str, sel: &str, default: &str| -> String {
        let doc: toml::Table = t.parse().unwrap();
        doc.get(table)
            .and_then(|v| v.as_table())
            .unwrap()
            .get(sel)
            .and_then(|v| v.as_str())
            .unwrap_or(default)
            .to_string()
    };
    let mut checked = 0;
    for k in CASE_KEYS.iter().filter(|k| !k.applies_to.is_empty()) {
        let (table, short) = k.key.split_once('.').unwrap();
        let (sel, default) = if table == "filament" { ("shape", "helix") } else { ("kind", "") };
        for t in &cases {
            let s = selector_of(t, table, sel, default);
            let doc: toml::Table = t.parse().unwrap();
            if k.applies_to.contains(&s.as_str())
                || doc.get(table).and_then(|v| v.as_table()).unwrap().contains_key(short)
            {
                continue;
            }
            let text = with_line(t, table, &format!("{short} = {}", sample(k)));
            let e = parse_case(&text, &dir).unwrap_err();
            let msg = e.to_string();
            assert!(matches!(e, CaseError::NotApplicable { .. }), "{msg}");
            assert!(
                msg.contains(&format!("`{}`", k.key)) && msg.contains(&format!("{table}.{sel} = \"{s}\"")),
                "{msg}"
            );
            checked += 1;
        }
    }
    assert!(checked > 40, "{checked}");
    // And every key, inserted where it applies, is never an unknown key.
    for k in CASE_KEYS {
        let (table, short) = k.key.split_once('.').unwrap();
        for t in &cases {
            let doc: toml::Table = t.parse().unwrap();
            if doc.get(table).and_then(|v| v.as_table()).is_some_and(|tb| tb.contains_key(short)) {
                continue;
            }
            let text = if doc.contains_key(table) {
                with_line(t, table, &format!("{short} = {}", sample(k)))
            } else {
                format!("{t}\n[{table}]\n{short} = {}\n", sample(k))
            };
            if let Err(CaseError::UnknownKey { key, .. }) = parse_case(&text, &dir) {
                panic!("listed key `{key}` refused as unknown");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_tables_and_keys() {
    let h = HELIX_ROTATION;
    let cases: &[(&str, &str, &str, &[&str])] = &[
        // (from, to, key, needles)
        ("[filament]", "[filamentx]", "filamentx", &["unknown key"]),
        ("radius = \"0.22 um\"\n", "", "filament.radius", &["missing key", "helix radius"]),
        ("pitch = \"-2.4 um\"\n", "", "filament.pitch", &["missing key", "pitch"]),
        ("filament_radius = \"0.01 um\"\n", "", "filament.filament_radius", &["missing key"]),
        (
            "turns = 4\n",
            "",
            "filament.turns",
            &["missing key", "exactly one of `filament.turns` and `filament.length`"],
        ),
        ("turns = 4\n", "turns = 4\nlength = \"1 um\"\n", "filament.turns", &["not both", "filament.length"]),
        ("bending_stiffness = \"3.5 pN um^2\"\n", "", "elasticity.bending_stiffness", &["missing key"]),
        (
            "[fluid]\nviscosity = \"1 mPa s\"\n",
            "",
            "fluid.viscosity",
            &["missing key", "rotation", "viscous"],
        ),
        ("viscosity = \"1 mPa s\"\n", "", "fluid.viscosity", &["missing key", "rotation"]),
        ("kind = \"rotation\"\n", "", "load.kind", &["missing key", "\"axial-flow\""]),
        (
            "angular_velocity = \"100 Hz\"\n",
            "",
            "load.angular_velocity",
            &["missing key", "load.kind = \"rotation\""],
        ),
        ("[load]\nkind = \"rotation\"\nangular_velocity = \"100 Hz\"\n", "", "[load]", &["missing table"]),
        ("[elasticity]\nbending_stiffness = \"3.5 pN um^2\"\n", "", "[elasticity]", &["missing table"]),
        (
            "[filament]\nshape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\nfilament_radius = \"0.01 um\"\n",
            "",
            "[filament]",
            &["missing table"],
        ),
        (
            "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
            "kind = \"axial-flow\"",
            "load.speed",
            &["missing key", "flow speed"],
        ),
        (
            "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
            "kind = \"field\"\nfield = \"10 mT\"",
            "load.susceptibility_anisotropy",
            &["missing key"],
        ),
        (
            "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
            "kind = \"field\"\nsusceptibility_anisotropy = 1",
            "load.field",
            &["missing key", "V/m or T"],
        ),
        (
            "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
            "kind = \"end-force\"\nforce = 1",
            "load.line_of_action",
            &["missing key", "\"tip\""],
        ),
        (
            "kind = \"rotation\"\nangular_velocity = \"100 Hz\"",
            "kind = \"weight\"",
            "load.force_per_length",
            &["missing key"],
        ),
        (
            "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
            "shape = \"polyline\"\n",
            "filament.points",
            &["missing key"],
        ),
        (
            "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
            "shape = \"straight\"\n",
            "filament.length",
            &["missing key"],
        ),
        (
            "shape = \"helix\"\nradius = \"0.22 um\"\npitch = \"-2.4 um\"\nturns = 4\n",
            "shape = \"ring\"\n",
            "filament.radius",
            &["missing key"],
        ),
    ];
    for (from, to, key, needles) in cases {
        let e = parse(&replace(h, from, to)).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(key), "{to:?}: `{key}` not in: {msg}");
        for n in *needles {
            assert!(msg.contains(n), "{to:?}: `{n}` not in: {msg}");
        }
    }
}

#[test]
fn syntax_and_type_errors_carry_line_and_column() {
    let e = parse(&replace(HELIX_ROTATION, "turns = 4", "turns = ")).unwrap_err();
    assert!(matches!(e, CaseError::Syntax { at: Some(Location { line: 6, .. }), .. }), "{e}");
    assert!(e.to_string().starts_with("case file is not valid TOML (line 6, column"), "{e}");
    let e = parse(&replace(HELIX_ROTATION, "turns = 4", "turns = 4\nturns = 5")).unwrap_err();
    assert!(e.to_string().contains("line 7") && e.to_string().contains("duplicate"), "{e}");
    // A table given as something else.
    let e = parse(&format!("filament = 3\n{}", replace(HELIX_ROTATION, "[filament]", "[x]"))).unwrap_err();
    assert_eq!(e.to_string(), "`filament` (line 1, column 12): expected a table [filament], found integer");
    let e = parse(&replace(HELIX_ROTATION, "[load]", "[[load]]")).unwrap_err();
    assert!(e.to_string().starts_with("`load` (line 15") && e.to_string().contains("found array"), "{e}");
}

#[test]
fn key_descriptions_are_complete() {
    for k in CASE_KEYS {
        assert!(!k.description.is_empty() && !k.value.describe().is_empty(), "{}", k.key);
    }
    assert_eq!(
        ValueKind::Quantity(&[Dimension::ELECTRIC_FIELD, Dimension::MAGNETIC_FIELD]).describe(),
        "electric field (V/m) or magnetic field (T)"
    );
}
