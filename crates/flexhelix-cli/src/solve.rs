//! `flexhelix solve`: the human summary and the `--profile` CSV of a solved case.

use crate::output::{si, sig, vec};
use flexhelix::{LineOfAction, Solution};
use flexhelix_case::report::SolveReport;
use flexhelix_case::{Case, FieldKind, Load};
use std::fmt::Write as _;

/// Human-readable summary.
pub fn summary(case: &Case, r: &SolveReport) -> String {
    let h = &r.filament;
    let mut s = String::new();
    if h.shape == "straight" {
        let _ = writeln!(
            s,
            "rod        straight, L = {}, a = {}",
            si(h.contour_length, "m"),
            si(h.filament_radius, "m")
        );
    } else {
        let hand = if h.pitch > 0.0 { "right-handed" } else { "left-handed" };
        let _ = writeln!(
            s,
            "helix      R = {}, P = {} ({hand}), L = {} ({} turns), a = {}",
            si(h.radius, "m"),
            si(h.pitch, "m"),
            si(h.contour_length, "m"),
            sig(h.turns),
            si(h.filament_radius, "m")
        );
        let _ = writeln!(
            s,
            "           alpha = {} ({} deg), kappa0 = {}, tau0 = {}",
            si(h.pitch_angle, "rad"),
            sig(h.pitch_angle.to_degrees()),
            si(h.curvature, "1/m"),
            si(h.torsion, "1/m")
        );
    }
    let _ = writeln!(
        s,
        "rod        A = {}, C = {}, {} theory",
        si(case.elasticity.bending_stiffness, "N m^2"),
        si(case.elasticity.twist_stiffness, "N m^2"),
        r.theory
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
    let _ = writeln!(
        s,
        "tip        r(L) = {}, rotated by {}",
        vec(r.tip.position, "m"),
        si(r.tip.rotation_angle, "rad")
    );
    if let (Some(l), Some(m), Some(k)) = (&r.linear, r.max_strain, &r.solver) {
        let _ = writeln!(
            s,
            "linear     dz(L) = {}   f = {} (linear theory, for comparison)",
            si(l.dz, "m"),
            sig(l.f)
        );
        let _ = writeln!(
            s,
            "solver     {} Newton iterations, {} continuation steps, residual {}; max surface strain {}",
            k.newton_iterations,
            k.continuation_steps,
            sig(k.residual),
            sig(m)
        );
    }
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

/// The `--profile` CSV: s and, in lab components, K, N, F, M, theta, dr (plus K in frame
/// components), the deformed centreline r and the rest one r0. With slender-body loads the rows
/// are the segment midpoints (K per segment) and the two ends. For the nonlinear theory theta is
/// the rotation vector of the rest frame to the deformed one and K, N act on the deformed shape.
pub fn profile_csv(sol: &Solution, samples: usize) -> anyhow::Result<Vec<u8>> {
    flexhelix_case::profile::profile_csv(sol, samples).map_err(|e| anyhow::anyhow!("csv: {e}"))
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
        Load::EndForce { force, line_of_action, direction, moment } => {
            format!(
                "end force {} along {}, line of action {}",
                si(force, "N"),
                vec(direction, ""),
                match line_of_action {
                    LineOfAction::Axis => "the helix axis (Eq. 23)".into(),
                    LineOfAction::Tip => "through the tip, no end moment (Eq. 24)".into(),
                    LineOfAction::Point(p) => format!("through the point {}", vec(p, "m")),
                }
            ) + &if moment == [0.0; 3] {
                String::new()
            } else {
                format!(", end couple {}", vec(moment, "N m"))
            }
        }
    }
}

/// `solve --plot`: the rest and deformed centrelines side on (x-z) and end on (x-y), equal axis
/// scales, in um; written as SVG or PNG by the file's extension.
pub fn shape_figure(sol: &Solution) -> crate::plot::Figure {
    use crate::plot::{Axis, Chart, Figure, LegendPosition, LineStyle, PALETTE, Series};
    const POINTS: usize = 800;
    let l = sol.rod.length();
    let (mut rest, mut deformed) = (Vec::new(), Vec::new());
    for k in 0..=POINTS {
        let s = l * k as f64 / POINTS as f64;
        let r0 = sol.rod.rest_position(s);
        let r = flexhelix::numerics::vec3::add(r0, sol.rod.state(s).displacement);
        rest.push(r0.map(|v| v * 1e6));
        deformed.push(r.map(|v| v * 1e6));
    }
    let panel = |i: usize, j: usize, xl: &str, yl: &str, caption: &str| {
        let pick = |v: &[[f64; 3]]| v.iter().map(|p| (p[i], p[j])).collect::<Vec<_>>();
        let mut c = Chart::new(
            Axis::linear(xl),
            Axis::linear(yl),
            vec![
                Series::line("rest", pick(&rest), LineStyle::Dashed, PALETTE[1]),
                Series::line("deformed", pick(&deformed), LineStyle::Solid, PALETTE[0]),
            ],
        );
        c.equal_aspect = true;
        c.legend = LegendPosition::UpperRight;
        c.caption = caption.into();
        c
    };
    Figure {
        panels: vec![
            panel(0, 2, "x (um)", "z (um)", "side view"),
            panel(0, 1, "x (um)", "y (um)", "end-on view, along the axis"),
        ],
        columns: 2,
        size: (8.0, 4.5),
    }
}

/// Writes [`shape_figure`] to `path` (.svg or .png).
pub fn write_shape_plot(sol: &Solution, path: &std::path::Path) -> anyhow::Result<()> {
    use crate::output::{UserError, write_atomic};
    let fig = shape_figure(sol);
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("svg") => write_atomic(path, crate::plot::svg(&fig)?.as_bytes()),
        Some("png") => {
            let (w, h, px) = crate::plot::rgb_pixels(&fig)?;
            write_atomic(path, &crate::plot::png_bytes(w, h, &px)?)
        }
        _ => Err(UserError(format!("--plot {}: give a file ending in .png or .svg", path.display())).into()),
    }
}
