//! Periodic orbits of viscous actuators by shooting, with their Floquet multipliers, and the
//! frequency response they make.
//!
//! The state is (D, Ḋ, z), 2 + 4 a branch; the period map's fixed point is found by Newton's
//! method with the monodromy matrix from the variational equations
//! ([`dea_dynamics::viscous_flow_map`]), from the relaxed equilibrium under the drive's
//! root-mean-square voltage (the branches relaxed there), or from the previous frequency's
//! orbit along a response. The multipliers are the monodromy matrix's eigenvalues; a slow
//! branch (τ ≫ T) contributes multipliers near e^(−T/τ) ≈ 1, which Newton's (J − I) still
//! inverts (its smallest singular value is about T/τ).

use dea_dynamics::{
    Drive, Events, RunStats, Sampling, SimulationOptions, SolverOptions, ViscousModel,
    simulate_viscous, viscous_flow_map,
};
use serde::{Deserialize, Serialize};

use super::harmonic::ViscousHarmonicOrbit;
use super::monodromy_moduli;
use crate::AnalysisError;
use crate::extremes::sampled_extremes;
use crate::failure::{FailureOptions, check_below_failure};
use crate::forcing::SineForcing;
use crate::periodic::{NewtonOptions, PeriodMap, PeriodicModel, fixed_point, last_state};
use crate::response::SteadyAccuracy;
use crate::statics::{EquilibriumOptions, equilibrium};

/// Options of viscous shooting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViscousShootingOptions {
    /// The ODE solver for each period.
    pub solver: SolverOptions,
    /// Convergence: |P(x) − x| below this, D scaled by L0, Ḋ by L0 ω, z as it is; or, where
    /// the residual stops falling, within the flow map's own accuracy (the solver's
    /// rtol |x| + atol in the same scales; [`crate::shooting::ShootingOptions::tolerance`]).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Samples of the converged orbit for its amplitude and mean.
    pub samples: usize,
}

impl Default for ViscousShootingOptions {
    fn default() -> Self {
        Self {
            solver: SolverOptions {
                rtol: 1e-10,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            tolerance: 1e-11,
            max_iterations: 30,
            samples: 512,
        }
    }
}

/// A periodic orbit of a viscous actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViscousOrbit {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// The orbit's period, 1/f or 1/(2f) without bias, in s.
    pub period: f64,
    /// The state (D, Ḋ, z) at t = 0.
    pub start: Vec<f64>,
    /// Half the peak-to-peak of D, in m.
    pub amplitude: f64,
    /// The time average of D, in m.
    pub mean: f64,
    /// The moduli of the Floquet multipliers, largest first.
    pub multipliers: Vec<f64>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The cost.
    pub stats: RunStats,
    /// How the orbit met a requested tolerance: the method chosen and the error estimate.
    /// Absent for the other methods; in JSON its fields (`tolerance`, `chosen`,
    /// `error_estimate`) sit beside the orbit's.
    #[serde(flatten)]
    pub accuracy: Option<SteadyAccuracy>,
}

impl ViscousOrbit {
    /// The orbit of a harmonic-balance solution, with how it met a tolerance when it did.
    #[must_use]
    pub fn from_harmonic(o: ViscousHarmonicOrbit, accuracy: Option<SteadyAccuracy>) -> Self {
        Self {
            frequency: o.frequency,
            period: o.period,
            start: o.start,
            amplitude: o.amplitude,
            mean: o.mean,
            multipliers: o.multipliers,
            stable: o.stable,
            iterations: o.iterations,
            stats: o.stats,
            accuracy,
        }
    }
}

/// The periodic orbit of `viscous` under `forcing`, by shooting from `guess` ((D, Ḋ, z) at
/// t = 0; by default the relaxed equilibrium under the root-mean-square voltage, at rest,
/// with the branches relaxed there).
pub fn viscous_orbit(
    viscous: &ViscousModel,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &ViscousShootingOptions,
) -> Result<ViscousOrbit, AnalysisError> {
    let a = viscous.model().actuator();
    let drive = forcing.to_drive();
    check_below_failure(
        a,
        forcing.drive().peak_voltage(),
        &FailureOptions::default(),
    )?;
    let period = forcing.period();
    let x = match guess {
        Some(g) => g.to_vec(),
        None => {
            let rms = forcing.drive().rms_voltage();
            let d = equilibrium(a, rms, &EquilibriumOptions::default())?.position;
            let mut x = vec![d, 0.0];
            x.extend(viscous.relaxed_at(d)?);
            x
        }
    };
    let mut stats = RunStats::default();
    let newton = NewtonOptions {
        solver: options.solver,
        tolerance: options.tolerance,
        max_iterations: options.max_iterations,
    };
    let found = fixed_point(
        viscous,
        &drive,
        forcing.frequency(),
        period,
        x,
        &newton,
        &mut stats,
    )?;
    let moduli = monodromy_moduli(&found.monodromy)?;
    let (amplitude, mean, cost) = sample(viscous, &drive, &found.start, period, options)?;
    Ok(ViscousOrbit {
        frequency: forcing.frequency(),
        period,
        stable: moduli.first().is_some_and(|m| *m < 1.0),
        multipliers: moduli,
        start: found.start,
        amplitude,
        mean,
        iterations: found.iterations,
        stats: stats + cost,
        accuracy: None,
    })
}

/// The viscous film's period map: the state (D, Ḋ, z), the residual of D scaled by L0, of Ḋ
/// by L0 ω and of z as it is (z is a logarithmic strain), its runs stopping only at a frame.
impl PeriodicModel for ViscousModel {
    fn states(&self) -> usize {
        2 + self.internal_states()
    }

    /// The block's states as the elastic film scales them.
    fn scale(&self, i: usize, period: f64) -> f64 {
        if i < 2 {
            self.model().scale(i, period)
        } else {
            1.0
        }
    }

    fn travel(&self) -> (f64, f64) {
        self.model().travel()
    }

    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError> {
        let map = viscous_flow_map(self, drive, 0.0, x, duration, solver)?;
        Ok(PeriodMap {
            state: map.state,
            jacobian: map.jacobian,
            stats: map.stats,
        })
    }

    fn advance(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<(Vec<f64>, RunStats), AnalysisError> {
        let run = simulate_viscous(
            self,
            drive,
            &Sampling::Times(vec![0.0, duration]),
            &SimulationOptions {
                initial: Some([x[0], x[1]]),
                solver: *solver,
                events: Events {
                    frames: true,
                    failure: false,
                },
            },
            Some(&x[2..]),
        )?;
        let mut end = last_state(&run.trajectory, solver)?.to_vec();
        // The internal states are recorded with every sample of D.
        end.extend_from_slice(run.internal.last().map_or(&[][..], Vec::as_slice));
        Ok((end, run.trajectory.stats))
    }

    /// The block's (the branches' own relaxation is slower or faster, but the block's
    /// ring-down sets how long a settling run must be).
    fn decay_time(&self, frequency: f64) -> f64 {
        self.model().decay_time(frequency)
    }

    /// The relaxed film's static failure above the drive's peak voltage, as harmonic balance
    /// checks it.
    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError> {
        PeriodicModel::check_forcing(self.model(), forcing)
    }
}

/// Amplitude and mean of the orbit from `x` over one period.
fn sample(
    viscous: &ViscousModel,
    drive: &Drive,
    x: &[f64],
    period: f64,
    options: &ViscousShootingOptions,
) -> Result<(f64, f64, RunStats), AnalysisError> {
    let k = options.samples.max(8);
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..=k).map(|i| period * i as f64 / k as f64).collect();
    let run = simulate_viscous(
        viscous,
        drive,
        &Sampling::Times(times),
        &SimulationOptions {
            initial: Some([x[0], x[1]]),
            solver: options.solver,
            ..SimulationOptions::default()
        },
        Some(&x[2..]),
    )?;
    let t = &run.trajectory;
    if let Some(e) = t.event {
        return Err(AnalysisError::TransientStopped(e));
    }
    #[allow(clippy::cast_precision_loss)]
    let h = period / k as f64;
    let (hi, lo) = sampled_extremes(&t.position, &t.velocity, h);
    // The trapezoidal mean of a periodic signal over its period.
    #[allow(clippy::cast_precision_loss)]
    let mean = t.position[..k].iter().sum::<f64>() / k as f64;
    Ok((0.5 * (hi - lo), mean, t.stats))
}
