//! Self-contact check: two points further apart than 3a along the filament but closer than
//! 2a in space are an error (there is no contact model).

use super::NonlinearError;
use super::solution::NonlinearSolution;
use crate::numerics::vec3::{Vec3, norm, sub};

/// Checks `sol` on points spaced at most a/2 along s (a sampled gap can exceed the true one
/// by at most a/4 for a straight-ish centreline).
pub fn check(sol: &NonlinearSolution) -> Result<(), NonlinearError> {
    let a = sol.rest().filament_radius();
    let l = sol.length();
    let n = ((l / (0.5 * a)).ceil() as usize).max(2);
    let s: Vec<f64> = (0..=n).map(|k| l * k as f64 / n as f64).collect();
    let p: Vec<Vec3> = s.iter().map(|&si| sol.position_interpolated(si)).collect();
    match closest_violation(&s, &p, a) {
        Some((i, j, d)) => {
            Err(NonlinearError::SelfContact { s1: s[i], s2: s[j], distance: d, diameter: 2.0 * a })
        }
        None => Ok(()),
    }
}

/// The closest pair (i, j, distance) with |s_i - s_j| > 3a and |p_i - p_j| < 2a, by a grid of
/// cells of size 2a (sorted cell keys, neighbours by binary search).
pub(crate) fn closest_violation(s: &[f64], p: &[Vec3], a: f64) -> Option<(usize, usize, f64)> {
    let cell = 2.0 * a;
    let key = |x: Vec3| -> [i64; 3] { x.map(|c| (c / cell).floor() as i64) };
    let mut order: Vec<(usize, [i64; 3])> = p.iter().enumerate().map(|(i, x)| (i, key(*x))).collect();
    order.sort_by_key(|u| u.1);
    let keys: Vec<[i64; 3]> = order.iter().map(|o| o.1).collect();
    let mut best: Option<(usize, usize, f64)> = None;
    for (i, x) in p.iter().enumerate() {
        let k = key(*x);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let c = [k[0] + dx, k[1] + dy, k[2] + dz];
                    let start = keys.partition_point(|q| q < &c);
                    for (j, kj) in order[start..].iter().map(|o| (o.0, o.1)) {
                        if kj != c {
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
}
