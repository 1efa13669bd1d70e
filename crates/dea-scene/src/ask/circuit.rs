//! `dea simulate` on a scene with a `[circuit]`: the run with the film's voltage as a state,
//! its samples with the film's voltage, the source's current and the charge, and its
//! electrical figures (the energy balance, the current's peak and rms, the limit's switches);
//! `dea response` on such a scene: each frequency's orbit through the circuit with its cycle;
//! `dea branch` on one: the branch through the circuit by shooting.

use dea_analysis::circuit::{CircuitBranchOptions, circuit_branch};
use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::{Sine, SineDrive};
use dea_analysis::response::SteadyMethod;
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Drive, Sampling, SimulationOptions, SineVoltages, simulate_circuit};

use super::output::{Csv, csv_table, to_json};
use super::{AskError, Output};
use crate::SceneError;
use crate::scene::Scene;
use crate::study::characterisation::circuit_cycle_json;
use crate::study::frequency_response::circuit::{
    circuit_method, circuit_points_json, circuit_resonance_json, circuit_response_table, respond,
};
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
/// H harmonics of f (a point where the balance fails is shot), with its cycle's figures; the
/// `frequency-response` study's rows and points. A tolerance is refused by `method`. The
/// resonance is the grid's largest amplitude (not refined).
pub(super) fn response_with_circuit(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Output, AskError> {
    let through = circuit_method(scene, method)?;
    let (model, circuit) = scene.circuit_model()?;
    let drive = SineDrive::new(voltages)?;
    let r = respond((&model, &circuit), &drive, frequencies, &through, progress);
    let json = serde_json::json!({
        "points": circuit_points_json(&r),
        "resonance": circuit_resonance_json(&r),
        "method": r.method,
    });
    let csv = circuit_response_table("response", &r).csv();
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}

/// [`super::branch::branch`] through the scene's circuit: the branch by shooting on (D, Ḋ, v)
/// over 1/f ([`circuit_branch`]), each point with its cycle, and a branch in f's resonance.
/// Harmonic balance is refused naming `method`: its continuation takes no internal state yet.
pub(super) fn branch_with_circuit(
    scene: &Scene,
    drive: &SineDrive,
    frequency: f64,
    (parameter, from, to): (DriveParameter, f64, f64),
    method: SteadyMethod,
) -> Result<Output, AskError> {
    if method != SteadyMethod::Shooting {
        return Err(AskError::invalid(
            "method",
            method.label(),
            "shooting with a [circuit] (--method shooting): harmonic balance's continuation does not take the film's charge as a state yet",
        ));
    }
    let (model, circuit) = scene.circuit_model()?;
    let options = CircuitBranchOptions {
        shooting: ShootingOptions {
            solver: scene.solver()?,
            ..ShootingOptions::default()
        },
        ..CircuitBranchOptions::default()
    };
    let b = circuit_branch(
        &model,
        &circuit,
        drive,
        frequency,
        parameter,
        (from, to),
        &options,
    )?;
    let mut table = crate::tables::Table::new(
        "branch",
        &[
            "parameter",
            "amplitude",
            "mean",
            "stable",
            "forward",
            "average_power",
            "rms_current",
            "film_voltage_swing",
        ],
    );
    let number = crate::tables::number;
    for p in &b.points {
        let (o, c) = (&p.orbit, &p.orbit.cycle);
        table.rows.push(vec![
            number(p.parameter),
            number(o.amplitude),
            number(o.mean),
            o.stable.to_string(),
            p.forward.to_string(),
            number(c.average_power),
            number(c.rms_current),
            number(c.film_voltage_swing),
        ]);
    }
    let json = serde_json::json!({
        "parameter": to_json(&b.parameter)?,
        "points": b.points.iter().map(|p| serde_json::json!({
            "parameter": p.parameter, "forward": p.forward, "amplitude": p.orbit.amplitude,
            "mean": p.orbit.mean, "stable": p.orbit.stable, "multipliers": p.orbit.multipliers,
            "cycle": circuit_cycle_json(&p.orbit),
        })).collect::<Vec<_>>(),
        "special": to_json(&b.special)?,
        "resonance": to_json(&b.resonance)?,
        "end": to_json(&b.end)?,
        "method": "shooting through the circuit, the film's voltage a state (period 1/f)",
    });
    Ok(Output {
        json,
        csv: Some(table.csv().into()),
    })
}
