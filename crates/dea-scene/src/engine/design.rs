//! The designer's studies: `fit` (scene keys fitted to measurements), `optimise` (the best
//! design in a box under a margin) and `pareto-front` (an objective against the critical
//! voltage), planned and checked before any work, each run by the library's own call.

use crate::SceneError;
use crate::fit::{FitError, Measured};
use crate::optimise::{Objective, ObjectiveName, Operating, OptimiseError, Vary};
use crate::pareto::Floors;
use crate::scene::Scene;
use crate::study::StudyKind;

use super::{Outcome, PointError};

/// The most COBYLA starts a study may ask for.
pub const MAX_STARTS: usize = 256;

/// A designer's study, checked.
#[derive(Debug, Clone)]
pub(crate) enum DesignPlan {
    Fit {
        scene: Box<Scene>,
        keys: Vec<String>,
        measured: Measured,
    },
    Optimise {
        scene: Box<Scene>,
        vary: Vec<Vary>,
        name: ObjectiveName,
        objective: Objective,
        margin: f64,
        starts: usize,
    },
    Pareto {
        scene: Box<Scene>,
        vary: Vec<Vary>,
        name: ObjectiveName,
        objective: Objective,
        floors: Floors,
        starts: usize,
    },
}

/// The drive fields of a study over the scene's `[drive]`.
fn operating(
    scene: &Scene,
    voltage: Option<f64>,
    amplitude: Option<f64>,
    bias: Option<f64>,
    target: Option<f64>,
) -> Operating {
    let drive = scene.drive.unwrap_or_default();
    Operating {
        voltage,
        amplitude: amplitude.or(drive.amplitude),
        bias: bias.or(drive.bias),
        target,
    }
}

fn boxes(
    scene: &Scene,
    vary: &std::collections::BTreeMap<String, [f64; 2]>,
) -> Result<Vec<Vary>, SceneError> {
    let v: Vec<Vary> = vary
        .iter()
        .map(|(key, [low, high])| Vary {
            key: key.clone(),
            low: *low,
            high: *high,
        })
        .collect();
    crate::optimise::check_box(scene, &v)?;
    Ok(v)
}

fn check_starts(starts: usize) -> Result<usize, SceneError> {
    if (1..=MAX_STARTS).contains(&starts) {
        Ok(starts)
    } else {
        Err(SceneError::invalid(
            "starts",
            starts,
            format!("from 1 to {MAX_STARTS}"),
        ))
    }
}

/// The plan of a designer's kind, or `None` for another kind.
pub(crate) fn plan(scene: &Scene, kind: &StudyKind) -> Option<Result<DesignPlan, SceneError>> {
    Some(match kind {
        StudyKind::Fit {
            data,
            parameters,
            bias,
            amplitude,
            frequency,
        } => (|| {
            let (header, points) =
                crate::data::read_measurements(scene.directory.as_deref(), data)?;
            let drive = scene.drive.unwrap_or_default();
            let measured = Measured::from_data(
                &header,
                points,
                bias.or(drive.bias).unwrap_or(0.0),
                amplitude.or(drive.amplitude),
                frequency.or(drive.frequency),
            )?;
            crate::fit::check(scene, parameters, &measured)?;
            Ok(DesignPlan::Fit {
                scene: Box::new(scene.clone()),
                keys: parameters.clone(),
                measured,
            })
        })(),
        StudyKind::Optimise {
            objective,
            vary,
            voltage,
            amplitude,
            bias,
            target,
            margin,
            starts,
        } => (|| {
            let goal = objective.with(operating(scene, *voltage, *amplitude, *bias, *target))?;
            crate::optimise::check_margin(*margin)?;
            Ok(DesignPlan::Optimise {
                vary: boxes(scene, vary)?,
                scene: Box::new(scene.clone()),
                name: *objective,
                objective: goal,
                margin: *margin,
                starts: check_starts(*starts)?,
            })
        })(),
        StudyKind::ParetoFront {
            objective,
            vary,
            voltage,
            amplitude,
            bias,
            points,
            floors,
            starts,
        } => (|| {
            let goal = objective.with(operating(scene, *voltage, *amplitude, *bias, None))?;
            let floors = match (points, floors) {
                (Some(_), Some(_)) => {
                    return Err(SceneError::invalid(
                        "points",
                        "given with floors",
                        "one of points and floors",
                    ));
                }
                (_, Some(f)) => Floors::Given(f.resolve("floors")?),
                (n, None) => Floors::Spread(n.unwrap_or(11)),
            };
            crate::pareto::check(goal, &floors)?;
            Ok(DesignPlan::Pareto {
                vary: boxes(scene, vary)?,
                scene: Box::new(scene.clone()),
                name: *objective,
                objective: goal,
                floors,
                starts: check_starts(*starts)?,
            })
        })(),
        _ => return None,
    })
}

impl DesignPlan {
    pub(crate) fn size(&self) -> usize {
        match self {
            Self::Fit { .. } | Self::Optimise { .. } => 1,
            Self::Pareto { floors, .. } => match floors {
                Floors::Spread(n) => n + 2,
                Floors::Given(v) => v.len(),
            },
        }
    }

    pub(crate) fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<Outcome, PointError> {
        let outcome = match self {
            Self::Fit {
                scene,
                keys,
                measured,
            } => {
                let fit = crate::fit::fit(scene, keys, measured).map_err(|e| match e {
                    FitError::Input(s) => PointError::Design(s),
                    FitError::NotIdentifiable { .. } => PointError::Unanswered {
                        label: "not-identifiable",
                        reason: e.to_string(),
                    },
                    FitError::NoAnswer { .. }
                    | FitError::NotConverged { .. }
                    | FitError::Singular => PointError::Unanswered {
                        label: "no-fit",
                        reason: e.to_string(),
                    },
                })?;
                Outcome::Fit {
                    keys: keys.clone(),
                    measured: measured.clone(),
                    fit: Box::new(fit),
                }
            }
            Self::Optimise {
                scene,
                vary,
                name,
                objective,
                margin,
                starts,
            } => Outcome::Optimise {
                objective: *name,
                margin: *margin,
                optimum: crate::optimise::optimise(scene, vary, *objective, *margin, *starts)
                    .map_err(optimise_error)?,
            },
            Self::Pareto {
                scene,
                vary,
                name,
                objective,
                floors,
                starts,
            } => Outcome::ParetoFront {
                objective: *name,
                keys: vary.iter().map(|v| v.key.clone()).collect(),
                points: crate::pareto::pareto_front(scene, vary, *objective, floors, *starts)
                    .map_err(optimise_error)?,
            },
        };
        tick(self.size());
        Ok(outcome)
    }
}

fn optimise_error(e: OptimiseError) -> PointError {
    match e {
        OptimiseError::Input(s) => PointError::Design(s),
        OptimiseError::Infeasible(no) => PointError::Unanswered {
            label: "infeasible",
            reason: no.to_string(),
        },
    }
}
