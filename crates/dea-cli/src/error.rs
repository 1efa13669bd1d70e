//! The command's error, with its exit status, and the mapping of library errors onto it.

use std::path::PathBuf;

use dea_analysis::AnalysisError;
use dea_dynamics::DynamicsError;
use dea_scene::ask::AskError;
use thiserror::Error;

use crate::SceneError;

/// A failure of the command, with its exit status.
#[derive(Debug, Error)]
pub enum CliError {
    /// A flag's value the command cannot take: exit status 2.
    #[error("invalid --{flag} {value}: {expected}")]
    InvalidFlag {
        /// The flag, without its dashes.
        flag: String,
        /// The value given, as given.
        value: String,
        /// What it must be ("must be finite").
        expected: String,
    },
    /// A range flag's value that the scene's range rule refuses: exit status 2.
    #[error("{}", .0.detail())]
    InvalidRange(SceneError),
    /// Two flags that exclude each other: exit status 2.
    #[error("invalid --{flag} beside {other}: give one or the other")]
    Conflict {
        /// The flag refused.
        flag: String,
        /// The flags it excludes, as the user types them.
        other: String,
    },
    /// A flag the question needs, which neither the command line nor the scene gives: exit
    /// status 2.
    #[error("missing --{flag}: {why}")]
    MissingFlag {
        /// The flag, without its dashes.
        flag: String,
        /// Why it is needed, or where else it may come from.
        why: String,
    },
    /// A value the question needs, which the command line must give: exit status 2.
    #[error("{why}: give --{flag}")]
    NeedsFlag {
        /// The flag, without its dashes.
        flag: String,
        /// What needs it.
        why: String,
    },
    /// An objective's operating point lacks a flag: exit status 2.
    #[error("the objective {objective} needs --{flag}")]
    ObjectiveNeeds {
        /// The objective, as `--objective` names it.
        objective: &'static str,
        /// The flag, without its dashes.
        flag: String,
    },
    /// `--csv` for a subcommand that has no table: exit status 2.
    #[error("this subcommand has no CSV form")]
    NoCsv,
    /// `--output` could not be written: exit status 2.
    #[error("cannot write {}: {source}", .path.display())]
    Write {
        /// The path given.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Standard output could not be written: exit status 1.
    #[error("cannot write to stdout: {0}")]
    Stdout(std::io::Error),
    /// The result could not be encoded as JSON: exit status 1.
    #[error("cannot encode the result: {0}")]
    Encode(#[from] serde_json::Error),
    /// A question of the front door without an answer, kept as its value: a run stopped at
    /// an event, a fit or an optimisation without an answer, a study that failed, a run's
    /// files that could not be made or written. Exit status 1, except a run directory that
    /// is refused (it exists and is not empty, or is not a directory): 2.
    #[error(transparent)]
    Ask(AskError),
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
            CliError::InvalidFlag { .. }
            | CliError::InvalidRange(_)
            | CliError::Conflict { .. }
            | CliError::MissingFlag { .. }
            | CliError::NeedsFlag { .. }
            | CliError::ObjectiveNeeds { .. }
            | CliError::NoCsv
            | CliError::Write { .. }
            | CliError::Scene(_) => true,
            CliError::Stdout(_) | CliError::Encode(_) => false,
            CliError::Ask(AskError::WriteRun { source, .. }) => matches!(
                source.kind(),
                std::io::ErrorKind::AlreadyExists | std::io::ErrorKind::InvalidInput
            ),
            CliError::Ask(_) => false,
            CliError::Analysis(e) => refuses_an_argument(e),
        }
    }

    /// `flag`'s `value`, refused: it must be `expected`.
    pub(crate) fn invalid(
        flag: impl Into<String>,
        value: impl ToString,
        expected: impl Into<String>,
    ) -> Self {
        CliError::InvalidFlag {
            flag: flag.into(),
            value: value.to_string(),
            expected: expected.into(),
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

/// A front-door argument's name as its flag, without the dashes (`sample_rate`: `sample-rate`).
fn flag(name: &str) -> String {
    name.replace('_', "-")
}

/// The front door's errors, its arguments named as the command's flags.
impl From<AskError> for CliError {
    fn from(e: AskError) -> Self {
        match e {
            AskError::InvalidArgument {
                name,
                value,
                expected,
            } => CliError::InvalidFlag {
                flag: flag(&name),
                value,
                expected,
            },
            AskError::Conflict { name, others } => CliError::Conflict {
                flag: flag(name),
                other: others
                    .iter()
                    .map(|o| format!("--{}", flag(o)))
                    .collect::<Vec<_>>()
                    .join("/"),
            },
            AskError::MissingArgument { name, why } => CliError::MissingFlag {
                flag: flag(&name),
                why,
            },
            AskError::NeedsArgument { name, why } => CliError::NeedsFlag {
                flag: flag(&name),
                why,
            },
            AskError::ObjectiveNeeds { objective, name } => CliError::ObjectiveNeeds {
                objective,
                flag: flag(&name),
            },
            AskError::Scene(e) => CliError::Scene(e),
            AskError::Analysis(e) => CliError::Analysis(e),
            other => CliError::Ask(other),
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
        CliError::Analysis(e)
    }
}

impl From<DynamicsError> for CliError {
    fn from(e: DynamicsError) -> Self {
        AnalysisError::from(e).into()
    }
}
