//! The predictor–corrector loop of pseudo-arclength continuation, its step control and the
//! switch onto a period-doubled branch (the method is described in [`super`]).

use dea_numerics::ParameterError;
use faer::Mat;
use faer::linalg::solvers::Solve;

use super::detect::locate_between;
use super::{
    Branch, BranchEnd, BranchPoint, BranchProblem, ContinuationOptions, Evaluation, SpecialPoint,
    Start,
};
use crate::error::AnalysisError;
use crate::floquet::Multiplier;

/// The forward-difference step of G_p, relative to max(1, |p|).
const PARAMETER_DIFFERENCE: f64 = 1e-7;

/// The continuation's state: the problem, the options and the count of evaluations.
pub(super) struct Tracer<'p, P: BranchProblem> {
    pub(super) problem: &'p mut P,
    pub(super) options: ContinuationOptions,
    pub(super) evaluations: usize,
}

/// A corrected point with what the next step needs: G_p there.
pub(super) struct Corrected {
    pub(super) point: BranchPoint,
    pub(super) gp: Vec<f64>,
    iterations: usize,
}

impl<'p, P: BranchProblem> Tracer<'p, P> {
    pub(super) fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        self.evaluations += 1;
        let e = self.problem.evaluate(u, p)?;
        if e.residual.iter().any(|x| !x.is_finite()) {
            return Err(AnalysisError::NoBranchPoint {
                parameter: p,
                iterations: 0,
                residual: f64::INFINITY,
            });
        }
        Ok(e)
    }

    /// G_p by a forward difference from G(u, p) = `g`.
    pub(super) fn parameter_derivative(
        &mut self,
        u: &[f64],
        p: f64,
        g: &[f64],
    ) -> Result<Vec<f64>, AnalysisError> {
        let dp = PARAMETER_DIFFERENCE * p.abs().max(1.0);
        let shifted = self.evaluate(u, p + dp)?;
        Ok(shifted
            .residual
            .iter()
            .zip(g)
            .map(|(a, b)| (a - b) / dp)
            .collect())
    }

    /// The multipliers, tangent (bordered by `border`, oriented along it) and G_p at a
    /// converged (u, p) whose evaluation is `e`.
    fn finish(
        &mut self,
        u: Vec<f64>,
        p: f64,
        e: &Evaluation,
        border: &[f64],
        iterations: usize,
    ) -> Result<Corrected, AnalysisError> {
        // The multipliers first: a shooting problem takes them from its last evaluation.
        let multipliers = sorted(self.problem.multipliers(&u, p)?);
        let gp = self.parameter_derivative(&u, p, &e.residual)?;
        let tangent = tangent(&e.jacobian, &gp, border, p)?;
        let stable = multipliers.iter().all(|m| m.modulus() < 1.0);
        Ok(Corrected {
            point: BranchPoint {
                parameter: p,
                state: u,
                tangent,
                multipliers,
                stable,
                arclength: 0.0,
            },
            gp,
            iterations,
        })
    }

    /// Newton's method on G(u, p) = 0 at fixed p, from `u`.
    fn correct_fixed(
        &mut self,
        mut u: Vec<f64>,
        p: f64,
        border: &[f64],
    ) -> Result<Corrected, AnalysisError> {
        for it in 0..=self.options.max_iterations {
            let e = self.evaluate(&u, p)?;
            let worst = max_abs(&e.residual);
            if worst <= self.options.tolerance {
                return self.finish(u, p, &e, border, it);
            }
            if it == self.options.max_iterations {
                return Err(AnalysisError::NoBranchPoint {
                    parameter: p,
                    iterations: it,
                    residual: worst,
                });
            }
            let rhs = Mat::<f64>::from_fn(u.len(), 1, |i, _| -e.residual[i]);
            let du = e.jacobian.partial_piv_lu().solve(&rhs);
            for (i, ui) in u.iter_mut().enumerate() {
                *ui += du[(i, 0)];
            }
            if u.iter().any(|x| !x.is_finite()) {
                break;
            }
        }
        Err(AnalysisError::NoBranchPoint {
            parameter: p,
            iterations: self.options.max_iterations,
            residual: f64::INFINITY,
        })
    }

    /// The corrector: Newton's method on G(z) = 0 and t · (z − z_pred) = 0 from the predictor
    /// `z_pred`, with the column G_p held at `gp` (the previous point's).
    pub(super) fn correct(
        &mut self,
        z_pred: &[f64],
        t: &[f64],
        gp: &[f64],
    ) -> Result<Corrected, AnalysisError> {
        let n = z_pred.len() - 1;
        let mut z = z_pred.to_vec();
        let mut first = f64::INFINITY;
        for it in 0..=self.options.max_iterations {
            let e = self.evaluate(&z[..n], z[n])?;
            let worst = max_abs(&e.residual);
            if worst <= self.options.tolerance {
                let p = z[n];
                z.truncate(n);
                return self.finish(z, p, &e, t, it);
            }
            if it == 0 {
                first = worst;
            }
            if it == self.options.max_iterations || worst > 1e3 * first.max(1e-3) {
                return Err(AnalysisError::NoBranchPoint {
                    parameter: z[n],
                    iterations: it,
                    residual: worst,
                });
            }
            let a = Mat::<f64>::from_fn(n + 1, n + 1, |i, j| {
                if i == n {
                    t[j]
                } else if j == n {
                    gp[i]
                } else {
                    e.jacobian[(i, j)]
                }
            });
            let along: f64 = (0..=n).map(|i| t[i] * (z[i] - z_pred[i])).sum();
            let rhs = Mat::<f64>::from_fn(
                n + 1,
                1,
                |i, _| {
                    if i == n { -along } else { -e.residual[i] }
                },
            );
            let dz = a.partial_piv_lu().solve(&rhs);
            for (i, zi) in z.iter_mut().enumerate() {
                *zi += dz[(i, 0)];
            }
            if z.iter().any(|x| !x.is_finite()) {
                break;
            }
        }
        Err(AnalysisError::NoBranchPoint {
            parameter: z[n],
            iterations: self.options.max_iterations,
            residual: f64::INFINITY,
        })
    }

    /// The orbit at arclength `s` from `from` along its tangent, corrected on the hyperplane
    /// through the predictor normal to the tangent.
    pub(super) fn point_at(
        &mut self,
        from: &BranchPoint,
        gp: &[f64],
        s: f64,
    ) -> Result<Corrected, AnalysisError> {
        let z_pred = predictor(from, s);
        self.correct(&z_pred, &from.tangent, gp)
    }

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
        return Err(ParameterError {
            name: "range.1",
            value: range.1,
            requirement: "above range.0",
        }
        .into());
    }
    if !(range.0..=range.1).contains(&p) {
        return Err(ParameterError {
            name: "parameter",
            value: p,
            requirement: "inside the range",
        }
        .into());
    }
    Ok(())
}

/// z + s t for a branch point z with tangent t.
pub(super) fn predictor(from: &BranchPoint, s: f64) -> Vec<f64> {
    let n = from.state.len();
    let mut z: Vec<f64> = (0..n)
        .map(|i| from.state[i] + s * from.tangent[i])
        .collect();
    z.push(from.parameter + s * from.tangent[n]);
    z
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

/// The unit tangent: `[[G_u, G_p], [borderᵀ]] t = (0, …, 0, 1)`, normalised, oriented along the
/// border.
fn tangent(
    ju: &Mat<f64>,
    gp: &[f64],
    border: &[f64],
    border_parameter: f64,
) -> Result<Vec<f64>, AnalysisError> {
    let n = gp.len();
    let a = Mat::<f64>::from_fn(n + 1, n + 1, |i, j| {
        if i == n {
            border[j]
        } else if j == n {
            gp[i]
        } else {
            ju[(i, j)]
        }
    });
    let rhs = Mat::<f64>::from_fn(n + 1, 1, |i, _| if i == n { 1.0 } else { 0.0 });
    let t = a.partial_piv_lu().solve(&rhs);
    let mut t: Vec<f64> = (0..=n).map(|i| t[(i, 0)]).collect();
    let norm = t.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(AnalysisError::NoBranchPoint {
            parameter: border_parameter,
            iterations: 0,
            residual: f64::INFINITY,
        });
    }
    let dot: f64 = t.iter().zip(border).map(|(a, b)| a * b).sum();
    let sign = if dot < 0.0 { -1.0 } else { 1.0 };
    for x in &mut t {
        *x *= sign / norm;
    }
    Ok(t)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// The multipliers with the largest modulus first.
fn sorted(mut m: Vec<Multiplier>) -> Vec<Multiplier> {
    m.sort_by(|a, b| b.modulus().total_cmp(&a.modulus()));
    m
}
