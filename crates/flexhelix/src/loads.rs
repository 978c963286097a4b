//! External loads on the filament: distributed force density K(s) and torque density N(s)
//! (Eqs. 7-8), and the end loads at s = L (Eqs. 23-24).

use crate::geometry::Helix;
use crate::numerics::vec3::{Vec3, ZERO, cross, is_finite, norm, scale, sub};
use std::fmt;
use std::sync::Arc;

/// Components in which a distributed load is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// Components along the undeformed frame (n, b, t) = (e1, e2, e3).
    Frame,
    /// Cartesian lab components.
    Lab,
}

/// How a distributed density depends on arc length s.
#[derive(Clone)]
pub enum Profile {
    /// The same components everywhere.
    Constant(Vec3),
    /// Constant on each of `values.len()` equal segments of [0, L] (the form of slender-body results).
    Piecewise(Vec<Vec3>),
    /// An arbitrary smooth function of s (integrated by Gauss-Legendre quadrature).
    Function(Arc<dyn Fn(f64) -> Vec3 + Send + Sync>),
    /// A function of s that is smooth between the arc lengths `breaks` (e.g. a panel
    /// interpolant): the rod solver cuts its mesh there, so the quadrature never straddles one.
    Panels { breaks: Arc<[f64]>, function: Arc<dyn Fn(f64) -> Vec3 + Send + Sync> },
}

impl Profile {
    /// Given as a function of s (integrated by quadrature rather than propagated exactly).
    pub fn is_function(&self) -> bool {
        matches!(self, Profile::Function(_) | Profile::Panels { .. })
    }
}

impl fmt::Debug for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Profile::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            Profile::Piecewise(v) => f.debug_tuple("Piecewise").field(&v.len()).finish(),
            Profile::Function(_) => f.write_str("Function(..)"),
            Profile::Panels { breaks, .. } => write!(f, "Panels({} breaks)", breaks.len()),
        }
    }
}

/// A distributed density (force or torque per unit length).
#[derive(Debug, Clone)]
pub struct Distributed {
    pub basis: Basis,
    pub profile: Profile,
}

impl Distributed {
    pub fn constant(basis: Basis, value: Vec3) -> Self {
        Distributed { basis, profile: Profile::Constant(value) }
    }
    pub fn piecewise(basis: Basis, values: Vec<Vec3>) -> Self {
        Distributed { basis, profile: Profile::Piecewise(values) }
    }
    pub fn function(basis: Basis, f: impl Fn(f64) -> Vec3 + Send + Sync + 'static) -> Self {
        Distributed { basis, profile: Profile::Function(Arc::new(f)) }
    }
    /// A function of s smooth between the arc lengths `breaks` (see [`Profile::Panels`]).
    pub fn panels(basis: Basis, breaks: Vec<f64>, f: impl Fn(f64) -> Vec3 + Send + Sync + 'static) -> Self {
        Distributed { basis, profile: Profile::Panels { breaks: breaks.into(), function: Arc::new(f) } }
    }

    /// The same density times `k`.
    pub fn scaled(&self, k: f64) -> Self {
        let profile = match &self.profile {
            Profile::Constant(v) => Profile::Constant(scale(k, *v)),
            Profile::Piecewise(v) => Profile::Piecewise(v.iter().map(|x| scale(k, *x)).collect()),
            Profile::Function(f) => {
                let f = f.clone();
                Profile::Function(Arc::new(move |s| scale(k, f(s))))
            }
            Profile::Panels { breaks, function } => {
                let f = function.clone();
                Profile::Panels { breaks: breaks.clone(), function: Arc::new(move |s| scale(k, f(s))) }
            }
        };
        Distributed { basis: self.basis, profile }
    }

    /// Value at s in frame components of `helix` (piecewise: the segment containing s).
    pub fn frame_components(&self, helix: &Helix, s: f64) -> Vec3 {
        let v = self.raw(helix.length(), s);
        match self.basis {
            Basis::Frame => v,
            Basis::Lab => helix.frame(s).to_frame(v),
        }
    }

    /// Value at s in lab components.
    pub fn lab(&self, helix: &Helix, s: f64) -> Vec3 {
        let v = self.raw(helix.length(), s);
        match self.basis {
            Basis::Frame => helix.frame(s).to_lab(v),
            Basis::Lab => v,
        }
    }

    /// Components as given (in the load's own basis) at s; piecewise: the segment containing s.
    pub(crate) fn raw(&self, length: f64, s: f64) -> Vec3 {
        match &self.profile {
            Profile::Constant(v) => *v,
            Profile::Piecewise(v) => {
                let k = ((s / length) * v.len() as f64).floor();
                v[(k.max(0.0) as usize).min(v.len() - 1)]
            }
            Profile::Function(f) | Profile::Panels { function: f, .. } => f(s),
        }
    }

    fn check(&self, what: &'static str) -> Result<(), LoadError> {
        match &self.profile {
            Profile::Constant(v) if !is_finite(*v) => Err(LoadError::NotFinite { what, value: *v }),
            Profile::Piecewise(v) if v.is_empty() => Err(LoadError::EmptyPiecewise { what }),
            Profile::Piecewise(v) => match v.iter().find(|x| !is_finite(**x)) {
                Some(x) => Err(LoadError::NotFinite { what, value: *x }),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }
}

/// Where an end force at s = L acts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineOfAction {
    /// Through the point of the helix axis at height z(L), rigidly joined to the tip (Eq. 23):
    /// end moment (p - r(L)) x F with p = (0, 0, z(L)).
    Axis,
    /// At the tip r(L) with no end moment (Eq. 24).
    Tip,
    /// Through the fixed lab point p: end moment (p - r(L)) x F.
    Point(Vec3),
}

impl LineOfAction {
    /// The named ones, in the order of [`LineOfAction::NAMES`] (a [`LineOfAction::Point`] is
    /// given by its coordinates).
    pub const ALL: [LineOfAction; 2] = [LineOfAction::Axis, LineOfAction::Tip];
    /// The names, as written in case files.
    pub const NAMES: &'static [&'static str] = &["axis", "tip"];

    pub fn name(self) -> &'static str {
        match self {
            LineOfAction::Axis => "axis",
            LineOfAction::Tip => "tip",
            LineOfAction::Point(_) => "point",
        }
    }
    /// The line of action of a name in [`LineOfAction::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Loads applied at the free end s = L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndLoad {
    /// Force (lab components), N.
    pub force: Vec3,
    pub line_of_action: LineOfAction,
    /// Additional end moment about r(L) (lab components), N m.
    pub moment: Vec3,
}

impl Default for EndLoad {
    fn default() -> Self {
        EndLoad { force: ZERO, line_of_action: LineOfAction::Tip, moment: ZERO }
    }
}

impl EndLoad {
    /// Internal force and moment at s = L: F(L) and M(L) about r(L), lab components.
    pub fn at_tip(&self, helix: &Helix) -> (Vec3, Vec3) {
        let tip = helix.position(helix.length());
        let arm = match self.line_of_action {
            LineOfAction::Tip => ZERO,
            LineOfAction::Axis => sub([0.0, 0.0, tip[2]], tip),
            // Dead force through a lab point: to first order the arm of the rest tip.
            LineOfAction::Point(p) => sub(p, tip),
        };
        (self.force, crate::numerics::vec3::add(self.moment, cross(arm, self.force)))
    }
}

/// Everything that loads the rod: force densities K, torque densities N and the end load.
#[derive(Debug, Clone, Default)]
pub struct Loading {
    /// Force per length K(s), N/m (summed).
    pub force_densities: Vec<Distributed>,
    /// Torque per length N(s), N (summed).
    pub torque_densities: Vec<Distributed>,
    pub end: EndLoad,
}

impl Loading {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn with_force_density(mut self, k: Distributed) -> Self {
        self.force_densities.push(k);
        self
    }
    pub fn with_torque_density(mut self, n: Distributed) -> Self {
        self.torque_densities.push(n);
        self
    }
    pub fn with_end_load(mut self, end: EndLoad) -> Self {
        self.end = end;
        self
    }

    /// Total K(s) in lab components.
    pub fn force_density_lab(&self, helix: &Helix, s: f64) -> Vec3 {
        self.force_densities.iter().fold(ZERO, |acc, k| crate::numerics::vec3::add(acc, k.lab(helix, s)))
    }
    /// Total N(s) in lab components.
    pub fn torque_density_lab(&self, helix: &Helix, s: f64) -> Vec3 {
        self.torque_densities.iter().fold(ZERO, |acc, k| crate::numerics::vec3::add(acc, k.lab(helix, s)))
    }

    pub(crate) fn validate(&self) -> Result<(), LoadError> {
        for k in &self.force_densities {
            k.check("force density")?;
        }
        for n in &self.torque_densities {
            n.check("torque density")?;
        }
        if !is_finite(self.end.force) {
            return Err(LoadError::NotFinite { what: "end force", value: self.end.force });
        }
        if !is_finite(self.end.moment) {
            return Err(LoadError::NotFinite { what: "end moment", value: self.end.moment });
        }
        Ok(())
    }
}

/// A uniform force per length `w` along `direction` (weight, Eqs. A28-A30; a body force).
pub fn uniform_force(w: f64, direction: Vec3) -> Distributed {
    Distributed::constant(Basis::Lab, scale(w / norm(direction), direction))
}

/// Invalid load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    #[error("{what} {value:?} is not finite")]
    NotFinite { what: &'static str, value: Vec3 },
    #[error("{what}: a piecewise-constant profile needs at least one segment")]
    EmptyPiecewise { what: &'static str },
    #[error("{what} at s = {s:e} m evaluated to {value:?}, which is not finite")]
    FunctionNotFinite { what: &'static str, s: f64, value: Vec3 },
}
