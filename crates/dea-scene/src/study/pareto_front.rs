//! `pareto-front`: the front of a stroke or the resonant amplitude against the critical
//! voltage over a box of keys, one optimisation per floor on the critical voltage.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::optimise::{boxes, check_starts, operating, optimise_error, optimum_cells, optimum_json};
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, KV, MM};
use crate::optimise::{Objective, ObjectiveName, Vary};
use crate::pareto::{Floors, ParetoPoint};
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::summary::failed;
use crate::tables::{Table, number};
use crate::values::Values;

/// The keys of a `pareto-front` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ParetoFront {
    pub objective: ObjectiveName,
    pub vary: BTreeMap<String, [f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voltage: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    /// Floors spread over the box's range of critical voltages (11 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
    /// The floors themselves, in V.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floors: Option<Values>,
    /// COBYLA starts a floor (4 by default).
    #[serde(default = "default_starts")]
    pub starts: usize,
}

fn default_starts() -> usize {
    4
}

/// The front of the objective against the critical voltage, over the keys.
#[derive(Debug, Clone)]
pub struct ParetoFrontOutcome {
    /// The objective.
    pub objective: ObjectiveName,
    /// The varied key paths.
    pub keys: Vec<String>,
    /// One point a floor.
    pub points: Vec<ParetoPoint>,
}

/// A Pareto front, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    vary: Vec<Vary>,
    name: ObjectiveName,
    objective: Objective,
    floors: Floors,
    starts: usize,
}

impl Kind for ParetoFront {
    type Plan = Plan;
    type Outcome = ParetoFrontOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let goal = self.objective.with(operating(
            scene,
            self.voltage,
            self.amplitude,
            self.bias,
            None,
        ))?;
        let floors = match (self.points, &self.floors) {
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
        Ok(Plan {
            vary: boxes(scene, &self.vary)?,
            scene: Box::new(scene.clone()),
            name: self.objective,
            objective: goal,
            floors,
            starts: check_starts(self.starts)?,
        })
    }

    fn size(plan: &Plan) -> usize {
        match &plan.floors {
            Floors::Spread(n) => n + 2,
            Floors::Given(v) => v.len(),
        }
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<ParetoFrontOutcome> {
        let points = crate::pareto::pareto_front(
            &plan.scene,
            &plan.vary,
            plan.objective,
            &plan.floors,
            plan.starts,
        )
        .map_err(optimise_error)?;
        tick(Self::size(plan));
        Ok(ParetoFrontOutcome {
            objective: plan.name,
            keys: plan.vary.iter().map(|v| v.key.clone()).collect(),
            points,
        })
    }

    /// `NAME.csv`: one row a floor, `floor` (V), each key, `objective`, `critical_voltage`,
    /// `margin_active`, `dominated`, `status`.
    fn tables(outcome: &ParetoFrontOutcome, name: &str) -> Vec<Table> {
        let keys = &outcome.keys;
        let mut header = vec!["floor"];
        header.extend(keys.iter().map(String::as_str));
        header.extend([
            "objective",
            "critical_voltage",
            "margin_active",
            "dominated",
            "status",
        ]);
        let mut t = Table::new(name, &header);
        for p in &outcome.points {
            let mut row = vec![number(p.floor)];
            match &p.optimum {
                Ok(o) => {
                    row.extend(optimum_cells(o));
                    row.extend([p.dominated.to_string(), "ok".into()]);
                }
                Err(_) => {
                    row.extend(vec![String::new(); keys.len() + 4]);
                    row.push("infeasible".into());
                }
            }
            t.rows.push(row);
        }
        vec![t]
    }

    /// The front's points (objective in mm against the critical voltage in kV), joined in
    /// order of the critical voltage; dominated points (an optimiser that stopped short)
    /// apart.
    fn charts(outcome: &ParetoFrontOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let objective = outcome.objective.name();
        let mut front: Vec<(f64, f64)> = Vec::new();
        let mut dominated = Vec::new();
        for p in &outcome.points {
            if let Ok(o) = &p.optimum {
                let xy = (o.critical_voltage * KV, o.objective * MM);
                if p.dominated {
                    dominated.push(xy);
                } else {
                    front.push(xy);
                }
            }
        }
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut series = vec![
            Series::line("Pareto front", front.clone()),
            Series::marks("optima", front, Mark::Dot),
        ];
        if !dominated.is_empty() {
            series.push(Series::marks("dominated", dominated, Mark::Square));
        }
        let title = format!("{}: {objective} against the critical voltage", charts.name());
        let y = if objective == "resonant-amplitude" {
            "steady amplitude at resonance (mm)"
        } else {
            "stroke D - D0 (mm)"
        };
        charts.add("", title, "first failure voltage (kV)", y, series)
    }

    fn summary(outcome: &ParetoFrontOutcome) -> Value {
        let points = &outcome.points;
        let front: Vec<Value> = points
            .iter()
            .filter(|p| !p.dominated)
            .filter_map(|p| p.optimum.as_ref().ok())
            .map(optimum_json)
            .collect();
        let bad = points.iter().filter(|p| p.optimum.is_err()).count();
        json!({
            "goal": outcome.objective.name(),
            "front": front,
            "points": failed(bad, points.len()),
        })
    }
}
