//! `envelope`: the safe operating envelope, the largest Φac inside every limit at each drive
//! frequency under a bias, beside the static failure voltage that bounds it.

use dea_analysis::envelope::{EnvelopeOptions, EnvelopePoint, envelope};
use dea_analysis::failure::{FailureOptions, failure};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, with_drive};
use super::frequencies::{FrequencyPlan, frequencies};
use super::response::grid;
use super::{Frequencies, Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM, ok_points};
use crate::plot::Series;
use crate::scene::Scene;
use crate::summary::{count_err, failed, tally};
use crate::tables::{Table, number, point_rows};

/// The keys of an `envelope` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Envelope {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    pub frequencies: Frequencies,
}

/// The safe operating envelope at each frequency (Hz), under a bias Φdc (V), with the static
/// failure voltage it is bounded by.
#[derive(Debug, Clone)]
pub struct EnvelopeOutcome {
    /// Φdc, in V.
    pub bias: f64,
    /// The first failure voltage of the static path, in V.
    pub static_failure: f64,
    /// Each frequency with its limit.
    pub points: Vec<(f64, Answer<EnvelopePoint>)>,
}

/// An envelope, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    frequencies: FrequencyPlan,
}

impl Kind for Envelope {
    type Plan = Plan;
    type Outcome = EnvelopeOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [("bias", self.bias), ("amplitude", None), ("frequency", None)],
        )?;
        s.model()?;
        Ok(Plan {
            frequencies: frequencies(&s, &self.frequencies)?,
            scene: Box::new(s),
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.frequencies.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<EnvelopeOutcome> {
        let model = plan.scene.model()?;
        let b = bias(&plan.scene);
        let f = grid(&plan.frequencies, &model, b)?;
        let e = envelope(&model, b, &f, &EnvelopeOptions::default())?;
        tick(f.len());
        Ok(EnvelopeOutcome {
            bias: b,
            static_failure: failure(model.actuator(), &FailureOptions::default())?.voltage,
            points: f
                .into_iter()
                .zip(e)
                .map(|(f, p)| (f, p.map_err(PointError::from)))
                .collect(),
        })
    }

    fn tables(outcome: &EnvelopeOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &["frequency", "amplitude_limit", "limit", "stroke", "status"],
        );
        point_rows(&mut t, &outcome.points, 3, |p| {
            vec![
                number(p.amplitude_limit),
                p.limit.name().into(),
                number(p.stroke),
            ]
        });
        vec![t]
    }

    fn charts(outcome: &EnvelopeOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let points = &outcome.points;
        let limit = ok_points(points, |f, p| (f, p.amplitude_limit * KV));
        let (lo, hi) = (
            points.first().map_or(0.0, |p| p.0),
            points.last().map_or(1.0, |p| p.0),
        );
        let room = (outcome.static_failure - outcome.bias.abs()) * KV;
        charts.add(
            "",
            format!(
                "{name}: safe operating envelope at {:.3} kV bias",
                outcome.bias * KV
            ),
            "drive frequency (Hz)",
            "largest safe amplitude (kV)",
            vec![
                Series::line("dynamic limit", limit),
                Series::line("static failure less the bias", vec![(lo, room), (hi, room)]),
            ],
        )?;
        charts.add(
            "_stroke",
            format!("{name}: stroke at the limit"),
            "drive frequency (Hz)",
            "peak-to-peak stroke (mm)",
            vec![Series::line(
                "stroke",
                ok_points(points, |f, p| (f, p.stroke * MM)),
            )],
        )
    }

    fn summary(outcome: &EnvelopeOutcome) -> Value {
        let points = &outcome.points;
        let (bad, n) = count_err(points.iter().map(|p| &p.1));
        let lowest = points
            .iter()
            .filter_map(|(_, p)| p.as_ref().ok())
            .min_by(|a, b| a.amplitude_limit.total_cmp(&b.amplitude_limit));
        let limits = tally(
            points
                .iter()
                .map(|(_, p)| p.as_ref().map_or_else(|e| e.label(), |p| p.limit.name())),
        );
        json!({
            "bias": outcome.bias,
            "static_failure_voltage": outcome.static_failure,
            "lowest": lowest.map(|p| json!({
                "frequency": p.frequency, "amplitude_limit": p.amplitude_limit,
                "limit": p.limit.name(), "stroke": p.stroke })),
            "limits": limits,
            "points": failed(bad, n),
        })
    }
}
