//! The questions of a viscoelastic film (`[[material.branch]]`): `dea creep` and `dea modes`,
//! each a call of `dea_analysis::viscous` with the command's formatting.

use dea_analysis::forcing::SineDrive;
use dea_analysis::response::SteadyMethod;
use dea_analysis::viscous::{creep as creep_of, viscous_modes, viscous_response};
use dea_dynamics::SineVoltages;

use super::output::{csv_table, to_json};
use super::{AskError, Output};
use crate::Scene;

/// `dea creep`: the step response to Φ (`voltage`, V) from rest at D0 with the branches
/// relaxed there, for `duration` (s) at `sample_rate` (Hz): JSON `voltage`,
/// `instantaneous_position`, `relaxed_position`, `final_position` (m), `samples`, `stats`;
/// CSV `time,displacement` (D − D0).
pub fn creep(
    scene: &Scene,
    voltage: f64,
    duration: f64,
    sample_rate: f64,
) -> Result<Output, AskError> {
    let v = scene.viscous_model()?;
    let c = creep_of(&v, voltage, duration, sample_rate, &scene.viscous_solver()?)?;
    let t = &c.run.trajectory;
    let d0 = v.model().actuator().reference_position();
    let json = serde_json::json!({
        "voltage": c.voltage,
        "reference_position": d0,
        "instantaneous_position": c.instantaneous,
        "relaxed_position": c.relaxed,
        "final_position": t.position.last(),
        "samples": t.time.len(),
        "stats": to_json(&t.stats)?,
    });
    let csv = csv_table(
        "time,displacement",
        t.time
            .iter()
            .zip(&t.position)
            .map(|(t, d)| vec![t.to_string(), (d - d0).to_string()]),
    );
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}

/// `dea modes`: the small-signal modes at the relaxed equilibrium under Φdc (`bias`, V):
/// JSON `frequency` (Hz), `damped_frequency` (Hz), `damping_ratio`, `overdamped`,
/// `real_modes` (1/s), `position` (m), `bias` (V); an overdamped vibration has a null damped
/// frequency and damping ratio (empty CSV cells) and `overdamped` true.
pub fn modes(scene: &Scene, bias: f64) -> Result<Output, AskError> {
    let m = viscous_modes(&scene.viscous_model()?, bias)?;
    Ok(Output::row(
        to_json(&m)?,
        "bias,position,frequency,damped_frequency,damping_ratio,overdamped",
        vec![
            m.bias.to_string(),
            m.position.to_string(),
            m.frequency.to_string(),
            m.damped_frequency
                .map(|f| f.to_string())
                .unwrap_or_default(),
            m.damping_ratio.map(|z| z.to_string()).unwrap_or_default(),
            m.overdamped.to_string(),
        ],
    ))
}

/// `dea response` on a viscoelastic scene: each frequency's periodic orbit with the internal
/// states by `method` (harmonic balance by default, shooting, or to a tolerance), the same
/// JSON and CSV contract as the elastic response (`frequency,amplitude,mean,stable,failure`,
/// with `error_estimate,method` before `failure` to a tolerance); the resonance is the largest
/// grid amplitude (`bracketed` when both neighbours have orbits), not refined between grid
/// points. Each point also has its Floquet multipliers' moduli.
pub fn response(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
) -> Result<Output, AskError> {
    let to_tolerance = matches!(method, SteadyMethod::Tolerance(_));
    let v = scene.viscous_model()?;
    let options = scene.viscous_response_options(method)?;
    let drive = SineDrive::new(voltages)?;
    let points = viscous_response(&v, &drive, frequencies, &options);
    let mut rows = Vec::new();
    let mut json = Vec::new();
    for (f, p) in &points {
        match p {
            Ok(o) => {
                let mut cells = vec![
                    f.to_string(),
                    o.amplitude.to_string(),
                    o.mean.to_string(),
                    o.stable.to_string(),
                ];
                if to_tolerance {
                    cells.extend(match o.accuracy {
                        Some(a) => [a.error_estimate.to_string(), a.chosen.label()],
                        None => [String::new(), String::new()],
                    });
                }
                cells.push(String::new());
                rows.push(cells);
                let mut point = serde_json::json!({
                    "frequency": f, "amplitude": o.amplitude, "mean": o.mean, "stable": o.stable,
                    "multipliers": o.multipliers, "iterations": o.iterations,
                });
                if let Some(a) = o.accuracy {
                    point["tolerance"] = a.tolerance.into();
                    point["chosen"] = to_json(&a.chosen)?;
                    point["error_estimate"] = a.error_estimate.into();
                }
                json.push(point);
            }
            Err(e) => {
                // An error that is not about the steady state (a bad argument) is the answer.
                let failure = dea_analysis::reasons::SteadyFailure::from_error(e)
                    .ok_or_else(|| AskError::from(e.clone()))?;
                let mut cells = vec![f.to_string()];
                cells.extend(std::iter::repeat_n(
                    String::new(),
                    if to_tolerance { 5 } else { 3 },
                ));
                cells.push(failure.kind.name().to_string());
                rows.push(cells);
                json.push(serde_json::json!({ "frequency": f, "failure": to_json(&failure)? }));
            }
        }
    }
    let best = points
        .iter()
        .enumerate()
        .filter_map(|(i, (f, p))| p.as_ref().ok().map(|o| (i, *f, o.amplitude)))
        .max_by(|a, b| a.2.total_cmp(&b.2));
    let resonance = best.map(|(i, f, a)| {
        let ok = |j: Option<usize>| j.and_then(|j| points.get(j)).is_some_and(|p| p.1.is_ok());
        serde_json::json!({
            "frequency": f, "amplitude": a,
            "bracketed": ok(i.checked_sub(1)) && ok(Some(i + 1)),
        })
    });
    let header = if to_tolerance {
        "frequency,amplitude,mean,stable,error_estimate,method,failure"
    } else {
        "frequency,amplitude,mean,stable,failure"
    };
    Ok(Output {
        json: serde_json::json!({
            "points": json, "resonance": resonance, "method": method.label(),
        }),
        csv: Some(csv_table(header, rows.into_iter()).into()),
    })
}
