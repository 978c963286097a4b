//! Gauss-Legendre collocation tableau on [0, 1]: nodes c_i, weights b_i and
//! a_ij = Int_0^{c_i} l_j(t) dt (l_j the Lagrange basis on the nodes). The s-stage method is the
//! implicit Runge-Kutta method of order 2s at panel ends and stage order s; it preserves
//! quadratic invariants (here |q|^2 of the quaternion) exactly.

/// The collocation tableau of one stage count.
#[derive(Debug, Clone, PartialEq)]
pub struct Tableau {
    /// Nodes c_i in (0, 1), increasing.
    pub c: Vec<f64>,
    /// Quadrature weights b_i (sum 1).
    pub b: Vec<f64>,
    /// a[i][j] = Int_0^{c_i} l_j.
    pub a: Vec<Vec<f64>>,
}

impl Tableau {
    /// The s-stage Gauss-Legendre tableau (1 <= s <= 16).
    pub fn gauss(stages: usize) -> Self {
        let gl = crate::numerics::quadrature::gauss_legendre(stages);
        let mut nodes: Vec<(f64, f64)> = gl.iter().map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w)).collect();
        nodes.sort_by(|p, q| p.0.total_cmp(&q.0));
        let c: Vec<f64> = nodes.iter().map(|p| p.0).collect();
        let b: Vec<f64> = nodes.iter().map(|p| p.1).collect();
        let a = c.iter().map(|&ci| integrated_basis(&c, ci)).collect();
        Tableau { c, b, a }
    }

    pub fn stages(&self) -> usize {
        self.c.len()
    }
}

/// Lagrange basis l_j(t) on `nodes` at t.
pub fn basis(nodes: &[f64], t: f64) -> Vec<f64> {
    (0..nodes.len())
        .map(|j| {
            nodes
                .iter()
                .enumerate()
                .filter(|(m, _)| *m != j)
                .fold(1.0, |p, (_, &cm)| p * (t - cm) / (nodes[j] - cm))
        })
        .collect()
}

/// Lambda_j(t) = Int_0^t l_j, by Gauss quadrature exact for the degree s - 1 integrand.
pub fn integrated_basis(nodes: &[f64], t: f64) -> Vec<f64> {
    let gl = crate::numerics::quadrature::gauss_legendre(nodes.len().max(1));
    let mut out = vec![0.0; nodes.len()];
    for (x, w) in gl {
        let u = 0.5 * t * (x + 1.0);
        for (o, l) in out.iter_mut().zip(basis(nodes, u)) {
            *o += 0.5 * t * w * l;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_satisfies_the_simplifying_conditions() {
        for s in 1..=8 {
            let t = Tableau::gauss(s);
            // B(2s): Sum b_i c_i^(k-1) = 1/k; C(s): Sum_j a_ij c_j^(k-1) = c_i^k / k.
            for k in 1..=2 * s {
                let q: f64 = t.b.iter().zip(&t.c).map(|(b, c)| b * c.powi(k as i32 - 1)).sum();
                assert!((q - 1.0 / k as f64).abs() < 1e-14, "B({k}) for s = {s}");
            }
            for i in 0..s {
                for k in 1..=s {
                    let q: f64 = (0..s).map(|j| t.a[i][j] * t.c[j].powi(k as i32 - 1)).sum();
                    assert!((q - t.c[i].powi(k as i32) / k as f64).abs() < 1e-14, "C({k}) s = {s}");
                }
            }
        }
    }

    #[test]
    fn integrated_basis_at_one_is_the_weights() {
        let t = Tableau::gauss(6);
        for (l, b) in integrated_basis(&t.c, 1.0).iter().zip(&t.b) {
            assert!((l - b).abs() < 1e-15);
        }
    }
}
