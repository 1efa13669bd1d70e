//! `dea characterise`: the actuator's standard figures (issue 34), the same as the
//! `characterisation` study's: along the static curve the capacitance, charge, blocked force,
//! self-sensing sensitivity and force–stroke line; under a sine drive the cycle's energy,
//! power, current and harmonic distortion.

use dea_analysis::forcing::{Sine, SineForcing};

use super::output::csv_table;
use super::{AskError, Output};
use crate::Scene;
use crate::study::characterisation::{
    Characterised, circuit_json, cycle_json, point_json, static_options,
};

/// The static figures at `voltages` (V), with the position resolution for a capacitance noise
/// `capacitance_noise` (F, 1 pF by default), and with `sine` the cycle's figures. A voltage
/// at or past the first failure keeps its place with the reason it has no point.
pub fn characterise(
    scene: &Scene,
    voltages: &[f64],
    sine: Option<Sine>,
    capacitance_noise: Option<f64>,
) -> Result<Output, AskError> {
    let options = static_options(capacitance_noise)?;
    let forcing = sine.map(SineForcing::new).transpose()?;
    let out = Characterised::of(scene, forcing.is_some())?.characterise(
        voltages,
        &options,
        forcing.as_ref(),
    )?;
    // The cycle asked for is the answer's: where it has none, the question fails.
    let cycle = out.cycle.transpose()?;
    let header = "voltage,position,displacement,capacitance,charge,blocked_force,capacitance_slope,position_resolution,failure";
    let rows = out.points.iter().map(|(v, p)| match p {
        Ok(p) => vec![
            v.to_string(),
            p.position.to_string(),
            p.displacement.to_string(),
            p.capacitance.to_string(),
            p.charge.to_string(),
            p.blocked_force.to_string(),
            p.capacitance_slope.to_string(),
            p.position_resolution.to_string(),
            String::new(),
        ],
        Err(e) => {
            let mut r = vec![v.to_string()];
            r.extend(std::iter::repeat_n(String::new(), 7));
            r.push(e.label().to_string());
            r
        }
    });
    let csv = csv_table(header, rows);
    let mut json = serde_json::json!({
        "capacitance_noise": out.capacitance_noise,
        "static": { "points": out.points.iter().map(|(v, p)| match p {
            Ok(p) => point_json(p),
            Err(e) => serde_json::json!({ "voltage": v, "error": e.to_string() }),
        }).collect::<Vec<_>>() },
    });
    if let Some(c) = &cycle {
        json["cycle"] = cycle_json(c);
    }
    if let Some(c) = out.circuit {
        json["circuit"] = circuit_json(&c?);
    }
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}
