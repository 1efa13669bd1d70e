//! `dea simulate` on a scene with a `[circuit]`: the run with the film's voltage as a state,
//! its samples with the film's voltage, the source's current and the charge, and its
//! electrical figures (the energy balance, the current's peak and rms, the limit's switches);
//! `dea response` on such a scene: each frequency's orbit through the circuit with its cycle.

use dea_analysis::circuit::{CircuitMethod, circuit_response};
use dea_analysis::forcing::{Sine, SineDrive};
use dea_analysis::harmonic::HarmonicOptions;
use dea_analysis::response::SteadyMethod;
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Drive, Sampling, SimulationOptions, SineVoltages, simulate_circuit};

use super::output::{Csv, csv_table, to_json};
use super::{AskError, Output};
use crate::SceneError;
use crate::scene::Scene;
use crate::study::characterisation::circuit_cycle_json;
use crate::study::transient::{CIRCUIT_COLUMNS, circuit_summary, circuit_table};

/// [`super::questions::simulate`] through the scene's circuit. A tolerance on the motion
/// (`--tolerance`, `solver.tolerance`) is refused: the run to a tolerance does not take a
/// circuit yet.
pub(super) fn simulate_with_circuit(
    scene: &Scene,
    (sine, duration, sample_rate, tolerance): (Sine, f64, f64, Option<f64>),
) -> Result<Output, AskError> {
    if tolerance.is_some() || scene.tolerance()?.is_some() {
        return Err(SceneError::invalid(
            "solver.tolerance",
            "(a tolerance on the motion)",
            "absent with a [circuit]: a run to a tolerance does not take a circuit yet (give solver.rtol and solver.atol)",
        )
        .into());
    }
    let (model, circuit) = scene.circuit_model()?;
    let drive = Drive::Sine {
        bias: sine.bias,
        amplitude: sine.amplitude,
        frequency: sine.frequency,
    };
    let options = SimulationOptions {
        solver: scene.solver()?,
        ..SimulationOptions::default()
    };
    let sampling = Sampling::Rate {
        rate: sample_rate,
        duration,
    };
    let run = simulate_circuit(&model, &circuit, &drive, &sampling, &options)
        .map_err(dea_analysis::AnalysisError::from)?;
    if let Some(ev) = run.motion.event {
        return Err(AskError::RunStopped(ev));
    }
    let d0 = model.actuator().reference_position();
    let table = circuit_table("simulate", &run, d0);
    let displacement: Vec<f64> = run.motion.position.iter().map(|d| d - d0).collect();
    let mut json = serde_json::json!({
        "time": &run.motion.time,
        "displacement": displacement,
        "velocity": &run.motion.velocity,
        "film_voltage": &run.film_voltage,
        "current": &run.current,
        "charge": &run.charge,
        "stats": to_json(&run.motion.stats)?,
    });
    json["circuit"] = circuit_summary(&run);
    json["circuit"]["time_constant"] = circuit
        .time_constant(
            model
                .actuator()
                .capacitance(d0)
                .map_err(dea_analysis::AnalysisError::from)?
                .capacitance,
        )
        .into();
    let csv = Csv::deferred(move || csv_table(&CIRCUIT_COLUMNS.join(","), table.rows.into_iter()));
    Ok(Output {
        json,
        csv: Some(csv),
    })
}

/// [`super::questions::response`] through the scene's circuit: each frequency's orbit with
/// the film's voltage a state (from the last one's), by shooting or by harmonic balance of
/// H harmonics of f (a point where the balance fails is shot), with its cycle's figures. A tolerance is refused by `method`: the ladder
/// to a tolerance does not take a circuit yet. The resonance is the grid's largest amplitude
/// (not refined).
pub(super) fn response_with_circuit(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Output, AskError> {
    let shooting = ShootingOptions {
        solver: scene.solver()?,
        ..ShootingOptions::default()
    };
    let through = match method {
        SteadyMethod::Shooting => CircuitMethod::Shooting(shooting),
        SteadyMethod::HarmonicBalance(harmonics) => CircuitMethod::harmonic(
            HarmonicOptions {
                harmonics,
                ..HarmonicOptions::default()
            },
            shooting,
        ),
        SteadyMethod::Tolerance(_) => {
            return Err(AskError::invalid(
                "method",
                method.label(),
                "shooting or harmonic balance with a [circuit]: the ladder to a tolerance does not take the film's voltage as a state yet",
            ));
        }
    };
    let (model, circuit) = scene.circuit_model()?;
    let drive = SineDrive::new(voltages)?;
    let orbits = circuit_response(&model, &circuit, &drive, frequencies, &through, progress);
    let mut points = Vec::new();
    let mut rows = Vec::new();
    let mut peak: Option<(f64, f64)> = None;
    for (f, o) in frequencies.iter().zip(&orbits) {
        match o {
            Ok(o) => {
                let c = &o.cycle;
                if peak.is_none_or(|(_, a)| o.amplitude > a) {
                    peak = Some((*f, o.amplitude));
                }
                points.push(serde_json::json!({
                    "frequency": f, "amplitude": o.amplitude, "mean": o.mean,
                    "stable": o.stable, "multipliers": o.multipliers,
                    "cycle": circuit_cycle_json(o),
                    "method": if o.series.is_some() { "harmonic-balance" } else { "shooting" },
                    "error_estimate": o.series.as_ref().map(|s| s.error_estimate),
                }));
                rows.push(vec![
                    f.to_string(),
                    o.amplitude.to_string(),
                    o.mean.to_string(),
                    o.stable.to_string(),
                    c.electrical_energy.to_string(),
                    c.average_power.to_string(),
                    c.peak_current.to_string(),
                    c.rms_current.to_string(),
                    c.series_loss.to_string(),
                    c.film_voltage_swing.to_string(),
                    o.series
                        .as_ref()
                        .map_or_else(String::new, |s| s.error_estimate.to_string()),
                    String::new(),
                ]);
            }
            Err(e) => {
                let label = crate::answer::PointError::from(e.clone()).label();
                points.push(serde_json::json!({
                    "frequency": f, "failure": { "kind": label, "reason": e.to_string() },
                }));
                let mut r = vec![f.to_string()];
                r.extend(std::iter::repeat_n(String::new(), 10));
                r.push(label.to_string());
                rows.push(r);
            }
        }
    }
    let header = "frequency,amplitude,mean,stable,electrical_energy,average_power,peak_current,rms_current,series_loss,film_voltage_swing,error_estimate,failure";
    let csv = csv_table(header, rows.into_iter());
    let json = serde_json::json!({
        "points": points,
        "resonance": peak.map(|(f, a)| serde_json::json!({
            "frequency": f, "amplitude": a, "bracketed": false,
            "refined": "no: the grid's largest amplitude through the circuit",
        })),
        "method": circuit_method_label(&through),
    });
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}

/// How a circuit's response was found, as its output says.
fn circuit_method_label(method: &CircuitMethod) -> String {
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
