//! Composite Gauss–Legendre panels: the reference rule, the panel layout along [0, L] and
//! barycentric interpolation of nodal values.

use super::KrError;

/// Fewest Gauss–Legendre nodes per panel.
pub const MIN_ORDER: usize = 4;
/// Most Gauss–Legendre nodes per panel.
pub const MAX_ORDER: usize = 32;
/// Smallest mean node spacing h/q allowed on a panel outside the end caps, in filament radii a.
///
/// The operator's symbol on a straight filament, 2 ln(2/(k a)) - 2 gamma + 1 across and
/// 2 [2 ln(2/(k a)) - 2 gamma] - 2 along it, changes sign at k a = 1.85 and 0.68 (wavelengths
/// 3.4 a and 9.2 a): modes finer than a few radii are ill-posed. Resolving them gives the
/// discrete matrix eigenvalues near zero or negative (measured in docs/sbt.md), so node spacings
/// below a are refused.
pub const MIN_SPACING_OVER_RADIUS: f64 = 1.0;
/// Shortest cap allowed, in filament radii.
pub const MIN_CAP_OVER_RADIUS: f64 = 2.0;

/// One panel [start, end] of arc length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    pub start: f64,
    pub end: f64,
}

impl Panel {
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
    pub fn mid(&self) -> f64 {
        0.5 * (self.start + self.end)
    }
    /// Arc length of reference point t in [-1, 1].
    pub fn at(&self, t: f64) -> f64 {
        self.mid() + 0.5 * self.length() * t
    }
}

/// The q-point Gauss–Legendre rule on [-1, 1], nodes ascending, with barycentric weights.
#[derive(Debug, Clone)]
pub(crate) struct Rule {
    pub(crate) t: Vec<f64>,
    pub(crate) w: Vec<f64>,
    bary: Vec<f64>,
}

impl Rule {
    pub(crate) fn new(q: usize) -> Rule {
        let mut nodes = crate::numerics::quadrature::gauss_legendre(q);
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t: Vec<f64> = nodes.iter().map(|n| n.0).collect();
        let w: Vec<f64> = nodes.iter().map(|n| n.1).collect();
        // lambda_j = 1 / prod_{k != j} (t_j - t_k), rescaled (the scale cancels).
        let mut bary: Vec<f64> =
            (0..q).map(|j| 1.0 / (0..q).filter(|&k| k != j).map(|k| t[j] - t[k]).product::<f64>()).collect();
        let m = bary.iter().fold(0.0_f64, |m, b| m.max(b.abs()));
        bary.iter_mut().for_each(|b| *b /= m);
        Rule { t, w, bary }
    }

    pub(crate) fn order(&self) -> usize {
        self.t.len()
    }

    /// Lagrange basis values l_j(tau), j = 0..q (barycentric formula of the second kind).
    pub(crate) fn lagrange(&self, tau: f64, out: &mut [f64]) {
        if let Some(j) = self.t.iter().position(|&tj| tj == tau) {
            out.iter_mut().for_each(|o| *o = 0.0);
            out[j] = 1.0;
            return;
        }
        let mut sum = 0.0;
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.bary[j] / (tau - self.t[j]);
            sum += *o;
        }
        out.iter_mut().for_each(|o| *o /= sum);
    }
}

/// Grading ratio between neighbouring end panels.
const GRADING: f64 = 2.0;

/// Breakpoints of the panel layout: the graded end regions and a run of equal interior panels.
///
/// - closed loop: `interior` equal panels over [0, L];
/// - open filament, no cap: `interior` equal panels over [0, L];
/// - open filament with caps of length l: [0, l], then panels of length max(2 l, `min_graded`),
///   doubling while shorter than the interior panel length h, mirrored at s = L, and
///   `interior` equal panels in between.
///
/// `knots` (spline knots, ascending, inside (0, L)) become breakpoints of the interior run where
/// they are at least h/2 apart; longer knot intervals are cut into equal panels no longer than h.
pub(crate) fn layout(
    length: f64,
    cap: Option<f64>,
    interior: usize,
    knots: &[f64],
    min_graded: f64,
) -> (Vec<Panel>, std::ops::Range<usize>) {
    let mut left = vec![0.0];
    if let Some(l) = cap {
        left.push(l);
        // Interior panel length if the end regions were just the caps.
        let h = (length - 2.0 * l) / interior as f64;
        let mut len = (GRADING * l).max(min_graded);
        let mut x = l;
        while len < h && length - 2.0 * (x + len) >= h {
            x += len;
            left.push(x);
            len *= GRADING;
        }
    }
    let x_left = *left.last().unwrap();
    let (a, b) = (x_left, length - x_left);
    let h = (b - a) / interior as f64;
    let mut inner = vec![a];
    if knots.is_empty() {
        inner.extend((1..interior).map(|k| a + (b - a) * k as f64 / interior as f64));
    } else {
        let mut start = a;
        let soft = knots.iter().copied().filter(|&k| k > a + 0.25 * h && k < b - 0.25 * h);
        for k in soft.chain(std::iter::once(b)) {
            if k - start >= 0.5 * h || k == b {
                let n = ((k - start) / h).ceil().max(1.0) as usize;
                inner.extend((1..n).map(|m| start + (k - start) * m as f64 / n as f64));
                if k != b {
                    inner.push(k);
                }
                start = k;
            }
        }
    }
    let mut edges = left.clone();
    edges.extend(inner.iter().skip(1));
    edges.push(b);
    edges.extend(left.iter().rev().skip(1).map(|x| length - x));
    edges.dedup();
    let panels: Vec<Panel> = edges.windows(2).map(|w| Panel { start: w[0], end: w[1] }).collect();
    let first = left.len() - 1;
    let n_inner = inner.len();
    (panels, first..first + n_inner)
}

/// Checks the order and every panel outside the caps against the ill-posedness limit
/// h / q >= MIN_SPACING_OVER_RADIUS a.
pub(crate) fn check(
    panels: &[Panel],
    order: usize,
    radius: f64,
    cap: bool,
    what: &str,
) -> Result<(), KrError> {
    if !(MIN_ORDER..=MAX_ORDER).contains(&order) {
        return Err(KrError::BadOrder { order, min: MIN_ORDER, max: MAX_ORDER });
    }
    let inner = if cap && panels.len() > 2 { &panels[1..panels.len() - 1] } else { panels };
    let shortest = inner.iter().map(Panel::length).fold(f64::INFINITY, f64::min);
    let min = MIN_SPACING_OVER_RADIUS * radius * order as f64;
    if shortest.is_nan() || shortest < min * (1.0 - 1e-12) {
        return Err(KrError::TooFine {
            what: what.to_string(),
            panel: shortest,
            order,
            spacing: shortest / order as f64 / radius,
            min_spacing: MIN_SPACING_OVER_RADIUS,
            radius,
        });
    }
    Ok(())
}
