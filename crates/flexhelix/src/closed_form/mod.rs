//! Closed-form linear results for the clamped-free helix (Kim & Powers 2005, Secs. III and App. A),
//! re-derived independently in `tools/derive_closed_forms.py` (see `docs/derivations.md`).
//!
//! Conventions (project brief): helix Eq. (1) with signed pitch, `u = sigma L = (L/R) sin(alpha)`,
//! `sigma = sin(alpha)/R` signed, frame components `(1,2,3) = (n, b, t)`, clamped at `s = 0`, free
//! at `s = L`. All results are exact in `R/L` (all orders) for the linear theory. The dimensionless
//! extensions are
//!
//! * axial flow, Eq. (25): `dz/L = zeta_par v R^2 L f_t / A`,
//! * rotation, Eq. (26): `dz/L = zeta_par omega R^3 L f_r / A`,
//! * weight `K = w z`, Eq. (A37) corrected: `dz/L = w R^2 L f_w / A`,
//! * field `E z`, Eq. (27) corrected: `dz/L = chi_a E^2 R^2 f_f / A`,
//! * end force `F z`, Eqs. (23)-(24): `dz/L = F R^2 f / A`,
//!
//! where `dz = z . dr(L)` is the displacement of the free end. For `C != A`,
//! `f = f(C = A) + (A/C - 1) f_twist`; the `*_general` functions take `twist_over_bending = C/A`.
//!
//! Small arguments are evaluated through the Taylor remainders `C_j`, `S_j` of cos and sin so
//! every function keeps ~1e-15 relative accuracy down to `u -> 0` (`alpha -> 0`), where all the
//! extensions vanish like `u^2` (inextensible straight rod).

use crate::error::InvalidParameter;
use crate::numerics::vec3::Vec3;
use std::f64::consts::FRAC_PI_2;
use thiserror::Error;

/// Invalid input to a closed-form function.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ClosedFormError {
    /// Pitch angle outside the open interval (-pi/2, pi/2) or not finite.
    #[error("pitch angle alpha = {0} rad must be finite and in (-pi/2, pi/2)")]
    PitchAngle(f64),
    /// A quantity that must be finite and strictly positive is not.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A quantity that must be finite is not.
    #[error("{name} = {value} must be finite")]
    NotFinite {
        /// Which argument.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Arc length outside the filament.
    #[error("arc length s = {s} must lie in [0, L] with L = {length}")]
    ArcLength {
        /// The offending arc length.
        s: f64,
        /// Contour length L.
        length: f64,
    },
    /// The leading-order rotation result `cot(alpha)` diverges at `alpha = 0`.
    #[error("leading-order f_r = cot(alpha) diverges at alpha = {0}; use f_rotation (exact, finite)")]
    LeadingRotationAtZero(f64),
}

/// Result alias for this module.
pub type Result<T> = std::result::Result<T, ClosedFormError>;

/// The six loadings with a closed-form extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadKind {
    /// RFT axial flow, fluid at `+v z` past the fixed filament, Eqs. (25), (28), (A22)-(A24).
    AxialFlow,
    /// RFT rotation at `omega z` about the helix axis, Eqs. (26), (29), (A25)-(A27).
    Rotation,
    /// Uniform force per length `w z`, Eqs. (A28)-(A30), (A37).
    Weight,
    /// Polarizable filament in a field `E z`, Eqs. (22), (27), (30), (A38)-(A40).
    Field,
    /// End force `F z` on the helix axis, end moment `(p - r(L)) x F`, Eq. (23).
    EndForceAxis,
    /// End force `F z` at the tip `r(L)`, no end moment, Eq. (24).
    EndForceTip,
}

// ---------------------------------------------------------------------------------------------
// Input validation

fn check_alpha(alpha: f64) -> Result<(f64, f64)> {
    if alpha.is_finite() && alpha.abs() < FRAC_PI_2 {
        Ok(alpha.sin_cos())
    } else {
        Err(ClosedFormError::PitchAngle(alpha))
    }
}

fn check_positive(name: &'static str, value: f64) -> Result<f64> {
    Ok(InvalidParameter::positive(name, value, "")?)
}

fn check_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(ClosedFormError::NotFinite { name, value }) }
}

fn check_vec(name: &'static str, v: Vec3) -> Result<Vec3> {
    for x in v {
        check_finite(name, x)?;
    }
    Ok(v)
}

fn check_arc(s: f64, length: f64) -> Result<f64> {
    if s.is_finite() && (0.0..=length).contains(&s) {
        Ok(s)
    } else {
        Err(ClosedFormError::ArcLength { s, length })
    }
}

// ---------------------------------------------------------------------------------------------
// Taylor remainders of cos and sin

/// `m!` for small `m` (exact in f64 up to 22!).
fn factorial(m: usize) -> f64 {
    (1..=m).fold(1.0, |acc, k| acc * k as f64)
}

/// Shared series/direct evaluation of `sum_{m>=0} (-1)^m w^(2m) / (2m + off)!`.
fn remainder_series(off: usize, w: f64) -> f64 {
    let w2 = w * w;
    let mut term = 1.0 / factorial(off);
    let mut sum = term;
    for m in 0..80 {
        term *= -w2 / (((2 * m + off + 1) * (2 * m + off + 2)) as f64);
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() {
            break;
        }
    }
    sum
}

/// Below `|w| < 1.5 (j + 1)` the series is used, above it the direct form (both ~5e-16 there).
fn remainder_switch(j: usize) -> f64 {
    1.5 * (j as f64 + 1.0)
}

/// `C_j(w) = sum_{m>=0} (-1)^m w^(2m)/(2m+2j)!`, i.e.
/// `cos w = sum_{m<j} (-1)^m w^(2m)/(2m)! + (-1)^j w^(2j) C_j(w)`.
/// `C_0 = cos w`, `C_1 = (1 - cos w)/w^2`, `C_2 = (cos w - 1 + w^2/2)/w^4`, ...
fn rem_cos(j: usize, w: f64) -> f64 {
    if j == 0 {
        return w.cos();
    }
    if w.abs() < remainder_switch(j) {
        return remainder_series(2 * j, w);
    }
    let w2 = w * w;
    if j == 1 {
        let h = (0.5 * w).sin();
        return 2.0 * h * h / w2;
    }
    let p = (0..j).rev().fold(0.0, |p, m| p * (-w2) + 1.0 / factorial(2 * m));
    let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
    sign * (w.cos() - p) / w2.powi(j as i32)
}

/// `S_j(w) = sum_{m>=0} (-1)^m w^(2m)/(2m+2j+1)!`, i.e.
/// `sin w = sum_{m<j} (-1)^m w^(2m+1)/(2m+1)! + (-1)^j w^(2j+1) S_j(w)`.
/// `S_0 = sin(w)/w`, `S_1 = (w - sin w)/w^3`, `S_2 = (sin w - w + w^3/6)/w^5`, ...
fn rem_sin(j: usize, w: f64) -> f64 {
    if w.abs() < remainder_switch(j) {
        return remainder_series(2 * j + 1, w);
    }
    if j == 0 {
        return w.sin() / w;
    }
    let w2 = w * w;
    let p = (0..j).rev().fold(0.0, |p, m| p * (-w2) + 1.0 / factorial(2 * m + 1));
    let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
    sign * (w.sin() - w * p) / (w * w2.powi(j as i32))
}

// ---------------------------------------------------------------------------------------------
// Kernels of u (or q): entire functions, reduced form (no cancellation) for |u| < 2, direct above.

const KERNEL_SWITCH: f64 = 2.0;

/// `k_t(u) = 1/2 - sin(u)/u + (1 - cos u)/u^2 = u^2 [S_1(u) - C_2(u)]` (= f_w for C = A).
fn k_t(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u * u * (rem_sin(1, u) - rem_cos(2, u))
    } else {
        let h = (0.5 * u).sin();
        (u * u - 2.0 * u * u.sin() + 4.0 * h * h) / (2.0 * u * u)
    }
}

/// `k_t(u)/u = u [S_1(u) - C_2(u)]`.
fn k_t_over_u(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH { u * (rem_sin(1, u) - rem_cos(2, u)) } else { k_t(u) / u }
}

/// `k_e(u) = 1 - sin(u)/u = u^2 S_1(u)`.
fn k_e(u: f64) -> f64 {
    u * u * rem_sin(1, u)
}

/// `P_t = (2u^2 - 8u sin u + 2u sin 2u - 16 cos u + 3 cos 2u + 13)/(8u^2)`
/// `= u^4 [2 C_3(u) - 24 C_3(2u) - S_2(u) + 8 S_2(2u)]`.
fn p_t(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(4)
            * (2.0 * rem_cos(3, u) - 24.0 * rem_cos(3, 2.0 * u) - rem_sin(2, u) + 8.0 * rem_sin(2, 2.0 * u))
    } else {
        let (s1, c1) = u.sin_cos();
        let (s2, c2) = (2.0 * u).sin_cos();
        (2.0 * u * u - 8.0 * u * s1 + 2.0 * u * s2 - 16.0 * c1 + 3.0 * c2 + 13.0) / (8.0 * u * u)
    }
}

/// `Q_t = (6u^2 - 8u sin u - 2u sin 2u + 16 cos u - 7 cos 2u - 9)/(8u^2)`
/// `= u^6 [2 C_4(u) - 224 C_4(2u) + S_3(u) + 32 S_3(2u)]`.
fn q_t(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(6)
            * (2.0 * rem_cos(4, u) - 224.0 * rem_cos(4, 2.0 * u) + rem_sin(3, u) + 32.0 * rem_sin(3, 2.0 * u))
    } else {
        let (s1, c1) = u.sin_cos();
        let (s2, c2) = (2.0 * u).sin_cos();
        (6.0 * u * u - 8.0 * u * s1 - 2.0 * u * s2 + 16.0 * c1 - 7.0 * c2 - 9.0) / (8.0 * u * u)
    }
}

/// `P_r = (-4u^2 + 4u sin 2u - 32 cos u + 10 cos 2u + 22)/(8u^2)`
/// `= u^4 [4 C_3(u) - 80 C_3(2u) + 16 S_2(2u)]`.
fn p_r(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(4) * (4.0 * rem_cos(3, u) - 80.0 * rem_cos(3, 2.0 * u) + 16.0 * rem_sin(2, 2.0 * u))
    } else {
        let c1 = u.cos();
        let (s2, c2) = (2.0 * u).sin_cos();
        (-4.0 * u * u + 4.0 * u * s2 - 32.0 * c1 + 10.0 * c2 + 22.0) / (8.0 * u * u)
    }
}

/// `P_w = (2u^2 - 4u sin u - cos 2u + 1)/(4u^2) = u^4 [16 C_3(2u) - S_2(u)]`.
fn p_w(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(4) * (16.0 * rem_cos(3, 2.0 * u) - rem_sin(2, u))
    } else {
        (2.0 * u * u - 4.0 * u * u.sin() - (2.0 * u).cos() + 1.0) / (4.0 * u * u)
    }
}

/// `P_e = (6u - 8 sin u + sin 2u)/(4u) = u^4 [8 S_2(2u) - 2 S_2(u)]`.
fn p_e(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(4) * (8.0 * rem_sin(2, 2.0 * u) - 2.0 * rem_sin(2, u))
    } else {
        (6.0 * u - 8.0 * u.sin() + (2.0 * u).sin()) / (4.0 * u)
    }
}

/// `N_a = (u cos u + 2u - 3 sin u)/u^2 = u^3 [C_2(u) - 3 S_2(u)]` (also the `e(q)` moment kernel).
fn n_a(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(3) * (rem_cos(2, u) - 3.0 * rem_sin(2, u))
    } else {
        (u * u.cos() + 2.0 * u - 3.0 * u.sin()) / (u * u)
    }
}

/// `N_a(u)/u = u^2 [C_2(u) - 3 S_2(u)]`.
fn n_a_over_u(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH { u * u * (rem_cos(2, u) - 3.0 * rem_sin(2, u)) } else { n_a(u) / u }
}

/// `N_t = (8u cos u - 2u cos 2u + 24u - 40 sin u + 5 sin 2u)/(8u^2)`
/// `= u^5 [-C_3(u) + 16 C_3(2u) + 5 S_3(u) - 80 S_3(2u)]`.
fn n_t(u: f64) -> f64 {
    if u.abs() < KERNEL_SWITCH {
        u.powi(5)
            * (-rem_cos(3, u) + 16.0 * rem_cos(3, 2.0 * u) + 5.0 * rem_sin(3, u) - 80.0 * rem_sin(3, 2.0 * u))
    } else {
        let (s1, c1) = u.sin_cos();
        let (s2, c2) = (2.0 * u).sin_cos();
        (8.0 * u * c1 - 2.0 * u * c2 + 24.0 * u - 40.0 * s1 + 5.0 * s2) / (8.0 * u * u)
    }
}

/// Moment kernel `a(q) = (q cos q - sin q)/q^2 = q [S_1(q) - C_1(q)]`.
fn m_a(q: f64) -> f64 {
    if q.abs() < KERNEL_SWITCH {
        q * (rem_sin(1, q) - rem_cos(1, q))
    } else {
        (q * q.cos() - q.sin()) / (q * q)
    }
}

/// Moment kernel `b(q) = (q sin q + 2 cos q - 2)/q^2 = q^2 [2 C_2(q) - S_1(q)]`.
fn m_b(q: f64) -> f64 {
    if q.abs() < KERNEL_SWITCH {
        q * q * (2.0 * rem_cos(2, q) - rem_sin(1, q))
    } else {
        (q * q.sin() + 2.0 * q.cos() - 2.0) / (q * q)
    }
}

/// Moment kernel `d(q) = (1 - cos q - q sin q)/q^2 = C_1(q) - S_0(q)`.
fn m_d(q: f64) -> f64 {
    if q.abs() < KERNEL_SWITCH {
        rem_cos(1, q) - rem_sin(0, q)
    } else {
        let h = (0.5 * q).sin();
        (2.0 * h * h - q * q.sin()) / (q * q)
    }
}

/// Moment kernel `g(q) = (2 sin q - q - q cos q)/q^2 = q [C_1(q) - 2 S_1(q)]`.
fn m_g(q: f64) -> f64 {
    if q.abs() < KERNEL_SWITCH {
        q * (rem_cos(1, q) - 2.0 * rem_sin(1, q))
    } else {
        (2.0 * q.sin() - q - q * q.cos()) / (q * q)
    }
}

// ---------------------------------------------------------------------------------------------
// Dimensionless extensions

/// Dimensionless extension `f` of `loading`, exact in `R/L`, for twist-to-bending ratio
/// `twist_over_bending = C/A`. With `S = sin a`, `c = cos a`, `u = (L/R) S`, `g = A/C - 1`:
///
/// * `f_t = 1 - 2 sin(u)/u + 2(1 - cos u)/u^2 + g S^2 [P_t(u) + S^2 Q_t(u)]`
/// * `f_r = cot(a) [1 - 2 sin(u)/u + 2(1 - cos u)/u^2] + g S c [P_r(u) + S^2 Q_t(u)]`
/// * `f_w = 1/2 - sin(u)/u + (1 - cos u)/u^2 + g S^2 P_w(u)`
/// * `f_f = 2c (1 - sin(u)/u) + g S^2 c P_e(u)`
/// * `f_axis = (1 - sin(u)/u)(1 + g S^2)`
/// * `f_tip = 2(1 - sin(u)/u) + g S^2 P_e(u)`
///
/// with `P_t = (2u^2 - 8u sin u + 2u sin 2u - 16 cos u + 3 cos 2u + 13)/(8u^2)`,
/// `Q_t = (6u^2 - 8u sin u - 2u sin 2u + 16 cos u - 7 cos 2u - 9)/(8u^2)`,
/// `P_r = (-4u^2 + 4u sin 2u - 32 cos u + 10 cos 2u + 22)/(8u^2)`,
/// `P_w = (2u^2 - 4u sin u - cos 2u + 1)/(4u^2)`, `P_e = (6u - 8 sin u + sin 2u)/(4u)`.
/// For `C = A` these confirm Eqs. (23), (24), (30) and the figures' `f_t, f_r, f_w`.
pub fn extension_factor(
    loading: LoadKind,
    alpha: f64,
    l_over_r: f64,
    twist_over_bending: f64,
) -> Result<f64> {
    let (s, c) = check_alpha(alpha)?;
    let lr = check_positive("L/R", l_over_r)?;
    let g = 1.0 / check_positive("C/A", twist_over_bending)? - 1.0;
    let u = lr * s;
    let s2 = s * s;
    let f = match loading {
        LoadKind::AxialFlow => 2.0 * k_t(u) + g * s2 * (p_t(u) + s2 * q_t(u)),
        // cot(a) k(u) = c (L/R) k(u)/u: finite as a -> 0.
        LoadKind::Rotation => c * (2.0 * lr * k_t_over_u(u) + g * s * (p_r(u) + s2 * q_t(u))),
        LoadKind::Weight => k_t(u) + g * s2 * p_w(u),
        LoadKind::Field => c * (2.0 * k_e(u) + g * s2 * p_e(u)),
        LoadKind::EndForceAxis => k_e(u) * (1.0 + g * s2),
        LoadKind::EndForceTip => 2.0 * k_e(u) + g * s2 * p_e(u),
    };
    Ok(f)
}

/// Leading order of [`extension_factor`] as `R/L -> 0` (`u -> infinity` at fixed `alpha`), `g = A/C - 1`:
/// `f_t -> 1 + g S^2 (1 + 3S^2)/4`, `f_r -> cot a + g S c (3S^2 - 2)/4`, `f_w -> 1/2 + g S^2/2`,
/// `f_f -> 2c + 3 g S^2 c/2`, `f_axis -> 1 + g S^2`, `f_tip -> 2 + 3 g S^2/2`.
/// The relative error of the leading form is `O(R/L)` (oscillating, envelope `~ 2/|u|`).
/// For `C = A`: Eqs. (28), (29), the corrected sentence after Eq. (23), Figs. 3, 4, 7, 8.
pub fn extension_factor_leading(loading: LoadKind, alpha: f64, twist_over_bending: f64) -> Result<f64> {
    let (s, c) = check_alpha(alpha)?;
    let g = 1.0 / check_positive("C/A", twist_over_bending)? - 1.0;
    let s2 = s * s;
    let f = match loading {
        LoadKind::AxialFlow => 1.0 + 0.25 * g * s2 * (1.0 + 3.0 * s2),
        LoadKind::Rotation => {
            if s == 0.0 {
                return Err(ClosedFormError::LeadingRotationAtZero(alpha));
            }
            c / s + 0.25 * g * s * c * (3.0 * s2 - 2.0)
        }
        LoadKind::Weight => 0.5 + 0.5 * g * s2,
        LoadKind::Field => 2.0 * c + 1.5 * g * s2 * c,
        LoadKind::EndForceAxis => 1.0 + g * s2,
        LoadKind::EndForceTip => 2.0 + 1.5 * g * s2,
    };
    Ok(f)
}

/// Axial flow, `C = A`: `f_t = 1 - 2 sin(u)/u + 2(1 - cos u)/u^2`, `u = (L/R) sin a`;
/// `dz/L = zeta_par v R^2 L f_t / A` (Eq. 25; Eq. 28 is its leading order, `zeta_0 = zeta_par`).
pub fn f_axial_flow(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::AxialFlow, alpha, l_over_r, 1.0)
}

/// Rotation, `C = A`: `f_r = cot(a) f_t`; `dz/L = zeta_par omega R^3 L f_r / A` (Eq. 26).
/// Odd in `alpha`, finite (`-> 0`) as `alpha -> 0`.
pub fn f_rotation(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::Rotation, alpha, l_over_r, 1.0)
}

/// Weight `K = w z`, `C = A`: `f_w = f_t/2`; `dz/L = w R^2 L f_w / A` (Eq. A37 corrected: no 1/2).
pub fn f_weight(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::Weight, alpha, l_over_r, 1.0)
}

/// Field `E z`, `C = A`: `f_f = 2 cos(a) (1 - sin(u)/u)`; `dz/L = chi_a E^2 R^2 f_f / A`
/// (Eq. 30; Eq. 27 corrected to `R^2`).
pub fn f_field(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::Field, alpha, l_over_r, 1.0)
}

/// End force on the axis, `C = A`: `f_axis = 1 - sin(u)/u` (Eq. 23, confirmed), `dz/L = F R^2 f / A`.
/// `dz` is the displacement of the tip `r(L)`.
pub fn f_end_force_axis(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::EndForceAxis, alpha, l_over_r, 1.0)
}

/// End force at the tip, no end moment, `C = A`: `f_tip = 2(1 - sin(u)/u)` (Eq. 24, confirmed).
pub fn f_end_force_tip(alpha: f64, l_over_r: f64) -> Result<f64> {
    extension_factor(LoadKind::EndForceTip, alpha, l_over_r, 1.0)
}

/// [`f_axial_flow`] for independent twist stiffness, `twist_over_bending = C/A`.
pub fn f_axial_flow_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::AxialFlow, alpha, l_over_r, twist_over_bending)
}

/// [`f_rotation`] for independent twist stiffness, `twist_over_bending = C/A`.
pub fn f_rotation_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::Rotation, alpha, l_over_r, twist_over_bending)
}

/// [`f_weight`] for independent twist stiffness, `twist_over_bending = C/A`.
pub fn f_weight_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::Weight, alpha, l_over_r, twist_over_bending)
}

/// [`f_field`] for independent twist stiffness, `twist_over_bending = C/A`.
pub fn f_field_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::Field, alpha, l_over_r, twist_over_bending)
}

/// [`f_end_force_axis`] for independent twist stiffness: `(1 - sin(u)/u)(cos^2 a + (A/C) sin^2 a)`.
pub fn f_end_force_axis_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::EndForceAxis, alpha, l_over_r, twist_over_bending)
}

/// [`f_end_force_tip`] for independent twist stiffness, `twist_over_bending = C/A`.
pub fn f_end_force_tip_general(alpha: f64, l_over_r: f64, twist_over_bending: f64) -> Result<f64> {
    extension_factor(LoadKind::EndForceTip, alpha, l_over_r, twist_over_bending)
}

/// Leading order of `f_t` (`C = A`): 1 (Eq. 28, Fig. 3).
pub fn f_axial_flow_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::AxialFlow, alpha, 1.0)
}

/// Leading order of `f_r` (`C = A`): `cot(alpha)` (Eq. 29, Fig. 4); error at `alpha = 0`.
pub fn f_rotation_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::Rotation, alpha, 1.0)
}

/// Leading order of `f_w` (`C = A`): 1/2 (Fig. 8).
pub fn f_weight_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::Weight, alpha, 1.0)
}

/// Leading order of `f_f` (`C = A`): `2 cos(alpha)` (Fig. 7).
pub fn f_field_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::Field, alpha, 1.0)
}

/// Leading order of `f_axis` (`C = A`): 1 (`dz/L = F R^2/A`, the corrected sentence after Eq. 23).
pub fn f_end_force_axis_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::EndForceAxis, alpha, 1.0)
}

/// Leading order of `f_tip` (`C = A`): 2 (Eq. 24).
pub fn f_end_force_tip_leading(alpha: f64) -> Result<f64> {
    extension_factor_leading(LoadKind::EndForceTip, alpha, 1.0)
}

// ---------------------------------------------------------------------------------------------
// Loads in frame components

/// RFT axial-flow load, fluid at `+v z` past the fixed filament (Eq. 9 with `zeta_perp = 2 zeta_par`):
/// `K = zeta_par v (0, 2 sin a, cos a)` (Eqs. A22-A24; A24 corrected: the factor `v`).
pub fn axial_flow_load(alpha: f64, zeta_par: f64, v: f64) -> Result<Vec3> {
    let (s, c) = check_alpha(alpha)?;
    let k = check_positive("zeta_par", zeta_par)? * check_finite("v", v)?;
    Ok([0.0, 2.0 * k * s, k * c])
}

/// RFT rotation load, filament turning at `omega z` about the axis:
/// `K = zeta_par omega R (0, 2 cos a, -sin a)` (Eqs. A25-A27).
pub fn rotation_load(alpha: f64, radius: f64, zeta_par: f64, omega: f64) -> Result<Vec3> {
    let (s, c) = check_alpha(alpha)?;
    let k = check_positive("zeta_par", zeta_par)?
        * check_finite("omega", omega)?
        * check_positive("radius", radius)?;
    Ok([0.0, 2.0 * k * c, -k * s])
}

/// Uniform force per length `w z`: `K = (0, w sin a, w cos a)` (Eqs. A28-A30).
pub fn weight_load(alpha: f64, w: f64) -> Result<Vec3> {
    let (s, c) = check_alpha(alpha)?;
    let w = check_finite("w", w)?;
    Ok([0.0, w * s, w * c])
}

/// Field torque per length for `E z`, Eq. (22) `N = chi_a (t.E)(t x E)`:
/// `N = (-chi_a E^2 sin a cos a, 0, 0)` (corrects the text below A37: sign, and no factor R).
pub fn field_torque_density(alpha: f64, chi_a_e2: f64) -> Result<Vec3> {
    let (s, c) = check_alpha(alpha)?;
    let x = check_finite("chi_a E^2", chi_a_e2)?;
    Ok([-x * s * c, 0.0, 0.0])
}

// ---------------------------------------------------------------------------------------------
// Internal force and moment along s

/// Eqs. (A31)-(A36) corrected/extended: internal force `F(s)` and moment `M(s)` (frame components
/// `(n, b, t)`) for a uniform frame-constant load `k = (K1, K2, K3)`, free end. With `l = L - s`,
/// `q = sigma l` (signed `sigma = sin(a)/R`), `S = sin a`, `c = cos a`:
///
/// * `F1 = l [K1 sin(q)/q + (K3 S - K2 c)(1 - cos q)/q]`
/// * `F2 = l [K2 sin(q)/q + K1 c (1 - cos q)/q + (K2 S^2 + K3 S c)(q - sin q)/q]`
/// * `F3 = l [K3 - K1 S (1 - cos q)/q + (K2 S c - K3 S^2)(q - sin q)/q]`
/// * `M1 = l^2 [K1 c a + (K2 S^2 + K3 S c) b + K2 d]`
/// * `M2 = l^2 [-K1 (S^2 b + d) + K2 c (a - S^2 e) + K3 S (S^2 e + g)]`
/// * `M3 = l^2 [-K1 S c b + K2 S (S^2 e + g) + K3 S^2 c e]`
///
/// with `a = (q cos q - sin q)/q^2`, `b = (q sin q + 2 cos q - 2)/q^2`, `d = (1 - cos q - q sin q)/q^2`,
/// `e = (q cos q + 2q - 3 sin q)/q^2`, `g = (2 sin q - q - q cos q)/q^2`. For `K1 = 0` this equals
/// the printed A31-A36 with the signed sigma; the K1 terms are new.
pub fn uniform_load_force_moment(
    alpha: f64,
    radius: f64,
    length: f64,
    k: Vec3,
    s: f64,
) -> Result<(Vec3, Vec3)> {
    let (sa, c) = check_alpha(alpha)?;
    let r = check_positive("radius", radius)?;
    let len = check_positive("length", length)?;
    let [k1, k2, k3] = check_vec("K", k)?;
    let s = check_arc(s, len)?;
    let l = len - s;
    let q = sa / r * l;
    let s2 = sa * sa;
    let s0q = rem_sin(0, q);
    let c1q = q * rem_cos(1, q); // (1 - cos q)/q
    let s1q = q * q * rem_sin(1, q); // (q - sin q)/q
    let f = [
        l * (k1 * s0q + (k3 * sa - k2 * c) * c1q),
        l * (k2 * s0q + k1 * c * c1q + (k2 * s2 + k3 * sa * c) * s1q),
        l * (k3 - k1 * sa * c1q + (k2 * sa * c - k3 * s2) * s1q),
    ];
    let (a, b, d, e, g) = (m_a(q), m_b(q), m_d(q), n_a(q), m_g(q));
    let l2 = l * l;
    let m = [
        l2 * (k1 * c * a + (k2 * s2 + k3 * sa * c) * b + k2 * d),
        l2 * (-k1 * (s2 * b + d) + k2 * c * (a - s2 * e) + k3 * sa * (s2 * e + g)),
        l2 * (-k1 * sa * c * b + k2 * sa * (s2 * e + g) + k3 * s2 * c * e),
    ];
    Ok((f, m))
}

/// End extension `dz(L)` for a uniform frame-constant load `k = (K1, K2, K3)` (force per length),
/// bending stiffness `A`, twist stiffness `C`:
/// `dz = (R^2 L^2/A) { (L/R) [K1 c N_a(u) + K2 k_t(u)]/u + (A/C - 1) [K1 S c N_t(u)
///  + K2 S (P_r(u)/2 + S^2 Q_t(u)) + K3 S^2 c Q_t(u)] }`, `u = (L/R) sin a`, with
/// `k_t = 1/2 - sin(u)/u + (1 - cos u)/u^2`, `N_a = (u cos u + 2u - 3 sin u)/u^2`,
/// `N_t = (8u cos u - 2u cos 2u + 24u - 40 sin u + 5 sin 2u)/(8u^2)` and `P_r`, `Q_t` as in
/// [`extension_factor`]. A purely tangential load (`K3`) gives no extension when `C = A`.
pub fn uniform_load_extension(
    alpha: f64,
    radius: f64,
    length: f64,
    bending_stiffness: f64,
    twist_stiffness: f64,
    k: Vec3,
) -> Result<f64> {
    let (s, c) = check_alpha(alpha)?;
    let r = check_positive("radius", radius)?;
    let len = check_positive("length", length)?;
    let a = check_positive("bending stiffness A", bending_stiffness)?;
    let cc = check_positive("twist stiffness C", twist_stiffness)?;
    let [k1, k2, k3] = check_vec("K", k)?;
    let lr = len / r;
    let u = lr * s;
    let s2 = s * s;
    let g_a = lr * (k1 * c * n_a_over_u(u) + k2 * k_t_over_u(u));
    let qt = q_t(u);
    let g_t = k1 * s * c * n_t(u) + k2 * s * (0.5 * p_r(u) + s2 * qt) + k3 * s2 * c * qt;
    Ok(r * r * len * len / a * (g_a + (a / cc - 1.0) * g_t))
}

/// Moment (frame components) for an end force `F z` applied at the tip with no end moment
/// (Eq. 24), `q = sigma (L - s)`: `M = R F (sin[sigma(s-L)], cos a {cos[sigma(s-L)] - 1},
/// sin a {1 - cos[sigma(s-L)]})`. Corrects A19-A20 (spurious `cos a`); A21 is right.
pub fn end_force_tip_moment(alpha: f64, radius: f64, length: f64, force: f64, s: f64) -> Result<Vec3> {
    let (sa, c) = check_alpha(alpha)?;
    let r = check_positive("radius", radius)?;
    let len = check_positive("length", length)?;
    let f = check_finite("force", force)?;
    let s = check_arc(s, len)?;
    let q = sa / r * (len - s);
    let h = (0.5 * q).sin();
    let one_minus_cos = 2.0 * h * h;
    Ok([-r * f * q.sin(), -r * f * c * one_minus_cos, r * f * sa * one_minus_cos])
}

/// Moment (frame components, constant along s) for an end force `F z` whose line of action is the
/// helix axis, end moment `(p - r(L)) x F` with `p = (0, 0, z(L))` (Eq. 23):
/// `M = R F (0, -cos a, sin a) = R F phi_hat` (corrects the App. A text `(-cos a, sin a, 0)`).
pub fn end_force_axis_moment(alpha: f64, radius: f64, force: f64) -> Result<Vec3> {
    let (sa, c) = check_alpha(alpha)?;
    let r = check_positive("radius", radius)?;
    let f = check_finite("force", force)?;
    Ok([0.0, -r * f * c, r * f * sa])
}

/// Eqs. (A38)-(A40) corrected: moment (frame components) in a field `E z`, `F = 0`, `M(L) = 0`;
/// identical to [`end_force_tip_moment`] with `F = chi_a E^2 cos a`:
/// `M = R chi_a E^2 cos a (sin[sigma(s-L)], cos a {cos[sigma(s-L)] - 1}, sin a {1 - cos[sigma(s-L)]})`.
/// A38, A39 are right as printed; A40 lacks the factor `cos a`.
pub fn field_moment(alpha: f64, radius: f64, length: f64, chi_a_e2: f64, s: f64) -> Result<Vec3> {
    let (_, c) = check_alpha(alpha)?;
    let x = check_finite("chi_a E^2", chi_a_e2)?;
    end_force_tip_moment(alpha, radius, length, x * c, s)
}

#[cfg(test)]
mod tests;
