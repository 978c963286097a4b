//! Case files through the geometrically exact rod (issue 11): the theory key, straight rods, the
//! new end-load keys, continuation, and what each refuses.

use flexhelix_case::{continuation, parse_case, run};
use std::f64::consts::PI;
use std::path::Path;

fn case(text: &str) -> flexhelix_case::Case {
    parse_case(text, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn error(text: &str) -> String {
    match parse_case(text, Path::new(".")) {
        Err(e) => e.to_string(),
        Ok(c) => match run::solve(&c) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted:\n{text}"),
        },
    }
}

const STRAIGHT: &str = "[filament]\nshape = \"straight\"\nlength = \"4 um\"\nfilament_radius = \"0.01 um\"\n";
const COIL: &str =
    "[filament]\nradius = \"0.6 um\"\npitch = \"0.5 um\"\nturns = 11.5\nfilament_radius = \"0.01 um\"\n";

/// The straight cantilever under a uniform transverse load, linear theory (the rod's
/// linearisation): tip deflection w L^4 / (8 A), tip slope w L^3 / (6 A), no extension.
#[test]
fn straight_cantilever_linear_theory_is_the_beam_formula() {
    let c = case(&format!(
        "{STRAIGHT}[elasticity]\nbending_stiffness = \"4 pN um^2\"\n[load]\nkind = \"weight\"\n\
         force_per_length = \"0.001 pN/um\"\ndirection = [1, 0, 0]\n"
    ));
    let r = run::solve(&c).unwrap().report;
    let (w, l, a): (f64, f64, f64) = (1e-9, 4e-6, 4e-24);
    let deflection = w * l.powi(4) / (8.0 * a);
    let slope = w * l.powi(3) / (6.0 * a);
    assert_eq!(r.theory, "linear");
    assert_eq!(r.filament.shape, "straight");
    assert!((r.tip.displacement[0] / deflection - 1.0).abs() < 1e-9, "{:?} vs {deflection:e}", r.tip);
    assert!(r.tip.displacement[1].abs() < 1e-18 && r.extension.dz.abs() < 1e-18);
    // The reported angle is that of the normalised quaternion: theta (1 - theta^2 / 12).
    assert!(
        (r.tip.rotation_angle / slope - 1.0).abs() < slope * slope / 10.0,
        "{} vs {slope}",
        r.tip.rotation_angle
    );
    assert!(r.linear.is_none() && r.max_strain.is_none() && r.solver.is_none());
}

/// Every load kind on the close coil: the nonlinear extension tends to the linear theory's
/// linearly in the load (the ratio's deviation falls tenfold for a tenfold smaller load).
#[test]
fn nonlinear_tends_to_linear_for_small_loads() {
    let loads = [
        ("kind = \"end-force\"\nforce = \"{} pN\"\nline_of_action = \"tip\"", 1e-3),
        ("kind = \"end-force\"\nforce = \"{} pN\"\nline_of_action = \"axis\"", 1e-3),
        ("kind = \"axial-flow\"\nspeed = \"{} um/s\"", 1e-2),
        ("kind = \"rotation\"\nangular_velocity = \"{} Hz\"", 1e-3),
        ("kind = \"weight\"\nforce_per_length = \"{} pN/um\"\ndirection = [0, 0, 1]", 1e-4),
    ];
    for (load, m) in loads {
        let dev = |scale: f64| {
            let text = format!(
                "{COIL}[elasticity]\nbending_stiffness = \"3.2e-24 N m^2\"\ntwist_stiffness = \"2.4e-24 N m^2\"\n\
                 theory = \"nonlinear\"\n[fluid]\nviscosity = \"1 mPa s\"\n[load]\n{}\n",
                load.replace("{}", &format!("{}", m * scale))
            );
            let r = run::solve(&case(&text)).unwrap().report;
            assert_eq!(r.theory, "nonlinear");
            let lin = r.linear.as_ref().unwrap();
            r.extension.dz / lin.dz - 1.0
        };
        let (d1, d2) = (dev(1.0), dev(0.1));
        assert!(d1.abs() < 0.05, "{load}: {d1}");
        // Linear in the load, above the floor of the two discretisations (exact propagator vs
        // collocation, about 2e-5 of dz where dz is a small part of the tip's motion).
        assert!(
            (d2 - 0.1 * d1).abs() < 0.02 * d1.abs() + 2e-5,
            "{load}: deviation {d1:e} -> {d2:e}, not linear in the load"
        );
    }
}

/// The Euler load of the clamped-free column, pi^2 A / (4 L^2), from `continuation`.
#[test]
fn continuation_reports_the_euler_load() {
    let c = case(&format!(
        "{STRAIGHT}[elasticity]\nbending_stiffness = \"4 pN um^2\"\ntheory = \"nonlinear\"\n[load]\n\
         kind = \"end-force\"\nforce = \"0.3 pN\"\nline_of_action = \"tip\"\ndirection = [0, 0, -1]\n"
    ));
    let to = continuation::parse_target(&c, "1 pN").unwrap();
    let r = continuation::continuation(&c, to, 40).unwrap();
    let euler = PI * PI * 4e-24 / (4.0 * 16e-12);
    assert_eq!(r.bifurcations.len(), 1, "{:?}", r.bifurcations);
    assert!((r.bifurcations[0].load / euler - 1.0).abs() < 1e-6, "{} vs {euler}", r.bifurcations[0].load);
    assert!(r.points.iter().all(|p| p.stable == (p.load < euler)));
    let csv = String::from_utf8(continuation::branch_csv(&r).unwrap()).unwrap();
    assert!(csv.starts_with("load,dz,tip_x,tip_y,tip_z,tip_rotation_angle,linear_dz,stable\n"));
    assert_eq!(csv.lines().count(), r.points.len() + 1);
}

#[test]
fn continuation_target_needs_the_load_dimension() {
    let c = case(&format!(
        "{STRAIGHT}[elasticity]\nbending_stiffness = \"4 pN um^2\"\n[load]\nkind = \"end-force\"\n\
         force = \"0.3 pN\"\nline_of_action = \"tip\"\n"
    ));
    let e = continuation::parse_target(&c, "5 um/s").unwrap_err().to_string();
    assert!(e.contains("--to") && e.contains("load.force") && e.contains("force"), "{e}");
    assert!(continuation::parse_target(&c, "0 pN").is_err());
    assert_eq!(continuation::parse_target(&c, "2 pN").unwrap(), 2e-12);
}

/// A dead force through a lab point and an end couple, in both theories: through the tip's own
/// rest position the point is the tip load; an axial couple extends a helix with C != A (the
/// twist-extension coupling, which vanishes for C = A).
#[test]
fn line_of_action_point_and_end_couple() {
    let base = |loa: &str, moment: &str, theory: &str| {
        format!(
            "{COIL}[elasticity]\nbending_stiffness = \"3.2e-24 N m^2\"\ntwist_stiffness = \"2.4e-24 N m^2\"\n\
             theory = \"{theory}\"\n[load]\nkind = \"end-force\"\nforce = \"0.001 pN\"\nline_of_action = {loa}\n{moment}"
        )
    };
    // The rest tip of the coil: (R cos 2 pi n, R sin 2 pi n, n P) with n = 11.5.
    let tip = "[\"-0.6 um\", \"0 um\", \"5.75 um\"]";
    for theory in ["linear", "nonlinear"] {
        let at_tip = run::solve(&case(&base("\"tip\"", "", theory))).unwrap().report;
        let through = run::solve(&case(&base(tip, "", theory))).unwrap().report;
        let rel = (through.extension.dz / at_tip.extension.dz - 1.0).abs();
        // Linear: identical arms; nonlinear: the arm grows with the tip's motion (second order).
        assert!(rel < if theory == "linear" { 1e-9 } else { 5e-2 }, "{theory}: {rel}");
        let couple = run::solve(&case(&base(
            "\"tip\"",
            "moment = [\"0 pN um\", \"0 pN um\", \"1e-6 pN um\"]",
            theory,
        )))
        .unwrap()
        .report;
        assert!(couple.extension.dz != at_tip.extension.dz, "{theory}: the couple changed nothing");
    }
}

#[test]
fn refusals_name_the_keys() {
    let coil_nl = |load: &str, hydro: &str| {
        format!(
            "{COIL}[elasticity]\nbending_stiffness = \"3.2e-24 N m^2\"\ntheory = \"nonlinear\"\n[fluid]\n\
             viscosity = \"1 mPa s\"\n[load]\n{load}\n{hydro}"
        )
    };
    let e = error(&coil_nl(
        "kind = \"axial-flow\"\nspeed = \"1 um/s\"",
        "[hydrodynamics]\nmodel = \"keller-rubinow\"\n",
    ));
    assert!(e.contains("hydrodynamics.model") && e.contains("elasticity.theory"), "{e}");
    let e =
        error(&coil_nl("kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = [\"0 um\", \"1 um\"]", ""));
    assert!(e.contains("load.line_of_action") && e.contains("three"), "{e}");
    let e = error(&coil_nl(
        "kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"tip\"\nmoment = [\"1 pN\", \"0 pN\", \"0 pN\"]",
        "",
    ));
    assert!(e.contains("load.moment") && e.contains("torque"), "{e}");
    let e = error(&coil_nl("kind = \"weight\"\nforce_per_length = \"1 pN/um\"\nmoment = [0, 0, 0]", ""));
    assert!(e.contains("load.moment"), "{e}");
    let e = error(&format!(
        "{COIL}[elasticity]\nbending_stiffness = \"1 pN um^2\"\ntheory = \"exact\"\n[load]\nkind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"tip\"\n"
    ));
    assert!(e.contains("elasticity.theory") && e.contains("\"nonlinear\""), "{e}");
    let ring = "[filament]\nshape = \"ring\"\nradius = \"1 um\"\nfilament_radius = \"0.01 um\"\n[elasticity]\n\
                bending_stiffness = \"1 pN um^2\"\ntheory = \"nonlinear\"\n[load]\nkind = \"end-force\"\n\
                force = \"1 pN\"\nline_of_action = \"tip\"\n";
    let e = error(ring);
    assert!(e.contains("filament.shape") && e.contains("straight"), "{e}");
    let c = case(&coil_nl("kind = \"end-force\"\nforce = \"1 pN\"\nline_of_action = \"tip\"", ""));
    let e = run::stiffness(&c, flexhelix::inverse::Observation::Extension(1e-6)).unwrap_err().to_string();
    assert!(e.contains("elasticity.theory"), "{e}");
}
