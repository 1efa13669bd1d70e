//! A characterisation through the scene's driving circuit (`[circuit]`): the electrical corner
//! frequency at rest, the cycle on the orbit through the circuit (shooting with the film's
//! voltage a state), and the response's roll-off about the corner.

use dea_analysis::AnalysisError;
use dea_analysis::circuit::{CircuitMethod, CircuitOrbit, RollOffPoint, circuit_orbit, roll_off};
use dea_analysis::forcing::SineForcing;
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Actuator, Circuit, Model};
use serde_json::{Value, json};

use crate::tables::{Table, number};

/// The corner's multiples at which the roll-off is taken.
pub(crate) const ROLL_OFF_FACTORS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];

/// What a circuit adds to a characterisation.
#[derive(Debug, Clone)]
pub struct CircuitFigures {
    /// The circuit.
    pub circuit: Circuit,
    /// C at D0, in F.
    pub capacitance: f64,
    /// Its electrical time constant there, in s.
    pub time_constant: f64,
    /// 1/(2π τ), in Hz.
    pub corner_frequency: f64,
    /// With a drive: at ¼, ½, 1, 2 and 4 times the corner, the response with and
    /// without the circuit.
    pub roll_off: Vec<Result<RollOffPoint, AnalysisError>>,
}

/// The circuit's figures for `actuator` at rest, and with `model` and `forcing` the roll-off.
pub(crate) fn circuit_figures(
    actuator: &Actuator,
    circuit: &Circuit,
    motion: Option<(&Model, &SineForcing)>,
) -> Result<CircuitFigures, AnalysisError> {
    let capacitance = actuator
        .capacitance(actuator.reference_position())?
        .capacitance;
    let corner = circuit.corner_frequency(capacitance);
    let frequencies: Vec<f64> = ROLL_OFF_FACTORS.iter().map(|k| k * corner).collect();
    Ok(CircuitFigures {
        circuit: *circuit,
        capacitance,
        time_constant: circuit.time_constant(capacitance),
        corner_frequency: corner,
        roll_off: motion.map_or_else(Vec::new, |(m, f)| {
            roll_off(
                m,
                circuit,
                f,
                &frequencies,
                &CircuitMethod::Shooting(ShootingOptions::default()),
            )
        }),
    })
}

/// The orbit through the circuit under `forcing`, with its cycle.
pub(crate) fn circuit_cycle(
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
) -> Result<CircuitOrbit, AnalysisError> {
    circuit_orbit(model, circuit, forcing, None, &ShootingOptions::default())
}

/// The circuit's figures as JSON.
pub(crate) fn circuit_json(c: &CircuitFigures) -> Value {
    let mut v = json!({
        "series_resistance": c.circuit.series_resistance,
        "leakage_resistance": c.circuit.leakage_resistance,
        "current_limit": c.circuit.current_limit,
        "rest_capacitance": c.capacitance,
        "time_constant": c.time_constant,
        "corner_frequency": c.corner_frequency,
    });
    if !c.roll_off.is_empty() {
        v["roll_off"] = c
            .roll_off
            .iter()
            .zip(ROLL_OFF_FACTORS)
            .map(|(p, k)| match p {
                Ok(p) => json!({
                    "corner_multiple": k, "frequency": p.frequency, "amplitude": p.amplitude,
                    "direct_amplitude": p.direct_amplitude, "ratio": p.ratio,
                    "film_gain": p.film_gain,
                }),
                Err(e) => json!({
                    "corner_multiple": k, "frequency": k * c.corner_frequency,
                    "error": e.to_string(),
                }),
            })
            .collect();
    }
    v
}

/// A cycle through the circuit as JSON: the contract's fields of a cycle and the circuit's.
pub(crate) fn circuit_cycle_json(o: &CircuitOrbit) -> Value {
    let c = &o.cycle;
    json!({
        "frequency": o.frequency,
        "electrical_energy": c.electrical_energy,
        "average_power": c.average_power,
        "peak_current": c.peak_current,
        "rms_current": c.rms_current,
        "power_factor": c.power_factor,
        "damping_loss": c.damping_loss,
        "series_loss": c.series_loss,
        "leakage_loss": c.leakage_loss,
        "energy_residual": c.residual,
        "peak_film_voltage": c.peak_film_voltage,
        "film_voltage_swing": c.film_voltage_swing,
        "thd": c.thd,
        "thd_fundamental": c.distortion_fundamental,
        "thd_over": super::thd_over(o.frequency, c.distortion_fundamental),
        "amplitude": o.amplitude,
        "mean": o.mean,
        "multipliers": o.multipliers,
        "stable": o.stable,
        "method": if o.series.is_some() {
            "harmonic balance through the circuit, D and the film's charge as Fourier series (period 1/f)"
        } else {
            "shooting through the circuit, the film's voltage a state (period 1/f)"
        },
    })
}

/// The roll-off as the table `name`.
pub(crate) fn roll_off_table(name: &str, c: &CircuitFigures) -> Table {
    let mut t = Table::new(
        name,
        &["corner_multiple", "frequency", "amplitude", "direct_amplitude", "ratio", "film_gain", "status"],
    );
    for (p, k) in c.roll_off.iter().zip(ROLL_OFF_FACTORS) {
        t.rows.push(match p {
            Ok(p) => vec![
                number(k),
                number(p.frequency),
                number(p.amplitude),
                number(p.direct_amplitude),
                number(p.ratio),
                number(p.film_gain),
                "ok".into(),
            ],
            Err(e) => {
                let mut r = vec![number(k), number(k * c.corner_frequency)];
                r.extend(std::iter::repeat_n(String::new(), 4));
                r.push(crate::answer::PointError::from(e.clone()).label().to_string());
                r
            }
        });
    }
    t
}
