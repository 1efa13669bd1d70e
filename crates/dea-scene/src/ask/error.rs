//! Why a question has no answer: an argument refused by its name, or the library's error kept
//! as its value.

use std::path::PathBuf;

use dea_analysis::AnalysisError;
use dea_dynamics::{DynamicsError, Event};
use thiserror::Error;

use crate::SceneError;
use crate::engine::RunError;
use crate::fit::FitError;
use crate::optimise::OptimiseError;
use crate::report::ReportError;

/// Why a question of [`crate::ask`] has no answer.
#[derive(Debug, Error)]
pub enum AskError {
    /// An argument's value the question cannot take.
    #[error("invalid {name} {value}: {expected}")]
    InvalidArgument {
        /// The argument, as the question names it (`sample_rate`).
        name: String,
        /// The value given.
        value: String,
        /// What it must be.
        expected: String,
    },
    /// Arguments that exclude each other.
    #[error("invalid {name} beside {}: give one or the other", .others.join("/"))]
    Conflict {
        /// The argument refused.
        name: &'static str,
        /// The arguments it excludes.
        others: &'static [&'static str],
    },
    /// An argument the question needs, which neither its caller nor the scene gives.
    #[error("missing {name}: {why}")]
    MissingArgument {
        /// The argument.
        name: String,
        /// Why it is needed, or where else it may come from.
        why: String,
    },
    /// A value the question needs, which its caller must give.
    #[error("{why}: give {name}")]
    NeedsArgument {
        /// The argument.
        name: String,
        /// What needs it.
        why: String,
    },
    /// An objective's operating point lacks an argument.
    #[error("the objective {objective} needs {name}")]
    ObjectiveNeeds {
        /// The objective.
        objective: &'static str,
        /// The argument.
        name: String,
    },
    /// The answer could not be encoded as JSON.
    #[error("cannot encode the result: {0}")]
    Encode(#[from] serde_json::Error),
    /// A run stopped at an event where the question needs the whole run.
    #[error(
        "the run stopped at t = {} s: {:?} at D = {} m, Phi = {} V",
        .0.time, .0.kind, .0.position, .0.voltage
    )]
    RunStopped(Event),
    /// A fit without an answer (its refusals of input are [`AskError::Scene`]).
    #[error(transparent)]
    Fit(FitError),
    /// An optimisation without an answer (its refusals of input are [`AskError::Scene`]).
    #[error(transparent)]
    Optimise(OptimiseError),
    /// A study of a run failed, and nothing was written.
    #[error("{0}; nothing was written (--keep-going writes the studies that finish)")]
    StudyFailed(RunError),
    /// With `keep_going`, a study failed and the others were written.
    #[error("study {study:?} failed: {error}; the other studies are in {}", .out.display())]
    StudiesFailed {
        /// The first study that failed.
        study: String,
        /// Its error, as the run's summary records it.
        error: String,
        /// Where the others are.
        out: PathBuf,
    },
    /// The files of a run could not be made.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The run's directory could not be written.
    #[error("cannot write the run to {}: {source}", .out.display())]
    WriteRun {
        /// The directory.
        out: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The scene (or a key of it) is invalid, or lacks what the question needs.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An analysis refused its arguments or found no answer.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

impl AskError {
    /// The argument `name`'s `value`, refused: it must be `expected`.
    pub fn invalid(
        name: impl Into<String>,
        value: impl ToString,
        expected: impl Into<String>,
    ) -> Self {
        AskError::InvalidArgument {
            name: name.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}

impl From<DynamicsError> for AskError {
    fn from(e: DynamicsError) -> Self {
        AnalysisError::from(e).into()
    }
}
