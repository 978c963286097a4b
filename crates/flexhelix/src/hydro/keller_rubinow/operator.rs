//! The discretised Keller–Rubinow operator: nodes, kernels and the Nyström blocks A_ij with
//! 8 pi mu U_i = Sum_j A_ij F_j (F = -K, force on the fluid).
//!
//! Row i (node s_i in panel P = [c, d], xi- = s_i - c, xi+ = d - s_i):
//!
//! ```text
//! A_ii += [ln(4 xi- xi+ / a(s_i)^2) (I + t t) + (I - 3 t t)]            local part
//! A_ij  = W_ij M_ij,  M_ij = |s_i - s_j| G(r_i - r_j), M_ii = I + t_i t_i   j in P
//! A_ij  = V_ij M_ij                                                      j in a neighbour of P
//! A_ij  = w_j G(r_i - r_j)                                               elsewhere
//! ```
//!
//! The local coefficient follows from Lambda(s) by moving the subtracted (I + t t) F(s)/|s - s'|
//! of every panel but P into its exact integral: open, Lambda - ln(s (L - s) / (xi- xi+));
//! closed, ln(L^2/a^2) - ln((L/2)^2 / (xi- xi+)); both give ln(4 xi- xi+ / a^2).

use super::curve::Curve;
use super::ends::{Ends, radius_squared};
use super::panels::{Panel, Rule};
use super::product::{neighbour_weights, self_weights};
use crate::numerics::vec3::{Mat3, Vec3, dot, norm, sub};
use std::sync::Arc;

/// Stokeslet (I + R R^T / |R|^2) / |R|.
#[inline]
pub(crate) fn stokeslet(r: Vec3) -> Mat3 {
    let d2 = dot(r, r);
    let inv = 1.0 / d2.sqrt();
    let k = inv / d2;
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = k * r[i] * r[j];
        }
        m[i][i] += inv;
    }
    m
}

/// Potential doublet I/|R|^3 - 3 R R^T/|R|^5.
#[inline]
pub(crate) fn doublet(r: Vec3) -> Mat3 {
    let d2 = dot(r, r);
    let inv3 = 1.0 / (d2 * d2.sqrt());
    let k = -3.0 * inv3 / d2;
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = k * r[i] * r[j];
        }
        m[i][i] += inv3;
    }
    m
}

/// c (I + t t) + (I - 3 t t).
#[inline]
pub(crate) fn local(t: Vec3, c: f64) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (c - 3.0) * t[i] * t[j];
        }
        m[i][i] += c + 1.0;
    }
    m
}

/// Nodes of the composite rule.
#[derive(Debug, Clone)]
pub(crate) struct Nodes {
    pub(crate) s: Vec<f64>,
    pub(crate) r: Vec<Vec3>,
    pub(crate) t: Vec<Vec3>,
    /// a(s)^2.
    pub(crate) a2: Vec<f64>,
    /// Quadrature weights (panel length / 2 x reference weight).
    pub(crate) w: Vec<f64>,
    /// Local coefficient ln(4 xi- xi+ / a^2).
    pub(crate) c: Vec<f64>,
}

/// The discretised operator: everything needed to form any block A_ij.
#[derive(Debug)]
pub(crate) struct Operator {
    pub(crate) curve: Arc<Curve>,
    pub(crate) radius: f64,
    pub(crate) ends: Option<Ends>,
    pub(crate) rule: Rule,
    pub(crate) panels: Vec<Panel>,
    /// Panels of the uniform interior run.
    pub(crate) interior: std::ops::Range<usize>,
    pub(crate) nodes: Nodes,
    self_w: Vec<f64>,
    /// Neighbour weights of panel p toward its left and right neighbours (None at open ends).
    left_w: Vec<Option<Arc<Vec<f64>>>>,
    right_w: Vec<Option<Arc<Vec<f64>>>>,
}

impl Operator {
    pub(crate) fn new(
        curve: Arc<Curve>,
        radius: f64,
        ends: Option<Ends>,
        order: usize,
        panels: Vec<Panel>,
        interior: std::ops::Range<usize>,
    ) -> Operator {
        let rule = Rule::new(order);
        let length = curve.length();
        let np = panels.len();
        let mut nodes = Nodes { s: vec![], r: vec![], t: vec![], a2: vec![], w: vec![], c: vec![] };
        for p in &panels {
            for (tj, wj) in rule.t.iter().zip(&rule.w) {
                let s = p.at(*tj);
                let a2 = radius_squared(ends, radius, length, s);
                nodes.s.push(s);
                nodes.r.push(curve.position(s));
                nodes.t.push(curve.tangent(s));
                nodes.a2.push(a2);
                nodes.w.push(0.5 * p.length() * wj);
                nodes.c.push((4.0 * (s - p.start) * (p.end - s) / a2).ln());
            }
        }
        let closed = curve.closed();
        let mut cache: Vec<(u64, bool, Arc<Vec<f64>>)> = Vec::new();
        let mut weights = |p: usize, other: usize, right: bool| {
            let ratio = panels[p].length() / panels[other].length();
            let key = ratio.to_bits();
            if let Some((_, _, w)) = cache.iter().find(|(k, r, _)| *k == key && *r == right) {
                return w.clone();
            }
            let w = Arc::new(neighbour_weights(&rule, panels[p].length(), panels[other].length(), right));
            cache.push((key, right, w.clone()));
            w
        };
        let mut left_w = Vec::with_capacity(np);
        let mut right_w = Vec::with_capacity(np);
        for p in 0..np {
            let (l, r) = neighbours(p, np, closed);
            left_w.push(l.map(|l| weights(p, l, false)));
            right_w.push(r.map(|r| weights(p, r, true)));
        }
        Operator {
            self_w: self_weights(&rule),
            curve,
            radius,
            ends,
            rule,
            panels,
            interior,
            nodes,
            left_w,
            right_w,
        }
    }

    pub(crate) fn order(&self) -> usize {
        self.rule.order()
    }
    pub(crate) fn len(&self) -> usize {
        self.nodes.s.len()
    }
    pub(crate) fn closed(&self) -> bool {
        self.curve.closed()
    }
    pub(crate) fn length(&self) -> f64 {
        self.curve.length()
    }

    /// A_ij for target node i and the q source nodes j of panel p, written to `out[0..q]`.
    /// `local_part` = false leaves out the local (diagonal) term.
    pub(crate) fn block(&self, i: usize, p: usize, out: &mut [Mat3], local_part: bool) {
        let q = self.order();
        let pi = i / q;
        let li = i % q;
        let n = &self.nodes;
        let (ri, si) = (n.r[i], n.s[i]);
        let np = self.panels.len();
        let (left, right) = neighbours(pi, np, self.closed());
        let j0 = p * q;
        if p == pi {
            let w = &self.self_w[li * q..(li + 1) * q];
            for (k, o) in out.iter_mut().enumerate().take(q) {
                let j = j0 + k;
                if j == i {
                    let mut b = scaled(&plus_tt(n.t[i]), w[k]);
                    if local_part {
                        add_to(&mut b, &local(n.t[i], n.c[i]));
                    }
                    *o = b;
                } else {
                    let g = stokeslet(sub(ri, n.r[j]));
                    *o = scaled(&g, w[k] * (si - n.s[j]).abs());
                }
            }
        } else if Some(p) == right || Some(p) == left {
            let is_right = Some(p) == right;
            let weights = if is_right { &self.right_w[pi] } else { &self.left_w[pi] };
            let w = &weights.as_ref().expect("neighbour weights")[li * q..(li + 1) * q];
            let (pt, ps) = (&self.panels[pi], &self.panels[p]);
            for (k, o) in out.iter_mut().enumerate().take(q) {
                let j = j0 + k;
                // Arc distance through the shared endpoint.
                let dist = if is_right {
                    (pt.end - si) + (n.s[j] - ps.start)
                } else {
                    (si - pt.start) + (ps.end - n.s[j])
                };
                let g = stokeslet(sub(ri, n.r[j]));
                *o = scaled(&g, w[k] * dist);
            }
        } else {
            for (k, o) in out.iter_mut().enumerate().take(q) {
                let j = j0 + k;
                *o = scaled(&stokeslet(sub(ri, n.r[j])), n.w[j]);
            }
        }
    }

    /// Smallest distance between two nodes that are more than `arc` apart along the centreline.
    pub(crate) fn closest_non_local(&self, arc: f64) -> f64 {
        let n = &self.nodes;
        let l = self.length();
        let closed = self.closed();
        let mut best = f64::INFINITY;
        for i in 0..n.s.len() {
            for j in i + 1..n.s.len() {
                let mut ds = (n.s[j] - n.s[i]).abs();
                if closed {
                    ds = ds.min(l - ds);
                }
                if ds > arc {
                    best = best.min(norm(sub(n.r[i], n.r[j])));
                }
            }
        }
        best
    }
}

/// Left and right neighbours of panel p among np (periodic when closed).
pub(crate) fn neighbours(p: usize, np: usize, closed: bool) -> (Option<usize>, Option<usize>) {
    let l = if p > 0 {
        Some(p - 1)
    } else if closed {
        Some(np - 1)
    } else {
        None
    };
    let r = if p + 1 < np {
        Some(p + 1)
    } else if closed {
        Some(0)
    } else {
        None
    };
    (l, r)
}

#[inline]
fn plus_tt(t: Vec3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = t[i] * t[j];
        }
        m[i][i] += 1.0;
    }
    m
}

#[inline]
pub(crate) fn scaled(m: &Mat3, k: f64) -> Mat3 {
    let mut o = *m;
    o.iter_mut().flatten().for_each(|x| *x *= k);
    o
}

#[inline]
pub(crate) fn add_to(a: &mut Mat3, b: &Mat3) {
    for i in 0..3 {
        for j in 0..3 {
            a[i][j] += b[i][j];
        }
    }
}
