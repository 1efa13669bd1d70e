//! Phase portraits and stroboscopic Poincaré sections (Fig. 6b–c).
//!
//! A transient from rest at D0 is integrated under a sine forcing; its states at t = kT, with
//! T the forcing period (1/f, or 1/(2f) without bias), form the Poincaré section. For a stable
//! periodic response they converge to the fixed point that shooting finds, geometrically at
//! the rate of the largest Floquet multiplier's modulus.

use dea_dynamics::{Model, Sampling, SimulationOptions, Trajectory, simulate};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::forcing::SineForcing;
use crate::shooting::{PeriodicOrbit, ShootingOptions, periodic_orbit};

/// A transient, its Poincaré section and the limit cycle's fixed point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoincareSection {
    /// The transient from rest, sampled `samples_per_period` times a period.
    pub transient: Trajectory,
    /// The state at t = kT for k = 0..=periods.
    pub section: Vec<[f64; 2]>,
    /// The periodic orbit found by shooting; its `start` is the section's fixed point.
    pub orbit: PeriodicOrbit,
    /// The distance of each section point from the fixed point, with D scaled by L0 and Ḋ by
    /// L0 ω (dimensionless).
    pub distances: Vec<f64>,
}

/// Options of a Poincaré section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoincareOptions {
    /// Forcing periods of the transient (≥ 1).
    pub periods: usize,
    /// Samples of the transient per forcing period (≥ 1).
    pub samples_per_period: usize,
    /// The transient's solver and events.
    pub simulation: SimulationOptions,
    /// The shooting for the fixed point.
    pub shooting: ShootingOptions,
}

impl Default for PoincareOptions {
    /// 60 periods at 20 samples each, the default solver and shooting.
    fn default() -> Self {
        Self {
            periods: 60,
            samples_per_period: 20,
            simulation: SimulationOptions::default(),
            shooting: ShootingOptions::default(),
        }
    }
}

/// The transient from rest under a sine `forcing` over `options.periods` forcing periods,
/// sampled `options.samples_per_period` times a period, its Poincaré section, and the fixed
/// point by shooting. A transient that stops at an event (a frame, the film's failure) is
/// [`AnalysisError::TransientStopped`] with the event.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::poincare::{poincare_section, PoincareOptions};
/// use dea_dynamics::Model;
/// let options = PoincareOptions { samples_per_period: 50, ..PoincareOptions::default() };
/// let p = poincare_section(&Model::paper(), &SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 })?, &options)?;
/// // The section converges to the limit cycle's fixed point.
/// assert!(p.distances[60] < 1e-3 * p.distances[1]);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn poincare_section(
    model: &Model,
    forcing: &SineForcing,
    options: &PoincareOptions,
) -> Result<PoincareSection, AnalysisError> {
    let period = forcing.period();
    let spp = check::at_least_one("samples_per_period", options.samples_per_period)?;
    let periods = check::at_least_one("periods", options.periods)?;
    let (simulation, shooting) = (&options.simulation, &options.shooting);
    let n = periods * spp;
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=n).map(|i| period * i as f64 / spp as f64).collect();
    let transient = simulate(
        model,
        &forcing.to_drive(),
        &Sampling::Times(times),
        simulation,
    )?;
    if let Some(event) = transient.event {
        return Err(AnalysisError::TransientStopped(event));
    }
    let section: Vec<[f64; 2]> = (0..transient.time.len())
        .step_by(spp)
        .map(|i| [transient.position[i], transient.velocity[i]])
        .collect();
    let last = section.last().copied();
    let orbit = periodic_orbit(model, forcing, last, shooting)?;
    let l0 = model.actuator().geometry().support_length();
    let vscale = l0 * std::f64::consts::TAU / period;
    let distances = section
        .iter()
        .map(|x| ((x[0] - orbit.start[0]) / l0).hypot((x[1] - orbit.start[1]) / vscale))
        .collect();
    Ok(PoincareSection {
        transient,
        section,
        orbit,
        distances,
    })
}
