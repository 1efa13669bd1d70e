//! What a run records: the sample times asked for, the sampled trajectory, and the run's cost.

use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::{DynamicsError, Event};

/// When to record the state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// At t = k / rate for k = 0, 1, ... up to the duration (both in SI units: Hz and s).
    Rate {
        /// Samples per second, in Hz.
        rate: f64,
        /// The run's length, in s.
        duration: f64,
    },
    /// At the given times (s), which must be finite, non-negative and increasing; the run ends
    /// at the last.
    Times(Vec<f64>),
}

impl Sampling {
    /// The sample times.
    pub fn times(&self) -> Result<Vec<f64>, DynamicsError> {
        match *self {
            Sampling::Rate { rate, duration } => {
                check::positive("sample_rate", rate)?;
                check::positive("duration", duration)?;
                let n = (duration * rate * (1.0 + 1e-12)).floor();
                if n > 1e9 {
                    return Err(ParameterError::new(
                        "sample_rate",
                        rate,
                        "at most 1e9 samples over the duration",
                    )
                    .into());
                }
                // n ≤ 1e9 was checked, so the conversion is exact.
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let n = n as u64;
                Ok((0..=n).map(|k| k as f64 / rate).collect())
            }
            Sampling::Times(ref t) => {
                check::non_decreasing("times", t)?;
                Ok(t.clone())
            }
        }
    }
}

/// The cost of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct RunStats {
    /// Accepted steps.
    pub steps: usize,
    /// Steps rejected by the error test.
    pub rejected_steps: usize,
    /// Evaluations of the force balance for the right-hand side (each gives R and ∂R/∂D).
    pub force_evaluations: u64,
    /// Jacobian–vector products: an implicit method's, or DOP853's for its stability cap.
    pub jacobian_evaluations: u64,
    /// Newton iterations (implicit methods only).
    pub newton_iterations: usize,
    /// LU factorisations (implicit methods only).
    pub factorisations: usize,
}

impl std::ops::Add for RunStats {
    type Output = RunStats;
    /// The sum of two runs' costs.
    fn add(self, other: RunStats) -> RunStats {
        RunStats {
            steps: self.steps + other.steps,
            rejected_steps: self.rejected_steps + other.rejected_steps,
            force_evaluations: self.force_evaluations + other.force_evaluations,
            jacobian_evaluations: self.jacobian_evaluations + other.jacobian_evaluations,
            newton_iterations: self.newton_iterations + other.newton_iterations,
            factorisations: self.factorisations + other.factorisations,
        }
    }
}

/// A sampled trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Sample times, in s.
    pub time: Vec<f64>,
    /// D at each sample, in m.
    pub position: Vec<f64>,
    /// Ḋ at each sample, in m/s.
    pub velocity: Vec<f64>,
    /// The event that stopped the run before its last sample time, if any; samples stop there.
    pub event: Option<Event>,
    /// The run's cost.
    pub stats: RunStats,
}

/// A sampler, as the integrators call it ([`dea_ode::Sampler`]); the diffsol path hands its
/// steps to the same protocol.
pub(crate) use dea_ode::Sampler;
