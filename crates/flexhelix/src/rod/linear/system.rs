//! The generator G of the first-order system in (n, w, z) components, its exponentials and the
//! Duhamel integral of smooth loads.

use super::blocks::{BlockTri, ID3, M3, ZERO3};
use super::{GAUSS_POINTS, LinearRod, Loads, NC, NX, State};
use crate::geometry::Helix;
use crate::loads::{Basis, Distributed, LoadError, Loading};
use crate::numerics::quadrature::gauss_legendre;
use crate::numerics::vec3::Vec3;

/// Components (v . n, v . w, v_z) at s of a lab vector v.
pub(super) fn to_nwz(helix: &Helix, s: f64, v: Vec3) -> Vec3 {
    let (sp, cp) = (helix.sigma() * s).sin_cos();
    lab_to_nwz(sp, cp, v)
}

/// As `to_nwz`, given (sin, cos) of the phase phi = sigma s: n = (-cos phi, -sin phi, 0),
/// w = (sin phi, -cos phi, 0).
pub(super) fn lab_to_nwz(sp: f64, cp: f64, v: Vec3) -> Vec3 {
    [-v[0] * cp - v[1] * sp, v[0] * sp - v[1] * cp, v[2]]
}

/// (n, w, z) components of frame components (v_n, v_b, v_t).
pub(super) fn frame_to_nwz(sa: f64, ca: f64, v: Vec3) -> Vec3 {
    [v[0], ca * v[1] - sa * v[2], sa * v[1] + ca * v[2]]
}

/// Blocks of the augmented state, in dependency order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Id {
    KLab,
    NLab,
    KFrame,
    NFrame,
    F,
    M,
    J,
    D,
}

impl Id {
    pub(super) const LOADS: [Id; 4] = [Id::KLab, Id::NLab, Id::KFrame, Id::NFrame];
    /// Column offset in a [`Prop`].
    pub(super) fn col(self) -> usize {
        match self {
            Id::F => 0,
            Id::M => 3,
            Id::J => 6,
            Id::D => 9,
            Id::KLab => 12,
            Id::NLab => 15,
            Id::KFrame => 18,
            Id::NFrame => 21,
        }
    }
    pub(super) fn is_rod(self) -> bool {
        matches!(self, Id::F | Id::M | Id::J | Id::D)
    }
}

/// exp(G h) restricted to the rows of the rod state, stored by columns: `mt[c][r]` is row r,
/// column c; columns are the rod state, then the load slots.
#[derive(Debug, Clone)]
pub(super) struct Prop {
    pub(super) mt: [[f64; NX]; NC],
}

impl Prop {
    pub(super) fn zero() -> Self {
        Prop { mt: [[0.0; NX]; NC] }
    }

    /// Rows R0..R0 + 6 of the load columns times the load slots, over the active slots only.
    #[inline(always)]
    pub(super) fn load_response<const R0: usize>(&self, lv: &Loads, active: &[bool; 4]) -> [f64; 6] {
        let part = |k: usize| -> [f64; 3] { [lv[3 * k], lv[3 * k + 1], lv[3 * k + 2]] };
        let mut r = [0.0; 6];
        if active[0] {
            r = self.apply::<3, NX, R0>(&part(0), r);
        }
        if active[1] {
            r = self.apply::<3, { NX + 3 }, R0>(&part(1), r);
        }
        if active[2] {
            r = self.apply::<3, { NX + 6 }, R0>(&part(2), r);
        }
        if active[3] {
            r = self.apply::<3, { NX + 9 }, R0>(&part(3), r);
        }
        r
    }

    /// init + (rows R0..R0 + 6, columns C0..C0 + N) x.
    #[inline(always)]
    pub(super) fn apply<const N: usize, const C0: usize, const R0: usize>(
        &self,
        x: &[f64; N],
        init: [f64; 6],
    ) -> [f64; 6] {
        let (col0, row0) = (C0, R0);
        // Two partial sums break the dependency chain.
        let (mut a, mut b) = (init, [0.0; 6]);
        for k in 0..N / 2 {
            let (ca, cb) = (&self.mt[col0 + 2 * k], &self.mt[col0 + 2 * k + 1]);
            let (xa, xb) = (x[2 * k], x[2 * k + 1]);
            for r in 0..6 {
                a[r] += ca[row0 + r] * xa;
                b[r] += cb[row0 + r] * xb;
            }
        }
        if N % 2 == 1 {
            let c = &self.mt[col0 + N - 1];
            for r in 0..6 {
                a[r] += c[row0 + r] * x[N - 1];
            }
        }
        for r in 0..6 {
            a[r] += b[r];
        }
        a
    }
}

/// Exponentials by step length (internal units) and by whether only the leading blocks
/// (loads, F, M) are needed.
#[derive(Debug, Default)]
pub(super) struct ExpCache {
    pub(super) keys: Vec<(u64, bool)>,
    pub(super) props: Vec<Prop>,
    pub(super) last: usize,
}

impl ExpCache {
    /// Index of exp(G h) (h in units of R); `leading`: only the rows of (F, M) are needed. A
    /// step h >= 0 and its reverse -h share one Pade exponential: the leading blocks of
    /// exp(-G h) are the inverse of those of exp(G h).
    #[inline]
    pub(super) fn index(&mut self, sys: &System, h: f64, leading: bool) -> usize {
        let key = (h.to_bits(), h < 0.0 && leading);
        if self.keys.get(self.last) == Some(&key) {
            return self.last;
        }
        self.last = match self.keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None if h >= 0.0 || leading => {
                let n = self.props.len();
                self.props.resize_with(n + 2, Prop::zero);
                let (full, back) = self.props.split_at_mut(n + 1);
                sys.exp(h.abs(), &mut full[n], &mut back[0]);
                self.keys.extend([(h.abs().to_bits(), false), ((-h.abs()).to_bits(), true)]);
                n + usize::from(h < 0.0)
            }
            None => {
                let mut p = Prop::zero();
                sys.exp(h, &mut p, &mut Prop::zero());
                self.props.push(p);
                self.keys.push(key);
                self.keys.len() - 1
            }
        };
        self.last
    }
}

/// The generator G, the units and the loads given as functions of s.
#[derive(Debug, Clone)]
pub(super) struct System {
    pub(super) helix: Helix,
    /// Length unit R.
    pub(super) len: f64,
    /// SI value of one internal unit, per component of the rod state (F, M, J, D).
    pub(super) unit: State,
    /// Internal units of force and torque density: A/R^3 and A/R^2.
    pub(super) load_unit: [f64; 2],
    /// sin(alpha), cos(alpha).
    pub(super) sa: f64,
    pub(super) ca: f64,
    /// Blocks S, -t x and W of G.
    pub(super) s: M3,
    pub(super) tx: M3,
    pub(super) w: M3,
    /// Which load slots the loading uses (K_lab, N_lab, K_frame, N_frame).
    pub(super) active: [bool; 4],
    /// A lab-constant load is present: load components change along a piece.
    pub(super) rotating: bool,
    /// Loads that are functions of s: (density, is a force density).
    pub(super) smooth: Vec<(Distributed, bool)>,
    pub(super) nodes: Vec<(f64, f64)>,
}

impl System {
    pub(super) fn new(helix: &Helix, rod: &LinearRod, loading: &Loading) -> Self {
        let r = helix.radius();
        let (sa, ca) = helix.pitch_angle().sin_cos();
        let a = rod.bending;
        let gamma = a / rod.twist - 1.0;
        let s = [[0.0, sa, 0.0], [-sa, 0.0, 0.0], [0.0, 0.0, 0.0]];
        // -[t]x with t = (0, -sin alpha, cos alpha).
        let tx = [[0.0, ca, sa], [-ca, 0.0, 0.0], [-sa, 0.0, 0.0]];
        let t = [0.0, -sa, ca];
        let mut w = ID3;
        for i in 0..3 {
            for j in 0..3 {
                w[i][j] += gamma * t[i] * t[j];
            }
        }
        let uses = |list: &[Distributed], basis: Basis| {
            list.iter().any(|d| d.basis == basis && !d.profile.is_function())
        };
        let active = [
            uses(&loading.force_densities, Basis::Lab),
            uses(&loading.torque_densities, Basis::Lab),
            uses(&loading.force_densities, Basis::Frame),
            uses(&loading.torque_densities, Basis::Frame),
        ];
        let smooth: Vec<(Distributed, bool)> = loading
            .force_densities
            .iter()
            .map(|d| (d.clone(), true))
            .chain(loading.torque_densities.iter().map(|d| (d.clone(), false)))
            .filter(|(d, _)| d.profile.is_function())
            .collect();
        let (fu, mu) = (a / (r * r), a / r);
        System {
            helix: *helix,
            len: r,
            unit: [fu, fu, fu, mu, mu, mu, 1.0, 1.0, 1.0, r, r, r],
            load_unit: [a / (r * r * r), a / (r * r)],
            sa,
            ca,
            s,
            tx,
            w,
            active,
            rotating: active[0] || active[1],
            nodes: if smooth.is_empty() { Vec::new() } else { gauss_legendre(GAUSS_POINTS) },
            smooth,
        }
    }

    /// Nonzero blocks (row, column, block) of G.
    pub(super) fn entries(&self) -> [(Id, Id, M3); 13] {
        let mi = {
            let mut m = ZERO3;
            for i in 0..3 {
                m[i][i] = -1.0;
            }
            m
        };
        [
            (Id::KLab, Id::KLab, self.s),
            (Id::NLab, Id::NLab, self.s),
            (Id::F, Id::KLab, mi),
            (Id::F, Id::KFrame, mi),
            (Id::F, Id::F, self.s),
            (Id::M, Id::NLab, mi),
            (Id::M, Id::NFrame, mi),
            (Id::M, Id::F, self.tx),
            (Id::M, Id::M, self.s),
            (Id::J, Id::M, self.w),
            (Id::J, Id::J, self.s),
            (Id::D, Id::J, self.tx),
            (Id::D, Id::D, self.s),
        ]
    }

    /// exp(G h) for h in units of R, and the leading blocks (loads, F, M) of exp(-G h), into
    /// zeroed propagators.
    pub(super) fn exp(&self, h: f64, full: &mut Prop, back: &mut Prop) {
        let mut ids = [Id::F; 8];
        let mut nb = 0;
        for (k, id) in Id::LOADS.iter().enumerate() {
            if self.active[k] {
                ids[nb] = *id;
                nb += 1;
            }
        }
        for id in [Id::F, Id::M, Id::J, Id::D] {
            ids[nb] = id;
            nb += 1;
        }
        let ids = &ids[..nb];
        match nb {
            4 => self.exp_blocks::<4, 10>(ids, h, full, back),
            5 => self.exp_blocks::<5, 15>(ids, h, full, back),
            6 => self.exp_blocks::<6, 21>(ids, h, full, back),
            7 => self.exp_blocks::<7, 28>(ids, h, full, back),
            _ => self.exp_blocks::<8, 36>(ids, h, full, back),
        }
    }

    pub(super) fn exp_blocks<const NB: usize, const T: usize>(
        &self,
        ids: &[Id],
        h: f64,
        full: &mut Prop,
        back: &mut Prop,
    ) {
        let pos = |id: Id| ids.iter().position(|&x| x == id);
        let mut g = BlockTri::<NB, T>::zero();
        for (r, c, m) in self.entries() {
            if let (Some(i), Some(j)) = (pos(r), pos(c)) {
                let mut b = m;
                b.iter_mut().flatten().for_each(|v| *v *= h);
                g.set(i, j, b);
            }
        }
        let e = g.expm();
        let scatter = |e: &BlockTri<NB, T>, p: &mut Prop| {
            for (i, &ri) in ids.iter().enumerate() {
                if !ri.is_rod() {
                    continue;
                }
                let ro = ri.col();
                for (j, &cj) in ids[..=i].iter().enumerate() {
                    if let Some(b) = e.get(i, j) {
                        let co = cj.col();
                        for r in 0..3 {
                            for c in 0..3 {
                                p.mt[co + c][ro + r] = b[r][c];
                            }
                        }
                    }
                }
            }
        };
        scatter(&e, full);
        scatter(&e.inverse_leading(NB - 2), back);
    }

    /// Load slots at s for piece loads `pl` (K_lab, N_lab in lab components; K_frame, N_frame
    /// in (n, w, z) components; SI).
    pub(super) fn load_state(&self, pl: &[Vec3; 4], s: f64) -> Loads {
        let phase = if self.rotating { (self.helix.sigma() * s).sin_cos() } else { (0.0, 1.0) };
        self.load_state_at(pl, phase)
    }

    /// As `load_state`, given (sin, cos) of the phase sigma s.
    pub(super) fn load_state_at(&self, pl: &[Vec3; 4], (sp, cp): (f64, f64)) -> Loads {
        let mut lv = [0.0; 12];
        let [ku, nu] = self.load_unit;
        let units = [ku, nu, ku, nu];
        for k in 0..4 {
            if !self.active[k] {
                continue;
            }
            let v = if k < 2 { lab_to_nwz(sp, cp, pl[k]) } else { pl[k] };
            for i in 0..3 {
                lv[3 * k + i] = v[i] / units[k];
            }
        }
        lv
    }

    /// Adds to y[rows] the Duhamel integral of the loads given as functions of s over the step
    /// from `from` to `from + h` (either direction), Gauss-Legendre in s'.
    pub(super) fn duhamel(
        &self,
        from: f64,
        h: f64,
        rows: std::ops::Range<usize>,
        cache: &mut ExpCache,
        y: &mut State,
    ) -> Result<(), LoadError> {
        if h == 0.0 {
            return Ok(());
        }
        let leading = rows.end <= 6;
        let [ku, nu] = self.load_unit;
        for &(xi, wt) in &self.nodes {
            let sj = from + 0.5 * h * (1.0 + xi);
            let mut b = [0.0; 6];
            for (d, is_force) in &self.smooth {
                let v = d.frame_components(&self.helix, sj);
                if !crate::numerics::vec3::is_finite(v) {
                    let what = if *is_force { "force density" } else { "torque density" };
                    return Err(LoadError::FunctionNotFinite { what, s: sj, value: v });
                }
                let v = frame_to_nwz(self.sa, self.ca, v);
                let (off, u) = if *is_force { (0, ku) } else { (3, nu) };
                for i in 0..3 {
                    b[off + i] -= v[i] / u;
                }
            }
            // Node offsets from the step end, so that every equal step reuses them.
            let ie = cache.index(self, 0.5 * h * (1.0 - xi) / self.len, leading);
            let e = &cache.props[ie];
            let dh = 0.5 * h / self.len * wt;
            for r in rows.clone() {
                let mut acc = 0.0;
                for c in 0..6 {
                    acc += e.mt[c][r] * b[c];
                }
                y[r] += dh * acc;
            }
        }
        Ok(())
    }
}
