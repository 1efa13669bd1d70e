//! Why a drive frequency has no usable steady state: the cycle crosses the film's loss of
//! tension or breakdown (where, at which D and Φ), the block reaches a frame, or no periodic
//! orbit was found (with the iterations and residual actually reached). A frequency response
//! reports these point by point instead of aborting.

//! The types live beside the error type ([`crate::AnalysisError::NoSteadyState`] carries
//! them); this module says how an orbit or an error becomes one.

use dea_dynamics::{DynamicsError, EventKind};
use dea_geometry::GeometryError;

use crate::error::{AnalysisError, FailureMode};
pub use crate::error::{FailedPoint, FailureKind, SteadyFailure};
use crate::margins::OrbitMargins;

impl SteadyFailure {
    fn of(kind: FailureKind, reason: String) -> Self {
        Self {
            kind,
            time: None,
            position: None,
            voltage: None,
            amplitude: None,
            iterations: None,
            residual: None,
            reason,
        }
    }

    /// No orbit, for `reason`.
    #[must_use]
    pub fn no_orbit(reason: String) -> Self {
        Self::of(FailureKind::NoOrbit, reason)
    }

    /// The failure of an orbit of `amplitude` (m) whose cycle reaches a frame or crosses a film
    /// limit, or `None` if it stays inside every limit.
    #[must_use]
    pub fn crossing(margins: &OrbitMargins, amplitude: f64) -> Option<Self> {
        let frame = [
            (margins.lower_frame, FailureKind::LowerFrame, "lower frame"),
            (margins.upper_frame, FailureKind::UpperFrame, "upper frame"),
        ]
        .into_iter()
        .find(|(m, ..)| m.value <= 0.0);
        let (kind, m, what) = match frame {
            Some(f) => (f.1, f.0, f.2),
            None => {
                let (breakdown, m) = margins.crossed_film_limit()?;
                if breakdown {
                    (
                        FailureKind::ElectricalBreakdown,
                        m,
                        "active film's breakdown",
                    )
                } else {
                    (
                        FailureKind::LossOfTension,
                        m,
                        "active film's loss of tension",
                    )
                }
            }
        };
        Some(Self {
            time: Some(m.time),
            position: Some(m.position),
            voltage: Some(m.voltage),
            amplitude: Some(amplitude),
            ..Self::of(
                kind,
                format!(
                    "the cycle crosses the {what} at t = {} s of the period, D = {} m, Phi = {} V (margin {})",
                    m.time, m.position, m.voltage, m.value
                ),
            )
        })
    }

    /// The failure that an analysis error at one frequency stands for, or `None` for an error
    /// that is not about the steady state (an invalid argument), which the caller returns.
    #[must_use]
    pub fn from_error(e: &AnalysisError) -> Option<Self> {
        let reason = e.to_string();
        Some(match e {
            e if e.is_invalid_argument() => return None,
            AnalysisError::TransientStopped(ev) => {
                let kind = match ev.kind {
                    EventKind::LowerFrame => FailureKind::LowerFrame,
                    EventKind::UpperFrame => FailureKind::UpperFrame,
                    EventKind::LossOfTension => FailureKind::LossOfTension,
                    EventKind::ElectricalBreakdown => FailureKind::ElectricalBreakdown,
                };
                Self {
                    time: Some(ev.time),
                    position: Some(ev.position),
                    voltage: Some(ev.voltage),
                    ..Self::of(kind, reason)
                }
            }
            AnalysisError::OrbitLeavesTravel { cause, .. } => match cause.as_ref() {
                AnalysisError::Geometry(GeometryError::PositionOutOfRange { position, .. })
                | AnalysisError::Dynamics(DynamicsError::Geometry(
                    GeometryError::PositionOutOfRange { position, .. },
                )) => Self {
                    position: Some(*position),
                    ..Self::of(
                        if *position <= 0.0 {
                            FailureKind::LowerFrame
                        } else {
                            FailureKind::UpperFrame
                        },
                        reason,
                    )
                },
                _ => Self::of(FailureKind::NoOrbit, reason),
            },
            AnalysisError::NoPeriodicOrbit {
                iterations,
                residual,
                ..
            } => Self {
                iterations: Some(*iterations),
                residual: Some(*residual),
                ..Self::of(FailureKind::NoOrbit, reason)
            },
            AnalysisError::SteadyToleranceNotMet { .. } => {
                Self::of(FailureKind::ToleranceNotMet, reason)
            }
            AnalysisError::PastFailure {
                mode,
                critical_voltage,
                ..
            } => Self {
                voltage: Some(*critical_voltage),
                ..Self::of(
                    match mode {
                        FailureMode::LossOfTension => FailureKind::LossOfTension,
                        FailureMode::ElectricalBreakdown => FailureKind::ElectricalBreakdown,
                        FailureMode::PullIn | FailureMode::None => FailureKind::NoOrbit,
                    },
                    reason,
                )
            },
            _ => Self::of(FailureKind::NoOrbit, reason),
        })
    }
}
