//! The steady amplitude by brute force: integrate period after period from a start until the
//! amplitude stops changing. The slowest way to a steady state, kept because it is the one a
//! reader can check by eye and the reference the work-precision tables compare shooting and
//! harmonic balance with (docs/performance.md).

use dea_dynamics::{Model, RunStats, Sampling, SimulationOptions, SolverOptions, simulate};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::forcing::SineForcing;

/// Options of a settled transient.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SettleOptions {
    /// The ODE solver.
    pub solver: SolverOptions,
    /// Stop when the amplitude of one period differs from the last one's by less than this
    /// fraction.
    pub change: f64,
    /// Samples per forcing period for the extremes (at least 8).
    pub samples_per_period: usize,
    /// The most periods integrated before giving up (at least 2).
    pub max_periods: usize,
}

impl Default for SettleOptions {
    fn default() -> Self {
        Self {
            solver: SolverOptions {
                rtol: 1e-10,
                atol: 1e-16,
                ..SolverOptions::default()
            },
            change: 1e-7,
            samples_per_period: 256,
            max_periods: 20_000,
        }
    }
}

/// A settled amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settled {
    /// Half the peak-to-peak of D over the last period, in m.
    pub amplitude: f64,
    /// Periods integrated.
    pub periods: usize,
    /// The state (D, Ḋ) at the end of the last period, in m and m/s: a start for shooting.
    pub state: [f64; 2],
    /// The total cost.
    pub stats: RunStats,
}

/// Integrates `model` under `forcing` period by period from `start` (by default the
/// reference position at rest) until the amplitude changes by less than `options.change`
/// between periods. Errors when it has not settled after `options.max_periods`, or when a
/// period stops at an event.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::settle::{settled_amplitude, SettleOptions};
/// use dea_dynamics::{Damping, Model};
/// // Heavy damping settles in a few periods.
/// let m = Model::paper().with_damping(Damping::Constant(5.0))?;
/// let o = SettleOptions { change: 1e-6, ..SettleOptions::default() };
/// let s = settled_amplitude(&m, &SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 10.0 })?, None, &o)?;
/// assert!(s.amplitude > 0.0 && s.periods < 200);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn settled_amplitude(
    model: &Model,
    forcing: &SineForcing,
    start: Option<[f64; 2]>,
    options: &SettleOptions,
) -> Result<Settled, AnalysisError> {
    options.solver.validate()?;
    check::positive("change", options.change)?;
    let n = check::count(
        "samples_per_period",
        options.samples_per_period,
        8,
        usize::MAX,
        "at least 8",
    )?;
    let max_periods = check::count(
        "max_periods",
        options.max_periods,
        2,
        usize::MAX,
        "at least 2",
    )?;
    let period = forcing.period();
    let drive = forcing.to_drive();
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=n).map(|i| period * i as f64 / n as f64).collect();
    let mut x = start;
    let mut last = f64::NAN;
    let mut stats = RunStats::default();
    for periods in 1..=max_periods {
        let opts = SimulationOptions {
            solver: options.solver,
            initial: x,
            ..SimulationOptions::default()
        };
        // Every period starts at t = 0 of the forcing.
        let r = simulate(model, &drive, &Sampling::Times(times.clone()), &opts)?;
        if let Some(event) = r.event {
            return Err(AnalysisError::TransientStopped(event));
        }
        stats = stats + r.stats;
        #[allow(clippy::cast_precision_loss)]
        let (hi, lo) = sampled_extremes(&r.position, &r.velocity, period / n as f64);
        let amplitude = 0.5 * (hi - lo);
        let end = [r.position[n], r.velocity[n]];
        x = Some(end);
        if (amplitude / last - 1.0).abs() < options.change {
            return Ok(Settled {
                amplitude,
                periods,
                state: end,
                stats,
            });
        }
        last = amplitude;
    }
    Err(AnalysisError::NotSettled {
        periods: max_periods,
        change: options.change,
    })
}
