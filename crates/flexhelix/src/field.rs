//! Torque on a polarizable filament in an external field, Eqs. (21)-(22).
//!
//! N = chi_a (t.E)(t x E) per unit length. Electric: E in V/m and chi_a (the anisotropy of the
//! polarizability per length) in C m/V. Magnetic: B in T and chi_a in A m/T (magnetization per
//! length, A m, per tesla) with the same formula. Either way N is in N m/m = N.

use crate::geometry::Helix;
use crate::loads::{Basis, Distributed};
use crate::numerics::vec3::{Vec3, cross, dot, scale};

/// Torque density of Eq. (22) for a uniform field `field` (lab vector). For a field along the
/// helix axis the frame components are constant: N = -chi_a E^2 sin(alpha) cos(alpha) n
/// (ERRATA: the printed N1 below A37 has the wrong sign and a spurious factor R).
pub fn field_torque(helix: &Helix, susceptibility_anisotropy: f64, field: Vec3) -> Distributed {
    let chi = susceptibility_anisotropy;
    let torque = move |t: Vec3| scale(chi * dot(t, field), cross(t, field));
    if field[0] == 0.0 && field[1] == 0.0 {
        let f0 = helix.frame(0.0);
        Distributed::constant(Basis::Frame, f0.to_frame(torque(f0.t)))
    } else {
        let h = *helix;
        Distributed::function(Basis::Lab, move |s| torque(h.frame(s).t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::Profile;

    #[test]
    fn axial_field_components() {
        for pitch in [2.4e-6, -2.4e-6] {
            let h = Helix::with_turns(0.22e-6, pitch, 4.0, 0.01e-6).unwrap();
            let (chi, e) = (5e-25, 1e6);
            let Profile::Constant(n) = field_torque(&h, chi, [0.0, 0.0, e]).profile else { panic!() };
            let (sa, ca) = h.pitch_angle().sin_cos();
            let expect = [-chi * e * e * sa * ca, 0.0, 0.0];
            for i in 0..3 {
                assert!((n[i] - expect[i]).abs() < 1e-15 * chi * e * e);
            }
        }
    }

    #[test]
    fn torque_is_perpendicular_and_even_in_field() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 1.5, 0.01e-6).unwrap();
        let e = [3.0, -1.0, 2.0];
        let n = field_torque(&h, 2.0, e);
        let m = field_torque(&h, 2.0, scale(-1.0, e));
        for s in [0.0, 0.2e-6, 1.1e-6] {
            let (a, b) = (n.lab(&h, s), m.lab(&h, s));
            assert!(dot(a, h.frame(s).t).abs() < 1e-12 && dot(a, e).abs() < 1e-12);
            for i in 0..3 {
                assert!((a[i] - b[i]).abs() < 1e-12);
            }
        }
    }
}
