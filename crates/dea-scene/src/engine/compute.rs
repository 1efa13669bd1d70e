//! Running the dynamic plans: transients, responses point by point, resonance studies, swept
//! sines and identification, each through the library's own calls.

use dea_analysis::AnalysisError;
use dea_analysis::bifurcation::bifurcation_diagram;
use dea_analysis::envelope::{EnvelopeOptions, envelope};
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::linear::natural_frequency;
use dea_analysis::poincare::{PoincareOptions, poincare_section};
use dea_analysis::response::{ResponseOptions, ResponsePoint};
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::spectrum::swept_sine;
use dea_analysis::traced::response_through_folds;
use dea_dynamics::SineVoltages;
use dea_dynamics::{Drive, Model, RunStats, Sampling, SimulationOptions, fit_polynomial, simulate};
use rayon::prelude::*;

use super::drive::{amplitude, bias};
use super::dynamics::{DynamicsPlan, FrequencyPlan, Timing};
use super::{Answer, Outcome, PointError, ResponseCurve, TransientRun, with_value};
use crate::scene::Scene;

/// Samples of the periodic orbit's one drawn cycle.
const CYCLE_SAMPLES: u32 = 200;

/// The frequency response of `model` under `drive` at `frequencies`, point by point: the
/// library reports each frequency without a steady state (and why) instead of aborting.
fn curve(
    model: &Model,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
    tick: &(dyn Fn(usize) + Sync),
) -> Answer<ResponseCurve> {
    let r = response_through_folds(model, drive, frequencies, options, &mut |_, _| tick(1));
    let (points, failures, resonance, stats) = match r {
        Ok(r) => (r.points, r.failures, Some(r.resonance), r.stats),
        Err(AnalysisError::NoSteadyState { failures }) => {
            (Vec::new(), failures, None, RunStats::default())
        }
        Err(e) => return Err(e.into()),
    };
    let mut all: Vec<(f64, Answer<ResponsePoint>)> = points
        .into_iter()
        .map(|p| (p.frequency, Ok(p)))
        .chain(failures.into_iter().map(|p| {
            (
                p.frequency,
                Err(PointError::NoSteadyState(Box::new(p.failure))),
            )
        }))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(ResponseCurve {
        bias: drive.bias(),
        amplitude: drive.amplitude(),
        points: all,
        resonance,
        stats,
    })
}

/// The grid of a frequency plan for `model` at `bias`.
fn grid(plan: &FrequencyPlan, model: &Model, bias: f64) -> Answer<Vec<f64>> {
    Ok(match plan {
        FrequencyPlan::Hz(f) => f.clone(),
        FrequencyPlan::Relative { natural, factors } => {
            let centre = natural * natural_frequency(&model.oscillator(), bias)?.frequency;
            factors.iter().map(|k| centre * k).collect()
        }
    })
}

fn curve_of(
    scene: &Scene,
    plan: &FrequencyPlan,
    options: &ResponseOptions,
    tick: &(dyn Fn(usize) + Sync),
) -> Answer<ResponseCurve> {
    let model = scene.model()?;
    let b = bias(scene);
    let drive = SineDrive::new(SineVoltages {
        bias: b,
        amplitude: amplitude(scene, "")?,
    })?;
    let f = grid(plan, &model, b)?;
    curve(&model, &drive, &f, options, tick)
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
) -> (Vec<Answer<f64>>, Answer<dea_dynamics::PolynomialFit>) {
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

impl DynamicsPlan {
    pub(crate) fn size(&self) -> usize {
        match self {
            Self::Transient { .. } | Self::Swept { .. } => 1,
            Self::Response { frequencies, .. } => frequency_count(frequencies),
            Self::Resonance {
                values,
                frequencies,
                ..
            } => values.len() * frequency_count(frequencies),
            Self::Identify { data, .. } => data.len(),
            Self::Envelope { frequencies, .. } => frequency_count(frequencies),
            Self::Bifurcation { amplitudes, .. } => amplitudes.len(),
            Self::Branch(_) => 1,
        }
    }

    pub(crate) fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<Outcome, PointError> {
        Ok(match self {
            Self::Transient {
                model,
                bias,
                amplitude,
                timing,
                simulation,
            } => {
                let run = match *timing {
                    Timing::Periodic {
                        frequency,
                        periods,
                        samples_per_period,
                    } => {
                        let forcing = SineForcing::new(Sine {
                            bias: *bias,
                            amplitude: *amplitude,
                            frequency,
                        })?;
                        let section = poincare_section(
                            model,
                            &forcing,
                            &PoincareOptions {
                                periods,
                                samples_per_period,
                                simulation: *simulation,
                                shooting: ShootingOptions::default(),
                            },
                        )?;
                        let o = &section.orbit;
                        let cycle = simulate(
                            model,
                            &forcing.to_drive(),
                            &Sampling::Times(
                                (0..=CYCLE_SAMPLES)
                                    .map(|i| o.period * f64::from(i) / f64::from(CYCLE_SAMPLES))
                                    .collect(),
                            ),
                            &SimulationOptions {
                                initial: Some(o.start),
                                solver: ShootingOptions::default().solver,
                                ..SimulationOptions::default()
                            },
                        )?;
                        TransientRun::Periodic {
                            section: Box::new(section),
                            cycle,
                        }
                    }
                    Timing::Plain {
                        duration,
                        sample_rate,
                    } => {
                        let t = simulate(
                            model,
                            &Drive::Constant { voltage: *bias },
                            &Sampling::Rate {
                                rate: sample_rate,
                                duration,
                            },
                            simulation,
                        )?;
                        if let Some(ev) = t.event {
                            return Err(dea_analysis::AnalysisError::TransientStopped(ev).into());
                        }
                        TransientRun::Plain(t)
                    }
                };
                tick(1);
                Outcome::Transient {
                    reference_position: model.actuator().reference_position(),
                    bias: *bias,
                    amplitude: *amplitude,
                    frequency: match timing {
                        Timing::Periodic { frequency, .. } => Some(*frequency),
                        Timing::Plain { .. } => None,
                    },
                    run,
                }
            }
            Self::Response {
                scene,
                frequencies,
                options,
            } => Outcome::FrequencyResponse(curve_of(scene, frequencies, options, tick)?),
            Self::Resonance {
                scene,
                key,
                values,
                frequencies,
            } => {
                let curves = values
                    .par_iter()
                    .map(|&v| {
                        let c = with_value(scene, key, v).and_then(|s| {
                            let options = ResponseOptions {
                                method: super::drive::steady_method(None, None, s.tolerance()?)?,
                                ..ResponseOptions::default()
                            };
                            curve_of(&s, frequencies, &options, tick)
                        });
                        (v, c)
                    })
                    .collect();
                Outcome::ResonanceStudy {
                    key: key.clone(),
                    curves,
                }
            }
            Self::Swept {
                model,
                sweep,
                options,
            } => {
                let result = swept_sine(model, sweep, options)?;
                tick(1);
                Outcome::SweptSine {
                    reference_position: model.actuator().reference_position(),
                    sweep: *sweep,
                    duration: options.duration,
                    sample_rate: options.sample_rate,
                    result: Box::new(result),
                }
            }
            Self::Bifurcation {
                model,
                bias,
                frequency,
                amplitudes,
                options,
            } => {
                let d = bifurcation_diagram(model, *bias, *frequency, amplitudes, options)?;
                tick(amplitudes.len());
                Outcome::Bifurcation {
                    reference_position: model.actuator().reference_position(),
                    frequency: *frequency,
                    bias: *bias,
                    slices: amplitudes
                        .iter()
                        .zip(d)
                        .map(|(a, s)| (*a, s.map_err(PointError::from)))
                        .collect(),
                }
            }
            Self::Branch(plan) => {
                let o = plan.run()?;
                tick(1);
                o
            }
            Self::Envelope { scene, frequencies } => {
                let model = scene.model()?;
                let b = bias(scene);
                let f = grid(frequencies, &model, b)?;
                let e = envelope(&model, b, &f, &EnvelopeOptions::default())?;
                tick(f.len());
                Outcome::Envelope {
                    bias: b,
                    static_failure: failure(model.actuator(), &FailureOptions::default())?.voltage,
                    points: f
                        .into_iter()
                        .zip(e)
                        .map(|(f, p)| (f, p.map_err(PointError::from)))
                        .collect(),
                }
            }
            Self::Identify {
                model,
                drive,
                data,
                degree,
            } => {
                let (damping, fit) = identify(model, drive, data, *degree, tick);
                Outcome::IdentifyDamping {
                    bias: drive.bias(),
                    amplitude: drive.amplitude(),
                    data: data.clone(),
                    damping,
                    fit,
                }
            }
        })
    }
}

fn frequency_count(f: &FrequencyPlan) -> usize {
    match f {
        FrequencyPlan::Hz(v) => v.len(),
        FrequencyPlan::Relative { factors, .. } => factors.len(),
    }
}
