//! A membrane scene's transient: the run alone on the membrane's films, its force from their
//! surrogate.

use dea_analysis::forcing::{Sine, SineForcing};
use dea_dynamics::{Drive, Films, Sampling, simulate_films};

use super::{Plan, SurrogateUsed, Timing, TransientRun};
use crate::answer::Answer;
use crate::study::membrane::MembraneMotion;

/// The membrane's run alone, under the plan's drive, sampled as its timing asks.
pub(super) fn membrane_run(
    plan: &Plan,
    motion: &MembraneMotion,
) -> Answer<(TransientRun, SurrogateUsed, f64)> {
    let (model, used) = motion.model(plan.bias.abs() + plan.amplitude.abs())?;
    let d0 = model.films().reference_position();
    let (drive, sampling) = match plan.timing {
        Timing::Periodic {
            frequency,
            periods,
            samples_per_period,
        } => {
            let forcing = SineForcing::new(Sine {
                bias: plan.bias,
                amplitude: plan.amplitude,
                frequency,
            })?;
            #[allow(clippy::cast_precision_loss)]
            let n = (periods * samples_per_period) as f64;
            let period = forcing.period();
            (
                forcing.to_drive(),
                Sampling::Rate {
                    rate: samples_per_period as f64 / period,
                    duration: period * n / samples_per_period as f64,
                },
            )
        }
        Timing::Plain {
            duration,
            sample_rate,
        } => (
            Drive::Constant { voltage: plan.bias },
            Sampling::Rate {
                rate: sample_rate,
                duration,
            },
        ),
    };
    let t = simulate_films(&model, &drive, &sampling, &plan.simulation)
        .map_err(dea_analysis::AnalysisError::from)?;
    if let Some(ev) = t.event {
        return Err(dea_analysis::AnalysisError::TransientStopped(ev).into());
    }
    Ok((TransientRun::Plain(t), used, d0))
}

