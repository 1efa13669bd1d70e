//! The error type of this crate, and the failure mode it reports (here rather than in
//! `failure`, so that the two modules do not depend on each other).

use dea_dynamics::membrane::MembraneError;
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
    /// A membrane film has no equilibrium of the kind asked for (slack, locked, not converged).
    #[error(transparent)]
    Membrane(MembraneError),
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
    /// The corrector of a continuation did not converge (or its bordered system is
    /// singular) near the parameter p, in the problem's scaled units.
    #[error(
        "the continuation's corrector did not converge near p = {parameter}: {iterations} iterations, residual {residual}"
    )]
    NoBranchPoint {
        /// The (scaled) parameter of the attempt.
        parameter: f64,
        /// Newton iterations taken.
        iterations: usize,
        /// The largest |G| at the end (infinite: the system is singular or diverged).
        residual: f64,
    },
    /// The eigenvalue iteration on Hill's matrix did not converge.
    #[error("the eigenvalues of Hill's matrix ({size} × {size}) did not converge")]
    HillEigenvalues {
        /// The matrix's size, 2(2H + 1).
        size: usize,
    },
    /// The eigenvalue iteration on a viscous actuator's Jacobian did not converge.
    #[error("the eigenvalues of the viscous Jacobian ({size} × {size}) did not converge")]
    ViscousEigenvalues {
        /// The matrix's size, 2 + 4 a branch.
        size: usize,
    },
    /// With its branches frozen the film has no equilibrium under this voltage above D0.
    #[error("no instantaneous equilibrium (branches frozen) under {voltage} V above D0")]
    NoInstantaneousEquilibrium {
        /// The voltage, in V.
        voltage: f64,
    },
    /// Repeated runs at tighter tolerances did not bring the error estimate below the target.
    #[error(
        "the tolerance {tolerance} m was not met in {runs} runs: the last error estimate is {estimate} m"
    )]
    ToleranceNotMet {
        /// The target, in m.
        tolerance: f64,
        /// The last estimate, in m.
        estimate: f64,
        /// Runs made.
        runs: usize,
    },
    /// A steady state did not meet its relative tolerance by any method.
    #[error(
        "at {frequency} Hz the relative tolerance {tolerance} was not met by harmonic balance or shooting: {reason}"
    )]
    SteadyToleranceNotMet {
        /// The drive frequency, in Hz.
        frequency: f64,
        /// The relative target.
        tolerance: f64,
        /// Why: the last estimate, or the setting that would be needed.
        reason: String,
    },
    /// No grid frequency of a frequency response has a steady state inside the limits.
    #[error("no steady state at any of the {} frequencies (the first: {})", failures.len(),
        failures.first().map_or("", |p| p.failure.reason.as_str()))]
    NoSteadyState {
        /// Each grid frequency and why it has none.
        failures: Vec<FailedPoint>,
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

impl From<MembraneError> for AnalysisError {
    /// A membrane error, its parameter errors unwrapped.
    fn from(e: MembraneError) -> Self {
        match e {
            MembraneError::Invalid(p) => Self::InvalidParameter(p),
            other => Self::Membrane(other),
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
    /// Whether the error refuses an argument: an invalid parameter of an analysis, or of the
    /// model it was given (the block's mass, the damping law, the count of Maxwell branches).
    #[must_use]
    pub fn is_invalid_argument(&self) -> bool {
        matches!(
            self,
            Self::InvalidParameter(_)
                | Self::Dynamics(
                    DynamicsError::Damping(_)
                        | DynamicsError::Mass(_)
                        | DynamicsError::BranchCount { .. }
                )
        )
    }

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

/// The kind of a failed steady state, named as output files name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    /// The cycle crosses the active film's loss of tension (Eq. 9).
    LossOfTension,
    /// The cycle crosses the active film's breakdown (Eq. 10).
    ElectricalBreakdown,
    /// The block reaches the active film's frame plane, D = 0.
    LowerFrame,
    /// The block reaches the passive film's frame plane, D = L0.
    UpperFrame,
    /// No periodic orbit was found.
    NoOrbit,
    /// An orbit was found but not to the requested tolerance.
    ToleranceNotMet,
}

impl FailureKind {
    /// `loss-of-tension`, `electrical-breakdown`, `lower-frame`, `upper-frame`, `no-orbit` or `tolerance-not-met`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::LossOfTension => "loss-of-tension",
            Self::ElectricalBreakdown => "electrical-breakdown",
            Self::LowerFrame => "lower-frame",
            Self::UpperFrame => "upper-frame",
            Self::NoOrbit => "no-orbit",
            Self::ToleranceNotMet => "tolerance-not-met",
        }
    }
}

/// Why one drive frequency has no steady state, with what is known of where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteadyFailure {
    /// What ended it.
    pub kind: FailureKind,
    /// When: the time in the cycle of the smallest margin (an orbit that crosses a film
    /// limit), or of the event in the run that stopped, in s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// D there, in m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Φ there, in V.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub voltage: Option<f64>,
    /// The orbit's amplitude, in m, where an orbit was found (one that crosses a film limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Newton iterations actually done, where shooting stalled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// The residual reached, where shooting stalled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual: Option<f64>,
    /// The whole story, on one line.
    pub reason: String,
}

/// A grid frequency without a steady state inside the limits, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedPoint {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// Why.
    pub failure: SteadyFailure,
}
