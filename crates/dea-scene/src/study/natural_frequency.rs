//! `natural-frequency`: the small-signal natural frequency against the bias (needs the block
//! mass, no damping or ODE solver), √(∂R/∂D / M) / 2π at the equilibrium under the bias, for
//! either film shape.

use dea_analysis::linear::{self, natural_frequency};
use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::limits::values;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, ok_points};
use crate::plot::Series;
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed};
use crate::tables::{Table, number, point_rows};
use crate::values::Values;

/// The keys of a `natural-frequency` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NaturalFrequency {
    /// The biases Φdc, in V.
    pub biases: Values,
}

/// The natural frequency at each bias (V).
#[derive(Debug, Clone)]
pub struct NaturalFrequencyOutcome {
    /// Each bias with its natural frequency.
    pub points: Vec<(f64, Answer<linear::NaturalFrequency>)>,
}

/// A natural-frequency study, checked.
#[derive(Debug, Clone)]
pub(crate) enum Plan {
    Cone {
        scene: Box<Scene>,
        biases: Vec<f64>,
    },
    Membrane {
        actuator: Box<MembraneActuator>,
        mass: f64,
        biases: Vec<f64>,
    },
}

/// The membrane actuator's natural frequency at `bias`.
fn membrane_frequency(
    a: &MembraneActuator,
    mass: f64,
    bias: f64,
) -> Answer<linear::NaturalFrequency> {
    let e = a.equilibrium(bias, &MembraneOptions::default())?;
    if e.stiffness <= 0.0 {
        return Err(PointError::Unanswered {
            label: "unstable",
            reason: format!(
                "the equilibrium under {bias} V is unstable (stiffness {} N/m)",
                e.stiffness
            ),
        });
    }
    Ok(linear::NaturalFrequency {
        frequency: (e.stiffness / mass).sqrt() / std::f64::consts::TAU,
        position: e.position,
        bias,
    })
}

impl Kind for NaturalFrequency {
    type Plan = Plan;
    type Outcome = NaturalFrequencyOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let biases = values(&self.biases, "biases")?;
        let why = "the natural frequency needs the block mass";
        Ok(match scene.shape() {
            FilmShape::Cone => {
                scene.oscillator(why)?;
                Plan::Cone {
                    scene: Box::new(scene.clone()),
                    biases,
                }
            }
            FilmShape::Membrane => Plan::Membrane {
                mass: scene.mass(why)?,
                actuator: Box::new(scene.membrane_actuator()?),
                biases,
            },
        })
    }

    fn size(plan: &Plan) -> usize {
        match plan {
            Plan::Cone { biases, .. } | Plan::Membrane { biases, .. } => biases.len(),
        }
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<NaturalFrequencyOutcome> {
        let points = match plan {
            Plan::Cone { scene, biases } => {
                let oscillator = scene.oscillator("")?;
                biases
                    .par_iter()
                    .map(|&b| {
                        let p = natural_frequency(&oscillator, b).map_err(PointError::from);
                        tick(1);
                        (b, p)
                    })
                    .collect()
            }
            Plan::Membrane {
                actuator,
                mass,
                biases,
            } => biases
                .par_iter()
                .map(|&b| {
                    let p = membrane_frequency(actuator, *mass, b);
                    tick(1);
                    (b, p)
                })
                .collect(),
        };
        Ok(NaturalFrequencyOutcome { points })
    }

    fn tables(outcome: &NaturalFrequencyOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(name, &["bias", "frequency", "position", "status"]);
        point_rows(&mut t, &outcome.points, 2, |n| {
            vec![number(n.frequency), number(n.position)]
        });
        vec![t]
    }

    fn charts(
        outcome: &NaturalFrequencyOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let title = format!("{}: natural frequency", charts.name());
        charts.add(
            "",
            title,
            "bias (kV)",
            "natural frequency (Hz)",
            vec![Series::line(
                "small signal",
                ok_points(&outcome.points, |b, n| (b * KV, n.frequency)),
            )],
        )
    }

    fn summary(outcome: &NaturalFrequencyOutcome) -> Value {
        let points = &outcome.points;
        let (bad, n) = count_err(points.iter().map(|p| &p.1));
        json!({
            "at": points.iter().filter_map(|(b, p)| p.as_ref().ok().map(|p| json!({"bias": b, "frequency": p.frequency}))).collect::<Vec<_>>(),
            "points": failed(bad, n),
        })
    }
}
