//! `flexhelix reproduce`: the paper's figures, Table I and the numbers of Secs. III C-D, recomputed,
//! with the printed values beside ours.
//!
//! Everything that needs slender-body theory goes through [`SbtForces`]: the slender-body force
//! densities on the rigid helix for one problem. Given them, the extension follows from the same rod
//! solver ([`Problem::solve_with`]). Without them the SBT fields stay empty (CSV) or null (JSON).

mod equations;
mod figures;
mod paper;
mod report;
mod stiffness;
mod summary;
mod table1;

pub use equations::*;
pub use figures::*;
pub use paper::*;
pub use report::*;
pub use stiffness::*;
pub use summary::*;
pub use table1::*;

use crate::output::{prepare_dir, progress, sig, write_atomic};
use crate::plot::{self, Axis, Chart, LegendPosition, LineStyle, Marker, PALETTE, Scale, Series};
use anyhow::Context;
use flexhelix::closed_form;
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::sbt::{Collocation, SbtProblem, SbtSolver};
use flexhelix::numerics::vec3::{Vec3, ZERO, scale};
use flexhelix::{
    Basis, Distributed, Helix, LineOfAction, LinearRod, LoadCase, Model, Problem, Rft, RftLambda,
};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `flexhelix reproduce`.
#[derive(Debug, Clone)]
pub struct ReproduceArgs {
    /// Output directory (created if missing; must be empty unless `force`).
    pub out: PathBuf,
    /// Print summary.json on stdout instead of the human summary.
    pub json: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Write into a non-empty directory, replacing files of the same names.
    pub force: bool,
}

fn csv_bytes(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(&r)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

fn num(x: f64) -> String {
    format!("{x:e}")
}
fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

/// Run the reproduction into `args.out`.
pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    let summary = reproduce(args, Some(Collocation::Point))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        let st = &summary.stiffness;
        println!(
            "wrote report.md, errata.md, summary.json, table1.csv, table1_convergence.csv, stiffness.csv and fig3-fig8 (csv, svg, png) to {}",
            args.out.display()
        );
        println!(
            "Berg bound (RFT): A >= {} N m^2 (turn), {} N m^2 (radian); printed 1.0e-24",
            sig(st.berg_bound.rft),
            sig(st.berg_bound.rft_radian)
        );
        println!(
            "Hoshikawa-Kamiya slope implied by A_RFT = 1.4e-23 N m^2: {} s",
            sig(st.hoshikawa_kamiya.slope)
        );
        println!(
            "slender-body parts: {}",
            if summary.table1.open.axial.is_some() {
                "computed"
            } else {
                "not available in this build (null in summary.json)"
            }
        );
        println!("wall time {:.2} s", summary.wall_time_s);
    }
    Ok(())
}

/// The reproduction; with `sbt = None` the slender-body parts are left empty (CSV) and null (JSON).
/// Returns the summary it wrote.
pub fn reproduce(args: &ReproduceArgs, sbt: Option<Collocation>) -> anyhow::Result<Summary> {
    let start = Instant::now();
    let dir = &args.out;
    prepare_dir(dir, args.force)?;
    let grid = alpha_grid(FIG_POINTS);
    let total = (FigureF::ALL.len() * grid.len() + 6 + 4 + 4 + 2 * 2 * CONVERGENCE_SEGMENTS.len()) as u64;
    let pb = progress(args.quiet, total, "{msg:<28} [{bar:40}] {pos}/{len} {elapsed}");
    let tick = || pb.inc(1);
    let sbt = match sbt {
        Some(c) => {
            pb.set_message("slender-body solves");
            sbt_inputs([None, None], c, &tick)?
        }
        None => SbtInputs::default(),
    };
    let sbt = &sbt;
    let mut figures = std::collections::BTreeMap::new();
    let files = |name: &str| FigureFiles {
        csv: format!("{name}.csv"),
        svg: format!("{name}.svg"),
        png: format!("{name}.png"),
    };

    // Figs. 3, 4, 7, 8.
    let mut curves = Vec::new();
    let mut captions: Vec<(String, String)> = Vec::new();
    for fig in FigureF::ALL {
        pb.set_message(format!("{} ({} solves)", fig.name(), grid.len()));
        let curve = f_curve(fig, &grid, &tick)?;
        let bytes = csv_bytes(
            &["alpha", "exact", "leading"],
            curve.rows.iter().map(|r| r.iter().map(|v| num(*v)).collect()),
        )?;
        write_atomic(&dir.join(format!("{}.csv", fig.name())), &bytes)?;
        let chart = f_chart(&curve);
        plot::line_chart(
            &chart,
            &dir.join(format!("{}.svg", fig.name())),
            &dir.join(format!("{}.png", fig.name())),
        )?;
        captions.push((fig.name().to_string(), chart.caption.clone()));
        figures.insert(fig.name().to_string(), files(fig.name()));
        tick();
        curves.push(curve);
    }

    // Figs. 5 and 6.
    pb.set_message("fig5, fig6");
    for (name, problem, forces, title, unit) in [
        (
            "fig5",
            fig5_problem()?,
            sbt.rotational_open.as_ref(),
            "K vs s/L, normal helix (P = -2.4 um) rotating",
            "R eta omega",
        ),
        (
            "fig6",
            fig6_problem()?,
            sbt.axial_close.as_ref(),
            "K vs s/L, close coil (P = 0.5 um) in axial flow",
            "eta v",
        ),
    ] {
        let rows = force_rows(&problem, forces)?;
        let header = ["s_over_L", "sbt_k1", "sbt_k2", "sbt_k3", "rft_k1", "rft_k2", "rft_k3"];
        let bytes = csv_bytes(
            &header,
            rows.iter().map(|(x, s, r)| {
                let mut v = vec![num(*x)];
                v.extend((0..3).map(|c| opt(s.map(|k| k[c]))));
                v.extend(r.iter().map(|k| num(*k)));
                v
            }),
        )?;
        write_atomic(&dir.join(format!("{name}.csv")), &bytes)?;
        let chart = force_chart(name, title, unit, &rows);
        plot::line_chart(&chart, &dir.join(format!("{name}.svg")), &dir.join(format!("{name}.png")))?;
        captions.push((name.to_string(), chart.caption.clone()));
        figures.insert(name.to_string(), files(name));
        tick();
    }

    // Table I, both lambda readings.
    pb.set_message("Table I");
    let mut table = Vec::new();
    for lambda in [RftLambda::Turn, RftLambda::Radian] {
        for (flow, coil, p) in printed::TABLE1 {
            table.push(table1_entry(flow, coil, p, lambda, sbt.get(flow, coil))?);
        }
    }
    tick();
    let bytes = csv_bytes(
        &[
            "flow",
            "coil",
            "rft_lambda",
            "printed",
            "ours",
            "relative_difference",
            "dz_rft_m",
            "dz_sbt_m",
            "segments",
            "collocation",
        ],
        table.iter().map(|e| {
            vec![
                e.flow.into(),
                e.coil.into(),
                e.rft_lambda.into(),
                num(e.printed),
                opt(e.ratio),
                opt(e.ratio.map(|r| (r - e.printed) / e.printed)),
                num(e.dz_rft),
                opt(e.dz_sbt),
                e.segments.map_or(String::new(), |n| n.to_string()),
                e.collocation.clone().unwrap_or_default(),
            ]
        }),
    )?;
    write_atomic(&dir.join("table1.csv"), &bytes)?;

    // Table I against N, both readings, both collocations.
    pb.set_message("Table I convergence (slender-body solves)");
    let convergence = if sbt.axial_open.is_some() { table1_convergence(&tick)? } else { Vec::new() };
    let opt_u = |x: Option<usize>| x.map_or(String::new(), |n| n.to_string());
    let bytes = csv_bytes(
        &[
            "collocation",
            "rft_lambda",
            "segments_open",
            "h_over_a_open",
            "segments_close",
            "h_over_a_close",
            "open_axial",
            "open_rotational",
            "close_axial",
            "close_rotational",
        ],
        convergence.iter().map(|r| {
            vec![
                r.collocation.clone(),
                r.rft_lambda.into(),
                opt_u(r.segments.open),
                num(r.h_over_a[0]),
                opt_u(r.segments.close),
                num(r.h_over_a[1]),
                opt(r.open.axial),
                opt(r.open.rotational),
                opt(r.close.axial),
                opt(r.close.rotational),
            ]
        }),
    )?;
    write_atomic(&dir.join("table1_convergence.csv"), &bytes)?;

    // Stiffness.
    pb.set_message("stiffness");
    let st = stiffness(sbt)?;
    tick();
    let bytes = csv_bytes(
        &["quantity", "printed", "ours", "relative_difference", "note"],
        st.rows.iter().map(|r| {
            vec![
                r.quantity.clone(),
                opt(r.printed),
                opt(r.ours),
                opt(r.relative_difference()),
                r.note.clone(),
            ]
        }),
    )?;
    write_atomic(&dir.join("stiffness.csv"), &bytes)?;

    pb.set_message("equations, report");
    let eqs = equations()?;
    tick();

    let turn = |flow: &str, coil: &str| {
        table
            .iter()
            .find(|e| e.rft_lambda == "turn" && e.flow == flow && e.coil == coil)
            .and_then(|e| e.ratio)
    };
    let seg = |flow: &str, coil: &str| {
        table
            .iter()
            .find(|e| e.rft_lambda == "turn" && e.flow == flow && e.coil == coil)
            .and_then(|e| e.segments)
    };
    let collocation = table.iter().find_map(|e| e.collocation.clone());
    let wall = start.elapsed().as_secs_f64();
    let summary = Summary {
        table1: Table1Summary {
            open: Pair { axial: turn("axial", "open"), rotational: turn("rotational", "open") },
            close: Pair { axial: turn("axial", "close"), rotational: turn("rotational", "close") },
            segments: Segments { open: seg("axial", "open"), close: seg("axial", "close") },
            rft_lambda: "turn",
            collocation,
        },
        stiffness: StiffnessSummary {
            berg_bound: BergSummary {
                rft: st.berg_rft_turn,
                sbt: st.berg_sbt,
                rft_radian: st.berg_rft_radian,
            },
            hoshikawa_kamiya: HkSummary {
                slope: st.hk_slope_turn,
                rft: st.hk_rft,
                sbt: st.hk_sbt,
                slope_radian: st.hk_slope_radian,
            },
            field_estimate: st.field_estimate,
            small_parameter: st.small_parameter,
        },
        table1_convergence: convergence,
        figures,
        wall_time_s: wall,
    };
    write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(&summary)?.as_bytes())?;
    captions.sort();
    write_atomic(&dir.join(ERRATA), errata_for_output().as_bytes())?;
    let mut report = report_md(&captions, &curves, &eqs, &table, &st, wall);
    report.push_str(&convergence_md(&summary.table1_convergence));
    write_atomic(&dir.join("report.md"), report.as_bytes())?;
    tick();
    pb.finish_and_clear();
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn grid_avoids_the_ends() {
        let g = alpha_grid(FIG_POINTS);
        assert_eq!(g.len(), FIG_POINTS);
        assert!(g[0] > 0.0 && *g.last().unwrap() < 0.5 * PI);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn solver_curves_match_the_closed_forms() {
        // The plotted curves come from the rod solver; flexhelix::closed_form is the independent check.
        let grid = alpha_grid(FIG_POINTS);
        for fig in FigureF::ALL {
            let mut worst: f64 = 0.0;
            for &a in &grid {
                let (ours, cf) = (fig.exact(a).unwrap(), fig.closed_form(a, FIG_L_OVER_R).unwrap());
                // Relative to the curve's own scale (f -> 0 like alpha^2 at small alpha).
                worst = worst.max((ours - cf).abs() / cf.abs().max(fig.leading(a).unwrap().abs()).max(1e-3));
            }
            assert!(worst < 1e-10, "{fig:?}: {worst:e}");
        }
    }

    #[test]
    fn berg_bound_sbt_part_and_printed_tolerances() {
        assert!((printed_tolerance(1.0e-24, 2) - 0.05).abs() < 1e-12);
        assert!((printed_tolerance(3.2e-24, 2) - 0.05 / 3.2).abs() < 1e-12);
        assert!((printed_tolerance(0.7869, 4) - 0.00005 / 0.7869).abs() < 1e-12);
        assert!((printed_tolerance(0.02, 1) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn own_sbt_forces_equal_the_problem_coupling() {
        // sbt_inputs factors once per helix; it must give exactly what model = "sbt" gives.
        let close = CLOSE.helix().unwrap();
        let shape = Shape::Helix { helix: close, discretisation: CurveDiscretisation::Tangent };
        let n_close =
            *flexhelix::hydro::sbt::stable_segment_range(&shape, close.filament_radius()).unwrap().start();
        let sbt = sbt_inputs([Some(120), Some(n_close)], Collocation::Point, &|| ()).unwrap();
        assert_eq!(sbt.axial_close.as_ref().unwrap().segments, n_close);
        for (flow, coil) in [("axial", "open"), ("rotational", "open")] {
            let p = table1_problem(flow, coil, RftLambda::Turn).unwrap();
            let model = Model::Sbt { segments: Some(120), collocation: Collocation::Point };
            let fd = model
                .force_density(&p.helix, VISCOSITY, RftLambda::Turn, p.load.rigid_motion().unwrap())
                .unwrap();
            let (k, n) = (fd.density, fd.resolution.segments().unwrap());
            let ours = sbt.get(flow, coil).unwrap();
            assert_eq!(n, ours.segments);
            for j in 0..n {
                let s = (j as f64 + 0.5) / n as f64 * p.helix.length();
                let (a, b) = (k.lab(&p.helix, s), ours.density.lab(&p.helix, s));
                for i in 0..3 {
                    assert!(
                        (a[i] - b[i]).abs() <= 1e-12 * flexhelix::numerics::vec3::norm(a),
                        "{flow} {coil} {j}"
                    );
                }
            }
            let sbt_model =
                Problem { model: Model::Sbt { segments: Some(120), collocation: Collocation::Point }, ..p };
            assert_relative_eq!(
                ours.dz(&p).unwrap(),
                sbt_model.solve().unwrap().extension.dz,
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn f_does_not_depend_on_filament_radius_or_magnitude() {
        let alpha = 0.5222;
        for fig in FigureF::ALL {
            let p = fig.problem(alpha).unwrap();
            let thick = Problem {
                helix: Helix::new(p.helix.radius(), p.helix.pitch(), p.helix.length(), 0.01e-6).unwrap(),
                ..p
            };
            assert_relative_eq!(
                thick.solve().unwrap().extension.f,
                fig.exact(alpha).unwrap(),
                max_relative = 1e-11
            );
        }
    }

    #[test]
    fn leading_order_is_the_large_l_limit() {
        // At L/R = 5000 the solver's f approaches the leading-order line to O(R/L).
        let alpha = 0.7;
        for fig in FigureF::ALL {
            let p = fig.problem(alpha).unwrap();
            let long = Problem {
                helix: Helix::new(
                    p.helix.radius(),
                    p.helix.pitch(),
                    5000.0 * p.helix.radius(),
                    p.helix.filament_radius(),
                )
                .unwrap(),
                ..p
            };
            let f = long.solve().unwrap().extension.f;
            assert!(
                (f - fig.leading(alpha).unwrap()).abs() < 5e-3 * fig.leading(alpha).unwrap().abs().max(1.0),
                "{fig:?}: {f}"
            );
        }
    }

    #[test]
    fn exact_printed_formulas_match_the_solver() {
        let eqs = equations().unwrap();
        let eq23 = eqs.iter().find(|e| e.equation == "Eq. (23)").unwrap();
        assert_relative_eq!(eq23.ours, eq23.printed, max_relative = 1e-10);
        let eq30 = eqs.iter().find(|e| e.equation == "Eq. (30)").unwrap();
        assert_relative_eq!(eq30.ours, eq30.printed, max_relative = 1e-10);
    }

    #[test]
    fn rft_forces_as_sbt_give_ratio_one() {
        // The slender-body plumbing, fed the RFT force densities themselves, must return dz_RFT.
        for (flow, coil) in [("axial", "close"), ("rotational", "open")] {
            let p = table1_problem(flow, coil, RftLambda::Turn).unwrap();
            let own = p.loading().unwrap().force_densities.remove(0);
            let f = SbtForces { density: own, segments: 40, collocation: "point".into() };
            let e = table1_entry(flow, coil, 1.0, RftLambda::Turn, Some(&f)).unwrap();
            assert_relative_eq!(e.ratio.unwrap(), 1.0, max_relative = 1e-12);
            assert_eq!(e.segments, Some(40));
            // Piecewise-constant midpoint values converge to it at second order in the segment length.
            let err = |n: usize| {
                let g = SbtForces { segments: n, ..f.clone() };
                let lab = (0..n).map(|j| g.at_segment(&p.helix, j)).collect();
                let pw = SbtForces::piecewise_lab(lab, "point");
                (table1_entry(flow, coil, 1.0, RftLambda::Turn, Some(&pw)).unwrap().ratio.unwrap() - 1.0)
                    .abs()
            };
            let (e1, e2) = (err(128), err(256));
            assert!(e1 < 1e-2 && (e1 / e2 - 4.0).abs() < 0.2, "{flow} {coil}: {e1} {e2}");
        }
        // Scaling the forces scales dz.
        let p = table1_problem("axial", "open", RftLambda::Turn).unwrap();
        let own = p.loading().unwrap().force_densities.remove(0);
        let f = SbtForces { density: own, segments: 1, collocation: "point".into() };
        assert_relative_eq!(f.scaled(-3.0).dz(&p).unwrap(), -3.0 * f.dz(&p).unwrap(), max_relative = 1e-12);
    }

    #[test]
    fn berg_readings_rescale_like_direct_solves() {
        let readings = berg_readings().unwrap();
        let find = |d: &str| readings.iter().find(|r| r.description == d).unwrap().bound;
        let direct = |lambda, omega, spec: HelixSpec| {
            let p = berg_problem(lambda, omega, spec).unwrap();
            bound_from(&p, p.solve().unwrap().extension.dz)
        };
        let thin = HelixSpec { filament_radius: 0.005e-6, ..NORMAL };
        let fat = HelixSpec { filament_radius: 0.02e-6, ..NORMAL };
        for (d, v) in [
            (
                "omega = 2 pi 100 rad/s, lambda = 2 pi R/sin(alpha) (turn), a = 0.01 um",
                direct(RftLambda::Turn, BERG_OMEGA, NORMAL),
            ),
            (
                "omega = 100 rad/s (the 2 pi of Hz dropped), lambda = R/sin(alpha) (radian, as printed), a = 0.005 um (0.01 um taken as the diameter)",
                direct(RftLambda::Radian, 100.0, thin),
            ),
            (
                "omega = 2 pi 100 rad/s, lambda = R/sin(alpha) (radian, as printed), a = 0.02 um (the diameter in the logarithm)",
                direct(RftLambda::Radian, BERG_OMEGA, fat),
            ),
        ] {
            assert_relative_eq!(find(d), v, max_relative = 1e-10);
        }
        assert_eq!(readings.len(), 18);
    }

    #[test]
    fn berg_bound_scales_as_one_over_a() {
        let p = berg_problem(RftLambda::Turn, BERG_OMEGA, NORMAL).unwrap();
        let a = bound_from(&p, p.solve().unwrap().extension.dz);
        let at_bound = Problem { rod: LinearRod::isotropic(a).unwrap(), ..p };
        assert_relative_eq!(at_bound.solve().unwrap().extension.dz.abs(), BERG_DZ, max_relative = 1e-10);
    }
}
