//! A study's answers point by point: an [`Answer`] is a result or the [`PointError`] that says
//! why that point has none, and a [`Map`] holds them over two key paths. Every study kind
//! reports in these terms, so that a point without an answer keeps its place in a table.

use dea_analysis::AnalysisError;
use dea_analysis::maps::Grid;
use thiserror::Error;

use crate::SceneError;

/// An answer at one point, or why there is none.
pub type Answer<T> = Result<T, PointError>;

/// Why one point of a study has no answer.
#[derive(Debug, Clone, Error)]
pub enum PointError {
    /// The design at that point is invalid (a frame smaller than the block, say).
    #[error("invalid design: {0}")]
    Design(#[from] SceneError),
    /// The analysis has no answer there.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// The membrane films have no answer there (a slack film, no equilibrium in the travel,
    /// Newton's method did not converge).
    #[error(transparent)]
    Membrane(#[from] dea_dynamics::membrane::MembraneError),
    /// A drive frequency has no steady state inside the limits (the cycle crosses the film's
    /// failure, the block reaches a frame, no orbit).
    #[error("{}", .0.reason)]
    NoSteadyState(Box<dea_analysis::response::SteadyFailure>),
    /// A designer's study has no answer: the data cannot tell the parameters apart
    /// (`not-identifiable`), the fit does not converge (`no-fit`), no design meets the margin
    /// (`infeasible`).
    #[error("{reason}")]
    Unanswered {
        /// The short label.
        label: &'static str,
        /// Why, in a sentence.
        reason: String,
    },
}

impl PointError {
    /// A short label for a table cell: `invalid-design`, or the analysis's failure.
    #[must_use]
    pub fn label(&self) -> &'static str {
        match self {
            Self::Design(_) => "invalid-design",
            Self::NoSteadyState(f) => f.kind.name(),
            Self::Unanswered { label, .. } => label,
            Self::Analysis(AnalysisError::PastFailure { .. }) => "past-failure",
            Self::Analysis(AnalysisError::NoEquilibrium { .. }) => "no-equilibrium",
            Self::Analysis(AnalysisError::NoPeriodicOrbit { .. }) => "no-periodic-orbit",
            Self::Analysis(AnalysisError::OrbitLeavesTravel { .. }) => "orbit-leaves-travel",
            Self::Analysis(AnalysisError::TransientStopped(_)) => "transient-stopped",
            Self::Analysis(_) => "no-answer",
            Self::Membrane(dea_dynamics::membrane::MembraneError::NoTautMembrane { .. }) => {
                "no-taut-membrane"
            }
            Self::Membrane(dea_dynamics::membrane::MembraneError::NoEquilibrium { .. }) => {
                "no-equilibrium"
            }
            Self::Membrane(_) => "no-answer",
        }
    }
}

impl From<dea_dynamics::DynamicsError> for PointError {
    fn from(e: dea_dynamics::DynamicsError) -> Self {
        Self::Analysis(e.into())
    }
}

/// A map over two key paths.
#[derive(Debug, Clone)]
pub struct Map<T> {
    /// The key path of the rows.
    pub x_key: String,
    /// The key path of the columns.
    pub y_key: String,
    /// The results, rows × columns.
    pub grid: Grid<Answer<T>>,
}
