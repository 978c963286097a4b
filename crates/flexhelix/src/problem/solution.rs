//! The result of a problem.

use super::Warning;
use crate::hydro::Resolution;
use crate::loads::Loading;
use crate::numerics::vec3::Vec3;
use crate::rod::Deformation;

/// dz(L) and its normalised forms.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Extension {
    /// z . dr(L), m; positive is extension.
    pub dz: f64,
    pub dz_over_length: f64,
    /// The paper's dimensionless extension for the load kind (Eqs. 23-27).
    pub f: f64,
}

/// Result of [`Problem::solve`].
#[derive(Debug)]
pub struct Solution {
    pub extension: Extension,
    /// The expansion parameter of the load (e.g. zeta_par v R^2 L / A), the scale of dz/L.
    pub small_parameter: f64,
    /// Total force the fluid exerts on the filament, N (zero for non-hydrodynamic loads).
    pub hydrodynamic_force: Vec3,
    /// Total hydrodynamic torque about the origin of Eq. (1), N m.
    pub hydrodynamic_torque: Vec3,
    /// RFT parallel coefficient used for the f normalisation (None without a viscosity).
    pub zeta_par: Option<f64>,
    /// How the hydrodynamic model resolved the filament (`Local` for RFT and for loads that are
    /// not hydrodynamic).
    pub resolution: Resolution,
    pub warnings: Vec<Warning>,
    /// The solved rod (the linear theory's [`crate::rod::RodSolution`]), read through the
    /// theory-independent [`Deformation`].
    pub rod: Box<dyn Deformation>,
    /// The loads of the linear theory (on the rest shape); empty for the nonlinear theory,
    /// whose loads act on the deformed shape ([`Solution::load_density`]).
    pub loading: Loading,
    /// The nonlinear theory's extras (None for the linear theory).
    pub nonlinear: Option<super::NonlinearSummary>,
}

impl Solution {
    /// Force and torque per length (K, N), lab, at s: on the deformed shape for the nonlinear
    /// theory, on the rest helix for the linear one.
    pub fn load_density(&self, s: f64) -> (Vec3, Vec3) {
        if let Some(kn) = self.rod.load_density(s) {
            return kn;
        }
        match self.rod.rest_helix() {
            Some(h) => (self.loading.force_density_lab(h, s), self.loading.torque_density_lab(h, s)),
            None => ([0.0; 3], [0.0; 3]),
        }
    }
}
