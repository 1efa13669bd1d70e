//! Steady states to a requested relative error on the amplitude and the mean
//! ([`super::SteadyMethod::Tolerance`]): the cheapest method that meets it, with the estimate
//! that shows it did.
//!
//! **Harmonic balance first.** Its truncation error falls geometrically with the number of
//! harmonics H for the smooth orbits of this model, so the error of the answer at one rung of
//! the ladder 1, 2, 4, 6, 8, 12, 16, 24, 32, 48, 64 is estimated by its difference from the
//! answer at the next: the finer one, whose error is smaller still, is returned with the
//! difference as its `error_estimate`. Each step adds at least two harmonics (with a small
//! bias the odd harmonics are small, and one more harmonic would hide the next even one), and
//! every rung runs on twice the default samples, so two rungs alias the force's higher
//! harmonics differently and the difference sees aliasing too. The difference is measured on
//! the coefficients: Σₖ |Δcₖ| bounds the change of D − a0 over the cycle, hence of the
//! amplitude, and is taken relative to the amplitude; the mean's is |Δa0| / |a0|. It is never
//! below two floors: the round-off of D itself (4 ε |a0| over the amplitude) and Newton's
//! tolerance (as a fraction of L0, over the amplitude); where a floor exceeds the target, more
//! harmonics cannot help and shooting is tried. While the difference is above the target H
//! climbs the ladder; each point starts at the rung its neighbour started from (one lower
//! when the neighbour had three orders of magnitude to spare), so a response costs two
//! harmonic-balance solves per point, the finer started from the coarser's coefficients, and
//! the extremes only of the answer. Newton's tolerance is set from the target and the
//! amplitude (a thousandth of the target's share of L0, between 1e-15 and the default
//! 1e-12), so a small amplitude is not left to a residual set for large ones.
//!
//! **Shooting where harmonic balance cannot** (Newton does not converge, or the ladder ends):
//! shooting at rtol = 0.1 × target (atol the same fraction of the amplitude) checked against a
//! run 20 times tighter, tightened until met ([`crate::accuracy`]'s pair of runs).
//!
//! The small-signal linear model is not a rung: its error at the paper's resonance is 2e-4 at
//! 2 kV (docs/performance.md) and has no bound short of solving the nonlinear orbit, which
//! harmonic balance with one or two harmonics does in about 25 µs.

use dea_dynamics::{Model, SolverOptions};
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::accuracy::refine;
use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineForcing;
use crate::harmonic::{HarmonicOptions, HarmonicOrbit, orbit_of};
use crate::shooting::{PeriodicOrbit, ShootingOptions, periodic_orbit};

use super::ladder::{Ladder, Neighbour, newton_tolerance, round_off};

/// The smallest relative target that double precision delivers for the amplitude and the mean
/// (the shooting fallback's sampled extremes are good to about 1e-10 of the amplitude).
pub const STEADY_TOLERANCE_FLOOR: f64 = 1e-10;

/// The smallest rtol of the shooting fallback.
pub(crate) const SHOOTING_RTOL_FLOOR: f64 = 1e-13;

/// The method and settings that met a tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum ChosenMethod {
    /// Harmonic balance with this many harmonics.
    HarmonicBalance {
        /// H.
        harmonics: usize,
    },
    /// Shooting with these ODE tolerances.
    Shooting {
        /// The relative tolerance of each period's integration.
        rtol: f64,
        /// The absolute tolerance, in m and m/s.
        atol: f64,
    },
}

impl ChosenMethod {
    /// `harmonic-balance-H` or `shooting-rtol-R`, as tables name it.
    #[must_use]
    pub fn label(&self) -> String {
        match self {
            Self::HarmonicBalance { harmonics } => format!("harmonic-balance-{harmonics}"),
            Self::Shooting { rtol, .. } => format!("shooting-rtol-{rtol:e}"),
        }
    }
}

/// How a steady state met its tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadyAccuracy {
    /// The requested relative error on the amplitude and the mean.
    pub tolerance: f64,
    /// The method and settings of the answer.
    pub chosen: ChosenMethod,
    /// The estimated relative error of the answer: the larger of |ΔA|/A and |Δmean|/|mean|
    /// between the answer and one at the next coarser setting (an over-estimate, usually by
    /// an order of magnitude or more).
    pub error_estimate: f64,
}

/// Checks a relative steady-state tolerance: finite, at least [`STEADY_TOLERANCE_FLOOR`] and
/// below 1.
pub(crate) fn check_tolerance(tolerance: f64) -> Result<f64, AnalysisError> {
    check::positive("tolerance", tolerance)?;
    if !(STEADY_TOLERANCE_FLOOR..1.0).contains(&tolerance) {
        return Err(ParameterError::new("tolerance", tolerance, "a relative error of at least the floor of 1e-10 that double precision delivers for the amplitude and mean, and below 1")
        .into());
    }
    Ok(tolerance)
}

/// An orbit found to a tolerance.
pub(super) enum Found {
    Harmonic(HarmonicOrbit),
    Shooting(PeriodicOrbit),
}

/// What a response to a tolerance keeps between points: the ladder (its workspaces and the
/// rung the last point started from) and the caller's shooting options.
pub(super) struct ToleranceSolver {
    tolerance: f64,
    /// The caller's shooting options, for the fallback (its rtol, atol and Newton tolerance
    /// set from the target).
    shooting: ShootingOptions,
    ladder: Option<Ladder>,
}

impl ToleranceSolver {
    pub(super) fn new(tolerance: f64, shooting: ShootingOptions) -> Result<Self, AnalysisError> {
        Ok(Self {
            tolerance: check_tolerance(tolerance)?,
            shooting,
            ladder: None,
        })
    }

    /// The steady state under `forcing` to the tolerance, from a neighbour's coefficients,
    /// start and amplitude when there is one.
    pub(super) fn steady<F: SteadyFilms>(
        &mut self,
        model: &Model<F>,
        forcing: &SineForcing,
        near: Option<(&[f64], [f64; 2], f64)>,
    ) -> Result<(Found, SteadyAccuracy), AnalysisError> {
        let l0 = model.films().support_length();
        let (tolerance, iterations) = (self.tolerance, HarmonicOptions::default().max_iterations);
        let ladder = self
            .ladder
            .get_or_insert_with(|| Ladder::new(tolerance, l0, iterations));
        let neighbour = near.map(|(c, _, amplitude)| Neighbour {
            coefficients: c,
            harmonics: (c.len() - 1) / 2,
            amplitude,
        });
        if let Some(climbed) = ladder.climb(model, forcing, neighbour)? {
            let ws = ladder.workspace(climbed.harmonics)?;
            let orbit = orbit_of(ws, model, forcing, climbed.converged)?;
            let accuracy = SteadyAccuracy {
                tolerance,
                chosen: ChosenMethod::HarmonicBalance {
                    harmonics: climbed.harmonics,
                },
                error_estimate: climbed.estimate,
            };
            return Ok((Found::Harmonic(orbit), accuracy));
        }
        self.shoot(
            model,
            forcing,
            near.map(|(_, s, _)| s),
            near.map(|(.., a)| a),
        )
    }

    /// Shooting to the tolerance by a pair of runs, tightened until they agree.
    fn shoot<F: SteadyFilms>(
        &self,
        model: &Model<F>,
        forcing: &SineForcing,
        start: Option<[f64; 2]>,
        hint: Option<f64>,
    ) -> Result<(Found, SteadyAccuracy), AnalysisError> {
        let l0 = model.films().support_length();
        let base = self.shooting;
        let mut stats = dea_dynamics::RunStats::default();
        let (mut orbit, accuracy) = shoot_to_tolerance(
            (self.tolerance, forcing.frequency()),
            (l0, hint),
            base.solver,
            |solver, tolerance| {
                let s = ShootingOptions {
                    solver,
                    tolerance,
                    ..base
                };
                let o = periodic_orbit(model, forcing, start, &s)?;
                stats = stats + o.stats;
                Ok(o)
            },
            |o| (o.amplitude, o.mean),
        )?;
        orbit.stats = stats;
        Ok((Found::Shooting(orbit), accuracy))
    }
}

/// Shooting to a relative `tolerance` on an orbit's amplitude and mean, for elastic and
/// viscous films alike: pairs of runs, `shoot(solver, newton)` each (`base`'s solver with its
/// rtol and atol set, Newton's tolerance a fraction of L0), tightened until they agree
/// (`measure` gives an orbit's amplitude and mean, in m). The settings are scaled from the
/// amplitude `hint` (1e-3 L0 without one). Returns the orbit with the settings chosen and its
/// error estimate.
pub(crate) fn shoot_to_tolerance<O>(
    (tolerance, frequency): (f64, f64),
    (l0, hint): (f64, Option<f64>),
    base: SolverOptions,
    mut shoot: impl FnMut(SolverOptions, f64) -> Result<O, AnalysisError>,
    measure: impl Fn(&O) -> (f64, f64),
) -> Result<(O, SteadyAccuracy), AnalysisError> {
    let amplitude = hint.unwrap_or(1e-3 * l0);
    let newton = newton_tolerance(tolerance, Some(amplitude), l0);
    let tolerances = |scale: f64| {
        let rtol = (0.1 * tolerance * scale).min(1e-4);
        (rtol, rtol * amplitude)
    };
    let r = refine(
        tolerance,
        |scale| {
            let (rtol, atol) = tolerances(scale);
            // Tighter than this the integration's round-off is the error.
            if rtol < SHOOTING_RTOL_FLOOR {
                return Err(AnalysisError::SteadyToleranceNotMet {
                    frequency,
                    tolerance,
                    reason: format!(
                        "shooting would need rtol {rtol} below its floor {SHOOTING_RTOL_FLOOR}"
                    ),
                });
            }
            shoot(SolverOptions { rtol, atol, ..base }, newton)
        },
        |a, b| {
            let ((a_amp, a_mean), (b_amp, b_mean)) = (measure(a), measure(b));
            Ok(relative_difference((a_amp, a_mean), (b_amp, b_mean))
                .max(round_off(b_mean, b_amp))
                .max(newton * l0 / b_amp.max(f64::MIN_POSITIVE)))
        },
    )?;
    if r.estimate > tolerance {
        return Err(AnalysisError::SteadyToleranceNotMet {
            frequency,
            tolerance,
            reason: format!("the last error estimate is {}", r.estimate),
        });
    }
    let (rtol, atol) = tolerances(r.scale);
    let accuracy = SteadyAccuracy {
        tolerance,
        chosen: ChosenMethod::Shooting { rtol, atol },
        error_estimate: r.estimate,
    };
    Ok((r.answer, accuracy))
}

/// The larger relative difference of amplitude and mean between two answers, relative to the
/// second.
pub(crate) fn relative_difference(a: (f64, f64), b: (f64, f64)) -> f64 {
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(f64::MIN_POSITIVE);
    rel(a.0, b.0).max(rel(a.1, b.1))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use dea_dynamics::{Method, Model, SolverOptions};

    use super::{Found, ShootingOptions, ToleranceSolver};
    use crate::forcing::{Sine, SineForcing};

    /// The shooting fallback runs with the caller's options, its rtol, atol and Newton
    /// tolerance aside: a BDF given by the caller factors iteration matrices, which the
    /// default DOP853 never does.
    #[test]
    fn the_shooting_fallback_keeps_the_callers_method() {
        let forcing = SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2000.0,
            frequency: 24.0,
        })
        .unwrap();
        let factorisations = |method: Method| {
            let shooting = ShootingOptions {
                solver: SolverOptions {
                    method,
                    ..SolverOptions::default()
                },
                ..ShootingOptions::default()
            };
            let solver = ToleranceSolver::new(1e-6, shooting).unwrap();
            let (found, accuracy) = solver.shoot(&Model::paper(), &forcing, None, None).unwrap();
            assert!(accuracy.error_estimate <= 1e-6);
            match found {
                Found::Shooting(o) => o.stats.factorisations,
                Found::Harmonic(_) => panic!("the fallback shoots"),
            }
        };
        assert_eq!(factorisations(Method::Dop853), 0);
        assert!(factorisations(Method::Bdf) > 0);
    }
}
