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

use dea_dynamics::ViscousModel;
use serde::{Deserialize, Serialize};

use super::harmonic::{ViscousHarmonicOptions, converge, orbit_of};
use super::orbit::{ViscousOrbit, ViscousShootingOptions, viscous_orbit};
use crate::AnalysisError;
use crate::forcing::{SineDrive, SineForcing};
use crate::harmonic::{Converged, HarmonicWorkspace, Harmonics};
use crate::response::SteadyMethod;
use crate::response::ladder::{Ladder, Neighbour, blocks_resized};
use crate::response::tolerance::{
    ChosenMethod, SteadyAccuracy, check_tolerance, shoot_to_tolerance,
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
    /// The workspace of harmonic balance with the method's harmonics.
    workspace: Option<HarmonicWorkspace>,
    /// The ladder of harmonics (tolerance only), built at the first point.
    ladder: Option<Ladder>,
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
            workspace: None,
            ladder: None,
            near: None,
        })
    }

    /// The workspace for `h` harmonics, the method's, built when first needed (a response's
    /// method has one number of harmonics).
    fn workspace(&mut self, h: usize) -> Result<&mut HarmonicWorkspace, AnalysisError> {
        Ok(match &mut self.workspace {
            Some(ws) => ws,
            slot => slot.insert(HarmonicWorkspace::new(Harmonics::trusted(h))?),
        })
    }

    /// The guess for `h` harmonics from the last point's coefficients.
    fn guess(&self, h: usize) -> Option<Vec<f64>> {
        let (c, from) = self.near.as_ref()?.coefficients.as_ref()?;
        Some(blocks_resized(c, *from, h))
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
        let ws = self.workspace(h)?;
        let (c, iterations, evaluations) =
            converge(ws, viscous, forcing, guess.as_deref(), &options)?;
        let o = orbit_of(ws, viscous, forcing, c, iterations, evaluations, &options)?;
        let coefficients = o.coefficients.clone();
        Ok((ViscousOrbit::from_harmonic(o, None), coefficients))
    }

    /// The orbit to a relative `tolerance` on its amplitude and mean, and its coefficients
    /// when harmonic balance found it: the ladder of harmonics, shooting where it cannot.
    fn within_tolerance(
        &mut self,
        forcing: &SineForcing,
        tolerance: f64,
    ) -> Result<(ViscousOrbit, Option<Series>), AnalysisError> {
        let l0 = self.viscous.model().actuator().geometry().support_length();
        let iterations = self.options.harmonic.max_iterations;
        let ladder = self
            .ladder
            .get_or_insert_with(|| Ladder::new(tolerance, l0, iterations));
        let hint = self.near.as_ref().map(|n| n.amplitude);
        let neighbour = self.near.as_ref().and_then(|n| {
            let (c, h) = n.coefficients.as_ref()?;
            Some(Neighbour {
                coefficients: c,
                harmonics: *h,
                amplitude: n.amplitude,
            })
        });
        if let Some(climbed) = ladder.climb(self.viscous, forcing, neighbour)? {
            let h = climbed.harmonics;
            let options = ViscousHarmonicOptions {
                harmonics: Harmonics::trusted(h),
                ..self.options.harmonic
            };
            let ws = ladder.workspace(h)?;
            let Converged {
                coefficients,
                iterations,
                force_evaluations,
            } = climbed.converged;
            let o = orbit_of(
                ws,
                self.viscous,
                forcing,
                coefficients.clone(),
                iterations,
                force_evaluations,
                &options,
            )?;
            let accuracy = SteadyAccuracy {
                tolerance,
                chosen: ChosenMethod::HarmonicBalance { harmonics: h },
                error_estimate: climbed.estimate,
            };
            return Ok((
                ViscousOrbit::from_harmonic(o, Some(accuracy)),
                Some((coefficients, h)),
            ));
        }
        Ok((self.shoot_to_tolerance(forcing, tolerance, hint)?, None))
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
            (tolerance, forcing.frequency()),
            (l0, hint),
            base.solver,
            |solver, tolerance| {
                let s = ViscousShootingOptions {
                    solver,
                    tolerance,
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
