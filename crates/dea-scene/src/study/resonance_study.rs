//! `resonance-study`: a frequency response and its resonance at each value of one key path
//! (Fig. 8).

use dea_analysis::response::ResponseOptions;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{steady_method, steady_scene};
use super::frequencies::{FrequencyPlan, frequencies};
use super::limits::{axis, with_value};
use super::response::{ResponseCurve, curve_of, resonance_json, response_header, response_rows, to_tolerance};
use super::{Frequencies, Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, MM, axis_of, ok_points};
use crate::plot::Series;
use crate::scene::{FilmShape, Scene};
use crate::tables::{Table, number};
use crate::values::Values;

/// The keys of a `resonance-study` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ResonanceStudy {
    pub parameter: String,
    pub values: Values,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    pub frequencies: Frequencies,
}

/// A frequency response at each value of a parameter.
#[derive(Debug, Clone)]
pub struct ResonanceStudyOutcome {
    /// The key path.
    pub key: String,
    /// Each value with its response.
    pub curves: Vec<(f64, Answer<ResponseCurve>)>,
}

/// A resonance study, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    key: String,
    values: Vec<f64>,
    frequencies: FrequencyPlan,
}

impl Kind for ResonanceStudy {
    type Plan = Plan;
    type Outcome = ResonanceStudyOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = steady_scene(
            scene,
            self.bias,
            self.amplitude,
            "a resonance study needs Phi_ac",
        )?;
        let values = axis(&s, &self.parameter, &self.values, "parameter", "values")?;
        Ok(Plan {
            frequencies: frequencies(&s, &self.frequencies)?,
            scene: Box::new(s),
            key: self.parameter.clone(),
            values,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.values.len() * plan.frequencies.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<ResonanceStudyOutcome> {
        let curves = plan
            .values
            .par_iter()
            .map(|&v| {
                let c = with_value(&plan.scene, &plan.key, v).and_then(|s| {
                    let options = ResponseOptions {
                        method: steady_method(None, None, s.tolerance()?)?,
                        ..ResponseOptions::default()
                    };
                    curve_of(&s, &plan.frequencies, &options, tick)
                });
                (v, c)
            })
            .collect();
        Ok(ResonanceStudyOutcome {
            key: plan.key.clone(),
            curves,
        })
    }

    fn tables(outcome: &ResonanceStudyOutcome, name: &str) -> Vec<Table> {
        let key = outcome.key.as_str();
        let curves = &outcome.curves;
        let accurate = to_tolerance(curves.iter().filter_map(|(_, c)| c.as_ref().ok()));
        let mut t = Table::new(name, &response_header(Some(key), accurate));
        let mut r = Table::new(
            format!("{name}_resonance"),
            &[
                key,
                "resonance_frequency",
                "resonance_amplitude",
                "bracketed",
                "status",
            ],
        );
        for (v, c) in curves {
            let mut row = vec![number(*v)];
            match c {
                Ok(c) => {
                    response_rows(&mut t, Some(*v), c, accurate);
                    match &c.resonance {
                        Some(p) => row.extend([
                            number(p.frequency),
                            number(p.amplitude),
                            p.bracketed.to_string(),
                            "ok".into(),
                        ]),
                        None => row.extend([
                            String::new(),
                            String::new(),
                            String::new(),
                            "no-periodic-orbit".into(),
                        ]),
                    }
                }
                Err(e) => {
                    row.extend([String::new(), String::new(), String::new()]);
                    row.push(e.label().into());
                }
            }
            r.rows.push(row);
        }
        vec![t, r]
    }

    fn charts(outcome: &ResonanceStudyOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let (x, xu) = axis_of(&outcome.key);
        let mut s = Vec::new();
        let mut peaks = Vec::new();
        for (v, c) in &outcome.curves {
            if let Ok(c) = c {
                let label = format!("{} = {}", x, number(v * xu));
                s.push(Series::line(
                    label,
                    ok_points(&c.points, |f, p| (f, p.amplitude * MM)),
                ));
                if let Some(r) = c.resonance {
                    peaks.push((v * xu, r.frequency, r.amplitude * MM));
                }
            }
        }
        charts.add(
            "",
            format!("{name}: steady amplitude"),
            "drive frequency (Hz)",
            "amplitude (mm)",
            s,
        )?;
        charts.add(
            "_resonance",
            format!("{name}: resonance"),
            &x,
            "resonance frequency (Hz)",
            vec![Series::line(
                "resonance",
                peaks.iter().map(|p| (p.0, p.1)).collect(),
            )],
        )?;
        charts.add(
            "_peak",
            format!("{name}: peak amplitude"),
            &x,
            "peak amplitude (mm)",
            vec![Series::line(
                "peak",
                peaks.iter().map(|p| (p.0, p.2)).collect(),
            )],
        )
    }

    fn summary(outcome: &ResonanceStudyOutcome) -> Value {
        json!({
            "parameter": outcome.key,
            "values": outcome.curves.iter().map(|(v, c)| json!({
                "value": v,
                "response": c.as_ref().map(resonance_json).unwrap_or_else(|e| json!({"error": e.to_string()})),
            })).collect::<Vec<_>>(),
        })
    }
}
