//! `frequency-response`: the steady amplitude and stability against the drive frequency, with
//! the refined resonance (Fig. 7b). An elastic film's response is traced through its folds
//! ([`ResponseCurve`]); a viscoelastic film's orbits carry the branches' internal states; a
//! scene with a `[circuit]` gives each orbit through it with its cycle ([`CircuitResponse`]).

pub(crate) mod circuit;

use dea_analysis::forcing::SineDrive;
use dea_analysis::response::{ResponseOptions, SteadyMethod};
use dea_analysis::viscous::{ViscousOrbit, ViscousResponseOptions, viscous_modes, viscous_response};
use dea_analysis::circuit::CircuitMethod;
use dea_dynamics::{Circuit, Model, SineVoltages, ViscousModel};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use self::circuit::{
    CircuitResponse, circuit_method, circuit_resonance_json, circuit_response_table, respond,
};
use super::drive::{amplitude, bias, invalid, steady_method, steady_scene, with_drive};
use super::frequencies::{FrequencyPlan, frequencies};
use super::response::{
    ResponseCurve, curve_of, resonance_json, response_header, response_rows, response_series,
    to_tolerance,
};
use super::{Frequencies, Kind, SteadyChoice, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, MM, ok_points};
use crate::plot::{Mark, Series};
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed};
use crate::tables::{Table, cells, number, status};

/// The keys of a `frequency-response` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct FrequencyResponse {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    pub frequencies: Frequencies,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<SteadyChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonics: Option<usize>,
}

/// A viscoelastic film's frequency response: each drive frequency (Hz) with its orbit.
#[derive(Debug, Clone)]
pub struct ViscousResponse {
    /// The steady-state method.
    pub method: SteadyMethod,
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// The orbits.
    pub points: Vec<(f64, Answer<ViscousOrbit>)>,
}

/// A frequency response, of an elastic or a viscoelastic film.
#[derive(Debug, Clone)]
pub enum FrequencyResponseOutcome {
    /// An elastic film's, traced through its folds.
    Elastic(ResponseCurve),
    /// A viscoelastic film's.
    Viscous(ViscousResponse),
    /// Through the scene's circuit.
    Circuit(CircuitResponse),
}

/// A frequency response, checked.
#[derive(Debug, Clone)]
pub(crate) enum Plan {
    Elastic {
        scene: Box<Scene>,
        frequencies: FrequencyPlan,
        options: ResponseOptions,
    },
    Viscous {
        model: Box<ViscousModel>,
        drive: SineDrive,
        frequencies: FrequencyPlan,
        options: ViscousResponseOptions,
    },
    Circuit {
        model: Box<Model>,
        circuit: Circuit,
        drive: SineDrive,
        frequencies: FrequencyPlan,
        method: CircuitMethod,
    },
}

/// What a response's plan reads from the scene beside its model: the scene with the study's
/// drive fields written in, the drive, the grid and the steady-state method.
struct Asked {
    scene: Scene,
    drive: SineDrive,
    frequencies: FrequencyPlan,
    method: SteadyMethod,
}

impl FrequencyResponse {
    fn asked(&self, scene: &Scene) -> Result<Asked, SceneError> {
        let s = with_drive(
            scene,
            [
                ("bias", self.bias),
                ("amplitude", self.amplitude),
                ("frequency", None),
            ],
        )?;
        Ok(Asked {
            drive: SineDrive::new(SineVoltages {
                bias: bias(&s),
                amplitude: amplitude(&s, "a frequency response needs Phi_ac")?,
            })
            .map_err(invalid)?,
            frequencies: frequencies(&s, &self.frequencies)?,
            method: steady_method(self.method, self.harmonics, s.tolerance()?)?,
            scene: s,
        })
    }

    fn circuit(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let a = self.asked(scene)?;
        let (model, circuit) = a.scene.circuit_model()?;
        Ok(Plan::Circuit {
            model: Box::new(model),
            circuit,
            method: circuit_method(&a.scene, a.method)?,
            drive: a.drive,
            frequencies: a.frequencies,
        })
    }

    fn viscous(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let a = self.asked(scene)?;
        Ok(Plan::Viscous {
            model: Box::new(a.scene.viscous_model()?),
            options: a.scene.viscous_response_options(a.method)?,
            drive: a.drive,
            frequencies: a.frequencies,
        })
    }
}

impl Kind for FrequencyResponse {
    type Plan = Plan;
    type Outcome = FrequencyResponseOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        if scene.circuit()?.is_some() {
            return self.circuit(scene);
        }
        if scene.is_viscous() {
            return self.viscous(scene);
        }
        let s = steady_scene(
            scene,
            self.bias,
            self.amplitude,
            "a frequency response needs Phi_ac",
        )?;
        let options = ResponseOptions {
            method: steady_method(self.method, self.harmonics, s.tolerance()?)?,
            ..ResponseOptions::default()
        };
        Ok(Plan::Elastic {
            frequencies: frequencies(&s, &self.frequencies)?,
            scene: Box::new(s),
            options,
        })
    }

    fn size(plan: &Plan) -> usize {
        match plan {
            Plan::Elastic { frequencies, .. }
            | Plan::Viscous { frequencies, .. }
            | Plan::Circuit { frequencies, .. } => frequencies.len(),
        }
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<FrequencyResponseOutcome> {
        Ok(match plan {
            Plan::Elastic {
                scene,
                frequencies,
                options,
            } => FrequencyResponseOutcome::Elastic(curve_of(scene, frequencies, options, tick)?),
            Plan::Viscous {
                model,
                drive,
                frequencies,
                options,
            } => {
                let grid = frequencies
                    .grid(|| Ok(viscous_modes(model, drive.bias())?.frequency))?;
                let points = viscous_response(model, drive, &grid, options)
                    .into_iter()
                    .map(|(f, o)| (f, o.map_err(PointError::from)))
                    .collect();
                tick(frequencies.len());
                FrequencyResponseOutcome::Viscous(ViscousResponse {
                    method: options.method,
                    bias: drive.bias(),
                    amplitude: drive.amplitude(),
                    points,
                })
            }
            Plan::Circuit {
                model,
                circuit,
                drive,
                frequencies,
                method,
            } => {
                let grid = super::response::grid(frequencies, model, drive.bias())?;
                FrequencyResponseOutcome::Circuit(respond(
                    (model, circuit),
                    drive,
                    &grid,
                    method,
                    &mut |_, _| tick(1),
                ))
            }
        })
    }

    fn tables(outcome: &FrequencyResponseOutcome, name: &str) -> Vec<Table> {
        match outcome {
            FrequencyResponseOutcome::Elastic(c) => {
                let accurate = to_tolerance(std::iter::once(c));
                let mut t = Table::new(name, &response_header(None, accurate));
                response_rows(&mut t, None, c, accurate);
                vec![t]
            }
            FrequencyResponseOutcome::Viscous(r) => vec![viscous_table(name, r)],
            FrequencyResponseOutcome::Circuit(r) => vec![circuit_response_table(name, r)],
        }
    }

    fn charts(
        outcome: &FrequencyResponseOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        match outcome {
            FrequencyResponseOutcome::Elastic(c) => charts.add(
                "",
                format!("{name}: steady amplitude"),
                "drive frequency (Hz)",
                "amplitude (mm)",
                response_series(c),
            ),
            FrequencyResponseOutcome::Viscous(r) => {
                let unstable: Vec<(f64, f64)> = r
                    .points
                    .iter()
                    .filter_map(|(f, o)| {
                        o.as_ref()
                            .ok()
                            .filter(|o| !o.stable)
                            .map(|o| (*f, o.amplitude * MM))
                    })
                    .collect();
                let mut series = vec![Series::line(
                    "steady amplitude (shooting)",
                    ok_points(&r.points, |f, o| (f, o.amplitude * MM)),
                )];
                if !unstable.is_empty() {
                    series.push(Series::marks("unstable", unstable, Mark::Dot));
                }
                charts.add(
                    "",
                    format!("{name}: frequency response (viscoelastic)"),
                    "drive frequency (Hz)",
                    "amplitude (mm)",
                    series,
                )
            }
            FrequencyResponseOutcome::Circuit(r) => {
                charts.add(
                    "",
                    format!("{name}: frequency response through the circuit"),
                    "drive frequency (Hz)",
                    "amplitude (mm)",
                    vec![Series::line(
                        "steady amplitude",
                        ok_points(&r.points, |f, o| (f, o.amplitude * MM)),
                    )],
                )?;
                charts.add(
                    "_power",
                    format!("{name}: the source's average power"),
                    "drive frequency (Hz)",
                    "average power (mW)",
                    vec![Series::line(
                        "average power",
                        ok_points(&r.points, |f, o| (f, o.cycle.average_power * 1e3)),
                    )],
                )
            }
        }
    }

    fn summary(outcome: &FrequencyResponseOutcome) -> Value {
        match outcome {
            FrequencyResponseOutcome::Elastic(c) => resonance_json(c),
            FrequencyResponseOutcome::Viscous(r) => {
                let (bad, n) = count_err(r.points.iter().map(|p| &p.1));
                let best = r
                    .points
                    .iter()
                    .filter_map(|(f, o)| o.as_ref().ok().map(|o| (*f, o.amplitude)))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                json!({
                    "method": r.method.label(),
                    "bias": r.bias,
                    "amplitude": r.amplitude,
                    "largest_amplitude": best.map(|(f, a)| json!({ "frequency": f, "amplitude": a })),
                    "points": failed(bad, n),
                })
            }
            FrequencyResponseOutcome::Circuit(r) => {
                let (bad, n) = count_err(r.points.iter().map(|p| &p.1));
                json!({
                    "method": r.method,
                    "bias": r.bias,
                    "amplitude": r.amplitude,
                    "resonance": circuit_resonance_json(r),
                    "points": failed(bad, n),
                })
            }
        }
    }
}

/// A viscoelastic response's table: D itself as the mean, and the largest multiplier.
fn viscous_table(name: &str, r: &ViscousResponse) -> Table {
    let accurate = r
        .points
        .iter()
        .any(|(_, o)| o.as_ref().is_ok_and(|o| o.accuracy.is_some()));
    let mut header = vec![
        "frequency",
        "amplitude",
        "mean",
        "stable",
        "largest_multiplier",
    ];
    if accurate {
        header.extend(["error_estimate", "method"]);
    }
    header.push("status");
    let mut t = Table::new(name, &header);
    for (f, o) in &r.points {
        let mut row = vec![number(*f)];
        row.extend(cells(o, 4, |o| {
            vec![
                number(o.amplitude),
                number(o.mean),
                o.stable.to_string(),
                o.multipliers
                    .first()
                    .map(|m| number(*m))
                    .unwrap_or_default(),
            ]
        }));
        if accurate {
            row.extend(cells(o, 2, |o| match o.accuracy {
                Some(a) => vec![number(a.error_estimate), a.chosen.label()],
                None => vec![String::new(); 2],
            }));
        }
        row.push(status(o));
        t.rows.push(row);
    }
    t
}
