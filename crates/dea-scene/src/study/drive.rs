//! What the studies of a drive share: the study's drive fields written into the scene, the
//! bias and Φac it then has, the steady-state method a study names, the transient solver, and
//! an analysis error as the scene's. Every kind with a drive uses them.

use dea_analysis::harmonic::Harmonics;
use dea_analysis::response::SteadyMethod;
use dea_dynamics::SimulationOptions;

use super::SteadyChoice;
use super::membrane::MembraneMotion;
use crate::SceneError;
use crate::scene::{FilmShape, Scene};

/// The scene with the study's own drive fields written into `[drive]`, so that a sweep of
/// `drive.bias` starts from them.
pub(crate) fn with_drive(
    scene: &Scene,
    fields: [(&str, Option<f64>); 3],
) -> Result<Scene, SceneError> {
    let mut s = scene.clone();
    for (key, v) in fields {
        if let Some(v) = v {
            s.set(&format!("drive.{key}"), v)?;
        }
    }
    s.validate().map_err(|e| match e {
        SceneError::Invalid {
            key,
            value,
            requirement,
        } => SceneError::Invalid {
            key: key.trim_start_matches("drive.").to_string(),
            value,
            requirement,
        },
        other => other,
    })?;
    Ok(s)
}

pub(crate) fn bias(s: &Scene) -> f64 {
    s.drive.and_then(|d| d.bias).unwrap_or(0.0)
}

pub(crate) fn amplitude(s: &Scene, why: &str) -> Result<f64, SceneError> {
    s.drive
        .and_then(|d| d.amplitude)
        .ok_or_else(|| SceneError::missing("amplitude", format!("{why} (or [drive] amplitude)")))
}

pub(crate) fn invalid(e: impl Into<dea_analysis::AnalysisError>) -> SceneError {
    match e.into() {
        dea_analysis::AnalysisError::InvalidParameter(p) => crate::error::keyed(p),
        dea_analysis::AnalysisError::Dynamics(d) => crate::error::dynamics_error(d),
        other => SceneError::Analysis(other),
    }
}

/// A study's steady-state method: its `method` (harmonic balance by default) with its
/// `harmonics` (8 by default, 1 to 256: [`Harmonics`]), or where it names neither the scene's
/// `tolerance`.
pub(crate) fn steady_method(
    method: Option<SteadyChoice>,
    harmonics: Option<usize>,
    tolerance: Option<f64>,
) -> Result<SteadyMethod, SceneError> {
    if let (None, None, Some(t)) = (method, harmonics, tolerance) {
        return Ok(SteadyMethod::Tolerance(t));
    }
    let harmonics = match harmonics {
        None => Harmonics::DEFAULT,
        Some(h) => Harmonics::new(h).map_err(|p| SceneError::invalid(p.name, h, p.requirement))?,
    };
    Ok(match method.unwrap_or(SteadyChoice::HarmonicBalance) {
        SteadyChoice::HarmonicBalance => SteadyMethod::HarmonicBalance(harmonics),
        SteadyChoice::Shooting => SteadyMethod::Shooting,
    })
}

/// The scene of a steady-state study: its drive fields written in, a model that builds, and
/// Φac given (`why` says what needs it).
pub(crate) fn steady_scene(
    scene: &Scene,
    bias: Option<f64>,
    amplitude_: Option<f64>,
    why: &str,
) -> Result<Scene, SceneError> {
    let s = with_drive(
        scene,
        [
            ("bias", bias),
            ("amplitude", amplitude_),
            ("frequency", None),
        ],
    )?;
    match s.shape() {
        FilmShape::Cone => drop(s.model()?),
        FilmShape::Membrane => drop(MembraneMotion::of(&s)?),
    }
    amplitude(&s, why)?;
    Ok(s)
}

/// The transient studies' solver: the scene's, or from `solver.tolerance` t the first run of
/// `simulate_to_tolerance` (rtol t/2, atol t L0/2; a study makes no check run).
pub(crate) fn simulation(scene: &Scene) -> Result<SimulationOptions, SceneError> {
    let mut solver = scene.solver()?;
    if let Some(t) = scene.tolerance()? {
        let l0 = scene.geometry()?.support_length();
        solver.rtol = 0.5 * t;
        solver.atol = 0.5 * t * l0;
    }
    Ok(SimulationOptions {
        solver,
        ..SimulationOptions::default()
    })
}
