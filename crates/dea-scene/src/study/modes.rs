//! `modes`: a viscoelastic film's small-signal modes against the bias: the vibration's
//! natural and damped frequencies and damping ratio, and the slowest relaxation.

use dea_analysis::viscous::{ViscousModes, viscous_modes};
use dea_dynamics::ViscousModel;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::limits::values;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, ok_points};
use crate::plot::Series;
use crate::scene::Scene;
use crate::summary::{count_err, failed};
use crate::tables::{Table, cells, number, status};
use crate::values::Values;

/// The keys of a `modes` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Modes {
    /// The biases Φdc, in V.
    pub biases: Values,
}

/// The modes at each bias (V).
#[derive(Debug, Clone)]
pub struct ModesOutcome {
    /// Each bias with its modes.
    pub points: Vec<(f64, Answer<ViscousModes>)>,
}

/// A modes study, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<ViscousModel>,
    biases: Vec<f64>,
}

impl Kind for Modes {
    type Plan = Plan;
    type Outcome = ModesOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        Ok(Plan {
            model: Box::new(scene.viscous_model()?),
            biases: values(&self.biases, "biases")?,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.biases.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<ModesOutcome> {
        let points = plan
            .biases
            .par_iter()
            .map(|&b| (b, viscous_modes(&plan.model, b).map_err(PointError::from)))
            .collect();
        tick(plan.biases.len());
        Ok(ModesOutcome { points })
    }

    fn tables(outcome: &ModesOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &[
                "bias",
                "position",
                "frequency",
                "damped_frequency",
                "damping_ratio",
                "slowest_relaxation",
                "status",
            ],
        );
        for (b, m) in &outcome.points {
            let mut row = vec![number(*b)];
            row.extend(cells(m, 5, |m| {
                vec![
                    number(m.position),
                    number(m.frequency),
                    m.damped_frequency.map(number).unwrap_or_default(),
                    m.damping_ratio.map(number).unwrap_or_default(),
                    m.real_modes.last().map(|r| number(*r)).unwrap_or_default(),
                ]
            }));
            // An overdamped vibration has an answer without a damped frequency or ratio.
            row.push(match m {
                Ok(m) if m.overdamped => "overdamped".into(),
                _ => status(m),
            });
            t.rows.push(row);
        }
        vec![t]
    }

    fn charts(outcome: &ModesOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let points = &outcome.points;
        charts.add(
            "",
            format!("{name}: natural frequency"),
            "bias (kV)",
            "natural frequency (Hz)",
            vec![Series::line(
                "|λ| / 2π",
                ok_points(points, |b, m| (b * KV, m.frequency)),
            )],
        )?;
        charts.add(
            "_damping",
            format!("{name}: damping ratio"),
            "bias (kV)",
            "damping ratio",
            vec![Series::line(
                "−Re λ / |λ|",
                // An overdamped vibration has no ratio below one to draw.
                points
                    .iter()
                    .filter_map(|(b, m)| {
                        let ratio = m.as_ref().ok()?.damping_ratio?;
                        Some((b * KV, ratio))
                    })
                    .collect(),
            )],
        )
    }

    fn summary(outcome: &ModesOutcome) -> Value {
        let points = &outcome.points;
        let (bad, n) = count_err(points.iter().map(|p| &p.1));
        json!({
            "at_first_bias": points.first().and_then(|p| p.1.as_ref().ok()).map(|m| json!({
                "bias": m.bias, "frequency": m.frequency, "damping_ratio": m.damping_ratio,
                "overdamped": m.overdamped })),
            "points": failed(bad, n),
        })
    }
}
