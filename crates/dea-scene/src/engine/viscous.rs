//! The studies of a viscoelastic film: `creep`, `modes`, `dynamic-stiffness`, and a
//! `frequency-response` of a scene with branches (harmonic balance or shooting with the internal
//! states, or to a tolerance),
//! planned and checked before any work, each run by `dea_analysis::viscous`.

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineDrive;
use dea_analysis::viscous::{
    Creep, DynamicStiffness, ViscousModes, ViscousOrbit, ViscousResponseOptions, creep,
    dynamic_stiffness, instantaneous_failure, viscous_modes, viscous_response,
};
use dea_dynamics::SineVoltages;
use dea_dynamics::{SolverOptions, ViscousModel};
use rayon::prelude::*;

use super::drive::{amplitude, bias, invalid, steady_method, with_drive};
use super::frequencies::{FrequencyPlan, frequencies};
use super::{Answer, MAX_CELLS, Outcome, PointError};
use crate::SceneError;
use crate::scene::Scene;
use crate::study::StudyKind;

/// A viscoelastic film's study, checked.
#[derive(Debug, Clone)]
pub(crate) enum ViscousPlan {
    Creep {
        model: Box<ViscousModel>,
        voltage: f64,
        duration: f64,
        sample_rate: f64,
        solver: SolverOptions,
    },
    Modes {
        model: Box<ViscousModel>,
        biases: Vec<f64>,
    },
    Stiffness {
        model: Box<ViscousModel>,
        bias: f64,
        frequencies: Vec<f64>,
    },
    Response {
        model: Box<ViscousModel>,
        drive: SineDrive,
        frequencies: FrequencyPlan,
        options: ViscousResponseOptions,
    },
}

/// What a viscoelastic study found.
#[derive(Debug, Clone)]
pub enum ViscousOutcome {
    /// A step response and its two ends.
    Creep {
        /// D0, in m.
        reference_position: f64,
        /// The run.
        creep: Box<Creep>,
        /// The first failure of the instantaneous film (branches frozen).
        instantaneous_failure: Answer<dea_analysis::failure::Failure>,
        /// The first failure of the relaxed film.
        relaxed_failure: Answer<dea_analysis::failure::Failure>,
    },
    /// The modes at each bias (V).
    Modes(Vec<(f64, Answer<ViscousModes>)>),
    /// The dynamic stiffness under a bias (V) at each motion frequency.
    Stiffness {
        /// Φdc, in V.
        bias: f64,
        /// Each frequency's stiffness.
        points: Vec<DynamicStiffness>,
    },
    /// A frequency response: each drive frequency (Hz) with its orbit.
    Response {
        /// The steady-state method.
        method: dea_analysis::response::SteadyMethod,
        /// Φdc, in V.
        bias: f64,
        /// Φac, in V.
        amplitude: f64,
        /// The orbits.
        points: Vec<(f64, Answer<ViscousOrbit>)>,
    },
}

fn values(v: &crate::values::Values, key: &str) -> Result<Vec<f64>, SceneError> {
    let v = v.resolve(key)?;
    if v.len() > MAX_CELLS {
        return Err(SceneError::invalid(
            key,
            format!("({} values)", v.len()),
            format!("at most {MAX_CELLS} values"),
        ));
    }
    Ok(v)
}

/// The plan of a viscoelastic study, or `None` for another kind (or a frequency response of
/// an elastic film).
pub(crate) fn plan(scene: &Scene, kind: &StudyKind) -> Option<Result<ViscousPlan, SceneError>> {
    Some(match kind {
        StudyKind::Creep {
            voltage,
            duration,
            sample_rate,
        } => (|| {
            let d = dea_numerics::check::positive("duration", *duration).map_err(invalid)?;
            let r = dea_numerics::check::positive("sample_rate", *sample_rate).map_err(invalid)?;
            if d * r > super::dynamics::MAX_SAMPLES as f64 {
                return Err(SceneError::invalid(
                    "sample_rate",
                    r,
                    format!(
                        "at most {} samples over the duration",
                        super::dynamics::MAX_SAMPLES
                    ),
                ));
            }
            Ok(ViscousPlan::Creep {
                model: Box::new(scene.viscous_model()?),
                voltage: dea_numerics::check::finite("voltage", *voltage).map_err(invalid)?,
                duration: d,
                sample_rate: r,
                solver: scene.viscous_solver()?,
            })
        })(),
        StudyKind::Modes { biases } => (|| {
            Ok(ViscousPlan::Modes {
                model: Box::new(scene.viscous_model()?),
                biases: values(biases, "biases")?,
            })
        })(),
        StudyKind::DynamicStiffness {
            bias: b,
            frequencies: f,
        } => (|| {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", None), ("frequency", None)],
            )?;
            let f = values(f, "frequencies")?;
            dea_numerics::check::increasing_positive("frequencies", &f)
                .map_err(|e| SceneError::invalid("frequencies", e.value, e.requirement))?;
            Ok(ViscousPlan::Stiffness {
                model: Box::new(s.viscous_model()?),
                bias: bias(&s),
                frequencies: f,
            })
        })(),
        StudyKind::FrequencyResponse {
            bias: b,
            amplitude: a,
            frequencies: f,
            method,
            harmonics,
        } if scene.is_viscous() => (|| {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", *a), ("frequency", None)],
            )?;
            Ok(ViscousPlan::Response {
                model: Box::new(s.viscous_model()?),
                drive: SineDrive::new(SineVoltages {
                    bias: bias(&s),
                    amplitude: amplitude(&s, "a frequency response needs Phi_ac")?,
                })
                .map_err(invalid)?,
                frequencies: frequencies(&s, f)?,
                options: s.viscous_response_options(steady_method(
                    *method,
                    *harmonics,
                    s.tolerance()?,
                )?)?,
            })
        })(),
        _ => return None,
    })
}

impl ViscousPlan {
    pub(crate) fn size(&self) -> usize {
        match self {
            Self::Creep { .. } => 1,
            Self::Modes { biases, .. } => biases.len(),
            Self::Stiffness { frequencies, .. } => frequencies.len(),
            Self::Response { frequencies, .. } => match frequencies {
                FrequencyPlan::Hz(f) => f.len(),
                FrequencyPlan::Relative { factors, .. } => factors.len(),
            },
        }
    }

    pub(crate) fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<Outcome, PointError> {
        let outcome = match self {
            Self::Creep {
                model,
                voltage,
                duration,
                sample_rate,
                solver,
            } => ViscousOutcome::Creep {
                reference_position: model.model().actuator().reference_position(),
                creep: Box::new(creep(model, *voltage, *duration, *sample_rate, solver)?),
                instantaneous_failure: instantaneous_failure(
                    model.film(),
                    &FailureOptions::default(),
                )
                .map_err(PointError::from),
                relaxed_failure: failure(model.model().actuator(), &FailureOptions::default())
                    .map_err(PointError::from),
            },
            Self::Modes { model, biases } => ViscousOutcome::Modes(
                biases
                    .par_iter()
                    .map(|&b| (b, viscous_modes(model, b).map_err(PointError::from)))
                    .collect(),
            ),
            Self::Stiffness {
                model,
                bias,
                frequencies,
            } => ViscousOutcome::Stiffness {
                bias: *bias,
                points: dynamic_stiffness(model, *bias, frequencies)?,
            },
            Self::Response {
                model,
                drive,
                frequencies,
                options,
            } => ViscousOutcome::Response {
                method: options.method,
                bias: drive.bias(),
                amplitude: drive.amplitude(),
                points: viscous_response(
                    model,
                    drive,
                    &grid(frequencies, model, drive.bias())?,
                    options,
                )
                .into_iter()
                .map(|(f, o)| (f, o.map_err(PointError::from)))
                .collect(),
            },
        };
        tick(self.size());
        Ok(Outcome::Viscous(outcome))
    }
}

/// The grid of a frequency plan for a viscous `model` at `bias`: relative frequencies are
/// multiples of the natural frequency of its vibration mode at the relaxed equilibrium.
fn grid(plan: &FrequencyPlan, model: &ViscousModel, bias: f64) -> Answer<Vec<f64>> {
    Ok(match plan {
        FrequencyPlan::Hz(f) => f.clone(),
        FrequencyPlan::Relative { natural, factors } => {
            let centre = natural * viscous_modes(model, bias)?.frequency;
            factors.iter().map(|k| centre * k).collect()
        }
    })
}
