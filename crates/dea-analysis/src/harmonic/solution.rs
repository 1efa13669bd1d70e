//! A solution of harmonic balance for any [`HarmonicProblem`]: the converged coefficients with
//! the residual on the fine grid, the error estimate, the extremes and the start; and the
//! film models that pose such problems ([`HarmonicModel`]), whose Newton's method from their
//! own first guess is written once here.

use std::f64::consts::TAU;

use dea_dynamics::DynamicsError;

use super::problem::{Converged, HarmonicProblem, Samples, converge, evaluate};
use super::{HarmonicWorkspace, check_workspace};
use crate::AnalysisError;
use crate::forcing::SineForcing;

/// A film model that poses a [`HarmonicProblem`] at each sine forcing: the elastic
/// [`dea_dynamics::Model`] and the viscous [`dea_dynamics::ViscousModel`].
pub trait HarmonicModel {
    /// The problem at one forcing.
    type Problem<'a>: HarmonicProblem
    where
        Self: 'a;
    /// The problem under `forcing` over orbits of `period` (the forcing's own, or 1/f along a
    /// branch in the bias), unchecked.
    fn problem(
        &self,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<Self::Problem<'_>, AnalysisError>;
    /// Checks `forcing` before its orbits are sought: the film's static failure above the
    /// drive's peak voltage.
    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError>;
    /// Every state's coefficients with `harmonics` harmonics where no guess is given: the
    /// equilibrium at the drive's root-mean-square voltage (the branches relaxed there).
    fn first_guess(
        &self,
        forcing: &SineForcing,
        harmonics: usize,
    ) -> Result<Vec<f64>, AnalysisError>;
    /// The period of the orbits under `forcing`: by default the forcing's own (1/(2f) without
    /// a bias, where the force is even in the voltage); a model whose states follow the
    /// voltage's sign (a circuit's charge) takes 1/f.
    fn period(&self, forcing: &SineForcing) -> f64 {
        forcing.period()
    }
}

/// Newton's method on `model`'s problem under `forcing` in `ws`, from `guess` or the model's
/// first guess, to `tolerance` in at most `max_iterations` steps.
pub(crate) fn converge_model<M: HarmonicModel>(
    ws: &mut HarmonicWorkspace,
    model: &M,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    (tolerance, max_iterations): (f64, usize),
) -> Result<Converged, AnalysisError> {
    model.check_forcing(forcing)?;
    let problem = model.problem(forcing, model.period(forcing))?;
    let guess = match guess {
        Some(g) => g.to_vec(),
        None => model.first_guess(forcing, ws.harmonics())?,
    };
    converge(ws, &problem, guess, tolerance, max_iterations)
}

/// A periodic orbit of a [`HarmonicProblem`] by harmonic balance: its coefficients, extremes,
/// start and error estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicSolution {
    /// D's Fourier coefficients [a0, a1, b1, …, aH, bH], then each internal state's: blocks
    /// of 2H + 1.
    pub coefficients: Vec<f64>,
    /// Half the peak-to-peak of D.
    pub amplitude: f64,
    /// The mean of D (a0).
    pub mean: f64,
    /// The largest D over the period.
    pub max: f64,
    /// The smallest D over the period.
    pub min: f64,
    /// (D, Ḋ) then each internal state at τ = 0.
    pub start: Vec<f64>,
    /// The largest force residual on the grid eight times finer, in N.
    pub residual_force: f64,
    /// That residual plus the force the flows' residuals make (|∂F/∂z_i| |flow residual_i|,
    /// the z error taken as the scaled residual itself), over the problem's stiffness near
    /// the mean: an estimate of the error in D.
    pub error_estimate: f64,
    /// Samples of the fine grid the problem could not evaluate (left out of the residual),
    /// with the first one's error: the orbit leaves the travel between the solution's samples.
    pub unevaluated: Option<(usize, DynamicsError)>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Evaluations of the force balance.
    pub force_evaluations: u64,
}

/// The orbit of `problem` by harmonic balance with the options' harmonics (`ws` built for
/// them), from the coefficients `guess` (every state's, blocks of 2H + 1). The one
/// implementation behind every film model's harmonic balance.
///
/// # Errors
/// Invalid options, a workspace of other harmonics or a guess of the wrong length;
/// [`AnalysisError::OrbitLeavesTravel`] where a sample cannot be evaluated;
/// [`AnalysisError::NoPeriodicOrbit`] where Newton's method does not converge.
pub fn harmonic_balance_of(
    ws: &mut HarmonicWorkspace,
    problem: &impl HarmonicProblem,
    guess: Vec<f64>,
    options: &super::HarmonicOptions,
) -> Result<HarmonicSolution, AnalysisError> {
    options.validate()?;
    check_workspace(ws, options.harmonics)?;
    let converged = converge(
        ws,
        problem,
        guess,
        options.tolerance,
        options.max_iterations,
    )?;
    Ok(finish(ws, problem, converged))
}

/// The solution of converged coefficients: the residual on the fine grid, the extremes and
/// the start.
pub(crate) fn finish(
    ws: &HarmonicWorkspace,
    problem: &impl HarmonicProblem,
    converged: Converged,
) -> HarmonicSolution {
    let Converged {
        coefficients: c,
        iterations,
        force_evaluations,
    } = converged;
    let nz = problem.flow_scales().len();
    let dim = 2 * ws.harmonics() + 1;
    let mut fine = Samples::new(nz, ws.fine.n);
    // With `skip`, evaluation does not fail.
    let skipped = evaluate(problem, &ws.fine, &c, &mut fine, true).unwrap_or(ws.fine.n);
    let k = problem.stiffness_near(c[0]);
    let (mut residual_force, mut error) = (0.0_f64, 0.0_f64);
    for j in 0..ws.fine.n {
        let f = fine.residual[0][j].abs();
        let from_flow: f64 = (0..nz)
            .map(|i| (fine.force_z[i][j] * fine.residual[1 + i][j]).abs())
            .sum();
        residual_force = residual_force.max(f);
        error = error.max((f + from_flow) / k);
    }
    let period = problem.block().period;
    let (max, min) = super::series_extremes(ws, &c[..dim], period);
    let omega = TAU / period;
    let [d0, v0, _] = ws.coarse.state(&c[..dim], omega, 0);
    let mut start = vec![d0, v0];
    start.extend(
        c[dim..]
            .chunks(dim)
            .map(|b| ws.coarse.state(b, omega, 0)[0]),
    );
    HarmonicSolution {
        amplitude: 0.5 * (max - min),
        mean: c[0],
        max,
        min,
        start,
        residual_force,
        error_estimate: error,
        unevaluated: fine.first_error.map(|e| (skipped, e)),
        iterations,
        force_evaluations: force_evaluations + (ws.fine.n - skipped) as u64,
        coefficients: c,
    }
}
