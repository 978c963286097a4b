//! The `[dynamics]` table: every key's parse and validation errors name the key, the value and
//! what is allowed; defaults; the mapping of the loads to what drives the motion.

use flexhelix::dynamics::{Drive, Initial, Method, Stepping};
use flexhelix_case::{dynamics, parse_case};
use std::path::Path;

const BASE: &str = r#"
[filament]
shape = "straight"
length = "5 um"
filament_radius = "0.01 um"

[elasticity]
bending_stiffness = "1 pN um^2"
theory = "nonlinear"

[fluid]
viscosity = "1 mPa s"

[load]
kind = "weight"
force_per_length = "3.2e-3 pN/um"
direction = [1, 0, 0]
"#;

fn with(dynamics: &str) -> String {
    format!("{BASE}\n[dynamics]\n{dynamics}\n")
}

/// The error of parsing, or else of building the dynamics problem.
fn error(dynamics_table: &str) -> String {
    let text = with(dynamics_table);
    match parse_case(&text, Path::new(".")) {
        Err(e) => e.to_string(),
        Ok(c) => match dynamics::problem(&c) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted:\n{dynamics_table}"),
        },
    }
}

fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing from: {msg}");
    }
}

#[test]
fn defaults_and_values_are_read_in_si() {
    let c = parse_case(&with("duration = \"300 ms\""), Path::new(".")).unwrap();
    let d = c.dynamics.unwrap();
    assert!((d.duration - 0.3).abs() < 1e-15);
    assert_eq!(d.output_interval, None);
    assert_eq!(d.stepping, Stepping::Adaptive { tolerance: 1e-6, initial_step: None });
    assert_eq!((d.initial, d.method, d.perturbation), (Initial::Rest, Method::Bdf2, 0.0));
    let p = dynamics::problem(&c).unwrap();
    assert!((p.output_interval() - 0.003).abs() < 1e-15, "{}", p.output_interval());
    assert_eq!(p.drive(), Drive::None);

    let c = parse_case(
        &with(
            "duration = \"2 s\"\noutput_interval = \"0.5 s\"\ntime_step = \"1 ms\"\ninitial = \"static\"\n\
             perturbation = 0.01\nmethod = \"backward-euler\"",
        ),
        Path::new("."),
    )
    .unwrap();
    let d = c.dynamics.unwrap();
    assert_eq!(d.output_interval, Some(0.5));
    assert_eq!(d.stepping, Stepping::Fixed { time_step: 1e-3 });
    assert_eq!((d.initial, d.method, d.perturbation), (Initial::Static, Method::BackwardEuler, 0.01));
    // A case without [dynamics] has none, and `problem` says what to add.
    let plain = parse_case(BASE, Path::new(".")).unwrap();
    assert!(plain.dynamics.is_none());
    assert_names(&dynamics::problem(&plain).unwrap_err().to_string(), &["[dynamics]", "duration"]);
}

#[test]
fn hydrodynamic_loads_become_the_drive() {
    let flow = BASE
        .replace("kind = \"weight\"", "kind = \"axial-flow\"\nspeed = \"20 um/s\"")
        .replace("force_per_length = \"3.2e-3 pN/um\"\ndirection = [1, 0, 0]\n", "");
    let c = parse_case(&format!("{flow}\n[dynamics]\nduration = \"1 s\"\n"), Path::new(".")).unwrap();
    assert_eq!(dynamics::problem(&c).unwrap().drive(), Drive::Flow { velocity: [0.0, 0.0, 20e-6] });
    let motor = flow.replace(
        "kind = \"axial-flow\"\nspeed = \"20 um/s\"",
        "kind = \"rotation\"\nangular_velocity = \"1 Hz\"",
    );
    let c = parse_case(&format!("{motor}\n[dynamics]\nduration = \"1 s\"\n"), Path::new(".")).unwrap();
    match dynamics::problem(&c).unwrap().drive() {
        Drive::Motor { angular_velocity } => {
            assert!((angular_velocity - 2.0 * std::f64::consts::PI).abs() < 1e-12)
        }
        d => panic!("{d:?}"),
    }
    // zeta_r = 4 pi eta a^2.
    let zr = dynamics::problem(&c).unwrap().rotational_drag();
    let want = 4.0 * std::f64::consts::PI * 1e-3 * 1e-16;
    assert!((zr - want).abs() < 1e-12 * want, "{zr:e}");
}

#[test]
fn duration_errors() {
    assert_names(&error("output_interval = \"1 s\""), &["dynamics.duration", "missing"]);
    assert_names(&error("duration = \"1 m\""), &["dynamics.duration", "1 m", "time"]);
    assert_names(&error("duration = \"-1 s\""), &["dynamics.duration", "-1 s", "positive"]);
    assert_names(&error("duration = true"), &["dynamics.duration", "true"]);
}

#[test]
fn output_interval_errors() {
    assert_names(
        &error("duration = \"1 s\"\noutput_interval = \"0 s\""),
        &["dynamics.output_interval", "positive"],
    );
    assert_names(
        &error("duration = \"1 s\"\noutput_interval = \"2 s\""),
        &["dynamics.output_interval = 2 s", "at most the duration"],
    );
    assert_names(
        &error("duration = \"1 s\"\noutput_interval = \"1 um\""),
        &["dynamics.output_interval", "time"],
    );
}

#[test]
fn time_step_and_tolerance_errors() {
    assert_names(
        &error("duration = \"1 s\"\ntime_step = \"1 ms\"\ntolerance = 1e-6"),
        &["dynamics.time_step", "dynamics.tolerance", "not both"],
    );
    assert_names(&error("duration = \"1 s\"\ntime_step = \"-1 ms\""), &["dynamics.time_step", "positive"]);
    assert_names(&error("duration = \"1 s\"\ntime_step = \"1 pN\""), &["dynamics.time_step", "time"]);
    assert_names(&error("duration = \"1 s\"\ntolerance = \"tight\""), &["dynamics.tolerance", "(0, 1e-2]"]);
    assert_names(&error("duration = \"1 s\"\ntolerance = 0.5"), &["dynamics.tolerance = 0.5", "(0, 1e-2]"]);
    assert_names(&error("duration = \"1 s\"\ntolerance = 0"), &["dynamics.tolerance = 0", "(0, 1e-2]"]);
}

#[test]
fn initial_perturbation_and_method_errors() {
    assert_names(
        &error("duration = \"1 s\"\ninitial = \"moving\""),
        &["dynamics.initial", "\"rest\", \"static\""],
    );
    assert_names(
        &error("duration = \"1 s\"\nperturbation = \"big\""),
        &["dynamics.perturbation", "[0, 0.1]"],
    );
    assert_names(
        &error("duration = \"1 s\"\nperturbation = 0.5"),
        &["dynamics.perturbation = 0.5", "[0, 0.1]"],
    );
    assert_names(
        &error("duration = \"1 s\"\nperturbation = -0.01"),
        &["dynamics.perturbation = -0.01", "[0, 0.1]"],
    );
    assert_names(
        &error("duration = \"1 s\"\nmethod = \"rk4\""),
        &["dynamics.method", "\"bdf2\", \"backward-euler\""],
    );
}

#[test]
fn unknown_keys_and_missing_viscosity() {
    assert_names(
        &error("duration = \"1 s\"\ndt = \"1 ms\""),
        &["dynamics.dt", "output_interval", "time_step"],
    );
    let no_fluid = with("duration = \"1 s\"").replace("[fluid]\nviscosity = \"1 mPa s\"\n", "");
    let e = parse_case(&no_fluid, Path::new(".")).unwrap_err().to_string();
    assert_names(&e, &["fluid.viscosity", "[dynamics]"]);
}

#[test]
fn keller_rubinow_moves_through_the_nonlocal_seam() {
    let text = with("duration = \"1 s\"")
        .replace("[dynamics]", "[hydrodynamics]\nmodel = \"keller-rubinow\"\n\n[dynamics]");
    let c = parse_case(&text, Path::new(".")).unwrap();
    dynamics::problem(&c).unwrap();
}
