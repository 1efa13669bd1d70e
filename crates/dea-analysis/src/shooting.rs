//! Periodic steady states by shooting, with their Floquet multipliers (Fig. 6, Fig. 7b).
//!
//! Under a sine forcing of period T (1/f, or 1/(2f) without bias) the steady state is a fixed
//! point of the period map P: x(0) ↦ x(T), found by Newton's method,
//! x ← x − (∂P/∂x − I)⁻¹ (P(x) − x), with ∂P/∂x (the monodromy matrix) from the variational
//! equations integrated alongside the orbit ([`dea_dynamics::flow_map`]). Its eigenvalues are
//! the Floquet multipliers ([`crate::floquet`]): the orbit is stable when both lie inside the
//! unit circle, and their product is exp(−ζT/M) (Liouville). A shooting that does not
//! converge is [`AnalysisError::NoPeriodicOrbit`] with its residual.
//!
//! **Amplitude** is half the peak-to-peak of D(t) over one period of the steady state, the
//! extremes found between samples by [`crate::extremes::sampled_extremes`]; the mean is the
//! time average.

use std::f64::consts::TAU;

use dea_dynamics::{
    Drive, DynamicsError, Model, RunStats, Sampling, SimulationOptions, SolverOptions, Trajectory,
    flow_map, simulate,
};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::floquet::{Multiplier, is_stable, multipliers};
use crate::forcing::SineForcing;
use crate::margins::{OrbitMargins, orbit_margins};
use crate::stopping::Stopping;

/// Options of shooting: the trade of speed for accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShootingOptions {
    /// The ODE solver for each period.
    pub solver: SolverOptions,
    /// Convergence: |P(x) − x| below this, with D scaled by L0 and Ḋ by L0 ω. A round also
    /// converges on an iteration that did not halve the residual, once the residual is within
    /// the flow map's own accuracy: `solver`'s rtol |x| + atol, in the same scales. There the
    /// residual is the integration's error (an adaptive integrator's steps, and its map, move
    /// when the start moves by a round-off), which no further iteration reduces; a round that
    /// still converges quadratically halves its residual on every iteration and meets this
    /// tolerance as before.
    pub tolerance: f64,
    /// Newton iterations allowed (in each of the two rounds; see [`periodic_orbit`]).
    pub max_iterations: usize,
    /// Samples of the converged orbit for its amplitude and mean. The extremes between samples
    /// come from the cubic Hermite interpolant, whose error is about (2πmh/T)⁴/384 of the
    /// amplitude for a response with m-th harmonic content: 1024 samples keep it near 1e-10
    /// even for the second harmonic of a biased drive (256 would give about 1e-8).
    pub samples: usize,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self {
            solver: SolverOptions {
                rtol: 1e-10,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            // |ΔD| ≤ 1e-12 L0 (28 fm for the paper's actuator): tight enough for the amplitude of
            // a 10 µm response to 1e-7, a step or two of Newton's quadratic convergence more.
            tolerance: 1e-12,
            max_iterations: 30,
            samples: 1024,
        }
    }
}

impl ShootingOptions {
    /// Checks every option: the solver's, a positive tolerance, at least one Newton iteration
    /// and at least 8 samples.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.solver.validate()?;
        check::positive("tolerance", self.tolerance)?;
        check::at_least_one("max_iterations", self.max_iterations)?;
        check::count("samples", self.samples, 8, usize::MAX, "at least 8")?;
        Ok(())
    }
}

/// A periodic steady state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicOrbit {
    /// The drive frequency f, in Hz.
    pub frequency: f64,
    /// The orbit's period, 1/f or 1/(2f) without bias, in s.
    pub period: f64,
    /// The state (D, Ḋ) at t = 0 (mod the period), in m and m/s.
    pub start: [f64; 2],
    /// Half the peak-to-peak of D over a period, in m.
    pub amplitude: f64,
    /// The time average of D, in m.
    pub mean: f64,
    /// The largest D, in m.
    pub max: f64,
    /// The smallest D, in m.
    pub min: f64,
    /// The Floquet multipliers.
    pub multipliers: [Multiplier; 2],
    /// Whether both multipliers lie inside the unit circle.
    pub stable: bool,
    /// Whether the film's failure margins (Eqs. 9–10) are crossed somewhere on the orbit.
    pub crosses_failure: bool,
    /// The smallest margin over the cycle to each limit (film and frames), and where.
    pub margins: OrbitMargins,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The final relative residual of the period map.
    pub residual: f64,
    /// The cost of finding and sampling the orbit.
    pub stats: RunStats,
}

/// The periodic steady state of `model` under a sine `forcing`, by shooting from `guess` (the
/// state at t = 0; by default the equilibrium at the drive's root-mean-square voltage, at
/// rest). If Newton's method does not converge from the guess, the model is integrated over
/// a few damping times from it and shooting restarts once from there. Errors for a drive that
/// reaches the static failure voltage, a frequency of 0 or below, and a shooting that does not
/// converge.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::shooting::{periodic_orbit, ShootingOptions};
/// use dea_dynamics::Model;
/// // The paper's Fig. 6 case: a stable orbit.
/// let forcing = SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 })?;
/// let orbit = periodic_orbit(&Model::paper(), &forcing, None, &ShootingOptions::default())?;
/// assert!(orbit.stable);
/// let det = orbit.multipliers[0].re * orbit.multipliers[1].re - orbit.multipliers[0].im * orbit.multipliers[1].im;
/// // Liouville: the product of the multipliers is exp(−ζT/M).
/// assert!((det / (-0.181 * orbit.period / 0.01516_f64).exp() - 1.0).abs() < 1e-6);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn periodic_orbit(
    model: &Model,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    options.validate()?;
    forcing.check_below_failure(model)?;
    shoot(model, forcing, guess, options)
}

/// [`periodic_orbit`] without its refusal of a drive whose peak Φdc + Φac reaches the static
/// failure voltage: the orbit does not sit at the static equilibrium, and its own margins
/// ([`PeriodicOrbit::margins`]) say whether its cycle meets a limit (the envelope continues
/// orbits that far). Without a `guess` the drive's root-mean-square voltage must have an
/// equilibrium.
pub fn orbit_past_static_failure(
    model: &Model,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    options.validate()?;
    shoot(model, forcing, guess, options)
}

/// The shooting of [`periodic_orbit`] and [`orbit_past_static_failure`], with valid options.
fn shoot(
    model: &Model,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    let (frequency, period) = (forcing.frequency(), forcing.period());
    let drive = &forcing.to_drive();
    let x0 = match guess {
        Some(g) => g,
        None => [forcing.rms_position(model)?, 0.0],
    };
    let mut stats = RunStats::default();
    let first = newton(model, drive, period, x0, options, &mut stats)?;
    let (x, iterations, residual, monodromy) = match first {
        Newton::Converged(found) => found,
        Newton::Stalled { last: x_last, .. } | Newton::LeftTravel { last: x_last, .. } => {
            // Let the transient settle over about five damping times 2M/ζ (at least ten
            // periods, at most two thousand), then shoot again.
            let zeta = model.damping().at_frequency(frequency).max(1e-12);
            let settle_time = (10.0 * model.mass() / zeta).clamp(10.0 * period, 2000.0 * period);
            let settled = settle(
                model,
                drive,
                x_last,
                settle_time,
                period,
                options,
                &mut stats,
            )?;
            match newton(model, drive, period, settled, options, &mut stats)? {
                Newton::Converged(found) => found,
                Newton::Stalled {
                    iterations,
                    residual,
                    ..
                } => {
                    return Err(AnalysisError::NoPeriodicOrbit {
                        frequency,
                        iterations,
                        residual,
                    });
                }
                Newton::LeftTravel { cause, .. } => {
                    return Err(AnalysisError::OrbitLeavesTravel {
                        frequency,
                        cause: Box::new(cause),
                    });
                }
            }
        }
    };
    let multipliers = multipliers(monodromy);
    let sampled = sample_orbit(model, drive, x, period, options)?;
    stats = stats + sampled.stats;
    Ok(PeriodicOrbit {
        frequency,
        period,
        start: x,
        amplitude: 0.5 * (sampled.max - sampled.min),
        mean: sampled.mean,
        max: sampled.max,
        min: sampled.min,
        multipliers,
        stable: is_stable(&multipliers),
        crosses_failure: sampled.margins.crosses_failure(),
        margins: sampled.margins,
        iterations,
        residual,
        stats,
    })
}

/// One round of Newton's method on the period map from `guess`, without the settling restart
/// of [`periodic_orbit`]: the start of the orbit it converges to, when it converges and the
/// orbit is stable, else `None`. A cheap way to find the attractor near a state.
pub(crate) fn nearby_stable_orbit(
    model: &Model,
    forcing: &SineForcing,
    guess: [f64; 2],
    options: &ShootingOptions,
) -> Option<[f64; 2]> {
    let mut stats = RunStats::default();
    let drive = forcing.to_drive();
    match newton(model, &drive, forcing.period(), guess, options, &mut stats) {
        Ok(Newton::Converged((x, _, _, monodromy))) if is_stable(&multipliers(monodromy)) => {
            Some(x)
        }
        _ => None,
    }
}

/// A converged orbit: start, iterations, residual, monodromy matrix.
type Found = ([f64; 2], usize, f64, [[f64; 2]; 2]);

/// How a round of Newton's method on the period map ended.
enum Newton {
    /// At a fixed point.
    Converged(Found),
    /// Without convergence after `iterations`, at the relative residual `residual`.
    Stalled {
        last: [f64; 2],
        iterations: usize,
        residual: f64,
    },
    /// An iterate's period left the admissible travel (lock-up or a frame).
    LeftTravel {
        last: [f64; 2],
        cause: AnalysisError,
    },
}

/// One round of Newton's method on the period map from x.
fn newton(
    model: &Model,
    drive: &Drive,
    period: f64,
    mut x: [f64; 2],
    options: &ShootingOptions,
    stats: &mut RunStats,
) -> Result<Newton, AnalysisError> {
    let a = model.actuator();
    let l0 = a.geometry().support_length();
    let (lo, hi) = a.evaluable_travel();
    let vscale = l0 * TAU / period;
    let mut residual = f64::INFINITY;
    let mut stopping = Stopping::new(options.tolerance, options.solver.rtol, options.solver.atol);
    for it in 1..=options.max_iterations {
        let map = match flow_map(model, drive, 0.0, x, period, &options.solver) {
            Ok(m) => m,
            Err(e) => {
                let e = AnalysisError::from(e);
                // A guess whose period leaves the admissible travel (lock-up) is not an orbit.
                if e.is_outside_travel() {
                    return Ok(Newton::LeftTravel { last: x, cause: e });
                }
                return Err(e);
            }
        };
        *stats = *stats + map.stats;
        let r = [map.state[0] - x[0], map.state[1] - x[1]];
        residual = (r[0] / l0).abs().max((r[1] / vscale).abs());
        let j = map.jacobian;
        let scales = |i: usize| if i == 0 { l0 } else { vscale };
        if stopping.converged(residual, &x, &map.state, scales) {
            return Ok(Newton::Converged((x, it, residual, j)));
        }
        // (J − I) δ = −r.
        let (a11, a12, a21, a22) = (j[0][0] - 1.0, j[0][1], j[1][0], j[1][1] - 1.0);
        let det = a11 * a22 - a12 * a21;
        if det == 0.0 || !det.is_finite() {
            return Ok(Newton::Stalled {
                last: x,
                iterations: it,
                residual,
            });
        }
        let mut dx = [
            (-r[0] * a22 + r[1] * a12) / det,
            (-a11 * r[1] + a21 * r[0]) / det,
        ];
        // Damp steps that would jump more than a quarter of the travel.
        let limit = 0.25 * (hi - lo);
        if dx[0].abs() > limit {
            let s = limit / dx[0].abs();
            dx = [dx[0] * s, dx[1] * s];
        }
        x = [(x[0] + dx[0]).clamp(lo, hi), x[1] + dx[1]];
    }
    Ok(Newton::Stalled {
        last: x,
        iterations: options.max_iterations,
        residual,
    })
}

/// Integrates from x over `duration` (a whole number of periods) and returns the end state.
fn settle(
    model: &Model,
    drive: &Drive,
    x: [f64; 2],
    duration: f64,
    period: f64,
    options: &ShootingOptions,
    stats: &mut RunStats,
) -> Result<[f64; 2], AnalysisError> {
    let n = (duration / period).ceil();
    let run = run_from(model, drive, x, vec![0.0, n * period], options)?;
    *stats = *stats + run.stats;
    end_state(&run, options.solver.method.name())
}

/// The last state of a run by `solver` that must not stop early.
fn end_state(run: &Trajectory, solver: &'static str) -> Result<[f64; 2], AnalysisError> {
    if let Some(event) = run.event {
        return Err(AnalysisError::TransientStopped(event));
    }
    match (run.position.last(), run.velocity.last()) {
        (Some(&d), Some(&v)) => Ok([d, v]),
        // Every run records its start, so a run without samples means the solver gave none.
        _ => Err(AnalysisError::Dynamics(DynamicsError::Solver {
            solver,
            time: 0.0,
            message: "the run recorded no sample".into(),
        })),
    }
}

/// A run from state x at t = 0, sampled at `times`, stopping only at a frame: the film's
/// failure along an orbit is reported by [`PeriodicOrbit::crosses_failure`] instead.
fn run_from(
    model: &Model,
    drive: &Drive,
    x: [f64; 2],
    times: Vec<f64>,
    options: &ShootingOptions,
) -> Result<dea_dynamics::Trajectory, AnalysisError> {
    Ok(simulate(
        model,
        drive,
        &Sampling::Times(times),
        &SimulationOptions {
            solver: options.solver,
            initial: Some(x),
            events: dea_dynamics::Events {
                frames: true,
                failure: false,
            },
        },
    )?)
}

/// One period of an orbit, sampled: its extremes, mean and margins.
pub(crate) struct Sampled {
    pub(crate) max: f64,
    pub(crate) min: f64,
    pub(crate) mean: f64,
    pub(crate) margins: OrbitMargins,
    pub(crate) stats: RunStats,
}

/// Samples one period of the orbit from x and finds its extremes and mean.
pub(crate) fn sample_orbit(
    model: &Model,
    drive: &Drive,
    x: [f64; 2],
    period: f64,
    options: &ShootingOptions,
) -> Result<Sampled, AnalysisError> {
    let n = options.samples;
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=n).map(|i| period * i as f64 / n as f64).collect();
    let run = run_from(model, drive, x, times, options)?;
    if let Some(event) = run.event {
        return Err(AnalysisError::TransientStopped(event));
    }
    let (d, v) = (&run.position, &run.velocity);
    #[allow(clippy::cast_precision_loss)]
    let (max, min) = sampled_extremes(d, v, period / n as f64);
    // The trapezoid rule over a whole period of a smooth periodic function is spectrally
    // accurate; the last sample repeats the first.
    #[allow(clippy::cast_precision_loss)]
    let mean = d[..n].iter().sum::<f64>() / n as f64;
    let margins = orbit_margins(model.actuator(), drive, &run.time, d)?;
    Ok(Sampled {
        max,
        min,
        mean,
        margins,
        stats: run.stats,
    })
}
