//! Periodic orbits with a driving circuit ([`dea_dynamics::Circuit`]): the state is
//! (D, Ḋ, v), the film's voltage a state, and the orbit a fixed point of the period map found
//! by the one Newton iteration of [`crate::periodic`], its monodromy matrix from the circuit's
//! variational equations ([`dea_dynamics::circuit_flow_map`]). The period is the drive's 1/f
//! even without a bias: the film's voltage, unlike the force, changes sign with the drive's.
//!
//! Over the orbit's period, [`CircuitCycle`] gives what the source delivers (∮ Φs i dt, the
//! series resistance's loss included), the power, the source current's peak and rms, the power
//! factor, each loss, and the harmonic distortion of D from the samples' discrete Fourier
//! transform (spectrally accurate on a periodic orbit). A circuit with a current limit is
//! refused here (its flow is not smooth across the switches; a transient serves it).

use dea_dynamics::{
    Circuit, Drive, Events, Model, RunStats, Sampling, SimulationOptions, SolverOptions,
    circuit_flow_map, simulate_circuit_from,
};
use serde::{Deserialize, Serialize};

use crate::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::forcing::{SineDrive, SineForcing};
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
    /// The residual there.
    pub residual: f64,
    /// The cycle's electrical figures.
    pub cycle: CircuitCycle,
    /// The cost.
    pub stats: RunStats,
}

/// The electrical figures of one period 1/f of a circuit's orbit, in SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitCycle {
    /// ∮ Φs i dt, what the source delivers, in J.
    pub electrical_energy: f64,
    /// `electrical_energy` × f, in W.
    pub average_power: f64,
    /// The largest |i| of the source, in A.
    pub peak_current: f64,
    /// Its root-mean-square, in A.
    pub rms_current: f64,
    /// The average power over the source's rms voltage times its rms current.
    pub power_factor: Option<f64>,
    /// ∮ ζ Ḋ² dt, in J.
    pub damping_loss: f64,
    /// ∮ i² Rs dt, in J.
    pub series_loss: f64,
    /// ∮ v²/Rl dt, in J.
    pub leakage_loss: f64,
    /// The energy left unaccounted over the period (delivered less the losses and the change
    /// of the stored energies), in J: the orbit's and the solver's error.
    pub residual: f64,
    /// The largest |v| of the film, in V.
    pub peak_film_voltage: f64,
    /// Half the peak-to-peak of v, in V: beside the drive's amplitude, the circuit's gain.
    pub film_voltage_swing: f64,
    /// The total harmonic distortion of D over the harmonics of `distortion_fundamental`.
    pub thd: Option<f64>,
    /// f with a bias, 2f without, in Hz.
    pub distortion_fundamental: f64,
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
    let frequency = forcing.frequency();
    let period = 1.0 / frequency;
    let drive = forcing.to_drive();
    let x0 = match guess {
        Some(g) => g,
        None => [forcing.rms_position(films)?, 0.0, forcing.bias()],
    };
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
    let cycle = cycle_of(&run, forcing, n);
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
        stats,
    })
}

/// The cycle's figures from one period's `n` + 1 samples (the last repeating the first).
fn cycle_of(
    run: &dea_dynamics::CircuitTrajectory,
    forcing: &SineForcing,
    n: usize,
) -> CircuitCycle {
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    let f = forcing.frequency();
    let i = &run.current[..n];
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / nf).sqrt();
    let peak = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let e = run.energy;
    let average_power = e.delivered * f;
    let (rms_current, rms_voltage) = (rms(i), rms(&run.source_voltage[..n]));
    let fundamental = if forcing.bias() == 0.0 { 2 } else { 1 };
    CircuitCycle {
        electrical_energy: e.delivered,
        average_power,
        peak_current: peak(i),
        rms_current,
        power_factor: (rms_current > 0.0 && rms_voltage > 0.0)
            .then(|| average_power / (rms_voltage * rms_current)),
        damping_loss: e.damping_loss,
        series_loss: e.series_loss,
        leakage_loss: e.leakage_loss,
        residual: e.residual,
        peak_film_voltage: peak(&run.film_voltage[..n]),
        film_voltage_swing: {
            let v = &run.film_voltage[..n];
            let (hi, lo) = v
                .iter()
                .fold((f64::MIN, f64::MAX), |(a, b), x| (a.max(*x), b.min(*x)));
            0.5 * (hi - lo)
        },
        thd: distortion(&run.motion.position[..n], fundamental),
        #[allow(clippy::cast_precision_loss)]
        distortion_fundamental: f * fundamental as f64,
    }
}

/// √(Σ_{m≥2} |X_{mp}|²) / |X_p| of the samples `d` over one period, X_k their discrete
/// Fourier coefficients ([`crate::spectrum::amplitude_spectrum`]) below the Nyquist bin,
/// p = `fundamental`; `None` where |X_p| is zero.
fn distortion(d: &[f64], fundamental: usize) -> Option<f64> {
    // The rate is immaterial: bin k is the k-th harmonic of the period the samples span.
    let (_, magnitude) = amplitude_spectrum(d, 1.0);
    let below_nyquist = &magnitude[..magnitude.len().min(d.len().div_ceil(2))];
    let first = below_nyquist.get(fundamental).copied().unwrap_or(0.0);
    let rest: f64 = below_nyquist
        .iter()
        .skip(2 * fundamental)
        .step_by(fundamental)
        .map(|m| m * m)
        .sum();
    (first > 0.0).then(|| rest.sqrt() / first)
}

/// One frequency of a circuit's roll-off: the motion with and without the circuit, and the
/// film voltage's swing beside the drive's amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RollOffPoint {
    /// f, in Hz.
    pub frequency: f64,
    /// The steady amplitude of D through the circuit, in m.
    pub amplitude: f64,
    /// The steady amplitude of D with the film at the drive's voltage, in m.
    pub direct_amplitude: f64,
    /// `amplitude` / `direct_amplitude`.
    pub ratio: f64,
    /// The film voltage's swing over the drive's amplitude.
    pub film_gain: f64,
}

/// The steady response of `model` through `circuit` under `drive` (a bias and an amplitude)
/// at each of `frequencies` (Hz), in their order: each point's orbit from the last
/// one's (the first from the static equilibrium). A frequency without an orbit keeps its place
/// with its reason; `progress` is told (done, total) after each.
pub fn circuit_response(
    model: &Model,
    circuit: &Circuit,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ShootingOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Vec<Result<CircuitOrbit, AnalysisError>> {
    let mut guess = None;
    let total = frequencies.len();
    frequencies
        .iter()
        .enumerate()
        .map(|(k, &f)| {
            let orbit = drive
                .at(f)
                .and_then(|at| circuit_orbit(model, circuit, &at, guess, options));
            match &orbit {
                Ok(o) => guess = Some(o.start),
                // A failed point does not seed the next.
                Err(_) => guess = None,
            }
            progress(k + 1, total);
            orbit
        })
        .collect()
}

/// The roll-off of `model`'s steady response through `circuit` under `forcing`'s bias and
/// amplitude at each of `frequencies` (Hz) ([`circuit_response`]), beside the orbit without
/// the circuit ([`crate::shooting::periodic_orbit`]). A point without an orbit keeps its place
/// with its reason.
#[must_use]
pub fn roll_off(
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
    frequencies: &[f64],
    options: &ShootingOptions,
) -> Vec<Result<RollOffPoint, AnalysisError>> {
    let drive = forcing.drive();
    let through = circuit_response(model, circuit, &drive, frequencies, options, &mut |_, _| {});
    through
        .into_iter()
        .zip(frequencies)
        .map(|(with, &f)| {
            let with = with?;
            let at = drive.at(f)?;
            let direct = crate::shooting::periodic_orbit(model, &at, None, options)?;
            Ok(RollOffPoint {
                frequency: f,
                amplitude: with.amplitude,
                direct_amplitude: direct.amplitude,
                ratio: with.amplitude / direct.amplitude,
                film_gain: with.cycle.film_voltage_swing / forcing.amplitude(),
            })
        })
        .collect()
}
