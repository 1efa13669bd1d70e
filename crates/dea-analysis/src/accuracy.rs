//! Accuracy on request for transients: a target error in D (m) instead of solver tolerances.
//!
//! The solver's tolerances bound the error of each step, not of the trajectory, so the target
//! is met by measurement: a run at tolerances set from the target (rtol = 0.5 tol / L0,
//! atol = 0.5 tol, in m and m/s; on the paper's Fig. 6 transient Tsit45's error in D is about
//! 0.2 rtol L0) and a run 20 times tighter; the largest difference in D over
//! the samples estimates the first run's error, and usually over-estimates the tighter run's
//! (whose error is, for the methods here, about an order of magnitude smaller). While the
//! estimate exceeds the target, both tolerances shrink by twice the excess and the pair is run
//! again. The answer is the tighter run, with the estimate. Measured over 20 000 random designs
//! and drives (docs/numerics.md), the answer's error was at most 0.11 of the target and the
//! estimate at least 0.89 times the true error; the tests allow a factor 3 below.
//!
//! Below a target of 1e-13 L0 round-off over the thousands of steps of a run is of the order
//! of the target itself: such a target is refused, naming the floor.

use dea_dynamics::{Drive, Method, Model, Sampling, SimulationOptions, SolverOptions, Trajectory};
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::films::FilmRuns;

/// The smallest target, as a fraction of L0, that double precision can deliver.
pub const TOLERANCE_FLOOR: f64 = 1e-13;

/// How much tighter the checking run is.
const TIGHTER: f64 = 20.0;

/// The most pairs of runs before giving up.
const MAX_ROUNDS: usize = 6;

/// How a transient met its target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TransientAccuracy {
    /// The target error in D, in m.
    pub tolerance: f64,
    /// The solver settings of the returned run.
    pub solver: SolverOptions,
    /// The largest difference in D between the returned run and one 20 times looser, in m:
    /// an estimate of the returned run's error, usually above it.
    pub error_estimate: f64,
    /// Runs made.
    pub runs: usize,
}

/// A transient of `model` under `drive`, sampled by `sampling`, with D within `tolerance` (m)
/// of the exact solution; `options` give the method, the initial state and the events (their
/// tolerances are replaced). DOP853 (and the switch, whose stretches include DOP853's) run
/// as Tsit45: its estimate is the one verified over 2 × 10⁴ random cases, where DOP853's
/// (the default method's) fell 3.6 times below the true error in one case of 10⁴ and its
/// answers came to 0.94 of the target (docs/numerics.md); the method used is in the returned
/// settings. Errors for a target that is not finite and positive or below
/// [`TOLERANCE_FLOOR`] × L0, and when six rounds do not meet it.
///
/// # Example
/// ```
/// use dea_analysis::accuracy::simulate_to_tolerance;
/// use dea_dynamics::{Drive, Model, Sampling, SimulationOptions};
/// let (model, drive) = (Model::paper(), Drive::Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 });
/// let sampling = Sampling::Rate { rate: 1e3, duration: 0.5 };
/// let (run, acc) = simulate_to_tolerance(&model, &drive, &sampling, 1e-9, &SimulationOptions::default())?;
/// assert!(acc.error_estimate <= 1e-9 && run.position.len() == 501);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn simulate_to_tolerance<F: FilmRuns>(
    model: &Model<F>,
    drive: &Drive,
    sampling: &Sampling,
    tolerance: f64,
    options: &SimulationOptions,
) -> Result<(Trajectory, TransientAccuracy), AnalysisError> {
    check::positive("tolerance", tolerance)?;
    let l0 = model.films().support_length();
    if tolerance < TOLERANCE_FLOOR * l0 {
        return Err(ParameterError::new(
            "tolerance",
            tolerance,
            "at least the floor of 1e-13 L0 that double precision delivers",
        )
        .into());
    }
    let method = match options.solver.method {
        Method::Dop853 | Method::Auto => Method::Tsit45,
        m => m,
    };
    let at = |scale: f64| SimulationOptions {
        solver: SolverOptions {
            method,
            rtol: 0.5 * tolerance / l0 * scale,
            atol: 0.5 * tolerance * scale,
            ..options.solver
        },
        ..*options
    };
    let r = refine(
        tolerance,
        |scale| Ok(F::simulate(model, drive, sampling, &at(scale))?),
        difference,
    )?;
    if r.estimate > tolerance {
        return Err(AnalysisError::ToleranceNotMet {
            tolerance,
            estimate: r.estimate,
            runs: r.runs,
        });
    }
    Ok((
        r.answer,
        TransientAccuracy {
            tolerance,
            solver: at(r.scale).solver,
            error_estimate: r.estimate,
            runs: r.runs,
        },
    ))
}

/// The answer of [`refine`]: the tighter run of the last pair, the difference of the pair,
/// the tighter run's scale and the runs made.
pub(crate) struct Refined<T> {
    pub answer: T,
    pub estimate: f64,
    pub scale: f64,
    pub runs: usize,
}

/// The pair-of-runs check shared by every answer to a tolerance: `run(scale)` computes with
/// its tolerances multiplied by `scale`; the runs at scale s and s/20 are compared by
/// `difference`, an estimate of the first one's error. While the estimate exceeds
/// `tolerance`, the scale shrinks by twice the excess (at least the checking factor), for at
/// most six rounds. The last pair is returned whether or not it met the tolerance: the
/// caller says what a miss means.
pub(crate) fn refine<T>(
    tolerance: f64,
    mut run: impl FnMut(f64) -> Result<T, AnalysisError>,
    difference: impl Fn(&T, &T) -> Result<f64, AnalysisError>,
) -> Result<Refined<T>, AnalysisError> {
    let mut scale = 1.0;
    let mut loose = run(scale)?;
    let mut runs = 1;
    let mut round = 0;
    loop {
        let tight = run(scale / TIGHTER)?;
        runs += 1;
        round += 1;
        let estimate = difference(&loose, &tight)?;
        if estimate <= tolerance || round == MAX_ROUNDS {
            return Ok(Refined {
                answer: tight,
                estimate,
                scale: scale / TIGHTER,
                runs,
            });
        }
        // Tighten by twice the excess (at least the checking factor), from the tight run on.
        scale /= (2.0 * estimate / tolerance).max(TIGHTER);
        loose = run(scale)?;
        runs += 1;
    }
}

/// The largest |ΔD| over the samples two runs share. Where only one of them stops at an
/// event (the block at a frame, the film at a limit, near the end of the samples), or they
/// stop at different ones, that event is the answer's limit, not a tolerance question.
fn difference(a: &Trajectory, b: &Trajectory) -> Result<f64, AnalysisError> {
    match (a.event, b.event) {
        (Some(x), Some(y)) if x.kind == y.kind => {}
        (None, None) => {}
        (Some(e), _) | (None, Some(e)) => return Err(AnalysisError::TransientStopped(e)),
    }
    Ok(a.position
        .iter()
        .zip(&b.position)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())))
}
