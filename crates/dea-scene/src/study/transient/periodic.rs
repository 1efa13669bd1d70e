//! A cone's transient under a sine: its Poincaré section, the orbit by shooting and one
//! sampled cycle of it.

use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::poincare::{PoincareOptions, poincare_section};
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Model, Sampling, SimulationOptions, simulate};

use super::{CYCLE_SAMPLES, Plan, TransientRun};
use crate::answer::Answer;

/// The section, the orbit by shooting and one sampled cycle of it, under a sine.
pub(super) fn periodic_run(
    plan: &Plan,
    model: &Model,
    frequency: f64,
    periods: usize,
    spp: usize,
) -> Answer<TransientRun> {
    let forcing = SineForcing::new(Sine {
        bias: plan.bias,
        amplitude: plan.amplitude,
        frequency,
    })?;
    let section = poincare_section(
        model,
        &forcing,
        &PoincareOptions {
            periods,
            samples_per_period: spp,
            simulation: plan.simulation,
            shooting: ShootingOptions::default(),
        },
    )?;
    let o = &section.orbit;
    let cycle = simulate(
        model,
        &forcing.to_drive(),
        &Sampling::Times(
            (0..=CYCLE_SAMPLES)
                .map(|i| o.period * f64::from(i) / f64::from(CYCLE_SAMPLES))
                .collect(),
        ),
        &SimulationOptions {
            initial: Some(o.start),
            solver: ShootingOptions::default().solver,
            ..SimulationOptions::default()
        },
    )?;
    Ok(TransientRun::Periodic {
        section: Box::new(section),
        cycle,
    })
}

