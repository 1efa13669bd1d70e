//! `dynamic-stiffness`: a viscoelastic film's storage and loss stiffness against the motion's
//! frequency under a bias, and the damping the branches add.

use dea_analysis::viscous::{DynamicStiffness as Stiffness, dynamic_stiffness};
use dea_dynamics::ViscousModel;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, with_drive};
use super::limits::values;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, KV};
use crate::plot::Series;
use crate::scene::Scene;
use crate::tables::{Table, number};
use crate::values::Values;

/// The keys of a `dynamic-stiffness` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicStiffness {
    /// Φdc, in V (the scene's `[drive]` bias, or 0 V).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    /// The motion's frequencies, in Hz.
    pub frequencies: Values,
}

/// The dynamic stiffness under a bias (V) at each motion frequency.
#[derive(Debug, Clone)]
pub struct DynamicStiffnessOutcome {
    /// Φdc, in V.
    pub bias: f64,
    /// Each frequency's stiffness.
    pub points: Vec<Stiffness>,
}

/// A dynamic-stiffness study, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<ViscousModel>,
    bias: f64,
    frequencies: Vec<f64>,
}

impl Kind for DynamicStiffness {
    type Plan = Plan;
    type Outcome = DynamicStiffnessOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [("bias", self.bias), ("amplitude", None), ("frequency", None)],
        )?;
        let f = values(&self.frequencies, "frequencies")?;
        dea_numerics::check::increasing_positive("frequencies", &f)
            .map_err(|e| SceneError::invalid("frequencies", e.value, e.requirement))?;
        Ok(Plan {
            model: Box::new(s.viscous_model()?),
            bias: bias(&s),
            frequencies: f,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.frequencies.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<DynamicStiffnessOutcome> {
        let points = dynamic_stiffness(&plan.model, plan.bias, &plan.frequencies)?;
        tick(plan.frequencies.len());
        Ok(DynamicStiffnessOutcome {
            bias: plan.bias,
            points,
        })
    }

    fn tables(outcome: &DynamicStiffnessOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &["frequency", "storage", "loss", "equivalent_damping"],
        );
        for p in &outcome.points {
            t.rows.push(vec![
                number(p.frequency),
                number(p.storage),
                number(p.loss),
                number(p.equivalent_damping),
            ]);
        }
        vec![t]
    }

    fn charts(
        outcome: &DynamicStiffnessOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let title = format!(
            "{}: damping the branches add (bias {:.3} kV)",
            charts.name(),
            outcome.bias * KV
        );
        charts.add(
            "",
            title,
            "frequency of the motion (Hz)",
            "equivalent damping (N s/m)",
            vec![Series::line(
                "Im K* / ω",
                outcome
                    .points
                    .iter()
                    .map(|p| (p.frequency, p.equivalent_damping))
                    .collect(),
            )],
        )
    }

    fn summary(outcome: &DynamicStiffnessOutcome) -> Value {
        let peak = outcome
            .points
            .iter()
            .max_by(|a, b| a.equivalent_damping.total_cmp(&b.equivalent_damping));
        json!({
            "bias": outcome.bias,
            "largest_equivalent_damping": peak.map(|p| json!({
                "frequency": p.frequency, "equivalent_damping": p.equivalent_damping })),
        })
    }
}
