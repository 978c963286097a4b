//! Self-contact check: two points further apart than 3a along the filament but closer than
//! 2a in space are an error (there is no contact model).

use super::NonlinearError;
use super::gauss::basis;
use super::solution::NonlinearSolution;
use crate::numerics::vec3::{Vec3, norm, scale, sub};

/// Checks `sol` on points spaced at most a/2 along s (a sampled gap can exceed the true one
/// by at most a/4 for a straight-ish centreline): m equally spaced points per panel, so that
/// the interpolation weights (the panel's degree s + 1 interpolant, as `State::interpolate`)
/// are computed once.
pub fn check(sol: &NonlinearSolution) -> Result<(), NonlinearError> {
    let a = sol.rest().filament_radius();
    let lu = sol.model.units.len;
    let mesh = &sol.mesh;
    let m = ((mesh.h * lu / (0.5 * a)).ceil() as usize).max(1);
    let t = mesh.panel_nodes();
    let weights: Vec<Vec<f64>> = (0..m).map(|j| basis(&t, j as f64 / m as f64)).collect();
    let n = mesh.panels * m + 1;
    let mut s = Vec::with_capacity(n);
    let mut p = Vec::with_capacity(n);
    for k in 0..mesh.panels {
        let v = sol.state.panel_points(mesh, k);
        for (j, w) in weights.iter().enumerate() {
            let mut x = [0.0; 3];
            for (wi, yi) in w.iter().zip(&v) {
                for c in 0..3 {
                    x[c] += wi * yi[c];
                }
            }
            s.push((k as f64 + j as f64 / m as f64) * mesh.h * lu);
            p.push(scale(lu, x));
        }
    }
    let end = sol.state.joints[mesh.panels];
    s.push(sol.length());
    p.push(scale(lu, [end[0], end[1], end[2]]));
    match closest_violation(&s, &p, a) {
        Some((i, j, d)) => {
            Err(NonlinearError::SelfContact { s1: s[i], s2: s[j], distance: d, diameter: 2.0 * a })
        }
        None => Ok(()),
    }
}

/// The closest pair (i, j, distance) with |s_i - s_j| > 3a and |p_i - p_j| < 2a, by a grid of
/// cells of size 2a: cell keys sorted (x, y, z), and for each point the 9 neighbouring
/// (x, y) columns searched once each for their z range.
pub(crate) fn closest_violation(s: &[f64], p: &[Vec3], a: f64) -> Option<(usize, usize, f64)> {
    let cell = 2.0 * a;
    let key = |x: Vec3| -> [i64; 3] { x.map(|c| (c / cell).floor() as i64) };
    let mut order: Vec<([i64; 3], usize)> = p.iter().enumerate().map(|(i, x)| (key(*x), i)).collect();
    order.sort_unstable();
    let mut best: Option<(usize, usize, f64)> = None;
    for (i, x) in p.iter().enumerate() {
        let k = key(*x);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let lo = [k[0] + dx, k[1] + dy, k[2] - 1];
                let hi = [k[0] + dx, k[1] + dy, k[2] + 1];
                let start = order.partition_point(|q| q.0 < lo);
                for &(kj, j) in &order[start..] {
                    if kj > hi {
                        break;
                    }
                    if j <= i || (s[j] - s[i]).abs() <= 3.0 * a {
                        continue;
                    }
                    let d = norm(sub(p[j], *x));
                    if d < 2.0 * a && best.is_none_or(|b| d < b.2) {
                        best = Some((i, j, d));
                    }
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_crossing_and_ignores_neighbours() {
        // A straight line folded back at distance 1.5a: contact; at 2.5a: none.
        let a = 0.1;
        for (gap, expect) in [(1.5 * a, true), (2.5 * a, false)] {
            let mut s = Vec::new();
            let mut p = Vec::new();
            for k in 0..=100 {
                let t = k as f64 * 0.02;
                s.push(t);
                p.push([t, 0.0, 0.0]);
            }
            for k in 0..=100 {
                s.push(2.0 + 0.5 + k as f64 * 0.02);
                p.push([2.0 - k as f64 * 0.02, gap, 0.0]);
            }
            assert_eq!(closest_violation(&s, &p, a).is_some(), expect, "gap {gap}");
        }
    }

    /// The grid search against the naive all-pairs oracle on a random cloud (many near pairs).
    #[test]
    fn grid_search_matches_all_pairs() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let a = 0.05;
        for trial in 0..20 {
            let n = 300;
            let s: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
            let p: Vec<Vec3> = (0..n).map(|_| [rnd() - 0.5, rnd() - 0.5, 0.3 * rnd() - 0.15]).collect();
            let mut naive: Option<(usize, usize, f64)> = None;
            for i in 0..n {
                for j in i + 1..n {
                    let d = norm(sub(p[j], p[i]));
                    if (s[j] - s[i]).abs() > 3.0 * a && d < 2.0 * a && naive.is_none_or(|b| d < b.2) {
                        naive = Some((i, j, d));
                    }
                }
            }
            let grid = closest_violation(&s, &p, a);
            assert_eq!(grid.map(|g| g.2), naive.map(|g| g.2), "trial {trial}");
            assert!(naive.is_some(), "the cloud has close pairs");
        }
    }
}
