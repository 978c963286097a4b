//! Rod theories: the clamped-free filament's response to its loads.
//!
//! [`linear`] is the paper's first-order Kirchhoff theory (App. A), solved exactly. Every theory
//! gives its result through [`Deformation`]: the state along s, the tip, sampling. The problem
//! layer, the totals and the profile read only that.

pub mod linear;
pub mod nonlinear;

pub use linear::{LinearRod, RodSolution};

use crate::geometry::{Frame, Helix};
use crate::loads::LoadError;
use crate::numerics::vec3::Vec3;

/// Invalid rod parameters or loads.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RodError {
    #[error("{name} = {value:e} N m^2: must be positive and finite")]
    Stiffness { name: &'static str, value: f64 },
    #[error(transparent)]
    Load(#[from] LoadError),
}

/// State of the deformed rod at arc length s; vectors in lab components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodState {
    pub s: f64,
    /// Undeformed frame at s (use `frame.to_frame` for (n, b, t) components).
    pub frame: Frame,
    /// Internal force F(s), N.
    pub force: Vec3,
    /// Internal moment M(s) about r(s), N m.
    pub moment: Vec3,
    /// Small rotation theta(s) of the material frame, rad.
    pub rotation: Vec3,
    /// Displacement dr(s) of the centreline, m.
    pub displacement: Vec3,
}

/// A solved rod, whatever its theory: the state along s, the tip, sampling.
pub trait Deformation: std::fmt::Debug + Send + Sync {
    /// The rest centreline r0(s), m.
    fn rest_position(&self, s: f64) -> Vec3;
    /// The rest helix, or None for another rest shape (a straight rod).
    fn rest_helix(&self) -> Option<&Helix>;
    /// The distributed loads (K, N) in lab components at s, when the theory evaluates them on the
    /// deformed configuration; None when they are the problem's [`crate::Loading`] on the rest
    /// shape (the linear theory).
    fn load_density(&self, _s: f64) -> Option<(Vec3, Vec3)> {
        None
    }
    /// Contour length L.
    fn length(&self) -> f64;
    /// State at arc length s (clamped to [0, L]).
    fn state(&self, s: f64) -> RodState;
    /// State at the free end s = L.
    fn tip(&self) -> RodState;
    /// States at the n + 1 points s_k = k L / n.
    fn sample(&self, n: usize) -> Vec<RodState>;
    /// Axial extension dz(L) = z . dr(L); positive is extension.
    fn dz(&self) -> f64;
    /// Largest |theta| and |dr| over `samples` + 1 equally spaced points.
    fn max_deflection(&self, samples: usize) -> (f64, f64);
}
