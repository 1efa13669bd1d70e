//! The test functions of a branch's special points and their location between two points.

use super::tracer::Tracer;
use super::{BranchPoint, BranchProblem, SpecialKind};
use crate::floquet::Multiplier;

/// The test functions at a branch point; each changes sign at its kind of special point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestValues {
    /// dp/ds, the tangent's parameter component: zero at a fold.
    pub fold: f64,
    /// Re Π(μᵢ + 1) = det(M + I): zero when a multiplier is −1.
    pub doubling: f64,
    /// Re Π_{i<j}(μᵢμⱼ − 1): zero when two multipliers' product is 1 (a complex pair on the
    /// unit circle, or a neutral saddle).
    pub neimark: f64,
}

/// One test function, picked out of the [`TestValues`].
type Test = fn(&TestValues) -> f64;

/// The test functions of `point`.
///
/// # Example
/// ```
/// use dea_analysis::continuation::BranchPoint;
/// use dea_analysis::continuation::detect::test_values;
/// use dea_analysis::floquet::Multiplier;
/// let point = BranchPoint {
///     parameter: 0.0, state: vec![0.0, 0.0], tangent: vec![0.0, 0.6, 0.8],
///     multipliers: vec![Multiplier { re: -1.5, im: 0.0 }, Multiplier { re: 0.5, im: 0.0 }],
///     stable: false, arclength: 0.0,
/// };
/// let t = test_values(&point);
/// assert_eq!(t.fold, 0.8);
/// assert_eq!(t.doubling, -0.75); // (−1.5 + 1)(0.5 + 1)
/// assert_eq!(t.neimark, -1.75); // −1.5 · 0.5 − 1
/// ```
#[must_use]
pub fn test_values(point: &BranchPoint) -> TestValues {
    let mu = &point.multipliers;
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let doubling = mu
        .iter()
        .fold((1.0, 0.0), |acc, m| mul(acc, (m.re + 1.0, m.im)))
        .0;
    let mut neimark = (1.0, 0.0);
    for i in 0..mu.len() {
        for j in i + 1..mu.len() {
            let p = mul((mu[i].re, mu[i].im), (mu[j].re, mu[j].im));
            neimark = mul(neimark, (p.0 - 1.0, p.1));
        }
    }
    TestValues {
        fold: point.tangent.last().copied().unwrap_or(0.0),
        doubling,
        neimark: neimark.0,
    }
}

/// Whether a complex pair (not a real one) has modulus close to 1: a genuine Neimark–Sacker
/// point rather than a neutral saddle.
fn complex_pair_on_circle(mu: &[Multiplier]) -> bool {
    mu.iter()
        .any(|m| m.im.abs() > 1e-8 * m.modulus() && (m.modulus() - 1.0).abs() < 1e-3)
}

/// The special points between the consecutive branch points `a` (with G_p = `gp`) and `b`,
/// in branch order, each located by the Illinois method on the arclength along a's tangent.
/// A point that cannot be corrected during the location is reported where the bracket was.
pub(super) fn locate_between<P: BranchProblem>(
    tracer: &mut Tracer<'_, P>,
    a: &BranchPoint,
    gp: &[f64],
    b: &BranchPoint,
) -> Vec<(SpecialKind, BranchPoint)> {
    let (ta, tb) = (test_values(a), test_values(b));
    let o = tracer.options;
    // b's coordinate along a's tangent: the hyperplane through a + s·t at s = sb holds b.
    let n = a.state.len();
    let sb: f64 = (0..n)
        .map(|i| a.tangent[i] * (b.state[i] - a.state[i]))
        .sum::<f64>()
        + a.tangent[n] * (b.parameter - a.parameter);
    let mut found = Vec::new();
    let kinds: [(SpecialKind, Test); 3] = [
        (SpecialKind::Fold, |t| t.fold),
        (SpecialKind::PeriodDoubling, |t| t.doubling),
        (SpecialKind::NeimarkSacker, |t| t.neimark),
    ];
    for (kind, value) in kinds {
        let (fa, fb) = (value(&ta), value(&tb));
        if fa * fb >= 0.0 || sb <= 0.0 {
            continue;
        }
        if kind == SpecialKind::NeimarkSacker && fa.abs().max(fb.abs()) < o.neutral_tolerance {
            continue;
        }
        let Some((s, point)) = illinois(tracer, a, gp, (sb, fa, fb), value, o.locate_tolerance)
        else {
            continue;
        };
        if kind == SpecialKind::NeimarkSacker && !complex_pair_on_circle(&point.multipliers) {
            continue;
        }
        found.push((s, kind, point));
    }
    found.sort_by(|x, y| x.0.total_cmp(&y.0));
    found.into_iter().map(|(_, k, p)| (k, p)).collect()
}

/// The zero of `value(test_values(z(s)))` for s in (0, sb), z(s) corrected from a + s·t, by
/// the Illinois variant of regula falsi; the point there with its arclength along a.
fn illinois<P: BranchProblem>(
    tracer: &mut Tracer<'_, P>,
    a: &BranchPoint,
    gp: &[f64],
    (sb, fa, fb): (f64, f64, f64),
    value: Test,
    tolerance: f64,
) -> Option<(f64, BranchPoint)> {
    let (mut s0, mut f0, mut s1, mut f1) = (0.0, fa, sb, fb);
    let mut side = 0;
    let mut best: Option<(f64, BranchPoint)> = None;
    for _ in 0..60 {
        let s = if (f1 - f0).abs() < f64::MIN_POSITIVE {
            0.5 * (s0 + s1)
        } else {
            (s0 * f1 - s1 * f0) / (f1 - f0)
        };
        let Ok(c) = tracer.point_at(a, gp, s) else {
            break;
        };
        let f = value(&test_values(&c.point));
        let mut point = c.point;
        point.arclength = a.arclength + s;
        best = Some((s, point));
        if f == 0.0 {
            break;
        }
        if f * f1 > 0.0 {
            (s1, f1) = (s, f);
            if side == -1 {
                f0 *= 0.5;
            }
            side = -1;
        } else {
            (s0, f0) = (s, f);
            if side == 1 {
                f1 *= 0.5;
            }
            side = 1;
        }
        if (s1 - s0).abs() <= tolerance {
            break;
        }
    }
    best
}
