//! End treatment: the radius profile a(s) of an open filament.
//!
//! Slender-body theory is an expansion in a/L: it cannot resolve the flow around a blunt end,
//! and the operator is ill-posed at scales below a, so the ends are modelled by a radius that
//! tapers to zero (Johnson 1980; Götz 2000), entering the local coefficient
//! Lambda(s) = ln(4 s (L - s) / a(s)^2) and the rotlet 4 pi mu a(s)^2.

use super::KrError;

/// How the radius of an open filament goes to zero at its ends (closed loops have none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ends {
    /// Constant radius a with ellipsoidal caps of `length` l (m) at both ends:
    /// a(s)^2 = a^2 (2 s/l - s^2/l^2) for s < l, mirrored at s = L, a^2 between.
    /// The default is l = 5 a ([`Ends::default_cap`]).
    Cap { length: f64 },
    /// The whole filament a prolate spheroid of largest radius a: a(s)^2 = 4 a^2 s (L - s) / L^2.
    /// Then Lambda = ln(L^2/a^2) is constant (Johnson 1980).
    Spheroid,
}

/// Default cap length, in filament radii.
pub const DEFAULT_CAP_OVER_RADIUS: f64 = 5.0;

impl Ends {
    /// Caps of the default length 5 a.
    pub fn default_cap(radius: f64) -> Ends {
        Ends::Cap { length: DEFAULT_CAP_OVER_RADIUS * radius }
    }

    pub(crate) fn validate(&self, length: f64, radius: f64) -> Result<(), KrError> {
        if let Ends::Cap { length: l } = *self {
            let min = super::panels::MIN_CAP_OVER_RADIUS * radius;
            if !(l.is_finite() && l >= min * (1.0 - 1e-12) && 2.0 * l < length) {
                return Err(KrError::BadEnds {
                    name: "cap_length",
                    value: l,
                    reason: format!(
                        "must be at least {} a = {min:e} m (the operator is ill-posed below the radius) \
                         and shorter than half the filament length L/2 = {:e} m",
                        super::panels::MIN_CAP_OVER_RADIUS,
                        0.5 * length
                    ),
                });
            }
        }
        Ok(())
    }

    /// a(s)^2 of an open filament of length L and largest radius a with these ends (it sets
    /// Lambda(s) and the rotlet 4 pi mu a(s)^2).
    pub fn radius_squared(&self, radius: f64, length: f64, s: f64) -> f64 {
        radius_squared(Some(*self), radius, length, s)
    }

    /// Cap length (the end breakpoint of the panel layout), if any.
    pub(crate) fn cap(&self) -> Option<f64> {
        match *self {
            Ends::Cap { length } => Some(length),
            Ends::Spheroid => None,
        }
    }
}

/// a(s)^2 for an open filament of length L and radius a, or a closed loop (`ends` = None).
pub(crate) fn radius_squared(ends: Option<Ends>, radius: f64, length: f64, s: f64) -> f64 {
    let a2 = radius * radius;
    match ends {
        None => a2,
        Some(Ends::Spheroid) => 4.0 * a2 * s * (length - s) / (length * length),
        Some(Ends::Cap { length: l }) => {
            let x = s.min(length - s);
            if x < l { a2 * (2.0 * x / l - x * x / (l * l)) } else { a2 }
        }
    }
}
