//! What every study kind does, in one trait: its keys (the implementing type) are checked
//! against the scene and planned before any work, the plan is run, and the outcome is told as
//! tables, charts and summary fields.

use serde_json::Value;

use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts};
use crate::scene::{FilmShape, Scene};
use crate::tables::Table;

/// Called with n as n more units of work are done (from any thread), for progress.
pub(crate) type Tick<'a> = &'a (dyn Fn(usize) + Sync);

/// One study kind. The implementing type is the kind's keys, as read from its `[[study]]`
/// table.
pub(crate) trait Kind {
    /// The study checked and resolved: what the run needs and nothing it does not.
    type Plan: std::fmt::Debug + Clone + Send + Sync;
    /// What the study finds.
    type Outcome;

    /// The film shapes (`actuator.shape`) the kind answers for: the paper's cone unless it
    /// says more. A scene of another shape is refused where the study is planned, naming
    /// `actuator.shape`.
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone];

    /// Checks the keys against `scene` (the study's `set` applied) and resolves them. Every
    /// check that needs no computing is made here, so that a scene that is refused is refused
    /// before any work; an error names the key as the study writes it (the engine adds the
    /// study's place).
    fn plan(&self, scene: &Scene) -> Result<Self::Plan, SceneError>;

    /// How many units of work the plan has (points, cells, grid frequencies).
    fn size(plan: &Self::Plan) -> usize;

    /// Computes the study. A point without an answer is an `Err` in its place; an `Err` here
    /// means the study has no answer at all.
    fn run(plan: &Self::Plan, tick: Tick<'_>) -> Answer<Self::Outcome>;

    /// The CSV tables, the first named `name` (the study's name).
    fn tables(outcome: &Self::Outcome, name: &str) -> Vec<Table>;

    /// The SVG charts, added to `charts` (which names them after the study).
    fn charts(outcome: &Self::Outcome, charts: &mut Charts<'_>) -> Result<(), ChartError>;

    /// The key numbers for `summary.json` (the registry adds the `kind`).
    fn summary(outcome: &Self::Outcome) -> Value;
}
