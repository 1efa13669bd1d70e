//! Responses traced by continuation: the actuator's branch of periodic orbits followed in the
//! drive frequency, Φac or Φdc through folds ([`crate::continuation`]), each point an orbit
//! with its extremes, multipliers, stability and margins to failure (and the limit it crosses,
//! if any), the folds, period doublings and Neimark–Sacker points located on it, and for a
//! frequency response the resonance as the true peak of the branch (golden-section search on
//! the arclength between the neighbours of the largest point).
//!
//! A steep or folded curve is traced whole, with its unstable middle part marked; a grid
//! response ([`crate::response`]) would jump at a fold instead. Harmonic balance (with Hill's
//! multipliers) is the default method; shooting (with the monodromy matrix) is exact to the
//! ODE tolerance, and is the method in Φdc, whose orbits keep the period 1/f through Φdc = 0.

use dea_dynamics::Model;
use dea_numerics::roots::golden_section_max;
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::continuation::harmonic::HarmonicBranch;
use crate::continuation::shooting::{DriveFamily, DriveParameter, ShootingBranch};
use crate::continuation::{
    Branch, BranchEnd, BranchPoint, ContinuationOptions, SpecialKind, Start, continue_branch,
    point_along,
};
use crate::error::AnalysisError;
use crate::failure::{FailureOptions, failure};
use crate::floquet::Multiplier;
use crate::forcing::{SineDrive, SineForcing};
use crate::harmonic::{HarmonicOptions, harmonic_balance_in};
use crate::reasons::SteadyFailure;
use crate::response::{Resonance, ResponsePoint, SteadyMethod, harmonic_margins};
use crate::shooting::{ShootingOptions, periodic_orbit, sample_orbit};

/// Options of a traced response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TraceOptions {
    /// The orbits' method: harmonic balance with this many harmonics (the default, 8), or
    /// shooting (always, in Φdc).
    pub method: SteadyMethod,
    /// The ODE solver and sampling of shooting.
    pub shooting: ShootingOptions,
    /// Step control and tolerances of the continuation. The parameter is scaled by the start
    /// of its range (by the static failure voltage for Φac and Φdc), D by L0.
    pub continuation: ContinuationOptions,
    /// The resonance is refined until its arclength bracket is below this fraction.
    pub resonance_tolerance: f64,
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self {
            method: SteadyMethod::HarmonicBalance(8),
            shooting: ShootingOptions::default(),
            continuation: ContinuationOptions::default(),
            resonance_tolerance: 1e-7,
        }
    }
}

impl TraceOptions {
    /// Checks every option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.shooting.validate()?;
        self.continuation.validate()?;
        if let SteadyMethod::HarmonicBalance(h) = self.method {
            check::count("harmonics", h, 1, 256, "between 1 and 256")?;
        }
        check::fraction("resonance_tolerance", self.resonance_tolerance)?;
        Ok(())
    }
}

/// A point of a traced branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TracedPoint {
    /// The value of the continued parameter (Hz, or V for Φac and Φdc).
    pub parameter: f64,
    /// The orbit.
    #[serde(flatten)]
    pub orbit: ResponsePoint,
    /// The orbit's state (D, Ḋ) at t = 0 of the drive, in m and m/s: a start for shooting or a
    /// transient.
    pub start: [f64; 2],
    /// Whether the branch goes towards larger parameter values here (false: between two
    /// folds, where it turns back).
    pub forward: bool,
}

/// A special point of a traced branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracedSpecial {
    /// Fold, period doubling or Neimark–Sacker.
    pub kind: SpecialKind,
    /// The value of the continued parameter there (Hz or V).
    pub parameter: f64,
    /// Half the peak-to-peak of D there, in m.
    pub amplitude: f64,
    /// The mean of D there, in m.
    pub mean: f64,
    /// The Floquet multipliers there.
    pub multipliers: Vec<Multiplier>,
}

/// A traced branch of the actuator's orbits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracedBranch {
    /// The continued parameter.
    pub parameter: DriveParameter,
    /// The points in branch order, each with the limit its cycle crosses, if any.
    pub points: Vec<(TracedPoint, Option<SteadyFailure>)>,
    /// The special points in branch order.
    pub special: Vec<TracedSpecial>,
    /// How the branch ended: at an end of the range, or where no orbit could be continued
    /// (the cycle reaches a frame, Newton fails) with why.
    pub end: TraceEnd,
    /// Evaluations of the orbit's residual (a period's integration, or a balance).
    pub evaluations: usize,
}

/// How a traced branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum TraceEnd {
    /// At the end of the range, at this parameter value.
    Bound {
        /// Hz or V.
        parameter: f64,
    },
    /// At the most points allowed.
    MaxPoints,
    /// Where the branch could not be continued beyond the last point.
    Stopped {
        /// The last point's parameter value (Hz or V).
        parameter: f64,
        /// What met the continuation there.
        failure: SteadyFailure,
    },
}

/// A frequency response traced by continuation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracedResponse {
    /// The branch in the drive frequency.
    pub branch: TracedBranch,
    /// The largest amplitude along the branch among points inside every limit, refined
    /// between branch points (`bracketed` false: at an end of the branch).
    pub resonance: Option<Resonance>,
}

/// The frequency response of `model` under `drive` traced from `frequencies.0` towards
/// `frequencies.1` (Hz, > 0, either order) by continuation through its folds, with the
/// resonance at the branch's true peak. The direction matters only where the branch ends
/// early (the block reaches a frame): the part beyond is traced from the other end.
///
/// # Example
/// ```
/// use dea_analysis::forcing::SineDrive;
/// use dea_analysis::traced::{traced_response, TraceOptions};
/// use dea_dynamics::Model;
/// let r = traced_response(&Model::paper(), &SineDrive::new(0.0, 2e3)?, (20.0, 28.0), &TraceOptions::default())?;
/// let peak = r.resonance.unwrap();
/// assert!(peak.bracketed && peak.frequency > 23.0 && peak.frequency < 25.0);
/// // At the paper's drive the curve does not fold: the frequency only increases.
/// assert!(r.branch.points.iter().all(|(p, _)| p.forward));
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn traced_response(
    model: &Model,
    drive: &SineDrive,
    frequencies: (f64, f64),
    options: &TraceOptions,
) -> Result<TracedResponse, AnalysisError> {
    check::positive("frequencies.start", frequencies.0)?;
    check::positive("frequencies.stop", frequencies.1)?;
    let range = ordered(frequencies)?;
    let family = DriveFamily {
        drive: *drive,
        frequency: frequencies.0,
        parameter: DriveParameter::Frequency,
        scale: range.0,
    };
    let mut tracer = BranchTracer::new(model, family, options)?;
    let branch = tracer.run(frequencies.0, range)?;
    let resonance = tracer.resonance(&branch)?;
    Ok(TracedResponse {
        branch: branch.traced,
        resonance,
    })
}

/// (lo, hi) of two distinct finite ends, either order.
fn ordered((a, b): (f64, f64)) -> Result<(f64, f64), AnalysisError> {
    check::finite("range.start", a)?;
    check::finite("range.stop", b)?;
    #[allow(clippy::float_cmp)] // a range of one point, exactly
    if a == b {
        return Err(ParameterError {
            name: "range.stop",
            value: b,
            requirement: "different from the start",
        }
        .into());
    }
    Ok((a.min(b), a.max(b)))
}

/// The branch of orbits of `model` under `drive` at `frequency` (Hz) continued in
/// `parameter` (Φac or Φdc, V; for the frequency see [`traced_response`]) from `range.0`
/// towards `range.1` (V, either order), the other drive values taken from `drive`.
///
/// # Example
/// ```
/// use dea_analysis::continuation::shooting::DriveParameter;
/// use dea_analysis::forcing::SineDrive;
/// use dea_analysis::traced::{traced_branch, TraceOptions};
/// use dea_dynamics::Model;
/// // Φac from 0 to 3 kV at 20 Hz: the amplitude grows with the drive.
/// let b = traced_branch(&Model::paper(), &SineDrive::new(0.0, 0.0)?, 20.0, DriveParameter::Amplitude, (0.0, 3e3), &TraceOptions::default())?;
/// let amplitudes: Vec<f64> = b.points.iter().map(|(p, _)| p.orbit.amplitude).collect();
/// assert!(amplitudes.windows(2).all(|w| w[1] >= w[0]));
/// assert_eq!(b.points.last().unwrap().0.parameter, 3e3);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn traced_branch(
    model: &Model,
    drive: &SineDrive,
    frequency: f64,
    parameter: DriveParameter,
    range: (f64, f64),
    options: &TraceOptions,
) -> Result<TracedBranch, AnalysisError> {
    check::positive("frequency", frequency)?;
    let start = range.0;
    let range = ordered(range)?;
    let scale = match parameter {
        DriveParameter::Frequency => range.0.max(frequency),
        // The static failure voltage: Φac and Φdc of order one near failure.
        DriveParameter::Amplitude | DriveParameter::Bias => {
            let f = failure(model.actuator(), &FailureOptions::default())?;
            if f.voltage > 0.0 { f.voltage } else { 1e3 }
        }
    };
    let family = DriveFamily {
        drive: *drive,
        frequency: if parameter == DriveParameter::Frequency {
            start
        } else {
            frequency
        },
        parameter,
        scale,
    };
    let mut tracer = BranchTracer::new(model, family, options)?;
    Ok(tracer.run(start, range)?.traced)
}

/// The problem of a branch: harmonic balance or shooting.
enum Problem<'m> {
    Harmonic(HarmonicBranch<'m>, HarmonicOptions),
    Shooting(ShootingBranch<'m>),
}

/// A traced branch with the scaled branch it came from.
struct Traced {
    traced: TracedBranch,
    raw: Branch,
}

/// What tracing a branch keeps: the model, its drive family, the problem and the options.
struct BranchTracer<'m> {
    model: &'m Model,
    family: DriveFamily,
    problem: Problem<'m>,
    options: TraceOptions,
}

impl<'m> BranchTracer<'m> {
    fn new(
        model: &'m Model,
        family: DriveFamily,
        options: &TraceOptions,
    ) -> Result<Self, AnalysisError> {
        options.validate()?;
        let problem = match (options.method, family.parameter) {
            (
                SteadyMethod::HarmonicBalance(h),
                DriveParameter::Frequency | DriveParameter::Amplitude,
            ) => {
                Problem::Harmonic(
                    HarmonicBranch::new(model, family, h)?,
                    // The branch points are converged to the continuation's tolerance (the
                    // same scaled residual), so polishing them takes no iteration.
                    HarmonicOptions {
                        harmonics: h,
                        tolerance: options.continuation.tolerance,
                        ..HarmonicOptions::default()
                    },
                )
            }
            _ => Problem::Shooting(ShootingBranch::new(model, family, options.shooting.solver)?),
        };
        Ok(Self {
            model,
            family,
            problem,
            options: *options,
        })
    }

    /// The branch from `start` (physical) to the far end of `range` (physical).
    fn run(&mut self, start: f64, range: (f64, f64)) -> Result<Traced, AnalysisError> {
        let forcing = self.family.forcing(self.family.scaled(start))?;
        // Towards the far end of the range.
        let increasing = (start - range.0).abs() <= (start - range.1).abs();
        let state = self.first_guess(&forcing)?;
        let start = Start {
            state,
            parameter: self.family.scaled(start),
            increasing,
        };
        let range = (self.family.scaled(range.0), self.family.scaled(range.1));
        let o = &self.options.continuation;
        let raw = match &mut self.problem {
            Problem::Harmonic(p, _) => continue_branch(p, &start, range, o)?,
            Problem::Shooting(p) => continue_branch(p, &start, range, o)?,
        };
        let mut points = Vec::with_capacity(raw.points.len());
        let mut cut = None;
        for b in &raw.points {
            // A branch point whose cycle cannot be sampled (it passes a frame between the
            // samples of the balance) ends the branch there.
            let (orbit, start) = match self.orbit(b) {
                Ok(o) => o,
                Err(e) => {
                    let failure = self.failure_of(b.parameter, e)?;
                    cut = Some(failure);
                    break;
                }
            };
            let failure = SteadyFailure::crossing(&orbit.margins, orbit.amplitude);
            points.push((
                TracedPoint {
                    parameter: self.family.value(b.parameter),
                    orbit,
                    start,
                    forward: b.tangent.last().is_some_and(|t| *t > 0.0),
                },
                failure,
            ));
        }
        let mut special = Vec::with_capacity(raw.special.len());
        for s in raw.special.iter().filter(|s| s.after + 1 < points.len()) {
            let (orbit, _) = self.orbit(&s.point)?;
            special.push(TracedSpecial {
                kind: s.kind,
                parameter: self.family.value(s.point.parameter),
                amplitude: orbit.amplitude,
                mean: orbit.mean,
                multipliers: s.point.multipliers.clone(),
            });
        }
        let end = match (cut, &raw.end) {
            (Some(failure), _) => TraceEnd::Stopped {
                parameter: points
                    .last()
                    .map_or(self.family.value(raw.points[0].parameter), |p| {
                        p.0.parameter
                    }),
                failure,
            },
            (None, end) => self.end(end, raw.stop.as_ref()),
        };
        let raw = Branch {
            points: raw.points[..points.len()].to_vec(),
            ..raw
        };
        Ok(Traced {
            traced: TracedBranch {
                parameter: self.family.parameter,
                points,
                special,
                end,
                evaluations: raw.evaluations,
            },
            raw,
        })
    }

    /// A branch's end in physical units.
    fn end(&self, end: &BranchEnd, stop: Option<&AnalysisError>) -> TraceEnd {
        match end {
            BranchEnd::Bound { parameter } => TraceEnd::Bound {
                parameter: self.family.value(*parameter),
            },
            BranchEnd::MaxPoints => TraceEnd::MaxPoints,
            BranchEnd::Stopped { parameter, message } => {
                let failure = stop
                    .and_then(SteadyFailure::from_error)
                    .unwrap_or_else(|| SteadyFailure::no_orbit(message.clone()));
                TraceEnd::Stopped {
                    parameter: self.family.value(*parameter),
                    failure,
                }
            }
        }
    }

    /// The failure that an error met at a branch point stands for: a position outside the
    /// travel is the frame it passes; an invalid argument is returned.
    fn failure_of(&self, p: f64, e: AnalysisError) -> Result<SteadyFailure, AnalysisError> {
        let e = match e {
            AnalysisError::Geometry(_) => AnalysisError::OrbitLeavesTravel {
                frequency: self
                    .family
                    .forcing(p)
                    .map_or(self.family.frequency, |f| f.frequency()),
                cause: Box::new(e),
            },
            other => other,
        };
        SteadyFailure::from_error(&e).ok_or(e)
    }

    /// The first orbit's unknowns: harmonic balance or shooting from the equilibrium at the
    /// drive's root-mean-square voltage.
    fn first_guess(&mut self, forcing: &SineForcing) -> Result<Vec<f64>, AnalysisError> {
        Ok(match &mut self.problem {
            Problem::Harmonic(p, o) => {
                let mut ws = crate::harmonic::HarmonicWorkspace::new(o.harmonics)?;
                let orbit = harmonic_balance_in(&mut ws, self.model, forcing, None, o)?;
                p.unknowns(&orbit.coefficients)
            }
            Problem::Shooting(p) => {
                let orbit = periodic_orbit(self.model, forcing, None, &self.options.shooting)?;
                p.unknowns(orbit.start)
            }
        })
    }

    /// The orbit of a branch point, with the branch's multipliers, and its start.
    fn orbit(&mut self, b: &BranchPoint) -> Result<(ResponsePoint, [f64; 2]), AnalysisError> {
        let forcing = self.family.forcing(b.parameter)?;
        let multipliers = [b.multipliers[0], b.multipliers[1]];
        let (amplitude, mean, max, min, margins, start) = match &mut self.problem {
            Problem::Harmonic(p, o) => {
                let c = p.coefficients(&b.state);
                let orbit = p.orbit(&forcing, &c, o)?;
                let margins = harmonic_margins(self.model, &forcing, &orbit)?;
                (
                    orbit.amplitude,
                    orbit.mean,
                    orbit.max,
                    orbit.min,
                    margins,
                    orbit.start,
                )
            }
            Problem::Shooting(p) => {
                // The branch point is an orbit already (Newton at fixed frequency would stall
                // at a fold, where M − I is singular): sample it.
                let x = p.state(&b.state);
                let period = self.family.period(b.parameter)?;
                let o = sample_orbit(
                    self.model,
                    &forcing.to_drive(),
                    x,
                    period,
                    &self.options.shooting,
                )?;
                (0.5 * (o.max - o.min), o.mean, o.max, o.min, o.margins, x)
            }
        };
        let point = ResponsePoint {
            frequency: forcing.frequency(),
            amplitude,
            mean,
            stable: b.stable,
            max,
            min,
            multipliers,
            margins,
        };
        Ok((point, start))
    }

    /// The largest amplitude of the points inside every limit, refined along the arclength
    /// between the neighbours of the largest point.
    fn resonance(&mut self, branch: &Traced) -> Result<Option<Resonance>, AnalysisError> {
        let points = &branch.traced.points;
        let Some(i) = (0..points.len())
            .filter(|&i| points[i].1.is_none())
            .max_by(|&i, &j| {
                points[i]
                    .0
                    .orbit
                    .amplitude
                    .total_cmp(&points[j].0.orbit.amplitude)
            })
        else {
            return Ok(None);
        };
        let peak = &points[i].0;
        let end = Resonance {
            frequency: peak.orbit.frequency,
            amplitude: peak.orbit.amplitude,
            bracketed: false,
        };
        if i == 0 || i + 1 == points.len() || points[i - 1].1.is_some() || points[i + 1].1.is_some()
        {
            return Ok(Some(end));
        }
        let raw = &branch.raw.points;
        let from = raw[i - 1].clone();
        let options = self.options;
        let bracket = (from.arclength, raw[i + 1].arclength);
        let mut best = (peak.orbit.frequency, peak.orbit.amplitude);
        let amplitude_at = |s: f64| -> Result<f64, AnalysisError> {
            let b = match &mut self.problem {
                Problem::Harmonic(p, _) => {
                    point_along(p, &from, s - from.arclength, &options.continuation)?
                }
                Problem::Shooting(p) => {
                    point_along(p, &from, s - from.arclength, &options.continuation)?
                }
            };
            let (o, _) = self.orbit(&b)?;
            if o.amplitude > best.1 {
                best = (o.frequency, o.amplitude);
            }
            Ok(o.amplitude)
        };
        match golden_section_max(amplitude_at, bracket, options.resonance_tolerance) {
            Ok(_) => Ok(Some(Resonance {
                frequency: best.0,
                amplitude: best.1,
                bracketed: true,
            })),
            Err(e) if SteadyFailure::from_error(&e).is_some() => Ok(Some(end)),
            Err(e) => Err(e),
        }
    }
}
