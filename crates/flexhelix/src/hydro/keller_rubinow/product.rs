//! Product integration of the 1/|s - s'| singularity on Gauss–Legendre panels.
//!
//! The Stokeslet is G(R) = M(s, s') / |s - s'| with M = |s - s'| (I + R R^T/|R|^2)/|R| smooth
//! (R/(s - s') and |R|/|s - s'| are smooth), M(s, s) = I + t t. On a panel the smooth factor
//! g(s') = M(s_i, s') F(s') is interpolated at the q nodes, g ~ Sum_j g_j l_j, and the weights
//! of the kernel 1/|s - s'| are exact for that interpolant. Since ds'/|s - s'| is invariant
//! under scaling, the weights depend only on the reference rule (and on a length ratio for a
//! neighbouring panel):
//!
//! ```text
//! self panel:  W_ij = Int_{-1}^{1} (l_j(t) - delta_ij) / |t - t_i| dt
//!              => Int_panel [g(s') - g(s_i)] / |s_i - s'| ds' = Sum_j W_ij g_j,
//! neighbour:   V_j = Int_{-1}^{1} l_j(tau) / |tau - tau0| dtau,  tau0 outside [-1, 1].
//! ```
//!
//! W is computed exactly: on [-1, t_i] and [t_i, 1] the divided difference (l_j(t) - l_j(t_i))/(t - t_i)
//! is a polynomial of degree q - 2, integrated by q-point Gauss. V is integrated over intervals
//! growing geometrically away from tau0 (each as long as its distance to tau0: Bernstein
//! ellipse parameter 3 + sqrt 8, so 16-point Gauss is exact to rounding).

use super::panels::Rule;

/// W_ij, row-major (i * q + j).
pub(crate) fn self_weights(rule: &Rule) -> Vec<f64> {
    let q = rule.order();
    let sub = Rule::new(q);
    let mut w = vec![0.0; q * q];
    let mut l = vec![0.0; q];
    for i in 0..q {
        let ti = rule.t[i];
        for (lo, hi) in [(-1.0, ti), (ti, 1.0)] {
            let half = 0.5 * (hi - lo);
            for (x, wx) in sub.t.iter().zip(&sub.w) {
                let tau = lo + half * (x + 1.0);
                rule.lagrange(tau, &mut l);
                let inv = half * wx / (tau - ti).abs();
                for j in 0..q {
                    let d = if j == i { l[j] - 1.0 } else { l[j] };
                    w[i * q + j] += d * inv;
                }
            }
        }
    }
    w
}

/// V_j = Int_{-1}^{1} l_j(tau) / |tau - tau0| dtau for a pole at distance `delta` > 0 beyond the
/// end tau = -1 (`pole_left`) or tau = 1. The gap is given, not tau0, so that no digits are lost
/// to cancellation near the pole.
pub(crate) fn near_weights(rule: &Rule, delta: f64, pole_left: bool) -> Vec<f64> {
    if !pole_left {
        // l_j(-tau) = l_{q-1-j}(tau) (symmetric nodes).
        let mut v = near_weights(rule, delta, true);
        v.reverse();
        return v;
    }
    let q = rule.order();
    let gauss = Rule::new(16);
    let mut v = vec![0.0; q];
    let mut l = vec![0.0; q];
    // u = tau - tau0, from delta to 2 + delta in intervals [u0, 2 u0].
    let end = 2.0 + delta;
    let mut lo = delta;
    while lo < end {
        let hi = (2.0 * lo).min(end);
        let half = 0.5 * (hi - lo);
        for (x, wx) in gauss.t.iter().zip(&gauss.w) {
            let u = lo + half * (x + 1.0);
            rule.lagrange(-1.0 + (u - delta), &mut l);
            let k = half * wx / u;
            v.iter_mut().zip(&l).for_each(|(vj, lj)| *vj += k * lj);
        }
        lo = hi;
    }
    v
}

/// Neighbour weights for every node of a target panel (length h1) against a source panel
/// (length h2) on its right (`right = true`) or left: V[i * q + j].
pub(crate) fn neighbour_weights(rule: &Rule, h1: f64, h2: f64, right: bool) -> Vec<f64> {
    let q = rule.order();
    let rho = h1 / h2;
    let mut out = Vec::with_capacity(q * q);
    for &ti in &rule.t {
        // Source on the right: the pole sits rho (1 - t_i) left of its end tau = -1.
        out.extend(if right {
            near_weights(rule, rho * (1.0 - ti), true)
        } else {
            near_weights(rule, rho * (1.0 + ti), false)
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn self_weights_are_exact_on_polynomials() {
        for q in [4, 8, 12, 16, 24] {
            let rule = Rule::new(q);
            let w = self_weights(&rule);
            for i in 0..q {
                let ti = rule.t[i];
                for k in 0..q {
                    // Int (t^k - ti^k)/|t - ti| dt, by the closed form of the divided difference.
                    let exact: f64 = (0..k)
                        .map(|m| {
                            // t^k - ti^k = (t - ti) Sum_m t^m ti^(k-1-m)
                            let right = (1.0 - ti.powi(m as i32 + 1)) / (m as f64 + 1.0);
                            let left =
                                (ti.powi(m as i32 + 1) - (-1.0_f64).powi(m as i32 + 1)) / (m as f64 + 1.0);
                            ti.powi((k - 1 - m) as i32) * (right - left)
                        })
                        .sum();
                    let got: f64 = (0..q).map(|j| w[i * q + j] * rule.t[j].powi(k as i32)).sum::<f64>();
                    assert!((got - exact).abs() < 2e-13, "q {q} i {i} k {k}: {got} vs {exact}");
                }
            }
        }
    }

    #[test]
    fn near_weights_integrate_polynomials_over_a_distant_pole() {
        for q in [4, 12, 20] {
            let rule = Rule::new(q);
            for (delta, left) in
                [(1e-6, true), (1e-3, true), (0.3, true), (2.0, true), (1e-6, false), (1.5, false)]
            {
                let v = near_weights(&rule, delta, left);
                // Int_{-1}^{1} t^k / |t - tau0|: for the pole at z = -1 - delta,
                // I_k = c_k + z I_{k-1} (t^k/(t - z) = t^{k-1} + z t^{k-1}/(t - z)), mirrored
                // (t -> -t) for the pole on the right. The recursion grows like |z|^k: k <= 8.
                let z = -1.0 - delta;
                let sgn: f64 = if left { 1.0 } else { -1.0 };
                let i0 = ((2.0 + delta) / delta).ln();
                let mut ik = i0;
                for k in 0..q.min(9) {
                    if k > 0 {
                        let c = (1.0 - (-1.0_f64).powi(k as i32)) / k as f64;
                        ik = c + z * ik;
                    }
                    let exact = ik * sgn.powi(k as i32);
                    let got: f64 = (0..q).map(|j| v[j] * rule.t[j].powi(k as i32)).sum();
                    assert!(
                        (got - exact).abs() < 1e-12 * i0.max(1.0),
                        "q {q} delta {delta} k {k}: {got} vs {exact}"
                    );
                }
            }
            // A pole 1e-12 from the end: the sum ln((2 + delta)/delta) to rounding.
            let v = near_weights(&rule, 1e-12, true);
            let exact = (2.0e12_f64 + 1.0).ln();
            assert!((v.iter().sum::<f64>() / exact - 1.0).abs() < 1e-14);
        }
    }
}
