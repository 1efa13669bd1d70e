//! `swept-sine`: a linear swept sine from rest and its amplitude spectrum (Figs. 7c–d).

use dea_analysis::spectrum::{Sweep, SweepOptions, SweepParameters, SweptResponse, swept_sine};
use dea_dynamics::Model;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{amplitude, bias, invalid, simulation, with_drive};
use super::limits::samples;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, MM};
use crate::plot::Series;
use crate::scene::Scene;
use crate::tables::{Table, number};

/// The keys of a `swept-sine` study: the drive, the sweep (`start` Hz, `rate` Hz/s) and its
/// record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct SweptSine {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    pub start: f64,
    pub rate: f64,
    pub duration: f64,
    pub sample_rate: f64,
}

/// A swept sine and its spectrum.
#[derive(Debug, Clone)]
pub struct SweptSineOutcome {
    /// D0, in m.
    pub reference_position: f64,
    /// The sweep.
    pub sweep: Sweep,
    /// Its duration, in s.
    pub duration: f64,
    /// Its sample rate, in Hz.
    pub sample_rate: f64,
    /// The run and its spectrum.
    pub result: Box<SweptResponse>,
}

/// A swept sine, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<Model>,
    sweep: Sweep,
    options: SweepOptions,
}

impl Kind for SweptSine {
    type Plan = Plan;
    type Outcome = SweptSineOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [
                ("bias", self.bias),
                ("amplitude", self.amplitude),
                ("frequency", None),
            ],
        )?;
        let model = s.model()?;
        let sweep = Sweep::new(SweepParameters {
            bias: bias(&s),
            amplitude: amplitude(&s, "a swept sine needs Phi_ac")?,
            start_frequency: self.start,
            rate: self.rate,
        })
        .map_err(|e| match invalid(e) {
            SceneError::Invalid {
                key,
                value,
                requirement,
            } if key == "start_frequency" => SceneError::Invalid {
                key: "start".into(),
                value,
                requirement,
            },
            other => other,
        })?;
        let duration = dea_numerics::check::positive("duration", self.duration).map_err(invalid)?;
        let rate =
            dea_numerics::check::positive("sample_rate", self.sample_rate).map_err(invalid)?;
        samples(duration * rate, "sample_rate")?;
        if sweep.frequency_at(duration) < 0.0 {
            return Err(SceneError::invalid(
                "duration",
                duration,
                "short enough that a sweep down stays at or above 0 Hz",
            ));
        }
        Ok(Plan {
            options: SweepOptions {
                duration,
                sample_rate: rate,
                simulation: simulation(&s)?,
            },
            model: Box::new(model),
            sweep,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<SweptSineOutcome> {
        let result = swept_sine(&plan.model, &plan.sweep, &plan.options)?;
        tick(1);
        Ok(SweptSineOutcome {
            reference_position: plan.model.actuator().reference_position(),
            sweep: plan.sweep,
            duration: plan.options.duration,
            sample_rate: plan.options.sample_rate,
            result: Box::new(result),
        })
    }

    fn tables(outcome: &SweptSineOutcome, name: &str) -> Vec<Table> {
        let d0 = outcome.reference_position;
        let result = &outcome.result;
        let mut t = Table::new(name, &["time", "displacement", "drive_frequency"]);
        for (t_, d) in result.response.time.iter().zip(&result.response.position) {
            t.rows.push(vec![
                number(*t_),
                number(d - d0),
                number(outcome.sweep.frequency_at(*t_)),
            ]);
        }
        let mut s = Table::new(format!("{name}_spectrum"), &["frequency", "magnitude"]);
        for (f, m) in result.frequencies.iter().zip(&result.magnitudes) {
            s.rows.push(vec![number(*f), number(*m)]);
        }
        vec![t, s]
    }

    fn charts(outcome: &SweptSineOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let d0 = outcome.reference_position;
        let result = &outcome.result;
        let r = &result.response;
        charts.add(
            "",
            format!("{name}: swept-sine response"),
            "time (s)",
            "displacement D - D0 (mm)",
            vec![Series::line(
                "response",
                r.time
                    .iter()
                    .zip(&r.position)
                    .map(|(t, d)| (*t, (d - d0) * MM))
                    .collect(),
            )],
        )?;
        charts.add(
            "_spectrum",
            format!("{name}: amplitude spectrum"),
            "frequency (Hz)",
            "magnitude (mm)",
            vec![Series::line(
                "spectrum",
                result
                    .frequencies
                    .iter()
                    .zip(&result.magnitudes)
                    .map(|(f, m)| (*f, m * MM))
                    .collect(),
            )],
        )
    }

    fn summary(outcome: &SweptSineOutcome) -> Value {
        let result = &outcome.result;
        json!({
            "peak_time": result.peak_time,
            "peak_drive_frequency": result.peak_drive_frequency,
            "spectral_peak": result.spectral_peak,
        })
    }
}
