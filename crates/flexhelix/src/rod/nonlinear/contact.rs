//! Self-contact check: two points further apart than 3a along the filament but closer than
//! 2a in space are an error (there is no contact model).

use super::NonlinearError;
use super::gauss::basis;
use super::solution::NonlinearSolution;
use crate::numerics::vec3::{Vec3, norm, scale, sub};
use rayon::prelude::*;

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
    let per_panel: Vec<Vec<(f64, Vec3)>> = (0..mesh.panels)
        .into_par_iter()
        .map(|k| {
            let v = sol.state.panel_points(mesh, k);
            weights
                .iter()
                .enumerate()
                .map(|(j, w)| {
                    let mut x = [0.0; 3];
                    for (wi, yi) in w.iter().zip(&v) {
                        for c in 0..3 {
                            x[c] += wi * yi[c];
                        }
                    }
                    ((k as f64 + j as f64 / m as f64) * mesh.h * lu, scale(lu, x))
                })
                .collect()
        })
        .collect();
    let mut s = Vec::with_capacity(n);
    let mut p = Vec::with_capacity(n);
    for (si, pi) in per_panel.into_iter().flatten() {
        s.push(si);
        p.push(pi);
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

/// Points per chunk of the search.
const CHUNK: usize = 16;

/// The closest pair (i, j, distance) with |s_i - s_j| > 3a and |p_i - p_j| < 2a. The points are
/// cut into chunks of `CHUNK` consecutive ones with bounding spheres; chunk pairs whose spheres
/// are 2a apart or more, or whose arc lengths are all within 3a, cannot hold such a pair and are
/// skipped; the others are searched pair by pair. Candidate chunk pairs come from a grid of
/// cells of size 2 r_max + 2a on the sphere centres (keys sorted; for each chunk the 9
/// neighbouring (x, y) columns searched for their z range). Exact for any point set: the same
/// answer as all pairs (tested).
pub(crate) fn closest_violation(s: &[f64], p: &[Vec3], a: f64) -> Option<(usize, usize, f64)> {
    let n = p.len();
    // (centre, radius, s_min, s_max, first, end) per chunk.
    let chunks: Vec<(Vec3, f64, f64, f64, usize, usize)> = (0..n)
        .step_by(CHUNK)
        .map(|i0| {
            let i1 = (i0 + CHUNK).min(n);
            let mut lo = p[i0];
            let mut hi = p[i0];
            for x in &p[i0..i1] {
                for c in 0..3 {
                    lo[c] = lo[c].min(x[c]);
                    hi[c] = hi[c].max(x[c]);
                }
            }
            let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
            let radius = p[i0..i1].iter().map(|x| norm(sub(*x, centre))).fold(0.0, f64::max);
            let (smin, smax) =
                s[i0..i1].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
            (centre, radius, smin, smax, i0, i1)
        })
        .collect();
    let rmax = chunks.iter().map(|c| c.1).fold(0.0, f64::max);
    let cell = 2.0 * rmax + 2.0 * a;
    let key = |x: Vec3| -> [i64; 3] { x.map(|c| (c / cell).floor() as i64) };
    let mut order: Vec<([i64; 3], usize)> = chunks.iter().enumerate().map(|(i, c)| (key(c.0), i)).collect();
    order.sort_unstable();
    // The closest violating pair of chunks c and d (d >= c).
    let search = |c: usize, d: usize| -> Option<(usize, usize, f64)> {
        let (cc, rc, sminc, smaxc, c0, c1) = chunks[c];
        let (cd, rd, smind, smaxd, d0, d1) = chunks[d];
        if norm(sub(cc, cd)) >= rc + rd + 2.0 * a
            || (smaxd - sminc).abs().max((smaxc - smind).abs()) <= 3.0 * a
        {
            return None;
        }
        let mut best: Option<(usize, usize, f64)> = None;
        for i in c0..c1 {
            let j0 = if c == d { i + 1 } else { d0 };
            for j in j0..d1 {
                if (s[j] - s[i]).abs() <= 3.0 * a {
                    continue;
                }
                let dist = norm(sub(p[j], p[i]));
                if dist < 2.0 * a && best.is_none_or(|b| dist < b.2) {
                    best = Some((i.min(j), i.max(j), dist));
                }
            }
        }
        best
    };
    let closer = |x: (usize, usize, f64), y: (usize, usize, f64)| {
        if (y.2, y.0, y.1) < (x.2, x.0, x.1) { y } else { x }
    };
    (0..chunks.len())
        .into_par_iter()
        .filter_map(|c| {
            let k = key(chunks[c].0);
            let mut best: Option<(usize, usize, f64)> = None;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    let lo = [k[0] + dx, k[1] + dy, k[2] - 1];
                    let hi = [k[0] + dx, k[1] + dy, k[2] + 1];
                    let start = order.partition_point(|q| q.0 < lo);
                    for &(kd, d) in &order[start..] {
                        if kd > hi {
                            break;
                        }
                        if d >= c
                            && let Some(v) = search(c, d)
                        {
                            best = Some(best.map_or(v, |b| closer(b, v)));
                        }
                    }
                }
            }
            best
        })
        .reduce_with(closer)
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

    /// The chunked search against the naive all-pairs oracle: on a random cloud (many near pairs,
    /// chunks spanning it) and on a coiled curve with random kinks (chunks along a curve).
    #[test]
    fn chunked_search_matches_all_pairs() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let naive = |s: &[f64], p: &[Vec3], a: f64| {
            let mut best: Option<(usize, usize, f64)> = None;
            for i in 0..p.len() {
                for j in i + 1..p.len() {
                    let d = norm(sub(p[j], p[i]));
                    if (s[j] - s[i]).abs() > 3.0 * a && d < 2.0 * a && best.is_none_or(|b| d < b.2) {
                        best = Some((i, j, d));
                    }
                }
            }
            best
        };
        let a = 0.05;
        for trial in 0..20 {
            let n = 300;
            let s: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
            let p: Vec<Vec3> = (0..n).map(|_| [rnd() - 0.5, rnd() - 0.5, 0.3 * rnd() - 0.15]).collect();
            let want = naive(&s, &p, a);
            assert_eq!(closest_violation(&s, &p, a).map(|g| g.2), want.map(|g| g.2), "cloud {trial}");
            assert!(want.is_some(), "the cloud has close pairs");
        }
        // Coils of pitch near 2a (touching or not by trial), spacing a/2, with random kinks.
        let mut touching = 0;
        for trial in 0..20 {
            let pitch = 2.0 * a * (0.8 + 0.4 * rnd());
            let radius = 0.3;
            let ds = 0.5 * a;
            let n = 2000;
            let s: Vec<f64> = (0..n).map(|k| k as f64 * ds).collect();
            let mut p: Vec<Vec3> = s
                .iter()
                .map(|&t| {
                    let phi = t / radius;
                    [radius * phi.cos(), radius * phi.sin(), pitch * phi / std::f64::consts::TAU]
                })
                .collect();
            for _ in 0..5 {
                let k = (rnd() * n as f64) as usize % n;
                p[k][0] += a * (rnd() - 0.5);
            }
            let want = naive(&s, &p, a);
            touching += want.is_some() as usize;
            assert_eq!(closest_violation(&s, &p, a).map(|g| g.2), want.map(|g| g.2), "coil {trial}");
        }
        assert!((1..20).contains(&touching), "both outcomes among the coils: {touching} touching");
    }
}
