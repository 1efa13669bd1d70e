//! Periodic orbits of any film model as fixed points of its period map: the one Newton
//! iteration of elastic and viscous shooting, written against [`PeriodicModel`].
//!
//! Under a drive of period T the steady state is a fixed point of P: x(0) ↦ x(T). Newton's
//! method takes x ← x − (∂P/∂x − I)⁻¹ (P(x) − x), with ∂P/∂x (the monodromy matrix) from
//! the model's variational equations. A round stops at the tolerance, or where the residual stops falling within the
//! flow map's own accuracy ([`crate::shooting::ShootingOptions::tolerance`]). A round that
//! does not converge, or whose period leaves the travel, is followed by a run of about five
//! decay times from its last iterate, and a second round from there.
//!
//! A model says how to map a state over a period, how to run without the Jacobian, how each
//! state's residual is scaled and which positions its iterates may take; everything else is
//! here. The elastic [`dea_dynamics::Model`] and the viscous [`dea_dynamics::ViscousModel`]
//! implement it in [`crate::shooting`] and [`crate::viscous`]; the test suite runs a linear
//! oscillator with a closed-form orbit through it.

use dea_dynamics::{Drive, DynamicsError, RunStats, SolverOptions, Trajectory};
use dea_numerics::check;
use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::AnalysisError;
use crate::stopping::Stopping;

/// The state after a period and its Jacobian in the start.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodMap {
    /// P(x).
    pub state: Vec<f64>,
    /// ∂P/∂x, rows of the square matrix.
    pub jacobian: Vec<Vec<f64>>,
    /// The run's cost.
    pub stats: RunStats,
}

/// What Newton's method on a period map needs of a film model.
pub trait PeriodicModel {
    /// The number of states, the length of x.
    fn states(&self) -> usize;

    /// The scale of state `i`'s residual for a drive of period `period`: the residual is
    /// max |P(x)ᵢ − xᵢ| / scaleᵢ.
    fn scale(&self, i: usize, period: f64) -> f64;

    /// The positions (state 0) an iterate may take: a step is shortened to a quarter of this
    /// range and its position kept inside it.
    fn travel(&self) -> (f64, f64);

    /// P(x) and ∂P/∂x over `duration` from x at t = 0. An error that
    /// [`AnalysisError::is_outside_travel`] says left the travel ends the round, not the
    /// search.
    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError>;

    /// The state after `duration` from x at t = 0, without the Jacobian, and the run's cost.
    fn advance(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<(Vec<f64>, RunStats), AnalysisError>;

    /// The time in which a free motion's amplitude falls by e at drive frequency `frequency`
    /// (2M/ζ for a damped block), in s.
    fn decay_time(&self, frequency: f64) -> f64;

    /// Checks a forcing before its orbits are sought where its voltages change along a
    /// branch (the film's static failure below the peak voltage); by default every forcing
    /// is admissible.
    fn check_forcing(&self, forcing: &crate::forcing::SineForcing) -> Result<(), AnalysisError> {
        let _ = forcing;
        Ok(())
    }

    /// The period of the orbits under `forcing`: by default the forcing's own (1/(2f) without
    /// a bias, where the force is even in the voltage); a model whose states follow the
    /// voltage's sign (a circuit's film voltage) takes 1/f.
    fn period(&self, forcing: &crate::forcing::SineForcing) -> f64 {
        forcing.period()
    }
}

/// How Newton's method on a period map is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// The ODE solver for each period.
    pub solver: SolverOptions,
    /// The residual at which a round stops (or, stalled, within the flow map's accuracy:
    /// [`crate::shooting::ShootingOptions::tolerance`]).
    pub tolerance: f64,
    /// Newton iterations allowed in each round.
    pub max_iterations: usize,
}

impl NewtonOptions {
    /// Checks every option: the solver's, a positive tolerance, at least one iteration.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.solver.validate()?;
        check::positive("tolerance", self.tolerance)?;
        check::at_least_one("max_iterations", self.max_iterations)?;
        Ok(())
    }
}

/// A fixed point of a period map.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint {
    /// The orbit's start x(0).
    pub start: Vec<f64>,
    /// Newton iterations of the round that converged.
    pub iterations: usize,
    /// Its residual.
    pub residual: f64,
    /// ∂P/∂x at the start (the monodromy matrix), rows.
    pub monodromy: Vec<Vec<f64>>,
}

/// How a round of Newton's method ended.
pub(crate) enum Round {
    /// At a fixed point.
    Converged(FixedPoint),
    /// Without convergence after `iterations`, at the residual `residual`.
    Stalled {
        last: Vec<f64>,
        iterations: usize,
        residual: f64,
    },
    /// An iterate's period left the admissible travel (lock-up or a frame).
    LeftTravel {
        last: Vec<f64>,
        cause: AnalysisError,
    },
}

/// The fixed point of `model`'s period map under `drive` (of frequency `frequency` and
/// period `period`) from `guess`: a round of Newton's method, and, if it does not converge,
/// a run of five decay times (at least ten periods, at most two thousand) and a second
/// round. Errors: [`AnalysisError::NoPeriodicOrbit`] when the second round stalls,
/// [`AnalysisError::OrbitLeavesTravel`] when its period leaves the travel, and the refusal of
/// invalid options ([`NewtonOptions::validate`]).
pub fn fixed_point<M: PeriodicModel + ?Sized>(
    model: &M,
    drive: &Drive,
    frequency: f64,
    period: f64,
    guess: Vec<f64>,
    options: &NewtonOptions,
    stats: &mut RunStats,
) -> Result<FixedPoint, AnalysisError> {
    options.validate()?;
    let last = match round(model, drive, period, guess, options, stats)? {
        Round::Converged(found) => return Ok(found),
        Round::Stalled { last, .. } | Round::LeftTravel { last, .. } => last,
    };
    let settle_time = (5.0 * model.decay_time(frequency)).clamp(10.0 * period, 2000.0 * period);
    let duration = (settle_time / period).ceil() * period;
    let (settled, cost) = model.advance(drive, &last, duration, &options.solver)?;
    *stats = *stats + cost;
    match round(model, drive, period, settled, options, stats)? {
        Round::Converged(found) => Ok(found),
        Round::Stalled {
            iterations,
            residual,
            ..
        } => Err(AnalysisError::NoPeriodicOrbit {
            frequency,
            iterations,
            residual,
        }),
        Round::LeftTravel { cause, .. } => Err(AnalysisError::OrbitLeavesTravel {
            frequency,
            cause: Box::new(cause),
        }),
    }
}

/// One round of Newton's method on the period map from x.
pub(crate) fn round<M: PeriodicModel + ?Sized>(
    model: &M,
    drive: &Drive,
    period: f64,
    mut x: Vec<f64>,
    options: &NewtonOptions,
    stats: &mut RunStats,
) -> Result<Round, AnalysisError> {
    let n = model.states();
    let (lo, hi) = model.travel();
    let scales: Vec<f64> = (0..n).map(|i| model.scale(i, period)).collect();
    let mut residual = f64::INFINITY;
    let mut stopping = Stopping::new(options.tolerance, options.solver.rtol, options.solver.atol);
    for it in 1..=options.max_iterations {
        let map = match model.period_map(drive, &x, period, &options.solver) {
            Ok(m) => m,
            // A guess whose period leaves the admissible travel (lock-up) is not an orbit.
            Err(e) if e.is_outside_travel() => return Ok(Round::LeftTravel { last: x, cause: e }),
            Err(e) => return Err(e),
        };
        *stats = *stats + map.stats;
        let r: Vec<f64> = map.state.iter().zip(&x).map(|(p, q)| p - q).collect();
        residual = r
            .iter()
            .zip(&scales)
            .fold(0.0, |m, (ri, s)| m.max((ri / s).abs()));
        if stopping.converged(residual, &x, &map.state, |i| scales[i]) {
            return Ok(Round::Converged(FixedPoint {
                start: x,
                iterations: it,
                residual,
                monodromy: map.jacobian,
            }));
        }
        let Some(mut step) = newton_step(&map.jacobian, &r) else {
            return Ok(Round::Stalled {
                last: x,
                iterations: it,
                residual,
            });
        };
        // Damp steps that would jump more than a quarter of the travel.
        let limit = 0.25 * (hi - lo);
        if step[0].abs() > limit {
            let s = limit / step[0].abs();
            step.iter_mut().for_each(|v| *v *= s);
        }
        for (xi, s) in x.iter_mut().zip(&step) {
            *xi += s;
        }
        x[0] = x[0].clamp(lo, hi);
    }
    Ok(Round::Stalled {
        last: x,
        iterations: options.max_iterations,
        residual,
    })
}

/// The solution δ of (J − I) δ = −r, or `None` where J − I is singular or δ is not finite:
/// by Cramer's rule for two states, by faer's partially pivoted LU above.
fn newton_step(j: &[Vec<f64>], r: &[f64]) -> Option<Vec<f64>> {
    let n = r.len();
    let step = if n == 2 {
        let (a11, a12, a21, a22) = (j[0][0] - 1.0, j[0][1], j[1][0], j[1][1] - 1.0);
        let det = a11 * a22 - a12 * a21;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        vec![
            (-r[0] * a22 + r[1] * a12) / det,
            (-a11 * r[1] + a21 * r[0]) / det,
        ]
    } else {
        let a = Mat::<f64>::from_fn(n, n, |i, c| j[i][c] - if i == c { 1.0 } else { 0.0 });
        let rhs = Mat::<f64>::from_fn(n, 1, |i, _| -r[i]);
        let dx = a.partial_piv_lu().solve(&rhs);
        (0..n).map(|i| dx[(i, 0)]).collect()
    };
    step.iter().all(|v| v.is_finite()).then_some(step)
}

/// The last (D, Ḋ) of a run by `solver` that must not stop early (a model's
/// [`PeriodicModel::advance`]).
pub(crate) fn last_state(
    run: &Trajectory,
    solver: &SolverOptions,
) -> Result<[f64; 2], AnalysisError> {
    if let Some(event) = run.event {
        return Err(AnalysisError::TransientStopped(event));
    }
    match (run.position.last(), run.velocity.last()) {
        (Some(&d), Some(&v)) => Ok([d, v]),
        // Every run records its start, so a run without samples means the solver gave none.
        _ => Err(AnalysisError::Dynamics(DynamicsError::Solver {
            solver: solver.method.name(),
            time: 0.0,
            message: "the run recorded no sample".into(),
        })),
    }
}
