//! The dynamics problem: the rod, its hydrodynamics, what drives it, where it starts, and how
//! long and how finely to integrate. Built by [`DynamicsBuilder`], checked once.

use super::DynamicsError;
use super::drag::SpinDrag;
use super::integrator::{Method, Stepping};
use crate::hydro::rft::Rft;
use crate::numerics::vec3::{Vec3, norm};
use crate::rod::nonlinear::{
    DeadForce, LoadSet, Motion, NonlinearRod, NonlocalHydro, NonlocalLoad, RestShape, RftDrag, Scaling,
};
use std::f64::consts::PI;
use std::sync::Arc;

/// The hydrodynamic drag of the motion.
#[derive(Debug, Clone)]
pub enum Hydro {
    /// Local resistive-force theory, Eq. (9), with these coefficients (fixed by the undeformed
    /// geometry, as in the statics).
    Rft(Rft),
    /// A nonlocal model on the current shape (slender-body theory, `SbtDrag`), iterated to
    /// convergence within every step; its `surrogate()` coefficients stand in for its Jacobian.
    Nonlocal(Arc<dyn NonlocalHydro>),
}

impl Hydro {
    /// The local coefficients used in the Jacobian (the model itself for RFT).
    pub fn local_coefficients(&self) -> Rft {
        match self {
            Hydro::Rft(r) => *r,
            Hydro::Nonlocal(n) => n.surrogate(),
        }
    }
}

/// What moves the fluid or the clamp.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Drive {
    /// Clamp fixed, fluid at rest far away.
    #[default]
    None,
    /// Fluid streaming at `velocity` (m/s, lab) past the clamped filament (`axial-flow`:
    /// velocity = U z).
    Flow { velocity: Vec3 },
    /// The clamp (a motor) turns about the lab z axis through the origin at `angular_velocity`
    /// (rad/s), carrying the clamped frame with it; fluid at rest. Integrated in the frame
    /// co-rotating with the clamp; outputs are in the lab.
    Motor { angular_velocity: f64 },
}

/// The state at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Initial {
    /// The rest shape; the loads and the drive act from t = 0 on.
    #[default]
    Rest,
    /// The static equilibrium under the loads and the drive, which are then switched off at
    /// t = 0: passive relaxation.
    Static,
}

impl Initial {
    pub fn name(self) -> &'static str {
        match self {
            Initial::Rest => "rest",
            Initial::Static => "static",
        }
    }
}

/// Builder of a [`DynamicsProblem`].
#[derive(Debug, Clone)]
pub struct DynamicsBuilder {
    rod: NonlinearRod,
    rest: RestShape,
    hydro: Hydro,
    rotational_drag: Option<f64>,
    viscosity: Option<f64>,
    drive: Drive,
    loads: LoadSet,
    load_parameter: f64,
    initial: Initial,
    perturbation: f64,
    duration: f64,
    output_interval: Option<f64>,
    method: Method,
    stepping: Stepping,
    centreline_points: usize,
    max_steps: usize,
}

impl DynamicsBuilder {
    /// `rod` (stiffnesses, discretisation) with rest shape `rest` in `hydro`, integrated over
    /// `duration` seconds.
    pub fn new(rod: NonlinearRod, rest: RestShape, hydro: Hydro, duration: f64) -> Self {
        DynamicsBuilder {
            rod,
            rest,
            hydro,
            rotational_drag: None,
            viscosity: None,
            drive: Drive::None,
            loads: LoadSet::new(),
            load_parameter: 1.0,
            initial: Initial::Rest,
            perturbation: 0.0,
            duration,
            output_interval: None,
            method: Method::Bdf2,
            stepping: Stepping::default(),
            centreline_points: 32,
            max_steps: 1_000_000,
        }
    }
    /// Fluid viscosity mu (Pa s): sets the rotational drag zeta_r = 4 pi mu a^2.
    pub fn viscosity(mut self, mu: f64) -> Self {
        self.viscosity = Some(mu);
        self
    }
    /// The rotational drag coefficient zeta_r (N s) directly (instead of 4 pi mu a^2).
    pub fn rotational_drag(mut self, zeta_r: f64) -> Self {
        self.rotational_drag = Some(zeta_r);
        self
    }
    pub fn drive(mut self, drive: Drive) -> Self {
        self.drive = drive;
        self
    }
    /// Applied loads besides the drag of the motion (dead forces, field torques, end loads;
    /// no drag loads: the drag comes from [`Drive`]), evaluated at `load_parameter`.
    pub fn loads(mut self, loads: LoadSet, load_parameter: f64) -> Self {
        self.loads = loads;
        self.load_parameter = load_parameter;
        self
    }
    pub fn initial(mut self, initial: Initial) -> Self {
        self.initial = initial;
        self
    }
    /// Amplitude (relative to L) of a small transverse (lab x) displacement of the tip of the
    /// initial shape, made by a uniform transverse force per length: seeds instabilities.
    pub fn perturbation(mut self, amplitude: f64) -> Self {
        self.perturbation = amplitude;
        self
    }
    /// Time between outputs (s); default duration / 100.
    pub fn output_interval(mut self, dt: f64) -> Self {
        self.output_interval = Some(dt);
        self
    }
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    pub fn stepping(mut self, stepping: Stepping) -> Self {
        self.stepping = stepping;
        self
    }
    /// Adaptive steps with this tolerance.
    pub fn tolerance(self, tolerance: f64) -> Self {
        self.stepping(Stepping::Adaptive { tolerance, initial_step: None })
    }
    /// Fixed steps of `time_step` seconds.
    pub fn time_step(self, time_step: f64) -> Self {
        self.stepping(Stepping::Fixed { time_step })
    }
    /// Centreline points per output (n + 1 equally spaced in s; 0: none). Default 32.
    pub fn centreline_points(mut self, n: usize) -> Self {
        self.centreline_points = n;
        self
    }
    /// Upper bound on the steps (accepted and rejected); default 10^6.
    pub fn max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// Checks every value.
    ///
    /// # Errors
    /// [`DynamicsError::Invalid`] naming the value and what is allowed.
    pub fn build(self) -> Result<DynamicsProblem, DynamicsError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| {
            Err(DynamicsError::Invalid { name, value, allowed })
        };
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad("duration", self.duration, "a positive, finite time (s)");
        }
        let output_interval = self.output_interval.unwrap_or(self.duration / 100.0);
        if !(output_interval.is_finite() && output_interval > 0.0) {
            return bad("output_interval", output_interval, "a positive, finite time (s)");
        }
        if output_interval > self.duration * (1.0 + 1e-12) {
            return bad("output_interval", output_interval, "at most the duration");
        }
        if self.duration / output_interval > 1e7 {
            return bad("output_interval", output_interval, "at least duration / 10^7");
        }
        match self.stepping {
            Stepping::Adaptive { tolerance, initial_step } => {
                if !(tolerance.is_finite() && tolerance > 0.0 && tolerance <= 1e-2) {
                    return bad("tolerance", tolerance, "(0, 1e-2]");
                }
                if let Some(h) = initial_step
                    && !(h.is_finite() && h > 0.0)
                {
                    return bad("initial_step", h, "a positive, finite time (s)");
                }
            }
            Stepping::Fixed { time_step } => {
                if !(time_step.is_finite() && time_step > 0.0) {
                    return bad("time_step", time_step, "a positive, finite time (s)");
                }
                if self.duration / time_step > self.max_steps as f64 {
                    return bad("time_step", time_step, "at least duration / max_steps");
                }
            }
        }
        if !(self.perturbation.is_finite() && (0.0..=0.1).contains(&self.perturbation)) {
            return bad("perturbation", self.perturbation, "[0, 0.1] (relative to L)");
        }
        if !self.load_parameter.is_finite() {
            return bad("load_parameter", self.load_parameter, "finite");
        }
        let a = self.rest.filament_radius();
        let zeta_rot = match (self.rotational_drag, self.viscosity) {
            (Some(z), _) => z,
            (None, Some(mu)) => {
                if !(mu.is_finite() && mu > 0.0) {
                    return bad("viscosity", mu, "a positive, finite viscosity (Pa s)");
                }
                4.0 * PI * mu * a * a
            }
            (None, None) => return Err(DynamicsError::MissingRotationalDrag),
        };
        if !(zeta_rot.is_finite() && zeta_rot >= 0.0) {
            return bad("rotational_drag", zeta_rot, "a non-negative, finite coefficient (N s)");
        }
        match self.drive {
            Drive::None => {}
            Drive::Flow { velocity } => {
                if !velocity.iter().all(|v| v.is_finite()) {
                    return bad("flow velocity", norm(velocity), "finite components (m/s)");
                }
            }
            Drive::Motor { angular_velocity } => {
                if !angular_velocity.is_finite() {
                    return bad("angular_velocity", angular_velocity, "finite (rad/s)");
                }
            }
        }
        if self.loads.nonlocal.is_some() {
            return Err(DynamicsError::Unsupported {
                what: "a nonlocal load in the applied loads: give the hydrodynamics as Hydro::Nonlocal",
            });
        }
        if matches!(self.hydro, Hydro::Nonlocal(_))
            && self.initial == Initial::Static
            && self.drive != Drive::None
            && !self.loads.local.is_empty()
        {
            return Err(DynamicsError::Unsupported {
                what: "a static start with both a drive and local loads under nonlocal hydrodynamics",
            });
        }
        let rft = self.hydro.local_coefficients();
        Ok(DynamicsProblem {
            rod: self.rod,
            rest: self.rest,
            hydro: self.hydro,
            rft,
            zeta_rot,
            drive: self.drive,
            loads: self.loads,
            load_parameter: self.load_parameter,
            initial: self.initial,
            perturbation: self.perturbation,
            duration: self.duration,
            output_interval,
            method: self.method,
            stepping: self.stepping,
            centreline_points: self.centreline_points,
            max_steps: self.max_steps,
        })
    }
}

/// A checked dynamics problem. [`DynamicsProblem::simulate`] starts the integration (an
/// iterator of output states), [`DynamicsProblem::run`] runs it to the end.
#[derive(Debug, Clone)]
pub struct DynamicsProblem {
    pub(crate) rod: NonlinearRod,
    pub(crate) rest: RestShape,
    pub(crate) hydro: Hydro,
    pub(crate) rft: Rft,
    pub(crate) zeta_rot: f64,
    pub(crate) drive: Drive,
    pub(crate) loads: LoadSet,
    pub(crate) load_parameter: f64,
    pub(crate) initial: Initial,
    pub(crate) perturbation: f64,
    pub(crate) duration: f64,
    pub(crate) output_interval: f64,
    pub(crate) method: Method,
    pub(crate) stepping: Stepping,
    pub(crate) centreline_points: usize,
    pub(crate) max_steps: usize,
}

impl DynamicsProblem {
    pub fn rod(&self) -> &NonlinearRod {
        &self.rod
    }
    pub fn rest(&self) -> &RestShape {
        &self.rest
    }
    pub fn duration(&self) -> f64 {
        self.duration
    }
    pub fn output_interval(&self) -> f64 {
        self.output_interval
    }
    pub fn method(&self) -> Method {
        self.method
    }
    pub fn stepping(&self) -> Stepping {
        self.stepping
    }
    pub fn drive(&self) -> Drive {
        self.drive
    }
    pub fn initial(&self) -> Initial {
        self.initial
    }
    /// zeta_r (N s).
    pub fn rotational_drag(&self) -> f64 {
        self.zeta_rot
    }
    /// The local resistance coefficients (the model for RFT, the Jacobian stand-in otherwise).
    pub fn rft(&self) -> Rft {
        self.rft
    }

    /// The slowest bending relaxation time zeta_perp L^4 / A (s).
    pub fn bending_time(&self) -> f64 {
        let l = self.rest.length();
        self.rft.zeta_perp * l.powi(4) / self.rod.bending_stiffness()
    }

    /// The static problem whose equilibrium is the t -> infinity limit of the dynamics with the
    /// loads and the drive held on (and the initial state of [`Initial::Static`]): the applied
    /// loads, the drag of the drive on the deformed shape (in the co-rotating frame for a motor,
    /// with the spin drag [`SpinDrag`]) and the load parameter to solve at.
    pub fn static_loads(&self) -> (LoadSet, f64) {
        let mut loads = self.loads.clone();
        let mut lambda = self.load_parameter;
        let motion = match self.drive {
            Drive::None => None,
            Drive::Flow { velocity } => Some((Motion::Flow { velocity }, 1.0)),
            Drive::Motor { angular_velocity } => {
                loads.local.push(Arc::new(SpinDrag { zeta_rot: self.zeta_rot, angular_velocity }));
                Some((Motion::Rotation { omega: [0.0, 0.0, angular_velocity], centre: [0.0; 3] }, 1.0))
            }
        };
        if let Some((motion, _)) = motion {
            match &self.hydro {
                Hydro::Rft(rft) => {
                    loads.local.push(Arc::new(RftDrag { rft: *rft, motion, scaling: Scaling::Fixed }));
                }
                Hydro::Nonlocal(h) => {
                    // The nonlocal drag scales with lambda: solve at lambda = 1 (build() refused
                    // local loads that would scale with it too, except the fixed spin drag).
                    loads.nonlocal = Some(NonlocalLoad { hydro: h.clone(), motion });
                    lambda = 1.0;
                }
            }
        }
        (loads, lambda)
    }

    /// The uniform transverse dead force per length that deflects the tip by `perturbation` L
    /// along lab x (linear theory), with fixed scaling.
    pub(crate) fn perturbation_load(&self) -> Result<Option<DeadForce>, DynamicsError> {
        if self.perturbation == 0.0 {
            return Ok(None);
        }
        let unit = LoadSet::new().with_local(DeadForce::new([1.0, 0.0, 0.0]));
        let d = self.rod.linear_tip_displacement(&self.rest, &unit, 1.0)?;
        if !(d[0].is_finite() && d[0].abs() > 0.0) {
            return Err(DynamicsError::Unsupported {
                what: "a perturbation of a rod that does not bend along x",
            });
        }
        let w = self.perturbation * self.rest.length() / d[0];
        Ok(Some(DeadForce { per_length: [w, 0.0, 0.0], scaling: Scaling::Fixed }))
    }
}
