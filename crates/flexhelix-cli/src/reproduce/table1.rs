//! Table I: dz_SBT / dz_RFT, both lambda readings, and its convergence in N.

use super::*;

/// One entry of Table I: dz_SBT / dz_RFT.
#[derive(Debug, Clone, Serialize)]
pub struct Table1Entry {
    pub flow: &'static str,
    pub coil: &'static str,
    pub rft_lambda: &'static str,
    pub printed: f64,
    pub dz_rft: f64,
    pub dz_sbt: Option<f64>,
    pub ratio: Option<f64>,
    pub segments: Option<usize>,
    pub collocation: Option<String>,
}

/// The problem of one Table I entry (speed 10 um/s, or 100 Hz; the ratio does not depend on either).
pub fn table1_problem(flow: &str, coil: &str, lambda: RftLambda) -> anyhow::Result<Problem> {
    let spec = if coil == "open" { NORMAL } else { CLOSE };
    let load = if flow == "axial" {
        LoadCase::AxialFlow { speed: 10e-6 }
    } else {
        LoadCase::Rotation { angular_velocity: BERG_OMEGA }
    };
    hydro_problem(spec, load, lambda)
}

/// Table I entry from the RFT solve and, when given, slender-body forces for the same problem.
pub fn table1_entry(
    flow: &'static str,
    coil: &'static str,
    printed: f64,
    lambda: RftLambda,
    sbt: Option<&SbtForces>,
) -> anyhow::Result<Table1Entry> {
    let p = table1_problem(flow, coil, lambda)?;
    let dz_rft = p.solve()?.extension.dz;
    let dz_sbt = sbt.map(|f| f.dz(&p)).transpose()?;
    Ok(Table1Entry {
        flow,
        coil,
        rft_lambda: lambda.name(),
        printed,
        dz_rft,
        dz_sbt,
        ratio: dz_sbt.map(|d| d / dz_rft),
        segments: sbt.map(|f| f.segments),
        collocation: sbt.map(|f| f.collocation.clone()),
    })
}

/// Slender-body results for the problems that need them, keyed by (flow, coil); empty when
/// slender-body theory is not available in this build.
#[derive(Debug, Clone, Default)]
pub struct SbtInputs {
    pub axial_open: Option<SbtForces>,
    pub axial_close: Option<SbtForces>,
    pub rotational_open: Option<SbtForces>,
    pub rotational_close: Option<SbtForces>,
}

impl SbtInputs {
    pub fn get(&self, flow: &str, coil: &str) -> Option<&SbtForces> {
        match (flow, coil) {
            ("axial", "open") => self.axial_open.as_ref(),
            ("axial", "close") => self.axial_close.as_ref(),
            ("rotational", "open") => self.rotational_open.as_ref(),
            _ => self.rotational_close.as_ref(),
        }
    }
}

/// Slender-body force densities for the four Table I problems (the normal helix and the close coil,
/// each in axial flow at 10 um/s and rotating at 100 Hz), with one factorisation per helix. The
/// discretisation is that of `model = "sbt"` ([`Problem::sbt_force_density`]): tangent segments,
/// N chosen inside the stable range unless `segments` (open, close) gives it.
pub fn sbt_inputs(
    segments: [Option<usize>; 2],
    collocation: Collocation,
    tick: &dyn Fn(),
) -> anyhow::Result<SbtInputs> {
    let mut out = SbtInputs::default();
    for (coil, segments) in ["open", "close"].into_iter().zip(segments) {
        let axial = table1_problem("axial", coil, RftLambda::Turn)?;
        let rot = table1_problem("rotational", coil, RftLambda::Turn)?;
        let h = axial.helix;
        let shape = Shape::Helix { helix: h, discretisation: CurveDiscretisation::Tangent };
        let mut builder = SbtProblem::builder(shape, h.filament_radius(), VISCOSITY).collocation(collocation);
        if let Some(n) = segments {
            builder = builder.segments(n);
        }
        let problem = builder.build().with_context(|| format!("slender-body problem, {coil} coil"))?;
        let n = problem.segments();
        let solver = SbtSolver::new(&problem).with_context(|| format!("slender-body solver, {coil} coil"))?;
        tick();
        let name = collocation.describe();
        // Filament velocity relative to the fluid at infinity (the convention of Problem).
        let forces = |u: Vec3, omega: Vec3| -> anyhow::Result<SbtForces> {
            let sol = solver.solve_rigid(u, omega)?;
            Ok(SbtForces {
                density: Distributed::piecewise(Basis::Lab, sol.force_density().to_vec()),
                segments: n,
                collocation: name.clone(),
            })
        };
        let LoadCase::AxialFlow { speed } = axial.load else { anyhow::bail!("internal error: axial load") };
        let LoadCase::Rotation { angular_velocity } = rot.load else {
            anyhow::bail!("internal error: rotation")
        };
        let a = forces([0.0, 0.0, -speed], ZERO)?;
        let r = forces(ZERO, [0.0, 0.0, angular_velocity])?;
        if coil == "open" {
            out.axial_open = Some(a);
            out.rotational_open = Some(r);
        } else {
            out.axial_close = Some(a);
            out.rotational_close = Some(r);
        }
        tick();
    }
    Ok(out)
}

/// Segment counts (open, close) of the Table I convergence study: h/a from about 7.9 to 2.8 on the
/// open coil and 9.7 to 3.1 on the close coil, inside the stable range h >= 2.5 a.
pub const CONVERGENCE_SEGMENTS: [(usize, usize); 4] = [(140, 450), (200, 700), (277, 1093), (400, 1400)];

/// One row of the Table I convergence study.
#[derive(Debug, Clone, Serialize)]
pub struct ConvergenceRow {
    pub collocation: String,
    pub rft_lambda: &'static str,
    pub segments: Segments,
    /// h/a of the (open, close) discretisations.
    pub h_over_a: [f64; 2],
    pub open: Pair,
    pub close: Pair,
}

/// The four Table I ratios for each of [`CONVERGENCE_SEGMENTS`], both lambda readings and both
/// collocation rules (point; averaged over 8 points).
pub fn table1_convergence(tick: &dyn Fn()) -> anyhow::Result<Vec<ConvergenceRow>> {
    let mut rows = Vec::new();
    for collocation in [Collocation::Point, Collocation::Averaged { points: Collocation::AVERAGED_POINTS }] {
        for (n_open, n_close) in CONVERGENCE_SEGMENTS {
            let sbt = sbt_inputs([Some(n_open), Some(n_close)], collocation, tick)?;
            let h_over_a = [NORMAL, CLOSE].map(|spec| {
                let h = spec.helix().map(|h| h.length()).unwrap_or(f64::NAN);
                h / spec.filament_radius
            });
            for lambda in [RftLambda::Turn, RftLambda::Radian] {
                let ratio = |flow: &'static str, coil: &'static str| -> anyhow::Result<Option<f64>> {
                    Ok(table1_entry(flow, coil, 0.0, lambda, sbt.get(flow, coil))?.ratio)
                };
                rows.push(ConvergenceRow {
                    collocation: collocation.describe(),
                    rft_lambda: lambda.name(),
                    segments: Segments { open: Some(n_open), close: Some(n_close) },
                    h_over_a: [h_over_a[0] / n_open as f64, h_over_a[1] / n_close as f64],
                    open: Pair { axial: ratio("axial", "open")?, rotational: ratio("rotational", "open")? },
                    close: Pair {
                        axial: ratio("axial", "close")?,
                        rotational: ratio("rotational", "close")?,
                    },
                });
            }
        }
    }
    Ok(rows)
}

/// Markdown section of the convergence study, with the printed values for reference.
pub fn convergence_md(rows: &[ConvergenceRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "\n## Table I against the number of segments\n");
    let _ = writeln!(
        s,
        "dz_SBT/dz_RFT for the segment counts N (open, close) inside the stable range h >= 2.5a, both \
         readings of lambda and both collocation rules (`table1_convergence.csv`). Printed: open axial \
         0.7869, open rotational 0.9917, close axial 0.2362, close rotational 0.3742.\n"
    );
    let _ = writeln!(
        s,
        "| collocation | lambda | N open | h/a open | N close | h/a close | open axial | open rot. | close axial | close rot. |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let f = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.4}"));
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} | {} | {:.1} | {} | {} | {} | {} |",
            r.collocation,
            r.rft_lambda,
            r.segments.open.unwrap_or(0),
            r.h_over_a[0],
            r.segments.close.unwrap_or(0),
            r.h_over_a[1],
            f(r.open.axial),
            f(r.open.rotational),
            f(r.close.axial),
            f(r.close.rotational)
        );
    }
    // Which discretisation fits the printed values best, and how far the finest one sits from them.
    let printed = [0.7869, 0.9917, 0.2362, 0.3742];
    let diffs = |r: &ConvergenceRow| -> Option<[f64; 4]> {
        let v = [r.open.axial?, r.open.rotational?, r.close.axial?, r.close.rotational?];
        Some([0, 1, 2, 3].map(|i| (v[i] - printed[i]) / printed[i]))
    };
    let worst = |d: &[f64; 4]| d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let best =
        rows.iter().filter_map(|r| diffs(r).map(|d| (r, worst(&d)))).min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((r, w)) = best {
        let _ = writeln!(
            s,
            "\nBest fit to the printed values: {} collocation, lambda = {}, N = ({}, {}), largest \
             relative difference {:.1} %.",
            r.collocation,
            r.rft_lambda,
            r.segments.open.unwrap_or(0),
            r.segments.close.unwrap_or(0),
            100.0 * w
        );
    }
    for r in rows.iter().filter(|r| r.segments.open == Some(CONVERGENCE_SEGMENTS[3].0)) {
        if let Some(d) = diffs(r) {
            let _ = writeln!(
                s,
                "At the finest N, {} collocation, lambda = {}: ours minus printed is {:+.1} %, {:+.1} %, \
                 {:+.1} %, {:+.1} % (open axial, open rotational, close axial, close rotational).",
                r.collocation,
                r.rft_lambda,
                100.0 * d[0],
                100.0 * d[1],
                100.0 * d[2],
                100.0 * d[3]
            );
        }
    }
    let _ = writeln!(
        s,
        "\nOne-point collocation is discretisation-sensitive near the stability limit: the ratios move \
         by a few tenths of a per cent with N rather than converging monotonically. The printed values \
         are consistent with the turn reading; the radian reading cannot produce them at any N."
    );
    s
}

/// Target accuracy of the converged Table I column (the automatic Keller-Rubinow resolution;
/// tolerance 1e-8 moves the ratios by less than the cap model's spread, docs/sbt.md).
pub const CONVERGED_TOLERANCE: f64 = 1e-6;

/// The end treatments of the converged column: caps of 5a (the default), 10a, 20a, and the
/// prolate spheroid (cap lengths in filament radii; None for the spheroid).
pub const CONVERGED_ENDS: [Option<f64>; 4] = [Some(5.0), Some(10.0), Some(20.0), None];

/// One end treatment of the converged Table I: dz_KR / dz_RFT (lambda = turn) of the four
/// entries, Keller-Rubinow force and rotlet densities loading the linear rod
/// (`model = "keller-rubinow"` of `flexhelix solve`).
#[derive(Debug, Clone, Serialize)]
pub struct ConvergedRow {
    /// "cap 5a", ..., "spheroid".
    pub ends: String,
    pub open: Pair,
    pub close: Pair,
    /// Interior panels x nodes per panel (open, close).
    pub resolution: [String; 2],
}

/// The converged Table I column, one row per [`CONVERGED_ENDS`].
pub fn table1_converged(tick: &dyn Fn()) -> anyhow::Result<Vec<ConvergedRow>> {
    let mut rows = Vec::new();
    for cap in CONVERGED_ENDS {
        let ratio = |flow: &'static str, coil: &'static str| -> anyhow::Result<(f64, String)> {
            let rft = table1_problem(flow, coil, RftLambda::Turn)?;
            let a = rft.helix.filament_radius();
            let ends = Some(cap.map_or(Ends::Spheroid, |c| Ends::Cap { length: c * a }));
            let kr = Problem {
                model: Model::KellerRubinow {
                    ends,
                    tolerance: CONVERGED_TOLERANCE,
                    panels: None,
                    order: None,
                },
                ..rft
            };
            let sol = kr.solve().with_context(|| format!("Keller-Rubinow, {flow} {coil}"))?;
            tick();
            let res = match sol.resolution {
                Resolution::Panels { panels, order } => format!("{panels}x{order}"),
                r => anyhow::bail!("internal error: Keller-Rubinow resolution {r:?}"),
            };
            Ok((sol.extension.dz / rft.solve()?.extension.dz, res))
        };
        let (oa, ro) = ratio("axial", "open")?;
        let (or, _) = ratio("rotational", "open")?;
        let (ca, rc) = ratio("axial", "close")?;
        let (cr, _) = ratio("rotational", "close")?;
        rows.push(ConvergedRow {
            ends: cap.map_or("spheroid".to_string(), |c| format!("cap {c}a")),
            open: Pair { axial: Some(oa), rotational: Some(or) },
            close: Pair { axial: Some(ca), rotational: Some(cr) },
            resolution: [ro, rc],
        });
    }
    Ok(rows)
}

/// Markdown section of the converged Table I beside the printed values and the paper's method
/// (`table`: the Table I entries of this run), with their distances from the converged
/// default-cap values in per cent.
pub fn converged_md(rows: &[ConvergedRow], table: &[Table1Entry]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "\n## Table I, converged (Keller-Rubinow slender-body theory)\n");
    let _ = writeln!(
        s,
        "dz_KR/dz_RFT (lambda = turn): Keller-Rubinow/Johnson slender-body theory on spectral panels, \
         automatic resolution for tolerance {CONVERGED_TOLERANCE:e}, force and rotlet densities loading \
         the linear rod (`model = \"keller-rubinow\"`), for the end treatments caps of 5a (default), 10a, \
         20a and a prolate spheroid (`table1_converged.csv`; docs/sbt.md for the method and why caps \
         converge only to a spread of ~2e-4).\n"
    );
    let entries: [(&str, &str, &str); 4] = [
        ("open, axial", "axial", "open"),
        ("open, rotational", "rotational", "open"),
        ("close, axial", "axial", "close"),
        ("close, rotational", "rotational", "close"),
    ];
    let pick = |r: &ConvergedRow, flow: &str, coil: &str| -> Option<f64> {
        let p = if coil == "open" { &r.open } else { &r.close };
        if flow == "axial" { p.axial } else { p.rotational }
    };
    let entry = |flow: &str, coil: &str| {
        table.iter().find(|e| e.rft_lambda == "turn" && e.flow == flow && e.coil == coil)
    };
    let f = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.4}"));
    let pct = |x: Option<f64>, reference: Option<f64>| match (x, reference) {
        (Some(x), Some(r)) => format!("{:+.2} %", 100.0 * (x / r - 1.0)),
        _ => "—".to_string(),
    };
    let mut header = "| ratio | printed | paper's method (sbt) |".to_string();
    for r in rows {
        let _ = write!(header, " KR {} |", r.ends);
    }
    let _ = writeln!(s, "{header} printed vs KR cap 5a | paper's method vs KR cap 5a | cap spread |");
    let _ = writeln!(s, "|{}", " --- |".repeat(6 + rows.len()));
    for (name, flow, coil) in entries {
        let e = entry(flow, coil);
        let printed = e.map(|e| e.printed);
        let sbt = e.and_then(|e| e.ratio);
        let kr: Vec<Option<f64>> = rows.iter().map(|r| pick(r, flow, coil)).collect();
        let base = kr.first().copied().flatten();
        let caps: Vec<f64> =
            rows.iter().filter(|r| r.ends != "spheroid").filter_map(|r| pick(r, flow, coil)).collect();
        let spread = match (caps.iter().copied().reduce(f64::min), caps.iter().copied().reduce(f64::max)) {
            (Some(lo), Some(hi)) => format!("{:.2} %", 100.0 * (hi - lo) / lo),
            _ => "—".to_string(),
        };
        let mut line = format!("| {name} | {} | {} |", f(printed), f(sbt));
        for v in &kr {
            let _ = write!(line, " {} |", f(*v));
        }
        let _ = writeln!(s, "{line} {} | {} | {spread} |", pct(printed, base), pct(sbt, base));
    }
    let resolution: Vec<String> = rows
        .iter()
        .map(|r| format!("{}: {} (open), {} (close)", r.ends, r.resolution[0], r.resolution[1]))
        .collect();
    let _ = writeln!(
        s,
        "\nPercentages are relative to the converged default (caps of 5a). The cap spread is the largest \
         relative difference between caps of 5a, 10a and 20a; the spheroid is a thinner body (its radius \
         tapers over the whole length), not a refinement. Resolution (interior panels x nodes): {}.",
        resolution.join("; ")
    );
    s
}
