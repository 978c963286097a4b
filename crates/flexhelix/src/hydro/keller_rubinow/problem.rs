//! A Keller–Rubinow problem: centreline, radius profile, viscosity and resolution.

use super::KrError;
use super::curve::{ArcLengthCurve, Curve};
use super::ends::Ends;
use super::operator::Operator;
use super::panels::{self, Panel};
use crate::error::InvalidParameter;
use crate::geometry::Shape;
use crate::numerics::vec3::Vec3;
use std::sync::Arc;

/// Default target accuracy of the automatic resolution: relative change of the normalised
/// resistance matrix under refinement.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Mean node spacing h/q the automatic resolution keeps to where it can (graded end panels
/// start at this length), in filament radii: the discrete spectrum stays positive above ~5 a.
const AUTO_SPACING_OVER_RADIUS: f64 = 5.0;
/// Panel length of the automatic resolution, in units of the radius of curvature 1/kappa.
const H_CURVATURE: f64 = 1.0;
/// ... of the closest approach of non-neighbouring parts (a helix's next turn).
const H_NEIGHBOUR: f64 = 1.0;
/// ... of the filament length.
const H_LENGTH: f64 = 0.25;

/// Resolution actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// Panels of the interior run (between the graded end regions; all panels for a closed loop
    /// or spheroidal ends).
    pub panels: usize,
    /// Gauss–Legendre nodes per panel.
    pub order: usize,
    /// Chosen by the automatic rule (not given by the user).
    pub automatic: bool,
}

/// What a problem's centreline is given as.
#[derive(Debug, Clone)]
enum Source {
    Shape(Shape),
    Curve(Arc<dyn ArcLengthCurve>),
}

/// Builder of [`KrProblem`].
#[derive(Debug, Clone)]
pub struct KrProblemBuilder {
    source: Source,
    radius: f64,
    viscosity: f64,
    ends: Option<Ends>,
    panels: Option<usize>,
    order: Option<usize>,
    tolerance: f64,
}

impl KrProblemBuilder {
    /// End treatment of an open filament (ignored for closed loops). Default: caps of 5 a.
    pub fn ends(mut self, ends: Ends) -> Self {
        self.ends = Some(ends);
        self
    }
    /// Number of interior panels (overrides the automatic choice).
    pub fn panels(mut self, panels: usize) -> Self {
        self.panels = Some(panels);
        self
    }
    /// Gauss–Legendre nodes per panel (overrides the automatic choice).
    pub fn order(mut self, order: usize) -> Self {
        self.order = Some(order);
        self
    }
    /// Target accuracy of the automatic resolution (default 1e-8).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    pub fn build(self) -> Result<KrProblem, KrError> {
        InvalidParameter::positive("filament_radius", self.radius, " m")?;
        InvalidParameter::positive("viscosity", self.viscosity, " Pa s")?;
        if !(1e-12..=1e-2).contains(&self.tolerance) {
            return Err(KrError::BadTolerance { value: self.tolerance });
        }
        let curve = Arc::new(match &self.source {
            Source::Shape(shape) => Curve::from_shape(shape, self.radius)?,
            Source::Curve(c) => Curve::general(c.clone(), self.radius)?,
        });
        let length = curve.length();
        let closed = curve.closed();
        let ends = if closed { None } else { Some(self.ends.unwrap_or(Ends::default_cap(self.radius))) };
        if let Some(e) = ends {
            e.validate(length, self.radius)?;
        }
        let cap = ends.and_then(|e| e.cap());
        let order = match self.order {
            Some(q) => q,
            None => auto_order(self.tolerance),
        };
        let (interior, automatic) = match self.panels {
            Some(n) => {
                let min = if closed { 4 } else { 1 };
                if n < min {
                    return Err(KrError::BadPanels {
                        panels: n,
                        reason: format!(
                            "at least {min} panels are needed for a{} filament",
                            if closed { " closed" } else { "n open" }
                        ),
                    });
                }
                (n, false)
            }
            None => (auto_panels(&curve, self.radius, cap, order), self.order.is_none()),
        };
        let min_graded = panels::MIN_SPACING_OVER_RADIUS * self.radius * order as f64;
        let (panel_list, run) = panels::layout(length, cap, interior, curve.knots(), min_graded);
        panels::check(
            &panel_list,
            order,
            self.radius,
            cap.is_some(),
            &format!("panels = {interior}, order = {order}"),
        )?;
        let op = Operator::new(curve.clone(), self.radius, ends, order, panel_list, run);
        if !curve.screw_symmetric() {
            let gap = op.closest_non_local(2.0 * std::f64::consts::PI * self.radius);
            if gap < 2.0 * self.radius {
                return Err(KrError::BadPolyline {
                    reason: format!(
                        "the spline comes within {gap:e} m of itself, less than the filament diameter {:e} m",
                        2.0 * self.radius
                    ),
                });
            }
        }
        Ok(KrProblem {
            op: Arc::new(op),
            viscosity: self.viscosity,
            resolution: Resolution { panels: interior, order, automatic },
            source: self.source,
            tolerance: self.tolerance,
        })
    }
}

/// Order of the automatic resolution for a tolerance.
fn auto_order(tolerance: f64) -> usize {
    // Measured (docs/sbt.md, "Keller–Rubinow: convergence"): error ~ C rho^-q.
    (2.0 - tolerance.log10()).round().clamp(6.0, 16.0) as usize
}

/// Interior panel count of the automatic resolution.
fn auto_panels(curve: &Curve, radius: f64, cap: Option<f64>, order: usize) -> usize {
    let length = curve.length();
    let mut h = H_LENGTH * length;
    let kappa = curve.max_curvature();
    if kappa > 0.0 {
        h = h.min(H_CURVATURE / kappa);
    }
    if let Some(d) = curve.neighbour_distance() {
        h = h.min(H_NEIGHBOUR * d);
    }
    h = h.max(AUTO_SPACING_OVER_RADIUS * radius * order as f64);
    let span = length - 2.0 * cap.unwrap_or(0.0);
    let min = if curve.closed() { 4 } else { 1 };
    ((span / h).ceil() as usize).max(min)
}

/// A Keller–Rubinow problem, discretised.
#[derive(Debug, Clone)]
pub struct KrProblem {
    pub(crate) op: Arc<Operator>,
    viscosity: f64,
    resolution: Resolution,
    source: Source,
    tolerance: f64,
}

impl KrProblem {
    /// Problem for `shape` (helix, straight rod, ring, or polyline through a spline) of filament
    /// radius `radius` (m) in a fluid of `viscosity` (Pa s).
    pub fn builder(shape: Shape, radius: f64, viscosity: f64) -> KrProblemBuilder {
        Self::builder_from(Source::Shape(shape), radius, viscosity)
    }

    /// Problem for an open centreline given by the caller (e.g. the deformed rod,
    /// `rod::nonlinear::KrDrag`); it takes the dense solver. Same options as [`Self::builder`].
    pub fn builder_for_curve(
        curve: Arc<dyn ArcLengthCurve>,
        radius: f64,
        viscosity: f64,
    ) -> KrProblemBuilder {
        Self::builder_from(Source::Curve(curve), radius, viscosity)
    }

    fn builder_from(source: Source, radius: f64, viscosity: f64) -> KrProblemBuilder {
        KrProblemBuilder {
            source,
            radius,
            viscosity,
            ends: None,
            panels: None,
            order: None,
            tolerance: DEFAULT_TOLERANCE,
        }
    }

    /// The same problem with 1.5 x the interior panels and 4 more nodes per panel: the reference
    /// for an error estimate.
    pub fn refined(&self) -> Result<KrProblem, KrError> {
        let mut b = KrProblem::builder_from(self.source.clone(), self.radius(), self.viscosity)
            .panels((self.resolution.panels * 3).div_ceil(2))
            .order((self.resolution.order + 4).min(panels::MAX_ORDER))
            .tolerance(self.tolerance);
        if let Some(e) = self.ends() {
            b = b.ends(e);
        }
        b.build()
    }

    /// The shape the problem was built from (None for a caller's [`ArcLengthCurve`]).
    pub fn shape(&self) -> Option<&Shape> {
        match &self.source {
            Source::Shape(s) => Some(s),
            Source::Curve(_) => None,
        }
    }
    pub fn length(&self) -> f64 {
        self.op.length()
    }
    /// Filament radius a (the largest radius of a tapered filament).
    pub fn radius(&self) -> f64 {
        self.op.radius
    }
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }
    /// End treatment (None for a closed loop).
    pub fn ends(&self) -> Option<Ends> {
        self.op.ends
    }
    pub fn closed(&self) -> bool {
        self.op.closed()
    }
    pub fn resolution(&self) -> Resolution {
        self.resolution
    }
    pub fn panels(&self) -> &[Panel] {
        &self.op.panels
    }
    /// Panel breakpoints 0 = s_0 < ... < s_P = L: where the force density is only continuous
    /// to panel accuracy (a rod mesh should have nodes there).
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self.op.panels.iter().map(|p| p.start).collect();
        b.push(self.length());
        b
    }
    /// Arc length of every node (panel by panel, q per panel).
    pub fn nodes(&self) -> &[f64] {
        &self.op.nodes.s
    }
    /// Position of every node.
    pub fn node_positions(&self) -> &[Vec3] {
        &self.op.nodes.r
    }
    /// Unit tangent at every node.
    pub fn node_tangents(&self) -> &[Vec3] {
        &self.op.nodes.t
    }
    /// Quadrature weight of every node (Int f ds ~ Sum w_i f(s_i)).
    pub fn node_weights(&self) -> &[f64] {
        &self.op.nodes.w
    }
    /// Local radius a(s) at every node.
    pub fn node_radii(&self) -> Vec<f64> {
        self.op.nodes.a2.iter().map(|a2| a2.sqrt()).collect()
    }
    /// Centreline position at arc length s.
    pub fn position(&self, s: f64) -> Vec3 {
        self.op.curve.position(s)
    }
    /// Unit tangent at arc length s.
    pub fn tangent(&self, s: f64) -> Vec3 {
        self.op.curve.tangent(s)
    }
}
