//! The solved linear rod: states anywhere along s from the stored piece starts.

use super::mesh::Piece;
use super::system::{ExpCache, System};
use super::{LinearRod, NX, State};
use crate::geometry::Helix;
use crate::numerics::vec3::Vec3;
use crate::rod::RodState;

/// Solution of the linear clamped-free rod problem.
#[derive(Debug)]
pub struct RodSolution {
    pub(super) helix: Helix,
    pub(super) rod: LinearRod,
    pub(super) sys: System,
    pub(super) pieces: Vec<Piece>,
    /// All pieces have the same length.
    pub(super) uniform: bool,
    /// See [`Mesh::single_grid`].
    pub(super) single_grid: Option<usize>,
    pub(super) loads: Vec<[Vec3; 4]>,
    /// Internal state at each piece start.
    pub(super) starts: Vec<State>,
    pub(super) end: State,
}

impl RodSolution {
    pub fn helix(&self) -> &Helix {
        &self.helix
    }
    pub fn rod(&self) -> &LinearRod {
        &self.rod
    }

    /// Piece containing s (< L), and whether s is its start.
    fn locate(&self, s: f64) -> (usize, bool) {
        let n = self.pieces.len();
        let i = if self.uniform {
            // Equal steps: start from the nearest index and walk.
            let mut i = ((s / self.pieces[0].h) as usize).min(n - 1);
            while i > 0 && self.pieces[i].s0 > s {
                i -= 1;
            }
            while i + 1 < n && self.pieces[i + 1].s0 <= s {
                i += 1;
            }
            i
        } else {
            self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1)
        };
        (i, s == self.pieces[i].s0)
    }

    /// Internal state at `from + h` from x at `from`, both in piece `i`.
    fn propagate(&self, x: &State, i: usize, from: f64, h: f64, cache: &mut ExpCache) -> State {
        if h == 0.0 {
            return *x;
        }
        let ie = cache.index(&self.sys, h / self.sys.len, false);
        let e = &cache.props[ie];
        let lv = self.sys.load_state(&self.loads[self.pieces[i].load], from);
        let mut y = [0.0; NX];
        let r = e.load_response::<0>(&lv, &self.sys.active);
        y[..6].copy_from_slice(&e.apply::<12, 0, 0>(x, r));
        let r = e.load_response::<6>(&lv, &self.sys.active);
        y[6..].copy_from_slice(&e.apply::<12, 0, 6>(x, r));
        // Loads were checked finite on the way out; the same evaluations cannot fail now.
        let mut z = y;
        if self.sys.duhamel(from, h, 0..NX, cache, &mut z).is_ok() {
            y = z;
        }
        y
    }

    /// Internal state at s.
    fn internal(&self, s: f64, cache: &mut ExpCache) -> State {
        let l = self.helix.length();
        if s >= l {
            return self.end;
        }
        let (i, snapped) = self.locate(s);
        if snapped {
            return self.starts[i];
        }
        let p = self.pieces[i];
        self.propagate(&self.starts[i], i, p.s0, s - p.s0, cache)
    }

    /// State at arc length s (clamped to [0, L]).
    pub fn state(&self, s: f64) -> RodState {
        let s = s.clamp(0.0, self.helix.length());
        self.to_state(s, &self.internal(s, &mut ExpCache::default()))
    }

    fn to_state(&self, s: f64, x: &State) -> RodState {
        let frame = self.helix.frame(s);
        let (n0, n1) = (frame.n[0], frame.n[1]);
        // Lab vector from (n, w, z) components; w = (-n_y, n_x, 0).
        let v = |o: usize| {
            let u = self.sys.unit[o];
            let (a, b, c) = (x[o] * u, x[o + 1] * u, x[o + 2] * u);
            [a * n0 - b * n1, a * n1 + b * n0, c]
        };
        RodState { s, frame, force: v(0), moment: v(3), rotation: v(6), displacement: v(9) }
    }

    /// State at the free end s = L.
    pub fn tip(&self) -> RodState {
        self.to_state(self.helix.length(), &self.end)
    }

    /// Axial extension dz(L) = z . dr(L), Eq. (A18); positive is extension.
    pub fn dz(&self) -> f64 {
        self.end[11] * self.sys.unit[11]
    }

    /// Calls f with the internal states at s_k = k L / n, k = 0..=n: stored piece starts where
    /// they fall on one, otherwise propagated from the previous point of the same piece by L / n
    /// (one cached exponential) or from the piece start.
    fn walk(&self, n: usize, mut f: impl FnMut(f64, &State)) {
        let n = n.max(1);
        let l = self.helix.length();
        if let Some(g) = self.single_grid
            && g % n == 0
        {
            // Every point is a piece start (same fraction of L, same bits).
            let per = self.pieces.len() / n;
            for k in 0..n {
                f(self.pieces[k * per].s0, &self.starts[k * per]);
            }
            f(l, &self.end);
            return;
        }
        let step = l / n as f64;
        let mut cache = ExpCache::default();
        let mut prev: Option<(usize, f64, State)> = None;
        // Points k/n of L that are cuts k'/g (equal fractions) have the same bits as the cut.
        let per = self.pieces.len() / n;
        let direct = self.uniform && per * n == self.pieces.len();
        for k in 0..n {
            let s = l * (k as f64 / n as f64);
            let (i, snapped) = match direct {
                true if self.pieces[k * per].s0 == s => (k * per, true),
                _ => self.locate(s),
            };
            if snapped {
                f(s, &self.starts[i]);
                prev = None;
                continue;
            }
            let x = match prev {
                Some((pi, sp, xp)) if pi == i => self.propagate(&xp, i, sp, step, &mut cache),
                _ => {
                    let s0 = self.pieces[i].s0;
                    self.propagate(&self.starts[i], i, s0, s - s0, &mut cache)
                }
            };
            f(s, &x);
            prev = Some((i, s, x));
        }
        f(l, &self.end);
    }

    /// States at the n + 1 points s_k = k L / n.
    pub fn sample(&self, n: usize) -> Vec<RodState> {
        let mut out = Vec::with_capacity(n.max(1) + 1);
        self.walk(n, |s, x| out.push(self.to_state(s, x)));
        out
    }

    /// Largest |theta| and |dr| over `samples` + 1 equally spaced points.
    pub fn max_deflection(&self, samples: usize) -> (f64, f64) {
        let norm2 = |x: &State, o: usize| x[o] * x[o] + x[o + 1] * x[o + 1] + x[o + 2] * x[o + 2];
        let (mut t, mut d) = (0.0f64, 0.0f64);
        self.walk(samples, |_, x| {
            t = t.max(norm2(x, 6));
            d = d.max(norm2(x, 9));
        });
        (t.sqrt(), d.sqrt() * self.sys.len)
    }
}

impl crate::rod::Deformation for RodSolution {
    fn rest_position(&self, s: f64) -> Vec3 {
        self.helix.position(s)
    }
    fn rest_helix(&self) -> Option<&Helix> {
        Some(&self.helix)
    }
    fn length(&self) -> f64 {
        self.helix.length()
    }
    fn state(&self, s: f64) -> RodState {
        RodSolution::state(self, s)
    }
    fn tip(&self) -> RodState {
        RodSolution::tip(self)
    }
    fn sample(&self, n: usize) -> Vec<RodState> {
        RodSolution::sample(self, n)
    }
    fn dz(&self) -> f64 {
        RodSolution::dz(self)
    }
    fn max_deflection(&self, samples: usize) -> (f64, f64) {
        RodSolution::max_deflection(self, samples)
    }
}
