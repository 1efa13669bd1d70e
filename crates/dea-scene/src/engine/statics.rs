//! The static kinds: the static curve, design and failure maps, parameter studies and the
//! natural frequency. None of them needs a damping law or an ODE solver.

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::linear::natural_frequency;
use dea_analysis::maps::Grid;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::Actuator;
use rayon::prelude::*;

use super::{
    Answer, MAX_CELLS, MAX_MAP_CELLS, Map, Outcome, ParameterPoint, PointError, axis, with_value,
};
use crate::SceneError;
use crate::scene::Scene;
use crate::study::{Axis, Quantity, StudyKind};

#[derive(Debug, Clone)]
pub(crate) enum StaticsPlan {
    Curve {
        actuator: Actuator,
        voltages: Vec<f64>,
    },
    Map {
        scene: Box<Scene>,
        x: (String, Vec<f64>),
        y: (String, Vec<f64>),
        voltage: Option<f64>,
    },
    Parameter {
        scene: Box<Scene>,
        key: String,
        values: Vec<f64>,
        voltage: Option<f64>,
        report: Vec<Quantity>,
    },
    Natural {
        scene: Box<Scene>,
        biases: Vec<f64>,
    },
}

/// The plan of a static kind, or `None` for a dynamic one.
pub(crate) fn plan(scene: &Scene, kind: &StudyKind) -> Option<Result<StaticsPlan, SceneError>> {
    Some(match kind {
        StudyKind::StaticCurve { voltages } => (|| {
            let voltages = voltages.resolve("voltages")?;
            limit("voltages", voltages.len())?;
            Ok(StaticsPlan::Curve {
                actuator: scene.actuator()?,
                voltages,
            })
        })(),
        StudyKind::DesignMap { x, y, voltage } => map(scene, x, y, Some(*voltage)),
        StudyKind::FailureMap { x, y } => map(scene, x, y, None),
        StudyKind::ParameterStudy {
            parameter,
            values,
            voltage,
            report,
        } => (|| {
            let values = axis(scene, parameter, values, "parameter", "values")?;
            if report.is_empty() {
                return Err(SceneError::invalid("report", "[]", "at least one quantity"));
            }
            if report.contains(&Quantity::Displacement) && voltage.is_none() {
                return Err(SceneError::missing(
                    "voltage",
                    "report = [\"displacement\"] needs the voltage, in V",
                ));
            }
            if let Some(v) = voltage {
                dea_numerics::check::finite("voltage", *v)
                    .map_err(|e| SceneError::invalid("voltage", e.value, e.requirement))?;
            }
            if report.contains(&Quantity::NaturalFrequency) {
                scene.mass("report = [\"natural-frequency\"] needs the block mass")?;
            }
            Ok(StaticsPlan::Parameter {
                scene: Box::new(scene.clone()),
                key: parameter.clone(),
                values,
                voltage: *voltage,
                report: report.clone(),
            })
        })(),
        StudyKind::NaturalFrequency { biases } => (|| {
            let biases = biases.resolve("biases")?;
            limit("biases", biases.len())?;
            scene.oscillator("the natural frequency needs the block mass")?;
            Ok(StaticsPlan::Natural {
                scene: Box::new(scene.clone()),
                biases,
            })
        })(),
        _ => return None,
    })
}

fn limit(key: &str, n: usize) -> Result<(), SceneError> {
    if n > MAX_CELLS {
        return Err(SceneError::invalid(
            key,
            format!("({n} values)"),
            format!("at most {MAX_CELLS} values"),
        ));
    }
    Ok(())
}

fn map(scene: &Scene, x: &Axis, y: &Axis, voltage: Option<f64>) -> Result<StaticsPlan, SceneError> {
    let xs = axis(scene, &x.key, &x.values, "x.key", "x.values")?;
    let ys = axis(scene, &y.key, &y.values, "y.key", "y.values")?;
    if x.key == y.key {
        return Err(SceneError::invalid(
            "y.key",
            format!("{:?}", y.key),
            "a key other than x.key",
        ));
    }
    let cells = xs.len() * ys.len();
    if cells > MAX_MAP_CELLS {
        return Err(SceneError::invalid(
            "y.values",
            format!("({} × {} = {cells} cells)", xs.len(), ys.len()),
            format!("a map of at most {MAX_MAP_CELLS} cells"),
        ));
    }
    if let Some(v) = voltage {
        dea_numerics::check::finite("voltage", v)
            .map_err(|e| SceneError::invalid("voltage", e.value, e.requirement))?;
    }
    // The base design itself must be valid; a cell may not be.
    scene.actuator()?;
    Ok(StaticsPlan::Map {
        scene: Box::new(scene.clone()),
        x: (x.key.clone(), xs),
        y: (y.key.clone(), ys),
        voltage,
    })
}

fn displacement(a: &Actuator, voltage: f64) -> Answer<dea_analysis::statics::Equilibrium> {
    Ok(equilibrium(a, voltage, &EquilibriumOptions::default())?)
}

/// The actuator at one point of a sweep.
fn actuator_at(scene: &Scene, key: &str, value: f64) -> Answer<Actuator> {
    Ok(with_value(scene, key, value)?.actuator()?)
}

impl StaticsPlan {
    pub(crate) fn size(&self) -> usize {
        match self {
            Self::Curve { voltages, .. } => voltages.len() + 1,
            Self::Map { x, y, .. } => x.1.len() * y.1.len(),
            Self::Parameter { values, .. } => values.len(),
            Self::Natural { biases, .. } => biases.len(),
        }
    }

    pub(crate) fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<Outcome, PointError> {
        Ok(match self {
            Self::Curve { actuator, voltages } => {
                let points = voltages
                    .par_iter()
                    .map(|&v| {
                        let p = displacement(actuator, v);
                        tick(1);
                        (v, p)
                    })
                    .collect();
                let f = failure(actuator, &FailureOptions::default()).map_err(PointError::from);
                tick(1);
                Outcome::StaticCurve {
                    reference_position: actuator.reference_position(),
                    points,
                    failure: f,
                }
            }
            Self::Map {
                scene,
                x,
                y,
                voltage,
            } => {
                let designs = Grid::from_fn(&x.1, &y.1, |a, b| (a, b));
                let cell = |&(a, b): &(f64, f64)| -> Answer<Actuator> {
                    let s = with_value(scene, &x.0, a)?;
                    Ok(with_value(&s, &y.0, b)?.actuator()?)
                };
                let (x_key, y_key) = (x.0.clone(), y.0.clone());
                match voltage {
                    Some(v) => Outcome::DesignMap {
                        voltage: *v,
                        map: Map {
                            x_key,
                            y_key,
                            grid: designs.par_map(|_, c| {
                                let r = cell(c).and_then(|a| displacement(&a, *v));
                                tick(1);
                                r
                            }),
                        },
                    },
                    None => Outcome::FailureMap(Map {
                        x_key,
                        y_key,
                        grid: designs.par_map(|_, c| {
                            let r =
                                cell(c).and_then(|a| Ok(failure(&a, &FailureOptions::default())?));
                            tick(1);
                            r
                        }),
                    }),
                }
            }
            Self::Parameter {
                scene,
                key,
                values,
                voltage,
                report,
            } => {
                let points = values
                    .par_iter()
                    .map(|&v| {
                        let p = parameter_point(scene, key, v, *voltage, report);
                        tick(1);
                        (v, p)
                    })
                    .collect();
                Outcome::ParameterStudy {
                    key: key.clone(),
                    voltage: *voltage,
                    report: report.clone(),
                    points,
                }
            }
            Self::Natural { scene, biases } => {
                let oscillator = scene.oscillator("")?;
                let points = biases
                    .par_iter()
                    .map(|&b| {
                        let p = natural_frequency(&oscillator, b).map_err(PointError::from);
                        tick(1);
                        (b, p)
                    })
                    .collect();
                Outcome::NaturalFrequency { points }
            }
        })
    }
}

fn parameter_point(
    scene: &Scene,
    key: &str,
    value: f64,
    voltage: Option<f64>,
    report: &[Quantity],
) -> Answer<ParameterPoint> {
    let a = actuator_at(scene, key, value)?;
    let wants = |q| report.contains(&q);
    let displacement = match voltage {
        Some(v) if wants(Quantity::Displacement) => Some(displacement(&a, v)?.displacement),
        _ => None,
    };
    let failure = if wants(Quantity::Failure) {
        Some(failure(&a, &FailureOptions::default())?)
    } else {
        None
    };
    let natural_frequency = if wants(Quantity::NaturalFrequency) {
        let s = with_value(scene, key, value)?;
        let bias = s.drive.and_then(|d| d.bias).unwrap_or(0.0);
        Some(natural_frequency(&s.oscillator("")?, bias)?.frequency)
    } else {
        None
    };
    Ok(ParameterPoint {
        reference_position: a.reference_position(),
        displacement,
        failure,
        natural_frequency,
    })
}
