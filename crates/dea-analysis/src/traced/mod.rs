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
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::continuation::shooting::{DriveFamily, DriveParameter};
use crate::continuation::{ContinuationOptions, SpecialKind};
use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::floquet::Multiplier;
use crate::forcing::SineDrive;
use crate::harmonic::Harmonics;
use crate::reasons::SteadyFailure;
use crate::response::{Resonance, ResponsePoint, SteadyMethod};
use crate::shooting::ShootingOptions;

mod grid;
mod tracer;

pub use grid::{JUMP, response_through_folds};
use tracer::BranchTracer;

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
            method: SteadyMethod::HarmonicBalance(Harmonics::DEFAULT),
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
        match self.method {
            SteadyMethod::Tolerance(t) => {
                return Err(ParameterError::new(
                    "tolerance",
                    t,
                    "absent: a traced branch keeps one method along it; give harmonics or shooting",
                )
                .into());
            }
            SteadyMethod::HarmonicBalance(_) | SteadyMethod::Shooting => {}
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
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::traced::{traced_response, TraceOptions};
/// use dea_dynamics::Model;
/// let r = traced_response(&Model::paper(), &SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 })?, (20.0, 28.0), &TraceOptions::default())?;
/// let peak = r.resonance.unwrap();
/// assert!(peak.bracketed && peak.frequency > 23.0 && peak.frequency < 25.0);
/// // At the paper's drive the curve does not fold: the frequency only increases.
/// assert!(r.branch.points.iter().all(|(p, _)| p.forward));
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn traced_response<F: SteadyFilms>(
    model: &Model<F>,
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
        return Err(ParameterError::new("range.stop", b, "different from the start").into());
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
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::traced::{traced_branch, TraceOptions};
/// use dea_dynamics::Model;
/// // Φac from 0 to 3 kV at 20 Hz: the amplitude grows with the drive.
/// let b = traced_branch(&Model::paper(), &SineDrive::new(SineVoltages { bias: 0.0, amplitude: 0.0 })?, 20.0, DriveParameter::Amplitude, (0.0, 3e3), &TraceOptions::default())?;
/// let amplitudes: Vec<f64> = b.points.iter().map(|(p, _)| p.orbit.amplitude).collect();
/// assert!(amplitudes.windows(2).all(|w| w[1] >= w[0]));
/// assert_eq!(b.points.last().unwrap().0.parameter, 3e3);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn traced_branch<F: SteadyFilms>(
    model: &Model<F>,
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
            let f = model.films().static_failure()?;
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
