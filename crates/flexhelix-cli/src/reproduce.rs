//! `flexhelix reproduce`: the paper's figures, Table I and the numbers of Secs. III C-D, recomputed,
//! with the printed values beside ours.
//!
//! Everything that needs slender-body theory goes through [`SbtForces`]: the slender-body force
//! densities on the rigid helix for one problem. Given them, the extension follows from the same rod
//! solver ([`Problem::solve_with`]). Without them the SBT fields stay empty (CSV) or null (JSON).

use crate::output::{prepare_dir, sig, write_atomic};
use crate::plot::{self, Chart, LegendPosition, LineStyle, PALETTE, Series};
use anyhow::Context;
use flexhelix::closed_form;
use flexhelix::sbt::{Collocation, CurveDiscretisation, SbtProblem, SbtSolver, Shape};
use flexhelix::vec3::{Vec3, ZERO, scale};
use flexhelix::{
    Basis, Distributed, Helix, LineOfAction, LinearRod, LoadCase, Model, Problem, Profile, Rft, RftLambda,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io::IsTerminal;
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

// ---------------------------------------------------------------------------------------------
// Parameters of the paper.

/// A helix given as the paper gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelixSpec {
    pub radius: f64,
    pub pitch: f64,
    pub turns: f64,
    pub filament_radius: f64,
}

impl HelixSpec {
    pub fn helix(&self) -> anyhow::Result<Helix> {
        Helix::with_turns(self.radius, self.pitch, self.turns, self.filament_radius)
            .with_context(|| format!("internal error: helix {self:?}"))
    }
}

/// The normal E. coli filament (Figs. 3-5, 7, 8, Sec. III C): R = 0.22 um, P = 2.4 um, four turns,
/// a = 0.01 um. Left-handed, as E. coli's normal filament is.
pub const NORMAL: HelixSpec =
    HelixSpec { radius: 0.22e-6, pitch: -2.4e-6, turns: 4.0, filament_radius: 0.01e-6 };
/// Hoshikawa and Kamiya's close coil (Fig. 6, Sec. III C): R = 0.6 um, P = 0.5 um, 11.5 turns.
pub const CLOSE: HelixSpec =
    HelixSpec { radius: 0.6e-6, pitch: 0.5e-6, turns: 11.5, filament_radius: 0.01e-6 };
/// Viscosity of water, Pa s (Sec. III C).
pub const VISCOSITY: f64 = 1e-3;
/// L/R held fixed while alpha varies in Figs. 3, 4, 7, 8 (Sec. III A: "for the case of L/R = 50").
pub const FIG_L_OVER_R: f64 = 50.0;
/// Points of the alpha grid of Figs. 3, 4, 7, 8.
pub const FIG_POINTS: usize = 400;
/// Points along s of Figs. 5 and 6 when no slender-body segmentation fixes them.
pub const FORCE_POINTS: usize = 100;
/// Reference bending stiffness for solves whose result is rescaled (dz scales as 1/A), N m^2.
const A_REF: f64 = 1e-24;

/// Rotation rate of the E. coli motor, Sec. III C: 100 Hz = 2 pi 100 rad/s.
pub const BERG_OMEGA: f64 = 2.0 * PI * 100.0;
/// Berg's experimental uncertainty on the axial length, m.
pub const BERG_DZ: f64 = 0.2e-6;

/// The paper's printed values (only compared with, never output as ours).
pub mod printed {
    pub const BERG_BOUND: f64 = 1.0e-24;
    pub const HK_RFT: f64 = 1.4e-23;
    pub const HK_SBT: f64 = 3.2e-24;
    pub const FIELD_ESTIMATE: f64 = 0.02;
    pub const WASHIZU_CHI: f64 = 5e-25;
    /// "a fraction of a percent": read as an upper bound of 0.01.
    pub const SMALL_PARAMETER_BOUND: f64 = 0.01;
    /// Table I: (flow, coil, ratio dz_SBT/dz_RFT).
    pub const TABLE1: [(&str, &str, f64); 4] = [
        ("axial", "open", 0.7869),
        ("axial", "close", 0.2362),
        ("rotational", "open", 0.9917),
        ("rotational", "close", 0.3742),
    ];
}

// ---------------------------------------------------------------------------------------------
// Figures 3, 4, 7, 8: f vs alpha at L/R = 50.

/// The four f(alpha) figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureF {
    /// Fig. 3, f_t, axial flow (Eqs. 25, 28).
    AxialFlow,
    /// Fig. 4, f_r, rotation (Eqs. 26, 29).
    Rotation,
    /// Fig. 7, f_f, field along the axis (Eqs. 27, 30).
    Field,
    /// Fig. 8, f_w, uniform force per length along the axis (A37).
    Weight,
}

impl FigureF {
    pub const ALL: [FigureF; 4] = [FigureF::AxialFlow, FigureF::Rotation, FigureF::Field, FigureF::Weight];

    pub fn name(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "fig3",
            FigureF::Rotation => "fig4",
            FigureF::Field => "fig7",
            FigureF::Weight => "fig8",
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "f_t",
            FigureF::Rotation => "f_r",
            FigureF::Field => "f_f",
            FigureF::Weight => "f_w",
        }
    }
    fn load(self) -> LoadCase {
        let z = [0.0, 0.0, 1.0];
        match self {
            FigureF::AxialFlow => LoadCase::AxialFlow { speed: 10e-6 },
            FigureF::Rotation => LoadCase::Rotation { angular_velocity: BERG_OMEGA },
            FigureF::Field => LoadCase::Field { field: 1e6, susceptibility_anisotropy: 5e-25, direction: z },
            FigureF::Weight => LoadCase::Weight { force_per_length: 1e-9, direction: z },
        }
    }
    fn caption(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "Fig. 3: axial flow, RFT",
            FigureF::Rotation => "Fig. 4: rotation, RFT",
            FigureF::Field => "Fig. 7: field along the axis",
            FigureF::Weight => "Fig. 8: force per length w z",
        }
    }
    fn definition(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "dz/L = zeta_par v R^2 L f_t / A (Eq. 25)",
            FigureF::Rotation => "dz/L = zeta_par omega R^3 L f_r / A (Eq. 26)",
            FigureF::Field => "dz/L = chi_a E^2 R^2 f_f / A (Eq. 27 with R^2)",
            FigureF::Weight => "dz/L = w R^2 L f_w / A (A37 without the 1/2)",
        }
    }
    fn leading_text(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "f_t = 1",
            FigureF::Rotation => "f_r = cot alpha",
            FigureF::Field => "f_f = 2 cos alpha",
            FigureF::Weight => "f_w = 1/2",
        }
    }
    fn legend(self) -> LegendPosition {
        match self {
            FigureF::AxialFlow | FigureF::Weight => LegendPosition::LowerRight,
            FigureF::Rotation | FigureF::Field => LegendPosition::UpperRight,
        }
    }

    /// Leading order in R/L (dotted lines of Figs. 3, 4, 7, 8; Eqs. 28, 29, 30 and Fig. 8), from
    /// `flexhelix::closed_form`: 1, cot(alpha), 2 cos(alpha), 1/2.
    pub fn leading(self, alpha: f64) -> anyhow::Result<f64> {
        Ok(match self {
            FigureF::AxialFlow => closed_form::f_axial_flow_leading(alpha)?,
            FigureF::Rotation => closed_form::f_rotation_leading(alpha)?,
            FigureF::Field => closed_form::f_field_leading(alpha)?,
            FigureF::Weight => closed_form::f_weight_leading(alpha)?,
        })
    }

    /// The closed form of f at all orders in R/L (`flexhelix::closed_form`, C = A): an independent
    /// check of the solver curve, not what is plotted.
    pub fn closed_form(self, alpha: f64, l_over_r: f64) -> anyhow::Result<f64> {
        Ok(match self {
            FigureF::AxialFlow => closed_form::f_axial_flow(alpha, l_over_r)?,
            FigureF::Rotation => closed_form::f_rotation(alpha, l_over_r)?,
            FigureF::Field => closed_form::f_field(alpha, l_over_r)?,
            FigureF::Weight => closed_form::f_weight(alpha, l_over_r)?,
        })
    }

    /// The problem behind one point of the figure: L = 50 R, R = 0.22 um, pitch angle alpha, C = A,
    /// filament radius R/1000 (f does not depend on a, and a thinner filament keeps the tightest
    /// coils of the grid from overlapping).
    pub fn problem(self, alpha: f64) -> anyhow::Result<Problem> {
        let r = NORMAL.radius;
        let helix = Helix::new(r, 2.0 * PI * r / alpha.tan(), FIG_L_OVER_R * r, 1e-3 * r)
            .with_context(|| format!("internal error: helix at alpha = {alpha}"))?;
        Ok(Problem {
            helix,
            rod: LinearRod::isotropic(A_REF)?,
            viscosity: Some(VISCOSITY),
            load: self.load(),
            model: Model::Rft,
            rft_lambda: RftLambda::Turn,
        })
    }

    /// f from the rod solver (all orders in R/L).
    pub fn exact(self, alpha: f64) -> anyhow::Result<f64> {
        let f =
            self.problem(alpha)?.solve().with_context(|| format!("{} at alpha = {alpha}", self.name()))?;
        Ok(f.extension.f)
    }
}

/// alpha_i = (pi/2)(i - 1/2)/n, i = 1..n: inside (0, pi/2), never 0 or pi/2.
pub fn alpha_grid(n: usize) -> Vec<f64> {
    (1..=n).map(|i| 0.5 * PI * (i as f64 - 0.5) / n as f64).collect()
}

/// One f(alpha) curve: rows (alpha, exact, leading).
#[derive(Debug, Clone)]
pub struct FCurve {
    pub figure: FigureF,
    pub rows: Vec<[f64; 3]>,
}

pub fn f_curve(figure: FigureF, grid: &[f64], tick: &dyn Fn()) -> anyhow::Result<FCurve> {
    let mut rows = Vec::with_capacity(grid.len());
    for &a in grid {
        rows.push([a, figure.exact(a)?, figure.leading(a)?]);
        tick();
    }
    Ok(FCurve { figure, rows })
}

// ---------------------------------------------------------------------------------------------
// Slender-body inputs and Figs. 5-6, Table I.

/// Slender-body force densities K on the rigid, undeformed helix of one problem (the fluid's force
/// on the filament, N/m, in the sign convention of [`Problem`]), as `segments` values along [0, L]
/// (typically `Profile::Piecewise`, one value per segment).
#[derive(Debug, Clone)]
pub struct SbtForces {
    pub density: Distributed,
    pub segments: usize,
    /// Collocation used ("point" or "averaged").
    pub collocation: String,
}

impl SbtForces {
    /// One value per equal segment of [0, L], lab components.
    pub fn piecewise_lab(lab: Vec<Vec3>, collocation: &str) -> Self {
        SbtForces {
            segments: lab.len(),
            density: Distributed::piecewise(Basis::Lab, lab),
            collocation: collocation.into(),
        }
    }
    /// K at the middle of segment j, lab components.
    fn at_segment(&self, helix: &Helix, j: usize) -> Vec3 {
        self.density.lab(helix, (j as f64 + 0.5) / self.segments as f64 * helix.length())
    }
    /// The same forces times `k` (linearity in the load).
    fn scaled(&self, k: f64) -> Self {
        let profile = match &self.density.profile {
            Profile::Constant(v) => Profile::Constant(scale(k, *v)),
            Profile::Piecewise(v) => Profile::Piecewise(v.iter().map(|x| scale(k, *x)).collect()),
            Profile::Function(f) => {
                let f = f.clone();
                Profile::Function(std::sync::Arc::new(move |s| scale(k, f(s))))
            }
        };
        SbtForces { density: Distributed { basis: self.density.basis, profile }, ..self.clone() }
    }
    /// dz(L) of `problem` under these force densities.
    pub fn dz(&self, problem: &Problem) -> anyhow::Result<f64> {
        anyhow::ensure!(self.segments > 0, "internal error: no slender-body segments");
        Ok(problem.solve_with(Some(self.density.clone()))?.extension.dz)
    }
}

/// The problem of Fig. 5: the normal helix rotating at 100 Hz (fluid at rest).
pub fn fig5_problem() -> anyhow::Result<Problem> {
    hydro_problem(NORMAL, LoadCase::Rotation { angular_velocity: BERG_OMEGA }, RftLambda::Turn)
}
/// The problem of Fig. 6: the close coil in axial flow, 10 um/s along +z.
pub fn fig6_problem() -> anyhow::Result<Problem> {
    hydro_problem(CLOSE, LoadCase::AxialFlow { speed: 10e-6 }, RftLambda::Turn)
}

fn hydro_problem(spec: HelixSpec, load: LoadCase, rft_lambda: RftLambda) -> anyhow::Result<Problem> {
    Ok(Problem {
        helix: spec.helix()?,
        rod: LinearRod::isotropic(A_REF)?,
        viscosity: Some(VISCOSITY),
        load,
        model: Model::Rft,
        rft_lambda,
    })
}

/// K in the figure's unit: R eta omega (rotation, Fig. 5) or eta v (axial flow, Fig. 6).
pub fn force_unit(problem: &Problem) -> f64 {
    let eta = problem.viscosity.unwrap_or(VISCOSITY);
    match problem.load {
        LoadCase::Rotation { angular_velocity } => problem.helix.radius() * eta * angular_velocity,
        LoadCase::AxialFlow { speed } => eta * speed,
        _ => 1.0,
    }
}

/// Rows (s/L, SBT K1..K3 or None, RFT K1..K3), K in frame components (n, b, t) divided by
/// [`force_unit`]. The rows sit at the midpoints of the slender-body segments, or of
/// [`FORCE_POINTS`] equal intervals without slender-body forces.
pub fn force_rows(
    problem: &Problem,
    sbt: Option<&SbtForces>,
) -> anyhow::Result<Vec<(f64, Option<Vec3>, Vec3)>> {
    let h = &problem.helix;
    let unit = force_unit(problem);
    let rft = problem.loading()?;
    let n = sbt.map_or(FORCE_POINTS, |f| f.segments);
    let mut rows = Vec::with_capacity(n);
    for j in 0..n {
        let x = (j as f64 + 0.5) / n as f64;
        let s = x * h.length();
        let frame = h.frame(s);
        let k_rft = scale(1.0 / unit, frame.to_frame(rft.force_density_lab(h, s)));
        let k_sbt = sbt.map(|f| scale(1.0 / unit, frame.to_frame(f.at_segment(h, j))));
        rows.push((x, k_sbt, k_rft));
    }
    Ok(rows)
}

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
        rft_lambda: lambda_name(lambda),
        printed,
        dz_rft,
        dz_sbt,
        ratio: dz_sbt.map(|d| d / dz_rft),
        segments: sbt.map(|f| f.segments),
        collocation: sbt.map(|f| f.collocation.clone()),
    })
}

fn lambda_name(l: RftLambda) -> &'static str {
    match l {
        RftLambda::Turn => "turn",
        RftLambda::Radian => "radian",
    }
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
        let name = collocation_name(collocation);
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
    for collocation in [Collocation::Point, Collocation::Averaged { points: crate::solve::AVERAGED_POINTS }] {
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
                    collocation: collocation_name(collocation),
                    rft_lambda: lambda_name(lambda),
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

/// The case-file spelling of a collocation rule.
pub fn collocation_name(c: Collocation) -> String {
    match c {
        Collocation::Point => "point".into(),
        Collocation::Averaged { points } => format!("averaged ({points} points)"),
    }
}

// ---------------------------------------------------------------------------------------------
// Sec. III C-D: stiffness estimates.

/// The rotating E. coli filament of Sec. III C at bending stiffness `a_ref`.
pub fn berg_problem(lambda: RftLambda, omega: f64, spec: HelixSpec) -> anyhow::Result<Problem> {
    hydro_problem(spec, LoadCase::Rotation { angular_velocity: omega }, lambda)
}

/// Smallest A with |dz(L)| <= 0.2 um: A_min = A_ref |dz(A_ref)| / 0.2 um (dz scales as 1/A at fixed C/A).
pub fn bound_from(problem: &Problem, dz_at_ref: f64) -> f64 {
    problem.rod.bending_stiffness() * dz_at_ref.abs() / BERG_DZ
}

/// One reading of the inputs of the Berg bound, and the bound it gives.
#[derive(Debug, Clone, Serialize)]
pub struct BergReading {
    pub description: String,
    pub bound: f64,
}

/// The bound under the stated inputs and under readings that could explain the printed 1.0e-24:
/// omega = 2 pi 100 rad/s or 100 rad/s; lambda = 2 pi R/sin(alpha), R/sin(alpha) or L (Eq. 10's
/// "rod's length"); a = 0.01 um, 0.005 um (0.01 um taken as the diameter) or 0.02 um (the text's
/// "a is the filament diameter" with the figures' radius 0.01 um).
///
/// In RFT, K is proportional to zeta_par at fixed zeta_perp/zeta_par = 2, so dz is proportional to
/// omega / ln(lambda/a): every reading is the exact solve (turn, 0.01 um, 2 pi 100 rad/s) rescaled.
pub fn berg_readings() -> anyhow::Result<Vec<BergReading>> {
    let p = berg_problem(RftLambda::Turn, BERG_OMEGA, NORMAL)?;
    let base = bound_from(&p, p.solve()?.extension.dz);
    let h = &p.helix;
    let log_base = (Rft::lambda(h, RftLambda::Turn) / h.filament_radius()).ln();
    let a = NORMAL.filament_radius;
    let mut out = Vec::new();
    for (oname, omega) in
        [("omega = 2 pi 100 rad/s", BERG_OMEGA), ("omega = 100 rad/s (the 2 pi of Hz dropped)", 100.0)]
    {
        for (lname, lambda) in [
            ("lambda = 2 pi R/sin(alpha) (turn)", Rft::lambda(h, RftLambda::Turn)),
            ("lambda = R/sin(alpha) (radian, as printed)", Rft::lambda(h, RftLambda::Radian)),
            ("lambda = L (the filament length)", h.length()),
        ] {
            for (aname, a_log) in [
                ("a = 0.01 um", a),
                ("a = 0.005 um (0.01 um taken as the diameter)", 0.5 * a),
                ("a = 0.02 um (the diameter in the logarithm)", 2.0 * a),
            ] {
                out.push(BergReading {
                    description: format!("{oname}, {lname}, {aname}"),
                    bound: base * (omega / BERG_OMEGA) * log_base / (lambda / a_log).ln(),
                });
            }
        }
    }
    Ok(out)
}

/// Every stiffness-type number of Secs. I and III C-D: printed and ours.
#[derive(Debug, Clone, Serialize)]
pub struct StiffnessRow {
    pub quantity: String,
    pub printed: Option<f64>,
    pub ours: Option<f64>,
    pub note: String,
    /// errata.md anchor when ours and the printed value differ.
    #[serde(skip)]
    pub anchor: Option<&'static str>,
    /// Relative tolerance implied by the printed digits.
    #[serde(skip)]
    pub tolerance: f64,
}

impl StiffnessRow {
    pub fn relative_difference(&self) -> Option<f64> {
        match (self.printed, self.ours) {
            (Some(p), Some(o)) if p != 0.0 => Some((o - p) / p),
            _ => None,
        }
    }
}

/// The stiffness numbers (RFT now, SBT when `sbt` has the open-rotation and close-axial forces).
#[derive(Debug, Clone)]
pub struct Stiffness {
    pub berg_rft_turn: f64,
    pub berg_rft_radian: f64,
    pub berg_sbt: Option<f64>,
    pub berg_readings: Vec<BergReading>,
    /// The stated inputs with Eq. (29) at leading order instead of the exact f_r.
    pub berg_leading: f64,
    /// Contour length for which the stated inputs (turn) would give 1.0e-24, and the turns it has.
    pub berg_length_for_printed: f64,
    pub berg_turns_for_printed: f64,
    /// Exact bound at `berg_length_for_printed`.
    pub berg_short_bound: f64,
    /// Extension per flow speed implied by A_RFT = 1.4e-23 N m^2, s (turn and radian readings).
    pub hk_slope_turn: f64,
    pub hk_slope_radian: f64,
    /// The same slope from Eq. (28) at leading order (what a reader of the paper would use).
    pub hk_slope_leading: f64,
    /// A that RFT (turn) gives for `hk_slope_turn`, re-derived: the round trip of the rescaling.
    pub hk_rft: f64,
    pub hk_sbt: Option<f64>,
    pub field_estimate: f64,
    pub washizu_chi: f64,
    pub small_parameter: f64,
    pub rows: Vec<StiffnessRow>,
}

pub fn stiffness(sbt: &SbtInputs) -> anyhow::Result<Stiffness> {
    // Berg bound: the normal (left-handed) filament at 100 Hz, |dz| < 0.2 um.
    let berg = |lambda| -> anyhow::Result<(Problem, f64)> {
        let p = berg_problem(lambda, BERG_OMEGA, NORMAL)?;
        let dz = p.solve()?.extension.dz;
        Ok((p, dz))
    };
    let (p_turn, dz_turn) = berg(RftLambda::Turn)?;
    let (p_rad, dz_rad) = berg(RftLambda::Radian)?;
    let berg_rft_turn = bound_from(&p_turn, dz_turn);
    let berg_rft_radian = bound_from(&p_rad, dz_rad);
    let berg_sbt =
        sbt.rotational_open.as_ref().map(|f| f.dz(&p_turn).map(|dz| bound_from(&p_turn, dz))).transpose()?;
    let berg_readings = berg_readings()?;
    let berg_leading = {
        // Eq. (29) at leading order: |dz| = zeta_par omega R^3 L^2 cot(alpha) / A.
        let h = &p_turn.helix;
        let zeta = p_turn.solve()?.zeta_par.unwrap_or(0.0);
        let dz = zeta * BERG_OMEGA * h.radius().powi(3) * h.length().powi(2)
            / h.pitch_angle().tan().abs()
            / p_turn.rod.bending_stiffness();
        bound_from(&p_turn, dz)
    };
    // Length at which the stated inputs (turn) give the printed bound: dz ~ L^2 at leading order
    // (lambda of the turn reading does not depend on L), iterated on the exact solve.
    let bound_at = |l: f64| -> anyhow::Result<(Problem, f64)> {
        let p =
            Problem { helix: Helix::new(NORMAL.radius, NORMAL.pitch, l, NORMAL.filament_radius)?, ..p_turn };
        let b = bound_from(&p, p.solve()?.extension.dz);
        Ok((p, b))
    };
    // Leading-order step, then bisection on the exact bound between half and 1.5 times that length
    // (the smallest root above the lower end; the bound oscillates slightly with the end terms).
    let l_lead = p_turn.helix.length() * (printed::BERG_BOUND / berg_rft_turn).sqrt();
    let g = |l: f64| -> anyhow::Result<f64> { Ok(bound_at(l)?.1 - printed::BERG_BOUND) };
    let (mut lo, mut hi) = (0.5 * l_lead, 1.5 * l_lead);
    let glo = g(lo)?;
    anyhow::ensure!(glo < 0.0 && g(hi)? > 0.0, "internal error: no bracket for the Berg length");
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid)? < 0.0 { lo = mid } else { hi = mid }
    }
    let berg_length_for_printed = 0.5 * (lo + hi);
    let (short, berg_short_bound) = bound_at(berg_length_for_printed)?;
    let berg_turns_for_printed = short.helix.turns();

    // Hoshikawa-Kamiya: the close coil in axial flow. Slope s = dz/v at A = 1.4e-23 N m^2.
    let hk = |lambda| -> anyhow::Result<(Problem, f64)> {
        let p = Problem {
            rod: LinearRod::isotropic(printed::HK_RFT)?,
            load: LoadCase::AxialFlow { speed: 1.0 },
            ..hydro_problem(CLOSE, LoadCase::AxialFlow { speed: 1.0 }, lambda)?
        };
        let dz = p.solve()?.extension.dz;
        Ok((p, dz))
    };
    let (hk_turn, hk_slope_turn) = hk(RftLambda::Turn)?;
    let (hk_rad, hk_slope_radian) = hk(RftLambda::Radian)?;
    let h = &hk_turn.helix;
    let zeta = hk_turn.solve()?.zeta_par.unwrap_or(0.0);
    let hk_slope_leading = zeta * h.radius().powi(2) * h.length().powi(2) / printed::HK_RFT;
    // A for a slope: A = A_ref |dz(A_ref, v = 1)| / slope.
    let a_for_slope = |p: &Problem, dz_ref: f64| p.rod.bending_stiffness() * dz_ref.abs() / hk_slope_turn;
    let ref_turn = Problem { rod: LinearRod::isotropic(A_REF)?, ..hk_turn };
    let hk_rft = a_for_slope(&ref_turn, ref_turn.solve()?.extension.dz);
    let hk_sbt = sbt
        .axial_close
        .as_ref()
        .map(|f| {
            // The slender-body forces are for the Table I speed; rescale them to v = 1 m/s.
            let v = match table1_problem("axial", "close", RftLambda::Turn)?.load {
                LoadCase::AxialFlow { speed } => speed,
                _ => 1.0,
            };
            f.scaled(1.0 / v).dz(&ref_turn).map(|dz| a_for_slope(&ref_turn, dz))
        })
        .transpose()?;
    let _ = hk_rad;

    // Sec. III D: R^2 chi_a E^2 / A with chi_a = 5e-25 C m/V, E = 1e6 V/m, R = 0.2 um, A = 1e-24.
    let field_estimate = 0.2e-6_f64.powi(2) * 5e-25 * 1e6_f64.powi(2) / 1e-24;
    // Washizu: p = 5e-24 C m over L = 10 um at E = 1e6 V/m: chi_a = p / (L E).
    let washizu_chi = 5e-24 / (10e-6 * 1e6);
    // Introduction: eta v R^2 L / A with eta = 1e-3, v = 10 um/s, R = 0.5 um, L = 10 um, A = 1e-24.
    let small_parameter = 1e-3 * 10e-6 * 0.5e-6_f64.powi(2) * 10e-6 / 1e-24;

    let explain = berg_explanations(&berg_readings);
    let mut rows = vec![
        StiffnessRow {
            quantity: "berg_bound_rft_turn".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(berg_rft_turn),
            note: "A_min (N m^2): normal helix at 100 Hz, |dz| < 0.2 um, RFT lambda = 2 pi R/sin(alpha)"
                .into(),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
        StiffnessRow {
            quantity: "berg_bound_rft_radian".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(berg_rft_radian),
            note: "A_min (N m^2): as above, lambda = R/sin(alpha) as printed below Eq. (11)".into(),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
        StiffnessRow {
            quantity: "berg_bound_sbt".into(),
            printed: Some(printed::BERG_BOUND),
            ours: berg_sbt,
            note: if berg_sbt.is_some() {
                "A_min (N m^2) with slender-body forces".into()
            } else {
                "A_min (N m^2) with slender-body forces: not computed (flexhelix::sbt not in this build)"
                    .into()
            },
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
    ];
    rows.push(StiffnessRow {
        quantity: "berg_bound_rft_leading".into(),
        printed: Some(printed::BERG_BOUND),
        ours: Some(berg_leading),
        note: "A_min (N m^2): stated inputs, turn, Eq. (29) at leading order instead of the exact f_r".into(),
        anchor: Some("berg-bound"),
        tolerance: printed_tolerance(printed::BERG_BOUND, 2),
    });
    rows.push(StiffnessRow {
        quantity: "berg_length_for_printed".into(),
        printed: None,
        ours: Some(berg_length_for_printed),
        note: format!(
            "contour length L (m) at which the stated inputs (turn) would give 1.0e-24: {:.2} turns; exact bound there {:.3e} N m^2",
            berg_turns_for_printed, berg_short_bound
        ),
        anchor: Some("berg-bound"),
        tolerance: 0.0,
    });
    for r in &explain {
        rows.push(StiffnessRow {
            quantity: "berg_bound_reading".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(r.bound),
            note: format!("A_min (N m^2) under the reading: {}", r.description),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        });
    }
    rows.extend([
        StiffnessRow {
            quantity: "hk_slope_rft_turn".into(),
            printed: None,
            ours: Some(hk_slope_turn),
            note: "s (m of extension per m/s of flow) for which RFT (turn) gives A = 1.4e-23 N m^2: close coil R = 0.6 um, P = 0.5 um, 11.5 turns".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_slope_rft_radian".into(),
            printed: None,
            ours: Some(hk_slope_radian),
            note: "s: the same with lambda = R/sin(alpha)".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_slope_leading".into(),
            printed: None,
            ours: Some(hk_slope_leading),
            note: "s: the same from Eq. (28) at leading order, zeta_par R^2 L^2 / A (turn)".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_rft".into(),
            printed: Some(printed::HK_RFT),
            ours: Some(hk_rft),
            note: "A_RFT (N m^2) re-derived from hk_slope_rft_turn (the printed value is the input that defines the slope)".into(),
            anchor: None,
            tolerance: printed_tolerance(printed::HK_RFT, 2),
        },
        StiffnessRow {
            quantity: "hk_sbt".into(),
            printed: Some(printed::HK_SBT),
            ours: hk_sbt,
            note: if hk_sbt.is_some() {
                "A_SBT (N m^2) for the same slope".into()
            } else {
                "A_SBT (N m^2) for the same slope: not computed (flexhelix::sbt not in this build)".into()
            },
            anchor: Some("hk-slope"),
            tolerance: printed_tolerance(printed::HK_SBT, 2),
        },
        StiffnessRow {
            quantity: "field_estimate".into(),
            printed: Some(printed::FIELD_ESTIMATE),
            ours: Some(field_estimate),
            note: "R^2 chi_a E^2 / A with R = 0.2 um, chi_a = 5e-25 C m/V, E = 1e6 V/m, A = 1e-24 N m^2 (Sec. III D)".into(),
            anchor: Some("field-estimate"),
            tolerance: printed_tolerance(printed::FIELD_ESTIMATE, 1),
        },
        StiffnessRow {
            quantity: "washizu_chi_a".into(),
            printed: Some(printed::WASHIZU_CHI),
            ours: Some(washizu_chi),
            note: "chi_a = p/(L E) (C m/V) with p = 5e-24 C m, L = 10 um, E = 1e6 V/m (Sec. III D)".into(),
            anchor: Some("field-estimate"),
            tolerance: printed_tolerance(printed::WASHIZU_CHI, 1),
        },
        StiffnessRow {
            quantity: "small_parameter".into(),
            printed: Some(printed::SMALL_PARAMETER_BOUND),
            ours: Some(small_parameter),
            note: "eta v R^2 L / A with eta = 1e-3 Pa s, v = 10 um/s, R = 0.5 um, L = 10 um, A = 1e-24 N m^2; printed 'a fraction of a percent', compared with 0.01".into(),
            anchor: Some("small-parameter"),
            tolerance: 0.0,
        },
    ]);
    Ok(Stiffness {
        berg_rft_turn,
        berg_rft_radian,
        berg_sbt,
        berg_readings,
        berg_leading,
        berg_length_for_printed,
        berg_turns_for_printed,
        berg_short_bound,
        hk_slope_turn,
        hk_slope_radian,
        hk_slope_leading,
        hk_rft,
        hk_sbt,
        field_estimate,
        washizu_chi,
        small_parameter,
        rows,
    })
}

/// Readings of the Berg inputs that land within the printed precision of 1.0e-24 (two digits:
/// [0.95, 1.05) e-24), other than the stated one.
pub fn berg_explanations(readings: &[BergReading]) -> Vec<BergReading> {
    readings.iter().filter(|r| (r.bound / printed::BERG_BOUND - 1.0).abs() < 0.05).cloned().collect()
}

// ---------------------------------------------------------------------------------------------
// Equations printed in closed form, at the figures' parameters.

/// One printed formula evaluated at the figure parameters, beside the solver.
#[derive(Debug, Clone)]
pub struct EquationRow {
    pub equation: &'static str,
    pub quantity: String,
    pub printed: f64,
    pub ours: f64,
    /// Expected size of the difference: 0 for an exact formula, R/L for a leading-order one.
    pub order: &'static str,
    pub anchor: Option<&'static str>,
}

/// Eqs. (23), (24), (28), (29), (30) and A37 at alpha of the normal helix and L/R = 50.
pub fn equations() -> anyhow::Result<Vec<EquationRow>> {
    let alpha = NORMAL.helix()?.pitch_angle().abs();
    let x = 1.0 / FIG_L_OVER_R;
    let u = FIG_L_OVER_R * alpha.sin();
    let eq23 = 1.0 - x * u.sin() / alpha.sin();
    let end = |line: LineOfAction| -> anyhow::Result<f64> {
        let p = Problem {
            load: LoadCase::EndForce { force: 1e-12, line_of_action: line, direction: [0.0, 0.0, 1.0] },
            ..FigureF::AxialFlow.problem(alpha)?
        };
        Ok(p.solve()?.extension.f)
    };
    let eq30 = 2.0 * (alpha.cos() - x * u.sin() / alpha.tan());
    let w = FigureF::Weight.exact(alpha)?;
    Ok(vec![
        EquationRow {
            equation: "Eq. (23)",
            quantity: "dz/L / (F R^2/A), end force along the axis".into(),
            printed: eq23,
            ours: end(LineOfAction::Axis)?,
            order: "exact",
            anchor: None,
        },
        EquationRow {
            equation: "Eq. (24)",
            quantity: "dz/L / (F R^2/A), end force at the tip, no end moment".into(),
            printed: 2.0 * eq23,
            ours: end(LineOfAction::Tip)?,
            order: "exact",
            anchor: None,
        },
        EquationRow {
            equation: "Eq. (28)",
            quantity: "f_t, axial flow".into(),
            printed: FigureF::AxialFlow.leading(alpha)?,
            ours: FigureF::AxialFlow.exact(alpha)?,
            order: "O(R/L)",
            anchor: None,
        },
        EquationRow {
            equation: "Eq. (29)",
            quantity: "f_r, rotation".into(),
            printed: FigureF::Rotation.leading(alpha)?,
            ours: FigureF::Rotation.exact(alpha)?,
            order: "O(R/L)",
            anchor: None,
        },
        EquationRow {
            equation: "Eq. (30)",
            quantity: "f_f = dz/L / (chi_a E^2 R^2/A), field".into(),
            printed: eq30,
            ours: FigureF::Field.exact(alpha)?,
            order: "exact",
            anchor: Some("eq-27"),
        },
        EquationRow {
            equation: "Eq. (A37)",
            quantity: "dz/L / (w R^2 L/A) at leading order: printed (1/2) f_w with f_w = 1/2 (Fig. 8)".into(),
            printed: 0.25,
            ours: w,
            order: "O(R/L)",
            anchor: Some("eq-a37"),
        },
    ])
}

// ---------------------------------------------------------------------------------------------
// Output.

#[derive(Debug, Serialize)]
pub struct Summary {
    pub table1: Table1Summary,
    /// Table I against the segment counts, both lambda readings and both collocation rules.
    pub table1_convergence: Vec<ConvergenceRow>,
    pub stiffness: StiffnessSummary,
    pub figures: std::collections::BTreeMap<String, FigureFiles>,
    /// Wall time of the run up to writing the report, s.
    pub wall_time_s: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct Pair {
    pub axial: Option<f64>,
    pub rotational: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Segments {
    pub open: Option<usize>,
    pub close: Option<usize>,
}

#[derive(Debug, Serialize)]
pub struct Table1Summary {
    pub open: Pair,
    pub close: Pair,
    pub segments: Segments,
    pub rft_lambda: &'static str,
    pub collocation: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct BergSummary {
    pub rft: f64,
    pub sbt: Option<f64>,
    pub rft_radian: f64,
}

#[derive(Debug, Serialize)]
pub struct HkSummary {
    pub slope: f64,
    pub rft: f64,
    pub sbt: Option<f64>,
    pub slope_radian: f64,
}

#[derive(Debug, Serialize)]
pub struct StiffnessSummary {
    pub berg_bound: BergSummary,
    pub hoshikawa_kamiya: HkSummary,
    pub field_estimate: f64,
    pub small_parameter: f64,
}

#[derive(Debug, Serialize)]
pub struct FigureFiles {
    pub csv: String,
    pub svg: String,
    pub png: String,
}

/// All figure names, in order.
pub const FIGURES: [&str; 6] = ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8"];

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

fn progress(quiet: bool, total: u64) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{msg:<28} [{bar:40}] {pos}/{len} {elapsed}") {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}

fn f_chart(curve: &FCurve) -> Chart {
    let fig = curve.figure;
    let series = vec![
        Series {
            name: "exact (all orders in R/L)".into(),
            points: curve.rows.iter().map(|r| (r[0], r[1])).collect(),
            style: LineStyle::Solid,
            color: PALETTE[0],
        },
        Series {
            name: format!("leading order in R/L: {}", fig.leading_text()),
            points: curve.rows.iter().map(|r| (r[0], r[2])).collect(),
            style: LineStyle::Dotted,
            color: PALETTE[2],
        },
    ];
    // The exact curve sets the range; the leading-order line (cot alpha diverges at 0) is clipped.
    let (lo, hi) = Chart::fit_y(&series[..1], &[], 0.08);
    Chart {
        title: format!("{}: {} vs pitch angle, L/R = {}", fig.caption(), fig.symbol(), FIG_L_OVER_R),
        x_label: "pitch angle alpha (rad)".into(),
        y_label: format!("{} (dimensionless)", fig.symbol()),
        x_range: (0.0, 0.5 * PI),
        y_range: (lo.min(0.0), hi),
        series,
        legend: fig.legend(),
        size: (800, 600),
    }
}

fn force_chart(name: &str, title: &str, unit: &str, rows: &[(f64, Option<Vec3>, Vec3)]) -> Chart {
    let labels = ["K1 (n)", "K2 (b)", "K3 (t)"];
    let mut series = Vec::new();
    for c in 0..3 {
        if rows.iter().all(|r| r.1.is_some()) {
            series.push(Series {
                name: format!("SBT {}", labels[c]),
                points: rows.iter().filter_map(|r| r.1.map(|k| (r.0, k[c]))).collect(),
                style: LineStyle::Solid,
                color: PALETTE[c + 1],
            });
        }
        series.push(Series {
            name: format!("RFT {}", labels[c]),
            points: rows.iter().map(|r| (r.0, r.2[c])).collect(),
            style: LineStyle::Dashed,
            color: PALETTE[c + 1],
        });
    }
    let (lo, hi) = Chart::fit_y(&series, &[], 0.12);
    let sbt_missing = rows.iter().any(|r| r.1.is_none());
    Chart {
        title: format!(
            "{}: {title}{}",
            name.replace("fig", "Fig. "),
            if sbt_missing { " (RFT only: no SBT in this build)" } else { "" }
        ),
        x_label: "arc length s/L".into(),
        y_label: format!("K components (units of {unit})"),
        x_range: (0.0, 1.0),
        // Room below the curves for the legend (six entries).
        y_range: (lo.min(0.0) - 0.5 * (hi - lo.min(0.0)), hi),
        series,
        legend: LegendPosition::LowerMiddle,
        size: (800, 600),
    }
}

/// Run the reproduction into `args.out`.
pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    let summary = reproduce(args, Some(Collocation::Point))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        let st = &summary.stiffness;
        println!(
            "wrote report.md, summary.json, table1.csv, table1_convergence.csv, stiffness.csv and fig3-fig8 (csv, svg, png) to {}",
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
    let pb = progress(args.quiet, total);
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
    for fig in FigureF::ALL {
        pb.set_message(format!("{} ({} solves)", fig.name(), grid.len()));
        let curve = f_curve(fig, &grid, &tick)?;
        let bytes = csv_bytes(
            &["alpha", "exact", "leading"],
            curve.rows.iter().map(|r| r.iter().map(|v| num(*v)).collect()),
        )?;
        write_atomic(&dir.join(format!("{}.csv", fig.name())), &bytes)?;
        plot::line_chart(
            &f_chart(&curve),
            &dir.join(format!("{}.svg", fig.name())),
            &dir.join(format!("{}.png", fig.name())),
        )?;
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
        plot::line_chart(
            &force_chart(name, title, unit, &rows),
            &dir.join(format!("{name}.svg")),
            &dir.join(format!("{name}.png")),
        )?;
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
    let mut report = report_md(&curves, &eqs, &table, &st, wall);
    report.push_str(&convergence_md(&summary.table1_convergence));
    write_atomic(&dir.join("report.md"), report.as_bytes())?;
    tick();
    pb.finish_and_clear();
    Ok(summary)
}

/// Half a unit in the last of `digits` printed significant digits, relative to `printed`.
pub fn printed_tolerance(printed: f64, digits: i32) -> f64 {
    let e = printed.abs().log10().floor() as i32;
    0.5 * 10f64.powi(e - digits + 1) / printed.abs()
}

fn verdict(printed: f64, ours: Option<f64>, tol: f64, anchor: Option<&str>) -> String {
    let link = |a: &str| format!("[errata](docs/errata.md#{a})");
    match ours {
        None => "not computed (needs slender-body theory)".into(),
        Some(o) => {
            let rel = ((o - printed) / printed).abs();
            if rel <= tol {
                "agrees (to the printed digits)".into()
            } else if rel <= 0.03 {
                let see = anchor.map_or(String::new(), |a| format!("; see {}", link(a)));
                format!("agrees to {:.1}% (not to the printed digits{see})", 100.0 * rel)
            } else {
                match anchor {
                    Some(a) => format!("differs: see {}", link(a)),
                    None => "differs".into(),
                }
            }
        }
    }
}

fn rel_str(printed: f64, ours: Option<f64>) -> String {
    ours.map_or("—".into(), |o| format!("{:+.2e}", (o - printed) / printed))
}

/// report.md: every number the paper prints that we compute, ours beside it.
pub fn report_md(
    curves: &[FCurve],
    eqs: &[EquationRow],
    table: &[Table1Entry],
    st: &Stiffness,
    wall: f64,
) -> String {
    let mut s = String::new();
    let alpha_n = NORMAL.helix().map(|h| h.pitch_angle().abs()).unwrap_or(f64::NAN);
    let l_over_r = NORMAL.helix().map(|h| h.length() / h.radius()).unwrap_or(f64::NAN);
    let sbt = table.iter().any(|e| e.ratio.is_some());
    let _ = writeln!(s, "# Kim & Powers (2005), reproduced by flexhelix\n");
    let _ = writeln!(
        s,
        "Generated by `flexhelix reproduce` in **{wall:.2} s** of wall time (measured in this run, up to writing this file). \
         Every \"ours\" number below comes from the rod solver (`Problem::solve`) or from arithmetic on the stated inputs; \
         printed values appear only beside them. Sign conventions: K is the force of the fluid on the filament; axial flow \
         is fluid streaming at +v z past the clamped filament; rotation is omega z with the fluid at rest.\n"
    );
    if !sbt {
        let _ = writeln!(
            s,
            "**Slender-body theory is not available in this build**: Table I, the SBT curves of Figs. 5-6 and the SBT \
             stiffness values are left empty in the CSV files and `null` in `summary.json`; no number stands in for them.\n"
        );
    }

    let _ = writeln!(s, "## What the figures hold fixed\n");
    let _ = writeln!(
        s,
        "The captions of Figs. 3, 4, 7 and 8 name \"a helix with four turns, R = 0.22 um, and P = 2.4 um\", which is a \
         single pitch angle (alpha = {:.4} rad) and L/R = {:.2}. A curve in alpha needs something else held fixed; \
         Sec. III A says it: \"Figures 3 and 4 show the dependence of f_t and f_r on alpha ... for the case of L/R = 50\". \
         So the figures hold **L/R = 50** fixed (R = 0.22 um, L = 11 um) while alpha runs over (0, pi/2) and the number of \
         turns (L/R) sin(alpha)/(2 pi) varies from 0 to 7.96; the captions' normal helix (four turns, L/R = 50.4) is the point \
         alpha = {:.4} rad of that family to within 1% in L/R. We use L/R = 50 exactly for all four figures (Figs. 7 and 8 \
         have the same caption). f does not depend on eta, a or A (RFT coefficients enter only through zeta_perp/zeta_par = 2); \
         the sweeps use a = R/1000 so that the tightest coils of the grid do not overlap, and C = A.\n",
        alpha_n, l_over_r, alpha_n
    );
    let _ = writeln!(s, "## Figures\n");
    let _ = writeln!(s, "| figure | what | files |\n| --- | --- | --- |");
    for c in curves {
        let f = c.figure;
        let n = f.name();
        let _ = writeln!(
            s,
            "| {n} | {} vs alpha, {} ({} points; solid: solver, dotted: {}) | [{n}.csv]({n}.csv), [{n}.svg]({n}.svg), [{n}.png]({n}.png) |",
            f.symbol(),
            f.definition(),
            c.rows.len(),
            f.leading_text()
        );
    }
    let _ = writeln!(
        s,
        "| fig5 | K (n, b, t) / (R eta omega) vs s/L, normal helix (a = 0.01 um, four turns) rotating{} | [fig5.csv](fig5.csv), [fig5.svg](fig5.svg), [fig5.png](fig5.png) |",
        if sbt { "" } else { "; RFT only" }
    );
    let _ = writeln!(
        s,
        "| fig6 | K (n, b, t) / (eta v) vs s/L, close coil (R = 0.6 um, P = 0.5 um, 11.5 turns) in axial flow{} | [fig6.csv](fig6.csv), [fig6.svg](fig6.svg), [fig6.png](fig6.png) |\n",
        if sbt { "" } else { "; RFT only" }
    );
    for c in curves {
        let near = c.rows.iter().min_by(|a, b| (a[0] - alpha_n).abs().total_cmp(&(b[0] - alpha_n).abs()));
        if let Some(r) = near {
            let _ = writeln!(
                s,
                "- {}: at alpha = {:.4} rad (the grid point nearest the normal helix) {} = {} (leading order {}).",
                c.figure.name(),
                r[0],
                c.figure.symbol(),
                sig(r[1]),
                sig(r[2])
            );
        }
    }
    let _ = writeln!(s);

    let _ =
        writeln!(s, "## Printed formulas at the figures' parameters (alpha = {alpha_n:.4} rad, L/R = 50)\n");
    let _ = writeln!(
        s,
        "| equation | quantity | printed formula | ours (solver) | relative difference | expected | verdict |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- |");
    for e in eqs {
        let rel = (e.ours - e.printed) / e.printed;
        let tol = if e.order == "exact" { 1e-9 } else { 3.0 / FIG_L_OVER_R };
        let v = if rel.abs() <= tol {
            if e.order == "exact" { "agrees".to_string() } else { "agrees to O(R/L), as printed".to_string() }
        } else {
            match e.anchor {
                Some(a) => format!("differs: see [errata](docs/errata.md#{a})"),
                None => "differs".into(),
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:+.2e} | {} | {} |",
            e.equation,
            e.quantity,
            sig6(e.printed),
            sig6(e.ours),
            rel,
            e.order,
            v
        );
    }
    let _ = writeln!(
        s,
        "\nEq. (27) as printed, dz/L = (chi_a E^2 R / A) f_f, is not dimensionless; Eq. (30) and our f_f carry R^2 \
         ([errata](docs/errata.md#eq-27)). Eq. (A37) prints dz/L = (w R^2 L / 2A) f_w while Fig. 8 has f_w -> 1/2; the \
         solver gives dz/L -> w R^2 L / (2A), so A37's extra 1/2 is a misprint ([errata](docs/errata.md#eq-a37)).\n"
    );

    let _ = writeln!(s, "## Table I: dz_SBT / dz_RFT\n");
    let _ = writeln!(
        s,
        "| flow | coil | rft_lambda | printed | ours | relative difference | dz_RFT (m) | segments | verdict |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for e in table {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            e.flow,
            e.coil,
            e.rft_lambda,
            e.printed,
            e.ratio.map_or("—".into(), |r| format!("{r:.4}")),
            rel_str(e.printed, e.ratio),
            sig(e.dz_rft),
            e.segments.map_or("—".into(), |n| n.to_string()),
            verdict(e.printed, e.ratio, printed_tolerance(e.printed, 4), Some("table-i"))
        );
    }
    let _ = writeln!(
        s,
        "\nRFT extensions are at v = 10 um/s or 100 Hz with A = 1e-24 N m^2 (the ratio depends on neither). {}\n",
        match table.iter().find_map(|e| e.collocation.clone()) {
            Some(c) => format!(
                "Slender-body theory: {c} collocation, tangent segments, N chosen inside the stable range (segment \
                 length near 4a), as `model = \"sbt\"` does. One-point collocation is discretisation-sensitive at the \
                 percent level ([errata](docs/errata.md#table-i), docs/sbt.md); the printed ratios are matched to 3% by \
                 the turn reading of lambda only, while the radian reading printed below Eq. (11) is 30% off."
            ),
            None => String::new(),
        }
    );

    let _ = writeln!(s, "## Bending stiffness and small parameters (Secs. I, III C, III D)\n");
    let _ = writeln!(
        s,
        "| quantity | printed | ours | relative difference | verdict | note |\n| --- | --- | --- | --- | --- | --- |"
    );
    for r in st.rows.iter().filter(|r| r.quantity != "berg_bound_reading") {
        let v = match r.printed {
            None => "derived (not printed)".to_string(),
            Some(p) => verdict(p, r.ours, r.tolerance, r.anchor),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.quantity,
            r.printed.map_or("—".into(), sig),
            r.ours.map_or("—".into(), sig),
            r.printed.map_or("—".into(), |p| rel_str(p, r.ours)),
            v,
            r.note
        );
    }
    let explain = berg_explanations(&st.berg_readings);
    let _ = writeln!(s, "\n### The Berg bound, A >= 1.0e-24 N m^2\n");
    let _ = writeln!(
        s,
        "With the stated inputs (left-handed normal helix R = 0.22 um, P = 2.4 um, four turns, a = 0.01 um, \
         eta = 1e-3 Pa s, 100 Hz = 2 pi 100 rad/s, |dz| < 0.2 um) RFT gives A >= {} N m^2 (lambda = 2 pi R/sin alpha) or \
         {} N m^2 (lambda = R/sin alpha): {:.1} and {:.1} times the printed 1.0e-24 \
         ([errata](docs/errata.md#berg-bound)). Eq. (29) at leading order gives {} N m^2 (for whole turns the exact f_r \
         equals cot(alpha): the O(R/L) end terms vanish). The filament would have to be {:.2} um long ({:.2} turns; exact \
         bound there {} N m^2) for the stated inputs to give 1.0e-24. R^2 in place of R^3 is ruled out by dimensions. Every combination of the \
         other candidate readings (dz scales as omega / ln(lambda/a), so these are the exact solve rescaled):\n",
        sig(st.berg_rft_turn),
        sig(st.berg_rft_radian),
        st.berg_rft_turn / printed::BERG_BOUND,
        st.berg_rft_radian / printed::BERG_BOUND,
        sig(st.berg_leading),
        st.berg_length_for_printed * 1e6,
        st.berg_turns_for_printed,
        sig(st.berg_short_bound)
    );
    if let Some(b) = st.berg_sbt {
        let _ = writeln!(
            s,
            "Slender-body theory gives {} N m^2 (SBT/RFT = {:.3}): \"the same bound\" as RFT, as the paper says, \
             and so also {:.1} times the printed number.\n",
            sig(b),
            b / st.berg_rft_turn,
            b / printed::BERG_BOUND
        );
    }
    let _ = writeln!(s, "| reading | A_min (N m^2) | / printed |\n| --- | --- | --- |");
    for r in &st.berg_readings {
        let _ =
            writeln!(s, "| {} | {} | {:.3} |", r.description, sig(r.bound), r.bound / printed::BERG_BOUND);
    }
    if explain.is_empty() {
        let _ = writeln!(s, "\nNone of these readings reproduces 1.0e-24 to the printed two digits.\n");
    } else {
        let _ = writeln!(s, "\nReadings that give 1.0e-24 to the printed two digits (|ratio - 1| < 0.05):\n");
        for r in &explain {
            let _ = writeln!(s, "- {}: {} N m^2", r.description, sig(r.bound));
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "### Hoshikawa and Kamiya\n");
    let _ = writeln!(
        s,
        "The paper prints A_RFT = 1.4e-23 N m^2 but not the slope it came from. Extension is linear in v and in 1/A, so the \
         printed A_RFT fixes the slope: s = dz/v = {} s with lambda = 2 pi R/sin alpha ({} s with lambda = R/sin alpha; \
         {} s from the leading-order Eq. (28)). Slender-body theory applied to the same slope gives A_SBT = A_RFT x \
         (dz_SBT/dz_RFT) for the close coil in axial flow: {} (printed 3.2e-24; Table I's printed 0.2362 x 1.4e-23 = 3.3e-24).\n",
        sig(st.hk_slope_turn),
        sig(st.hk_slope_radian),
        sig(st.hk_slope_leading),
        st.hk_sbt.map_or("not computed in this build".to_string(), |a| format!("{} N m^2", sig(a)))
    );
    let _ = writeln!(
        s,
        "### Small parameters\n\nField estimate R^2 chi_a E^2 / A = {} (printed 0.02); Washizu's dipole gives chi_a = {} C m/V \
         (printed 5e-25). The introduction's eta v R^2 L / A = {}, i.e. {:.1}%, not \"a fraction of a percent\" \
         ([errata](docs/errata.md#small-parameter)).\n",
        sig(st.field_estimate),
        sig(st.washizu_chi),
        sig(st.small_parameter),
        100.0 * st.small_parameter
    );
    let _ = writeln!(s, "## Files\n");
    let _ = writeln!(
        s,
        "`summary.json` (machine-readable summary), `table1.csv`, `stiffness.csv`, and for each of fig3-fig8 a CSV with the \
         plotted data, an SVG and an 800x600 PNG."
    );
    s
}

/// Six significant digits.
fn sig6(x: f64) -> String {
    format!("{x:.6e}")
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
        let n_close = *flexhelix::sbt::stable_segment_range(&shape, close.filament_radius()).unwrap().start();
        let sbt = sbt_inputs([Some(120), Some(n_close)], Collocation::Point, &|| ()).unwrap();
        assert_eq!(sbt.axial_close.as_ref().unwrap().segments, n_close);
        for (flow, coil) in [("axial", "open"), ("rotational", "open")] {
            let p = table1_problem(flow, coil, RftLambda::Turn).unwrap();
            let (k, n) = p.sbt_force_density(Some(120), Collocation::Point).unwrap();
            let ours = sbt.get(flow, coil).unwrap();
            assert_eq!(n, ours.segments);
            for j in 0..n {
                let s = (j as f64 + 0.5) / n as f64 * p.helix.length();
                let (a, b) = (k.lab(&p.helix, s), ours.density.lab(&p.helix, s));
                for i in 0..3 {
                    assert!((a[i] - b[i]).abs() <= 1e-12 * flexhelix::vec3::norm(a), "{flow} {coil} {j}");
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
