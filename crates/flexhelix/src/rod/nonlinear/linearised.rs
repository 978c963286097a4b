//! The paper's linear theory on the nonlinear rod's discretisation: the loads on the undeformed
//! configuration, first order in the load. It serves rest shapes the exact linear propagator
//! does not take (the straight rod) and is the small-load limit of [`NonlinearRod::solve`].

use super::NonlinearError;
use super::collocation::{Extra, Linearisation, State};
use super::hydro;
use super::rest::RestShape;
use super::solution::{NonlinearSolution, SolverStats};
use super::solver::{LoadSet, NonlinearRod};

impl NonlinearRod {
    /// The linear response at load parameter `lambda`: one Newton step from the rest state with
    /// the unloaded rod's Jacobian and the residual of the loads at `lambda` on the rest shape,
    /// so r(s) - r0(s) and F, M are exactly linear in `lambda` at the panel ends and nodes
    /// (between them the state is one Gauss step of the full equations from the panel start).
    ///
    /// # Errors
    /// The discretisation's and the nonlocal model's errors, a singular unloaded Jacobian.
    pub fn linearised(
        &self,
        rest: &RestShape,
        loads: &LoadSet,
        lambda: f64,
    ) -> Result<NonlinearSolution, NonlinearError> {
        if !lambda.is_finite() {
            return Err(NonlinearError::BadInput {
                name: "load parameter",
                value: lambda,
                reason: "must be finite",
            });
        }
        let setup = self.setup(rest, loads);
        let mesh = self.initial_mesh(&setup)?;
        let mut state = State::rest(&setup.model, &mesh);
        state.lambda = lambda;
        let knl = match &setup.loads.nonlocal {
            Some(nl) => Some(hydro::evaluate(nl, &setup.model, &mesh, &state)?),
            None => None,
        };
        let extra = Extra { k_nonlocal: knl.as_deref(), loads: &[], jacobian_at_zero_load: true };
        let lin = Linearisation::new(&setup.model, &mesh, &state, &extra)?;
        let corr = lin.solve();
        lin.apply(&mesh, &mut state, &corr, 0.0);
        let stats = SolverStats {
            newton_iterations: 1,
            continuation_steps: 0,
            residual: lin.residual,
            panels: mesh.panels,
            stages: mesh.stages(),
            turning: lin.turning,
            remeshes: 0,
        };
        Ok(NonlinearSolution::new(self, setup, mesh, state, knl, stats, Vec::new()))
    }
}
