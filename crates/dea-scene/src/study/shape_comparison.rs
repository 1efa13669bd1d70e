//! `shape-comparison`: the same questions in both film shapes, side by side, for the scene's
//! design or along one key path (issue 33): the rest position, the stroke at `voltage`, the
//! stiffness and the natural frequency at rest, both failure voltages on the static path, and
//! with `frequencies` the resonance at the study's drive; each with the membrane's difference
//! from the paper's cone in percent. The scene's own `actuator.shape` does not matter: both
//! are computed.

use std::f64::consts::TAU;

use dea_analysis::failure::{ActuatorPath, FailureOptions, MembranePath, failure_report};
use dea_analysis::forcing::SineDrive;
use dea_analysis::response::ResponseOptions;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::membrane::MembraneOptions;
use dea_dynamics::{Actuator, Model, SineVoltages};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{amplitude, bias, invalid, steady_scene};
use super::frequencies::{FrequencyPlan, frequencies};
use super::limits::{self, axis, with_value};
use super::meridian::{self, Meridians};
use super::membrane::MembraneMotion;
use super::response::{curve, grid};
use super::{Frequencies, Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts};
use crate::plot::Series;
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed};
use crate::tables::{Table, number};
use crate::values::Values;

/// The keys of a `shape-comparison` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeComparison {
    /// Φ of the stroke, in V.
    pub voltage: f64,
    /// A key path to compare along, with `values`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    /// Its values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Values>,
    /// The response's drive frequencies, for the resonance at the study's drive (relative
    /// ones to each shape's own natural frequency).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequencies: Option<Frequencies>,
    /// Φdc of the response, in V (the scene's drive, else 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    /// Φac of the response, in V (the scene's drive).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Voltages (V) at which to draw both shapes' meridians (the scene's design only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub meridians: Option<Values>,
}

/// The questions answered in one shape.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShapeAnswers {
    /// D0, in m.
    pub rest_position: f64,
    /// D − D0 at the study's voltage, in m.
    pub stroke: f64,
    /// ∂R/∂D at rest, in N/m.
    pub stiffness: f64,
    /// √(k/M)/2π at rest, in Hz.
    pub natural_frequency: f64,
    /// The first voltage on the static path where the film loses tension, if it does, in V.
    pub loss_of_tension: Option<f64>,
    /// The first voltage where it breaks down, if it does, in V.
    pub breakdown: Option<f64>,
    /// The response's resonance at the scene's drive, (Hz, m), if asked for and found.
    pub resonance: Option<(f64, f64)>,
}

/// Both shapes at one design.
#[derive(Debug, Clone)]
pub struct Compared {
    /// The paper's cones.
    pub cone: Answer<ShapeAnswers>,
    /// The membranes.
    pub membrane: Answer<ShapeAnswers>,
}

/// A comparison of the shapes.
#[derive(Debug, Clone)]
pub struct ShapeComparisonOutcome {
    /// The key path compared along, if any.
    pub key: Option<String>,
    /// Φ of the stroke, in V.
    pub voltage: f64,
    /// Each value (or the scene's design, as `None`) with both shapes' answers.
    pub points: Vec<(Option<f64>, Compared)>,
    /// Whether the resonance was asked for (`frequencies`).
    pub with_resonance: bool,
    /// Both shapes' meridians at each voltage asked for.
    pub meridians: Vec<(f64, Answer<Meridians>)>,
}

/// A shape comparison, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    key: Option<String>,
    values: Vec<Option<f64>>,
    voltage: f64,
    frequencies: Option<FrequencyPlan>,
    meridians: Vec<f64>,
}

/// The quantities of a row, with their names and units as the table writes them.
const QUANTITIES: [&str; 8] = [
    "rest_position",
    "stroke",
    "stiffness",
    "natural_frequency",
    "loss_of_tension_voltage",
    "breakdown_voltage",
    "resonance_frequency",
    "resonance_amplitude",
];

impl ShapeAnswers {
    fn values(&self) -> [Option<f64>; 8] {
        [
            Some(self.rest_position),
            Some(self.stroke),
            Some(self.stiffness),
            Some(self.natural_frequency),
            self.loss_of_tension,
            self.breakdown,
            self.resonance.map(|r| r.0),
            self.resonance.map(|r| r.1),
        ]
    }
}

impl ShapeComparisonOutcome {
    /// How many of [`QUANTITIES`] it answers: the resonance's two only where asked for.
    fn quantities(&self) -> usize {
        if self.with_resonance { 8 } else { 6 }
    }
}

/// The membrane's difference from the cone in percent; none where the cone's value is zero
/// (a stroke at 0 V), which has no relative difference.
fn percent(cone: f64, membrane: f64) -> Option<f64> {
    (cone != 0.0).then(|| 100.0 * (membrane - cone) / cone.abs())
}

/// The resonance at the scene's drive over the plan, for either shape's model.
fn resonance<F: dea_analysis::films::SteadyFilms>(
    s: &Scene,
    model: &Model<F>,
    plan: &FrequencyPlan,
) -> Answer<Option<(f64, f64)>> {
    let b = bias(s);
    let drive = SineDrive::new(SineVoltages {
        bias: b,
        amplitude: amplitude(s, "")?,
    })?;
    let f = grid(plan, model, b)?;
    let c = curve(model, &drive, &f, &ResponseOptions::default(), &|_| {})?;
    Ok(c.resonance.map(|r| (r.frequency, r.amplitude)))
}

/// The cone's answers for scene `s`.
fn cone(s: &Scene, voltage: f64, plan: Option<&FrequencyPlan>) -> Answer<ShapeAnswers> {
    let a = Actuator::new(s.geometry()?, s.material()?)?;
    let mass = s.mass("")?;
    let d0 = a.reference_position();
    let stiffness = a.stiffness(d0, 0.0)?;
    let at = equilibrium(&a, voltage, &EquilibriumOptions::default())?;
    let report = failure_report(&ActuatorPath(&a), &FailureOptions::default())?;
    let resonance = match plan {
        Some(p) => resonance(s, &Model::new(a, mass, s.damping()?)?, p)?,
        None => None,
    };
    Ok(ShapeAnswers {
        rest_position: d0,
        stroke: at.position - d0,
        stiffness,
        natural_frequency: (stiffness / mass).sqrt() / TAU,
        loss_of_tension: report.loss_of_tension.map(|f| f.voltage),
        breakdown: report.breakdown.map(|f| f.voltage),
        resonance,
    })
}

/// The membrane's answers for scene `s`.
fn membrane(s: &Scene, voltage: f64, plan: Option<&FrequencyPlan>) -> Answer<ShapeAnswers> {
    let a = s.membrane_actuator()?;
    let mass = s.mass("")?;
    let o = MembraneOptions::default();
    let rest = a.equilibrium(0.0, &o)?;
    let at = a.equilibrium(voltage, &o)?;
    let report = failure_report(&MembranePath::new(&a, o)?, &FailureOptions::default())?;
    let resonance = match plan {
        Some(p) => {
            let peak = bias(s).abs() + amplitude(s, "")?.abs();
            let (model, _) = MembraneMotion::of(s)?.steady_model(peak)?;
            resonance(s, &model, p)?
        }
        None => None,
    };
    Ok(ShapeAnswers {
        rest_position: rest.position,
        stroke: at.position - rest.position,
        stiffness: rest.stiffness,
        natural_frequency: (rest.stiffness / mass).sqrt() / TAU,
        loss_of_tension: report.loss_of_tension.map(|f| f.voltage),
        breakdown: report.breakdown.map(|f| f.voltage),
        resonance,
    })
}

impl Kind for ShapeComparison {
    type Plan = Plan;
    type Outcome = ShapeComparisonOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        dea_numerics::check::finite("voltage", self.voltage).map_err(invalid)?;
        scene.mass("a shape comparison's natural frequency needs the block mass")?;
        scene.membrane_actuator()?;
        let values = match (&self.parameter, &self.values) {
            (Some(key), Some(v)) => axis(scene, key, v, "parameter", "values")?
                .into_iter()
                .map(Some)
                .collect(),
            (None, None) => vec![None],
            (Some(_), None) => {
                return Err(SceneError::missing("values", "the parameter's values"));
            }
            (None, Some(_)) => {
                return Err(SceneError::missing("parameter", "the key path the values are of"));
            }
        };
        let (scene, frequencies) = match &self.frequencies {
            Some(f) => {
                let why = "the resonance of a shape comparison needs Phi_ac";
                let s = steady_scene(scene, self.bias, self.amplitude, why)?;
                let plan = frequencies(&s, f)?;
                (s, Some(plan))
            }
            None if self.bias.is_some() || self.amplitude.is_some() => {
                return Err(SceneError::missing(
                    "frequencies",
                    "a drive's bias or amplitude is for the resonance, over frequencies",
                ));
            }
            None => (scene.clone(), None),
        };
        let meridians = match (&self.meridians, &self.parameter) {
            (Some(_), Some(_)) => {
                return Err(SceneError::invalid(
                    "meridians",
                    "given with parameter",
                    "the meridians of the scene's design alone: no parameter",
                ));
            }
            (Some(v), None) => limits::values(v, "meridians")?,
            (None, _) => Vec::new(),
        };
        Ok(Plan {
            scene: Box::new(scene),
            key: self.parameter.clone(),
            values,
            voltage: self.voltage,
            frequencies,
            meridians,
        })
    }

    fn size(plan: &Plan) -> usize {
        2 * plan.values.len() + plan.meridians.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<ShapeComparisonOutcome> {
        let points = plan
            .values
            .par_iter()
            .map(|&v| {
                let s = match (&plan.key, v) {
                    (Some(k), Some(v)) => with_value(&plan.scene, k, v),
                    _ => Ok((*plan.scene).clone()),
                };
                let f = plan.frequencies.as_ref();
                let compared = match s {
                    Ok(s) => Compared {
                        cone: cone(&s, plan.voltage, f),
                        membrane: membrane(&s, plan.voltage, f),
                    },
                    Err(e) => Compared {
                        cone: Err(e.clone()),
                        membrane: Err(e),
                    },
                };
                tick(2);
                (v, compared)
            })
            .collect();
        let meridians = plan
            .meridians
            .par_iter()
            .map(|&v| {
                let m = meridian::meridians(&plan.scene, v);
                tick(1);
                (v, m)
            })
            .collect();
        Ok(ShapeComparisonOutcome {
            key: plan.key.clone(),
            voltage: plan.voltage,
            points,
            with_resonance: plan.frequencies.is_some(),
            meridians,
        })
    }

    fn tables(outcome: &ShapeComparisonOutcome, name: &str) -> Vec<Table> {
        let mut header: Vec<&str> = outcome.key.as_deref().into_iter().collect();
        header.extend(["quantity", "cone", "membrane", "difference_percent", "status"]);
        let mut t = Table::new(name, &header);
        let cell = |x: Option<f64>| x.map(number).unwrap_or_default();
        for (v, c) in &outcome.points {
            let (cone, membrane) = (
                c.cone.as_ref().ok().map(ShapeAnswers::values),
                c.membrane.as_ref().ok().map(ShapeAnswers::values),
            );
            let status = match (&c.cone, &c.membrane) {
                (Err(e), _) => format!("cone: {}", e.label()),
                (_, Err(e)) => format!("membrane: {}", e.label()),
                _ => String::new(),
            };
            for (i, q) in QUANTITIES.iter().enumerate().take(outcome.quantities()) {
                let (a, b) = (cone.and_then(|x| x[i]), membrane.and_then(|x| x[i]));
                let mut row: Vec<String> = v.map(number).into_iter().collect();
                row.extend([
                    (*q).to_string(),
                    cell(a),
                    cell(b),
                    cell(a.zip(b).and_then(|(a, b)| percent(a, b))),
                    status.clone(),
                ]);
                t.rows.push(row);
            }
        }
        let mut tables = vec![t];
        if !outcome.meridians.is_empty() {
            tables.push(meridian::table(name, &outcome.meridians));
        }
        tables
    }

    fn charts(
        outcome: &ShapeComparisonOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        if !outcome.meridians.is_empty() {
            charts.add(
                "_meridians",
                format!("{name}: the films' meridians, membrane against cone"),
                "radius r (mm)",
                "height z above the active frame (mm)",
                meridian::series(&outcome.meridians),
            )?;
        }
        // Along a key: the membrane's difference in percent, one line a quantity.
        let Some(key) = &outcome.key else {
            return Ok(());
        };
        let series: Vec<Series> = QUANTITIES
            .iter()
            .enumerate()
            .take(outcome.quantities())
            .map(|(i, q)| {
                let points: Vec<(f64, f64)> = outcome
                    .points
                    .iter()
                    .filter_map(|(v, c)| {
                        let (a, b) = (c.cone.as_ref().ok()?, c.membrane.as_ref().ok()?);
                        Some((v.unwrap_or(0.0), percent(a.values()[i]?, b.values()[i]?)?))
                    })
                    .collect();
                Series::line(*q, points)
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        charts.add(
            "",
            format!("{name}: the membrane against the cone"),
            key,
            "membrane − cone (%)",
            series,
        )
    }

    fn summary(outcome: &ShapeComparisonOutcome) -> Value {
        let (bad, n) = count_err(
            outcome
                .points
                .iter()
                .flat_map(|(_, c)| [&c.cone, &c.membrane]),
        );
        let point = |v: Option<f64>, c: &Compared| {
            let mut p = json!({});
            if let Some(v) = v {
                p["value"] = json!(v);
            }
            if let (Ok(a), Ok(b)) = (&c.cone, &c.membrane) {
                for (i, q) in QUANTITIES.iter().enumerate().take(outcome.quantities()) {
                    let (x, y) = (a.values()[i], b.values()[i]);
                    p[*q] = json!({
                        "cone": x, "membrane": y,
                        "difference_percent": x.zip(y).and_then(|(x, y)| percent(x, y)),
                    });
                }
            }
            p
        };
        let mut v = json!({
            "key": outcome.key,
            "voltage": outcome.voltage,
            "points": outcome.points.iter().map(|(v, c)| point(*v, c)).collect::<Vec<_>>(),
            "answers": failed(bad, n),
        });
        if !outcome.meridians.is_empty() {
            v["meridians"] = meridian::summary(&outcome.meridians);
        }
        v
    }
}
