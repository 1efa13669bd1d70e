//! `creep`: a viscoelastic film's step response to `voltage`, between its instantaneous
//! (branches frozen) and relaxed positions, with the first failure of each film.

use dea_analysis::failure::{Failure, FailureOptions, failure};
use dea_analysis::viscous::{Creep as CreepRun, creep, instantaneous_failure};
use dea_dynamics::{SolverOptions, ViscousModel};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::invalid;
use super::limits::MAX_SAMPLES;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM};
use crate::plot::Series;
use crate::scene::Scene;
use crate::summary::failure_json;
use crate::tables::{Table, number};

/// The keys of a `creep` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Creep {
    /// The step's voltage, in V.
    pub voltage: f64,
    /// How long, in s.
    pub duration: f64,
    /// Samples a second.
    pub sample_rate: f64,
}

/// A step response and its two ends.
#[derive(Debug, Clone)]
pub struct CreepOutcome {
    /// D0, in m.
    pub reference_position: f64,
    /// The run.
    pub creep: Box<CreepRun>,
    /// The first failure of the instantaneous film (branches frozen).
    pub instantaneous_failure: Answer<Failure>,
    /// The first failure of the relaxed film.
    pub relaxed_failure: Answer<Failure>,
}

/// A creep, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<ViscousModel>,
    voltage: f64,
    duration: f64,
    sample_rate: f64,
    solver: SolverOptions,
}

impl Kind for Creep {
    type Plan = Plan;
    type Outcome = CreepOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let d = dea_numerics::check::positive("duration", self.duration).map_err(invalid)?;
        let r = dea_numerics::check::positive("sample_rate", self.sample_rate).map_err(invalid)?;
        #[allow(clippy::cast_precision_loss)]
        if d * r > MAX_SAMPLES as f64 {
            return Err(SceneError::invalid(
                "sample_rate",
                r,
                format!("at most {MAX_SAMPLES} samples over the duration"),
            ));
        }
        Ok(Plan {
            model: Box::new(scene.viscous_model()?),
            voltage: dea_numerics::check::finite("voltage", self.voltage).map_err(invalid)?,
            duration: d,
            sample_rate: r,
            solver: scene.viscous_solver()?,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<CreepOutcome> {
        let model = &plan.model;
        let outcome = CreepOutcome {
            reference_position: model.model().actuator().reference_position(),
            creep: Box::new(creep(
                model,
                plan.voltage,
                plan.duration,
                plan.sample_rate,
                &plan.solver,
            )?),
            instantaneous_failure: instantaneous_failure(model.film(), &FailureOptions::default())
                .map_err(PointError::from),
            relaxed_failure: failure(model.model().actuator(), &FailureOptions::default())
                .map_err(PointError::from),
        };
        tick(1);
        Ok(outcome)
    }

    fn tables(outcome: &CreepOutcome, name: &str) -> Vec<Table> {
        let d0 = outcome.reference_position;
        let mut t = Table::new(name, &["time", "displacement"]);
        let r = &outcome.creep.run.trajectory;
        for (time, d) in r.time.iter().zip(&r.position) {
            t.rows.push(vec![number(*time), number(d - d0)]);
        }
        vec![t]
    }

    fn charts(outcome: &CreepOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let (d0, creep) = (outcome.reference_position, &outcome.creep);
        let r = &creep.run.trajectory;
        let (t0, t1) = (
            r.time.first().copied().unwrap_or(0.0),
            r.time.last().copied().unwrap_or(0.0),
        );
        let level = |d: f64| vec![(t0, (d - d0) * MM), (t1, (d - d0) * MM)];
        let title = format!(
            "{}: creep under {:.3} kV",
            charts.name(),
            creep.voltage * KV
        );
        charts.add(
            "",
            title,
            "time (s)",
            "displacement D - D0 (mm)",
            vec![
                Series::line(
                    "D - D0",
                    r.time
                        .iter()
                        .zip(&r.position)
                        .map(|(t, d)| (*t, (d - d0) * MM))
                        .collect(),
                ),
                Series::line(
                    "instantaneous (branches frozen)",
                    level(creep.instantaneous),
                ),
                Series::line("relaxed (branches relaxed)", level(creep.relaxed)),
            ],
        )
    }

    fn summary(outcome: &CreepOutcome) -> Value {
        let creep = &outcome.creep;
        json!({
            "voltage": creep.voltage,
            "instantaneous_position": creep.instantaneous,
            "relaxed_position": creep.relaxed,
            "final_position": creep.run.trajectory.position.last(),
            "instantaneous_failure": failure_json(&outcome.instantaneous_failure),
            "relaxed_failure": failure_json(&outcome.relaxed_failure),
        })
    }
}
