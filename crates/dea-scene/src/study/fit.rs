//! `fit`: numeric scene keys fitted to measurements (`dea fit`): a static curve, steady
//! amplitudes or a transient, as the data's header says.

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM};
use crate::fit::{Fit as Fitted, FitError, Measured};
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::tables::{Table, number};

/// The keys of a `fit` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Fit {
    /// A CSV file whose header says what was measured.
    pub data: String,
    /// The key paths fitted.
    pub parameters: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

/// The keys fitted to the measurements.
#[derive(Debug, Clone)]
pub struct FitOutcome {
    /// The key paths.
    pub keys: Vec<String>,
    /// The measurements.
    pub measured: Measured,
    /// The fit.
    pub fit: Box<Fitted>,
}

/// A fit, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    scene: Box<Scene>,
    keys: Vec<String>,
    measured: Measured,
}

impl Kind for Fit {
    type Plan = Plan;
    type Outcome = FitOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let (header, points) =
            crate::data::read_measurements(scene.directory.as_deref(), &self.data)?;
        let drive = scene.drive.unwrap_or_default();
        let measured = Measured::from_data(
            &header,
            points,
            self.bias.or(drive.bias).unwrap_or(0.0),
            self.amplitude.or(drive.amplitude),
            self.frequency.or(drive.frequency),
        )?;
        crate::fit::check(scene, &self.parameters, &measured)?;
        Ok(Plan {
            scene: Box::new(scene.clone()),
            keys: self.parameters.clone(),
            measured,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<FitOutcome> {
        let fit = crate::fit::fit(&plan.scene, &plan.keys, &plan.measured).map_err(|e| match e {
            FitError::Input(s) => PointError::Design(s),
            FitError::NotIdentifiable { .. } => PointError::Unanswered {
                label: "not-identifiable",
                reason: e.to_string(),
            },
            FitError::NoAnswer { .. } | FitError::NotConverged { .. } | FitError::Singular => {
                PointError::Unanswered {
                    label: "no-fit",
                    reason: e.to_string(),
                }
            }
        })?;
        tick(1);
        Ok(FitOutcome {
            keys: plan.keys.clone(),
            measured: plan.measured.clone(),
            fit: Box::new(fit),
        })
    }

    /// `NAME.csv`: the data beside the fitted curve (`voltage,displacement,fitted_displacement`,
    /// …); `NAME_parameters.csv`: `parameter,value,std_error`.
    fn tables(outcome: &FitOutcome, name: &str) -> Vec<Table> {
        let (measured, fit) = (&outcome.measured, &outcome.fit);
        let [x, y] = measured.header();
        let fitted = format!("fitted_{y}");
        let mut t = Table::new(name, &[x, y, &fitted]);
        for (p, m) in measured.points().iter().zip(&fit.fitted) {
            t.rows.push(vec![number(p[0]), number(p[1]), number(*m)]);
        }
        let mut p = Table::new(
            format!("{name}_parameters"),
            &["parameter", "value", "std_error"],
        );
        for (k, v) in &fit.parameters {
            p.rows
                .push(vec![k.clone(), number(v.value), number(v.std_error)]);
        }
        vec![t, p]
    }

    /// The data as marks and the fitted model through the same abscissae as a line, in kV,
    /// Hz or s against mm.
    fn charts(outcome: &FitOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let (measured, fit) = (&outcome.measured, &outcome.fit);
        let (x_unit, x, y) = match measured {
            Measured::Static(_) => (KV, "voltage (kV)", "displacement D - D0 (mm)"),
            Measured::Amplitudes { .. } => (1.0, "drive frequency (Hz)", "steady amplitude (mm)"),
            Measured::Transient { .. } => (1.0, "time (s)", "displacement D - D0 (mm)"),
        };
        let points = measured.points();
        let data = points.iter().map(|p| (p[0] * x_unit, p[1] * MM)).collect();
        let model = points
            .iter()
            .zip(&fit.fitted)
            .map(|(p, m)| (p[0] * x_unit, m * MM))
            .collect();
        let keys: Vec<&str> = fit.parameters.iter().map(|(k, _)| k.as_str()).collect();
        let title = format!("{}: {} fitted", charts.name(), keys.join(", "));
        charts.add(
            "",
            title,
            x,
            y,
            vec![
                Series::marks("measured", data, Mark::Dot),
                Series::line(
                    format!("model (rms residual {:.3} µm)", fit.residual_rms * 1e6),
                    model,
                ),
            ],
        )
    }

    fn summary(outcome: &FitOutcome) -> Value {
        let fit = &outcome.fit;
        json!({
            "parameters": fit.parameters.iter()
                .map(|(k, v)| (k.clone(), json!({ "value": v.value, "std_error": v.std_error })))
                .collect::<serde_json::Map<_, _>>(),
            "residual_rms": fit.residual_rms,
            "condition_number": fit.condition_number,
            "correlation": fit.correlation,
            "evaluations": fit.evaluations,
        })
    }
}
