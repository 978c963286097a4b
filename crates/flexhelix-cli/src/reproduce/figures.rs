//! Figures 3-8: f against alpha (Figs. 3, 4, 7, 8) and the force densities along s (Figs. 5, 6),
//! with their charts.

use super::*;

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
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "f_t",
            FigureF::Rotation => "f_r",
            FigureF::Field => "f_f",
            FigureF::Weight => "f_w",
        }
    }
    pub(crate) fn load(self) -> LoadCase {
        let z = [0.0, 0.0, 1.0];
        match self {
            FigureF::AxialFlow => LoadCase::AxialFlow { speed: 10e-6 },
            FigureF::Rotation => LoadCase::Rotation { angular_velocity: BERG_OMEGA },
            FigureF::Field => LoadCase::Field { field: 1e6, susceptibility_anisotropy: 5e-25, direction: z },
            FigureF::Weight => LoadCase::Weight { force_per_length: 1e-9, direction: z },
        }
    }
    pub(crate) fn caption(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "Fig. 3: axial flow, RFT",
            FigureF::Rotation => "Fig. 4: rotation, RFT",
            FigureF::Field => "Fig. 7: field along the axis",
            FigureF::Weight => "Fig. 8: force per length w z",
        }
    }
    pub(crate) fn definition(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "dz/L = zeta_par v R^2 L f_t / A (Eq. 25)",
            FigureF::Rotation => "dz/L = zeta_par omega R^3 L f_r / A (Eq. 26)",
            FigureF::Field => "dz/L = chi_a E^2 R^2 f_f / A (Eq. 27 with R^2)",
            FigureF::Weight => "dz/L = w R^2 L f_w / A (A37 without the 1/2)",
        }
    }
    pub(crate) fn leading_text(self) -> &'static str {
        match self {
            FigureF::AxialFlow => "f_t = 1",
            FigureF::Rotation => "f_r = cot alpha",
            FigureF::Field => "f_f = 2 cos alpha",
            FigureF::Weight => "f_w = 1/2",
        }
    }
    pub(crate) fn legend(self) -> LegendPosition {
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
        Ok(Problem::new(helix, LinearRod::isotropic(A_REF)?, self.load()).with_viscosity(VISCOSITY))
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
    pub(crate) fn at_segment(&self, helix: &Helix, j: usize) -> Vec3 {
        self.density.lab(helix, (j as f64 + 0.5) / self.segments as f64 * helix.length())
    }
    /// The same forces times `k` (linearity in the load).
    pub(crate) fn scaled(&self, k: f64) -> Self {
        SbtForces { density: self.density.scaled(k), ..self.clone() }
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

pub(crate) fn hydro_problem(
    spec: HelixSpec,
    load: LoadCase,
    rft_lambda: RftLambda,
) -> anyhow::Result<Problem> {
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

/// The caption of an f(alpha) figure (report.md; not drawn in the image).
pub(crate) fn f_caption(fig: FigureF) -> String {
    format!(
        "{}: {} against the pitch angle alpha at L/R = {}; solid: the rod solver (all orders in R/L), \
         dotted: leading order in R/L, {}.",
        fig.caption(),
        fig.symbol(),
        FIG_L_OVER_R,
        fig.leading_text()
    )
}

pub(crate) fn f_chart(curve: &FCurve) -> Chart {
    let fig = curve.figure;
    let series = vec![
        Series::line(
            "exact (all orders in R/L)",
            curve.rows.iter().map(|r| (r[0], r[1])).collect(),
            LineStyle::Solid,
            PALETTE[0],
        ),
        Series::line(
            format!("leading order in R/L: {}", fig.leading_text()),
            curve.rows.iter().map(|r| (r[0], r[2])).collect(),
            LineStyle::Dashed,
            PALETTE[2],
        ),
    ];
    // The exact curve sets the range; the leading-order line (cot alpha diverges at 0) is clipped.
    let (lo, hi) = plot::fit_range(curve.rows.iter().map(|r| r[1]).chain([0.0]), Scale::Linear);
    let mut chart = Chart::new(
        Axis::linear("pitch angle \u{3b1} (rad)").range(0.0, 0.5 * PI),
        Axis::linear(format!("{} (dimensionless)", fig.symbol())).range(lo, hi),
        series,
    );
    chart.legend = fig.legend();
    chart.caption = f_caption(fig);
    chart
}

/// The caption of a force-density figure (report.md; not drawn in the image).
pub(crate) fn force_caption(name: &str, title: &str, rows: &[(f64, Option<Vec3>, Vec3)]) -> String {
    let sbt = rows.iter().all(|r| r.1.is_some());
    format!(
        "{}: {title}. Frame components K1 (normal n), K2 (binormal b), K3 (tangent t) of the force per \
         length against s/L; {}",
        name.replace("fig", "Fig. "),
        if sbt {
            "solid with markers: slender-body theory (one value per segment), dashed: resistive-force theory."
        } else {
            "dashed: resistive-force theory (no slender-body values in this build)."
        }
    )
}

pub(crate) fn force_chart(name: &str, title: &str, unit: &str, rows: &[(f64, Option<Vec3>, Vec3)]) -> Chart {
    let labels = ["K1 (n)", "K2 (b)", "K3 (t)"];
    let mut series = Vec::new();
    let sbt = rows.iter().all(|r| r.1.is_some());
    for c in 0..3 {
        if sbt {
            let s = Series::line(
                format!("SBT {}", labels[c]),
                rows.iter().filter_map(|r| r.1.map(|k| (r.0, k[c]))).collect(),
                LineStyle::Solid,
                PALETTE[c + 1],
            );
            // One value per segment: discrete, so marked where they are few enough to see.
            series.push(if rows.len() <= 60 { s.with_marker(Marker::ALL[c]) } else { s });
        }
        series.push(Series::line(
            format!("RFT {}", labels[c]),
            rows.iter().map(|r| (r.0, r.2[c])).collect(),
            LineStyle::Dashed,
            PALETTE[c + 1],
        ));
    }
    let values = rows.iter().flat_map(|r| r.2.into_iter().chain(r.1.into_iter().flatten()));
    let (lo, hi) = plot::fit_range(values, Scale::Linear);
    let mut chart = Chart::new(
        Axis::linear("arc length s/L").range(0.0, 1.0),
        Axis::linear(format!("K / ({unit})")).range(lo, hi),
        series,
    );
    // Six entries beside the plot, so the curves keep the whole panel.
    chart.legend = LegendPosition::OutsideRight;
    chart.caption = force_caption(name, title, rows);
    chart
}
