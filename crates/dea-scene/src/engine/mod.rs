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

mod branch;
mod compute;
mod design;
mod drive;
mod dynamics;
mod frequencies;
mod statics;
mod viscous;

use dea_analysis::AnalysisError;
use dea_analysis::failure::Failure;
use dea_analysis::linear::NaturalFrequency;
use dea_analysis::maps::Grid;
use dea_analysis::poincare::PoincareSection;
use dea_analysis::response::{Resonance, ResponsePoint};
use dea_analysis::spectrum::{Sweep, SweptResponse};
use dea_analysis::statics::Equilibrium;
use dea_dynamics::{PolynomialFit, RunStats, Trajectory};
use thiserror::Error;

use crate::SceneError;
use crate::scene::Scene;
use crate::study::{Quantity, Study};

pub use compute::identify;
pub(crate) use design::DesignPlan;
pub use design::MAX_STARTS;
pub(crate) use dynamics::DynamicsPlan;
pub(crate) use statics::StaticsPlan;
pub use viscous::ViscousOutcome;
pub(crate) use viscous::ViscousPlan;

/// The most values an axis or a list of frequencies (or points a dynamic study) may have.
pub const MAX_CELLS: usize = 10_000;

/// The most cells a static map (design or failure) may have: a 1000 × 1000 failure map is
/// about 3 s of work on two cores and some 0.3 GB at its peak (docs/performance.md, "How cost
/// grows"); its chart is drawn from at most 200 × 200 of its cells.
pub const MAX_MAP_CELLS: usize = 1_000_000;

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
        }
    }
}

impl From<dea_dynamics::DynamicsError> for PointError {
    fn from(e: dea_dynamics::DynamicsError) -> Self {
        Self::Analysis(e.into())
    }
}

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

/// What a parameter study found at one value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterPoint {
    /// D0, in m.
    pub reference_position: f64,
    /// D − D0 at the study's voltage, in m, if reported.
    pub displacement: Option<f64>,
    /// The first failure, if reported.
    pub failure: Option<Failure>,
    /// The natural frequency, in Hz, if reported.
    pub natural_frequency: Option<f64>,
}

/// A frequency response, point by point.
#[derive(Debug, Clone)]
pub struct ResponseCurve {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// Each grid frequency (Hz) with its steady state, or why there is none.
    pub points: Vec<(f64, Answer<ResponsePoint>)>,
    /// The resonance of the points with a steady state (refined between grid points where
    /// its neighbours have one), if any point has.
    pub resonance: Option<Resonance>,
    /// The cost.
    pub stats: RunStats,
}

/// A transient: with a sine drive, the Poincaré section, the orbit and one sampled cycle.
#[derive(Debug, Clone)]
pub enum TransientRun {
    /// A sine drive: the section (its transient included) and one period of the orbit.
    Periodic {
        /// The transient, its section and the fixed point.
        section: Box<PoincareSection>,
        /// One period of the orbit, 200 intervals.
        cycle: Trajectory,
    },
    /// A constant drive: the transient.
    Plain(Trajectory),
}

/// Every kind's results.
#[derive(Debug, Clone)]
#[allow(missing_docs)]
pub enum Outcome {
    /// Each voltage (V) with its equilibrium; and the first failure.
    StaticCurve {
        reference_position: f64,
        points: Vec<(f64, Answer<Equilibrium>)>,
        failure: Answer<Failure>,
    },
    /// The equilibrium at `voltage` over two parameters.
    DesignMap { voltage: f64, map: Map<Equilibrium> },
    /// The first failure over two parameters.
    FailureMap(Map<Failure>),
    /// The reported quantities along one parameter.
    ParameterStudy {
        key: String,
        voltage: Option<f64>,
        report: Vec<Quantity>,
        points: Vec<(f64, Answer<ParameterPoint>)>,
    },
    /// A transient from rest at D0.
    Transient {
        reference_position: f64,
        bias: f64,
        amplitude: f64,
        frequency: Option<f64>,
        run: TransientRun,
    },
    /// A frequency response.
    FrequencyResponse(ResponseCurve),
    /// A frequency response at each value of a parameter.
    ResonanceStudy {
        key: String,
        curves: Vec<(f64, Answer<ResponseCurve>)>,
    },
    /// A swept sine and its spectrum.
    SweptSine {
        reference_position: f64,
        sweep: Sweep,
        duration: f64,
        sample_rate: f64,
        result: Box<SweptResponse>,
    },
    /// ζ at each measured point and the fit.
    IdentifyDamping {
        bias: f64,
        amplitude: f64,
        data: Vec<[f64; 2]>,
        damping: Vec<Answer<f64>>,
        fit: Answer<PolynomialFit>,
    },
    /// The natural frequency at each bias (V).
    NaturalFrequency {
        points: Vec<(f64, Answer<NaturalFrequency>)>,
    },
    /// A bifurcation diagram: each Φac (V) with its Poincaré points and Lyapunov exponent.
    Bifurcation {
        reference_position: f64,
        frequency: f64,
        bias: f64,
        slices: Vec<(f64, Answer<dea_analysis::bifurcation::BifurcationSlice>)>,
    },
    /// The safe operating envelope at each frequency (Hz), under a bias Φdc (V), with the
    /// static failure voltage it is bounded by.
    Envelope {
        bias: f64,
        static_failure: f64,
        points: Vec<(f64, Answer<dea_analysis::envelope::EnvelopePoint>)>,
    },
    /// A branch traced by continuation, under Φdc (V) and Φac (V) where they do not vary, at
    /// f (Hz) where it does not vary, with the resonance of a branch in f.
    Branch {
        bias: f64,
        amplitude: f64,
        frequency: f64,
        branch: dea_analysis::traced::TracedBranch,
        resonance: Option<dea_analysis::response::Resonance>,
    },
    /// The keys fitted to the measurements.
    Fit {
        keys: Vec<String>,
        measured: crate::fit::Measured,
        fit: Box<crate::fit::Fit>,
    },
    /// The best design for the objective under the margin.
    Optimise {
        objective: crate::optimise::ObjectiveName,
        margin: f64,
        optimum: crate::optimise::Optimum,
    },
    /// A viscoelastic film's creep, modes, dynamic stiffness or frequency response.
    Viscous(ViscousOutcome),
    /// The front of the objective against the critical voltage, over the keys.
    ParetoFront {
        objective: crate::optimise::ObjectiveName,
        keys: Vec<String>,
        points: Vec<crate::pareto::ParetoPoint>,
    },
}

/// A study checked and ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    name: String,
    work: Work,
}

#[derive(Debug, Clone)]
pub(crate) enum Work {
    Statics(StaticsPlan),
    Dynamics(DynamicsPlan),
    Design(DesignPlan),
    Viscous(ViscousPlan),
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
        match &self.work {
            Work::Statics(p) => p.size(),
            Work::Dynamics(p) => p.size(),
            Work::Design(p) => p.size(),
            Work::Viscous(p) => p.size(),
        }
    }

    /// Computes the study; `tick(n)` is called as n more units of work are done (from any
    /// thread).
    pub fn run(&self, tick: &(dyn Fn(usize) + Sync)) -> Result<StudyResult, RunError> {
        let outcome = match &self.work {
            Work::Statics(p) => p.run(tick),
            Work::Dynamics(p) => p.run(tick),
            Work::Design(p) => p.run(tick),
            Work::Viscous(p) => p.run(tick),
        }
        .map_err(|error| RunError::Failed {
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
    let work = if let Some(p) = statics::plan(&s, &study.kind) {
        p.map(Work::Statics)
    } else if let Some(p) = design::plan(&s, &study.kind) {
        p.map(Work::Design)
    } else if let Some(p) = viscous::plan(&s, &study.kind) {
        p.map(Work::Viscous)
    } else {
        dynamics::plan(&s, &study.kind).map(Work::Dynamics)
    }
    .map_err(|e| e.under(&prefix))?;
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

/// The scene with `key` set to `value`.
pub(crate) fn with_value(scene: &Scene, key: &str, value: f64) -> Answer<Scene> {
    let mut s = scene.clone();
    s.set(key, value)?;
    Ok(s)
}

/// The values of a key path, checked: the key (`key_at` names it in an error) exists, the
/// values (`values_at`) are finite, at most [`MAX_CELLS`].
pub(crate) fn axis(
    scene: &Scene,
    key: &str,
    values: &crate::values::Values,
    key_at: &str,
    values_at: &str,
) -> Result<Vec<f64>, SceneError> {
    scene.check_key(key).map_err(|e| match e {
        SceneError::Invalid {
            value, requirement, ..
        } => SceneError::Invalid {
            key: key_at.to_string(),
            value,
            requirement,
        },
        other => other,
    })?;
    let v = values.resolve(values_at)?;
    if v.len() > MAX_CELLS {
        return Err(SceneError::invalid(
            values_at,
            format!("({} values)", v.len()),
            format!("at most {MAX_CELLS} values"),
        ));
    }
    Ok(v)
}
