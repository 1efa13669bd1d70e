//! Branch switching at a period doubling: the orbit of twice the period that bifurcates there,
//! followed from the multiplier −1's eigenvector.

use dea_numerics::ParameterError;
use faer::Mat;
use faer::linalg::solvers::Solve;

use super::arclength::check_range;
use super::tracer::{Tracer, predictor};
use super::{Branch, BranchPoint, ContinuationOptions, PeriodMap, SpecialKind, SpecialPoint};
use crate::error::AnalysisError;

/// The branch of orbits of twice the period that bifurcates at the period doubling `at` of a
/// branch of `problem`, within the parameter `range`. It sets off from `at` along the
/// eigenvector of the multiplier −1 (found by inverse iteration on ∂G/∂u + 2I).
///
/// # Errors
/// `at` must be a period-doubling point; the first point of the new branch must converge.
pub fn switch_to_doubled<P: PeriodMap>(
    problem: &mut P,
    at: &SpecialPoint,
    range: (f64, f64),
    options: &ContinuationOptions,
) -> Result<Branch, AnalysisError> {
    options.validate()?;
    if at.kind != SpecialKind::PeriodDoubling {
        return Err(
            ParameterError::new("at", at.point.parameter, "a period-doubling point").into(),
        );
    }
    let (u, p) = (&at.point.state, at.point.parameter);
    check_range(range, p)?;
    let n = u.len();
    let e = problem.evaluate(u, p)?;
    let v = null_vector(&e.jacobian, 2.0, p)?;
    let mut doubled = problem.doubled();
    let mut tracer = Tracer {
        problem: &mut doubled,
        options: *options,
        evaluations: 1,
    };
    let mut t = v.clone();
    t.push(0.0);
    let origin = BranchPoint {
        parameter: p,
        state: u.clone(),
        tangent: t,
        multipliers: Vec::new(),
        stable: false,
        arclength: 0.0,
    };
    // G_p of the doubled map at the predictor, for the first corrector: at the bifurcation
    // point itself it may vanish along with ∂G/∂u's null direction (a trivial orbit), which
    // would make the bordered system singular.
    let z = predictor(&origin, options.initial_step);
    let e2 = tracer.evaluate(&z[..n], p)?;
    let gp = tracer.parameter_derivative(&z[..n], p, &e2.residual)?;
    let first = tracer.point_at(&origin, &gp, options.initial_step)?;
    debug_assert_eq!(first.point.state.len(), n);
    Ok(tracer.trace(first, range))
}

/// A unit vector in the near-null space of J + shift·I, by three steps of inverse iteration.
fn null_vector(j: &Mat<f64>, shift: f64, border_parameter: f64) -> Result<Vec<f64>, AnalysisError> {
    let n = j.nrows();
    let a = Mat::<f64>::from_fn(n, n, |r, c| j[(r, c)] + if r == c { shift } else { 0.0 });
    let lu = a.partial_piv_lu();
    #[allow(clippy::cast_precision_loss)]
    let mut w = Mat::<f64>::from_fn(n, 1, |i, _| 1.0 + 0.1 * i as f64);
    for _ in 0..3 {
        w = lu.solve(&w);
        let norm = (0..n).map(|i| w[(i, 0)] * w[(i, 0)]).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(AnalysisError::NoBranchPoint {
                parameter: border_parameter,
                iterations: 0,
                residual: f64::INFINITY,
            });
        }
        for i in 0..n {
            w[(i, 0)] /= norm;
        }
    }
    Ok((0..n).map(|i| w[(i, 0)]).collect())
}
