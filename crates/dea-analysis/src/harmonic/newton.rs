//! The damped Newton iteration of harmonic balance, written once for any film model's
//! residual ([`Balance`]): the elastic film's (D's coefficients) and the viscous film's (D's
//! and each internal state's).

use dea_dynamics::DynamicsError;
use faer::Mat;

use crate::AnalysisError;

/// A harmonic-balance residual in Fourier coefficients.
pub(crate) trait Balance {
    /// The residual's coefficients at `c`, into `res`, and the force evaluations that took;
    /// an error where a sample of the orbit cannot be evaluated (it leaves the travel).
    fn residual(&mut self, c: &[f64], res: &mut [f64]) -> Result<u64, DynamicsError>;
    /// The largest residual, in the units of the tolerance.
    fn size(&self, res: &[f64]) -> f64;
    /// The Newton step δ of J δ = −res, with J at the coefficients of the last residual.
    fn step(&mut self, res: &[f64]) -> Mat<f64>;
}

/// How the iteration runs and what it reports.
pub(crate) struct Newton {
    /// The residual size ([`Balance::size`]) at which it has converged.
    pub(crate) tolerance: f64,
    /// Newton steps allowed.
    pub(crate) max_iterations: usize,
    /// The drive frequency, for the errors.
    pub(crate) frequency: f64,
    /// L0, in m: a step that moves D's coefficients by more than a tenth of it is shortened
    /// to that.
    pub(crate) support_length: f64,
    /// How many leading coefficients are D's (2H + 1).
    pub(crate) position: usize,
}

/// Newton's method from `c`: the converged coefficients, the steps taken and the force
/// evaluations. Errors: [`AnalysisError::OrbitLeavesTravel`] where a sample leaves the travel,
/// [`AnalysisError::NoPeriodicOrbit`] after `max_iterations` steps or a step that is not
/// finite.
pub(crate) fn damped_newton(
    balance: &mut impl Balance,
    mut c: Vec<f64>,
    o: &Newton,
) -> Result<(Vec<f64>, usize, u64), AnalysisError> {
    let mut res = vec![0.0; c.len()];
    let (mut iterations, mut evaluations) = (0, 0_u64);
    loop {
        evaluations +=
            balance
                .residual(&c, &mut res)
                .map_err(|e| AnalysisError::OrbitLeavesTravel {
                    frequency: o.frequency,
                    cause: Box::new(e.into()),
                })?;
        let worst = balance.size(&res);
        if worst <= o.tolerance {
            return Ok((c, iterations, evaluations));
        }
        iterations += 1;
        let not_converged = AnalysisError::NoPeriodicOrbit {
            frequency: o.frequency,
            iterations,
            residual: worst,
        };
        if iterations > o.max_iterations || !worst.is_finite() {
            return Err(not_converged);
        }
        let delta = balance.step(&res);
        if (0..c.len()).any(|i| !delta[(i, 0)].is_finite()) {
            return Err(not_converged);
        }
        // Damp steps that move D by more than a tenth of the support length.
        let step = (0..o.position).fold(0.0_f64, |s, i| s.max(delta[(i, 0)].abs()));
        let l0 = o.support_length;
        let scale = if step > 0.1 * l0 {
            0.1 * l0 / step
        } else {
            1.0
        };
        for (i, ci) in c.iter_mut().enumerate() {
            *ci += scale * delta[(i, 0)];
        }
    }
}
