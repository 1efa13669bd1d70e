//! Tracing one branch: the problem (harmonic balance or shooting), the continuation, and the
//! branch points turned into orbits with their margins, in physical units.

use dea_dynamics::{Actuator, Model};
use dea_numerics::roots::golden_section_max;

use super::{TraceEnd, TraceOptions, TracedBranch, TracedPoint, TracedSpecial};
use crate::continuation::harmonic::HarmonicBranch;
use crate::continuation::shooting::{DriveFamily, DriveParameter, ShootingBranch};
use crate::continuation::{Branch, BranchEnd, BranchPoint, Start, continue_branch, point_along};
use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineForcing;
use crate::harmonic::HarmonicOptions;
use crate::reasons::SteadyFailure;
use crate::response::{Resonance, ResponsePoint, SteadyMethod, harmonic_margins};
use crate::shooting::{periodic_orbit, sample_orbit};

/// The problem of a branch: harmonic balance or shooting.
enum Problem<'m, F: SteadyFilms> {
    Harmonic(HarmonicBranch<'m, Model<F>>, HarmonicOptions),
    Shooting(ShootingBranch<'m, Model<F>>),
}

/// A traced branch with the scaled branch it came from.
pub(super) struct Traced {
    pub(super) traced: TracedBranch,
    raw: Branch,
}

/// What tracing a branch keeps: the model, its drive family, the problem and the options.
pub(super) struct BranchTracer<'m, F: SteadyFilms = Actuator> {
    model: &'m Model<F>,
    family: DriveFamily,
    problem: Problem<'m, F>,
    options: TraceOptions,
}

impl<'m, F: SteadyFilms> BranchTracer<'m, F> {
    pub(super) fn new(
        model: &'m Model<F>,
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
    pub(super) fn run(&mut self, start: f64, range: (f64, f64)) -> Result<Traced, AnalysisError> {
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
                let failure = match stop {
                    // The corrector's parameter is scaled: say where in physical units.
                    Some(AnalysisError::NoBranchPoint {
                        parameter: p,
                        iterations,
                        residual,
                    }) => SteadyFailure {
                        iterations: Some(*iterations),
                        residual: Some(*residual),
                        ..SteadyFailure::no_orbit(format!(
                            "the branch could not be continued beyond {} ({:?}): the corrector \
                             did not converge near {} in {iterations} iterations (residual \
                             {residual})",
                            self.family.value(*parameter),
                            self.family.parameter,
                            self.family.value(*p),
                        ))
                    },
                    other => other
                        .and_then(SteadyFailure::from_error)
                        .unwrap_or_else(|| SteadyFailure::no_orbit(message.clone())),
                };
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
                let orbit = p.orbit(forcing, None, o)?;
                p.unknowns(&orbit.coefficients)
            }
            Problem::Shooting(p) => {
                let orbit = periodic_orbit(self.model, forcing, None, &self.options.shooting)?;
                p.unknowns(&orbit.start)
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
                let orbit = p.orbit(&forcing, Some(&c), o)?;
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
                let x = [x[0], x[1]];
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
            accuracy: None,
        };
        Ok((point, start))
    }

    /// The orbits of a frequency `branch` at the drive frequency `value`: one on each segment between
    /// neighbouring branch points that straddles it (a branch point at exactly `value` taken as
    /// it is), located on the segment by the Illinois method on the arclength with
    /// [`point_along`] (at most 40 corrections a segment). Each comes with its stability from
    /// the branch's multipliers there.
    pub(super) fn at_parameter(
        &mut self,
        branch: &Traced,
        value: f64,
    ) -> Result<Vec<ResponsePoint>, AnalysisError> {
        let target = self.family.scaled(value);
        let raw = &branch.raw.points;
        let mut found = Vec::new();
        for (k, b) in raw.iter().enumerate() {
            #[allow(clippy::float_cmp)] // a branch point at the value itself
            if b.parameter == target {
                found.push(self.orbit(b)?.0);
                continue;
            }
            let Some(next) = raw.get(k + 1) else { break };
            let (ga, gb) = (b.parameter - target, next.parameter - target);
            if ga.signum() == gb.signum() || gb == 0.0 {
                continue;
            }
            let mut lo = (0.0, ga);
            let mut hi = (next.arclength - b.arclength, gb);
            let options = self.options.continuation;
            let mut best: Option<BranchPoint> = None;
            for _ in 0..40 {
                let s = lo.0 - lo.1 * (hi.0 - lo.0) / (hi.1 - lo.1);
                let p = match &mut self.problem {
                    Problem::Harmonic(pr, _) => point_along(pr, b, s, &options)?,
                    Problem::Shooting(pr) => point_along(pr, b, s, &options)?,
                };
                let g = p.parameter - target;
                let done = g.abs() <= 1e-13 * target.abs();
                best = Some(p);
                if done {
                    break;
                }
                // Illinois: the end kept twice in a row is halved.
                if g.signum() == lo.1.signum() {
                    lo = (s, g);
                    hi.1 *= 0.5;
                } else {
                    hi = (s, g);
                    lo.1 *= 0.5;
                }
            }
            // A segment where 40 corrections did not come within 1e-9 of the value gives none.
            if let Some(p) = best.filter(|p| (p.parameter - target).abs() <= 1e-9 * target.abs()) {
                let (mut orbit, _) = self.orbit(&p)?;
                // At most 1e-9 from it, and as a rule 1e-13: the grid's value.
                orbit.frequency = value;
                found.push(orbit);
            }
        }
        Ok(found)
    }

    /// The largest amplitude of the points inside every limit, refined along the arclength
    /// between the neighbours of the largest point.
    pub(super) fn resonance(
        &mut self,
        branch: &Traced,
    ) -> Result<Option<Resonance>, AnalysisError> {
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
