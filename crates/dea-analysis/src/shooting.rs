//! Periodic steady states by shooting, with their Floquet multipliers (Fig. 6, Fig. 7b).
//!
//! Under a sine forcing of period T (1/f, or 1/(2f) without bias) the steady state is a fixed
//! point of the period map P: x(0) ↦ x(T), found by Newton's method,
//! x ← x − (∂P/∂x − I)⁻¹ (P(x) − x), with ∂P/∂x (the monodromy matrix) from the variational
//! equations integrated alongside the orbit ([`dea_dynamics::flow_map`]). The iteration is
//! the one every film model shares ([`crate::periodic`]). The monodromy matrix's eigenvalues
//! are the Floquet multipliers ([`crate::floquet`]): the orbit is stable when both lie inside the
//! unit circle, and their product is exp(−ζT/M) (Liouville). A shooting that does not
//! converge is [`AnalysisError::NoPeriodicOrbit`] with its residual.
//!
//! **Amplitude** is half the peak-to-peak of D(t) over one period of the steady state, the
//! extremes found between samples by [`crate::extremes::sampled_extremes`]; the mean is the
//! time average.

use std::f64::consts::TAU;

use dea_dynamics::{Drive, Model, RunStats, Sampling, SimulationOptions, SolverOptions};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::films::SteadyFilms;
use crate::floquet::{Multiplier, is_stable, multipliers};
use crate::forcing::SineForcing;
use crate::margins::{OrbitMargins, orbit_margins};
use crate::periodic::{
    NewtonOptions, PeriodMap, PeriodicModel, Round, fixed_point, last_state, round,
};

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
    /// The options of the Newton iteration on the period map.
    pub(crate) fn newton(&self) -> NewtonOptions {
        NewtonOptions {
            solver: self.solver,
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
        }
    }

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
pub fn periodic_orbit<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    options.validate()?;
    forcing.check_below_failure(model.films())?;
    shoot(model, forcing, guess, options)
}

/// [`periodic_orbit`] without its refusal of a drive whose peak Φdc + Φac reaches the static
/// failure voltage: the orbit does not sit at the static equilibrium, and its own margins
/// ([`PeriodicOrbit::margins`]) say whether its cycle meets a limit (the envelope continues
/// orbits that far). Without a `guess` the drive's root-mean-square voltage must have an
/// equilibrium.
pub fn orbit_past_static_failure<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    options.validate()?;
    shoot(model, forcing, guess, options)
}

/// The shooting of [`periodic_orbit`] and [`orbit_past_static_failure`], with valid options.
fn shoot<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<[f64; 2]>,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit, AnalysisError> {
    let (frequency, period) = (forcing.frequency(), forcing.period());
    let drive = &forcing.to_drive();
    let x0 = match guess {
        Some(g) => g,
        None => [forcing.rms_position(model.films())?, 0.0],
    };
    let mut stats = RunStats::default();
    let found = fixed_point(
        model,
        drive,
        frequency,
        period,
        x0.to_vec(),
        &options.newton(),
        &mut stats,
    )?;
    let x = pair(&found.start);
    let multipliers = multipliers(square(&found.monodromy));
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
        iterations: found.iterations,
        residual: found.residual,
        stats,
    })
}

/// One round of Newton's method on the period map from `guess`, without the settling restart
/// of [`periodic_orbit`]: the start of the orbit it converges to, when it converges and the
/// orbit is stable, else `None`. A cheap way to find the attractor near a state.
pub(crate) fn nearby_stable_orbit<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    guess: [f64; 2],
    options: &ShootingOptions,
) -> Option<[f64; 2]> {
    let mut stats = RunStats::default();
    let drive = forcing.to_drive();
    let period = forcing.period();
    match round(
        model,
        &drive,
        period,
        guess.to_vec(),
        &options.newton(),
        &mut stats,
    ) {
        Ok(Round::Converged(found)) if is_stable(&multipliers(square(&found.monodromy))) => {
            Some(pair(&found.start))
        }
        _ => None,
    }
}

/// The two states of the elastic model as an array.
fn pair(x: &[f64]) -> [f64; 2] {
    [x[0], x[1]]
}

/// A 2 × 2 matrix given by rows as an array.
fn square(j: &[Vec<f64>]) -> [[f64; 2]; 2] {
    [pair(&j[0]), pair(&j[1])]
}

/// The elastic film's period map: the state (D, Ḋ), the residual of D scaled by L0 and of Ḋ
/// by L0 ω, its runs stopping only at a frame.
impl<F: SteadyFilms> PeriodicModel for Model<F> {
    fn states(&self) -> usize {
        2
    }

    fn scale(&self, i: usize, period: f64) -> f64 {
        let l0 = self.films().support_length();
        if i == 0 { l0 } else { l0 * TAU / period }
    }

    fn travel(&self) -> (f64, f64) {
        self.films().evaluable_travel()
    }

    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError> {
        let map = F::flow_map(self, drive, pair(x), duration, solver)?;
        Ok(PeriodMap {
            state: map.state.to_vec(),
            jacobian: map.jacobian.iter().map(|row| row.to_vec()).collect(),
            stats: map.stats,
        })
    }

    fn advance(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<(Vec<f64>, RunStats), AnalysisError> {
        let run = run_from(self, drive, pair(x), vec![0.0, duration], solver)?;
        Ok((last_state(&run, solver)?.to_vec(), run.stats))
    }

    fn decay_time(&self, frequency: f64) -> f64 {
        2.0 * self.mass() / self.damping().at_frequency(frequency).max(1e-12)
    }

    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError> {
        forcing.check_below_failure(self.films())
    }
}

/// A run from state x at t = 0, sampled at `times`, stopping only at a frame: the film's
/// failure along an orbit is reported by [`PeriodicOrbit::crosses_failure`] instead.
fn run_from<F: SteadyFilms>(
    model: &Model<F>,
    drive: &Drive,
    x: [f64; 2],
    times: Vec<f64>,
    solver: &SolverOptions,
) -> Result<dea_dynamics::Trajectory, AnalysisError> {
    Ok(F::simulate(
        model,
        drive,
        &Sampling::Times(times),
        &SimulationOptions {
            solver: *solver,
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
pub(crate) fn sample_orbit<F: SteadyFilms>(
    model: &Model<F>,
    drive: &Drive,
    x: [f64; 2],
    period: f64,
    options: &ShootingOptions,
) -> Result<Sampled, AnalysisError> {
    let n = options.samples;
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=n).map(|i| period * i as f64 / n as f64).collect();
    let run = run_from(model, drive, x, times, &options.solver)?;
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
    let margins = orbit_margins(model.films(), drive, &run.time, d)?;
    Ok(Sampled {
        max,
        min,
        mean,
        margins,
        stats: run.stats,
    })
}
