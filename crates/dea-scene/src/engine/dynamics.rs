//! Planning the dynamic kinds (transients, frequency responses, resonance studies, swept sines,
//! identification of damping): every check before any work, and only what each needs
//! (identification builds no damping law, a steady state no long transient). `compute` runs
//! the plans.

use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::response::ResponseOptions;
use dea_analysis::spectrum::SweepParameters;
use dea_analysis::spectrum::{Sweep, SweepOptions};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Damping, Model, SimulationOptions};

use super::branch::{self, BranchPlan};
use super::drive::{amplitude, bias, invalid, steady_method, with_drive};
pub(crate) use super::frequencies::FrequencyPlan;
use super::frequencies::frequencies;
use super::{MAX_CELLS, axis};
use crate::SceneError;
use crate::data::read_amplitudes;
use crate::scene::Scene;
use crate::study::{Data, StudyKind};

/// The most samples a transient or a swept sine may record.
pub const MAX_SAMPLES: usize = 2_000_000;

#[derive(Debug, Clone)]
pub(crate) enum DynamicsPlan {
    Transient {
        model: Box<Model>,
        bias: f64,
        amplitude: f64,
        timing: Timing,
        simulation: SimulationOptions,
    },
    Response {
        scene: Box<Scene>,
        frequencies: FrequencyPlan,
        options: ResponseOptions,
    },
    Resonance {
        scene: Box<Scene>,
        key: String,
        values: Vec<f64>,
        frequencies: FrequencyPlan,
    },
    Swept {
        model: Box<Model>,
        sweep: Sweep,
        options: SweepOptions,
    },
    Envelope {
        scene: Box<Scene>,
        frequencies: FrequencyPlan,
    },
    Bifurcation {
        model: Box<Model>,
        bias: f64,
        frequency: f64,
        amplitudes: Vec<f64>,
        options: dea_analysis::bifurcation::BifurcationOptions,
    },
    Identify {
        model: Box<Model>,
        drive: SineDrive,
        data: Vec<[f64; 2]>,
        degree: usize,
    },
    Branch(Box<BranchPlan>),
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Timing {
    Periodic {
        frequency: f64,
        periods: usize,
        samples_per_period: usize,
    },
    Plain {
        duration: f64,
        sample_rate: f64,
    },
}

/// The scene of a steady-state study: its drive fields written in, a model that builds, and
/// Φac given (`why` says what needs it).
fn steady_scene(
    scene: &Scene,
    bias: Option<f64>,
    amplitude_: Option<f64>,
    why: &str,
) -> Result<Scene, SceneError> {
    let s = with_drive(
        scene,
        [
            ("bias", bias),
            ("amplitude", amplitude_),
            ("frequency", None),
        ],
    )?;
    s.model()?;
    amplitude(&s, why)?;
    Ok(s)
}

/// The transient studies' solver: the scene's, or from `solver.tolerance` t the first run of
/// `simulate_to_tolerance` (rtol t/2, atol t L0/2; a study makes no check run).
fn simulation(scene: &Scene) -> Result<SimulationOptions, SceneError> {
    let mut solver = scene.solver()?;
    if let Some(t) = scene.tolerance()? {
        let l0 = scene.actuator()?.geometry().support_length();
        solver.rtol = 0.5 * t;
        solver.atol = 0.5 * t * l0;
    }
    Ok(SimulationOptions {
        solver,
        ..SimulationOptions::default()
    })
}

fn samples(count: f64, key: &str) -> Result<(), SceneError> {
    #[allow(clippy::cast_precision_loss)]
    if count > MAX_SAMPLES as f64 {
        return Err(SceneError::invalid(
            key,
            format!("({count} samples)"),
            format!("a record of at most {MAX_SAMPLES} samples"),
        ));
    }
    Ok(())
}

/// The plan of a dynamic kind.
#[allow(clippy::too_many_lines)]
pub(crate) fn plan(scene: &Scene, kind: &StudyKind) -> Result<DynamicsPlan, SceneError> {
    Ok(match kind {
        StudyKind::Transient {
            bias: b,
            amplitude: a,
            frequency: f,
            duration,
            periods,
            sample_rate,
            samples_per_period,
        } => {
            let s = with_drive(scene, [("bias", *b), ("amplitude", *a), ("frequency", *f)])?;
            let model = s.model()?;
            let amplitude = s.drive.and_then(|d| d.amplitude).unwrap_or(0.0);
            let one_of = |a: bool, b: bool, keys: &str| {
                if a == b {
                    Err(SceneError::invalid(
                        keys.split(' ').next().unwrap_or(keys),
                        if a { "both given" } else { "neither given" },
                        format!("exactly one of {keys}"),
                    ))
                } else {
                    Ok(())
                }
            };
            let timing = if amplitude == 0.0 {
                let (Some(duration), Some(rate)) = (*duration, *sample_rate) else {
                    return Err(SceneError::missing(
                        "duration",
                        "a transient under a constant voltage needs duration and sample_rate",
                    ));
                };
                let duration =
                    dea_numerics::check::positive("duration", duration).map_err(invalid)?;
                let rate = dea_numerics::check::positive("sample_rate", rate).map_err(invalid)?;
                samples(duration * rate, "sample_rate")?;
                Timing::Plain {
                    duration,
                    sample_rate: rate,
                }
            } else {
                let frequency = s.drive.and_then(|d| d.frequency).ok_or_else(|| {
                    SceneError::missing(
                        "frequency",
                        "a sine transient needs its frequency (or [drive] frequency)",
                    )
                })?;
                let period = SineForcing::new(Sine {
                    bias: bias(&s),
                    amplitude,
                    frequency,
                })
                .map_err(invalid)?
                .period();
                one_of(duration.is_some(), periods.is_some(), "duration periods")?;
                one_of(
                    sample_rate.is_some(),
                    samples_per_period.is_some(),
                    "sample_rate samples_per_period",
                )?;
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let whole = |x: f64, key: &'static str| -> Result<usize, SceneError> {
                    let n = dea_numerics::check::positive(key, x)
                        .map_err(invalid)?
                        .round();
                    if n < 1.0 || n > MAX_SAMPLES as f64 {
                        return Err(SceneError::invalid(
                            key,
                            x,
                            "enough for at least one whole forcing period (or sample a period)",
                        ));
                    }
                    Ok(n as usize)
                };
                let periods = match (periods, duration) {
                    (Some(n), _) => {
                        dea_numerics::check::at_least_one("periods", *n).map_err(invalid)?
                    }
                    (None, Some(d)) => whole(d / period, "duration")?,
                    (None, None) => 0,
                };
                let spp = match (samples_per_period, sample_rate) {
                    (Some(n), _) => dea_numerics::check::at_least_one("samples_per_period", *n)
                        .map_err(invalid)?,
                    (None, Some(r)) => whole(r * period, "sample_rate")?,
                    (None, None) => 0,
                };
                #[allow(clippy::cast_precision_loss)]
                samples((periods * spp) as f64, "samples_per_period")?;
                Timing::Periodic {
                    frequency,
                    periods,
                    samples_per_period: spp,
                }
            };
            DynamicsPlan::Transient {
                bias: bias(&s),
                amplitude,
                model: Box::new(model),
                timing,
                simulation: simulation(&s)?,
            }
        }
        StudyKind::FrequencyResponse {
            bias: b,
            amplitude: a,
            frequencies: f,
            method,
            harmonics,
        } => {
            let s = steady_scene(scene, *b, *a, "a frequency response needs Phi_ac")?;
            let options = ResponseOptions {
                method: steady_method(*method, *harmonics, s.tolerance()?)?,
                ..ResponseOptions::default()
            };
            DynamicsPlan::Response {
                frequencies: frequencies(&s, f)?,
                scene: Box::new(s),
                options,
            }
        }
        StudyKind::ResonanceStudy {
            parameter,
            values,
            bias: b,
            amplitude: a,
            frequencies: f,
        } => {
            let s = steady_scene(scene, *b, *a, "a resonance study needs Phi_ac")?;
            let values = axis(&s, parameter, values, "parameter", "values")?;
            DynamicsPlan::Resonance {
                frequencies: frequencies(&s, f)?,
                scene: Box::new(s),
                key: parameter.clone(),
                values,
            }
        }
        StudyKind::SweptSine {
            bias: b,
            amplitude: a,
            start,
            rate,
            duration,
            sample_rate,
        } => {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", *a), ("frequency", None)],
            )?;
            let model = s.model()?;
            let sweep = Sweep::new(SweepParameters {
                bias: bias(&s),
                amplitude: amplitude(&s, "a swept sine needs Phi_ac")?,
                start_frequency: *start,
                rate: *rate,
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
            let duration = dea_numerics::check::positive("duration", *duration).map_err(invalid)?;
            let rate =
                dea_numerics::check::positive("sample_rate", *sample_rate).map_err(invalid)?;
            samples(duration * rate, "sample_rate")?;
            if sweep.frequency_at(duration) < 0.0 {
                return Err(SceneError::invalid(
                    "duration",
                    duration,
                    "short enough that a sweep down stays at or above 0 Hz",
                ));
            }
            DynamicsPlan::Swept {
                options: SweepOptions {
                    duration,
                    sample_rate: rate,
                    simulation: simulation(&s)?,
                },
                model: Box::new(model),
                sweep,
            }
        }
        StudyKind::IdentifyDamping {
            data,
            bias: b,
            amplitude: a,
            degree,
        } => {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", *a), ("frequency", None)],
            )?;
            // The law is what is identified: the model's own damping is never used.
            let oscillator = s.oscillator("identifying the damping needs the block mass")?;
            let model = Model::new(
                *oscillator.actuator(),
                oscillator.mass(),
                Damping::Constant(0.0),
            )
            .map_err(crate::error::dynamics_error)?;
            let points = match data {
                Data::File(path) => read_amplitudes(s.directory.as_deref(), path)?,
                Data::Points(p) => crate::data::check_amplitudes(p.clone(), "data")?,
            };
            if *degree + 1 > points.len() {
                return Err(SceneError::invalid(
                    "degree",
                    degree,
                    format!("below the number of data points ({})", points.len()),
                ));
            }
            DynamicsPlan::Identify {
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
                degree: *degree,
            }
        }
        StudyKind::Envelope {
            bias: b,
            frequencies: f,
        } => {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", None), ("frequency", None)],
            )?;
            s.model()?;
            DynamicsPlan::Envelope {
                frequencies: frequencies(&s, f)?,
                scene: Box::new(s),
            }
        }
        StudyKind::Bifurcation {
            bias: b,
            frequency: f,
            amplitudes,
            points,
            settle_periods,
        } => {
            let s = with_drive(
                scene,
                [("bias", *b), ("amplitude", None), ("frequency", *f)],
            )?;
            let model = s.model()?;
            let frequency = s.drive.and_then(|d| d.frequency).ok_or_else(|| {
                SceneError::missing(
                    "frequency",
                    "a bifurcation diagram needs its frequency (or [drive] frequency)",
                )
            })?;
            let amplitudes = amplitudes.resolve("amplitudes")?;
            if amplitudes.len() > MAX_CELLS {
                return Err(SceneError::invalid(
                    "amplitudes",
                    format!("({} values)", amplitudes.len()),
                    format!("at most {MAX_CELLS} values"),
                ));
            }
            let defaults = dea_analysis::bifurcation::BifurcationOptions::default();
            let options = dea_analysis::bifurcation::BifurcationOptions {
                points: points.unwrap_or(defaults.points),
                settle_periods: settle_periods.unwrap_or(defaults.settle_periods),
                ..defaults
            };
            options.validate().map_err(invalid)?;
            #[allow(clippy::cast_precision_loss)]
            samples((options.points * amplitudes.len()) as f64, "points")?;
            DynamicsPlan::Bifurcation {
                bias: bias(&s),
                model: Box::new(model),
                frequency,
                amplitudes,
                options,
            }
        }
        StudyKind::Branch { .. } => match branch::plan(scene, kind)? {
            Some(p) => DynamicsPlan::Branch(Box::new(p)),
            None => unreachable_kind(kind)?,
        },
        _ => unreachable_kind(kind)?,
    })
}

fn unreachable_kind(kind: &StudyKind) -> Result<DynamicsPlan, SceneError> {
    Err(SceneError::invalid(
        "kind",
        kind.name(),
        "a dynamic study kind",
    ))
}
