//! The command's error, with its exit status, and the mapping of library errors onto it.

use dea_analysis::AnalysisError;
use dea_dynamics::DynamicsError;
use thiserror::Error;

use crate::SceneError;

/// A failure of the command, with its exit status.
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad input: exit status 2.
    #[error("{0}")]
    Input(String),
    /// No answer: exit status 1.
    #[error("{0}")]
    Compute(String),
    /// The scene (or a key of it) is invalid, or lacks what the question needs: exit status 2.
    #[error(transparent)]
    Scene(SceneError),
}

impl CliError {
    /// The exit status.
    #[must_use]
    pub fn status(&self) -> u8 {
        match self {
            CliError::Input(_) | CliError::Scene(_) => 2,
            CliError::Compute(_) => 1,
        }
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::Scene(e)
    }
}

impl From<AnalysisError> for CliError {
    fn from(e: AnalysisError) -> Self {
        match e {
            AnalysisError::InvalidParameter(_)
            | AnalysisError::Dynamics(DynamicsError::DampingNeedsFrequency) => {
                CliError::Input(format!("invalid argument: {e}"))
            }
            other => CliError::Compute(other.to_string()),
        }
    }
}

impl From<DynamicsError> for CliError {
    fn from(e: DynamicsError) -> Self {
        AnalysisError::from(e).into()
    }
}
