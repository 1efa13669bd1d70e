//! `dea simulate` on a scene with a `[circuit]`: the run with the film's voltage as a state,
//! its samples with the film's voltage, the source's current and the charge, and its
//! electrical figures (the energy balance, the current's peak and rms, the limit's switches).

use dea_analysis::forcing::Sine;
use dea_dynamics::{Drive, Sampling, SimulationOptions, simulate_circuit};

use super::output::{Csv, csv_table, to_json};
use super::{AskError, Output};
use crate::SceneError;
use crate::scene::Scene;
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
