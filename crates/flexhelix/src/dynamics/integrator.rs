//! Implicit time integration: the backward differentiation formulas, their predictors and
//! local error estimates, and the step-size controller.
//!
//! With steps h = t_n+1 - t_n, h1 = t_n - t_n-1, h2 = t_n-1 - t_n-2 and w = h/h1:
//!
//! ```text
//! backward Euler   y' ~ (y_n+1 - y_n) / h                                         order 1
//! BDF2             y' ~ [(1+2w)/(1+w) y_n+1 - (1+w) y_n + w^2/(1+w) y_n-1] / h    order 2
//! ```
//!
//! (variable-step BDF2, zero-stable for w < 1 + sqrt 2; the controller caps w at 2). The local
//! error is estimated by Milne's device from the explicit predictor (the extrapolation
//! polynomial through the last p + 1 states, which is also Newton's first iterate):
//!
//! ```text
//! backward Euler   e ~ C_c / (C_c + C_p) (y_n+1 - y_pred),  C_c = h^2/2,  C_p = h (h+h1) / 2
//! BDF2             C_c = h^3 (1+w)^2 / (6 w (1+2w)),  C_p = h (h+h1) (h+h1+h2) / 6
//! ```
//!
//! (constant steps: e = (y - y_pred)/3 and 2 (y - y_pred)/11). The error norm is the largest
//! |e| over the positions (relative to the length L) and quaternions of every node, divided by
//! the tolerance; a step is accepted when it is <= 1 and the next step is
//! h 0.9 err^(-1/(p+1)), limited to [0.2 h, 2 h].

/// The implicit formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// First order, L-stable; energy-stable for the gradient flow of passive relaxation.
    BackwardEuler,
    /// Second order (variable-step BDF2, started by one backward-Euler step), A- and L-stable.
    #[default]
    Bdf2,
}

impl Method {
    pub fn order(self) -> usize {
        match self {
            Method::BackwardEuler => 1,
            Method::Bdf2 => 2,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Method::BackwardEuler => "backward-euler",
            Method::Bdf2 => "bdf2",
        }
    }
}

/// How the step size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stepping {
    /// Steps chosen by the local error estimate: largest error per step `tolerance` (positions
    /// relative to L, quaternion components absolute). `initial_step` (s) is the first try.
    Adaptive { tolerance: f64, initial_step: Option<f64> },
    /// Every step `time_step` (s) (shortened only to land on an output time).
    Fixed { time_step: f64 },
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping::Adaptive { tolerance: 1e-6, initial_step: None }
    }
}

/// The coefficients of one step: y' ~ c0 y_n+1 - Sum_j a_j y_n-j.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Formula {
    pub c0: f64,
    /// a_j for j = 0, 1 (y_n, y_n-1).
    pub a: Vec<f64>,
    /// Order of this step.
    pub order: usize,
}

/// The formula for a step h after the accepted steps `past` (most recent first: h1, h2, ...).
pub(crate) fn formula(method: Method, h: f64, past: &[f64]) -> Formula {
    match (method, past.first()) {
        (Method::Bdf2, Some(&h1)) => {
            let w = h / h1;
            Formula {
                c0: (1.0 + 2.0 * w) / ((1.0 + w) * h),
                a: vec![(1.0 + w) / h, -w * w / ((1.0 + w) * h)],
                order: 2,
            }
        }
        _ => Formula { c0: 1.0 / h, a: vec![1.0 / h], order: 1 },
    }
}

/// Weights of the extrapolation predictor through the stored states (most recent first) at
/// t_n + h, and the factor C_c/(C_c + C_p) of the error estimate (None: no estimate possible).
pub(crate) fn predictor(order: usize, h: f64, past: &[f64]) -> (Vec<f64>, Option<f64>) {
    // Nodes at 0 (t_n), -h1, -h1-h2 relative to t_n; evaluate at h.
    let mut nodes = vec![0.0];
    let mut acc = 0.0;
    for &p in past.iter().take(order) {
        acc -= p;
        nodes.push(acc);
    }
    let weights: Vec<f64> = (0..nodes.len())
        .map(|i| {
            let mut w = 1.0;
            for (j, &x) in nodes.iter().enumerate() {
                if j != i {
                    w *= (h - x) / (nodes[i] - x);
                }
            }
            w
        })
        .collect();
    let factor = match (order, past) {
        (1, [h1, ..]) => {
            let (cc, cp) = (0.5 * h * h, 0.5 * h * (h + h1));
            Some(cc / (cc + cp))
        }
        (2, [h1, h2, ..]) => {
            let w = h / h1;
            let cc = h * h * h * (1.0 + w) * (1.0 + w) / (6.0 * w * (1.0 + 2.0 * w));
            let cp = h * (h + h1) * (h + h1 + h2) / 6.0;
            Some(cc / (cc + cp))
        }
        // BDF2 with one past step: the linear predictor (an over-estimate of order h^2).
        (2, [h1]) => {
            let (cc, cp) = (0.5 * h * h, 0.5 * h * (h + h1));
            Some(cc / (cc + cp))
        }
        _ => None,
    };
    (weights, factor)
}

/// Next step from the error norm of the accepted or rejected one.
pub(crate) fn next_step(h: f64, err: f64, order: usize) -> f64 {
    let f = if err > 0.0 { 0.9 * err.powf(-1.0 / (order as f64 + 1.0)) } else { 2.0 };
    h * f.clamp(0.2, 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// BDF2 on y' = 3 t^2 (exact y = t^3) with unequal steps: the estimate equals the error.
    #[test]
    fn bdf2_error_estimate_is_exact_on_a_cubic() {
        let y = |t: f64| t * t * t;
        let (t0, t1, t2) = (0.0, 0.3, 0.5);
        let h = 0.35;
        let t3 = t2 + h;
        let past = [t2 - t1, t1 - t0];
        let f = formula(Method::Bdf2, h, &past);
        // c0 y3 - a0 y2 - a1 y1 = y'(t3).
        let y3 = (3.0 * t3 * t3 + f.a[0] * y(t2) + f.a[1] * y(t1)) / f.c0;
        let (w, factor) = predictor(2, h, &past);
        let pred = w[0] * y(t2) + w[1] * y(t1) + w[2] * y(t0);
        let est = factor.unwrap() * (y3 - pred);
        let err = y3 - y(t3);
        assert!((est - err).abs() < 1e-12 * err.abs(), "{est} vs {err}");
    }

    /// Backward Euler on y' = t (exact t^2/2): the estimate equals the error.
    #[test]
    fn backward_euler_error_estimate_is_exact_on_a_quadratic() {
        let y = |t: f64| 0.5 * t * t;
        let (t0, t1, h) = (0.0, 0.4, 0.25);
        let t2 = t1 + h;
        let y2 = y(t1) + h * t2;
        let (w, factor) = predictor(1, h, &[t1 - t0]);
        let pred = w[0] * y(t1) + w[1] * y(t0);
        let est = factor.unwrap() * (y2 - pred);
        assert!((est - (y2 - y(t2))).abs() < 1e-14);
    }
}
