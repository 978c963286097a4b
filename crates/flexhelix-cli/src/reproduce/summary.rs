//! summary.json.

use super::*;

#[derive(Debug, Serialize)]
pub struct Summary {
    pub table1: Table1Summary,
    /// Table I against the segment counts, both lambda readings and both collocation rules.
    pub table1_convergence: Vec<ConvergenceRow>,
    /// Table I converged (Keller-Rubinow), one row per end treatment (empty without the
    /// slender-body parts).
    pub table1_converged: Vec<ConvergedRow>,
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
