//! The error type of this crate.

use dea_geometry::GeometryError;
use dea_material::MaterialError;
use dea_numerics::ParameterError;
use thiserror::Error;

/// What can go wrong in the force balance, the ODE or the damping fit.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A material law could not be evaluated (invalid parameter, lock-up, ...).
    #[error(transparent)]
    Material(#[from] MaterialError),
    /// The geometry is invalid or a position lies outside the travel.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A parameter of this crate's own types is not finite or out of range (`mass`,
    /// `frequency`, `rtol`, ...).
    #[error(transparent)]
    InvalidParameter(#[from] ParameterError),
    /// A parameter of the damping law ([`crate::Damping`]): its `coefficient` or its
    /// `polynomial`, named as the law names them (an upper layer adds where the law sits,
    /// [`ParameterError::within`]).
    #[error("the damping law: {0}")]
    Damping(ParameterError),
    /// The block's mass (`mass`), not finite and positive.
    #[error("the block: {0}")]
    Mass(ParameterError),
    /// A circuit's value out of range.
    #[error("the circuit: {0}")]
    Circuit(ParameterError),
    /// A circuit's run by a method that cannot locate its current limit's switching.
    #[error(
        "a run with a circuit is integrated by dop853, bdf or auto (which locate the current \
         limit's switching as an event), not by {method}"
    )]
    CircuitMethod {
        /// The method asked for.
        method: &'static str,
    },
    /// A current limit that switched without end.
    #[error(
        "the circuit's current limit switched more than {switches} times by t = {time} s (it \
         chatters: the source's current hovers at its limit)"
    )]
    CircuitChatter {
        /// The switches made.
        switches: usize,
        /// When the run gave up, in s.
        time: f64,
    },
    /// A viscoelastic film with no Maxwell branch, or more than [`crate::viscous::MAX_BRANCHES`].
    #[error("a viscoelastic film has from 1 to {max} Maxwell branches, not {count}")]
    BranchCount {
        /// The branches given.
        count: usize,
        /// The most a film may have.
        max: usize,
    },
    /// A damping law that depends on the drive frequency, used with a drive that has none
    /// (a constant or custom drive).
    #[error(
        "the damping law is a polynomial in the drive frequency, but this drive has none (use a sine or sweep drive, or a constant damping coefficient)"
    )]
    DampingNeedsFrequency,
    /// A film is at or past the Gent lock-up already flat, at its pre-stretch: no position of
    /// the block is admissible.
    #[error(
        "the {film} film locks up at its pre-stretch {prestretch}: invariant {invariant} reaches J_lim = {limit}"
    )]
    PrestretchLocked {
        /// `active` or `passive`.
        film: &'static str,
        /// Its pre-stretch.
        prestretch: f64,
        /// The invariant I of the flat film.
        invariant: f64,
        /// J_lim.
        limit: f64,
    },
    /// Both films lock up (Gent limit) before the block can reach a position where neither does,
    /// so the actuator has no admissible position at all.
    #[error(
        "no admissible block position: the passive film locks up below D = {lower} m and the active film above D = {upper} m"
    )]
    NoAdmissiblePosition {
        /// The lowest position at which the passive film is below lock-up, in m.
        lower: f64,
        /// The highest position at which the active film is below lock-up, in m.
        upper: f64,
    },
    /// The static inverse Φ(D) was asked for below the reference position, where holding the
    /// block would need a negative Φ² (voltage only ever pushes D up).
    #[error(
        "no voltage holds the block at D = {position} m, below the reference position D0 = {reference} m"
    )]
    BelowReference {
        /// The requested position D, in m.
        position: f64,
        /// The reference position D0, in m.
        reference: f64,
    },
    /// Above the reference position the films push the block back down without voltage, so no
    /// voltage can hold it there (a restoring force that is not monotone in D).
    #[error(
        "no voltage holds the block at D = {position} m: the films' own force there is {mechanical} N"
    )]
    NoStaticVoltage {
        /// The requested position D, in m.
        position: f64,
        /// r0(D), the restoring force without voltage, in N.
        mechanical: f64,
    },
    /// The ODE solver failed (step-size collapse, Newton failure, step cap, ...).
    #[error("ODE solver {solver} failed at t = {time} s: {message}")]
    Solver {
        /// Which method.
        solver: &'static str,
        /// The time reached, in s.
        time: f64,
        /// What diffsol reported.
        message: String,
    },
    /// A membrane film could not be solved, or its surrogate not built or asked outside its
    /// domain.
    #[error(transparent)]
    Membrane(Box<crate::membrane::MembraneError>),
    /// A least-squares problem has too few points or is singular.
    #[error("ill-posed fit: {reason}")]
    IllPosedFit {
        /// What is wrong.
        reason: String,
    },
}

impl From<crate::membrane::MembraneError> for DynamicsError {
    /// A membrane error, its parameter errors unwrapped.
    fn from(e: crate::membrane::MembraneError) -> Self {
        match e {
            crate::membrane::MembraneError::Invalid(p) => Self::InvalidParameter(p),
            other => Self::Membrane(Box::new(other)),
        }
    }
}
