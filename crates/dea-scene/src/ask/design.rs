//! The designer's questions beyond the paper: calibration to measurements (`dea fit`) and
//! design optimisation (`dea optimise`), each a call of `crate::fit` or
//! `crate::optimise` with the command's parsing and formatting.

use std::path::Path;

use super::output::{csv_table, to_json};
use super::{AskError, Output};
use crate::{Scene, SceneError};

/// The drive of `dea fit`'s amplitude or transient data.
#[derive(Debug, Clone, Copy)]
pub struct FitDrive {
    /// Φac, in V.
    pub amplitude: Option<f64>,
    /// Φdc, in V.
    pub bias: f64,
    /// f, in Hz.
    pub frequency: Option<f64>,
}

/// `dea fit`: `keys` of the scene fitted to the measurements in `data` (a CSV whose header says
/// what they are) under `drive`: JSON `parameters` (each `value`, `std_error`),
/// `residual_rms`, `condition_number`, `correlation`; CSV: the data beside the fitted curve.
pub fn fit(
    scene: &Scene,
    data: &Path,
    keys: &[String],
    drive: FitDrive,
) -> Result<Output, AskError> {
    use crate::fit::{FitError, Measured, fit as fit_of};
    let path = data.to_string_lossy();
    let (header, points) = crate::data::read_measurements(None, &path)?;
    let measured = Measured::from_data(
        &header,
        points,
        drive.bias,
        drive.amplitude,
        drive.frequency,
    )
    .map_err(|e| match e {
        SceneError::Missing { key, why } => AskError::NeedsArgument {
            name: key.to_string(),
            why: why.to_string(),
        },
        other => other.into(),
    })?;
    let [x, y] = measured.header();
    let f = fit_of(scene, keys, &measured).map_err(|e| match e {
        FitError::Input(s) => AskError::Scene(s),
        other => AskError::Fit(other),
    })?;
    let mut parameters = serde_json::Map::new();
    for (k, v) in &f.parameters {
        parameters.insert(k.clone(), to_json(v)?);
    }
    let json = serde_json::json!({
        "parameters": parameters,
        "residual_rms": f.residual_rms,
        "condition_number": f.condition_number,
        "correlation": f.correlation,
        "evaluations": f.evaluations,
    });
    let csv = csv_table(
        &format!("{x},{y},fitted_{y}"),
        measured
            .points()
            .iter()
            .zip(&f.fitted)
            .map(|(p, m)| vec![p[0].to_string(), p[1].to_string(), m.to_string()]),
    );
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}

/// The drive and target of `dea optimise`.
#[derive(Debug, Clone, Copy)]
pub struct OptimiseDrive {
    /// The operating voltage of static-stroke, in V.
    pub voltage: Option<f64>,
    /// Φac, in V.
    pub amplitude: Option<f64>,
    /// Φdc, in V.
    pub bias: f64,
    /// The natural frequency wanted, in Hz.
    pub target: Option<f64>,
}

/// `dea optimise`: the best design in the box `vary` (each key's low and high) for `objective`
/// under the margin: JSON `parameters` (KEY: value), `objective`, `critical_voltage`,
/// `margin_active`, `evaluations`, `starts`.
pub fn optimise(
    scene: &Scene,
    objective: crate::optimise::ObjectiveName,
    vary: &[crate::optimise::Vary],
    drive: OptimiseDrive,
    margin: f64,
    starts: usize,
) -> Result<Output, AskError> {
    use crate::optimise::{Operating, OptimiseError, optimise as optimise_of};
    let name = objective;
    let goal = name
        .with(Operating {
            voltage: drive.voltage,
            amplitude: drive.amplitude,
            bias: Some(drive.bias),
            target: drive.target,
        })
        .map_err(|e| match e {
            SceneError::Missing { key, .. } => AskError::ObjectiveNeeds {
                objective: name.name(),
                name: key.to_string(),
            },
            SceneError::Invalid { key, value, .. } => {
                AskError::invalid(key, value, "must be finite")
            }
            other => other.into(),
        })?;
    let o = optimise_of(scene, vary, goal, margin, starts).map_err(|e| match e {
        OptimiseError::Input(s) => AskError::Scene(s),
        other => AskError::Optimise(other),
    })?;
    let mut parameters = serde_json::Map::new();
    for (k, v) in &o.parameters {
        parameters.insert(k.clone(), serde_json::json!(v));
    }
    Ok(Output {
        json: serde_json::json!({
            "parameters": parameters,
            "objective": o.objective,
            "critical_voltage": o.critical_voltage,
            "margin_active": o.margin_active,
            "evaluations": o.evaluations,
            "starts": o.starts,
        }),
        csv: None,
    })
}
