//! Linear Kirchhoff rod theory for the clamped-free helix (App. A, corrected).
//!
//! Vectors are taken in components along the orthonormal basis (n, w, z) = (-rho_hat, -phi_hat,
//! z_hat) that follows the helix: it turns with the Frenet frame (n' = sigma w, w' = -sigma n)
//! but keeps the axis z fixed. There t = (0, -sin alpha, cos alpha), b = (0, cos alpha, sin alpha),
//! and the first-order equations have constant coefficients, with S X = -Omega0 x X =
//! sigma (X_w, -X_n, 0) (Omega0 = sigma z):
//!
//! ```text
//! F' = S F - K                       Eqs. (A1)-(A3)
//! M' = S M - t x F - N               Eqs. (A7)-(A9)
//! J' = S J + W M                     Eqs. (A10), (A14)-(A16); J = small rotation theta
//! D' = S D - t x J                   Eqs. (A17)-(A18); D = displacement dr
//! ```
//!
//! with W = I + (A/C - 1) t t^T, J(0) = D(0) = 0 (clamped) and F(L), M(L) the end load (free
//! end). D_z = z . dr is a component of the state (D_z' = -sin(alpha) J_n): for a nearly straight
//! helix, where a large lateral displacement has a small z part, dz(L) keeps full relative
//! precision. A lab-constant load k has components with k' = S k, a frame-constant one k' = 0,
//! so on each piece of constant load the augmented system y' = G y is homogeneous and is
//! propagated exactly by exp(G h). G is block lower triangular in the order
//! loads -> F -> M -> J -> D with 3 x 3 blocks; only the load blocks a loading uses are kept, and
//! exp(G h) is computed by a block-triangular Pade exponential (`blocks`). Smooth loads given as
//! functions of s add the Duhamel integral Int exp(G (s - s')) b(s') ds', evaluated by
//! Gauss-Legendre quadrature.
//!
//! (F, M) do not depend on (J, D): they are integrated backward from the end load, where they are
//! known, and (J, D) forward from the clamp with (F, M) reset at each piece start, so that
//! nothing large cancels (shooting from the clamp loses digits like (L/R)^3). The pieces are
//! equal wherever the loads allow, so that one exponential serves every step.
//!
//! Internally lengths are in units of R, forces of A/R^2 and moments of A/R, so that every entry
//! of G is of order one (SI entries span 1/A ~ 1e24 to sigma ~ 1e6, which would wreck the
//! scaling and squaring of the exponential).
//!
//! [`reference`](mod@reference) keeps the original formulation (25 frame components, dense Pade) as an oracle.

mod blocks;
pub mod nonlinear;
pub mod reference;

use crate::geometry::{Frame, Helix};
use crate::loads::{Basis, Distributed, LoadError, Loading, Profile};
use crate::vec3::{Vec3, ZERO, add};
use blocks::{BlockTri, ID3, M3, ZERO3};

/// Length of the rod state (F, M, J, D).
const NX: usize = 12;
/// Columns of a propagator: the rod state and the four load slots.
const NC: usize = NX + 12;
type State = [f64; NX];
/// Load slots K_lab, N_lab, K_frame, N_frame (internal units, (n, w, z) components).
type Loads = [f64; 12];
/// Gauss-Legendre points per sub-piece for loads given as functions of s.
const GAUSS_POINTS: usize = 10;
/// Longest exact propagation step, in units of R. exp(G h) grows only polynomially in h (the
/// spectrum of G is 0, +-i sin(alpha) in these units) and the scaled Pade exponential stays
/// accurate: against the closed forms up to L/R = 1e5, steps of 4 R to 64 R give the same
/// errors (tests/rod_fast_oracle.rs, docs/performance.md); 16 R costs two more squarings than 4 R
/// and a quarter of the steps.
const MAX_STEP_RADII: f64 = 16.0;

/// Invalid rod parameters or loads.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RodError {
    #[error("{name} = {value:e} N m^2: must be positive and finite")]
    Stiffness { name: &'static str, value: f64 },
    #[error(transparent)]
    Load(#[from] LoadError),
}

/// Elastic constants of the rod: bending stiffness A (= B, circular section) and twist
/// stiffness C, Eq. (6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRod {
    bending: f64,
    twist: f64,
}

impl LinearRod {
    /// Rod with bending stiffness A and twist stiffness C (N m^2).
    pub fn new(bending: f64, twist: f64) -> Result<Self, RodError> {
        for (name, value) in [("bending_stiffness", bending), ("twist_stiffness", twist)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RodError::Stiffness { name, value });
            }
        }
        Ok(LinearRod { bending, twist })
    }
    /// C = A, the paper's case.
    pub fn isotropic(bending: f64) -> Result<Self, RodError> {
        Self::new(bending, bending)
    }
    pub fn bending_stiffness(&self) -> f64 {
        self.bending
    }
    pub fn twist_stiffness(&self) -> f64 {
        self.twist
    }

    /// Solve the clamped-free boundary-value problem for `loading` on `helix`.
    pub fn solve(&self, helix: &Helix, loading: &Loading) -> Result<RodSolution, RodError> {
        self.solve_with_grid(helix, loading, 1)
    }

    /// The same problem by the reference propagator ([`reference`](mod@reference)): an independent and about
    /// 50 times slower implementation, kept as the oracle of [`LinearRod::solve`].
    pub fn solve_reference(
        &self,
        helix: &Helix,
        loading: &Loading,
    ) -> Result<reference::ReferenceSolution, RodError> {
        reference::solve(self, helix, loading)
    }

    /// As [`LinearRod::solve`], with every point k L / `grid` (k = 0..=grid) a piece boundary:
    /// [`RodSolution::sample`]`(grid)` and [`RodSolution::max_deflection`]`(grid)` then read
    /// stored states instead of propagating to each point.
    pub fn solve_with_grid(
        &self,
        helix: &Helix,
        loading: &Loading,
        grid: usize,
    ) -> Result<RodSolution, RodError> {
        loading.validate()?;
        let sys = System::new(helix, self, loading);
        let Mesh { pieces, loads, single_grid } = mesh(helix, loading, grid.max(1));
        let mut cache = ExpCache::default();
        let l = helix.length();
        let (f_end, m_end) = loading.end.at_tip(helix);
        let mut end_fm = [0.0; 6];
        let (nl, nf) = (to_nwz(helix, l, f_end), to_nwz(helix, l, m_end));
        for i in 0..3 {
            end_fm[i] = nl[i] / sys.unit[i];
            end_fm[3 + i] = nf[i] / sys.unit[3 + i];
        }
        let n = pieces.len();
        let mut starts = vec![[0.0; NX]; n];
        // Phase of the frame at each piece start and at L, for loads constant in the lab.
        let phases: Vec<(f64, f64)> = if sys.rotating {
            pieces.iter().map(|p| p.s0).chain([l]).map(|s| (helix.sigma() * s).sin_cos()).collect()
        } else {
            Vec::new()
        };
        let phase = |i: usize| phases.get(i).copied().unwrap_or((0.0, 1.0));
        // Response to the piece loads: reused while the load and the step repeat (a rotating
        // lab load changes it at every step).
        let mut resp = [0.0; 6];
        let mut key = None;
        let (mut ie, mut last_h) = (0, None);
        // Backward pass for (F, M) from the free end.
        let mut fm = end_fm;
        for i in (0..n).rev() {
            let p = &pieces[i];
            let h = -p.h / sys.len;
            if last_h != Some(h.to_bits()) {
                ie = cache.index(&sys, h, true);
                last_h = Some(h.to_bits());
            }
            let e = &cache.props[ie];
            if sys.rotating || key != Some((p.load, ie)) {
                let lv = sys.load_state_at(&loads[p.load], phase(i + 1));
                resp = e.load_response::<0>(&lv, &sys.active);
                key = Some((p.load, ie));
            }
            let mut y = [0.0; NX];
            y[..6].copy_from_slice(&e.apply::<6, 0, 0>(&fm, resp));
            if !sys.smooth.is_empty() {
                sys.duhamel(p.s1, -p.h, 0..6, &mut cache, &mut y)?;
            }
            fm.copy_from_slice(&y[..6]);
            starts[i][..6].copy_from_slice(&fm);
        }
        // Forward pass for (J, D) from the clamp, (F, M) reset at each piece start.
        let mut jd = [0.0; 6];
        (key, last_h) = (None, None);
        for i in 0..n {
            let p = &pieces[i];
            starts[i][6..].copy_from_slice(&jd);
            let h = p.h / sys.len;
            if last_h != Some(h.to_bits()) {
                ie = cache.index(&sys, h, false);
                last_h = Some(h.to_bits());
            }
            let e = &cache.props[ie];
            if sys.rotating || key != Some((p.load, ie)) {
                let lv = sys.load_state_at(&loads[p.load], phase(i));
                resp = e.load_response::<6>(&lv, &sys.active);
                key = Some((p.load, ie));
            }
            let mut y = [0.0; NX];
            y[6..].copy_from_slice(&e.apply::<12, 0, 6>(&starts[i], resp));
            if !sys.smooth.is_empty() {
                sys.duhamel(p.s0, p.h, 6..12, &mut cache, &mut y)?;
            }
            jd.copy_from_slice(&y[6..]);
        }
        let mut end = [0.0; NX];
        end[..6].copy_from_slice(&end_fm);
        end[6..].copy_from_slice(&jd);
        let uniform = pieces.iter().all(|p| p.h.to_bits() == pieces[0].h.to_bits());
        Ok(RodSolution { helix: *helix, rod: *self, sys, pieces, uniform, single_grid, loads, starts, end })
    }
}

/// Components (v . n, v . w, v_z) at s of a lab vector v.
fn to_nwz(helix: &Helix, s: f64, v: Vec3) -> Vec3 {
    let (sp, cp) = (helix.sigma() * s).sin_cos();
    lab_to_nwz(sp, cp, v)
}

/// As `to_nwz`, given (sin, cos) of the phase phi = sigma s: n = (-cos phi, -sin phi, 0),
/// w = (sin phi, -cos phi, 0).
fn lab_to_nwz(sp: f64, cp: f64, v: Vec3) -> Vec3 {
    [-v[0] * cp - v[1] * sp, v[0] * sp - v[1] * cp, v[2]]
}

/// (n, w, z) components of frame components (v_n, v_b, v_t).
fn frame_to_nwz(sa: f64, ca: f64, v: Vec3) -> Vec3 {
    [v[0], ca * v[1] - sa * v[2], sa * v[1] + ca * v[2]]
}

/// Blocks of the augmented state, in dependency order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Id {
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
    const LOADS: [Id; 4] = [Id::KLab, Id::NLab, Id::KFrame, Id::NFrame];
    /// Column offset in a [`Prop`].
    fn col(self) -> usize {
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
    fn is_rod(self) -> bool {
        matches!(self, Id::F | Id::M | Id::J | Id::D)
    }
}

/// exp(G h) restricted to the rows of the rod state, stored by columns: `mt[c][r]` is row r,
/// column c; columns are the rod state, then the load slots.
#[derive(Debug, Clone)]
struct Prop {
    mt: [[f64; NX]; NC],
}

impl Prop {
    fn zero() -> Self {
        Prop { mt: [[0.0; NX]; NC] }
    }

    /// Rows R0..R0 + 6 of the load columns times the load slots, over the active slots only.
    #[inline(always)]
    fn load_response<const R0: usize>(&self, lv: &Loads, active: &[bool; 4]) -> [f64; 6] {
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
    fn apply<const N: usize, const C0: usize, const R0: usize>(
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
struct ExpCache {
    keys: Vec<(u64, bool)>,
    props: Vec<Prop>,
    last: usize,
}

impl ExpCache {
    /// Index of exp(G h) (h in units of R); `leading`: only the rows of (F, M) are needed. A
    /// step h >= 0 and its reverse -h share one Pade exponential: the leading blocks of
    /// exp(-G h) are the inverse of those of exp(G h).
    #[inline]
    fn index(&mut self, sys: &System, h: f64, leading: bool) -> usize {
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
struct System {
    helix: Helix,
    /// Length unit R.
    len: f64,
    /// SI value of one internal unit, per component of the rod state (F, M, J, D).
    unit: State,
    /// Internal units of force and torque density: A/R^3 and A/R^2.
    load_unit: [f64; 2],
    /// sin(alpha), cos(alpha).
    sa: f64,
    ca: f64,
    /// Blocks S, -t x and W of G.
    s: M3,
    tx: M3,
    w: M3,
    /// Which load slots the loading uses (K_lab, N_lab, K_frame, N_frame).
    active: [bool; 4],
    /// A lab-constant load is present: load components change along a piece.
    rotating: bool,
    /// Loads that are functions of s: (density, is a force density).
    smooth: Vec<(Distributed, bool)>,
    nodes: Vec<(f64, f64)>,
}

impl System {
    fn new(helix: &Helix, rod: &LinearRod, loading: &Loading) -> Self {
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
            list.iter().any(|d| d.basis == basis && !matches!(d.profile, Profile::Function(_)))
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
            .filter(|(d, _)| matches!(d.profile, Profile::Function(_)))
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
    fn entries(&self) -> [(Id, Id, M3); 13] {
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
    fn exp(&self, h: f64, full: &mut Prop, back: &mut Prop) {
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

    fn exp_blocks<const NB: usize, const T: usize>(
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
    fn load_state(&self, pl: &[Vec3; 4], s: f64) -> Loads {
        let phase = if self.rotating { (self.helix.sigma() * s).sin_cos() } else { (0.0, 1.0) };
        self.load_state_at(pl, phase)
    }

    /// As `load_state`, given (sin, cos) of the phase sigma s.
    fn load_state_at(&self, pl: &[Vec3; 4], (sp, cp): (f64, f64)) -> Loads {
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
    fn duhamel(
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
                if !crate::vec3::is_finite(v) {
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

/// One interval of constant (lab- and frame-) load components.
#[derive(Debug, Clone, Copy)]
struct Piece {
    s0: f64,
    s1: f64,
    /// Step length s1 - s0, computed from exact fractions of L: equal steps have equal bits.
    h: f64,
    /// Index of the piece loads.
    load: usize,
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Pieces of constant load and their loads (indexed by `Piece::load`).
struct Mesh {
    pieces: Vec<Piece>,
    loads: Vec<[Vec3; 4]>,
    /// Some(g) when the only cuts are k L / g: piece k n_sub starts at exactly L (k / g).
    single_grid: Option<usize>,
}

/// Pieces of constant load with their loads ([K_lab, N_lab] lab components and
/// [K_frame, N_frame] in (n, w, z) components; SI). Cuts are the points k L / g for every
/// piecewise profile of g segments and for g = `grid`, as exact fractions; each interval is split
/// into equal steps of at most MAX_STEP_RADII R (loads that are functions of s also need panels
/// of at most 1/16 turn and L/32 for the quadrature).
fn mesh(helix: &Helix, loading: &Loading, grid: usize) -> Mesh {
    let l = helix.length();
    let all = || loading.force_densities.iter().chain(&loading.torque_densities);
    let mut grids = vec![grid as u64];
    let mut smooth = false;
    let mut piecewise = false;
    for d in all() {
        match &d.profile {
            Profile::Piecewise(v) => {
                grids.push(v.len() as u64);
                piecewise = true;
            }
            Profile::Function(_) => smooth = true,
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
    if grids.len() > 1 {
        for &g in &grids {
            cuts.extend((0..=g).map(|k| (k, g)));
        }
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
                .filter(|d| d.basis == basis && !matches!(d.profile, Profile::Function(_)))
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

/// Nodes and weights of n-point Gauss-Legendre quadrature on [-1, 1].
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// State of the deformed rod at arc length s; vectors in lab components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodState {
    pub s: f64,
    /// Undeformed frame at s (use `frame.to_frame` for (n, b, t) components).
    pub frame: Frame,
    /// Internal force F(s), N.
    pub force: Vec3,
    /// Internal moment M(s) about r(s), N m.
    pub moment: Vec3,
    /// Small rotation theta(s) of the material frame, rad.
    pub rotation: Vec3,
    /// Displacement dr(s) of the centreline, m.
    pub displacement: Vec3,
}

/// Solution of the linear clamped-free rod problem.
#[derive(Debug)]
pub struct RodSolution {
    helix: Helix,
    rod: LinearRod,
    sys: System,
    pieces: Vec<Piece>,
    /// All pieces have the same length.
    uniform: bool,
    /// See [`Mesh::single_grid`].
    single_grid: Option<usize>,
    loads: Vec<[Vec3; 4]>,
    /// Internal state at each piece start.
    starts: Vec<State>,
    end: State,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::{EndLoad, LineOfAction};
    use approx::assert_relative_eq;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let nodes = gauss_legendre(10);
        for p in 0..20 {
            let q: f64 = nodes.iter().map(|(x, w)| w * x.powi(p)).sum();
            let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
            assert!((q - exact).abs() < 1e-14, "x^{p}: {q} vs {exact}");
        }
    }

    #[test]
    fn axis_end_force_matches_eq23() {
        // Eq. (23), derived in docs/theory.md: dz/L = F R^2/A (1 - (R/L) sin(u)/sin(alpha)).
        for pitch in [2.4e-6, -2.4e-6, 0.9e-6] {
            let h = Helix::with_turns(0.22e-6, pitch, 3.7, 0.01e-6).unwrap();
            let rod = LinearRod::isotropic(1e-24).unwrap();
            let f = 1e-12;
            let load = Loading::new().with_end_load(EndLoad {
                force: [0.0, 0.0, f],
                line_of_action: LineOfAction::Axis,
                moment: ZERO,
            });
            let sol = rod.solve(&h, &load).unwrap();
            let (r, l, a) = (h.radius(), h.length(), h.pitch_angle());
            let u = l * a.sin() / r;
            let expect = f * r * r / 1e-24 * l * (1.0 - (r / l) * u.sin() / a.sin());
            assert_relative_eq!(sol.dz(), expect, max_relative = 1e-11);
            // Chained sampling agrees with direct evaluation.
            for (k, st) in sol.sample(7).iter().enumerate() {
                let d = sol.state(l * k as f64 / 7.0);
                assert!(
                    crate::vec3::norm(crate::vec3::sub(st.displacement, d.displacement))
                        < 1e-12 * expect.abs()
                );
            }
            // Free end: internal force equals the applied one everywhere (no distributed load).
            let mid = sol.state(0.4 * l);
            assert_relative_eq!(mid.force[2], f, max_relative = 1e-12);
        }
    }

    #[test]
    fn mesh_uses_equal_steps_and_exact_cuts() {
        let h = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
        let load = Loading::new().with_force_density(Distributed::constant(Basis::Frame, [0.0, 1.0, 0.0]));
        for grid in [1, 7, 64] {
            let Mesh { pieces, loads, single_grid } = mesh(&h, &load, grid);
            assert_eq!((loads.len(), single_grid), (1, Some(grid)));
            let fewest = (h.length() / (MAX_STEP_RADII * h.radius())).ceil() as usize;
            assert!(pieces.len() % grid == 0 && pieces.len() >= fewest);
            assert!(pieces.iter().all(|p| p.h.to_bits() == pieces[0].h.to_bits()));
            assert!(pieces[0].h <= MAX_STEP_RADII * h.radius());
            assert_eq!((pieces[0].s0, pieces.last().unwrap().s1), (0.0, h.length()));
            for w in pieces.windows(2) {
                assert_eq!(w[0].s1, w[1].s0);
            }
        }
        // 40 and 16 segments: cuts at multiples of L/80, two step lengths, one load per interval.
        let lp = Loading::new()
            .with_force_density(Distributed::piecewise(Basis::Lab, vec![[1.0, 0.0, 0.0]; 40]))
            .with_torque_density(Distributed::piecewise(Basis::Frame, vec![[0.0, 1.0, 0.0]; 16]));
        let Mesh { pieces, loads, single_grid } = mesh(&h, &lp, 1);
        assert_eq!(single_grid, None);
        let mut hs: Vec<u64> = pieces.iter().map(|p| p.h.to_bits()).collect();
        hs.sort_unstable();
        hs.dedup();
        assert_eq!(hs.len(), 2, "lengths L/80 and 2L/80");
        assert_eq!(loads.len(), 40 + 16 - 8);
        // A piecewise profile on the grid itself: one load per interval.
        let lp =
            Loading::new().with_force_density(Distributed::piecewise(Basis::Lab, vec![[1.0, 0.0, 0.0]; 8]));
        for grid in [1, 8] {
            let Mesh { pieces, loads, .. } = mesh(&h, &lp, grid);
            assert_eq!(loads.len(), 8);
            assert_eq!(pieces.last().unwrap().load, 7);
        }
    }

    #[test]
    fn grid_states_agree_with_direct_evaluation() {
        let h = Helix::with_turns(0.22e-6, -2.4e-6, 3.3, 0.01e-6).unwrap();
        let rod = LinearRod::new(1e-24, 0.7e-24).unwrap();
        let load = Loading::new()
            .with_force_density(Distributed::constant(Basis::Lab, [0.2e-6, 0.1e-6, 1e-6]))
            .with_torque_density(Distributed::constant(Basis::Frame, [1e-13, 0.0, -2e-13]));
        let a = rod.solve_with_grid(&h, &load, 64).unwrap();
        let b = rod.solve(&h, &load).unwrap();
        let (sa, sb) = (a.sample(64), b.sample(64));
        let size = sb.iter().fold(0.0f64, |m, st| m.max(crate::vec3::norm(st.displacement)));
        for (x, y) in sa.iter().zip(&sb) {
            assert!(crate::vec3::norm(crate::vec3::sub(x.displacement, y.displacement)) < 1e-13 * size);
        }
        let (t1, d1) = a.max_deflection(64);
        let (t2, d2) = b.max_deflection(64);
        assert_relative_eq!(t1, t2, max_relative = 1e-13);
        assert_relative_eq!(d1, d2, max_relative = 1e-13);
        assert_relative_eq!(a.dz(), b.dz(), max_relative = 1e-13);
    }
}
