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
mod mesh;
pub mod reference;
mod solution;
mod system;

pub use solution::RodSolution;

use crate::geometry::Helix;
use crate::loads::Loading;
use crate::rod::RodError;
use mesh::{Mesh, mesh};
use system::{ExpCache, System, to_nwz};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::{Basis, Distributed, EndLoad, LineOfAction};
    use crate::numerics::vec3::ZERO;
    use approx::assert_relative_eq;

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
                    crate::numerics::vec3::norm(crate::numerics::vec3::sub(st.displacement, d.displacement))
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
        let size = sb.iter().fold(0.0f64, |m, st| m.max(crate::numerics::vec3::norm(st.displacement)));
        for (x, y) in sa.iter().zip(&sb) {
            assert!(
                crate::numerics::vec3::norm(crate::numerics::vec3::sub(x.displacement, y.displacement))
                    < 1e-13 * size
            );
        }
        let (t1, d1) = a.max_deflection(64);
        let (t2, d2) = b.max_deflection(64);
        assert_relative_eq!(t1, t2, max_relative = 1e-13);
        assert_relative_eq!(d1, d2, max_relative = 1e-13);
        assert_relative_eq!(a.dz(), b.dz(), max_relative = 1e-13);
    }
}
