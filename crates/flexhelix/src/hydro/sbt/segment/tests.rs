use super::*;
use crate::numerics::vec3::{add, cross, mat_vec, normalize};
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------
// Double-double arithmetic (about 106 bits) for the oracle.
// ---------------------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq)]
struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd { hi: p, lo: a.mul_add(b, -p) }
}

impl Dd {
    const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    fn new(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let q = self.hi.sqrt();
        let p = two_prod(q, q);
        let r = ((self.hi - p.hi) - p.lo + self.lo) / (2.0 * q);
        quick_two_sum(q, r)
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let s = two_sum(self.hi, b.hi);
        let t = two_sum(self.lo, b.lo);
        let u = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(u.hi, u.lo + t.lo)
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = two_prod(self.hi, b.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * b.lo + self.lo * b.hi))
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::new(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::new(q2);
        let q3 = r.hi / b.hi;
        quick_two_sum(q1, q2) + Dd::new(q3)
    }
}

#[test]
fn double_double_arithmetic_is_twice_f64() {
    // (1 + 2^-60)^2 = 1 + 2^-59 + 2^-120: the 2^-59 survives only in double-double.
    let a = Dd::new(1.0) + Dd::new(2f64.powi(-60));
    let sq = a * a;
    assert_eq!(sq.hi, 1.0);
    assert_eq!(sq.lo, 2f64.powi(-59));
    // sqrt(2)^2 = 2 and 1/3 * 3 = 1 to ~1e-32.
    let s2 = Dd::new(2.0).sqrt();
    assert!((s2 * s2 - Dd::new(2.0)).to_f64().abs() < 1e-31);
    let third = Dd::new(1.0) / Dd::new(3.0);
    assert!((third * Dd::new(3.0) - Dd::new(1.0)).to_f64().abs() < 1e-31);
    assert!((third.hi - 1.0 / 3.0).abs() == 0.0 && third.lo != 0.0);
}

// ---------------------------------------------------------------------------------
// Gauss-Legendre rule in double-double (nodes by Newton on the Legendre recurrence).
// ---------------------------------------------------------------------------------

const GL_N: usize = 20;

fn legendre_dd(x: Dd) -> (Dd, Dd) {
    let (mut p0, mut p1) = (Dd::new(1.0), x);
    for k in 1..GL_N {
        let kf = k as f64;
        let p2 = (Dd::new(2.0 * kf + 1.0) * x * p1 - Dd::new(kf) * p0) / Dd::new(kf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let dp = Dd::new(GL_N as f64) * (x * p1 - p0) / (x * x - Dd::new(1.0));
    (p1, dp)
}

/// Positive nodes and weights of the 20-point Gauss-Legendre rule on [-1, 1].
fn gauss_legendre() -> &'static [(Dd, Dd)] {
    static RULE: OnceLock<Vec<(Dd, Dd)>> = OnceLock::new();
    RULE.get_or_init(|| {
        (1..=GL_N / 2)
            .map(|i| {
                let guess = (std::f64::consts::PI * (i as f64 - 0.25) / (GL_N as f64 + 0.5)).cos();
                let mut x = Dd::new(guess);
                for _ in 0..8 {
                    let (p, dp) = legendre_dd(x);
                    x = x - p / dp;
                }
                let (_, dp) = legendre_dd(x);
                let w = Dd::new(2.0) / ((Dd::new(1.0) - x * x) * dp * dp);
                (x, w)
            })
            .collect()
    })
}

#[test]
fn gauss_legendre_rule_is_exact_to_degree_39() {
    for deg in [0usize, 2, 10, 20, 38] {
        let mut sum = Dd::ZERO;
        for &(x, w) in gauss_legendre() {
            let mut p = Dd::new(1.0);
            for _ in 0..deg {
                p = p * x;
            }
            sum = sum + Dd::new(2.0) * w * p;
        }
        let exact = Dd::new(2.0) / Dd::new(deg as f64 + 1.0);
        let err = ((sum - exact) / exact).to_f64().abs();
        assert!(err < 1e-30, "degree {deg}: relative error {err:e}");
    }
}

// ---------------------------------------------------------------------------------
// The oracle: adaptive Gauss-Legendre in double-double of S and D from the definition.
// ---------------------------------------------------------------------------------

/// Unique components (0,0),(0,1),(0,2),(1,1),(1,2),(2,2) of S then of D.
type Comps = [Dd; 12];
const PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

struct Line {
    /// x - p0, x - p1 and p1 - p0, exact in double-double.
    d0: [Dd; 3],
    d1: [Dd; 3],
    dp: [Dd; 3],
    l: Dd,
}

/// `l [S(y), D(y)]` at `y = x - p0 - tau (p1 - p0) = x - p1 + (1 - tau)(p1 - p0)`,
/// straight from the definitions. `(tau, 1 - tau)` are both passed so that y is formed
/// from the nearer endpoint without cancellation.
fn integrand(line: &Line, tau: Dd, one_minus_tau: Dd) -> Comps {
    let y = if tau.hi <= 0.5 {
        [0, 1, 2].map(|i| line.d0[i] - tau * line.dp[i])
    } else {
        [0, 1, 2].map(|i| line.d1[i] + one_minus_tau * line.dp[i])
    };
    let r = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
    let ir = Dd::new(1.0) / r;
    let ir2 = ir * ir;
    let ir3 = ir * ir2;
    let ir5 = ir3 * ir2;
    let mut out = [Dd::ZERO; 12];
    for (k, &(i, j)) in PAIRS.iter().enumerate() {
        let yy = y[i] * y[j];
        let (s, d) = if i == j {
            (ir + yy * ir3, ir3 - Dd::new(3.0) * yy * ir5)
        } else {
            (yy * ir3, -(Dd::new(3.0) * yy * ir5))
        };
        out[k] = line.l * s;
        out[k + 6] = line.l * d;
    }
    out
}

fn gl_interval(line: &Line, a: f64, b: f64) -> Comps {
    let half_dd = Dd::new(0.5);
    let mid = (Dd::new(a) + Dd::new(b)) * half_dd;
    let one_minus_mid = (two_sum(1.0, -a) + two_sum(1.0, -b)) * half_dd;
    let half = (Dd::new(b) - Dd::new(a)) * half_dd;
    let mut sum = [Dd::ZERO; 12];
    for &(x, w) in gauss_legendre() {
        let hx = half * x;
        let fp = integrand(line, mid + hx, one_minus_mid - hx);
        let fm = integrand(line, mid - hx, one_minus_mid + hx);
        for k in 0..12 {
            sum[k] = sum[k] + w * (fp[k] + fm[k]);
        }
    }
    sum.map(|v| v * half)
}

struct Piece {
    a: f64,
    b: f64,
    left: Comps,
    right: Comps,
    /// |G(whole) - G(left) - G(right)| per component.
    diff: [f64; 12],
}

fn piece(line: &Line, a: f64, b: f64, whole: Comps) -> Piece {
    let m = 0.5 * (a + b);
    let left = gl_interval(line, a, m);
    let right = gl_interval(line, m, b);
    let mut diff = [0.0; 12];
    for k in 0..12 {
        diff[k] = (whole[k] - left[k] - right[k]).to_f64().abs();
    }
    Piece { a, b, left, right, diff }
}

fn comps_to_mats(c: &Comps) -> (Mat3, Mat3) {
    let mut s = [[0.0; 3]; 3];
    let mut d = [[0.0; 3]; 3];
    for (k, &(i, j)) in PAIRS.iter().enumerate() {
        s[i][j] = c[k].to_f64();
        s[j][i] = s[i][j];
        d[i][j] = c[k + 6].to_f64();
        d[j][i] = d[i][j];
    }
    (s, d)
}

struct OracleResult {
    stokeslet: Mat3,
    doublet: Mat3,
    /// The same in double-double.
    comps: Comps,
    /// Estimated error relative to the Frobenius norms (max of S and D).
    rel_err: f64,
}

/// `Int_0^1 l [S, D](x - p0 - tau (p1 - p0)) dtau` to ~1e-24 relative (Frobenius).
/// Breakpoints at the foot of the perpendicular (clamped to the segment) and geometric
/// grading toward it on the scale of the distance from x to the segment.
fn oracle(x: Vec3, p0: Vec3, p1: Vec3) -> OracleResult {
    const TOL: f64 = 1e-24;
    let d0 = [0, 1, 2].map(|i| two_sum(x[i], -p0[i]));
    let d1 = [0, 1, 2].map(|i| two_sum(x[i], -p1[i]));
    let dp = [0, 1, 2].map(|i| two_sum(p1[i], -p0[i]));
    let l = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]).sqrt();
    let line = Line { d0, d1, dp, l };

    let dpf = sub(p1, p0);
    let lf = norm(dpf);
    let foot = (dot(sub(x, p0), dpf) / (lf * lf)).clamp(0.0, 1.0);
    let dist = norm(sub(x, axpy(p0, foot, dpf))) / lf;
    assert!(dist > 0.0, "oracle: point on the segment");
    let mut cuts = vec![0.0, 1.0, foot];
    let mut h = dist;
    while h < 1.0 {
        cuts.push(foot - h);
        cuts.push(foot + h);
        h *= 2.0;
    }
    cuts.retain(|&c| (0.0..=1.0).contains(&c));
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();

    let mut pieces: Vec<Piece> = cuts
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| piece(&line, w[0], w[1], gl_interval(&line, w[0], w[1])))
        .collect();
    let total = |pieces: &[Piece]| {
        let mut sum = [Dd::ZERO; 12];
        for p in pieces {
            for k in 0..12 {
                sum[k] = sum[k] + p.left[k] + p.right[k];
            }
        }
        sum
    };
    let (s0, d0m) = comps_to_mats(&total(&pieces));
    let (scale_s, scale_d) = (fro(&s0), fro(&d0m));
    let err_of = |p: &Piece| {
        let es = p.diff[..6].iter().fold(0.0f64, |m, &v| m.max(v)) / scale_s;
        let ed = p.diff[6..].iter().fold(0.0f64, |m, &v| m.max(v)) / scale_d;
        es.max(ed)
    };
    loop {
        let errs: Vec<f64> = pieces.iter().map(err_of).collect();
        let sum_err: f64 = errs.iter().sum();
        if sum_err <= TOL {
            let comps = total(&pieces);
            let (stokeslet, doublet) = comps_to_mats(&comps);
            return OracleResult { stokeslet, doublet, comps, rel_err: sum_err };
        }
        assert!(pieces.len() < 20_000, "oracle did not converge {x:?} {p0:?} {p1:?} {sum_err:e}");
        let worst = (0..errs.len()).max_by(|&i, &j| errs[i].total_cmp(&errs[j])).unwrap_or(0);
        let p = pieces.swap_remove(worst);
        let m = 0.5 * (p.a + p.b);
        assert!(m > p.a && m < p.b, "oracle: interval cannot be split");
        pieces.push(piece(&line, p.a, m, p.left));
        pieces.push(piece(&line, m, p.b, p.right));
    }
}

// ---------------------------------------------------------------------------------
// Helpers.
// ---------------------------------------------------------------------------------

fn fro(m: &Mat3) -> f64 {
    m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt()
}

fn mat_sub(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][j] - b[i][j];
        }
    }
    c
}

fn rel_fro(got: &Mat3, want: &Mat3) -> f64 {
    fro(&mat_sub(got, want)) / fro(want)
}

/// Max relative error over the entries at least 10% of the largest one.
fn rel_dominant(got: &Mat3, want: &Mat3) -> f64 {
    let big = want.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            if want[i][j].abs() >= 0.1 * big {
                worst = worst.max((got[i][j] - want[i][j]).abs() / want[i][j].abs());
            }
        }
    }
    worst
}

/// Splitmix64: reproducible test inputs.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (self.range(lo.ln(), hi.ln())).exp()
    }
    fn unit(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, 2.0 * std::f64::consts::PI);
        let s = (1.0 - z * z).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    }
    fn cube(&mut self, h: f64) -> Vec3 {
        [self.range(-h, h), self.range(-h, h), self.range(-h, h)]
    }
    /// Uniform random rotation (from a random unit quaternion).
    fn rotation(&mut self) -> Mat3 {
        let q = loop {
            let q =
                [self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0)];
            let n2: f64 = q.iter().map(|v| v * v).sum();
            if n2 > 0.01 && n2 <= 1.0 {
                break q.map(|v| v / n2.sqrt());
            }
        };
        let [w, x, y, z] = q;
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ]
    }
}

/// `R M R^T`.
fn rotate_mat(rot: &Mat3, m: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let mut acc = 0.0;
            for k in 0..3 {
                for n in 0..3 {
                    acc += rot[i][k] * m[k][n] * rot[j][n];
                }
            }
            out[i][j] = acc;
        }
    }
    out
}

/// A unit vector perpendicular to `e`.
fn perpendicular(e: Vec3, hint: Vec3) -> Vec3 {
    let c = cross(e, hint);
    if norm(c) > 1e-3 { normalize(c) } else { normalize(cross(e, [hint[1], hint[2], hint[0]])) }
}

/// Max (Frobenius, dominant-entry) relative errors of S and D against the oracle.
#[derive(Debug, Default, Clone, Copy)]
struct Errors {
    fro_s: f64,
    fro_d: f64,
    dom_s: f64,
    dom_d: f64,
    cases: usize,
}

impl Errors {
    fn record(&mut self, x: Vec3, p0: Vec3, p1: Vec3) {
        let got = segment_integrals(x, p0, p1);
        let want = oracle(x, p0, p1);
        assert!(want.rel_err < 1e-22, "oracle error {:e}", want.rel_err);
        self.fro_s = self.fro_s.max(rel_fro(&got.stokeslet, &want.stokeslet));
        self.fro_d = self.fro_d.max(rel_fro(&got.doublet, &want.doublet));
        self.dom_s = self.dom_s.max(rel_dominant(&got.stokeslet, &want.stokeslet));
        self.dom_d = self.dom_d.max(rel_dominant(&got.doublet, &want.doublet));
        self.cases += 1;
    }
    fn assert_below(&self, family: &str, tol: f64) {
        let worst = self.fro_s.max(self.fro_d).max(self.dom_s).max(self.dom_d);
        assert!(worst <= tol, "{family}: {self:?} exceeds {tol:e}");
    }
}

/// S and D at the point rho from the midpoint: exact values in the frame (n, b, e).
fn midpoint_exact(l: f64, rho: f64) -> (Vec3, Vec3) {
    let j1 = 2.0 * (l / (2.0 * rho)).asinh();
    let re = (rho * rho + 0.25 * l * l).sqrt();
    let j3 = l / (rho * rho * re);
    let d_ee = l / (re * re * re);
    ([j1 + l / re, j1, 2.0 * j1 - l / re], [-(j3 + d_ee), j3, d_ee])
}

fn diag(v: Vec3) -> Mat3 {
    [[v[0], 0.0, 0.0], [0.0, v[1], 0.0], [0.0, 0.0, v[2]]]
}

const L_OVER_A: [f64; 9] = [1e-2, 0.1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e6];

// ---------------------------------------------------------------------------------
// Oracle self-checks.
// ---------------------------------------------------------------------------------

/// Max |oracle - exact| over the doublet components, relative to `scale`, in double-double.
fn dd_doublet_error(o: &OracleResult, exact: [Dd; 6], scale: f64) -> f64 {
    (0..6).map(|k| (o.comps[k + 6] - exact[k]).to_f64().abs() / scale).fold(0.0, f64::max)
}

/// The doublet integrals are algebraic, so the oracle can be checked beyond f64.
#[test]
fn oracle_reaches_double_double_accuracy_on_algebraic_integrals() {
    let one = Dd::new(1.0);
    for &ratio in &L_OVER_A {
        for a in [1e-8, 1.0] {
            let l = ratio * a;
            let o = oracle([a, 0.0, 0.5 * l], [0.0; 3], [0.0, 0.0, l]);
            let (ad, ld) = (Dd::new(a), Dd::new(l));
            let re = (ad * ad + Dd::new(0.25) * ld * ld).sqrt();
            let j3 = ld / (ad * ad * re);
            let d_ee = ld / (re * re * re);
            let exact = [-(j3 + d_ee), Dd::ZERO, Dd::ZERO, j3, Dd::ZERO, d_ee];
            let err = dd_doublet_error(&o, exact, fro(&o.doublet));
            assert!(err < 1e-23, "midpoint l/a={ratio}: {err:e}");
        }
    }
    for q in [1e-8, 1e-3, 1.0, 1e3, 1e6] {
        let (qd, ld) = (Dd::new(q), one);
        let ql = qd + ld;
        let j3 = ld * (Dd::new(2.0) * qd + ld) / (Dd::new(2.0) * qd * qd * ql * ql);
        let o = oracle([0.0, 0.0, -q], [0.0; 3], [0.0, 0.0, 1.0]);
        let exact = [j3, Dd::ZERO, Dd::ZERO, j3, Dd::ZERO, -(Dd::new(2.0) * j3)];
        let err = dd_doublet_error(&o, exact, fro(&o.doublet));
        assert!(err < 1e-23, "axis q={q}: {err:e}");
    }
}

#[test]
fn oracle_reproduces_exact_values() {
    // Perpendicular to the midpoint: segment 0 -> l z, point at rho x (frame n = x, b = y).
    for &ratio in &L_OVER_A {
        for a in [1e-8, 1.0] {
            let l = ratio * a;
            let (s, d) = midpoint_exact(l, a);
            let o = oracle([a, 0.0, 0.5 * l], [0.0; 3], [0.0, 0.0, l]);
            assert!(o.rel_err < 1e-22);
            assert!(rel_fro(&o.stokeslet, &diag(s)) < 1e-15, "S l/a={ratio}");
            assert!(rel_fro(&o.doublet, &diag(d)) < 1e-15, "D l/a={ratio}");
        }
    }
    // On the axis beyond p0 at distance q: J1 = ln(1 + l/q), J3 = (1/q^2 - 1/(q+l)^2)/2.
    for q in [1e-8, 1e-3, 1.0, 1e3, 1e6] {
        let l: f64 = 1.0;
        let j1 = (l / q).ln_1p();
        let j3 = l * (2.0 * q + l) / (2.0 * q * q * (q + l) * (q + l));
        let o = oracle([0.0, 0.0, -q], [0.0; 3], [0.0, 0.0, l]);
        assert!(rel_fro(&o.stokeslet, &diag([j1, j1, 2.0 * j1])) < 1e-15, "q={q}");
        assert!(rel_fro(&o.doublet, &diag([j3, j3, -2.0 * j3])) < 1e-15, "q={q}");
    }
}

// ---------------------------------------------------------------------------------
// Closed form against exact values and the oracle.
// ---------------------------------------------------------------------------------

#[test]
fn exact_values_at_the_midpoint_perpendicular() {
    for &ratio in &L_OVER_A {
        for a in [1e-8, 1.0, 3.7e4] {
            let l = ratio * a;
            let (s, d) = midpoint_exact(l, a);
            let got = segment_integrals([a, 0.0, 0.5 * l], [0.0; 3], [0.0, 0.0, l]);
            assert!(rel_fro(&got.stokeslet, &diag(s)) < 2e-15, "S l/a={ratio}");
            assert!(rel_fro(&got.doublet, &diag(d)) < 2e-15, "D l/a={ratio}");
            // Dominant diagonal entries individually; Int ds/R = tr(S)/4 = 2 asinh(l/2a).
            assert!(rel_dominant(&got.stokeslet, &diag(s)) < 2e-15, "S l/a={ratio}");
            assert!(rel_dominant(&got.doublet, &diag(d)) < 2e-15, "D l/a={ratio}");
            let tr = got.stokeslet[0][0] + got.stokeslet[1][1] + got.stokeslet[2][2];
            let j1 = 2.0 * (l / (2.0 * a)).asinh();
            assert!((tr / 4.0 - j1).abs() < 1e-15 * j1);
        }
    }
}

#[test]
fn exact_values_on_the_axis() {
    for q in [1e-12, 1e-6, 1e-2, 1.0, 1e2, 1e6, 1e10] {
        for l in [1e-6f64, 1.0] {
            let q = q * l;
            for (x, p0, p1) in
                [([0.0, 0.0, -q], [0.0; 3], [0.0, 0.0, l]), ([0.0, 0.0, l + q], [0.0; 3], [0.0, 0.0, l])]
            {
                // The distance actually represented (l + q rounds).
                let q = if x[2] > 0.0 { x[2] - l } else { q };
                let j1 = (l / q).ln_1p();
                let j3 = l * (2.0 * q + l) / (2.0 * q * q * (q + l) * (q + l));
                let got = segment_integrals(x, p0, p1);
                let s = diag([j1, j1, 2.0 * j1]);
                let d = diag([j3, j3, -2.0 * j3]);
                assert!(rel_fro(&got.stokeslet, &s) < 2e-15, "S q/l={}", q / l);
                assert!(rel_fro(&got.doublet, &d) < 2e-15, "D q/l={}", q / l);
            }
        }
    }
}

#[test]
fn random_segments_and_points_match_oracle() {
    let mut rng = Rng(0x5EED_0001);
    let mut errs = Errors::default();
    for _ in 0..3000 {
        let l = rng.log_uniform(1e-8, 10.0);
        let p0 = scale(l, rng.cube(2.0));
        let p1 = axpy(p0, l, rng.unit());
        let base = axpy(p0, rng.range(-0.5, 1.5), sub(p1, p0));
        let x = axpy(base, l * rng.log_uniform(1e-2, 1e3), rng.unit());
        errs.record(x, p0, p1);
    }
    errs.assert_below("random", 1e-12);
}

/// Segment along a coordinate axis from the origin, point at a from the midpoint along
/// another axis: every geometric quantity is exact in f64.
#[test]
fn collocation_geometry_matches_oracle() {
    let mut errs = Errors::default();
    for &ratio in &L_OVER_A {
        for a in [1e-8, 1.0] {
            let l = ratio * a;
            for ax in 0..3 {
                for off in 1..3 {
                    for sign in [1.0, -1.0] {
                        let perp = (ax + off) % 3;
                        let mut p1 = [0.0; 3];
                        p1[ax] = sign * l;
                        let mut x = [0.0; 3];
                        x[ax] = 0.5 * sign * l;
                        x[perp] = -sign * a;
                        errs.record(x, [0.0; 3], p1);
                    }
                }
            }
        }
    }
    errs.assert_below("collocation (exact geometry)", 1e-12);
}

/// Largest relative change of the oracle's S and D when one coordinate of x moves by 1 ulp.
fn ulp_sensitivity(x: Vec3, p0: Vec3, p1: Vec3, base: &OracleResult) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..3 {
        let mut xp = x;
        xp[i] = xp[i].next_up();
        let o = oracle(xp, p0, p1);
        worst.0 = worst.0.max(rel_fro(&o.stokeslet, &base.stokeslet));
        worst.1 = worst.1.max(rel_fro(&o.doublet, &base.doublet));
    }
    worst
}

/// The same in random orientation and position. Now the exact integrals for the given
/// f64 inputs are ill-conditioned: one ulp of x (~eps l) moves rho by ~eps l, i.e. the
/// result by ~eps l/a. The closed form must stay within a small multiple of that.
#[test]
fn collocation_geometry_rotated_matches_oracle_within_conditioning() {
    let mut rng = Rng(0x5EED_0002);
    for &ratio in &L_OVER_A {
        for _ in 0..12 {
            let a = 1e-8;
            let l = ratio * a;
            let e = rng.unit();
            let n = perpendicular(e, rng.unit());
            let p0 = scale(l.max(a), rng.cube(1.0));
            let p1 = axpy(p0, l, e);
            let x = axpy(axpy(p0, 0.5 * l, e), a, n);
            let got = segment_integrals(x, p0, p1);
            let want = oracle(x, p0, p1);
            let (sens_s, sens_d) = ulp_sensitivity(x, p0, p1, &want);
            let err_s = rel_fro(&got.stokeslet, &want.stokeslet);
            let err_d = rel_fro(&got.doublet, &want.doublet);
            assert!(err_s <= 1e-14 + 3.0 * sens_s, "l/a={ratio}: {err_s:e} vs {sens_s:e}");
            assert!(err_d <= 1e-14 + 3.0 * sens_d, "l/a={ratio}: {err_d:e} vs {sens_d:e}");
            // And 1e-12 wherever one ulp of input does not already exceed it.
            if ratio <= 1e3 {
                assert!(err_s.max(err_d) < 1e-12, "l/a={ratio}");
            }
        }
    }
}

#[test]
fn distant_pairs_match_oracle() {
    let mut rng = Rng(0x5EED_0003);
    let mut errs = Errors::default();
    for k in 1..=6 {
        let ratio = 10f64.powi(k);
        for case in 0..60 {
            let l = rng.log_uniform(1e-8, 1.0);
            let e = rng.unit();
            let p0 = scale(l, rng.cube(1.0));
            let p1 = axpy(p0, l, e);
            let mid = axpy(p0, 0.5 * l, e);
            let dir = match case % 3 {
                0 => perpendicular(e, rng.unit()),
                1 => scale(if case % 2 == 0 { 1.0 } else { -1.0 }, e),
                _ => rng.unit(),
            };
            errs.record(axpy(mid, ratio * l, dir), p0, p1);
        }
    }
    errs.assert_below("distant", 1e-12);
}

#[test]
fn nearly_collinear_points_match_oracle() {
    let mut rng = Rng(0x5EED_0004);
    let mut errs = Errors::default();
    for q in [1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3, 1e6] {
        for tilt in [0.0, 1e-14, 1e-10, 1e-6, 1e-3] {
            for end in 0..2 {
                // Exact axis geometry (rho = 0 exactly when tilt = 0).
                let l = 1.0;
                let x = if end == 0 { [tilt * q * l, 0.0, -q * l] } else { [0.0, tilt * q * l, l + q * l] };
                errs.record(x, [0.0; 3], [0.0, 0.0, l]);
                // Random orientation.
                for _ in 0..3 {
                    let l = rng.log_uniform(1e-8, 1.0);
                    let e = rng.unit();
                    let n = perpendicular(e, rng.unit());
                    let p0 = scale(l, rng.cube(1.0));
                    let p1 = axpy(p0, l, e);
                    let (pe, sgn) = if end == 0 { (p0, -1.0) } else { (p1, 1.0) };
                    let x = axpy(axpy(pe, sgn * q * l, e), tilt * q * l, n);
                    errs.record(x, p0, p1);
                }
            }
        }
    }
    errs.assert_below("nearly collinear", 1e-12);
}

#[test]
fn points_near_the_ends_match_oracle() {
    let mut rng = Rng(0x5EED_0005);
    let mut errs = Errors::default();
    for eps in [1e-8, 1e-6, 1e-4, 1e-2, 0.3] {
        // Exact geometry: in the end planes, just inside, just outside (segment 0 -> z).
        let l = 1.0;
        for (x, y) in [(eps, 0.0), (eps, eps), (eps, -eps), (eps, 0.5 * eps), (0.0, eps)] {
            for z in [y, l - y] {
                if x == 0.0 && (0.0..=l).contains(&z) {
                    continue;
                }
                errs.record([x, 0.0, z], [0.0; 3], [0.0, 0.0, l]);
            }
        }
        // Random directions around either end, random orientation.
        for _ in 0..40 {
            let l = rng.log_uniform(1e-8, 1.0);
            let e = rng.unit();
            let p0 = scale(l, rng.cube(1.0));
            let p1 = axpy(p0, l, e);
            let pe = if rng.uniform() < 0.5 { p0 } else { p1 };
            errs.record(axpy(pe, eps * l, rng.unit()), p0, p1);
        }
    }
    errs.assert_below("near ends", 1e-12);
}

// ---------------------------------------------------------------------------------
// Identities.
// ---------------------------------------------------------------------------------

fn random_config(rng: &mut Rng, min_dist: f64, max_dist: f64) -> (Vec3, Vec3, Vec3) {
    let l = rng.log_uniform(1e-7, 1.0);
    let p0 = scale(l, rng.cube(1.0));
    let p1 = axpy(p0, l, rng.unit());
    let base = axpy(p0, rng.range(-0.5, 1.5), sub(p1, p0));
    let x = axpy(base, l * rng.log_uniform(min_dist, max_dist), rng.unit());
    (x, p0, p1)
}

fn trace(m: &Mat3) -> f64 {
    m[0][0] + m[1][1] + m[2][2]
}

#[test]
fn symmetric_and_doublet_traceless() {
    let mut rng = Rng(0x5EED_0006);
    for _ in 0..2000 {
        let (x, p0, p1) = random_config(&mut rng, 1e-3, 1e4);
        let m = segment_integrals(x, p0, p1);
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(m.stokeslet[i][j], m.stokeslet[j][i]);
                assert_eq!(m.doublet[i][j], m.doublet[j][i]);
            }
        }
        // tr D = Int (3/r^3 - 3/r^3) = 0; tr S = 4 Int 1/r > 0.
        assert!(trace(&m.doublet).abs() < 1e-14 * fro(&m.doublet));
        assert!(trace(&m.stokeslet) > 0.0);
    }
}

#[test]
fn rotation_translation_and_reversal_invariance() {
    let mut rng = Rng(0x5EED_0007);
    for _ in 0..1000 {
        let (x, p0, p1) = random_config(&mut rng, 1e-1, 1e4);
        let m = segment_integrals(x, p0, p1);
        let rot = rng.rotation();
        let shift = scale(norm(sub(p1, p0)), rng.cube(1.0));
        let tr = |v: Vec3| add(mat_vec(&rot, v), shift);
        let mr = segment_integrals(tr(x), tr(p0), tr(p1));
        let want_s = rotate_mat(&rot, &m.stokeslet);
        let want_d = rotate_mat(&rot, &m.doublet);
        assert!(rel_fro(&mr.stokeslet, &want_s) < 1e-13);
        assert!(rel_fro(&mr.doublet, &want_d) < 1e-13);
        // Int over p0 -> p1 equals Int over p1 -> p0.
        let rev = segment_integrals(x, p1, p0);
        assert!(rel_fro(&rev.stokeslet, &m.stokeslet) < 1e-14);
        assert!(rel_fro(&rev.doublet, &m.doublet) < 1e-14);
    }
}

fn stokeslet_point(y: Vec3) -> Mat3 {
    let r = norm(y);
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { 1.0 } else { 0.0 };
            m[i][j] = d / r + y[i] * y[j] / (r * r * r);
        }
    }
    m
}

fn doublet_point(y: Vec3) -> Mat3 {
    let r = norm(y);
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { 1.0 } else { 0.0 };
            m[i][j] = d / r.powi(3) - 3.0 * y[i] * y[j] / r.powi(5);
        }
    }
    m
}

/// `S_int - l S(y_mid) = (l/6)(S(y0) - 2 S(y_mid) + S(y1)) + O(l^5/r^5)` (midpoint vs
/// Simpson): the correction itself, a difference of nearly equal numbers, must come out
/// right, so the closed form must keep full relative precision far away.
#[test]
fn far_field_limit_with_next_order_correction() {
    let mut rng = Rng(0x5EED_0008);
    for k in 1..=4 {
        let ratio = 10f64.powi(k);
        for _ in 0..50 {
            let l = rng.log_uniform(1e-7, 1.0);
            let e = rng.unit();
            let p0 = scale(l, rng.cube(1.0));
            let p1 = axpy(p0, l, e);
            let mid = axpy(p0, 0.5 * l, e);
            let x = axpy(mid, ratio * l, rng.unit());
            let m = segment_integrals(x, p0, p1);
            type Kernel = fn(Vec3) -> Mat3;
            for (got, kernel) in
                [(m.stokeslet, stokeslet_point as Kernel), (m.doublet, doublet_point as Kernel)]
            {
                let km = kernel(sub(x, mid));
                let k0 = kernel(sub(x, p0));
                let k1 = kernel(sub(x, p1));
                let mut lead = [[0.0; 3]; 3];
                let mut corr = [[0.0; 3]; 3];
                let mut diff = [[0.0; 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        lead[i][j] = l * km[i][j];
                        corr[i][j] = l / 6.0 * (k0[i][j] - 2.0 * km[i][j] + k1[i][j]);
                        diff[i][j] = got[i][j] - lead[i][j];
                    }
                }
                // Leading order: relative deviation O((l/r)^2).
                let first = fro(&diff) / fro(&lead);
                assert!(first < 2.0 / (ratio * ratio), "r/l={ratio}: {first:e}");
                // Next order: the correction matches to relative O((l/r)^2).
                let second = rel_fro(&diff, &corr);
                let tol = 4.0 / (ratio * ratio) + 1e-14 * ratio * ratio;
                assert!(second < tol, "r/l={ratio}: {second:e} vs {tol:e}");
            }
        }
    }
}

/// 4th-order central difference of `f` at `x` along axis `i`, step `h`.
fn d1<F: Fn(Vec3) -> f64>(f: &F, x: Vec3, i: usize, h: f64) -> f64 {
    let at = |k: f64| {
        let mut y = x;
        y[i] += k * h;
        f(y)
    };
    (-at(2.0) + 8.0 * at(1.0) - 8.0 * at(-1.0) + at(-2.0)) / (12.0 * h)
}

fn distance_to_segment(x: Vec3, p0: Vec3, p1: Vec3) -> f64 {
    let dp = sub(p1, p0);
    let t = (dot(sub(x, p0), dp) / dot(dp, dp)).clamp(0.0, 1.0);
    norm(sub(x, axpy(p0, t, dp)))
}

#[test]
fn stokeslet_and_doublet_fields_are_divergence_free() {
    let mut rng = Rng(0x5EED_0009);
    for _ in 0..60 {
        let (x, p0, p1) = random_config(&mut rng, 0.05, 20.0);
        let h = 1e-3 * distance_to_segment(x, p0, p1);
        let g = rng.unit();
        let m = segment_integrals(x, p0, p1);
        // div_x (M(x) g) = sum_i d/dx_i (M g)_i.
        let div = |pick: fn(&SegmentIntegrals) -> Mat3| {
            (0..3)
                .map(|i| {
                    let f = |y: Vec3| mat_vec(&pick(&segment_integrals(y, p0, p1)), g)[i];
                    d1(&f, x, i, h)
                })
                .sum::<f64>()
        };
        let dist = distance_to_segment(x, p0, p1);
        let div_s = div(|m| m.stokeslet);
        let div_d = div(|m| m.doublet);
        assert!(div_s.abs() < 1e-9 * fro(&m.stokeslet) / dist, "div S = {div_s:e}");
        assert!(div_d.abs() < 1e-9 * fro(&m.doublet) / dist, "div D = {div_d:e}");
    }
}

/// `D = -grad grad (1/r)` and `lap S = 2 D`, so `D_int = -Hess(Int ds/r)` with
/// `Int ds/r = tr(S_int)/4`, and `lap S_int = 2 D_int`.
#[test]
fn doublet_is_hessian_of_line_potential_and_half_laplacian_of_stokeslet() {
    let mut rng = Rng(0x5EED_000A);
    for _ in 0..40 {
        let (x, p0, p1) = random_config(&mut rng, 0.05, 20.0);
        let h = 2e-3 * distance_to_segment(x, p0, p1);
        let m = segment_integrals(x, p0, p1);
        let potential = |y: Vec3| trace(&segment_integrals(y, p0, p1).stokeslet) / 4.0;
        let mut hess = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let di = |y: Vec3| d1(&potential, y, i, h);
                hess[i][j] = -d1(&di, x, j, h);
            }
        }
        assert!(rel_fro(&hess, &m.doublet) < 1e-6, "{:e}", rel_fro(&hess, &m.doublet));
        let mut lap = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                let comp = |y: Vec3| segment_integrals(y, p0, p1).stokeslet[a][b];
                lap[a][b] = (0..3)
                    .map(|i| {
                        let di = |y: Vec3| d1(&comp, y, i, h);
                        d1(&di, x, i, h) / 2.0
                    })
                    .sum();
            }
        }
        assert!(rel_fro(&lap, &m.doublet) < 1e-6, "{:e}", rel_fro(&lap, &m.doublet));
    }
}

// ---------------------------------------------------------------------------------
// Checked variant.
// ---------------------------------------------------------------------------------

#[test]
fn try_variant_refuses_singular_and_invalid_input() {
    let (p0, p1) = ([1.0, 2.0, 3.0], [1.0, 2.0, 5.0]);
    for x in [p0, p1, [1.0, 2.0, 4.0], [1.0, 2.0, 3.5]] {
        assert!(matches!(try_segment_integrals(x, p0, p1), Err(SegmentError::OnSegment { .. })));
    }
    assert!(matches!(try_segment_integrals([0.0; 3], p0, p0), Err(SegmentError::ZeroLength { .. })));
    assert!(matches!(
        try_segment_integrals([0.0; 3], [0.0; 3], [1e-200, 0.0, 0.0]),
        Err(SegmentError::ZeroLength { .. })
    ));
    assert!(matches!(
        try_segment_integrals([f64::NAN, 0.0, 0.0], p0, p1),
        Err(SegmentError::NonFinite { name: "x", .. })
    ));
    assert!(matches!(
        try_segment_integrals([0.0; 3], p0, [f64::INFINITY, 0.0, 0.0]),
        Err(SegmentError::NonFinite { name: "p1", .. })
    ));
    // So close that D ~ 1/rho^2 overflows.
    assert!(matches!(
        try_segment_integrals([1e-160, 0.0, 1.0], [0.0; 3], [0.0, 0.0, 2.0]),
        Err(SegmentError::NonFiniteResult { .. })
    ));
    // Beyond the end on the axis, and just off the segment: fine, and equal to the
    // infallible variant.
    for x in [[1.0, 2.0, 5.0 + 1e-9], [1.0, 2.0, 3.0 - 1e-9], [1.0 + 1e-12, 2.0, 4.0]] {
        let got = try_segment_integrals(x, p0, p1).expect("valid input");
        assert_eq!(got, segment_integrals(x, p0, p1));
    }
    let msg = try_segment_integrals(p1, p0, p1).unwrap_err().to_string();
    assert!(msg.contains("lies on the segment"), "{msg}");
}
