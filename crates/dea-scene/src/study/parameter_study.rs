//! `parameter-study`: the reference position, and those of the static displacement, the first
//! failure and the small-signal natural frequency that the study reports, along one key path.

use dea_analysis::failure::{Failure, FailureOptions, failure};
use dea_analysis::linear::natural_frequency;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::bias;
use super::limits::{axis, with_value};
use super::static_curve::displacement;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, KV, MM, axis_of};
use crate::plot::Series;
use crate::scene::Scene;
use crate::summary::{count_err, failed};
use crate::tables::{Table, cells, number, status};
use crate::values::Values;

/// What a parameter study reports at each value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantity {
    /// D0, in m.
    ReferencePosition,
    /// D − D0 at the study's `voltage`, in m.
    Displacement,
    /// The first failure: mode, critical voltage and displacement.
    Failure,
    /// The small-signal natural frequency at the drive's bias, in Hz (needs the mass).
    NaturalFrequency,
}

/// The keys of a `parameter-study` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterStudy {
    /// The key path.
    pub parameter: String,
    /// Its values.
    pub values: Values,
    /// Φ of the displacement, in V.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voltage: Option<f64>,
    /// What is reported (the first failure by default).
    #[serde(default = "default_report")]
    pub report: Vec<Quantity>,
}

fn default_report() -> Vec<Quantity> {
    vec![Quantity::Failure]
}

/// What a parameter study found at one value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterPoint {
    /// D0, in m.
    pub reference_position: f64,
    /// D − D0 at the study's voltage, in m, if reported.
    pub displacement: Option<f64>,
    /// The first failure, if reported.
    pub failure: Option<Failure>,
    /// The natural frequency, in Hz, if reported.
    pub natural_frequency: Option<f64>,
}

/// The reported quantities along one parameter.
#[derive(Debug, Clone)]
pub struct ParameterStudyOutcome {
    /// The key path.
    pub key: String,
    /// Φ of the displacement, in V.
    pub voltage: Option<f64>,
    /// What is reported.
    pub report: Vec<Quantity>,
    /// Each value with what was found there.
    pub points: Vec<(f64, Answer<ParameterPoint>)>,
}

/// A parameter study, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    key: String,
    values: Vec<f64>,
    voltage: Option<f64>,
    report: Vec<Quantity>,
}

impl Kind for ParameterStudy {
    type Plan = Plan;
    type Outcome = ParameterStudyOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let values = axis(scene, &self.parameter, &self.values, "parameter", "values")?;
        let report = &self.report;
        if report.is_empty() {
            return Err(SceneError::invalid("report", "[]", "at least one quantity"));
        }
        if report.contains(&Quantity::Displacement) && self.voltage.is_none() {
            return Err(SceneError::missing(
                "voltage",
                "report = [\"displacement\"] needs the voltage, in V",
            ));
        }
        if let Some(v) = self.voltage {
            dea_numerics::check::finite("voltage", v)
                .map_err(|e| SceneError::invalid("voltage", e.value, e.requirement))?;
        }
        if report.contains(&Quantity::NaturalFrequency) {
            scene.mass("report = [\"natural-frequency\"] needs the block mass")?;
        }
        Ok(Plan {
            scene: Box::new(scene.clone()),
            key: self.parameter.clone(),
            values,
            voltage: self.voltage,
            report: report.clone(),
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.values.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<ParameterStudyOutcome> {
        let points = plan
            .values
            .par_iter()
            .map(|&v| {
                let p = point(plan, v);
                tick(1);
                (v, p)
            })
            .collect();
        Ok(ParameterStudyOutcome {
            key: plan.key.clone(),
            voltage: plan.voltage,
            report: plan.report.clone(),
            points,
        })
    }

    fn tables(outcome: &ParameterStudyOutcome, name: &str) -> Vec<Table> {
        let wants = |q| outcome.report.contains(&q);
        let mut header = vec![outcome.key.as_str(), "reference_position"];
        if wants(Quantity::Displacement) {
            header.push("displacement");
        }
        if wants(Quantity::Failure) {
            header.extend(["mode", "critical_voltage", "critical_displacement"]);
        }
        if wants(Quantity::NaturalFrequency) {
            header.push("natural_frequency");
        }
        header.push("status");
        let mut t = Table::new(name, &header);
        let n = header.len() - 2;
        for (v, p) in &outcome.points {
            let mut row = vec![number(*v)];
            row.extend(cells(p, n, |p| {
                let mut r = vec![number(p.reference_position)];
                r.extend(p.displacement.map(number));
                if let Some(f) = p.failure {
                    r.extend([
                        f.mode.name().into(),
                        number(f.voltage),
                        number(f.displacement),
                    ]);
                }
                r.extend(p.natural_frequency.map(number));
                r
            }));
            row.push(status(p));
            t.rows.push(row);
        }
        vec![t]
    }

    fn charts(outcome: &ParameterStudyOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let (x, xu) = axis_of(&outcome.key);
        let series = |f: &dyn Fn(&ParameterPoint) -> Option<f64>| {
            outcome
                .points
                .iter()
                .filter_map(|(v, p)| Some((v * xu, f(p.as_ref().ok()?)?)))
                .collect::<Vec<_>>()
        };
        charts.add(
            "_reference_position",
            format!("{name}: reference position D0"),
            &x,
            "D0 (mm)",
            vec![Series::line(
                "D0",
                series(&|p| Some(p.reference_position * MM)),
            )],
        )?;
        let mut reported = |quantity, suffix, what: &str, y, label, value: &dyn Fn(&ParameterPoint) -> Option<f64>| {
            if outcome.report.contains(&quantity) {
                let title = format!("{name}: {what}");
                charts.add(suffix, title, &x, y, vec![Series::line(label, series(value))])?;
            }
            Ok::<(), ChartError>(())
        };
        reported(
            Quantity::Displacement,
            "_displacement",
            "static displacement",
            "displacement (mm)",
            "D - D0",
            &|p| p.displacement.map(|d| d * MM),
        )?;
        reported(
            Quantity::Failure,
            "_failure",
            "critical voltage",
            "critical voltage (kV)",
            "first failure",
            &|p| p.failure.map(|f| f.voltage * KV),
        )?;
        reported(
            Quantity::NaturalFrequency,
            "_natural_frequency",
            "natural frequency",
            "natural frequency (Hz)",
            "small signal",
            &|p| p.natural_frequency,
        )?;
        Ok(())
    }

    fn summary(outcome: &ParameterStudyOutcome) -> Value {
        let (bad, n) = count_err(outcome.points.iter().map(|p| &p.1));
        json!({ "parameter": outcome.key, "points": failed(bad, n) })
    }
}

/// What the study reports at `value` of its key.
fn point(plan: &Plan, value: f64) -> Answer<ParameterPoint> {
    let s = with_value(&plan.scene, &plan.key, value)?;
    let a = s.actuator()?;
    let wants = |q| plan.report.contains(&q);
    let displacement = match plan.voltage {
        Some(v) if wants(Quantity::Displacement) => Some(displacement(&a, v)?.displacement),
        _ => None,
    };
    let failure = if wants(Quantity::Failure) {
        Some(failure(&a, &FailureOptions::default())?)
    } else {
        None
    };
    let natural_frequency = if wants(Quantity::NaturalFrequency) {
        Some(natural_frequency(&s.oscillator("")?, bias(&s))?.frequency)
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
