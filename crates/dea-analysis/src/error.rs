//! The error type of this crate, and the failure mode it reports (here rather than in
//! `failure`, so that the two modules do not depend on each other).

use dea_dynamics::{DynamicsError, Event};
use dea_geometry::GeometryError;
use dea_material::MaterialError;
use dea_numerics::ParameterError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What can go wrong in an analysis. Errors of the layers below arrive once, as typed values:
/// a material or geometry error met through the force balance is [`AnalysisError::Material`]
/// or [`AnalysisError::Geometry`], not wrapped in a dynamics error.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A parameter or option of an analysis is not finite or out of range; the name is the
    /// argument's or the option's (`frequencies`, `harmonics`, `resonance_tolerance`, ...).
    #[error(transparent)]
    InvalidParameter(#[from] ParameterError),
    /// A material law could not be evaluated (invalid parameter, Gent lock-up, ...).
    #[error(transparent)]
    Material(MaterialError),
    /// The geometry is invalid or a position lies outside the travel.
    #[error(transparent)]
    Geometry(GeometryError),
    /// The force balance, an ODE run or a fit failed.
    #[error(transparent)]
    Dynamics(DynamicsError),
    /// A run that the analysis needs whole stopped at an event (the block at a frame, or the
    /// film at loss of tension or breakdown).
    #[error(
        "the run stopped at t = {} s: {:?} at D = {} m (Φ = {} V)",
        .0.time, .0.kind, .0.position, .0.voltage
    )]
    TransientStopped(Event),
    /// No equilibrium at this voltage before the end of the travel.
    #[error(
        "no equilibrium at {voltage} V: the static path ends at {max_voltage} V (D = {end_position} m)"
    )]
    NoEquilibrium {
        /// The voltage asked for, in V.
        voltage: f64,
        /// The highest voltage on the static path, in V.
        max_voltage: f64,
        /// Where the path ends, in m.
        end_position: f64,
    },
    /// The voltage asked for lies past the failure of the active film on the static path.
    #[error("{voltage} V is past failure: {mode} at {critical_voltage} V")]
    PastFailure {
        /// The voltage asked for, in V.
        voltage: f64,
        /// The mode that comes first.
        mode: FailureMode,
        /// Its critical voltage, in V.
        critical_voltage: f64,
    },
    /// The equilibrium is unstable (non-positive stiffness), so it has no natural frequency.
    #[error("the equilibrium at D = {position} m is unstable (stiffness {stiffness} N/m)")]
    Unstable {
        /// D, in m.
        position: f64,
        /// ∂R/∂D there, in N/m.
        stiffness: f64,
    },
    /// Newton's method for a periodic orbit (shooting or harmonic balance) did not converge.
    #[error(
        "no periodic orbit at {frequency} Hz: Newton's method stopped after {iterations} iterations with residual {residual}"
    )]
    NoPeriodicOrbit {
        /// The drive frequency, in Hz.
        frequency: f64,
        /// Newton iterations taken.
        iterations: usize,
        /// The relative residual at the end (shooting: |P(x) − x| scaled; harmonic balance:
        /// the largest Fourier coefficient of the residual over k0 L0).
        residual: f64,
    },
    /// An iterate of a steady-state method left the positions where the force balance is
    /// defined (past a frame or the Gent lock-up), so no orbit was found from this start.
    #[error("no periodic orbit at {frequency} Hz: an iterate left the admissible travel ({cause})")]
    OrbitLeavesTravel {
        /// The drive frequency, in Hz.
        frequency: f64,
        /// What the force balance reported.
        cause: Box<AnalysisError>,
    },
    /// A transient integrated period by period did not settle.
    #[error("the transient did not settle to a change below {change} within {periods} periods")]
    NotSettled {
        /// Periods integrated.
        periods: usize,
        /// The change asked for between periods.
        change: f64,
    },
    /// A design in a map could not be built or analysed.
    #[error("design ({row}, {column}) of the map: {source}")]
    InvalidDesign {
        /// Its row in the map.
        row: usize,
        /// Its column in the map.
        column: usize,
        /// Why.
        source: Box<AnalysisError>,
    },
}

impl From<DynamicsError> for AnalysisError {
    /// A dynamics error, with the material and geometry errors it carries unwrapped.
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::Material(m) => Self::Material(m),
            DynamicsError::Geometry(g) => Self::Geometry(g),
            DynamicsError::InvalidParameter(p) => Self::InvalidParameter(p),
            other => Self::Dynamics(other),
        }
    }
}

impl From<MaterialError> for AnalysisError {
    fn from(e: MaterialError) -> Self {
        Self::Material(e)
    }
}

impl From<GeometryError> for AnalysisError {
    fn from(e: GeometryError) -> Self {
        Self::Geometry(e)
    }
}

impl AnalysisError {
    /// Whether the error says that the force balance cannot be evaluated at a position
    /// (a material lock-up or a position outside the travel), as opposed to bad input or a
    /// solver failure.
    #[must_use]
    pub fn is_outside_travel(&self) -> bool {
        matches!(self, Self::Material(_) | Self::Geometry(_))
    }
}

/// How an actuator fails first on its static path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureMode {
    /// The hoop stress of the active film reaches zero (Eq. 9): it wrinkles.
    LossOfTension,
    /// The field reaches the breakdown law (Eq. 10).
    ElectricalBreakdown,
    /// Φ(D) has a maximum (a fold): past it no nearby equilibrium exists (snap-through).
    PullIn,
    /// No failure before the end of the travel.
    None,
}

impl FailureMode {
    /// The name used in output files: `loss-of-tension`, `electrical-breakdown`, `pull-in`,
    /// `none`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FailureMode::LossOfTension => "loss-of-tension",
            FailureMode::ElectricalBreakdown => "electrical-breakdown",
            FailureMode::PullIn => "pull-in",
            FailureMode::None => "none",
        }
    }
}

impl std::fmt::Display for FailureMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
