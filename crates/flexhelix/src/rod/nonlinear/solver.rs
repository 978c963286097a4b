//! Newton's method on the collocation equations and load continuation from the rest state.

use super::NonlinearError;
use super::collocation::{Correction, Discretisation, Extra, Linearisation, Mesh, State};
use super::hydro::{self, NonlocalLoad};
use super::loads::{EndLoad, LocalLoad};
use super::rest::RestShape;
use super::solution::{NonlinearSolution, NonlinearWarning, SolverStats};
use super::system::{Model, Units};
use crate::numerics::vec3::Vec3;
use std::sync::Arc;

/// Every load on the rod: local densities, the end load and an optional nonlocal drag.
#[derive(Debug, Clone, Default)]
pub struct LoadSet {
    pub local: Vec<Arc<dyn LocalLoad>>,
    pub end: EndLoad,
    pub nonlocal: Option<NonlocalLoad>,
}

impl LoadSet {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn with_local(mut self, load: impl LocalLoad + 'static) -> Self {
        self.local.push(Arc::new(load));
        self
    }
    pub fn with_end(mut self, end: EndLoad) -> Self {
        self.end = end;
        self
    }
    pub fn with_nonlocal(mut self, load: NonlocalLoad) -> Self {
        self.nonlocal = Some(load);
        self
    }
    /// True when every load is conservative (dead forces and couples, field torques) except
    /// possibly for end loads through a fixed point, which are conservative too.
    pub fn is_conservative(&self) -> bool {
        self.nonlocal.is_none() && self.local.iter().all(|l| l.is_conservative())
    }
}

/// The geometrically exact clamped-free rod: stiffnesses, discretisation and solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonlinearRod {
    bending: f64,
    twist: f64,
    discretisation: Discretisation,
    /// Newton stops when max |correction| <= tolerance (1 + max |x|) in internal units.
    tolerance: f64,
    max_iterations: usize,
    check_contact: bool,
}

/// Failure of one Newton solve (not an error yet: continuation retries with a smaller step).
#[derive(Debug, Clone)]
pub(crate) struct NewtonFailure {
    pub residual: f64,
    pub iterations: usize,
    pub error: Option<NonlinearError>,
}

/// A converged Newton solve: the linearisation at the solution and the iterations taken.
pub(crate) struct Converged {
    pub lin: Linearisation,
    pub iterations: usize,
    pub k_nonlocal: Option<Vec<Vec3>>,
    /// Jacobian factorisations made (1 per iteration for full Newton).
    pub factorisations: usize,
}

/// Largest contraction per chord iteration before the Jacobian is refactored.
const CHORD_THETA: f64 = 0.2;
/// The same with a nonlocal load (whose Newton iteration is linear anyway).
const CHORD_THETA_NONLOCAL: f64 = 0.6;

/// The pseudo-arclength condition <t_x, x - x0> wx + t_l (lambda - lambda0) wl = ds.
pub(crate) struct Arclength<'a> {
    pub tx: &'a [f64],
    pub tl: f64,
    pub x0: &'a [f64],
    pub l0: f64,
    pub ds: f64,
    pub wx: f64,
    pub wl: f64,
}

/// The model and the nonlocal load of one problem.
#[derive(Debug, Clone)]
pub(crate) struct Setup {
    pub model: Arc<Model>,
    pub loads: LoadSet,
}

pub(crate) fn flatten(state: &State) -> Vec<f64> {
    state.joints.iter().flat_map(|y| y.iter().copied()).collect()
}

impl NonlinearRod {
    /// Rod with bending stiffness A and twist stiffness C (N m^2) and the default
    /// discretisation.
    pub fn new(bending: f64, twist: f64) -> Result<Self, NonlinearError> {
        for (name, value) in [("bending_stiffness", bending), ("twist_stiffness", twist)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(NonlinearError::NotPositive { name, value });
            }
        }
        let ratio = twist / bending;
        if !(1e-6..=1e6).contains(&ratio) {
            return Err(NonlinearError::BadInput {
                name: "twist_stiffness / bending_stiffness",
                value: ratio,
                reason: "C/A must lie in [1e-6, 1e6]",
            });
        }
        Ok(NonlinearRod {
            bending,
            twist,
            discretisation: Discretisation::default(),
            tolerance: 1e-10,
            max_iterations: 30,
            check_contact: true,
        })
    }
    pub fn with_discretisation(mut self, d: Discretisation) -> Result<Self, NonlinearError> {
        d.check()?;
        self.discretisation = d;
        Ok(self)
    }
    /// Newton tolerance on the correction (relative, internal units), default 1e-10.
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, NonlinearError> {
        if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1e-3) {
            return Err(NonlinearError::BadInput {
                name: "tolerance",
                value: tolerance,
                reason: "must lie in (0, 1e-3)",
            });
        }
        self.tolerance = tolerance;
        Ok(self)
    }
    /// Turns the self-contact check off (it is on by default).
    pub fn without_contact_check(mut self) -> Self {
        self.check_contact = false;
        self
    }
    pub fn bending_stiffness(&self) -> f64 {
        self.bending
    }
    pub fn twist_stiffness(&self) -> f64 {
        self.twist
    }
    pub fn discretisation(&self) -> &Discretisation {
        &self.discretisation
    }

    pub(crate) fn setup(&self, rest: &RestShape, loads: &LoadSet) -> Setup {
        let units = Units::new(rest.length_unit(), self.bending);
        let surrogate = loads.nonlocal.as_ref().map(|n| (n.hydro.surrogate(), n.motion));
        let model = Model {
            rest: *rest,
            a_over_c: self.bending / self.twist,
            units,
            omega0: rest.darboux().map(|v| v * units.len),
            local: loads.local.clone(),
            end: loads.end,
            surrogate,
            nonlocal_scaling: super::loads::Scaling::Linear,
        };
        Setup { model: Arc::new(model), loads: loads.clone() }
    }

    /// Panels for a largest local rate `rate` (internal units).
    pub(crate) fn panels_for(&self, length: f64, rate: f64) -> Result<usize, NonlinearError> {
        let d = &self.discretisation;
        let needed = (length * rate / d.max_turning).ceil();
        let needed = if needed.is_finite() { needed as usize } else { usize::MAX };
        if needed > d.max_panels && d.min_panels == d.max_panels {
            return Ok(d.max_panels);
        }
        if needed > d.max_panels {
            return Err(NonlinearError::TooManyPanels { needed, max: d.max_panels });
        }
        Ok(needed.max(d.min_panels))
    }

    /// The mesh for the rest shape.
    pub(crate) fn initial_mesh(&self, setup: &Setup) -> Result<Mesh, NonlinearError> {
        let m = &setup.model;
        let length = m.rest.length() / m.units.len;
        let rate = crate::numerics::vec3::norm(m.omega0);
        Ok(Mesh::new(self.panels_for(length, rate)?, length, self.discretisation.stages))
    }

    /// Newton at fixed lambda (arc = None) or on the pseudo-arclength condition, from a fresh
    /// Jacobian; the returned linearisation is the one at the last iterate (as full Newton).
    pub(crate) fn newton(
        &self,
        setup: &Setup,
        mesh: &Mesh,
        state: &mut State,
        arc: Option<&Arclength<'_>>,
        extra_loads: &[&dyn LocalLoad],
    ) -> Result<Converged, NewtonFailure> {
        self.newton_with(setup, mesh, state, arc, extra_loads, None, true)
    }

    /// Newton with Jacobian reuse (chord iterations): starts from `jacobian` (a linearisation
    /// on the same mesh, e.g. at the previous continuation point) or a fresh one, keeps the
    /// factorisations while the corrections contract by at least `CHORD_THETA` per iteration
    /// and refactors at the current iterate otherwise. Converged when the correction, or the
    /// estimated remaining error theta / (1 - theta) |correction| (theta the observed
    /// contraction), is below the tolerance. With `exact` the returned linearisation is made
    /// at the last iterate (one more Newton step if the converging step was a chord step), so
    /// its tangent and shooting matrix are those of the solution.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn newton_with(
        &self,
        setup: &Setup,
        mesh: &Mesh,
        state: &mut State,
        arc: Option<&Arclength<'_>>,
        extra_loads: &[&dyn LocalLoad],
        jacobian: Option<Linearisation>,
        exact: bool,
    ) -> Result<Converged, NewtonFailure> {
        let nonlocal = setup.loads.nonlocal.as_ref();
        let max_it = if nonlocal.is_some() { 3 * self.max_iterations } else { self.max_iterations };
        let mut best = f64::INFINITY;
        let fail = |residual, iterations, error| Err(NewtonFailure { residual, iterations, error });
        let mut lin = jacobian;
        let mut refactor = lin.is_none();
        let mut prev_rho: Option<f64> = None;
        let mut factorisations = 0;
        let mut finishing = false;
        // The iterate before the last chord step, restored when the next chord correction
        // shows that step diverging.
        let mut before_chord: Option<State> = None;
        for it in 0..max_it {
            let knl = match nonlocal {
                Some(nl) => match hydro::evaluate(nl, &setup.model, mesh, state) {
                    Ok(k) => Some(k),
                    Err(e) => return fail(f64::NAN, it, Some(e)),
                },
                None => None,
            };
            let extra =
                Extra { k_nonlocal: knl.as_deref(), loads: extra_loads, jacobian_at_zero_load: false };
            let fresh = refactor || lin.is_none();
            let l = match (fresh, lin.as_mut()) {
                (false, Some(l)) => match l.refresh(&setup.model, mesh, state, &extra) {
                    Ok(()) => l,
                    Err(e) => return fail(f64::NAN, it, Some(e)),
                },
                _ => match stand_in_model(setup, state, knl.as_deref())
                    .and_then(|m| Linearisation::new(m.as_ref().unwrap_or(&setup.model), mesh, state, &extra))
                {
                    Ok(l) => {
                        factorisations += 1;
                        lin.insert(l)
                    }
                    Err(e) => return fail(f64::NAN, it, Some(e)),
                },
            };
            let res = l.residual;
            if !res.is_finite() || (it > 3 && res > 1e8 * best) {
                return fail(res, it, None);
            }
            best = best.min(res);
            let corr = l.solve();
            let dl = match arc {
                None => 0.0,
                Some(a) => arclength_dlambda(a, state, &corr),
            };
            let (step, size) = group_sizes(state, &corr, dl);
            if !(step.iter().all(|v| v.is_finite()) && dl.is_finite()) {
                return fail(res, it, None);
            }
            // Size of the correction of each group (r, q, F, M) relative to the group's size
            // and the tolerance.
            let mut rho = dl.abs() / (self.tolerance * (1.0 + state.lambda.abs()));
            for g in 0..4 {
                rho = rho.max(step[g] / (self.tolerance * size[g] + 1e-13));
            }
            let theta = prev_rho.map(|p| rho / p);
            // A chord correction larger than the previous one: the stale Jacobian no longer
            // contracts. Discard it, return to the iterate before the last chord step (which
            // caused the growth) and refactor there.
            if !fresh && !finishing && theta.is_some_and(|t| t >= 1.0) {
                if let Some(back) = before_chord.take() {
                    *state = back;
                }
                refactor = true;
                prev_rho = None;
                continue;
            }
            before_chord = if fresh { None } else { Some(state.clone()) };
            l.apply(mesh, state, &corr, dl);
            if finishing {
                let lin = lin.expect("a linearisation was made");
                return Ok(Converged { lin, iterations: it + 1, k_nonlocal: knl, factorisations });
            }
            let converged = rho <= 1.0 || theta.is_some_and(|t| t < 0.5 && t / (1.0 - t) * rho <= 1.0);
            if converged {
                if exact && !fresh {
                    finishing = true;
                    refactor = true;
                    continue;
                }
                let lin = lin.expect("a linearisation was made");
                return Ok(Converged { lin, iterations: it + 1, k_nonlocal: knl, factorisations });
            }
            // With a nonlocal load the Jacobian is a stand-in at every iterate, so a fresh one
            // barely improves the contraction: refactor only when it is poor.
            let limit = if nonlocal.is_some() { CHORD_THETA_NONLOCAL } else { CHORD_THETA };
            refactor = theta.is_some_and(|t| t > limit);
            prev_rho = Some(rho);
        }
        fail(best, max_it, None)
    }

    /// Equilibrium under `loads` at load parameter `lambda`, by continuation in the load from
    /// the rest state: the first predictor is the linear solution (the tangent at lambda = 0),
    /// steps double after easy Newton solves and shrink by 4 after failures. Refines the mesh
    /// when the deformed rod turns faster than the discretisation allows, and checks
    /// self-contact.
    pub fn solve(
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
        let state = State::rest(&setup.model, &mesh);
        self.continue_to(setup, mesh, state, lambda, 0)
    }

    /// Equilibrium at `lambda` by continuation from a previous solution of the same rod and
    /// rest shape (e.g. a post-buckled state, or the previous point of a sweep); `loads` may
    /// differ from the ones `from` was solved with.
    pub fn solve_from(
        &self,
        from: &NonlinearSolution,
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
        let setup = self.setup(&from.model.rest, loads);
        let mesh = from.mesh.clone();
        let state = from.state.clone();
        // Converge first at the old load with the new loads, then continue.
        self.continue_to(setup, mesh, state, lambda, 0)
    }

    fn continue_to(
        &self,
        setup: Setup,
        mut mesh: Mesh,
        mut state: State,
        target: f64,
        mut remeshes: usize,
    ) -> Result<NonlinearSolution, NonlinearError> {
        let mut total_it = 0;
        let mut steps = 0;
        loop {
            let start = state.lambda;
            let mut conv = match self.newton(&setup, &mesh, &mut state, None, &[]) {
                Ok(c) => c,
                Err(f) => return Err(no_convergence(f, target, start, target - start)),
            };
            total_it += conv.iterations;
            let start_count = conv.lin.shooting_count()?.0;
            let mut step = target - state.lambda;
            // conv.lin is on `mesh` (false after the predictor was carried to a finer mesh).
            let mut on_mesh = true;
            while state.lambda != target {
                if !on_mesh {
                    conv = match self.newton(&setup, &mesh, &mut state, None, &[]) {
                        Ok(c) => c,
                        Err(f) => return Err(no_convergence(f, target, state.lambda, step)),
                    };
                    total_it += conv.iterations;
                    on_mesh = true;
                }
                let tangent = conv.lin.solve();
                let lam_try = if (target - state.lambda).abs() <= step.abs() * (1.0 + 1e-12) {
                    target
                } else {
                    state.lambda + step
                };
                let mut trial = state.clone();
                conv.lin.apply(&mesh, &mut trial, &tangent, lam_try - state.lambda);
                trial.lambda = lam_try;
                // Choose the mesh for the predicted deformation before converging on it.
                if remeshes < 4 {
                    let extra = Extra {
                        k_nonlocal: conv.k_nonlocal.as_deref(),
                        loads: &[],
                        jacobian_at_zero_load: false,
                    };
                    let predicted = super::collocation::turning(&setup.model, &mesh, &trial, &extra)?;
                    let max_turning = self.discretisation.max_turning;
                    if predicted > 1.25 * max_turning {
                        let length = mesh.h * mesh.panels as f64;
                        // A prediction far beyond what one mesh refinement resolves (or more panels
                        // than allowed) means the step is too long for the linear predictor: shorten
                        // it rather than trust the prediction. When the step is already tiny, Newton
                        // on the current mesh decides.
                        let panels = (predicted.is_finite() && predicted <= 8.0 * max_turning)
                            .then(|| self.panels_for(length, 1.1 * predicted / mesh.h).ok())
                            .flatten();
                        match panels {
                            None if step.abs() >= 1e-6 * target.abs() => {
                                step *= 0.25;
                                continue;
                            }
                            Some(panels) if panels > mesh.panels => {
                                let finer = Mesh::new(panels, length, self.discretisation.stages);
                                trial = trial.remeshed(&mesh, &finer);
                                state = state.remeshed(&mesh, &finer);
                                mesh = finer;
                                remeshes += 1;
                                on_mesh = false;
                            }
                            _ => {}
                        }
                    }
                }
                let jacobian = if on_mesh { Some(conv.lin.clone()) } else { None };
                // With local loads the last step ends on a chord iterate: the residual is
                // refreshed at the solution below, and the critical-point count is taken there
                // with a fresh Jacobian when it changed or the step made no fresh one.
                let exact = lam_try == target && setup.loads.nonlocal.is_some();
                match self.newton_with(&setup, &mesh, &mut trial, None, &[], jacobian, exact) {
                    Ok(c) => {
                        total_it += c.iterations;
                        steps += 1;
                        let easy = c.factorisations <= 1 || c.iterations <= 4;
                        state = trial;
                        conv = c;
                        on_mesh = true;
                        if easy {
                            step *= 2.0;
                        }
                    }
                    Err(f) => {
                        total_it += f.iterations;
                        if let Some(e @ NonlinearError::SelfContact { .. }) = f.error {
                            return Err(e);
                        }
                        step *= 0.25;
                        if step.abs() < 1e-7 * target.abs().max(f64::MIN_POSITIVE) {
                            return Err(no_convergence(f, target, state.lambda, step));
                        }
                    }
                }
            }
            let local = setup.loads.nonlocal.is_none();
            let no_extra = Extra { k_nonlocal: None, loads: &[], jacobian_at_zero_load: false };
            if local {
                conv.lin.refresh(&setup.model, &mesh, &state, &no_extra)?;
            }
            // Discretisation check on the deformed rod.
            let d = &self.discretisation;
            if conv.lin.turning > 1.25 * d.max_turning && remeshes < 4 {
                let rate = conv.lin.turning / mesh.h;
                let panels = self.panels_for(mesh.h * mesh.panels as f64, 1.1 * rate)?;
                if panels > mesh.panels {
                    let finer = Mesh::new(panels, mesh.h * mesh.panels as f64, d.stages);
                    state = state.remeshed(&mesh, &finer);
                    mesh = finer;
                    remeshes += 1;
                    continue;
                }
            }
            let mut warnings = Vec::new();
            let mut end_count = conv.lin.shooting_count()?.0;
            // The chord Jacobian is from an iterate of the last step, or from the previous point
            // when that step made none: count at the solution itself in that case, and whenever
            // the count changed.
            if local && (conv.factorisations == 0 || end_count != start_count) {
                end_count = Linearisation::new(&setup.model, &mesh, &state, &no_extra)?.shooting_count()?.0;
            }
            if end_count != start_count {
                warnings.push(NonlinearWarning::PassedCriticalPoint { start_count, end_count });
            }
            if conv.lin.turning > 1.25 * d.max_turning {
                warnings.push(NonlinearWarning::CoarseDiscretisation {
                    turning: conv.lin.turning,
                    max_turning: d.max_turning,
                });
            }
            let stats = SolverStats {
                newton_iterations: total_it,
                continuation_steps: steps,
                residual: conv.lin.residual,
                panels: mesh.panels,
                stages: mesh.stages(),
                turning: conv.lin.turning,
                remeshes,
            };
            let sol = NonlinearSolution::new(self, setup, mesh, state, conv.k_nonlocal, stats, warnings);
            if self.check_contact {
                super::contact::check(&sol)?;
            }
            return Ok(sol);
        }
    }

    /// The paper's linear theory evaluated with this discretisation: one Newton step from the
    /// rest state with the unloaded Jacobian, i.e. the loads on the undeformed configuration.
    /// Returns the tip displacement (m).
    pub fn linear_tip_displacement(
        &self,
        rest: &RestShape,
        loads: &LoadSet,
        lambda: f64,
    ) -> Result<Vec3, NonlinearError> {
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
        let p = mesh.panels;
        let l = setup.model.units.len;
        Ok([corr.a[13 * p] * l, corr.a[13 * p + 1] * l, corr.a[13 * p + 2] * l])
    }
}

/// With a nonlocal load, the model whose Jacobian stand-in is the local drag law fitted to the
/// nonlocal density at the current iterate (`hydro::fitted_stand_in`): the Newton iteration then
/// contracts at the rate set by the nonlocal part the fit misses (neighbouring turns, end
/// effects), whatever stand-in the load was built with (with the slender-body RFT values of a
/// close coil it diverged). None for local loads.
fn stand_in_model(
    setup: &Setup,
    state: &State,
    knl: Option<&[Vec3]>,
) -> Result<Option<Model>, NonlinearError> {
    let (Some(nl), Some(k)) = (setup.loads.nonlocal.as_ref(), knl) else { return Ok(None) };
    // At zero nonlocal force (no motion) there is nothing to fit: keep the load's stand-in.
    if k.iter().all(|v| *v == [0.0; 3]) {
        return Ok(None);
    }
    let rft = hydro::fitted_stand_in(nl, &setup.model, state, k)?;
    let mut m = (*setup.model).clone();
    m.surrogate = Some((rft, nl.motion));
    Ok(Some(m))
}

fn no_convergence(f: NewtonFailure, target: f64, reached: f64, step: f64) -> NonlinearError {
    if let Some(e) = f.error
        && matches!(e, NonlinearError::SelfContact { .. } | NonlinearError::Sbt(_))
    {
        return e;
    }
    NonlinearError::NoConvergence { target, reached, step, residual: f.residual, iterations: f.iterations }
}

/// Largest |correction| and largest |value| of the groups r (plus 1), q, F, M over the joints.
fn group_sizes(state: &State, corr: &Correction, dl: f64) -> ([f64; 4], [f64; 4]) {
    const GROUPS: [std::ops::Range<usize>; 4] = [0..3, 3..7, 7..10, 10..13];
    let mut step = [0.0f64; 4];
    let mut size = [1.0f64, 1.0, 0.0, 0.0];
    for (k, y) in state.joints.iter().enumerate() {
        for (g, range) in GROUPS.iter().enumerate() {
            for c in range.clone() {
                let i = 13 * k + c;
                step[g] = step[g].max((corr.a[i] + corr.b[i] * dl).abs());
                size[g] = size[g].max(y[c].abs());
            }
        }
    }
    size[0] += 1.0;
    (step, size)
}

/// dlambda that puts the corrected point on the arclength condition.
fn arclength_dlambda(a: &Arclength<'_>, state: &State, corr: &Correction) -> f64 {
    let x: Vec<f64> = flatten(state);
    let mut num = a.ds - a.wl * a.tl * (state.lambda - a.l0);
    let mut den = a.wl * a.tl;
    let mut sx = 0.0;
    let mut sb = 0.0;
    for i in 0..x.len() {
        sx += a.tx[i] * (x[i] + corr.a[i] - a.x0[i]);
        sb += a.tx[i] * corr.b[i];
    }
    num -= a.wx * sx;
    den += a.wx * sb;
    num / den
}

/// Weighted inner product of two (x, lambda) vectors.
pub(crate) fn inner(wx: f64, wl: f64, x: &[f64], l: f64, y: &[f64], m: f64) -> f64 {
    wx * x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() + wl * l * m
}
