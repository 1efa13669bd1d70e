//! The command's error, with its exit status, and the mapping of library errors onto it.

use dea_analysis::AnalysisError;
use dea_dynamics::DynamicsError;
use thiserror::Error;

use crate::SceneError;

/// A failure of the command, with its exit status.
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad input on the command line: exit status 2.
    #[error("{0}")]
    Input(String),
    /// No answer, or the output could not be written: exit status 1.
    #[error("{0}")]
    Compute(String),
    /// The scene (or a key of it) is invalid, or lacks what the question needs: exit status 2.
    #[error(transparent)]
    Scene(SceneError),
    /// An analysis refused its arguments or found no answer, kept as the library's value:
    /// exit status 2 for an argument it refused ([`CliError::is_input`]), 1 otherwise.
    #[error("{}", analysis_message(.0))]
    Analysis(AnalysisError),
}

impl CliError {
    /// The exit status.
    #[must_use]
    pub fn status(&self) -> u8 {
        if self.is_input() { 2 } else { 1 }
    }

    /// Whether the error is the input's (exit status 2) rather than a question without an
    /// answer (1).
    #[must_use]
    pub fn is_input(&self) -> bool {
        match self {
            CliError::Input(_) | CliError::Scene(_) => true,
            CliError::Compute(_) => false,
            CliError::Analysis(e) => refuses_an_argument(e),
        }
    }
}

/// An analysis's refusal of an argument, rather than a question without an answer.
fn refuses_an_argument(e: &AnalysisError) -> bool {
    e.is_invalid_argument()
        || matches!(
            e,
            AnalysisError::Dynamics(DynamicsError::DampingNeedsFrequency)
        )
}

/// The message of an analysis error, with the scene's key paths where the library names a
/// parameter of the damping law only by the law's own name.
fn analysis_message(e: &AnalysisError) -> String {
    let text = match e {
        AnalysisError::Dynamics(DynamicsError::DampingNeedsFrequency) => {
            "the damping law damping.polynomial depends on the drive frequency, but this drive has none (use a sine or sweep drive, or a constant damping.coefficient)".to_string()
        }
        AnalysisError::Dynamics(DynamicsError::Damping(p)) => p.clone().within("damping").to_string(),
        other => other.to_string(),
    };
    if refuses_an_argument(e) {
        format!("invalid argument: {text}")
    } else {
        text
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::Scene(e)
    }
}

impl From<AnalysisError> for CliError {
    fn from(e: AnalysisError) -> Self {
        CliError::Analysis(e)
    }
}

impl From<DynamicsError> for CliError {
    fn from(e: DynamicsError) -> Self {
        AnalysisError::from(e).into()
    }
}
