//! Complete elliptic integral of the first kind by the arithmetic-geometric mean:
//! K(k) = pi / (2 AGM(1, sqrt(1 - k^2))) (modulus k, not parameter m = k^2).

use std::f64::consts::PI;

/// Arithmetic-geometric mean of a, b > 0 (quadratic convergence; exact to rounding).
pub fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..64 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        if (an - bn).abs() <= 1e-16 * an {
            return 0.5 * (an + bn);
        }
        a = an;
        b = bn;
    }
    0.5 * (a + b)
}

/// K(k) for 0 <= k < 1 (infinite at k = 1, NaN outside [0, 1]).
pub fn complete_first_kind(k: f64) -> f64 {
    if !(0.0..=1.0).contains(&k) {
        return f64::NAN;
    }
    if k == 1.0 {
        return f64::INFINITY;
    }
    PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_series() {
        assert!((complete_first_kind(0.0) - PI / 2.0).abs() < 1e-16);
        // K(1/sqrt 2) = Gamma(1/4)^2 / (4 sqrt(pi)).
        let gamma_quarter = 3.625_609_908_221_908_f64;
        let exact = gamma_quarter * gamma_quarter / (4.0 * PI.sqrt());
        assert!((complete_first_kind(0.5f64.sqrt()) - exact).abs() < 1e-15 * exact);
        // Against the series K = pi/2 Sum [(2n)! / (2^2n n!^2)]^2 k^2n for small k.
        let k: f64 = 0.3;
        let mut term = 1.0;
        let mut sum = 1.0;
        for n in 1..60 {
            let r = (2 * n - 1) as f64 / (2 * n) as f64;
            term *= r * r * k * k;
            sum += term;
        }
        assert!((complete_first_kind(k) - PI / 2.0 * sum).abs() < 1e-15);
        // Quadrature of Int_0^{pi/2} dt / sqrt(1 - k^2 sin^2 t) at k = 0.9 (midpoint, fine).
        let k: f64 = 0.9;
        let n = 200_000;
        let h = PI / 2.0 / n as f64;
        let q: f64 = (0..n).map(|i| h / (1.0 - (k * ((i as f64 + 0.5) * h).sin()).powi(2)).sqrt()).sum();
        assert!((complete_first_kind(k) - q).abs() < 1e-9);
        assert!(complete_first_kind(1.0).is_infinite() && complete_first_kind(1.5).is_nan());
    }
}
