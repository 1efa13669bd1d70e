//! A branch of orbits through a circuit, by the one arclength continuation
//! ([`crate::continuation::continue_branch`]) of the shooting problem
//! ([`crate::continuation::shooting::ShootingBranch`]) on [`CircuitModel`]'s period map of
//! (D, Ḋ, v) over 1/f, in f, Φac or Φdc of the source, through folds. Each branch point is
//! then the orbit through the circuit from the continuation's start (re-converged by shooting)
//! with its cycle and its margins at the film's voltage; a branch in f also has its resonance,
//! refined between the neighbours of its highest point.

use dea_dynamics::{Circuit, Model};
use dea_numerics::check;
use dea_numerics::roots::golden_section_max;
use serde::{Deserialize, Serialize};

use super::orbit::{CircuitModel, CircuitOrbit, circuit_orbit, orbit_from};
use crate::AnalysisError;
use crate::continuation::shooting::{DriveFamily, DriveParameter, ShootingBranch};
use crate::continuation::{BranchEnd, ContinuationOptions, SpecialKind, Start, continue_branch};
use crate::films::SteadyFilms;
use crate::forcing::SineDrive;
use crate::response::Resonance;
use crate::shooting::ShootingOptions;

/// Options of a branch through a circuit.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CircuitBranchOptions {
    /// The arclength continuation, in its scaled units.
    pub continuation: ContinuationOptions,
    /// Shooting: the solver of the period map and of each point's orbit.
    pub shooting: ShootingOptions,
}

/// One point of a branch through a circuit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircuitBranchPoint {
    /// The parameter: f in Hz, or Φac or Φdc in V.
    pub parameter: f64,
    /// Whether the branch goes towards larger parameter values there.
    pub forward: bool,
    /// The orbit, with its cycle and margins.
    pub orbit: CircuitOrbit,
}

/// A special point located on a branch through a circuit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitSpecial {
    /// What happens there.
    pub kind: SpecialKind,
    /// Its parameter (Hz or V).
    pub parameter: f64,
}

/// A branch of orbits through a circuit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircuitBranch {
    /// The parameter continued.
    pub parameter: DriveParameter,
    /// The points, in branch order.
    pub points: Vec<CircuitBranchPoint>,
    /// The folds, period doublings and Neimark–Sacker points, in branch order.
    pub special: Vec<CircuitSpecial>,
    /// Why the branch ended.
    pub end: BranchEnd,
    /// For a branch in f, its peak: golden-section shooting between the neighbours of the
    /// point of the largest amplitude (to 1e-7 of f), or that point where it ends the branch
    /// (`bracketed` false).
    pub resonance: Option<Resonance>,
}

/// The point of the largest amplitude, with its index.
fn peak(points: &[CircuitBranchPoint]) -> Option<(usize, &CircuitBranchPoint)> {
    points
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.orbit.amplitude.total_cmp(&b.1.orbit.amplitude))
}

/// The resonance of a branch in f: golden-section shooting on the amplitude between the
/// peak point's neighbours, each orbit from the peak's start.
fn resonance(
    (model, circuit): (&Model, &Circuit),
    drive: &SineDrive,
    points: &[CircuitBranchPoint],
    shooting: &ShootingOptions,
) -> Result<Option<Resonance>, AnalysisError> {
    let Some((k, top)) = peak(points) else {
        return Ok(None);
    };
    let at_end = Resonance {
        frequency: top.parameter,
        amplitude: top.orbit.amplitude,
        bracketed: false,
    };
    if k == 0 || k + 1 == points.len() {
        return Ok(Some(at_end));
    }
    let (a, b) = (points[k - 1].parameter, points[k + 1].parameter);
    let mut best = (top.parameter, top.orbit.amplitude);
    let amplitude_at = |f: f64| -> Result<f64, AnalysisError> {
        let o = orbit_from(model, circuit, &drive.at(f)?, top.orbit.start, shooting)?;
        if o.amplitude > best.1 {
            best = (f, o.amplitude);
        }
        Ok(o.amplitude)
    };
    golden_section_max(amplitude_at, (a.min(b), a.max(b)), RESONANCE_TOLERANCE)?;
    Ok(Some(Resonance {
        frequency: best.0,
        amplitude: best.1,
        bracketed: true,
    }))
}

/// The relative tolerance of the resonance's frequency.
const RESONANCE_TOLERANCE: f64 = 1e-7;

/// The branch of `model`'s orbits through `circuit` under the source `drive` continued in
/// `parameter` from `range.0` towards `range.1` (Hz for f; V for Φac or Φdc, at `frequency`),
/// the other drive values taken from `drive`.
///
/// # Errors
/// Invalid options or range; a circuit with a current limit; no orbit at the start (as
/// [`circuit_orbit`]).
pub fn circuit_branch(
    model: &Model,
    circuit: &Circuit,
    drive: &SineDrive,
    frequency: f64,
    parameter: DriveParameter,
    range: (f64, f64),
    options: &CircuitBranchOptions,
) -> Result<CircuitBranch, AnalysisError> {
    options.continuation.validate()?;
    options.shooting.validate()?;
    circuit.without_limit(
        "absent for continuation: the period map is not smooth across the limit's switches",
    )?;
    check::positive("frequency", frequency)?;
    for (name, v) in [("range.start", range.0), ("range.stop", range.1)] {
        check::finite(name, v)?;
    }
    let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
    #[allow(clippy::float_cmp)] // a range of one point, exactly
    if lo == hi {
        return Err(dea_numerics::ParameterError::new(
            "range.stop",
            range.1,
            "different from the start",
        )
        .into());
    }
    let scale = match parameter {
        DriveParameter::Frequency => {
            check::positive("range.start", lo)?;
            lo
        }
        DriveParameter::Amplitude | DriveParameter::Bias => {
            model.actuator().static_failure()?.voltage.max(1e3)
        }
    };
    let family = DriveFamily {
        drive: *drive,
        frequency: if parameter == DriveParameter::Frequency {
            range.0
        } else {
            frequency
        },
        parameter,
        scale,
    };
    let start_forcing = family.forcing(family.scaled(range.0))?;
    let first = circuit_orbit(model, circuit, &start_forcing, None, &options.shooting)?;
    let driven = CircuitModel { model, circuit };
    let mut problem = ShootingBranch::new(&driven, family, options.shooting.solver)?;
    let start = Start {
        state: problem.unknowns(&first.start),
        parameter: family.scaled(range.0),
        increasing: range.1 > range.0,
    };
    let raw = continue_branch(
        &mut problem,
        &start,
        (family.scaled(lo), family.scaled(hi)),
        &options.continuation,
    )?;
    let mut points = Vec::with_capacity(raw.points.len());
    for b in &raw.points {
        let x = problem.state(&b.state);
        let forcing = family.forcing(b.parameter)?;
        let orbit = orbit_from(
            model,
            circuit,
            &forcing,
            [x[0], x[1], x[2]],
            &options.shooting,
        )?;
        points.push(CircuitBranchPoint {
            parameter: family.value(b.parameter),
            forward: b.tangent.last().is_some_and(|t| *t > 0.0),
            orbit,
        });
    }
    let resonance = if parameter == DriveParameter::Frequency {
        resonance((model, circuit), drive, &points, &options.shooting)?
    } else {
        None
    };
    Ok(CircuitBranch {
        parameter,
        resonance,
        points,
        special: raw
            .special
            .iter()
            .map(|s| CircuitSpecial {
                kind: s.kind,
                parameter: family.value(s.point.parameter),
            })
            .collect(),
        end: match raw.end {
            BranchEnd::Bound { parameter } => BranchEnd::Bound {
                parameter: family.value(parameter),
            },
            BranchEnd::Stopped { parameter, message } => BranchEnd::Stopped {
                parameter: family.value(parameter),
                message,
            },
            other => other,
        },
    })
}
