//! A membrane scene's transient: the run alone on the membrane's films, its force from their
//! surrogate.

use dea_dynamics::{Films, simulate_films};

use super::{Plan, SurrogateUsed, TransientRun};
use crate::answer::Answer;
use crate::study::membrane::MembraneMotion;

/// The membrane's run alone, under the plan's drive, sampled as its timing asks.
pub(super) fn membrane_run(
    plan: &Plan,
    motion: &MembraneMotion,
) -> Answer<(TransientRun, SurrogateUsed, f64)> {
    let (model, used) = motion.model(plan.bias.abs() + plan.amplitude.abs())?;
    let d0 = model.films().reference_position();
    let (drive, sampling) = plan.drive_and_sampling()?;
    let t = simulate_films(&model, &drive, &sampling, &plan.simulation)
        .map_err(dea_analysis::AnalysisError::from)?;
    if let Some(ev) = t.event {
        return Err(dea_analysis::AnalysisError::TransientStopped(ev).into());
    }
    Ok((TransientRun::Plain(t), used, d0))
}

