//! `frequency-response` through a scene's `[circuit]`: each grid frequency's orbit with the
//! film's voltage a state (`dea_analysis::circuit::circuit_response`, by harmonic balance or
//! shooting), with its cycle. Its table, point JSON and the method's choice are shared with
//! `dea response` on such a scene (`ask::circuit`).

use dea_analysis::circuit::{CircuitMethod, CircuitOrbit, circuit_response};
use dea_analysis::forcing::SineDrive;
use dea_analysis::harmonic::HarmonicOptions;
use dea_analysis::response::SteadyMethod;
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Circuit, Model};
use serde_json::{Value, json};

use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::scene::Scene;
use crate::study::characterisation::circuit_cycle_json;
use crate::tables::{Table, cells, number, status};

/// A frequency response through a circuit: each drive frequency (Hz) with its orbit.
#[derive(Debug, Clone)]
pub struct CircuitResponse {
    /// How the orbits were sought, in words.
    pub method: String,
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// The orbits.
    pub points: Vec<(f64, Answer<CircuitOrbit>)>,
}

/// The circuit's method for a response's `method`: shooting with the scene's solver, or
/// harmonic balance of the given harmonics of f (shooting where it fails).
///
/// # Errors
/// A tolerance, refused naming `method`: the ladder to a tolerance does not take the film's
/// voltage as a state yet.
pub(crate) fn circuit_method(
    scene: &Scene,
    method: SteadyMethod,
) -> Result<CircuitMethod, SceneError> {
    let shooting = ShootingOptions {
        solver: scene.solver()?,
        ..ShootingOptions::default()
    };
    match method {
        SteadyMethod::Shooting => Ok(CircuitMethod::Shooting(shooting)),
        SteadyMethod::HarmonicBalance(harmonics) => Ok(CircuitMethod::harmonic(
            HarmonicOptions {
                harmonics,
                ..HarmonicOptions::default()
            },
            shooting,
        )),
        SteadyMethod::Tolerance(_) => Err(SceneError::invalid(
            "method",
            method.label(),
            "shooting or harmonic balance with a [circuit]: the ladder to a tolerance does not take the film's voltage as a state yet",
        )),
    }
}

/// How a circuit's response was found, as its output says.
fn method_label(method: &CircuitMethod) -> String {
    match method {
        CircuitMethod::Shooting(_) => {
            "shooting through the circuit, the film's voltage a state".into()
        }
        CircuitMethod::Harmonic { options, .. } => format!(
            "harmonic balance through the circuit, D and the film's charge as Fourier series of {} harmonics of f",
            options.harmonics
        ),
    }
}

/// The response of `model` through `circuit` under `drive` at `frequencies` by `method`,
/// `progress` told (done, total) after each.
pub(crate) fn respond(
    (model, circuit): (&Model, &Circuit),
    drive: &SineDrive,
    frequencies: &[f64],
    method: &CircuitMethod,
    progress: &mut dyn FnMut(usize, usize),
) -> CircuitResponse {
    let orbits = circuit_response(model, circuit, drive, frequencies, method, progress);
    CircuitResponse {
        method: method_label(method),
        bias: drive.bias(),
        amplitude: drive.amplitude(),
        points: frequencies
            .iter()
            .zip(orbits)
            .map(|(f, o)| (*f, o.map_err(PointError::from)))
            .collect(),
    }
}

/// The columns of a circuit response's table.
pub(crate) const CIRCUIT_RESPONSE_COLUMNS: [&str; 12] = [
    "frequency",
    "amplitude",
    "mean",
    "stable",
    "electrical_energy",
    "average_power",
    "peak_current",
    "rms_current",
    "series_loss",
    "film_voltage_swing",
    "error_estimate",
    "status",
];

/// The response's table `name`: a row a frequency.
pub(crate) fn circuit_response_table(name: &str, r: &CircuitResponse) -> Table {
    let mut t = Table::new(name, &CIRCUIT_RESPONSE_COLUMNS);
    for (f, o) in &r.points {
        let mut row = vec![number(*f)];
        row.extend(cells(o, 10, |o| {
            let c = &o.cycle;
            vec![
                number(o.amplitude),
                number(o.mean),
                o.stable.to_string(),
                number(c.electrical_energy),
                number(c.average_power),
                number(c.peak_current),
                number(c.rms_current),
                number(c.series_loss),
                number(c.film_voltage_swing),
                o.series
                    .as_ref()
                    .map(|s| number(s.error_estimate))
                    .unwrap_or_default(),
            ]
        }));
        row.push(status(o));
        t.rows.push(row);
    }
    t
}

/// The largest amplitude of the grid, (f, amplitude).
pub(crate) fn largest_amplitude(r: &CircuitResponse) -> Option<(f64, f64)> {
    r.points
        .iter()
        .filter_map(|(f, o)| o.as_ref().ok().map(|o| (*f, o.amplitude)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Each point as JSON: its orbit and cycle, or why it has none.
pub(crate) fn circuit_points_json(r: &CircuitResponse) -> Vec<Value> {
    r.points
        .iter()
        .map(|(f, o)| match o {
            Ok(o) => json!({
                "frequency": f, "amplitude": o.amplitude, "mean": o.mean,
                "stable": o.stable, "multipliers": o.multipliers,
                "cycle": circuit_cycle_json(o),
                "method": if o.series.is_some() { "harmonic-balance" } else { "shooting" },
                "error_estimate": o.series.as_ref().map(|s| s.error_estimate),
            }),
            Err(e) => json!({
                "frequency": f, "failure": { "kind": e.label(), "reason": e.to_string() },
            }),
        })
        .collect()
}

/// The resonance of a circuit's grid: its largest amplitude, not refined.
pub(crate) fn circuit_resonance_json(r: &CircuitResponse) -> Value {
    largest_amplitude(r).map_or(Value::Null, |(f, a)| {
        json!({
            "frequency": f, "amplitude": a, "bracketed": false,
            "refined": "no: the grid's largest amplitude through the circuit",
        })
    })
}
