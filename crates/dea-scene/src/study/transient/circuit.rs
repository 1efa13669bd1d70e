//! A transient through the scene's driving circuit (`[circuit]`): the run alone, with the
//! film's voltage, the source's current and the charge beside the motion, and what the summary
//! and `dea simulate` report of it (the energy balance, the current's peak and rms, the
//! current limit's switches).

use dea_dynamics::{Circuit, CircuitTrajectory, Model, simulate_circuit};
use serde_json::{Value, json};

use super::{Plan, TransientRun};
use crate::answer::Answer;
use crate::charts::{ChartError, Charts};
use crate::plot::Series;
use crate::tables::{Table, number};

/// The columns of a run through a circuit, SI units.
pub(crate) const CIRCUIT_COLUMNS: [&str; 6] = [
    "time",
    "displacement",
    "velocity",
    "film_voltage",
    "current",
    "charge",
];

/// The run of `model` through `circuit`, under its drive, sampled as its timing asks.
pub(super) fn circuit_run(plan: &Plan, model: &Model, circuit: &Circuit) -> Answer<TransientRun> {
    let (drive, sampling) = plan.drive_and_sampling()?;
    let run = simulate_circuit(model, circuit, &drive, &sampling, &plan.simulation)
        .map_err(dea_analysis::AnalysisError::from)?;
    if let Some(ev) = run.motion.event {
        return Err(dea_analysis::AnalysisError::TransientStopped(ev).into());
    }
    Ok(TransientRun::Circuit(Box::new(run)))
}

/// The run's samples as the table `name`, displacements from D0 (`d0`, m).
pub(crate) fn circuit_table(name: &str, run: &CircuitTrajectory, d0: f64) -> Table {
    let mut table = Table::new(name, &CIRCUIT_COLUMNS);
    let m = &run.motion;
    for k in 0..m.time.len() {
        table.rows.push(vec![
            number(m.time[k]),
            number(m.position[k] - d0),
            number(m.velocity[k]),
            number(run.film_voltage[k]),
            number(run.current[k]),
            number(run.charge[k]),
        ]);
    }
    table
}

/// The electrical figures of a run: the energy balance, the source current's peak and rms
/// over the samples, the film voltage's peak, and the current limit's switches.
pub(crate) fn circuit_summary(run: &CircuitTrajectory) -> Value {
    let i = &run.current;
    #[allow(clippy::cast_precision_loss)]
    let rms = (i.iter().map(|x| x * x).sum::<f64>() / i.len().max(1) as f64).sqrt();
    let peak = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    json!({
        "energy": run.energy,
        "peak_current": peak(i),
        "rms_current": rms,
        "peak_film_voltage": peak(&run.film_voltage),
        "switches": run.switches,
    })
}

/// The film's and the source's voltages against time, and the source's current.
pub(super) fn circuit_charts(
    run: &CircuitTrajectory,
    charts: &mut Charts<'_>,
) -> Result<(), ChartError> {
    let name = charts.name().to_string();
    let t = &run.motion.time;
    let line = |label: &str, v: &[f64], scale: f64| {
        Series::line(
            label,
            t.iter().zip(v).map(|(t, v)| (*t, v * scale)).collect(),
        )
    };
    charts.add(
        "_voltage",
        format!("{name}: voltages"),
        "time (s)",
        "voltage (kV)",
        vec![
            line("source", &run.source_voltage, 1e-3),
            line("film", &run.film_voltage, 1e-3),
        ],
    )?;
    charts.add(
        "_current",
        format!("{name}: source current"),
        "time (s)",
        "current (mA)",
        vec![line("source current", &run.current, 1e3)],
    )
}
