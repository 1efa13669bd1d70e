//! A circuit's steady states over frequencies by either method ([`CircuitMethod`]): the
//! response ([`circuit_response`]), each orbit from the last one's, and the roll-off beside the
//! direct drive ([`roll_off`]).

use dea_dynamics::{Circuit, Model, SolverOptions};
use serde::{Deserialize, Serialize};

use super::harmonic::circuit_harmonic_balance;
use super::orbit::{CircuitOrbit, circuit_orbit};
use crate::AnalysisError;
use crate::forcing::{SineDrive, SineForcing};
use crate::harmonic::{HarmonicOptions, HarmonicWorkspace, harmonic_balance};
use crate::shooting::{ShootingOptions, periodic_orbit};

/// How a circuit's periodic orbits are found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CircuitMethod {
    /// Shooting on (D, Ḋ, v) ([`circuit_orbit`]).
    Shooting(ShootingOptions),
    /// Harmonic balance on D and the charge ([`circuit_harmonic_balance`]), its multipliers
    /// from one integration by `stability`; a point where it fails is shot by `fallback`.
    Harmonic {
        /// The balance's options; the harmonics are of 1/f.
        options: HarmonicOptions,
        /// The solver of the multipliers' integration.
        stability: SolverOptions,
        /// Shooting's options where the balance fails.
        fallback: ShootingOptions,
    },
}

impl CircuitMethod {
    /// Harmonic balance with `options`, its multipliers' integration at rtol 1e-8 and atol
    /// 1e-14 (as a viscous film's), shooting by `fallback` where it fails.
    #[must_use]
    pub fn harmonic(options: HarmonicOptions, fallback: ShootingOptions) -> Self {
        Self::Harmonic {
            options,
            stability: SolverOptions {
                rtol: 1e-8,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            fallback,
        }
    }

    /// The orbit of `model` through `circuit` under `forcing`, from `guess`'s orbit (a
    /// neighbour's), with the workspace `ws` harmonic balance reuses (built on first use).
    fn orbit(
        &self,
        ws: &mut Option<HarmonicWorkspace>,
        (model, circuit): (&Model, &Circuit),
        forcing: &SineForcing,
        guess: Option<&CircuitOrbit>,
    ) -> Result<CircuitOrbit, AnalysisError> {
        match self {
            Self::Shooting(options) => {
                circuit_orbit(model, circuit, forcing, guess.map(|o| o.start), options)
            }
            Self::Harmonic {
                options,
                stability,
                fallback,
            } => {
                let ws = match ws {
                    Some(ws) => ws,
                    None => ws.insert(HarmonicWorkspace::new(options.harmonics)?),
                };
                let seed = guess.and_then(|o| o.series.as_ref());
                circuit_harmonic_balance(ws, model, circuit, forcing, seed, (options, stability))
                    .or_else(|_| {
                        circuit_orbit(model, circuit, forcing, guess.map(|o| o.start), fallback)
                    })
            }
        }
    }

    /// The amplitude of `model`'s orbit under `forcing` with the film at the drive's voltage,
    /// by the same method.
    fn direct_amplitude(&self, model: &Model, forcing: &SineForcing) -> Result<f64, AnalysisError> {
        Ok(match self {
            Self::Shooting(options) => periodic_orbit(model, forcing, None, options)?.amplitude,
            Self::Harmonic { options, .. } => {
                harmonic_balance(model, forcing, None, options)?.amplitude
            }
        })
    }
}

/// The steady response of `model` through `circuit` under `drive` (a bias and an amplitude)
/// at each of `frequencies` (Hz), in their order, by `method`: each point's orbit from the
/// last one's (the first from the static equilibrium). A frequency without an orbit keeps its
/// place with its reason, and does not seed the next; `progress` is told (done, total) after
/// each.
pub fn circuit_response(
    model: &Model,
    circuit: &Circuit,
    drive: &SineDrive,
    frequencies: &[f64],
    method: &CircuitMethod,
    progress: &mut dyn FnMut(usize, usize),
) -> Vec<Result<CircuitOrbit, AnalysisError>> {
    let mut ws = None;
    let mut last: Option<CircuitOrbit> = None;
    let total = frequencies.len();
    frequencies
        .iter()
        .enumerate()
        .map(|(k, &f)| {
            let orbit = drive
                .at(f)
                .and_then(|at| method.orbit(&mut ws, (model, circuit), &at, last.as_ref()));
            last = orbit.as_ref().ok().cloned();
            progress(k + 1, total);
            orbit
        })
        .collect()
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

/// The roll-off of `model`'s steady response through `circuit` under `forcing`'s bias and
/// amplitude at each of `frequencies` (Hz) ([`circuit_response`]), beside the orbit without
/// the circuit by the same method. A point without an orbit keeps its place
/// with its reason.
#[must_use]
pub fn roll_off(
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
    frequencies: &[f64],
    method: &CircuitMethod,
) -> Vec<Result<RollOffPoint, AnalysisError>> {
    let drive = forcing.drive();
    let through = circuit_response(model, circuit, &drive, frequencies, method, &mut |_, _| {});
    through
        .into_iter()
        .zip(frequencies)
        .map(|(with, &f)| {
            let with = with?;
            let at = drive.at(f)?;
            let direct_amplitude = method.direct_amplitude(model, &at)?;
            Ok(RollOffPoint {
                frequency: f,
                amplitude: with.amplitude,
                direct_amplitude,
                ratio: with.amplitude / direct_amplitude,
                film_gain: with.cycle.film_voltage_swing / forcing.amplitude(),
            })
        })
        .collect()
}
