//! Why a fit has no answer, and why the model has none at the data.

use thiserror::Error;

use super::MAX_CONDITION;
use crate::SceneError;

/// Why a fit has no answer.
#[derive(Debug, Error)]
pub enum FitError {
    /// A key, a value or the data is wrong (exit 2).
    #[error(transparent)]
    Input(#[from] SceneError),
    /// The data cannot tell these parameters apart (exit 1).
    #[error(
        "the data cannot tell {keys:?} apart (condition number {condition:.3e}, above {MAX_CONDITION:e}): fit fewer of them, or give data that separates them"
    )]
    NotIdentifiable {
        /// The keys of the near-null direction.
        keys: Vec<String>,
        /// The condition number.
        condition: f64,
    },
    /// The model has no answer at the scene's values, near them, or at the optimum (exit 1).
    #[error("the model has no answer {at}: {cause}")]
    NoAnswer {
        /// Where: "at the scene's values", "near the scene's values", "at the optimum".
        at: &'static str,
        /// Why.
        cause: NoAnswer,
    },
    /// The minimiser did not converge (exit 1).
    #[error(
        "the fit did not converge ({termination:?} after {evaluations} evaluations): the model may have no answer on the way from the scene's values; start nearer"
    )]
    NotConverged {
        /// How Levenberg–Marquardt ended.
        termination: levenberg_marquardt::TerminationReason,
        /// Model evaluations taken.
        evaluations: usize,
    },
    /// The normal matrix JᵀJ is singular at the optimum (exit 1).
    #[error("the normal matrix is singular at the optimum")]
    Singular,
}

/// Why the model has no values at the data.
#[derive(Debug, Error)]
pub enum NoAnswer {
    /// The scene with the trial values is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An analysis found no answer.
    #[error(transparent)]
    Analysis(#[from] dea_analysis::AnalysisError),
    /// A run failed.
    #[error(transparent)]
    Dynamics(#[from] dea_dynamics::DynamicsError),
    /// No steady state at a measured frequency.
    #[error("no steady state at {frequency} Hz: {reason}")]
    NoSteadyState {
        /// The frequency, in Hz.
        frequency: f64,
        /// Why (the response point's failure).
        reason: String,
    },
    /// The run of a measured transient stopped at an event.
    #[error("the run stops at t = {} s: {:?}", .0.time, .0.kind)]
    RunStopped(dea_dynamics::Event),
    /// The Jacobian of the residuals could not be formed (a neighbouring value has no answer).
    #[error("a neighbouring value has no answer")]
    Neighbour,
}
