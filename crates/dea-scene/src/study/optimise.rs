//! `optimise`: the best design in a box of keys under a margin to failure (`dea optimise`);
//! and what it shares with `pareto-front`: the operating point, the box, the starts, an
//! optimum's cells and JSON.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts};
use crate::optimise::{Objective, ObjectiveName, Operating, OptimiseError, Optimum, Vary};
use crate::scene::Scene;
use crate::tables::{Table, number};

/// The most COBYLA starts a study may ask for.
pub const MAX_STARTS: usize = 256;

/// The keys of an `optimise` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Optimise {
    pub objective: ObjectiveName,
    pub vary: BTreeMap<String, [f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voltage: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<f64>,
    /// The margin to failure (1 by default).
    #[serde(default = "default_margin")]
    pub margin: f64,
    /// COBYLA starts (8 by default).
    #[serde(default = "default_starts")]
    pub starts: usize,
}

fn default_margin() -> f64 {
    1.0
}

fn default_starts() -> usize {
    8
}

/// The best design for the objective under the margin.
#[derive(Debug, Clone)]
pub struct OptimiseOutcome {
    /// The objective.
    pub objective: ObjectiveName,
    /// The margin to failure.
    pub margin: f64,
    /// The optimum.
    pub optimum: Optimum,
}

/// An optimisation, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    vary: Vec<Vary>,
    name: ObjectiveName,
    objective: Objective,
    margin: f64,
    starts: usize,
}

/// The drive fields of a study over the scene's `[drive]`.
pub(crate) fn operating(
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

/// The box of keys, checked against the scene.
pub(crate) fn boxes(
    scene: &Scene,
    vary: &BTreeMap<String, [f64; 2]>,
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

/// From 1 to [`MAX_STARTS`] starts.
pub(crate) fn check_starts(starts: usize) -> Result<usize, SceneError> {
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

/// An optimiser's error as a point's.
pub(crate) fn optimise_error(e: OptimiseError) -> PointError {
    match e {
        OptimiseError::Input(s) => PointError::Design(s),
        OptimiseError::Infeasible(no) => PointError::Unanswered {
            label: "infeasible",
            reason: no.to_string(),
        },
    }
}

/// The columns of an optimum: each key, then `objective`, `critical_voltage`, `margin_active`.
pub(crate) fn optimum_cells(o: &Optimum) -> Vec<String> {
    o.parameters
        .iter()
        .map(|(_, v)| number(*v))
        .chain([
            number(o.objective),
            number(o.critical_voltage),
            o.margin_active.to_string(),
        ])
        .collect()
}

/// An optimum as `dea optimise` prints it: `parameters` (KEY: value), `objective`,
/// `critical_voltage`, `margin_active`, `evaluations`.
pub(crate) fn optimum_json(o: &Optimum) -> Value {
    json!({
        "parameters": o.parameters.iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect::<serde_json::Map<_, _>>(),
        "objective": o.objective,
        "critical_voltage": o.critical_voltage,
        "margin_active": o.margin_active,
        "evaluations": o.evaluations,
    })
}

impl Kind for Optimise {
    type Plan = Plan;
    type Outcome = OptimiseOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let goal = self.objective.with(operating(
            scene,
            self.voltage,
            self.amplitude,
            self.bias,
            self.target,
        ))?;
        crate::optimise::check_margin(self.margin)?;
        Ok(Plan {
            vary: boxes(scene, &self.vary)?,
            scene: Box::new(scene.clone()),
            name: self.objective,
            objective: goal,
            margin: self.margin,
            starts: check_starts(self.starts)?,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<OptimiseOutcome> {
        let optimum = crate::optimise::optimise(
            &plan.scene,
            &plan.vary,
            plan.objective,
            plan.margin,
            plan.starts,
        )
        .map_err(optimise_error)?;
        tick(1);
        Ok(OptimiseOutcome {
            objective: plan.name,
            margin: plan.margin,
            optimum,
        })
    }

    /// `NAME.csv`: one row, each key's value, `objective`, `critical_voltage`,
    /// `margin_active`, `evaluations`.
    fn tables(outcome: &OptimiseOutcome, name: &str) -> Vec<Table> {
        let o = &outcome.optimum;
        let mut header: Vec<&str> = o.parameters.iter().map(|(k, _)| k.as_str()).collect();
        header.extend([
            "objective",
            "critical_voltage",
            "margin_active",
            "evaluations",
        ]);
        let mut t = Table::new(name, &header);
        let mut row = optimum_cells(o);
        row.push(o.evaluations.to_string());
        t.rows.push(row);
        vec![t]
    }

    /// An optimum is one design: its numbers are in the table and the summary.
    fn charts(_: &OptimiseOutcome, _: &mut Charts<'_>) -> Result<(), ChartError> {
        Ok(())
    }

    fn summary(outcome: &OptimiseOutcome) -> Value {
        let mut o = optimum_json(&outcome.optimum);
        o["goal"] = json!(outcome.objective.name());
        o["margin"] = json!(outcome.margin);
        o["starts"] = json!(outcome.optimum.starts);
        o
    }
}
