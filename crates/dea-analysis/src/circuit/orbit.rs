//! Shooting through a circuit: [`CircuitModel`] as a [`PeriodicModel`] of (D, Ḋ, v), its
//! orbit by the one Newton iteration of [`crate::periodic`] ([`circuit_orbit`]), a response
//! over frequencies ([`circuit_response`]) and the roll-off beside the direct drive
//! ([`roll_off`]). The cycle's distortion comes from the samples' discrete Fourier transform
//! (spectrally accurate on a periodic orbit).

use dea_dynamics::{
    Circuit, Drive, Events, Model, RunStats, Sampling, SimulationOptions, SolverOptions,
    circuit_flow_map, simulate_circuit_from,
};
use serde::{Deserialize, Serialize};

use super::{CircuitCycle, CircuitSeries, PeriodSamples, cycle_of};
use crate::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::forcing::SineForcing;
use crate::margins::{OrbitMargins, film_voltage_margins};
use crate::periodic::{PeriodMap, PeriodicModel, fixed_point};
use crate::shooting::ShootingOptions;
use crate::spectrum::amplitude_spectrum;
use crate::viscous::monodromy_moduli;

/// A model with the circuit that drives it: what shooting needs of it.
#[derive(Debug, Clone, Copy)]
pub struct CircuitModel<'a> {
    /// The films, the block and its damping.
    pub model: &'a Model,
    /// The circuit.
    pub circuit: &'a Circuit,
}

/// The film voltage's residual scale in shooting, in V: a volt of 1e-12 of a kilovolt's
/// tolerance is far below any amplifier's noise.
const VOLTAGE_SCALE: f64 = 1e3;

impl CircuitModel<'_> {
    fn run(
        &self,
        drive: &Drive,
        x: &[f64],
        times: Vec<f64>,
        solver: &SolverOptions,
    ) -> Result<dea_dynamics::CircuitTrajectory, AnalysisError> {
        Ok(simulate_circuit_from(
            self.model,
            self.circuit,
            drive,
            [x[0], x[1], x[2]],
            &Sampling::Times(times),
            &SimulationOptions {
                solver: *solver,
                initial: None,
                events: Events {
                    frames: true,
                    failure: false,
                },
            },
        )?)
    }
}

impl PeriodicModel for CircuitModel<'_> {
    fn states(&self) -> usize {
        3
    }

    fn scale(&self, i: usize, period: f64) -> f64 {
        let l0 = self.model.actuator().geometry().support_length();
        match i {
            0 => l0,
            1 => l0 * std::f64::consts::TAU / period,
            _ => VOLTAGE_SCALE,
        }
    }

    fn travel(&self) -> (f64, f64) {
        self.model.actuator().evaluable_travel()
    }

    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError> {
        let map = circuit_flow_map(
            self.model,
            self.circuit,
            drive,
            0.0,
            [x[0], x[1], x[2]],
            duration,
            solver,
        )?;
        Ok(PeriodMap {
            state: map.state.to_vec(),
            jacobian: map.jacobian.iter().map(|r| r.to_vec()).collect(),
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
        let run = self.run(drive, x, vec![0.0, duration], solver)?;
        if let Some(ev) = run.motion.event {
            return Err(AnalysisError::TransientStopped(ev));
        }
        let k = run.motion.time.len() - 1;
        Ok((
            vec![
                run.motion.position[k],
                run.motion.velocity[k],
                run.film_voltage[k],
            ],
            run.motion.stats,
        ))
    }

    /// 1/f: the film's voltage changes sign with the drive's.
    fn period(&self, forcing: &SineForcing) -> f64 {
        1.0 / forcing.frequency()
    }

    /// The slower of the block's 2M/ζ and the circuit's electrical time constant at D0.
    fn decay_time(&self, frequency: f64) -> f64 {
        let a = self.model.actuator();
        let mechanical =
            2.0 * self.model.mass() / self.model.damping().at_frequency(frequency).max(1e-12);
        let electrical = a
            .capacitance(a.reference_position())
            .map_or(0.0, |c| self.circuit.time_constant(c.capacitance));
        mechanical.max(electrical)
    }
}

/// A periodic orbit through a circuit, with its cycle's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircuitOrbit {
    /// The drive frequency f, in Hz.
    pub frequency: f64,
    /// The orbit's period 1/f, in s.
    pub period: f64,
    /// (D, Ḋ, v) at t = 0, in m, m/s and V.
    pub start: [f64; 3],
    /// Half the peak-to-peak of D over the sampled period, in m.
    pub amplitude: f64,
    /// The time average of D, in m.
    pub mean: f64,
    /// The moduli of the Floquet multipliers, largest first.
    pub multipliers: Vec<f64>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// Newton iterations of the converged round.
    pub iterations: usize,
    /// The residual there: shooting's scaled state residual of its converged round, or
    /// harmonic balance's error estimate over L0.
    pub residual: f64,
    /// The cycle's electrical figures.
    pub cycle: CircuitCycle,
    /// The cycle's margins to the frames and to the active film's failure at the film's own
    /// voltage (not the source's).
    pub margins: OrbitMargins,
    /// The cost.
    pub stats: RunStats,
    /// Harmonic balance's series and error figures; none for shooting.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series: Option<CircuitSeries>,
}

/// The periodic orbit of `model` through `circuit` under `forcing`, from `guess` (D, Ḋ, v) or
/// from the static equilibrium at the drive's rms voltage with the film at the bias, and its
/// cycle sampled at `options.samples` points.
///
/// # Errors
/// A circuit with a current limit, or a method other than dea-ode's (from the flow map); as
/// [`crate::shooting::periodic_orbit`] otherwise.
pub fn circuit_orbit(
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
    guess: Option<[f64; 3]>,
    options: &ShootingOptions,
) -> Result<CircuitOrbit, AnalysisError> {
    options.validate()?;
    let films = model.actuator();
    forcing.check_below_failure(films)?;
    let x0 = match guess {
        Some(g) => g,
        None => [forcing.rms_position(films)?, 0.0, forcing.bias()],
    };
    orbit_from(model, circuit, forcing, x0, options)
}

/// [`circuit_orbit`] from `x0` (D, Ḋ, v), the drive's peak unchecked against the static
/// failure: the film behind a circuit sees less than the source, and the orbit's margins at
/// its own voltage judge it (the envelope's continuation).
pub(crate) fn orbit_from(
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
    x0: [f64; 3],
    options: &ShootingOptions,
) -> Result<CircuitOrbit, AnalysisError> {
    let frequency = forcing.frequency();
    let period = 1.0 / frequency;
    let drive = forcing.to_drive();
    let driven = CircuitModel { model, circuit };
    let mut stats = RunStats::default();
    let found = fixed_point(
        &driven,
        &drive,
        frequency,
        period,
        x0.to_vec(),
        &options.newton(),
        &mut stats,
    )?;
    let start = [found.start[0], found.start[1], found.start[2]];
    let multipliers = monodromy_moduli(&found.monodromy)?;
    let n = options.samples;
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=n).map(|k| period * k as f64 / n as f64).collect();
    let run = driven.run(&drive, &start, times, &options.solver)?;
    if let Some(ev) = run.motion.event {
        return Err(AnalysisError::TransientStopped(ev));
    }
    stats = stats + run.motion.stats;
    // The rate is immaterial: bin k is the k-th harmonic of the period the samples span.
    let (_, magnitude) = amplitude_spectrum(&run.motion.position[..n], 1.0);
    let below_nyquist = &magnitude[..magnitude.len().min(n.div_ceil(2))];
    let samples = PeriodSamples {
        source_voltage: &run.source_voltage[..n],
        current: &run.current[..n],
        film_voltage: &run.film_voltage[..n],
    };
    let cycle = cycle_of(&samples, &run.energy, below_nyquist, forcing);
    let margins = film_voltage_margins(
        model.actuator(),
        &run.motion.time[..n],
        &run.motion.position[..n],
        &run.film_voltage[..n],
    )?;
    let d = &run.motion.position[..n];
    // The extremes refined between samples by the cubic Hermite interpolant, as shooting's.
    #[allow(clippy::cast_precision_loss)]
    let (max, min) = sampled_extremes(
        &run.motion.position,
        &run.motion.velocity,
        period / n as f64,
    );
    #[allow(clippy::cast_precision_loss)]
    let mean = d.iter().sum::<f64>() / n as f64;
    Ok(CircuitOrbit {
        frequency,
        period,
        start,
        amplitude: 0.5 * (max - min),
        mean,
        stable: multipliers.first().is_some_and(|m| *m < 1.0),
        multipliers,
        iterations: found.iterations,
        residual: found.residual,
        cycle,
        margins,
        stats,
        series: None,
    })
}
