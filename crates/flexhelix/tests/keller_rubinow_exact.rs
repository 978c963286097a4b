//! Keller–Rubinow against exact Stokes solutions: the prolate spheroid (Chwang & Wu 1975), the
//! slender torus (Johnson & Wu 1979; Mitchell 2021's accurate axial drag) and the spinning rod.

use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::keller_rubinow::*;
use std::f64::consts::PI;

const MU: f64 = 1e-3;

/// Chwang & Wu (1975) prolate spheroid, semi-axes c (along z) > b, e = sqrt(1 - b^2/c^2),
/// L_e = ln((1 + e)/(1 - e)): drag along and across the axis and torque about a minor axis.
/// Checked against the sphere (e -> 0: 6 pi mu c U, 8 pi mu c^3 Omega) and the slender limit
/// (4 pi mu L U/(2 ln(L/b) - 1), 8 pi mu L U/(2 ln(L/b) + 1), 8 pi mu L^3 Omega/(12 (2 ln(L/b) - 1))).
fn chwang_wu(c: f64, b: f64) -> (f64, f64, f64) {
    let e = (1.0 - (b / c).powi(2)).sqrt();
    let le = ((1.0 + e) / (1.0 - e)).ln();
    let along = 6.0 * PI * MU * c * (8.0 / 3.0) * e.powi(3) / (-2.0 * e + (1.0 + e * e) * le);
    let across = 6.0 * PI * MU * c * (16.0 / 3.0) * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * le);
    let rot =
        8.0 * PI * MU * c.powi(3) * (4.0 / 3.0) * e.powi(3) * (2.0 - e * e) / ((1.0 + e * e) * le - 2.0 * e);
    (along, across, rot)
}

#[test]
fn chwang_wu_formulas_have_the_right_limits() {
    let (a, b, r) = chwang_wu(1.0, 0.9999);
    assert!((a / (6.0 * PI * MU) - 1.0).abs() < 1e-3 && (b / (6.0 * PI * MU) - 1.0).abs() < 1e-3);
    assert!((r / (8.0 * PI * MU) - 1.0).abs() < 1e-3);
    let (l, bb) = (2.0, 1e-4);
    let (a, b, r) = chwang_wu(1.0, bb);
    let lg = (l / bb).ln();
    assert!((a / (4.0 * PI * MU * l / (2.0 * lg - 1.0)) - 1.0).abs() < 1e-6);
    assert!((b / (8.0 * PI * MU * l / (2.0 * lg + 1.0)) - 1.0).abs() < 1e-6);
    assert!((r / (8.0 * PI * MU * l.powi(3) / (12.0 * (2.0 * lg - 1.0))) - 1.0).abs() < 1e-6);
}

/// Relative errors (along, across, rotation) of the spheroid resistance for slenderness a/L.
fn spheroid_errors(eps: f64) -> [f64; 3] {
    let l = 1.0;
    let p =
        KrProblem::builder(Shape::Straight { length: l }, eps * l, MU).ends(Ends::Spheroid).build().unwrap();
    let r = KrSolver::new(&p).unwrap().resistance_matrix([0.0, 0.0, 0.5]).unwrap();
    let (along, across, rot) = chwang_wu(0.5 * l, eps * l);
    [r[2][2] / along - 1.0, r[0][0] / across - 1.0, r[3][3] / rot - 1.0]
}

#[test]
fn prolate_spheroid_matches_chwang_wu_with_error_of_order_eps_squared_log() {
    // Measured (relative error; along, across, rotation about a minor axis):
    // eps = 0.1: 3.6e-2, 3.3e-3, -3.8e-3; 0.01: 3.8e-4, 2.0e-5, -2.4e-5; 0.001: 3.8e-6, 1.4e-7, -1.6e-7.
    let epss = [0.1, 0.03, 0.01, 0.003, 0.001];
    let errs: Vec<[f64; 3]> = epss.iter().map(|&e| spheroid_errors(e)).collect();
    for (k, (eps, err)) in epss.iter().zip(&errs).enumerate() {
        let scale = eps * eps * (1.0 / eps).ln();
        for (m, e) in err.iter().enumerate() {
            // |error| <= 2 eps^2 ln(1/eps) (measured: 1.7 along, 0.15 across, 0.2 rotation at most).
            assert!(e.abs() < 2.0 * scale, "eps {eps} motion {m}: {e:e} vs {scale:e}");
            if k > 0 {
                let (prev, ratio) = (errs[k - 1][m].abs(), (epss[k - 1] / eps).powi(2));
                // Falls at least like eps^2 / ln(1/eps)... and at most like eps^2 ln(1/eps)^2.
                assert!(
                    prev / e.abs() > 0.3 * ratio && prev / e.abs() < 3.0 * ratio,
                    "eps {eps} motion {m}: {prev:e} -> {e:e}"
                );
            }
        }
    }
    // The leading constant: along-axis error / eps^2 settles near 3.8.
    let c = errs[4][0] / (epss[4] * epss[4]);
    assert!((3.5..4.1).contains(&c), "{c}");
}

/// KR on a ring of radius R (s = R theta), l = ln(8R/a): uniform modes solved by hand.
/// Broadside (along the axis): 8 pi mu U = (2 l + 1) f, F = 8 pi^2 mu R U/(l + 1/2).
/// Rotation about the axis (tangential, no spin): 8 pi mu Omega R = (4 l - 2 - 6) f,
/// T = 4 pi^2 mu R^3 Omega/(l - 2). Rotation about a diameter (f ~ sin theta z): nonlocal part
/// -4 f, 8 pi mu Omega R = (2 l + 1 - 4) f, T = 4 pi^2 mu R^3 Omega/(l - 3/2) + rotlet
/// 4 pi^2 mu a^2 R. Edgewise: Johnson & Wu (1979, p. 272),
/// F = 2 pi^2 mu R U (3 l - 17/2)/((l - 1/2)(l - 2) - 2).
fn torus_exact(r: f64, a: f64) -> [f64; 4] {
    let l = (8.0 * r / a).ln();
    [
        8.0 * PI * PI * MU * r / (l + 0.5),
        2.0 * PI * PI * MU * r * (3.0 * l - 8.5) / ((l - 0.5) * (l - 2.0) - 2.0),
        4.0 * PI * PI * MU * r.powi(3) / (l - 2.0),
        4.0 * PI * PI * MU * r.powi(3) / (l - 1.5) + 4.0 * PI * PI * MU * a * a * r,
    ]
}

#[test]
fn slender_torus_matches_johnson_wu() {
    for (r, a) in [(1.0, 1e-2), (3.7, 1e-2), (1.0, 1e-3)] {
        let shape = Shape::Ring { radius: r, discretisation: CurveDiscretisation::Tangent };
        let p = KrProblem::builder(shape, a, MU).build().unwrap();
        let s = KrSolver::new(&p).unwrap();
        assert_eq!(s.method(), KrMethod::Structured);
        let m = s.resistance_matrix([0.0; 3]).unwrap();
        let exact = torus_exact(r, a);
        // broadside R_zz, edgewise R_xx = R_yy, rotation about z, about x.
        let got = [m[2][2], m[0][0], m[5][5], m[3][3]];
        for (k, (g, e)) in got.iter().zip(&exact).enumerate() {
            assert!((g / e - 1.0).abs() < 1e-11, "R {r} a {a} mode {k}: {g:e} vs {e:e}");
        }
        assert!((m[1][1] / m[0][0] - 1.0).abs() < 1e-12);
        // Couplings vanish by symmetry.
        for i in 0..6 {
            for j in 0..6 {
                if i != j {
                    assert!(m[i][j].abs() < 1e-10 * m[0][0].max(m[3][3]), "{i} {j}: {}", m[i][j]);
                }
            }
        }
    }
}

#[test]
fn slender_torus_axial_drag_against_mitchells_exact_values() {
    // Mitchell (2021, Table 2, quoted by Barnett's SBT tests): drag of a torus translating
    // along its axis over that of the sphere of radius R + a, for a/R = 1e-1..1e-5.
    let exact =
        [0.7843079118776118, 0.5773112010340116, 0.4410799504734741, 0.3552543625215476, 0.297235256253655];
    let r = 1.0;
    let mut prev = f64::INFINITY;
    for (k, ratio) in exact.iter().enumerate() {
        let a = 10f64.powi(-(k as i32) - 1);
        let shape = Shape::Ring { radius: r, discretisation: CurveDiscretisation::Tangent };
        let p = KrProblem::builder(shape, a, MU).build().unwrap();
        let m = KrSolver::new(&p).unwrap().resistance_matrix([0.0; 3]).unwrap();
        let f_exact = ratio * 6.0 * PI * MU * (r + a);
        let err = (m[2][2] / f_exact - 1.0).abs();
        let eps = a / r;
        // Measured: 4.6e-3, 1.1e-4, 1.6e-6, 2.1e-8, 2.6e-10 (~ 0.2 eps^2 ln(1/eps)).
        assert!(err < 0.5 * eps * eps * (1.0 / eps).ln(), "a/R {eps}: {err:e}");
        assert!(err < prev);
        prev = err;
    }
}

#[test]
fn spinning_rod_has_the_rotlet_torque() {
    // T = Int 4 pi mu a(s)^2 omega ds = 4 pi mu a^2 omega (L - 2 l/3) for caps of length l:
    // 4 pi mu a^2 omega L up to the end correction 2 l/(3 L).
    for (l_over_a, cap_over_a) in [(1e3, 5.0), (1e4, 5.0), (1e3, 20.0)] {
        let a = 1e-8;
        let l = l_over_a * a;
        let cap = cap_over_a * a;
        let p = KrProblem::builder(Shape::Straight { length: l }, a, MU)
            .ends(Ends::Cap { length: cap })
            .build()
            .unwrap();
        let s = KrSolver::new(&p).unwrap();
        let omega = 2.0 * PI;
        let sol = s.solve_rigid([0.0; 3], [0.0, 0.0, omega], [0.0; 3]).unwrap();
        let t = sol.total_torque([0.0; 3]);
        let expect = -4.0 * PI * MU * a * a * omega * (l - 2.0 * cap / 3.0);
        assert!((t[2] / expect - 1.0).abs() < 1e-10, "{t:?} vs {expect:e}");
        let plain = -4.0 * PI * MU * a * a * omega * l;
        assert!(((t[2] / plain - 1.0) + 2.0 * cap / (3.0 * l)).abs() < 1e-10);
        // Spin about the axis drives no translation of a straight rod.
        assert!(sol.force_density().iter().all(|k| k.iter().all(|c| c.abs() < 1e-30)));
        // The rotlet torque density is -4 pi mu a(s)^2 omega t.
        let n = sol.torque_density_at(0.5 * l);
        assert!((n[2] / (-4.0 * PI * MU * a * a * omega) - 1.0).abs() < 1e-12);
        // Spheroid: Int 4 a^2 s (L - s)/L^2 ds = 2 a^2 L/3.
        let p =
            KrProblem::builder(Shape::Straight { length: l }, a, MU).ends(Ends::Spheroid).build().unwrap();
        let t = KrSolver::new(&p)
            .unwrap()
            .solve_rigid([0.0; 3], [0.0, 0.0, omega], [0.0; 3])
            .unwrap()
            .total_torque([0.0; 3]);
        assert!((t[2] / (-4.0 * PI * MU * a * a * omega * 2.0 * l / 3.0) - 1.0).abs() < 1e-12);
    }
}
