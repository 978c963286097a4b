//! Equations printed in closed form, evaluated at the figures' parameters.

use super::*;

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
            load: LoadCase::EndForce {
                force: 1e-12,
                line_of_action: line,
                direction: [0.0, 0.0, 1.0],
                moment: [0.0; 3],
            },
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
