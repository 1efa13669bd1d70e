//! The predictor–corrector loop of pseudo-arclength continuation and its step control (the
//! method is described in [`super`]); the corrector is [`super::tracer`]'s.

use dea_numerics::ParameterError;

use super::detect::locate_between;
use super::tracer::{Corrected, Tracer};
use super::{
    Branch, BranchEnd, BranchPoint, BranchProblem, ContinuationOptions, SpecialPoint, Start,
};
use crate::error::AnalysisError;

impl<P: BranchProblem> Tracer<'_, P> {
    /// Follows the branch from its first corrected point to an end, and locates its special
    /// points.
    pub(super) fn trace(mut self, first: Corrected, range: (f64, f64)) -> Branch {
        let o = self.options;
        let mut points = vec![first.point];
        let mut special = Vec::new();
        let mut gp = first.gp;
        let mut h = o.initial_step;
        let mut stop = None;
        let end = loop {
            if points.len() >= o.max_points {
                break BranchEnd::MaxPoints;
            }
            let last = &points[points.len() - 1];
            let mut next = match self.point_at(last, &gp, h) {
                // A tangent that turns too far: a shorter step, down to the shortest, which is
                // taken whatever the turn.
                Ok(c) if h > o.min_step && turn(&c.point, last) < o.max_turn.cos() => {
                    h = (0.5 * h).max(o.min_step);
                    continue;
                }
                Ok(c) => c,
                Err(e) => {
                    h *= 0.5;
                    if h < o.min_step {
                        let end = BranchEnd::Stopped {
                            parameter: last.parameter,
                            message: e.to_string(),
                        };
                        stop = Some(e);
                        break end;
                    }
                    continue;
                }
            };
            let last = last.clone();
            let p = next.point.parameter;
            let crossed = if p > range.1 {
                Some(range.1)
            } else if p < range.0 {
                Some(range.0)
            } else {
                None
            };
            if let Some(bound) = crossed {
                // The last point on the bound itself, at fixed p from the interpolated state.
                let w = (bound - last.parameter) / (p - last.parameter);
                let u: Vec<f64> = last
                    .state
                    .iter()
                    .zip(&next.point.state)
                    .map(|(a, b)| a + w * (b - a))
                    .collect();
                match self.correct_fixed(u, bound, &last.tangent) {
                    Ok(c) => next = c,
                    Err(e) => {
                        let end = BranchEnd::Stopped {
                            parameter: last.parameter,
                            message: e.to_string(),
                        };
                        stop = Some(e);
                        break end;
                    }
                }
            }
            next.point.arclength = last.arclength + distance(&last, &next.point);
            let found = locate_between(&mut self, &last, &gp, &next.point);
            let index = points.len() - 1;
            special.extend(found.into_iter().map(|point| SpecialPoint {
                kind: point.0,
                point: point.1,
                after: index,
            }));
            let iterations = next.iterations;
            gp = next.gp;
            points.push(next.point);
            if let Some(bound) = crossed {
                break BranchEnd::Bound { parameter: bound };
            }
            if iterations <= 2 {
                h = (1.5 * h).min(o.max_step);
            } else if iterations >= 5 {
                h = (0.7 * h).max(o.min_step);
            }
        };
        Branch {
            points,
            special,
            end,
            stop,
            evaluations: self.evaluations,
        }
    }
}

/// The branch of `problem` through `start`, within the parameter `range` (lo < hi), with its
/// special points. The start is corrected at fixed p; an error there is returned, while a
/// failure further along ends the branch ([`BranchEnd::Stopped`]).
///
/// # Example
/// ```
/// use dea_analysis::continuation::{continue_branch, BranchEnd, BranchProblem, ContinuationOptions, Evaluation, Start};
/// use dea_analysis::floquet::Multiplier;
/// use dea_analysis::AnalysisError;
/// // The circle u² + p² = 1 folds at p = ±1.
/// struct Circle;
/// impl BranchProblem for Circle {
///     fn dimension(&self) -> usize { 1 }
///     fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
///         Ok(Evaluation { residual: vec![u[0] * u[0] + p * p - 1.0], jacobian: faer::mat![[2.0 * u[0]]] })
///     }
///     fn multipliers(&mut self, u: &[f64], _: f64) -> Result<Vec<Multiplier>, AnalysisError> {
///         Ok(vec![Multiplier { re: 1.0 + 2.0 * u[0], im: 0.0 }])
///     }
/// }
/// let start = Start { state: vec![0.9], parameter: 0.0, increasing: true };
/// let b = continue_branch(&mut Circle, &start, (-0.5, 2.0), &ContinuationOptions::default())?;
/// // Through the fold at p = 1 and back to the lower end of the range.
/// let fold = b.special.iter().find(|s| s.kind == dea_analysis::continuation::SpecialKind::Fold).unwrap();
/// assert!((fold.point.parameter - 1.0).abs() < 1e-9);
/// assert_eq!(b.end, BranchEnd::Bound { parameter: -0.5 });
/// assert!(b.points.last().unwrap().state[0] < 0.0);
/// # Ok::<(), AnalysisError>(())
/// ```
pub fn continue_branch<P: BranchProblem>(
    problem: &mut P,
    start: &Start,
    range: (f64, f64),
    options: &ContinuationOptions,
) -> Result<Branch, AnalysisError> {
    options.validate()?;
    check_range(range, start.parameter)?;
    let n = problem.dimension();
    if start.state.len() != n {
        return Err(
            ParameterError::count("state", start.state.len(), "the problem's dimension").into(),
        );
    }
    let mut border = vec![0.0; n + 1];
    border[n] = if start.increasing { 1.0 } else { -1.0 };
    let mut tracer = Tracer {
        problem,
        options: *options,
        evaluations: 0,
    };
    let first = tracer.correct_fixed(start.state.clone(), start.parameter, &border)?;
    Ok(tracer.trace(first, range))
}

/// The point of the branch through `from` at arclength `s` along `from`'s tangent (corrected
/// on the hyperplane normal to it), with its tangent and multipliers: how a quantity along a
/// branch (an amplitude) is searched between two of its points.
pub fn point_along<P: BranchProblem>(
    problem: &mut P,
    from: &BranchPoint,
    s: f64,
    options: &ContinuationOptions,
) -> Result<BranchPoint, AnalysisError> {
    options.validate()?;
    let mut tracer = Tracer {
        problem,
        options: *options,
        evaluations: 0,
    };
    let e = tracer.evaluate(&from.state, from.parameter)?;
    let gp = tracer.parameter_derivative(&from.state, from.parameter, &e.residual)?;
    let mut c = tracer.point_at(from, &gp, s)?;
    c.point.arclength = from.arclength + s;
    Ok(c.point)
}

pub(super) fn check_range(range: (f64, f64), p: f64) -> Result<(), AnalysisError> {
    dea_numerics::check::finite("range.0", range.0)?;
    dea_numerics::check::finite("range.1", range.1)?;
    if range.1 <= range.0 {
        return Err(ParameterError::new("range.1", range.1, "above range.0").into());
    }
    if !(range.0..=range.1).contains(&p) {
        return Err(ParameterError::new("parameter", p, "inside the range").into());
    }
    Ok(())
}

/// The cosine of the angle between two branch points' tangents.
fn turn(a: &BranchPoint, b: &BranchPoint) -> f64 {
    a.tangent.iter().zip(&b.tangent).map(|(x, y)| x * y).sum()
}

/// The Euclidean distance between two branch points in (u, p).
fn distance(a: &BranchPoint, b: &BranchPoint) -> f64 {
    let du: f64 = a
        .state
        .iter()
        .zip(&b.state)
        .map(|(x, y)| (x - y) * (x - y))
        .sum();
    (du + (a.parameter - b.parameter).powi(2)).sqrt()
}
