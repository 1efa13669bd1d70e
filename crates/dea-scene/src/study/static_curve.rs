//! `static-curve`: the exact static curve (Fig. 3b), each voltage's equilibrium found alone,
//! and the first failure. No mass, damping or ODE solver. For either film shape: a membrane
//! scene's curve (`actuator.shape = "membrane"`) has the films' local margins at each point
//! and the first failure where they cross, with its place.

use dea_analysis::failure::{
    ActuatorPath, FailureOptions, FailureReport, MembranePath, failure_report,
};
use dea_analysis::statics::{Equilibrium, EquilibriumOptions, equilibrium};
use dea_dynamics::Actuator;
use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::limits::values;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM, ok_points};
use crate::plot::{Mark, Series};
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed, report_json};
use crate::tables::{Table, number, point_rows};
use crate::values::Values;

/// The keys of a `static-curve` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticCurve {
    /// The voltages, in V.
    pub voltages: Values,
}

/// A static curve of either shape.
#[derive(Debug, Clone)]
pub enum StaticCurveOutcome {
    /// The paper's cones.
    Cone(ConeCurve),
    /// Membranes.
    Membrane(MembraneCurve),
}

/// Each voltage (V) with its equilibrium; and the first failure (the cones).
#[derive(Debug, Clone)]
pub struct ConeCurve {
    /// D0, in m.
    pub reference_position: f64,
    /// Each voltage with its equilibrium.
    pub points: Vec<(f64, Answer<Equilibrium>)>,
    /// The first failure on the static path, and each mode's own first voltage on it.
    pub failure: Answer<FailureReport>,
}

/// One equilibrium of a membrane actuator, with the active film's local margins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembranePoint {
    /// D, in m.
    pub position: f64,
    /// D − D0, in m.
    pub displacement: f64,
    /// ∂R/∂D, in N/m.
    pub stiffness: f64,
    /// The least true stress anywhere on the active film, in Pa.
    pub least_stress: f64,
    /// The largest ratio of the field to Eq. 10's breakdown field on the active film.
    pub breakdown_ratio: f64,
}

/// Each voltage (V) with its membrane equilibrium; and the first failure (membranes).
#[derive(Debug, Clone)]
pub struct MembraneCurve {
    /// D0, in m.
    pub reference_position: f64,
    /// Each voltage with its equilibrium.
    pub points: Vec<(f64, Answer<MembranePoint>)>,
    /// The first failure on the static path, with its place, and each mode's own first
    /// voltage on it.
    pub failure: Answer<FailureReport>,
}

/// A static curve, checked.
#[derive(Debug, Clone)]
pub(crate) enum Plan {
    Cone {
        actuator: Actuator,
        voltages: Vec<f64>,
    },
    Membrane {
        actuator: Box<MembraneActuator>,
        voltages: Vec<f64>,
    },
}

/// The equilibrium of `a` at `voltage`.
pub(crate) fn displacement(a: &Actuator, voltage: f64) -> Answer<Equilibrium> {
    Ok(equilibrium(a, voltage, &EquilibriumOptions::default())?)
}

/// The membrane actuator's equilibrium at `voltage`, with its active film's margins.
fn membrane_point(a: &MembraneActuator, d0: f64, voltage: f64) -> Answer<MembranePoint> {
    let options = MembraneOptions::default();
    let e = a.equilibrium(voltage, &options)?;
    let m = a.active().local_margins(&e.active, 65, options.tolerance)?;
    Ok(MembranePoint {
        position: e.position,
        displacement: e.position - d0,
        stiffness: e.stiffness,
        least_stress: m.least_stress,
        breakdown_ratio: m.breakdown_ratio,
    })
}

impl Kind for StaticCurve {
    type Plan = Plan;
    type Outcome = StaticCurveOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let voltages = values(&self.voltages, "voltages")?;
        Ok(match scene.shape() {
            FilmShape::Cone => Plan::Cone {
                voltages,
                actuator: scene.actuator()?,
            },
            FilmShape::Membrane => Plan::Membrane {
                voltages,
                actuator: Box::new(scene.membrane_actuator()?),
            },
        })
    }

    fn size(plan: &Plan) -> usize {
        match plan {
            Plan::Cone { voltages, .. } | Plan::Membrane { voltages, .. } => voltages.len() + 1,
        }
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<StaticCurveOutcome> {
        Ok(match plan {
            Plan::Cone { actuator, voltages } => {
                let points = voltages
                    .par_iter()
                    .map(|&v| {
                        let p = displacement(actuator, v);
                        tick(1);
                        (v, p)
                    })
                    .collect();
                let f = failure_report(&ActuatorPath(actuator), &FailureOptions::default())
                    .map_err(PointError::from);
                tick(1);
                StaticCurveOutcome::Cone(ConeCurve {
                    reference_position: actuator.reference_position(),
                    points,
                    failure: f,
                })
            }
            Plan::Membrane { actuator, voltages } => {
                let options = MembraneOptions::default();
                let d0 = actuator.equilibrium(0.0, &options)?.position;
                let points = voltages
                    .par_iter()
                    .map(|&v| {
                        let p = membrane_point(actuator, d0, v);
                        tick(1);
                        (v, p)
                    })
                    .collect();
                let f = MembranePath::new(actuator, options)
                    .and_then(|path| failure_report(&path, &FailureOptions::default()))
                    .map_err(PointError::from);
                tick(1);
                StaticCurveOutcome::Membrane(MembraneCurve {
                    reference_position: d0,
                    points,
                    failure: f,
                })
            }
        })
    }

    fn tables(outcome: &StaticCurveOutcome, name: &str) -> Vec<Table> {
        match outcome {
            StaticCurveOutcome::Cone(c) => vec![cone_table(c, name)],
            StaticCurveOutcome::Membrane(c) => vec![membrane_table(c, name)],
        }
    }

    fn charts(outcome: &StaticCurveOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let (mut s, failure) = match outcome {
            StaticCurveOutcome::Cone(c) => (
                vec![Series::line(
                    "static equilibrium",
                    ok_points(&c.points, |v, e| (v * KV, e.displacement * MM)),
                )],
                &c.failure,
            ),
            StaticCurveOutcome::Membrane(c) => (
                vec![Series::line(
                    "static equilibrium (membranes)",
                    ok_points(&c.points, |v, e| (v * KV, e.displacement * MM)),
                )],
                &c.failure,
            ),
        };
        let failed = failure
            .as_ref()
            .ok()
            .map(|f| (f.first.mode.name(), f.first.voltage, f.first.displacement));
        if let Some((mode, voltage, displacement)) = failed {
            s.push(Series::marks(
                format!("first failure: {mode}"),
                vec![(voltage * KV, displacement * MM)],
                Mark::Triangle,
            ));
        }
        let title = format!("{}: static displacement", charts.name());
        charts.add("", title, "voltage (kV)", "displacement D - D0 (mm)", s)
    }

    fn summary(outcome: &StaticCurveOutcome) -> Value {
        match outcome {
            StaticCurveOutcome::Cone(c) => {
                let (bad, n) = count_err(c.points.iter().map(|p| &p.1));
                json!({
                    "reference_position": c.reference_position,
                    "failure": report_json(&c.failure),
                    "points": failed(bad, n),
                })
            }
            StaticCurveOutcome::Membrane(c) => {
                let (bad, n) = count_err(c.points.iter().map(|p| &p.1));
                json!({
                    "shape": "membrane",
                    "reference_position": c.reference_position,
                    "failure": report_json(&c.failure),
                    "points": failed(bad, n),
                })
            }
        }
    }
}

fn cone_table(c: &ConeCurve, name: &str) -> Table {
    let mut t = Table::new(
        name,
        &[
            "voltage",
            "position",
            "displacement",
            "active_radial_stretch",
            "passive_radial_stretch",
            "stiffness",
            "stable",
            "status",
        ],
    );
    point_rows(&mut t, &c.points, 6, |e| {
        vec![
            number(e.position),
            number(e.displacement),
            number(e.active_radial_stretch),
            number(e.passive_radial_stretch),
            number(e.stiffness),
            e.stable.to_string(),
        ]
    });
    t
}

/// A membrane curve's table: the active film's least stress and largest breakdown ratio in
/// place of the cone's uniform stretches.
fn membrane_table(c: &MembraneCurve, name: &str) -> Table {
    let mut t = Table::new(
        name,
        &[
            "voltage",
            "position",
            "displacement",
            "stiffness",
            "stable",
            "least_stress",
            "breakdown_ratio",
            "status",
        ],
    );
    point_rows(&mut t, &c.points, 6, |e| {
        vec![
            number(e.position),
            number(e.displacement),
            number(e.stiffness),
            (e.stiffness > 0.0).to_string(),
            number(e.least_stress),
            number(e.breakdown_ratio),
        ]
    });
    t
}
