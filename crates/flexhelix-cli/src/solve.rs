//! `flexhelix solve`: the human summary and the `--profile` CSV of a solved case.

use crate::output::{si, sig, vec};
use flexhelix::{LineOfAction, Problem, Solution};
use flexhelix_case::report::SolveReport;
use flexhelix_case::{Case, FieldKind, Load};
use std::fmt::Write as _;

/// Human-readable summary.
pub fn summary(case: &Case, p: &Problem, r: &SolveReport) -> String {
    let h = &p.helix;
    let mut s = String::new();
    let hand = if h.pitch() > 0.0 { "right-handed" } else { "left-handed" };
    let _ = writeln!(
        s,
        "helix      R = {}, P = {} ({hand}), L = {} ({} turns), a = {}",
        si(h.radius(), "m"),
        si(h.pitch(), "m"),
        si(h.length(), "m"),
        sig(h.turns()),
        si(h.filament_radius(), "m")
    );
    let _ = writeln!(
        s,
        "           alpha = {} ({} deg), kappa0 = {}, tau0 = {}",
        si(h.pitch_angle(), "rad"),
        sig(h.pitch_angle().to_degrees()),
        si(h.curvature(), "1/m"),
        si(h.torsion(), "1/m")
    );
    let _ = writeln!(
        s,
        "rod        A = {}, C = {}",
        si(p.rod.bending_stiffness(), "N m^2"),
        si(p.rod.twist_stiffness(), "N m^2")
    );
    let _ = writeln!(s, "load       {}", describe(&case.load));
    if case.load.is_hydrodynamic() {
        match (r.segments, &r.collocation, &r.keller_rubinow) {
            (Some(n), Some(c), _) => {
                let _ = writeln!(
                    s,
                    "model      sbt, {n} segments, {c} collocation (f uses RFT rft_lambda = {})",
                    r.rft_lambda
                );
            }
            (_, _, Some(k)) => {
                let ends = match k.cap_length {
                    Some(l) => format!("caps of {}", si(l, "m")),
                    None => "spheroidal ends".into(),
                };
                let _ = writeln!(
                    s,
                    "model      keller-rubinow, {} panels x {} nodes, {ends}, tolerance {} (f uses RFT rft_lambda = {})",
                    k.panels,
                    k.order,
                    sig(k.tolerance),
                    r.rft_lambda
                );
            }
            _ => {
                let _ = writeln!(s, "model      {} (rft_lambda = {})", r.model, r.rft_lambda);
            }
        }
    }
    let _ = writeln!(
        s,
        "extension  dz(L) = {}   dz/L = {}   f = {}",
        si(r.extension.dz, "m"),
        sig(r.extension.dz_over_length),
        sig(r.extension.f)
    );
    let _ = writeln!(
        s,
        "           small parameter = {} ({}: the scale of dz/L; linear theory needs it << 1)",
        sig(r.small_parameter),
        small_parameter_definition(&case.load)
    );
    if case.load.is_hydrodynamic() {
        let _ = writeln!(s, "fluid on filament: force {}", vec(r.hydrodynamic_force, "N"));
        let _ =
            writeln!(s, "                   torque about the origin {}", vec(r.hydrodynamic_torque, "N m"));
    }
    for w in &r.warnings {
        let _ = writeln!(s, "WARNING: {w}");
    }
    s
}

/// The `--profile` CSV: s and, in lab components, K, N, F, M, theta, dr (plus K in frame components).
/// With slender-body loads the rows are the segment midpoints (K per segment) and the two ends.
pub fn profile_csv(sol: &Solution, samples: usize) -> anyhow::Result<Vec<u8>> {
    let h = sol.rod.rest();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["s_m".to_string()];
    for (name, unit, axes) in [
        ("K", "N_per_m", ["x", "y", "z"]),
        ("K", "N_per_m", ["n", "b", "t"]),
        ("N", "N", ["x", "y", "z"]),
        ("F", "N", ["x", "y", "z"]),
        ("M", "N_m", ["x", "y", "z"]),
        ("theta", "rad", ["x", "y", "z"]),
        ("dr", "m", ["x", "y", "z"]),
    ] {
        header.extend(axes.iter().map(|a| format!("{name}{a}_{unit}")));
    }
    w.write_record(&header)?;
    let l = h.length();
    let points: Vec<f64> = match sol.resolution.segments() {
        Some(n) => {
            std::iter::once(0.0).chain((0..n).map(|k| l * (k as f64 + 0.5) / n as f64)).chain([l]).collect()
        }
        None => (0..=samples).map(|i| l * i as f64 / samples as f64).collect(),
    };
    for s in points {
        let st = sol.rod.state(s);
        let k = sol.loading.force_density_lab(h, s);
        let kf = st.frame.to_frame(k);
        let n = sol.loading.torque_density_lab(h, s);
        let mut row = vec![s];
        for v in [k, kf, n, st.force, st.moment, st.rotation, st.displacement] {
            row.extend(v);
        }
        w.write_record(row.iter().map(|x| format!("{x:e}")))?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The small parameter of a load, the scale of dz/L (`Problem::extension_scale`): e.g.
/// `zeta_par omega R^3 L / A` for rotation.
pub fn small_parameter_definition(load: &Load) -> &'static str {
    match load {
        Load::AxialFlow { .. } => "zeta_par v R^2 L / A",
        Load::Rotation { .. } => "zeta_par omega R^3 L / A",
        Load::Weight { .. } => "w R^2 L / A",
        Load::Field { .. } => "chi_a E^2 R^2 / A",
        Load::EndForce { .. } => "F R^2 / A",
    }
}

/// One line with the load and its units.
pub fn describe(load: &Load) -> String {
    match *load {
        Load::AxialFlow { speed } => {
            format!("axial flow: fluid at {} along +z past the clamped filament", si(speed, "m/s"))
        }
        Load::Rotation { angular_velocity } => format!(
            "rotation about +z at {} ({}), fluid at rest",
            si(angular_velocity, "rad/s"),
            si(angular_velocity / (2.0 * std::f64::consts::PI), "Hz")
        ),
        Load::Weight { force_per_length, direction } => {
            format!("uniform force per length {} along {}", si(force_per_length, "N/m"), vec(direction, ""))
        }
        Load::Field { field, susceptibility_anisotropy, kind, direction } => {
            let (fu, cu) = match kind {
                FieldKind::Electric => ("V/m", "C m/V"),
                FieldKind::Magnetic => ("T", "A m/T"),
            };
            format!(
                "field {} along {}, chi_a = {}",
                si(field, fu),
                vec(direction, ""),
                si(susceptibility_anisotropy, cu)
            )
        }
        Load::EndForce { force, line_of_action, direction } => format!(
            "end force {} along {}, line of action {}",
            si(force, "N"),
            vec(direction, ""),
            match line_of_action {
                LineOfAction::Axis => "the helix axis (Eq. 23)",
                LineOfAction::Tip => "through the tip, no end moment (Eq. 24)",
            }
        ),
    }
}
