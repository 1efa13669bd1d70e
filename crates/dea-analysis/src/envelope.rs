//! The safe operating envelope: for each drive frequency, the largest Φac (at a given Φdc) for
//! which the periodic orbit, continued in Φac from a small drive, exists, is stable, and over
//! its whole cycle stays inside the frames and below the active film's loss-of-tension and
//! breakdown voltages; with the limit that ends it and the stroke there.
//!
//! The continuation steps Φac up by shooting, each orbit starting from the last one found;
//! a step that meets a limit is halved (so the branch is followed, not jumped) and retried from
//! the last orbit inside every limit, until a step no longer than `EnvelopeOptions::tolerance`
//! of the static failure voltage still meets it: that locates the limit to the tolerance. A Newton that no longer
//! converges from an orbit a tolerance away is the branch turning back in Φac: a `fold`,
//! unless that orbit is within one step's reach of a frame, which is then the limit.
//!
//! Φdc + Φac may pass the static failure voltage: the orbit does not sit at the static
//! equilibrium, and at the voltage's peak its stretch is not the static one, so the limit is
//! what the cycle meets (above the 2f resonance of the paper's design at ζ = 0.05 N s/m,
//! breakdown on the orbit at 12.93 kV where the static curve breaks down at 12.51 kV). The
//! continuation is bounded: past [`SEARCH_BOUND`] times the static failure voltage it stops
//! with `search-bound`.
use dea_dynamics::Model;
use dea_dynamics::SineVoltages;
use dea_numerics::check;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineDrive;
use crate::margins::OrbitMargins;
use crate::shooting::{PeriodicOrbit, ShootingOptions, orbit_past_static_failure, periodic_orbit};

/// The envelope's continuation stops at this multiple of the static failure voltage (less
/// |Φdc|) with every limit still ahead: no design tried comes near it (the film breaks down on
/// its orbit first), but the search is bounded.
pub const SEARCH_BOUND: f64 = 4.0;

/// What ends the envelope at a frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Limit {
    /// The cycle reaches the active film's loss of tension.
    LossOfTension,
    /// The cycle reaches the active film's breakdown.
    ElectricalBreakdown,
    /// The block reaches the lower frame.
    LowerFrame,
    /// The block reaches the upper frame.
    UpperFrame,
    /// The orbit loses stability (a multiplier leaves the unit circle).
    Unstable,
    /// The branch turns back in Φac (shooting no longer converges next to the last orbit).
    Fold,
    /// Φdc + Φac reaches the static failure voltage without any other limit first. No
    /// longer produced by [`envelope`], which continues the orbit past that voltage; kept so
    /// that earlier outputs still read.
    StaticFailure,
    /// Φac reached [`SEARCH_BOUND`] times the static failure voltage (less |Φdc|) with the
    /// orbit inside every limit.
    SearchBound,
}

impl Limit {
    /// The name used in output files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::LossOfTension => "loss-of-tension",
            Self::ElectricalBreakdown => "electrical-breakdown",
            Self::LowerFrame => "lower-frame",
            Self::UpperFrame => "upper-frame",
            Self::Unstable => "unstable",
            Self::Fold => "fold",
            Self::StaticFailure => "static-failure",
            Self::SearchBound => "search-bound",
        }
    }
}

/// The envelope at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnvelopePoint {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// The largest Φac inside every limit, in V (to the tolerance).
    pub amplitude_limit: f64,
    /// What ends it.
    pub limit: Limit,
    /// The peak-to-peak stroke of D on the orbit at `amplitude_limit`, in m.
    pub stroke: f64,
    /// The margins of that orbit.
    pub margins: OrbitMargins,
}

/// Options of an envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvelopeOptions {
    /// The shooting of each orbit.
    pub shooting: ShootingOptions,
    /// The first Φac and the first step, as fractions of the static failure voltage less Φdc.
    pub first_step: f64,
    /// The limit is located to this fraction of the static failure voltage.
    pub tolerance: f64,
}

impl Default for EnvelopeOptions {
    /// Steps of 5 % of the static failure voltage, the limit to 1e-4 of it.
    fn default() -> Self {
        Self {
            shooting: ShootingOptions::default(),
            first_step: 0.05,
            tolerance: 1e-4,
        }
    }
}

impl EnvelopeOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.shooting.validate()?;
        check::fraction("first_step", self.first_step)?;
        check::fraction("tolerance", self.tolerance)?;
        Ok(())
    }
}

/// What the envelope needs of an orbit: its margins, its stability and its stroke. Shooting's
/// orbit and a circuit's have them.
pub(crate) trait EnvelopeOrbit {
    /// The cycle's margins.
    fn margins(&self) -> &OrbitMargins;
    /// Whether every multiplier lies inside the unit circle.
    fn stable(&self) -> bool;
    /// The peak-to-peak stroke of D, in m.
    fn stroke(&self) -> f64;
}

impl EnvelopeOrbit for PeriodicOrbit {
    fn margins(&self) -> &OrbitMargins {
        &self.margins
    }
    fn stable(&self) -> bool {
        self.stable
    }
    fn stroke(&self) -> f64 {
        self.max - self.min
    }
}

/// Whether an orbit is inside every limit, or which it meets first.
fn judge(o: &impl EnvelopeOrbit) -> Option<Limit> {
    let m = o.margins();
    if m.lower_frame.value <= 0.0 {
        Some(Limit::LowerFrame)
    } else if m.upper_frame.value <= 0.0 {
        Some(Limit::UpperFrame)
    } else if let Some((breakdown, _)) = m.crossed_film_limit() {
        Some(if breakdown {
            Limit::ElectricalBreakdown
        } else {
            Limit::LossOfTension
        })
    } else if !o.stable() {
        Some(Limit::Unstable)
    } else {
        None
    }
}

/// A frame within reach of the last good orbit (`good`, at Φac = `phi`) over one final step
/// (`step`, V): where shooting stops converging that close to a frame, the frame is what ends
/// the branch (near contact the period map loses its smoothness, and whether Newton fails
/// before a converged orbit crosses the frame turns on the integrator's last digits; at
/// 22.5 Hz the paper's design stops 3.2 µm below the frame either way). The reach is twice the
/// change of the stroke over the step, the stroke taken as growing in proportion to Φac.
fn frame_in_reach(good: &impl EnvelopeOrbit, phi: f64, step: f64) -> Option<Limit> {
    let reach = 2.0 * good.stroke() * step / phi;
    let m = good.margins();
    if m.upper_frame.value <= reach {
        Some(Limit::UpperFrame)
    } else if m.lower_frame.value <= reach {
        Some(Limit::LowerFrame)
    } else {
        None
    }
}

/// The limit an error stands for, at a Φac a step past the last good orbit.
fn limit_of_error(e: &AnalysisError) -> Option<Limit> {
    use crate::reasons::{FailureKind, SteadyFailure};
    let f = SteadyFailure::from_error(e)?;
    Some(match f.kind {
        FailureKind::LowerFrame => Limit::LowerFrame,
        FailureKind::UpperFrame => Limit::UpperFrame,
        FailureKind::LossOfTension => Limit::LossOfTension,
        FailureKind::ElectricalBreakdown => Limit::ElectricalBreakdown,
        // The envelope shoots at fixed settings: a missed tolerance cannot arise.
        FailureKind::NoOrbit | FailureKind::ToleranceNotMet => Limit::Fold,
    })
}

/// The safe envelope of `model` at each of `frequencies` (Hz, increasing, each > 0) under a
/// bias Φdc (`bias`, V), in parallel over the frequencies. A frequency where not even a small
/// drive has an orbit gives its error in its place; the others complete.
///
/// # Example
/// ```
/// use dea_analysis::envelope::{envelope, EnvelopeOptions, Limit};
/// use dea_dynamics::Model;
/// let e = envelope(&Model::paper(), 0.0, &[23.0, 30.0], &EnvelopeOptions::default())?;
/// // Just below the 2f resonance the block reaches the upper frame well below the static
/// // failure voltage, 12.51 kV; above it the orbit stays inside past that voltage.
/// let (below, above) = (e[0].as_ref().unwrap(), e[1].as_ref().unwrap());
/// assert_eq!(below.limit, Limit::UpperFrame);
/// assert!(below.amplitude_limit > 0.0 && below.amplitude_limit < 12.51e3);
/// assert!(above.amplitude_limit > 12.51e3);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn envelope<F: SteadyFilms + Sync>(
    model: &Model<F>,
    bias: f64,
    frequencies: &[f64],
    options: &EnvelopeOptions,
) -> Result<Vec<Result<EnvelopePoint, AnalysisError>>, AnalysisError> {
    options.validate()?;
    check::finite("bias", bias)?;
    check::increasing_positive("frequencies", frequencies)?;
    let f = model.films().static_failure()?;
    let room = f.voltage - bias.abs();
    if room <= 0.0 || room.is_nan() {
        return Err(AnalysisError::PastFailure {
            voltage: bias,
            mode: f.mode,
            critical_voltage: f.voltage,
        });
    }
    Ok(frequencies
        .par_iter()
        .map(|&freq| envelope_at(model, bias, freq, room, f.voltage, options))
        .collect())
}

/// The envelope at one frequency; `room` is the static failure voltage less |Φdc|.
fn envelope_at<F: SteadyFilms + Sync>(
    model: &Model<F>,
    bias: f64,
    frequency: f64,
    room: f64,
    static_voltage: f64,
    options: &EnvelopeOptions,
) -> Result<EnvelopePoint, AnalysisError> {
    let orbit_at = |phi: f64,
                    guess: Option<&PeriodicOrbit>|
     -> Result<PeriodicOrbit, AnalysisError> {
        let forcing = SineDrive::new(SineVoltages {
            bias,
            amplitude: phi,
        })?
        .at(frequency)?;
        match guess {
            // Continued from the last orbit: past the static failure voltage too.
            Some(g) => orbit_past_static_failure(model, &forcing, Some(g.start), &options.shooting),
            None => periodic_orbit(model, &forcing, None, &options.shooting),
        }
    };
    let continued = continue_amplitude(
        orbit_at,
        (room, options.tolerance * static_voltage),
        options,
    )?;
    Ok(continued.point(frequency))
}

/// Where Φac's continuation ended: the last orbit inside every limit, at `amplitude` (V), and
/// the limit met past it.
pub(crate) struct Continued<O> {
    pub(crate) amplitude: f64,
    pub(crate) orbit: O,
    pub(crate) limit: Limit,
}

impl<O: EnvelopeOrbit> Continued<O> {
    /// The envelope's point at `frequency`.
    pub(crate) fn point(&self, frequency: f64) -> EnvelopePoint {
        EnvelopePoint {
            frequency,
            amplitude_limit: self.amplitude,
            limit: self.limit,
            stroke: self.orbit.stroke(),
            margins: *self.orbit.margins(),
        }
    }
}

/// Φac continued up from a small drive by `orbit_at` (the orbit at Φac from the last one, or
/// from rest), in steps of `options.first_step` of `room` (V: the static failure voltage less
/// |Φdc|, or what the source needs for the film to see it), each step that meets a limit
/// halved until it is no longer than `tol` (V), up to [`SEARCH_BOUND`] times `room`.
pub(crate) fn continue_amplitude<O: EnvelopeOrbit>(
    orbit_at: impl Fn(f64, Option<&O>) -> Result<O, AnalysisError>,
    (room, tol): (f64, f64),
    options: &EnvelopeOptions,
) -> Result<Continued<O>, AnalysisError> {
    // One trial: inside every limit (the orbit), or the limit met.
    let trial = |phi: f64, guess: Option<&O>| -> Result<Result<O, Limit>, AnalysisError> {
        match orbit_at(phi, guess) {
            Ok(o) => Ok(match judge(&o) {
                None => Ok(o),
                Some(limit) => Err(limit),
            }),
            Err(e) => limit_of_error(&e).map(Err).ok_or(e),
        }
    };
    let mut step = options.first_step * room;
    let mut good_phi = step.min(room);
    let mut good = match trial(good_phi, None)? {
        Ok(o) => o,
        // Even the first step meets a limit: start again from a drive near zero.
        Err(_) => {
            good_phi = 0.0;
            orbit_at(tol.min(room) * 1e-3, None)?
        }
    };
    let bound = SEARCH_BOUND * room;
    let limit = loop {
        let phi = (good_phi + step).min(bound);
        if phi <= good_phi {
            break Limit::SearchBound;
        }
        match trial(phi, Some(&good))? {
            Ok(o) => {
                good_phi = phi;
                good = o;
                step = (1.5 * step).min(options.first_step * room);
            }
            // Halve the step until the limit is bracketed within a tolerance or the branch is
            // followed past whatever stopped the longer step.
            Err(Limit::Fold) if step <= tol => {
                break frame_in_reach(&good, good_phi, step).unwrap_or(Limit::Fold);
            }
            Err(l) if step <= tol => break l,
            Err(_) => step *= 0.5,
        }
    };
    Ok(Continued {
        amplitude: good_phi,
        orbit: good,
        limit,
    })
}
