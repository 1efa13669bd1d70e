//! `identify-damping`: ζ at each measured steady amplitude, each found alone, and a polynomial
//! fit of ζ(f) (Fig. 7a). The law is what is identified: the scene's damping is never used.

use dea_analysis::forcing::SineDrive;
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_dynamics::{Damping, Model, PolynomialFit, SineVoltages, fit_polynomial};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{amplitude, bias, invalid, with_drive};
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts};
use crate::data::read_amplitudes;
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::summary::{count_err, failed};
use crate::tables::{Table, number, status};

/// Measured steady amplitudes: a CSV file with header `frequency,amplitude` (Hz, m), or the
/// pairs themselves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Data {
    /// A path, relative to the scene file's directory.
    File(String),
    /// `[[f, amplitude], …]`.
    Points(Vec<[f64; 2]>),
}

/// The keys of an `identify-damping` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct IdentifyDamping {
    pub data: Data,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// The polynomial's degree (2 by default).
    #[serde(default = "default_degree")]
    pub degree: usize,
}

fn default_degree() -> usize {
    2
}

/// ζ at each measured point and the fit.
#[derive(Debug, Clone)]
pub struct IdentifyDampingOutcome {
    /// Φdc of the measurement, in V.
    pub bias: f64,
    /// Φac of the measurement, in V.
    pub amplitude: f64,
    /// The measured `[f, amplitude]` (Hz, m).
    pub data: Vec<[f64; 2]>,
    /// ζ at each, in N s/m.
    pub damping: Vec<Answer<f64>>,
    /// The polynomial through the points with an answer.
    pub fit: Answer<PolynomialFit>,
}

/// An identification, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    model: Box<Model>,
    drive: SineDrive,
    data: Vec<[f64; 2]>,
    degree: usize,
}

/// ζ at each measured amplitude `data` (`[f, amplitude]`, Hz and m) under `drive`, each found
/// alone (in parallel), and the polynomial of `degree` fitted to the points that have an
/// answer.
pub fn identify(
    model: &Model,
    drive: &SineDrive,
    data: &[[f64; 2]],
    degree: usize,
    tick: &(dyn Fn(usize) + Sync),
) -> (Vec<Answer<f64>>, Answer<PolynomialFit>) {
    let options = IdentifyOptions::default();
    let damping: Vec<Answer<f64>> = data
        .par_iter()
        .map(|&[f, amp]| {
            let r = drive
                .at(f)
                .and_then(|forcing| identify_damping(model, &forcing, amp, &options))
                .map_err(PointError::from);
            tick(1);
            r
        })
        .collect();
    let (f, z): (Vec<f64>, Vec<f64>) = data
        .iter()
        .zip(&damping)
        .filter_map(|(p, z)| z.as_ref().ok().map(|z| (p[0], *z)))
        .unzip();
    let fit = fit_polynomial(&f, &z, degree).map_err(PointError::from);
    (damping, fit)
}

impl Kind for IdentifyDamping {
    type Plan = Plan;
    type Outcome = IdentifyDampingOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [
                ("bias", self.bias),
                ("amplitude", self.amplitude),
                ("frequency", None),
            ],
        )?;
        let oscillator = s.oscillator("identifying the damping needs the block mass")?;
        let model = Model::new(
            *oscillator.actuator(),
            oscillator.mass(),
            Damping::Constant(0.0),
        )
        .map_err(crate::error::dynamics_error)?;
        let points = match &self.data {
            Data::File(path) => read_amplitudes(s.directory.as_deref(), path)?,
            Data::Points(p) => crate::data::check_amplitudes(p.clone(), "data")?,
        };
        if self.degree + 1 > points.len() {
            return Err(SceneError::invalid(
                "degree",
                self.degree,
                format!("below the number of data points ({})", points.len()),
            ));
        }
        Ok(Plan {
            drive: SineDrive::new(SineVoltages {
                bias: bias(&s),
                amplitude: amplitude(
                    &s,
                    "identifying the damping needs the Phi_ac of the measurement",
                )?,
            })
            .map_err(invalid)?,
            model: Box::new(model),
            data: points,
            degree: self.degree,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.data.len()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<IdentifyDampingOutcome> {
        let (damping, fit) = identify(&plan.model, &plan.drive, &plan.data, plan.degree, tick);
        Ok(IdentifyDampingOutcome {
            bias: plan.drive.bias(),
            amplitude: plan.drive.amplitude(),
            data: plan.data.clone(),
            damping,
            fit,
        })
    }

    fn tables(outcome: &IdentifyDampingOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &[
                "frequency",
                "amplitude",
                "damping",
                "fitted_damping",
                "status",
            ],
        );
        let law = outcome.fit.as_ref().ok().map(PolynomialFit::damping);
        for ([f, a], z) in outcome.data.iter().zip(&outcome.damping) {
            t.rows.push(vec![
                number(*f),
                number(*a),
                z.as_ref().map(|z| number(*z)).unwrap_or_default(),
                law.as_ref()
                    .map(|l| number(l.at_frequency(*f)))
                    .unwrap_or_default(),
                status(z),
            ]);
        }
        vec![t]
    }

    fn charts(
        outcome: &IdentifyDampingOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let data = &outcome.data;
        let pts = data
            .iter()
            .zip(&outcome.damping)
            .filter_map(|(p, z)| z.as_ref().ok().map(|z| (p[0], *z)))
            .collect();
        let mut s = vec![Series::marks("identified", pts, Mark::Square)];
        if let (Ok(f), Some(first), Some(last)) = (&outcome.fit, data.first(), data.last()) {
            let law = f.damping();
            let (a, b) = (first[0], last[0]);
            s.push(Series::line(
                "fit",
                (0..=100)
                    .map(|i| {
                        let x = a + (b - a) * f64::from(i) / 100.0;
                        (x, law.at_frequency(x))
                    })
                    .collect(),
            ));
        }
        let title = format!("{}: identified damping", charts.name());
        charts.add("", title, "drive frequency (Hz)", "ζ (N s/m)", s)
    }

    fn summary(outcome: &IdentifyDampingOutcome) -> Value {
        let (bad, n) = count_err(outcome.damping.iter());
        json!({
            "fit": match &outcome.fit {
                Ok(f) => json!({ "coefficients": f.coefficients, "rms_residual": f.rms_residual,
                                 "condition_number": f.condition_number }),
                Err(e) => json!({ "error": e.to_string() }),
            },
            "points": failed(bad, n),
        })
    }
}
