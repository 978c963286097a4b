//! The pieces of constant load along [0, L] and their equal exact steps.

use super::MAX_STEP_RADII;
use super::system::frame_to_nwz;
use crate::geometry::Helix;
use crate::loads::{Basis, Distributed, Loading, Profile};
use crate::numerics::vec3::{Vec3, ZERO, add};

/// Denominator of the fractions of L at which panel breaks cut the mesh.
const BREAK_DENOMINATOR: u64 = 1 << 40;

/// One interval of constant (lab- and frame-) load components.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) s0: f64,
    pub(super) s1: f64,
    /// Step length s1 - s0, computed from exact fractions of L: equal steps have equal bits.
    pub(super) h: f64,
    /// Index of the piece loads.
    pub(super) load: usize,
}

pub(super) fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Pieces of constant load and their loads (indexed by `Piece::load`).
pub(super) struct Mesh {
    pub(super) pieces: Vec<Piece>,
    pub(super) loads: Vec<[Vec3; 4]>,
    /// Some(g) when the only cuts are k L / g: piece k n_sub starts at exactly L (k / g).
    pub(super) single_grid: Option<usize>,
}

/// Pieces of constant load with their loads ([K_lab, N_lab] lab components and
/// [K_frame, N_frame] in (n, w, z) components; SI). Cuts are the points k L / g for every
/// piecewise profile of g segments and for g = `grid`, as exact fractions; each interval is split
/// into equal steps of at most MAX_STEP_RADII R (loads that are functions of s also need panels
/// of at most 1/16 turn and L/32 for the quadrature).
pub(super) fn mesh(helix: &Helix, loading: &Loading, grid: usize) -> Mesh {
    let l = helix.length();
    let all = || loading.force_densities.iter().chain(&loading.torque_densities);
    let mut grids = vec![grid as u64];
    let mut smooth = false;
    let mut piecewise = false;
    // Panel breaks as fractions of L with denominator BREAK_DENOMINATOR (rounded: 1e-12 L).
    let mut breaks: Vec<u64> = Vec::new();
    for d in all() {
        match &d.profile {
            Profile::Piecewise(v) => {
                grids.push(v.len() as u64);
                piecewise = true;
            }
            Profile::Function(_) => smooth = true,
            Profile::Panels { breaks: b, .. } => {
                smooth = true;
                breaks.extend(
                    b.iter()
                        .filter(|s| **s > 0.0 && **s < l)
                        .map(|s| (s / l * BREAK_DENOMINATOR as f64).round() as u64)
                        .filter(|k| *k > 0 && *k < BREAK_DENOMINATOR),
                );
            }
            Profile::Constant(_) => {}
        }
    }
    grids.sort_unstable();
    grids.dedup();
    let mut hmax = MAX_STEP_RADII * helix.radius();
    if smooth {
        hmax = hmax.min(l / 32.0).min(std::f64::consts::PI / (8.0 * helix.sigma().abs()));
    }
    // Cuts k/g as exact fractions, sorted and deduplicated exactly (one grid: k/g in order).
    let mut cuts: Vec<(u64, u64)> = Vec::new();
    let cross = |a: (u64, u64), b: (u64, u64)| (a.0 as u128 * b.1 as u128, b.0 as u128 * a.1 as u128);
    if grids.len() > 1 || !breaks.is_empty() {
        for &g in &grids {
            cuts.extend((0..=g).map(|k| (k, g)));
        }
        cuts.extend(breaks.iter().map(|&k| (k, BREAK_DENOMINATOR)));
        cuts.sort_unstable_by(|&a, &b| {
            let (x, y) = cross(a, b);
            x.cmp(&y)
        });
        cuts.dedup_by(|a, b| {
            let (x, y) = cross(*a, *b);
            x == y
        });
    }
    let (sa, ca) = helix.pitch_angle().sin_cos();
    let piece_loads = |mid: f64| {
        let sum = |list: &[Distributed], basis: Basis| {
            list.iter()
                .filter(|d| d.basis == basis && !d.profile.is_function())
                .fold(ZERO, |acc, d| add(acc, d.raw(l, mid)))
        };
        [
            sum(&loading.force_densities, Basis::Lab),
            sum(&loading.torque_densities, Basis::Lab),
            frame_to_nwz(sa, ca, sum(&loading.force_densities, Basis::Frame)),
            frame_to_nwz(sa, ca, sum(&loading.torque_densities, Basis::Frame)),
        ]
    };
    let mut pieces = Vec::with_capacity(if cuts.is_empty() { grid } else { cuts.len() - 1 });
    let exact = |num: u128, den: u128| {
        if den < 1 << 53 {
            num as u64 as f64 / den as u64 as f64
        } else {
            let d = gcd(num, den);
            (num / d) as f64 / (den / d) as f64
        }
    };
    let mut loads = Vec::new();
    if !piecewise {
        loads.push(piece_loads(0.5 * l));
    }
    // Division is correctly rounded: equal fractions below 2^53 give equal positions and steps.
    let mut last: Option<(u128, u128, u64, f64)> = None;
    let mut s_b = 0.0;
    let mut interval = |a: (u64, u64), b: (u64, u64)| {
        let (x, y) = cross(b, a);
        let (num, den) = (x - y, a.1 as u128 * b.1 as u128);
        let (n, h) = match last {
            Some((p, q, n, h)) if (p, q) == (num, den) => (n, h),
            _ => {
                let n = (l * exact(num, den) / hmax).ceil().max(1.0) as u64;
                let h = l * exact(num, den * n as u128);
                last = Some((num, den, n, h));
                (n, h)
            }
        };
        let s_a = s_b;
        s_b = l * (b.0 as f64 / b.1 as f64);
        let load = if piecewise {
            loads.push(piece_loads(0.5 * (s_a + s_b)));
            loads.len() - 1
        } else {
            0
        };
        let mut s0 = s_a;
        for k in 1..=n {
            let s1 = if k == n { s_b } else { s_a + (s_b - s_a) * (k as f64 / n as f64) };
            pieces.push(Piece { s0, s1, h, load });
            s0 = s1;
        }
    };
    if cuts.is_empty() {
        // One grid: equal intervals of L / g, each split into n equal steps.
        let g = grids[0];
        let n = (l * exact(1, g as u128) / hmax).ceil().max(1.0) as u64;
        let h = l * exact(1, g as u128 * n as u128);
        pieces.reserve((g * n) as usize);
        let mut s_b = 0.0;
        for k in 1..=g {
            let s_a = s_b;
            s_b = l * (k as f64 / g as f64);
            let load = if piecewise {
                loads.push(piece_loads(0.5 * (s_a + s_b)));
                loads.len() - 1
            } else {
                0
            };
            let mut s0 = s_a;
            for j in 1..n {
                let s1 = s_a + (s_b - s_a) * (j as f64 / n as f64);
                pieces.push(Piece { s0, s1, h, load });
                s0 = s1;
            }
            pieces.push(Piece { s0, s1: s_b, h, load });
        }
    } else {
        for w in cuts.windows(2) {
            interval(w[0], w[1]);
        }
    }
    let single_grid = cuts.is_empty().then_some(grid);
    Mesh { pieces, loads, single_grid }
}
