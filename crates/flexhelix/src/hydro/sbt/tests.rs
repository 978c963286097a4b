//! Validation of the SBT solver (numbers and their sources in docs/sbt.md).

use super::kernel::FreeSpace;
use super::*;
use crate::geometry::{Centreline, CurveDiscretisation, Helix, Shape};
use crate::numerics::vec3::{EZ, Vec3, ZERO, add, cross, dot, norm, scale, sub};
use approx::assert_relative_eq;
use std::f64::consts::PI;

const ETA: f64 = 1e-3;

/// The free-space kernel with the corrected (+1) or the printed (-1) doublet sign.
fn signed(sign: f64) -> FreeSpace {
    if sign > 0.0 { FreeSpace::default() } else { FreeSpace::printed_doublet() }
}

fn open_coil() -> Helix {
    Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap()
}
fn close_coil() -> Helix {
    Helix::with_turns(0.6e-6, 0.5e-6, 11.5, 0.01e-6).unwrap()
}
fn helix_shape(h: Helix) -> Shape {
    Shape::Helix { helix: h, discretisation: CurveDiscretisation::Tangent }
}
fn solver(shape: Shape, a: f64, n: Option<usize>, c: Collocation) -> SbtSolver {
    let mut b = SbtProblem::builder(shape, a, ETA).collocation(c);
    if let Some(n) = n {
        b = b.segments(n);
    }
    SbtSolver::new(&b.build().unwrap()).unwrap()
}

/// Slender-body series for a straight rod of uniform radius, from the Keller-Rubinow equation
/// (tools/sbt_rod_asymptotics.py): F/(2 pi eta L U) parallel, F/(4 pi eta L U) perpendicular,
/// both with error O(eps^4), eps = 1/ln(L/a).
fn rod_series(l_over_a: f64) -> (f64, f64) {
    let lg = l_over_a.ln();
    let tail = (4.0 - PI * PI / 3.0) / 4.0 / lg.powi(3);
    (1.0 / (lg + 2f64.ln() - 1.5) + tail, 1.0 / (lg + 2f64.ln() - 0.5) + tail)
}

/// Parallel and perpendicular drag of a rod (a = 1, eta = 1), normalised as in `rod_series`.
fn rod_drag(l_over_a: f64, n: usize, doublet_sign: f64) -> (f64, f64) {
    let c = Centreline::straight(l_over_a, n);
    let p = SbtProblem::builder_from_centreline(c.clone(), 1.0, 1.0).build().unwrap();
    let q = assemble_matrix(&c, 1.0, 1.0, Collocation::Point, &signed(doublet_sign));
    let s = SbtSolver::from_matrix(&p, q).unwrap();
    let fpar = -s.solve_rigid(EZ, ZERO).unwrap().total_force()[2];
    let fperp = -s.solve_rigid([1.0, 0.0, 0.0], ZERO).unwrap().total_force()[0];
    (fpar / (2.0 * PI * l_over_a), fperp / (4.0 * PI * l_over_a))
}

/// RFT, Eq. (9): K = -zeta_perp [v - (t.v) t] - zeta_par (t.v) t, zeta_perp = 2 zeta_par.
fn rft(t: Vec3, v: Vec3, zeta_par: f64) -> Vec3 {
    let vt = dot(t, v);
    add(scale(-2.0 * zeta_par, sub(v, scale(vt, t))), scale(-zeta_par * vt, t))
}

#[test]
fn straight_rod_drag_matches_slender_body_series() {
    // |relative deviation| <= 2.5 eps^3 (the series' own O(eps^4) remainder; the 1D solve of
    // tools/sbt_rod_asymptotics.py sits at 1.1-1.7 eps^3 parallel, 0.4-0.8 eps^3 perpendicular).
    for l_over_a in [1e2, 1e3, 1e4, 1e5] {
        let n = auto_segments(&Shape::Straight { length: l_over_a }, 1.0).unwrap();
        let (par, perp) = rod_drag(l_over_a, n, 1.0);
        let (spar, sperp) = rod_series(l_over_a);
        let eps3 = l_over_a.ln().powi(-3);
        let (rpar, rperp) = ((par - spar) / spar, (perp - sperp) / sperp);
        assert!(rpar.abs() < 2.5 * eps3, "L/a {l_over_a}: par {rpar:e}");
        assert!(rperp.abs() < 2.5 * eps3, "L/a {l_over_a}: perp {rperp:e}");
    }
}

#[test]
fn printed_doublet_sign_fails_the_drag_test() {
    // Evidence for the ERRATA: with -(a^2/2) D the perpendicular drag is off by 18 % at
    // L/a = 100 and 12 % at 1000, far outside 2.5 eps^3 (2.6 %, 0.8 %); the parallel drag
    // does not see the doublet (it acts on K_perp only).
    for (l_over_a, n) in [(1e2, 25), (1e3, 250)] {
        let (par_r, perp_r) = rod_drag(l_over_a, n, 1.0);
        let (par_w, perp_w) = rod_drag(l_over_a, n, -1.0);
        let (_, sperp) = rod_series(l_over_a);
        let eps3 = l_over_a.ln().powi(-3);
        assert!(((perp_w - sperp) / sperp).abs() > 10.0 * eps3);
        assert!(((perp_r - sperp) / sperp).abs() < 2.5 * eps3);
        assert_relative_eq!(par_r, par_w, max_relative = 1e-2);
    }
}

#[test]
fn doublet_sign_makes_surface_velocity_uniform_around_the_circumference() {
    // Rod translating perpendicular to its axis: with +(a^2/2) D the flow is nearly U all around
    // the filament; with the printed sign it varies by ~ 2/ln(L/a) around it.
    let (l, a) = (1000.0, 1.0);
    let c = Centreline::straight(l, 250);
    let p = SbtProblem::builder_from_centreline(c.clone(), a, 1.0).build().unwrap();
    let mid = c.segments()[125];
    let mut spread = [0.0; 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        let q = assemble_matrix(&c, a, 1.0, Collocation::Point, &signed(sign));
        let sol = SbtSolver::from_matrix(&p, q).unwrap().solve_rigid([1.0, 0.0, 0.0], ZERO).unwrap();
        let kk = sol.force_density();
        for m in 0..8 {
            let x = mid.surface_point(a, 2.0 * PI * m as f64 / 8.0);
            let mut u = ZERO;
            for (s, kb) in c.segments().iter().zip(kk) {
                let si = segment::segment_integrals(x, s.start, s.end);
                let kperp = sub(*kb, scale(dot(*kb, s.tangent), s.tangent));
                for i in 0..3 {
                    u[i] += dot(si.stokeslet[i], *kb) + sign * 0.5 * a * a * dot(si.doublet[i], kperp);
                }
            }
            let u = scale(-1.0 / (8.0 * PI), u);
            spread[k] = f64::max(spread[k], norm(sub(u, [1.0, 0.0, 0.0])));
        }
    }
    assert!(spread[0] < 1e-4, "right sign: {}", spread[0]);
    assert!(spread[1] > 0.15, "printed sign: {}", spread[1]);
}

#[test]
fn sbt_over_rft_drag_of_a_rod_tends_to_one() {
    // RFT: zeta_par = 2 pi eta / ln(L/a), zeta_perp = 2 zeta_par. SBT/RFT = ln(L/a) times the
    // normalised drag: 1 + (3/2 - ln 2) eps + O(eps^2) parallel, 1 + (1/2 - ln 2) eps
    // perpendicular. Only logarithmic convergence.
    let mut last = f64::INFINITY;
    for l_over_a in [1e2, 1e3, 1e4, 1e5] {
        let n = auto_segments(&Shape::Straight { length: l_over_a }, 1.0).unwrap();
        let (par, perp) = rod_drag(l_over_a, n, 1.0);
        let lg = l_over_a.ln();
        let (rpar, rperp) = (par * lg, perp * lg);
        let eps = 1.0 / lg;
        let dpar = (rpar - 1.0 - (1.5 - 2f64.ln()) * eps) / (eps * eps);
        let dperp = (rperp - 1.0 - (0.5 - 2f64.ln()) * eps) / (eps * eps);
        assert!(dpar.abs() < 1.5 && dperp.abs() < 0.5, "L/a {l_over_a}: {dpar} {dperp}");
        assert!((rpar - 1.0).abs() < last);
        last = (rpar - 1.0).abs();
    }
    assert!(last < 0.08);
}

#[test]
fn flow_at_collocation_points_reproduces_prescribed_velocity() {
    let s = solver(helix_shape(open_coil()), 0.01e-6, Some(120), Collocation::Point);
    let (u, w) = ([1e-6, -2e-6, 0.5e-6], [3.0, 1.0, 2.0 * PI * 10.0]);
    let sol = s.solve_rigid(u, w).unwrap();
    let a = s.problem().filament_radius();
    for seg in s.problem().centreline().segments() {
        let x = seg.surface_point(a, 0.0);
        let v = add(u, cross(w, seg.mid));
        assert!(norm(sub(sol.flow(x), v)) < 1e-9 * norm(v));
    }
    // Averaged collocation: the mean over the circumference points matches.
    let s = solver(helix_shape(open_coil()), 0.01e-6, Some(120), Collocation::Averaged { points: 4 });
    let sol = s.solve_rigid(u, w).unwrap();
    for seg in s.problem().centreline().segments().iter().step_by(7) {
        let mean = (0..4).fold(ZERO, |acc, m| add(acc, sol.flow(seg.surface_point(a, PI * m as f64 / 2.0))));
        let v = add(u, cross(w, seg.mid));
        assert!(norm(sub(scale(0.25, mean), v)) < 1e-9 * norm(v));
    }
}

#[test]
fn far_field_is_a_stokeslet_of_the_total_force() {
    let h = open_coil();
    let s = solver(helix_shape(h), 0.01e-6, Some(150), Collocation::Point);
    let sol = s.solve_rigid([0.3e-6, 0.0, -1e-6], [0.0, 0.0, 20.0]).unwrap();
    let f = sol.total_force();
    let c = [0.0, 0.0, h.axial_length() / 2.0];
    let mut errs = Vec::new();
    for dist in [1e2, 1e3] {
        let r = dist * h.length();
        let dir = crate::numerics::vec3::normalize([1.0, 2.0, -0.5]);
        let x = add(c, scale(r, dir));
        let y = sub(x, c);
        let ry = norm(y);
        let stokeslet = add(scale(1.0 / ry, f), scale(dot(y, f) / ry.powi(3), y));
        let expect = scale(-1.0 / (8.0 * PI * ETA), stokeslet);
        let u = sol.flow(x);
        // |u| ~ |F| / (8 pi eta r)
        assert!(norm(u) > 0.9 * norm(f) / (8.0 * PI * ETA * r));
        assert!(norm(u) < 2.1 * norm(f) / (8.0 * PI * ETA * r));
        errs.push(norm(sub(u, expect)) / norm(expect));
    }
    // Next term (force dipole) is O(L/r).
    assert!(errs[0] < 2e-2 && errs[1] < 2e-3, "{errs:?}");
    assert!(errs[1] < 0.2 * errs[0]);
}

#[test]
fn convergence_with_segments_for_the_rotating_open_coil() {
    // Tangent segments, N = 45, 135, 405 (h/a = 24.6, 8.2, 2.7): differences of the torque
    // and of interior K shrink; measured orders in docs/sbt.md.
    let h = open_coil();
    let w = [0.0, 0.0, 2.0 * PI * 100.0];
    let mut tz = Vec::new();
    let mut k_mid = Vec::new();
    let mut fz = Vec::new();
    for n in [45, 135, 405] {
        let s = solver(helix_shape(h), 0.01e-6, Some(n), Collocation::Point);
        let sol = s.solve_rigid(ZERO, w).unwrap();
        tz.push(sol.total_torque(ZERO)[2]);
        fz.push(sol.total_force()[2]);
        // Segment n/2 is centred on s = L/2 for odd n.
        k_mid.push(sol.frame_components()[n / 2]);
        assert_relative_eq!(sol.arc_lengths()[n / 2], h.length() / 2.0, max_relative = 1e-12);
    }
    let d1 = (tz[1] - tz[0]).abs();
    let d2 = (tz[2] - tz[1]).abs();
    assert!(d2 < 0.3 * d1, "torque {tz:?}");
    assert!(d2 < 2e-4 * tz[2].abs());
    let k1 = norm(sub(k_mid[1], k_mid[0]));
    let k2 = norm(sub(k_mid[2], k_mid[1]));
    assert!(k2 < 0.7 * k1 && k2 < 2e-3 * norm(k_mid[2]), "{k_mid:?}");
    // The thrust (a small difference of larger terms) converges slowly: 0.6 % from h = 8.2 a
    // to 2.7 a (docs/sbt.md).
    assert!((fz[2] - fz[1]).abs() < 1e-2 * fz[2].abs(), "{fz:?}");
}

#[test]
fn tangent_segments_beat_chords_on_a_coarse_helix() {
    // Reference: tangent segments at N = 405. At N = 45 chords are 7 % off in torque, tangent
    // segments 0.1 %.
    let h = open_coil();
    let w = [0.0, 0.0, 1.0];
    let torque = |n, kind| {
        let shape = Shape::Helix { helix: h, discretisation: kind };
        solver(shape, 0.01e-6, Some(n), Collocation::Point).solve_rigid(ZERO, w).unwrap().total_torque(ZERO)
            [2]
    };
    let reference = torque(405, CurveDiscretisation::Tangent);
    let et = (torque(45, CurveDiscretisation::Tangent) / reference - 1.0).abs();
    let ec = (torque(45, CurveDiscretisation::Chord) / reference - 1.0).abs();
    assert!(et < 2e-3 && ec > 0.03 && ec > 20.0 * et, "tangent {et:e} chord {ec:e}");
    let ec_fine = (torque(405, CurveDiscretisation::Chord) / reference - 1.0).abs();
    assert!(ec_fine < 2e-3, "chords converge to the same limit: {ec_fine:e}");
}

/// (largest relative asymmetry |R_ij - R_ji| / max(|R_ij|, |R_ji|) among the significant
/// force-rotation couplings, max |Rn - Rn^T| with Rn = D^-1/2 R D^-1/2, D = diag R).
fn coupling_asymmetry(c: Collocation) -> (f64, f64) {
    // Helix R = 1, P = 4, 2 turns, a = 0.03 R, about its centre.
    let h = Helix::with_turns(1.0, 4.0, 2.0, 0.03).unwrap();
    let s = solver(helix_shape(h), 0.03, Some(190), c);
    let r = s.resistance_matrix([0.0, 0.0, h.axial_length() / 2.0]).unwrap();
    let rn = |i: usize, j: usize| r[i][j] / (r[i][i] * r[j][j]).sqrt();
    let mut coupling: f64 = 0.0;
    let mut total: f64 = 0.0;
    for i in 0..6 {
        for j in 0..6 {
            total = total.max((rn(i, j) - rn(j, i)).abs());
            if i < 3 && j >= 3 && rn(i, j).abs() > 0.05 {
                let big = r[i][j].abs().max(r[j][i].abs());
                coupling = coupling.max((r[i][j] - r[j][i]).abs() / big);
            }
        }
    }
    (coupling, total)
}

#[test]
fn resistance_matrix_reciprocity_point_vs_averaged() {
    // One point per segment: translation-rotation coupling asymmetric at order a/R (3.2 % for
    // a/R = 0.03); averaging over the circumference: order (a/R)^2 (0.07 %).
    let (cp, tp) = coupling_asymmetry(Collocation::Point);
    let (ca, ta) = coupling_asymmetry(Collocation::Averaged { points: 4 });
    assert!(cp > 0.3 * 0.03 && cp < 3.0 * 0.03, "point {cp:e}");
    assert!(ca < 0.03 * 0.03 * 2.0, "averaged {ca:e}");
    assert!(ta < 0.05 * tp, "overall {tp:e} {ta:e}");
    // Diagonal blocks positive.
    let h = Helix::with_turns(1.0, 4.0, 2.0, 0.03).unwrap();
    let s = solver(helix_shape(h), 0.03, Some(190), Collocation::Averaged { points: 4 });
    let r = s.resistance_matrix(ZERO).unwrap();
    for i in 0..6 {
        assert!(r[i][i] > 0.0);
    }
}

#[test]
fn resistance_matrix_columns_match_single_solves() {
    let s = solver(helix_shape(open_coil()), 0.01e-6, Some(100), Collocation::Point);
    let about = [0.1e-6, -0.2e-6, 1e-6];
    let r = s.resistance_matrix(about).unwrap();
    let (u, w) = ([1e-6, 2e-6, -1e-6], [3.0, -2.0, 5.0]);
    let sol = s.solve_rigid_about(u, w, about).unwrap();
    let (f, t) = (sol.total_force(), sol.total_torque(about));
    let uw = [u[0], u[1], u[2], w[0], w[1], w[2]];
    for i in 0..6 {
        let expect: f64 = -(0..6).map(|j| r[i][j] * uw[j]).sum::<f64>();
        let got = if i < 3 { f[i] } else { t[i - 3] };
        let scale = if i < 3 { norm(f) } else { norm(t) };
        assert!(
            (got - expect).abs() < 1e-10 * scale,
            "{i}: {got:e} {expect:e} {:e}",
            (got - expect).abs() / scale
        );
    }
    // solve_rigid is the motion about the origin.
    let a = s.solve_rigid(u, w).unwrap();
    let b = s.solve_rigid_about(add(u, cross(w, scale(-1.0, ZERO))), w, ZERO).unwrap();
    assert_eq!(a.force_density(), b.force_density());
}

#[test]
fn mirror_helix_gives_mirrored_force_density() {
    // P -> -P is the reflection y -> -y; rotation omega z maps to -omega z (pseudo-vector),
    // translation along z to itself. K' = M K in lab components; (K1, -K2, K3) in the frame.
    for c in [Collocation::Point, Collocation::Averaged { points: 4 }] {
        let right = Helix::with_turns(0.22e-6, 2.4e-6, 4.0, 0.01e-6).unwrap();
        let left = Helix::with_turns(0.22e-6, -2.4e-6, 4.0, 0.01e-6).unwrap();
        let sr = solver(helix_shape(right), 0.01e-6, Some(150), c);
        let sl = solver(helix_shape(left), 0.01e-6, Some(150), c);
        let (u, w) = ([0.4e-6, 0.7e-6, 1e-6], [2.0, 3.0, 50.0]);
        let kr = sr.solve_rigid(u, w).unwrap();
        let kl = sl.solve_rigid([u[0], -u[1], u[2]], [-w[0], w[1], -w[2]]).unwrap();
        let scale_k = kr.force_density().iter().map(|k| norm(*k)).fold(0.0, f64::max);
        for (a, b) in kr.force_density().iter().zip(kl.force_density()) {
            assert!(norm(sub([a[0], -a[1], a[2]], *b)) < 1e-12 * scale_k);
        }
        for (a, b) in kr.frame_components().iter().zip(kl.frame_components()) {
            assert!(norm(sub([a[0], -a[1], a[2]], b)) < 1e-12 * scale_k);
        }
    }
}

#[test]
fn figure_5_open_coil_rotation_against_rft() {
    // Rotation at omega z: RFT has K1 = 0, K2 = 2 zeta_par omega R cos a, K3 = -zeta_par omega R
    // sin a (A25-A27). SBT's K1 stays small in the interior; K2 and K3 differ from RFT
    // (measured ratios in docs/sbt.md).
    let h = open_coil();
    let a = h.filament_radius();
    let s = solver(helix_shape(h), a, None, Collocation::Point);
    let w = 2.0 * PI * 100.0;
    let sol = s.solve_rigid(ZERO, [0.0, 0.0, w]).unwrap();
    let lambda = 2.0 * PI * h.radius() / h.pitch_angle().sin().abs();
    let zeta_par = 2.0 * PI * ETA / (lambda / a).ln();
    let kc = sol.frame_components();
    for (seg, k) in s.problem().centreline().segments().iter().zip(&kc) {
        let x = seg.s_mid / h.length();
        if !(0.25..=0.75).contains(&x) {
            continue;
        }
        let kr = seg.frame().to_frame(rft(seg.tangent, cross([0.0, 0.0, w], seg.mid), zeta_par));
        let kmag = norm(kr);
        assert!(kr[0].abs() < 1e-12 * kmag);
        assert!(k[0].abs() < 0.1 * kmag, "K1 {} vs |K_rft| {kmag}", k[0]);
        assert!((k[1] / kr[1] - 1.0).abs() < 0.3, "K2 {} rft {}", k[1], kr[1]);
        assert!(k[2] / kr[2] > 1.3, "K3 {} rft {}", k[2], kr[2]);
    }
}

#[test]
fn figure_6_close_coil_axial_flow_is_screened() {
    // Fluid at +v z past the fixed filament (filament moves at -v z). RFT: K = zeta_par v
    // (0, 2 sin a, cos a). SBT's force along the flow, K.z, is a small fraction of RFT's.
    let h = close_coil();
    let a = h.filament_radius();
    let s = solver(helix_shape(h), a, None, Collocation::Point);
    let v = 1e-6;
    let sol = s.solve_rigid([0.0, 0.0, -v], ZERO).unwrap();
    let (sa, ca) = h.pitch_angle().sin_cos();
    let lambda = 2.0 * PI * h.radius() / sa.abs();
    let zeta_par = 2.0 * PI * ETA / (lambda / a).ln();
    let rft_b = zeta_par * v * 2.0 * sa;
    let rft_z = zeta_par * v * (2.0 * sa * sa + ca * ca);
    for (seg, (k, kc)) in
        s.problem().centreline().segments().iter().zip(sol.force_density().iter().zip(sol.frame_components()))
    {
        let x = seg.s_mid / h.length();
        if !(0.25..=0.75).contains(&x) {
            continue;
        }
        assert!(k[2] > 0.0 && k[2] < 0.3 * rft_z, "K.z {} rft {rft_z}", k[2]);
        assert!(kc[1] > 0.0 && kc[1] < 0.3 * rft_b);
    }
    // Total axial force: SBT well below RFT's zeta_par v L (2 sin^2 a + cos^2 a).
    let f = sol.total_force()[2];
    assert!(f > 0.0 && f < 0.3 * rft_z * h.length());
}

#[test]
fn condition_number_jumps_below_the_stability_limit() {
    // Rod L/a = 100: h = 4 a well conditioned; h = 2 a (just above the zero of the axial
    // zig-zag symbol at h = 1.99 a, tools/sbt_zigzag_symbol.py) ill-conditioned.
    let cond = |n: usize| {
        let q = assemble_matrix(
            &Centreline::straight(100.0, n),
            1.0,
            1.0,
            Collocation::Point,
            &FreeSpace::default(),
        );
        let s = q.singular_values().unwrap();
        s[0] / s[s.len() - 1]
    };
    let (good, limit, bad) = (cond(25), cond(40), cond(50));
    assert!(good < 20.0, "{good}");
    assert!(limit < 100.0, "{limit}");
    assert!(bad > 1000.0, "{bad}");
    // The cheap estimate agrees with the SVD value within a small factor.
    let p = SbtProblem::builder(Shape::Straight { length: 100.0 }, 1.0, 1.0).segments(40).build().unwrap();
    let est = SbtSolver::new(&p).unwrap().condition_estimate().unwrap();
    assert!(est > 0.5 * limit && est < 5.0 * limit, "{est} vs {limit}");
}

#[test]
fn segment_counts_outside_the_stable_range_are_refused() {
    let shape = Shape::Straight { length: 100.0 };
    let range = stable_segment_range(&shape, 1.0).unwrap();
    assert_eq!(*range.end(), 40);
    let err = SbtProblem::builder(shape.clone(), 1.0, 1.0).segments(50).build().unwrap_err();
    match &err {
        SbtError::SegmentsOutOfRange { n, min, max, reason } => {
            assert_eq!((*n, *min, *max), (50, 1, 40));
            assert!(reason.contains("stability limit"));
        }
        e => panic!("{e:?}"),
    }
    assert!(err.to_string().contains("1..=40"));
    // Too coarse for the curvature: h kappa > 0.5.
    let h = open_coil();
    let r = stable_segment_range(&helix_shape(h), h.filament_radius()).unwrap();
    assert!(*r.start() >= (h.length() * h.curvature() / 0.5) as usize);
    assert!(matches!(
        SbtProblem::builder(helix_shape(h), h.filament_radius(), ETA).segments(*r.start() - 1).build(),
        Err(SbtError::SegmentsOutOfRange { .. })
    ));
    // Automatic choice is inside the range, near h = 4 a.
    let n = auto_segments(&helix_shape(h), h.filament_radius()).unwrap();
    assert!(r.contains(&n));
    assert_relative_eq!(h.length() / n as f64 / h.filament_radius(), H_AUTO_OVER_A, max_relative = 0.01);
    // A filament too thick for its curvature has no valid N (13 needed for h kappa <= 0.5, at
    // most 5 allowed by h >= 2.5 a).
    let ring = Shape::Ring { radius: 1.0, discretisation: CurveDiscretisation::Tangent };
    assert!(matches!(stable_segment_range(&ring, 0.45), Err(SbtError::NoStableSegmentCount { .. })));
    // Prebuilt centrelines are checked too.
    assert!(matches!(
        SbtProblem::builder_from_centreline(Centreline::straight(10.0, 10), 1.0, 1.0).build(),
        Err(SbtError::SegmentsOutOfRange { .. })
    ));
}

#[test]
fn invalid_input_is_rejected() {
    let shape = Shape::Straight { length: 100.0 };
    assert!(matches!(
        SbtProblem::builder(shape.clone(), -1.0, 1.0).build(),
        Err(SbtError::Invalid(crate::InvalidParameter { name: "filament_radius", .. }))
    ));
    assert!(matches!(
        SbtProblem::builder(shape.clone(), 1.0, f64::NAN).build(),
        Err(SbtError::Invalid(crate::InvalidParameter { name: "viscosity", .. }))
    ));
    assert!(matches!(
        SbtProblem::builder(shape.clone(), 1.0, 1.0).collocation(Collocation::Averaged { points: 1 }).build(),
        Err(SbtError::BadCollocation { points: 1 })
    ));
    assert!(matches!(
        SbtProblem::builder(Shape::Straight { length: 0.0 }, 1.0, 1.0).build(),
        Err(SbtError::Geometry(crate::GeometryError::Invalid(crate::InvalidParameter {
            name: "length",
            ..
        })))
    ));
    assert!(matches!(
        SbtProblem::builder(
            Shape::Ring { radius: 1.0, discretisation: CurveDiscretisation::Tangent },
            1.5,
            1.0
        )
        .build(),
        Err(SbtError::TooThick { .. })
    ));
    let s = SbtSolver::new(&SbtProblem::builder(shape, 1.0, 1.0).segments(20).build().unwrap()).unwrap();
    assert!(matches!(
        s.solve_velocities(&[ZERO; 3]),
        Err(SbtError::VelocityCount { given: 3, expected: 20 })
    ));
    let mut v = vec![ZERO; 20];
    v[4][1] = f64::INFINITY;
    assert!(matches!(s.solve_velocities(&v), Err(SbtError::NonFinite { .. })));
    assert!(matches!(s.solve_rigid([f64::NAN, 0.0, 0.0], ZERO), Err(SbtError::NonFinite { .. })));
}

#[test]
fn ring_translating_along_its_axis_is_uniform() {
    let shape = Shape::Ring { radius: 1.0, discretisation: CurveDiscretisation::Tangent };
    let s = solver(shape, 0.01, Some(200), Collocation::Averaged { points: 4 });
    let sol = s.solve_rigid(EZ, ZERO).unwrap();
    let k0 = sol.force_density()[0];
    for k in sol.force_density() {
        assert!(norm(sub(*k, k0)) < 1e-10 * norm(k0));
    }
    assert!(k0[2] < 0.0);
    assert!(norm(sol.total_torque(ZERO)) < 1e-10 * norm(sol.total_force()));
    // Local slender-body estimate, as for the rod with Int ds/|y| = 2 ln(8 R/a) around the ring:
    // drag per length 4 pi eta / (ln(8 R/a) + 1/2) for motion along the axis, within O(1/ln^2).
    let lead = 4.0 * PI * ETA / ((8.0f64 / 0.01).ln() + 0.5);
    assert_relative_eq!(-k0[2], lead, max_relative = 0.05);
}

#[test]
fn collinear_polyline_equals_straight_rod() {
    let pts = [[0.0, 0.0, 0.0], [0.0, 0.0, 40.0], [0.0, 0.0, 100.0]];
    let poly =
        solver(Shape::Polyline { points: pts.to_vec(), closed: false }, 1.0, Some(25), Collocation::Point);
    let rod = solver(Shape::Straight { length: 100.0 }, 1.0, Some(25), Collocation::Point);
    let a = poly.solve_rigid([1.0, 0.5, 2.0], ZERO).unwrap();
    let b = rod.solve_rigid([1.0, 0.5, 2.0], ZERO).unwrap();
    for (x, y) in a.force_density().iter().zip(b.force_density()) {
        assert!(norm(sub(*x, *y)) < 1e-10 * norm(*y));
    }
}

#[test]
fn surface_velocity_option_changes_rotation_by_order_a_over_r() {
    // Point collocation: prescribing U + Omega x x_alpha instead of U + Omega x r(s_alpha)
    // changes the rotational resistance by ~ a/R; with averaged collocation nothing changes.
    let h = open_coil();
    let a = h.filament_radius();
    let torque = |c, vp| {
        let p = SbtProblem::builder(helix_shape(h), a, ETA)
            .segments(200)
            .collocation(c)
            .velocity_point(vp)
            .build()
            .unwrap();
        SbtSolver::new(&p).unwrap().solve_rigid(ZERO, EZ).unwrap().total_torque(ZERO)[2]
    };
    let p0 = torque(Collocation::Point, VelocityPoint::Centreline);
    let p1 = torque(Collocation::Point, VelocityPoint::Surface);
    let rel = (p1 / p0 - 1.0).abs();
    let a_over_r = a / h.radius();
    assert!(rel > 0.3 * a_over_r && rel < 3.0 * a_over_r, "{rel}");
    let c = Collocation::Averaged { points: 4 };
    let a0 = torque(c, VelocityPoint::Centreline);
    let a1 = torque(c, VelocityPoint::Surface);
    assert_relative_eq!(a0, a1, max_relative = 1e-12);
}
