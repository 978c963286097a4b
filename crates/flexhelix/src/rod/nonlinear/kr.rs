//! Keller-Rubinow/Johnson slender-body theory ([`crate::hydro::keller_rubinow`]) re-solved on
//! the deformed centreline, through the nonlocal seam [`NonlocalHydro`], and its rotlet couple
//! N = -4 pi mu a(s)^2 (Omega . d3) d3 as a local torque ([`RotletTorque`]).
//!
//! At every evaluation the deformed centreline (the rod's own interpolant of r(s) and d3(s)) is
//! a [`ArcLengthCurve`]; the Keller-Rubinow problem on it keeps the panels, order and ends of
//! the rest shape's problem, so the node arc lengths do not move with the shape. The force
//! density at the rod's collocation nodes is the panel interpolant of the nodal solution
//! (spectrally accurate inside a panel). The leading-order operator separates force from spin,
//! so the rotlet is local in the spin Omega . d3 and enters the rod as an analytic local load.

use super::NonlinearError;
use super::collocation::{Mesh, State};
use super::hydro::{NonlocalHydro, ShapeView};
use super::loads::{LocalLoad, LocalValue, Node, Scaling};
use super::rest::{RestCurve, RestShape};
use super::rotation;
use crate::geometry::{CurveDiscretisation, Shape};
use crate::hydro::keller_rubinow::{
    ArcLengthCurve, Ends, KrError, KrProblem, KrSolution, KrSolver, Resolution,
};
use crate::hydro::rft::Rft;
use crate::numerics::vec3::{Vec3, add, dot, scale};
use std::f64::consts::PI;
use std::sync::Arc;

/// The rest shape as a [`Shape`] of the hydrodynamic models (unplaced: only its resolution is
/// taken from it).
pub(crate) fn rest_shape(rest: &RestShape) -> Shape {
    match rest.curve() {
        RestCurve::Helix(h) => Shape::Helix { helix: *h, discretisation: CurveDiscretisation::Tangent },
        RestCurve::Straight { length, .. } => Shape::Straight { length: *length },
    }
}

/// The deformed centreline of one rod state, owned (the Keller-Rubinow operator keeps it).
#[derive(Debug)]
struct DeformedCentreline {
    mesh: Mesh,
    state: State,
    /// The rod's length unit (m): s / unit is the mesh coordinate.
    unit: f64,
    length: f64,
}

impl ArcLengthCurve for DeformedCentreline {
    fn length(&self) -> f64 {
        self.length
    }
    fn position(&self, s: f64) -> Vec3 {
        let y = self.state.interpolate(&self.mesh, s / self.unit);
        [y[0] * self.unit, y[1] * self.unit, y[2] * self.unit]
    }
    /// d3 (= r' for the unshearable rod).
    fn tangent(&self, s: f64) -> Vec3 {
        let y = self.state.interpolate(&self.mesh, s / self.unit);
        rotation::frame(rotation::normalized([y[3], y[4], y[5], y[6]]))[2]
    }
}

/// Keller-Rubinow slender-body theory on the deformed centreline: the problem of the rest
/// shape fixes the end treatment and the resolution (panels, order), and at every Newton
/// iterate the deformed problem with that resolution is solved densely for the velocities of
/// the deformed centreline points (no spin: the leading-order force does not depend on it).
#[derive(Debug, Clone)]
pub struct KrDrag {
    viscosity: f64,
    filament_radius: f64,
    length: f64,
    ends: Ends,
    resolution: Resolution,
    surrogate: Rft,
}

impl KrDrag {
    /// The drag of an open filament whose rest shape has the Keller-Rubinow problem `rest`;
    /// `surrogate` stands in for the Jacobian (e.g. `Rft::slender`).
    ///
    /// # Errors
    /// [`KrError::BadEnds`] for a closed loop (the rod is open).
    pub fn new(rest: &KrProblem, surrogate: Rft) -> Result<Self, NonlinearError> {
        let ends = rest.ends().ok_or_else(|| KrError::BadEnds {
            name: "ends",
            value: f64::NAN,
            reason: "the rod is an open filament; a closed loop has no ends".into(),
        })?;
        Ok(KrDrag {
            viscosity: rest.viscosity(),
            filament_radius: rest.radius(),
            length: rest.length(),
            ends,
            resolution: rest.resolution(),
            surrogate,
        })
    }

    /// Panels and order of every deformed problem.
    pub fn resolution(&self) -> Resolution {
        self.resolution
    }

    /// The rotlet couple of the filament turning rigidly at `omega` per unit load parameter.
    pub fn rotlet(&self, omega: Vec3) -> RotletTorque {
        RotletTorque {
            viscosity: self.viscosity,
            filament_radius: self.filament_radius,
            length: self.length,
            ends: self.ends,
            omega,
            scaling: Scaling::Linear,
        }
    }

    /// The Keller-Rubinow problem on the deformed centreline of `shape`.
    ///
    /// # Errors
    /// The problem's own (a deformed shape too tightly curved for the radius, self-approach).
    pub fn problem_on(&self, shape: &ShapeView<'_>) -> Result<KrProblem, NonlinearError> {
        let curve = DeformedCentreline {
            mesh: shape.mesh.clone(),
            state: shape.state.clone(),
            unit: shape.model.units.len,
            length: shape.length(),
        };
        Ok(KrProblem::builder_for_curve(Arc::new(curve), self.filament_radius, self.viscosity)
            .ends(self.ends)
            .panels(self.resolution.panels)
            .order(self.resolution.order)
            .build()?)
    }

    /// The solution on the deformed centreline for the velocities `velocity(s, r)`.
    ///
    /// # Errors
    /// As [`KrDrag::problem_on`], and the solver's.
    pub fn solve_on(
        &self,
        shape: &ShapeView<'_>,
        velocity: &dyn Fn(f64, Vec3) -> Vec3,
    ) -> Result<KrSolution, NonlinearError> {
        let problem = self.problem_on(shape)?;
        Ok(KrSolver::dense(&problem)?.solve_velocity_field(velocity, |_, _| 0.0)?)
    }
}

impl NonlocalHydro for KrDrag {
    fn force_density(
        &self,
        shape: &ShapeView<'_>,
        velocity: &dyn Fn(f64, Vec3) -> Vec3,
    ) -> Result<Vec<Vec3>, NonlinearError> {
        let sol = self.solve_on(shape, velocity)?;
        Ok(shape.node_arc_lengths().into_iter().map(|s| sol.force_density_at(s)).collect())
    }
    fn surrogate(&self) -> Rft {
        self.surrogate
    }
}

/// The rotlet couple of Keller-Rubinow theory on the deformed rod turning rigidly at Omega
/// (per unit load parameter): N = -4 pi mu a(s)^2 (Omega . d3) d3, a(s) from the end
/// treatment (module docs of [`crate::hydro::keller_rubinow`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotletTorque {
    pub viscosity: f64,
    pub filament_radius: f64,
    pub length: f64,
    pub ends: Ends,
    pub omega: Vec3,
    pub scaling: Scaling,
}

impl LocalLoad for RotletTorque {
    fn add_to(&self, lambda: f64, node: &Node, out: &mut LocalValue) {
        let (g, dg) = self.scaling.factor(lambda);
        let c =
            4.0 * PI * self.viscosity * self.ends.radius_squared(self.filament_radius, self.length, node.s);
        let (w, t) = (self.omega, node.d[2]);
        let wt = dot(w, t);
        let n1 = scale(-c * wt, t);
        out.n = add(out.n, scale(g, n1));
        out.dn_dlambda = add(out.dn_dlambda, scale(dg, n1));
        // dN/dd3 = -c [(Omega . d3) I + d3 Omega^T].
        for i in 0..3 {
            for j in 0..3 {
                let delta = if i == j { 1.0 } else { 0.0 };
                out.dn_dd[2][i][j] -= g * c * (wt * delta + t[i] * w[j]);
            }
        }
    }
    fn is_conservative(&self) -> bool {
        false
    }
}
