//! `envelope`: the safe operating envelope, the largest Φac inside every limit at each drive
//! frequency under a bias, beside the static failure voltage that bounds it; through a
//! scene's `[circuit]`, the source's amplitude with the limits met at the film's own voltage.

use dea_analysis::AnalysisError;
use dea_analysis::circuit::circuit_envelope;
use dea_analysis::envelope::{EnvelopeOptions, EnvelopePoint, envelope};
use dea_analysis::failure::{FailureOptions, failure};
use dea_dynamics::Model;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, invalid, with_drive};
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
    /// Through the scene's circuit: its series resistance, in Ω.
    pub series_resistance: Option<f64>,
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
        motion_of(&s)?;
        Ok(Plan {
            frequencies: frequencies(&s, &self.frequencies)?,
            scene: Box::new(s),
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.frequencies.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<EnvelopeOutcome> {
        let (model, circuit) = motion_of(&plan.scene)?;
        let b = bias(&plan.scene);
        let f = grid(&plan.frequencies, &model, b)?;
        let e = scene_envelope(&plan.scene, b, &f)?;
        tick(f.len());
        Ok(EnvelopeOutcome {
            bias: b,
            static_failure: failure(model.actuator(), &FailureOptions::default())?.voltage,
            series_resistance: circuit.map(|c| c.series_resistance),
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
        let mut v = json!({
            "bias": outcome.bias,
            "static_failure_voltage": outcome.static_failure,
            "lowest": lowest.map(|p| json!({
                "frequency": p.frequency, "amplitude_limit": p.amplitude_limit,
                "limit": p.limit.name(), "stroke": p.stroke })),
            "limits": limits,
            "points": failed(bad, n),
        });
        // Only through a circuit: an envelope without one reads as it always did.
        if let Some(r) = outcome.series_resistance {
            v["through_circuit"] = json!({ "series_resistance": r });
        }
        v
    }
}

/// The scene's model and, where it has one, its circuit.
fn motion_of(s: &Scene) -> Result<(Model, Option<dea_dynamics::Circuit>), SceneError> {
    Ok(match s.circuit()? {
        Some(_) => {
            let (model, circuit) = s.circuit_model()?;
            (model, Some(circuit))
        }
        None => (s.model()?, None),
    })
}

/// The envelope of the scene's model at `frequencies` (Hz) under a bias (V): through its
/// circuit where it has one (`dea envelope` shares it).
pub(crate) fn scene_envelope(
    s: &Scene,
    bias: f64,
    frequencies: &[f64],
) -> Result<Vec<Result<EnvelopePoint, AnalysisError>>, SceneError> {
    let options = EnvelopeOptions::default();
    Ok(match motion_of(s)? {
        (model, Some(circuit)) => {
            circuit_envelope(&model, &circuit, bias, frequencies, &options).map_err(invalid)?
        }
        (model, None) => envelope(&model, bias, frequencies, &options).map_err(invalid)?,
    })
}
