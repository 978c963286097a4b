//! The reference propagator: the original formulation, kept as an independent oracle for the
//! fast solver of the parent module (tests/rod_fast_oracle.rs).
//!
//! The 25-component augmented state (F, M, J, D, K_lab, N_lab, K_frame, N_frame, Z) in frame
//! components (n, b, t), propagated by a dense [13/13] Pade exponential (crate::numerics::expm) of G h in
//! steps of at most 4 R, cached by h. (F, M) are integrated backward from the free end, (J, D, Z)
//! forward from the clamp. Z = z . dr duplicates the z component of D so that a nearly straight
//! helix keeps dz(L) to full relative precision. About 50 times slower than the fast solver.

use super::LinearRod;
use crate::geometry::Helix;
use crate::loads::{Basis, Distributed, LoadError, Loading, Profile};
use crate::numerics::expm::{Square, expm, mul_vec};
use crate::numerics::quadrature::gauss_legendre;
use crate::numerics::vec3::{Vec3, ZERO, add};
use crate::rod::{RodError, RodState};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

const NS: usize = 25;
/// Length of the rod state (F, M, J, D, Z).
const NX: usize = 13;
type State = [f64; NS];
// Offsets of the blocks of the augmented state.
const F: usize = 0;
const M: usize = 3;
const J: usize = 6;
const D: usize = 9;
const K_LAB: usize = 12;
const N_LAB: usize = 15;
const K_FRAME: usize = 18;
const N_FRAME: usize = 21;
const Z: usize = 24;
/// Gauss-Legendre points per sub-piece for loads given as functions of s.
const GAUSS_POINTS: usize = 10;
/// Longest exact propagation step, in units of R.
const MAX_STEP_RADII: f64 = 4.0;

/// Solve the clamped-free boundary-value problem for `loading` on `helix` with the reference
/// propagator.
pub fn solve(rod: &LinearRod, helix: &Helix, loading: &Loading) -> Result<ReferenceSolution, RodError> {
    loading.validate()?;
    let prop = Propagator::new(helix, rod);
    let pieces = pieces(helix, loading);
    // (F, M) do not depend on (J, D, Z): integrate them backward from the end load, where they
    // are known, so that nothing large cancels (shooting from the clamp would lose digits
    // like (L/R)^3).
    let tip = helix.frame(helix.length());
    let (f_end, m_end) = loading.end.at_tip(helix);
    let mut x = [0.0; NX];
    x[..3].copy_from_slice(&tip.to_frame(f_end));
    x[3..6].copy_from_slice(&tip.to_frame(m_end));
    let end_fm: [f64; 6] = x[..6].try_into().unwrap_or([0.0; 6]);
    let mut fm = vec![[0.0; 6]; pieces.len()];
    for (i, p) in pieces.iter().enumerate().rev() {
        x[6..].fill(0.0);
        x = prop.propagate(&x, p, p.s1, p.s0, helix, loading)?;
        fm[i].copy_from_slice(&x[..6]);
    }
    // Forward pass for (J, D, Z) from the clamp, (F, M) reset at each piece start.
    let mut x = [0.0; NX];
    let mut starts = Vec::with_capacity(pieces.len());
    for (p, fm0) in pieces.iter().zip(&fm) {
        x[..6].copy_from_slice(fm0);
        starts.push(x);
        x = prop.propagate(&x, p, p.s0, p.s1, helix, loading)?;
    }
    x[..6].copy_from_slice(&end_fm);
    Ok(ReferenceSolution { helix: *helix, rod: *rod, loading: loading.clone(), prop, pieces, starts, end: x })
}

/// One interval of constant (lab- and frame-) load components.
#[derive(Debug, Clone, Copy)]
struct Piece {
    s0: f64,
    s1: f64,
    /// Lab components of the constant part: K, N.
    lab: [Vec3; 2],
    /// Frame components of the constant part: K, N.
    frame: [Vec3; 2],
}

fn pieces(helix: &Helix, loading: &Loading) -> Vec<Piece> {
    let l = helix.length();
    let mut cuts = vec![0.0, l];
    let all = loading.force_densities.iter().chain(&loading.torque_densities);
    let mut smooth = false;
    for d in all {
        match &d.profile {
            Profile::Piecewise(v) => cuts.extend((1..v.len()).map(|k| l * k as f64 / v.len() as f64)),
            Profile::Function(_) => smooth = true,
            Profile::Panels { breaks, .. } => {
                smooth = true;
                cuts.extend(breaks.iter().copied().filter(|s| *s > 0.0 && *s < l));
            }
            Profile::Constant(_) => {}
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * l);
    // Exact steps of at most MAX_STEP_RADII R keep exp(G h) of order one; loads that are
    // functions of s also need panels of at most 1/16 turn and L/32 for the quadrature.
    let mut hmax = MAX_STEP_RADII * helix.radius();
    if smooth {
        hmax = hmax.min(l / 32.0).min(std::f64::consts::PI / (8.0 * helix.sigma().abs()));
    }
    let mut fine = vec![0.0];
    for w in cuts.windows(2) {
        let n = ((w[1] - w[0]) / hmax).ceil().max(1.0) as usize;
        fine.extend((1..=n).map(|k| if k == n { w[1] } else { w[0] + (w[1] - w[0]) * k as f64 / n as f64 }));
    }
    let cuts = fine;
    cuts.windows(2)
        .map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let sum = |list: &[Distributed], basis: Basis| {
                list.iter()
                    .filter(|d| d.basis == basis && !d.profile.is_function())
                    .fold(ZERO, |acc, d| add(acc, d.raw(l, mid)))
            };
            Piece {
                s0: w[0],
                s1: w[1],
                lab: [sum(&loading.force_densities, Basis::Lab), sum(&loading.torque_densities, Basis::Lab)],
                frame: [
                    sum(&loading.force_densities, Basis::Frame),
                    sum(&loading.torque_densities, Basis::Frame),
                ],
            }
        })
        .collect()
}

/// exp(G h) for the augmented system, cached by h.
#[derive(Debug)]
struct Propagator {
    g: Square<NS>,
    /// Length unit R.
    len: f64,
    /// SI value of one internal unit, per component of the rod state (F, M, J, D, Z).
    unit: [f64; NX],
    /// Internal units of force and torque density: A/R^3 and A/R^2.
    load_unit: [f64; 2],
    cache: Mutex<HashMap<u64, Arc<Square<NS>>>>,
    nodes: Vec<(f64, f64)>,
}

fn cross_matrix(w: Vec3) -> [[f64; 3]; 3] {
    [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]
}

impl Propagator {
    fn new(helix: &Helix, rod: &LinearRod) -> Self {
        let r = helix.radius();
        let om = cross_matrix(crate::numerics::vec3::scale(r, helix.darboux_frame()));
        let e3 = cross_matrix([0.0, 0.0, 1.0]);
        let mut g = [[0.0; NS]; NS];
        let mut block = |r: usize, c: usize, m: [[f64; 3]; 3], k: f64| {
            for i in 0..3 {
                for j in 0..3 {
                    g[r + i][c + j] += k * m[i][j];
                }
            }
        };
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        for b in [F, M, J, D, K_LAB, N_LAB] {
            block(b, b, om, -1.0);
        }
        block(F, K_LAB, id, -1.0);
        block(F, K_FRAME, id, -1.0);
        block(M, F, e3, -1.0);
        block(M, N_LAB, id, -1.0);
        block(M, N_FRAME, id, -1.0);
        let a = rod.bending;
        block(J, M, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, a / rod.twist]], 1.0);
        block(D, J, e3, -1.0);
        let (fu, mu) = (a / (r * r), a / r);
        g[Z][J] = -helix.pitch_angle().sin();
        let unit = [fu, fu, fu, mu, mu, mu, 1.0, 1.0, 1.0, r, r, r, r];
        Propagator {
            g,
            len: r,
            unit,
            load_unit: [a / (r * r * r), a / (r * r)],
            cache: Mutex::new(HashMap::new()),
            nodes: gauss_legendre(GAUSS_POINTS),
        }
    }

    /// exp(G h) for an arc length h in metres (acting on internal units).
    fn exp(&self, h: f64) -> Arc<Square<NS>> {
        let h = h / self.len;
        let key = h.to_bits();
        if let Some(e) = self.cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
            return e;
        }
        let mut gh = self.g;
        gh.iter_mut().flatten().for_each(|v| *v *= h);
        let e = Arc::new(expm(&gh));
        if let Ok(mut c) = self.cache.lock() {
            c.insert(key, e.clone());
        }
        e
    }

    /// Rod state x = (F, M, J, D, Z) at `to`, from x at `from`, both in `piece` (either order).
    fn propagate(
        &self,
        x: &[f64; NX],
        piece: &Piece,
        from: f64,
        to: f64,
        helix: &Helix,
        loading: &Loading,
    ) -> Result<[f64; NX], LoadError> {
        let h = to - from;
        let mut y: State = [0.0; NS];
        for i in 0..12 {
            y[i] = x[i] / self.unit[i];
        }
        y[Z] = x[12] / self.unit[12];
        let f0 = helix.frame(from);
        let [ku, nu] = self.load_unit;
        let put = |y: &mut State, off: usize, v: Vec3, u: f64| {
            for i in 0..3 {
                y[off + i] = v[i] / u;
            }
        };
        put(&mut y, K_LAB, f0.to_frame(piece.lab[0]), ku);
        put(&mut y, N_LAB, f0.to_frame(piece.lab[1]), nu);
        put(&mut y, K_FRAME, piece.frame[0], ku);
        put(&mut y, N_FRAME, piece.frame[1], nu);
        let mut out = if h == 0.0 { y } else { mul_vec(&self.exp(h), &y) };
        // Duhamel integral for loads that are functions of s.
        let smooth: Vec<(&Distributed, bool)> = loading
            .force_densities
            .iter()
            .map(|d| (d, true))
            .chain(loading.torque_densities.iter().map(|d| (d, false)))
            .filter(|(d, _)| d.profile.is_function())
            .collect();
        if !smooth.is_empty() && h != 0.0 {
            for &(xi, w) in &self.nodes {
                let sj = from + 0.5 * h * (1.0 + xi);
                let mut b: State = [0.0; NS];
                for &(d, is_force) in &smooth {
                    let v = d.frame_components(helix, sj);
                    if !crate::numerics::vec3::is_finite(v) {
                        let what = if is_force { "force density" } else { "torque density" };
                        return Err(LoadError::FunctionNotFinite { what, s: sj, value: v });
                    }
                    let (off, u) = if is_force { (F, ku) } else { (M, nu) };
                    for i in 0..3 {
                        b[off + i] -= v[i] / u;
                    }
                }
                let e = mul_vec(&self.exp(to - sj), &b);
                let dh = 0.5 * h / self.len * w;
                for i in 0..12 {
                    out[i] += dh * e[i];
                }
                out[Z] += dh * e[Z];
            }
        }
        let mut x = [0.0; NX];
        for i in 0..12 {
            x[i] = out[i] * self.unit[i];
        }
        x[12] = out[Z] * self.unit[12];
        Ok(x)
    }
}

/// Solution by the reference propagator.
#[derive(Debug)]
pub struct ReferenceSolution {
    helix: Helix,
    rod: LinearRod,
    loading: Loading,
    prop: Propagator,
    pieces: Vec<Piece>,
    starts: Vec<[f64; NX]>,
    end: [f64; NX],
}

impl ReferenceSolution {
    pub fn helix(&self) -> &Helix {
        &self.helix
    }
    pub fn rod(&self) -> &LinearRod {
        &self.rod
    }

    /// State at arc length s (clamped to [0, L]).
    pub fn state(&self, s: f64) -> RodState {
        let l = self.helix.length();
        let s = s.clamp(0.0, l);
        let x = if s >= l {
            self.end
        } else {
            let i = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
            let p = &self.pieces[i];
            // Loads were checked finite on the way out; the same evaluation cannot fail now.
            self.prop
                .propagate(&self.starts[i], p, p.s0, s, &self.helix, &self.loading)
                .unwrap_or(self.starts[i])
        };
        self.to_state(s, &x)
    }

    fn to_state(&self, s: f64, x: &[f64; NX]) -> RodState {
        let frame = self.helix.frame(s);
        let v = |o: usize| frame.to_lab([x[o], x[o + 1], x[o + 2]]);
        let mut displacement = v(D);
        displacement[2] = x[12];
        RodState { s, frame, force: v(F), moment: v(M), rotation: v(J), displacement }
    }

    /// State at the free end s = L.
    pub fn tip(&self) -> RodState {
        self.to_state(self.helix.length(), &self.end)
    }

    /// Axial extension dz(L) = z . dr(L), Eq. (A18); positive is extension.
    pub fn dz(&self) -> f64 {
        self.end[12]
    }

    /// States at the n + 1 points s_k = k L / n, propagated from one to the next (on a piece of
    /// constant load every step reuses one cached exponential).
    pub fn sample(&self, n: usize) -> Vec<RodState> {
        let n = n.max(1);
        let l = self.helix.length();
        let mut out = Vec::with_capacity(n + 1);
        let mut i = 0;
        let (mut x, mut s_cur) = (self.starts[0], 0.0);
        for k in 0..=n {
            let s = if k == n { l } else { l * k as f64 / n as f64 };
            if k == n {
                out.push(self.to_state(l, &self.end));
                break;
            }
            while i + 1 < self.pieces.len() && self.pieces[i + 1].s0 <= s {
                i += 1;
                x = self.starts[i];
                s_cur = self.pieces[i].s0;
            }
            x = self.prop.propagate(&x, &self.pieces[i], s_cur, s, &self.helix, &self.loading).unwrap_or(x);
            s_cur = s;
            out.push(self.to_state(s, &x));
        }
        out
    }

    /// Largest |theta| and |dr| over `samples` + 1 equally spaced points.
    pub fn max_deflection(&self, samples: usize) -> (f64, f64) {
        self.sample(samples).iter().fold((0.0, 0.0), |(t, d), st| {
            (
                t.max(crate::numerics::vec3::norm(st.rotation)),
                d.max(crate::numerics::vec3::norm(st.displacement)),
            )
        })
    }
}
