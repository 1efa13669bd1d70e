//! The engine: every study of a scene, computed by the library's own calls, as typed results.
//!
//! A study runs in two steps. [`prepare`] checks everything that can be checked without
//! computing (ranges, key paths, the tables a kind needs, data files, the size of a map), so a
//! scene that is refused is refused before any work and names the key. [`Plan::run`] then
//! computes; a point with no answer (a design past failure, a frequency without a periodic
//! orbit) is an `Err` in its place and the study completes. A study with no answer at all (a
//! transient that reaches the frame) is a [`RunError::Failed`].
//!
//! Work that is parallel (the cells of a map, the values of a study) runs on rayon's pool;
//! each point is computed alone, so one thread or two give the same numbers.

use serde_json::Value;
use thiserror::Error;

use crate::SceneError;
use crate::charts::{Chart, ChartError};
use crate::scene::Scene;
use crate::study::{Study, Work};
use crate::tables::Table;

pub use crate::answer::{Answer, Map, PointError};
pub use crate::study::identify_damping::identify;
pub use crate::study::optimise::MAX_STARTS;
pub use crate::study::parameter_study::ParameterPoint;
pub use crate::study::transient::TransientRun;
pub use crate::study::{MAX_CELLS, MAX_MAP_CELLS, MAX_SAMPLES, Outcome, ResponseCurve};

/// Why a study gave no result.
#[derive(Debug, Clone, Error)]
pub enum RunError {
    /// The scene or the study is invalid (bad input).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The study has no answer at all.
    #[error("study {study:?}: {error}")]
    Failed {
        /// The study's name.
        study: String,
        /// Why.
        error: PointError,
    },
}

/// The result of one study.
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// The study's name.
    pub name: String,
    /// Its results.
    pub outcome: Outcome,
}

impl StudyResult {
    /// The CSV tables (their columns are listed in [`crate::tables`]), the first named after
    /// the study.
    #[must_use]
    pub fn tables(&self) -> Vec<Table> {
        self.outcome.tables(&self.name)
    }

    /// The SVG charts, in the units a designer reads (mm, kV, Hz). A chart that cannot be
    /// drawn is an error naming it.
    pub fn charts(&self) -> Result<Vec<Chart>, ChartError> {
        self.outcome.charts(&self.name)
    }

    /// The key numbers, for `summary.json` and the report: the resonance, the failure mode
    /// and voltage, the spectrum peak, the orbit and its multipliers, and how many points had
    /// no answer; `kind` names the study kind.
    #[must_use]
    pub fn summary(&self) -> Value {
        self.outcome.summary()
    }
}

/// A study checked and ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    name: String,
    work: Work,
}

impl Plan {
    /// The study's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// How many units of work the study has (points, cells, grid frequencies), for progress.
    #[must_use]
    pub fn size(&self) -> usize {
        self.work.size()
    }

    /// Computes the study; `tick(n)` is called as n more units of work are done (from any
    /// thread).
    pub fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<StudyResult, RunError> {
        let outcome = self.work.run(tick).map_err(|error| RunError::Failed {
            study: self.name.clone(),
            error,
        })?;
        Ok(StudyResult {
            name: self.name.clone(),
            outcome,
        })
    }
}

/// Checks `study` of `scene` and resolves what it needs; every error names the study's key
/// path (`study[2].x.values`).
pub fn prepare(scene: &Scene, study: &Study) -> Result<Plan, SceneError> {
    let index = scene
        .studies
        .iter()
        .position(|s| s.name == study.name)
        .unwrap_or(scene.studies.len());
    let prefix = format!("study[{index}]");
    let mut s = scene.clone();
    for (key, v) in &study.set {
        s.apply(key, v)
            .map_err(|e| e.under(&format!("{prefix}.set.\"{key}\"")))?;
    }
    s.validate()
        .map_err(|e| e.under(&format!("{prefix}.set")))?;
    let work = study.kind.plan(&s).map_err(|e| e.under(&prefix))?;
    Ok(Plan {
        name: study.name.clone(),
        work,
    })
}

/// Prepares and runs every study of the scene (or only `only`), in order.
pub fn run_scene(scene: &Scene, only: Option<&str>) -> Result<Vec<StudyResult>, RunError> {
    let plans = plans(scene, only)?;
    plans.iter().map(|p| p.run(&|_| {})).collect()
}

/// Prepares every study of the scene (or only `only`): all are checked before any runs.
pub fn plans(scene: &Scene, only: Option<&str>) -> Result<Vec<Plan>, SceneError> {
    match only {
        Some(name) => Ok(vec![prepare(scene, scene.study(name)?)?]),
        None => scene.studies.iter().map(|s| prepare(scene, s)).collect(),
    }
}
