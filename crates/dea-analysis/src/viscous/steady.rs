//! Frequency responses of viscous actuators: each frequency's periodic orbit with the internal
//! states by the method the options choose, as the elastic response does
//! ([`crate::response::SteadyMethod`]):
//!
//! - **Harmonic balance** with H harmonics (the default, 8): one workspace for the response,
//!   each point started from its neighbour's coefficients, stability from one variational
//!   integration; a point where Newton does not converge falls back to shooting.
//! - **Shooting**: exact to the ODE tolerance.
//! - **A tolerance** on the amplitude and mean (relative): harmonic balance climbing the
//!   elastic response's ladder of harmonics until two rungs agree to the tolerance (the
//!   difference of D's coefficients, with the floors of round-off and Newton's tolerance:
//!   [`crate::response::tolerance`]), shooting by a pair of runs where it cannot. Each point
//!   carries the method chosen and its estimate.

use dea_dynamics::{SolverOptions, ViscousModel};
use serde::{Deserialize, Serialize};

use super::harmonic::{ViscousHarmonicOptions, converge, orbit_of};
use super::orbit::{ViscousOrbit, ViscousShootingOptions, viscous_orbit};
use crate::AnalysisError;
use crate::forcing::{SineDrive, SineForcing};
use crate::harmonic::{HarmonicWorkspace, Harmonics, default_samples, sampled_amplitude};
use crate::response::SteadyMethod;
use crate::response::tolerance::{
    ChosenMethod, LADDER, SteadyAccuracy, check_tolerance, coefficient_difference,
    newton_tolerance, resized, round_off, shoot_to_tolerance,
};

/// Options of a viscous frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViscousResponseOptions {
    /// The steady-state method; by default harmonic balance with 8 harmonics (on VHB 4910's
    /// branches it agrees with shooting to 1e-9 of the amplitude, docs/performance.md).
    pub method: SteadyMethod,
    /// Shooting options (for shooting and the fallback).
    pub shooting: ViscousShootingOptions,
    /// Harmonic-balance options (their `harmonics` replaced by the method's).
    pub harmonic: ViscousHarmonicOptions,
}

impl Default for ViscousResponseOptions {
    fn default() -> Self {
        Self {
            method: SteadyMethod::HarmonicBalance(Harmonics::DEFAULT),
            shooting: ViscousShootingOptions::default(),
            harmonic: ViscousHarmonicOptions::default(),
        }
    }
}

/// The frequency response of `viscous` under `drive` at `frequencies` (Hz), each orbit
/// started from the previous one's (the relaxed guess for the first and after a failure);
/// each frequency's orbit, or why there is none. Invalid options are every point's error.
pub fn viscous_response(
    viscous: &ViscousModel,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ViscousResponseOptions,
) -> Vec<(f64, Result<ViscousOrbit, AnalysisError>)> {
    let mut solver = match Solver::new(viscous, options) {
        Ok(s) => s,
        Err(e) => return frequencies.iter().map(|f| (*f, Err(e.clone()))).collect(),
    };
    frequencies
        .iter()
        .map(|&f| {
            let r = drive.at(f).and_then(|forcing| solver.steady(&forcing));
            if r.is_err() {
                solver.near = None;
            }
            (f, r)
        })
        .collect()
}

/// Harmonic-balance coefficients (blocks of 2H + 1) with their H.
type Series = (Vec<f64>, usize);

/// The last point's orbit, where the next starts.
struct Near {
    /// Its harmonic-balance coefficients (blocks of 2H + 1) and H, when it has them.
    coefficients: Option<Series>,
    /// (D, Ḋ, z) at τ = 0.
    start: Vec<f64>,
    amplitude: f64,
}

/// A response's state between points.
struct Solver<'v> {
    viscous: &'v ViscousModel,
    options: ViscousResponseOptions,
    /// One workspace per number of harmonics used (for a tolerance, one per rung).
    workspaces: Vec<(usize, HarmonicWorkspace)>,
    /// The rung the last point started from (tolerance only).
    level: usize,
    near: Option<Near>,
}

impl<'v> Solver<'v> {
    fn new(
        viscous: &'v ViscousModel,
        options: &ViscousResponseOptions,
    ) -> Result<Self, AnalysisError> {
        match options.method {
            SteadyMethod::HarmonicBalance(h) => ViscousHarmonicOptions {
                harmonics: h,
                ..options.harmonic
            }
            .validate()?,
            SteadyMethod::Tolerance(t) => {
                check_tolerance(t)?;
            }
            SteadyMethod::Shooting => {}
        }
        Ok(Self {
            viscous,
            options: *options,
            workspaces: Vec::new(),
            level: 0,
            near: None,
        })
    }

    /// The workspace for `h` harmonics on `samples` samples, built when first needed.
    fn workspace(
        &mut self,
        h: usize,
        samples: usize,
    ) -> Result<&mut HarmonicWorkspace, AnalysisError> {
        let i = match self
            .workspaces
            .iter()
            .position(|(k, ws)| *k == h && ws.samples() == samples)
        {
            Some(i) => i,
            None => {
                self.workspaces.push((
                    h,
                    HarmonicWorkspace::with_samples(Harmonics::trusted(h), samples)?,
                ));
                self.workspaces.len() - 1
            }
        };
        Ok(&mut self.workspaces[i].1)
    }

    /// The guess for `h` harmonics from the last point's coefficients.
    fn guess(&self, h: usize) -> Option<Vec<f64>> {
        let (c, from) = self.near.as_ref()?.coefficients.as_ref()?;
        let blocks = c.len() / (2 * from + 1);
        Some(
            c.chunks(2 * from + 1)
                .take(blocks)
                .flat_map(|b| resized(b, h))
                .collect(),
        )
    }

    fn steady(&mut self, forcing: &SineForcing) -> Result<ViscousOrbit, AnalysisError> {
        let (orbit, coefficients) = match self.options.method {
            SteadyMethod::Shooting => (self.shoot(forcing, &self.options.shooting.clone())?, None),
            SteadyMethod::HarmonicBalance(h) => match self.harmonic(forcing, h.get()) {
                Ok((o, c)) => (o, Some((c, h.get()))),
                // Where Newton finds no orbit shooting may: the fallback.
                Err(AnalysisError::NoPeriodicOrbit { .. }) => {
                    (self.shoot(forcing, &self.options.shooting.clone())?, None)
                }
                Err(e) => return Err(e),
            },
            SteadyMethod::Tolerance(t) => self.within_tolerance(forcing, t)?,
        };
        self.near = Some(Near {
            coefficients,
            start: orbit.start.clone(),
            amplitude: orbit.amplitude,
        });
        Ok(orbit)
    }

    fn shoot(
        &self,
        forcing: &SineForcing,
        options: &ViscousShootingOptions,
    ) -> Result<ViscousOrbit, AnalysisError> {
        let start = self.near.as_ref().map(|n| n.start.as_slice());
        viscous_orbit(self.viscous, forcing, start, options)
    }

    /// Harmonic balance with `h` harmonics on the default samples: the orbit and its
    /// coefficients.
    fn harmonic(
        &mut self,
        forcing: &SineForcing,
        h: usize,
    ) -> Result<(ViscousOrbit, Vec<f64>), AnalysisError> {
        let options = ViscousHarmonicOptions {
            harmonics: Harmonics::trusted(h),
            ..self.options.harmonic
        };
        let guess = self.guess(h);
        let viscous = self.viscous;
        let ws = self.workspace(h, default_samples(h))?;
        let (c, iterations, evaluations) =
            converge(ws, viscous, forcing, guess.as_deref(), &options)?;
        let o = orbit_of(ws, viscous, forcing, c, iterations, evaluations, &options)?;
        let coefficients = o.coefficients.clone();
        Ok((ViscousOrbit::from_harmonic(o, None), coefficients))
    }

    /// The orbit to a relative `tolerance` on its amplitude and mean, and its coefficients
    /// when harmonic balance found it.
    fn within_tolerance(
        &mut self,
        forcing: &SineForcing,
        tolerance: f64,
    ) -> Result<(ViscousOrbit, Option<Series>), AnalysisError> {
        let l0 = self.viscous.model().actuator().geometry().support_length();
        let hint = self.near.as_ref().map(|n| n.amplitude);
        let mut level = self.level;
        let mut coarse = self.rung(forcing, level, self.guess(LADDER[level]), tolerance, hint);
        while let Ok((c_coarse, a_coarse, _)) = &coarse {
            if level + 1 == LADDER.len() {
                break;
            }
            let (h, fine_h) = (LADDER[level], LADDER[level + 1]);
            let guess: Vec<f64> = c_coarse
                .chunks(2 * h + 1)
                .flat_map(|b| resized(b, fine_h))
                .collect();
            let Ok((c_fine, amplitude, newton)) =
                self.rung(forcing, level + 1, Some(guess), tolerance, Some(*a_coarse))
            else {
                break;
            };
            let floor =
                round_off(c_fine[0], amplitude).max(newton * l0 / amplitude.max(f64::MIN_POSITIVE));
            if floor > tolerance {
                break;
            }
            let estimate = coefficient_difference(
                &c_coarse[..2 * h + 1],
                &c_fine[..2 * fine_h + 1],
                amplitude,
            )
            .max(floor);
            if estimate <= tolerance {
                self.level = if estimate < 1e-3 * tolerance {
                    level.saturating_sub(1)
                } else {
                    level
                };
                let options = self.harmonic_options(fine_h, tolerance, Some(amplitude));
                let viscous = self.viscous;
                let ws = self.workspace(fine_h, 2 * default_samples(fine_h))?;
                let o = orbit_of(ws, viscous, forcing, c_fine.clone(), 0, 0, &options)?;
                let accuracy = SteadyAccuracy {
                    tolerance,
                    chosen: ChosenMethod::HarmonicBalance { harmonics: fine_h },
                    error_estimate: estimate,
                };
                return Ok((
                    ViscousOrbit::from_harmonic(o, Some(accuracy)),
                    Some((c_fine, fine_h)),
                ));
            }
            level += 1;
            coarse = Ok((c_fine, amplitude, newton));
        }
        Ok((self.shoot_to_tolerance(forcing, tolerance, hint)?, None))
    }

    /// Harmonic-balance options for `h` harmonics with Newton's tolerance set from the target
    /// and the amplitude.
    fn harmonic_options(
        &self,
        h: usize,
        tolerance: f64,
        amplitude: Option<f64>,
    ) -> ViscousHarmonicOptions {
        let l0 = self.viscous.model().actuator().geometry().support_length();
        ViscousHarmonicOptions {
            harmonics: Harmonics::trusted(h),
            tolerance: newton_tolerance(tolerance, amplitude, l0),
            ..self.options.harmonic
        }
    }

    /// Newton's method at rung `level` (twice the default samples): the coefficients, their
    /// sampled amplitude and the Newton tolerance used (re-converged once the amplitude is
    /// known, when it asks for a tighter one).
    fn rung(
        &mut self,
        forcing: &SineForcing,
        level: usize,
        guess: Option<Vec<f64>>,
        tolerance: f64,
        hint: Option<f64>,
    ) -> Result<(Vec<f64>, f64, f64), AnalysisError> {
        let h = LADDER[level];
        let first = self.harmonic_options(h, tolerance, hint);
        let viscous = self.viscous;
        let ws = self.workspace(h, 2 * default_samples(h))?;
        let (c, ..) = converge(ws, viscous, forcing, guess.as_deref(), &first)?;
        let amplitude = sampled_amplitude(ws, &c[..2 * h + 1]);
        let needed = self.harmonic_options(h, tolerance, Some(amplitude));
        if needed.tolerance < first.tolerance {
            let ws = self.workspace(h, 2 * default_samples(h))?;
            let (c, ..) = converge(ws, viscous, forcing, Some(&c), &needed)?;
            let amplitude = sampled_amplitude(ws, &c[..2 * h + 1]);
            return Ok((c, amplitude, needed.tolerance));
        }
        Ok((c, amplitude, first.tolerance))
    }

    /// Shooting to the tolerance by a pair of runs, tightened until they agree.
    fn shoot_to_tolerance(
        &self,
        forcing: &SineForcing,
        tolerance: f64,
        hint: Option<f64>,
    ) -> Result<ViscousOrbit, AnalysisError> {
        let l0 = self.viscous.model().actuator().geometry().support_length();
        let base = self.options.shooting;
        let (mut orbit, accuracy) = shoot_to_tolerance(
            tolerance,
            forcing.frequency(),
            l0,
            hint,
            |rtol, atol, newton| {
                let s = ViscousShootingOptions {
                    solver: SolverOptions {
                        rtol,
                        atol,
                        ..base.solver
                    },
                    tolerance: newton,
                    ..base
                };
                self.shoot(forcing, &s)
            },
            |o| (o.amplitude, o.mean),
        )?;
        orbit.accuracy = Some(accuracy);
        Ok(orbit)
    }
}
