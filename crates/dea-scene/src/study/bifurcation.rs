//! `bifurcation`: a stroboscopic bifurcation diagram over Φac at one frequency, with the
//! largest Lyapunov exponent of each amplitude.

use dea_analysis::bifurcation::{BifurcationOptions, BifurcationSlice, bifurcation_diagram};
use dea_dynamics::Model;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, invalid, with_drive};
use super::limits::{samples, values};
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM};
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::summary::{count_err, failed, tally};
use crate::tables::{Table, number};
use crate::values::Values;

/// The keys of a `bifurcation` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Bifurcation {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    pub amplitudes: Values,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_periods: Option<usize>,
}

/// A bifurcation diagram: each Φac (V) with its Poincaré points and Lyapunov exponent.
#[derive(Debug, Clone)]
pub struct BifurcationOutcome {
    /// D0, in m.
    pub reference_position: f64,
    /// f, in Hz.
    pub frequency: f64,
    /// Φdc, in V.
    pub bias: f64,
    /// Each amplitude with its slice.
    pub slices: Vec<(f64, Answer<BifurcationSlice>)>,
}

/// A bifurcation diagram, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<Model>,
    bias: f64,
    frequency: f64,
    amplitudes: Vec<f64>,
    options: BifurcationOptions,
}

impl Kind for Bifurcation {
    type Plan = Plan;
    type Outcome = BifurcationOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [
                ("bias", self.bias),
                ("amplitude", None),
                ("frequency", self.frequency),
            ],
        )?;
        let model = s.model()?;
        let frequency = s.drive.and_then(|d| d.frequency).ok_or_else(|| {
            SceneError::missing(
                "frequency",
                "a bifurcation diagram needs its frequency (or [drive] frequency)",
            )
        })?;
        let amplitudes = values(&self.amplitudes, "amplitudes")?;
        let defaults = BifurcationOptions::default();
        let options = BifurcationOptions {
            points: self.points.unwrap_or(defaults.points),
            settle_periods: self.settle_periods.unwrap_or(defaults.settle_periods),
            ..defaults
        };
        options.validate().map_err(invalid)?;
        #[allow(clippy::cast_precision_loss)]
        samples((options.points * amplitudes.len()) as f64, "points")?;
        Ok(Plan {
            bias: bias(&s),
            model: Box::new(model),
            frequency,
            amplitudes,
            options,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.amplitudes.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<BifurcationOutcome> {
        let d = bifurcation_diagram(
            &plan.model,
            plan.bias,
            plan.frequency,
            &plan.amplitudes,
            &plan.options,
        )?;
        tick(plan.amplitudes.len());
        Ok(BifurcationOutcome {
            reference_position: plan.model.actuator().reference_position(),
            frequency: plan.frequency,
            bias: plan.bias,
            slices: plan
                .amplitudes
                .iter()
                .zip(d)
                .map(|(a, s)| (*a, s.map_err(PointError::from)))
                .collect(),
        })
    }

    fn tables(outcome: &BifurcationOutcome, name: &str) -> Vec<Table> {
        let d0 = outcome.reference_position;
        let mut t = Table::new(
            name,
            &[
                "amplitude",
                "displacement",
                "velocity",
                "lyapunov",
                "period",
                "status",
            ],
        );
        for (a, s) in &outcome.slices {
            match s {
                Ok(s) => {
                    for [d, v] in &s.section {
                        t.rows.push(vec![
                            number(*a),
                            number(d - d0),
                            number(*v),
                            number(s.lyapunov),
                            s.period.map_or_else(String::new, |p| p.to_string()),
                            "ok".into(),
                        ]);
                    }
                }
                Err(e) => {
                    let mut row = vec![number(*a)];
                    row.extend(std::iter::repeat_n(String::new(), 4));
                    row.push(e.label().into());
                    t.rows.push(row);
                }
            }
        }
        vec![t]
    }

    fn charts(outcome: &BifurcationOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let d0 = outcome.reference_position;
        let mut dots = Vec::new();
        let mut lle = Vec::new();
        for (a, s) in &outcome.slices {
            if let Ok(s) = s {
                dots.extend(s.section.iter().map(|[d, _]| (a * KV, (d - d0) * MM)));
                lle.push((a * KV, s.lyapunov));
            }
        }
        charts.add(
            "",
            format!(
                "{name}: bifurcation diagram at {} Hz",
                outcome.frequency
            ),
            "drive amplitude (kV)",
            "Poincaré points, D - D0 (mm)",
            vec![Series::marks("once a forcing period", dots, Mark::Dot)],
        )?;
        charts.add(
            "_lyapunov",
            format!("{name}: largest Lyapunov exponent"),
            "drive amplitude (kV)",
            "exponent (1/s)",
            vec![Series::line("largest Lyapunov exponent", lle)],
        )
    }

    fn summary(outcome: &BifurcationOutcome) -> Value {
        let slices = &outcome.slices;
        let (bad, n) = count_err(slices.iter().map(|s| &s.1));
        let ok: Vec<_> = slices.iter().filter_map(|(_, s)| s.as_ref().ok()).collect();
        let periods = tally(ok.iter().map(|s| {
            s.period
                .map_or_else(|| "none".to_string(), |p| p.to_string())
        }));
        json!({
            "frequency": outcome.frequency,
            "bias": outcome.bias,
            "largest_lyapunov": ok.iter().map(|s| s.lyapunov).fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x)))),
            "periods": periods,
            "amplitudes": failed(bad, n),
        })
    }
}
