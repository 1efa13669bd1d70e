//! The safe operating envelope through a circuit: at each frequency the largest Φac of the
//! source for which the orbit through the circuit, continued in Φac by shooting from a small
//! drive, is stable and stays inside the frames and below the active film's loss of tension
//! and breakdown at the film's own voltage, by the envelope's one continuation
//! ([`crate::envelope`]). The film sees the source through the circuit's gain |H(f)| (at C of
//! the bias's equilibrium), so the steps and the search bound are those of the direct
//! envelope divided by it: the source may pass the static failure voltage by far where the
//! film does not.

use dea_dynamics::{Circuit, Model, SineVoltages};
use dea_numerics::check;
use rayon::prelude::*;

use super::orbit::{CircuitOrbit, orbit_from};
use crate::AnalysisError;
use crate::envelope::{EnvelopeOptions, EnvelopeOrbit, EnvelopePoint, continue_amplitude};
use crate::films::SteadyFilms;
use crate::forcing::SineDrive;
use crate::margins::OrbitMargins;

impl EnvelopeOrbit for CircuitOrbit {
    fn margins(&self) -> &OrbitMargins {
        &self.margins
    }
    fn stable(&self) -> bool {
        self.stable
    }
    fn stroke(&self) -> f64 {
        2.0 * self.amplitude
    }
}

/// The safe envelope of `model` through `circuit` at each of `frequencies` (Hz, increasing,
/// each > 0) under a source bias Φdc (`bias`, V), in parallel over the frequencies. A
/// frequency where not even a small drive has an orbit gives its error in its place.
///
/// # Errors
/// Invalid options, bias or frequencies; a circuit with a current limit; a bias whose film
/// voltage Φdc Rl/(Rs + Rl) is at or past the static failure.
pub fn circuit_envelope(
    model: &Model,
    circuit: &Circuit,
    bias: f64,
    frequencies: &[f64],
    options: &EnvelopeOptions,
) -> Result<Vec<Result<EnvelopePoint, AnalysisError>>, AnalysisError> {
    options.validate()?;
    circuit.validate()?;
    circuit.without_limit(
        "absent for the envelope: its orbits' flow is not smooth across the limit's switches",
    )?;
    check::finite("bias", bias)?;
    check::increasing_positive("frequencies", frequencies)?;
    let films = model.actuator();
    let failure = films.static_failure()?;
    let (held, _) = circuit.transfer(1.0, 0.0);
    let film_bias = bias * held;
    let room = failure.voltage - film_bias.abs();
    if room <= 0.0 || room.is_nan() {
        return Err(AnalysisError::PastFailure {
            voltage: film_bias,
            mode: failure.mode,
            critical_voltage: failure.voltage,
        });
    }
    let rest = films.equilibrium_position(film_bias)?;
    let capacitance = films.capacitance(rest)?.capacitance;
    let tol = options.tolerance * failure.voltage;
    Ok(frequencies
        .par_iter()
        .map(|&frequency| {
            let (gain, _) = circuit.transfer(capacitance, frequency);
            let orbit_at = |phi: f64, guess: Option<&CircuitOrbit>| {
                let forcing = SineDrive::new(SineVoltages {
                    bias,
                    amplitude: phi,
                })?
                .at(frequency)?;
                let x0 = guess.map_or([rest, 0.0, film_bias], |o| o.start);
                orbit_from(model, circuit, &forcing, x0, &options.shooting)
            };
            let continued = continue_amplitude(orbit_at, (room / gain, tol / gain), options)?;
            Ok(continued.point(frequency))
        })
        .collect())
}
