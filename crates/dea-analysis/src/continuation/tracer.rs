//! The continuation's state and its corrector: [`Tracer`] evaluates the problem, corrects a
//! predicted point onto the branch (Newton on the bordered system, the tangent and the
//! multipliers there), and gives the point at an arclength along a tangent; the tracing loop
//! ([`super::arclength`]) and the location of special points ([`super::detect`]) both use it.

use faer::Mat;
use faer::linalg::solvers::Solve;

use super::{BranchPoint, BranchProblem, ContinuationOptions, Evaluation};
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
    pub(super) iterations: usize,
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
    pub(super) fn correct_fixed(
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
