//! The paper's parameters and its printed values (only compared with, never output as ours).

use super::*;

/// A helix given as the paper gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelixSpec {
    pub radius: f64,
    pub pitch: f64,
    pub turns: f64,
    pub filament_radius: f64,
}

impl HelixSpec {
    pub fn helix(&self) -> anyhow::Result<Helix> {
        Helix::with_turns(self.radius, self.pitch, self.turns, self.filament_radius)
            .with_context(|| format!("internal error: helix {self:?}"))
    }
}

/// The normal E. coli filament (Figs. 3-5, 7, 8, Sec. III C): R = 0.22 um, P = 2.4 um, four turns,
/// a = 0.01 um. Left-handed, as E. coli's normal filament is.
pub const NORMAL: HelixSpec =
    HelixSpec { radius: 0.22e-6, pitch: -2.4e-6, turns: 4.0, filament_radius: 0.01e-6 };
/// Hoshikawa and Kamiya's close coil (Fig. 6, Sec. III C): R = 0.6 um, P = 0.5 um, 11.5 turns.
pub const CLOSE: HelixSpec =
    HelixSpec { radius: 0.6e-6, pitch: 0.5e-6, turns: 11.5, filament_radius: 0.01e-6 };
/// Viscosity of water, Pa s (Sec. III C).
pub const VISCOSITY: f64 = 1e-3;
/// L/R held fixed while alpha varies in Figs. 3, 4, 7, 8 (Sec. III A: "for the case of L/R = 50").
pub const FIG_L_OVER_R: f64 = 50.0;
/// Points of the alpha grid of Figs. 3, 4, 7, 8.
pub const FIG_POINTS: usize = 400;
/// Points along s of Figs. 5 and 6 when no slender-body segmentation fixes them.
pub const FORCE_POINTS: usize = 100;
/// Reference bending stiffness for solves whose result is rescaled (dz scales as 1/A), N m^2.
pub(crate) const A_REF: f64 = 1e-24;

/// Rotation rate of the E. coli motor, Sec. III C: 100 Hz = 2 pi 100 rad/s.
pub const BERG_OMEGA: f64 = 2.0 * PI * 100.0;
/// Berg's experimental uncertainty on the axial length, m.
pub const BERG_DZ: f64 = 0.2e-6;

/// The paper's printed values (only compared with, never output as ours).
pub mod printed {
    pub const BERG_BOUND: f64 = 1.0e-24;
    pub const HK_RFT: f64 = 1.4e-23;
    pub const HK_SBT: f64 = 3.2e-24;
    pub const FIELD_ESTIMATE: f64 = 0.02;
    pub const WASHIZU_CHI: f64 = 5e-25;
    /// "a fraction of a percent": read as an upper bound of 0.01.
    pub const SMALL_PARAMETER_BOUND: f64 = 0.01;
    /// Table I: (flow, coil, ratio dz_SBT/dz_RFT).
    pub const TABLE1: [(&str, &str, f64); 4] = [
        ("axial", "open", 0.7869),
        ("axial", "close", 0.2362),
        ("rotational", "open", 0.9917),
        ("rotational", "close", 0.3742),
    ];
}
