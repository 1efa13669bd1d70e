//! `static-curve`: the exact static curve (Fig. 3b), each voltage's equilibrium found alone,
//! and the first failure. No mass, damping or ODE solver.

use dea_analysis::failure::{Failure, FailureOptions, failure};
use dea_analysis::statics::{Equilibrium, EquilibriumOptions, equilibrium};
use dea_dynamics::Actuator;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::limits::values;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM, ok_points};
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::summary::{count_err, failed, failure_json};
use crate::tables::{Table, cells, number, status};
use crate::values::Values;

/// The keys of a `static-curve` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticCurve {
    /// The voltages, in V.
    pub voltages: Values,
}

/// Each voltage (V) with its equilibrium; and the first failure.
#[derive(Debug, Clone)]
pub struct StaticCurveOutcome {
    /// D0, in m.
    pub reference_position: f64,
    /// Each voltage with its equilibrium.
    pub points: Vec<(f64, Answer<Equilibrium>)>,
    /// The first failure on the static path.
    pub failure: Answer<Failure>,
}

/// A static curve, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    actuator: Actuator,
    voltages: Vec<f64>,
}

/// The equilibrium of `a` at `voltage`.
pub(crate) fn displacement(a: &Actuator, voltage: f64) -> Answer<Equilibrium> {
    Ok(equilibrium(a, voltage, &EquilibriumOptions::default())?)
}

impl Kind for StaticCurve {
    type Plan = Plan;
    type Outcome = StaticCurveOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        Ok(Plan {
            voltages: values(&self.voltages, "voltages")?,
            actuator: scene.actuator()?,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.voltages.len() + 1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<StaticCurveOutcome> {
        let points = plan
            .voltages
            .par_iter()
            .map(|&v| {
                let p = displacement(&plan.actuator, v);
                tick(1);
                (v, p)
            })
            .collect();
        let f = failure(&plan.actuator, &FailureOptions::default()).map_err(PointError::from);
        tick(1);
        Ok(StaticCurveOutcome {
            reference_position: plan.actuator.reference_position(),
            points,
            failure: f,
        })
    }

    fn tables(outcome: &StaticCurveOutcome, name: &str) -> Vec<Table> {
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
        for (v, e) in &outcome.points {
            let mut row = vec![number(*v)];
            row.extend(cells(e, 6, |e| {
                vec![
                    number(e.position),
                    number(e.displacement),
                    number(e.active_radial_stretch),
                    number(e.passive_radial_stretch),
                    number(e.stiffness),
                    e.stable.to_string(),
                ]
            }));
            row.push(status(e));
            t.rows.push(row);
        }
        vec![t]
    }

    fn charts(outcome: &StaticCurveOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let pts = ok_points(&outcome.points, |v, e| (v * KV, e.displacement * MM));
        let mut s = vec![Series::line("static equilibrium", pts)];
        if let Ok(f) = &outcome.failure {
            s.push(Series::marks(
                format!("first failure: {}", f.mode.name()),
                vec![(f.voltage * KV, f.displacement * MM)],
                Mark::Triangle,
            ));
        }
        let title = format!("{}: static displacement", charts.name());
        charts.add("", title, "voltage (kV)", "displacement D - D0 (mm)", s)
    }

    fn summary(outcome: &StaticCurveOutcome) -> Value {
        let (bad, n) = count_err(outcome.points.iter().map(|p| &p.1));
        json!({
            "reference_position": outcome.reference_position,
            "failure": failure_json(&outcome.failure),
            "points": failed(bad, n),
        })
    }
}
