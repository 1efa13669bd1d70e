//! The elastic film's harmonic-balance problem: D's balance M D̈ + ζ Ḋ + R(D, Φ(τ)) alone, no
//! internal states ([`super::problem`] solves it).

use std::ops::Range;

use dea_dynamics::{Actuator, Drive, DynamicsError, Model};

use super::problem::{self, Block, Converged, HarmonicProblem, HarmonicSolution, Rates};
use super::{HarmonicOptions, HarmonicOrbit, HarmonicWorkspace, check_workspace};
use crate::AnalysisError;
use crate::forcing::SineForcing;

/// The elastic actuator under one sine forcing.
pub(crate) struct Elastic<'a> {
    actuator: &'a Actuator,
    drive: Drive,
    bias: f64,
    block: Block,
    /// k0, the stiffness at D0 without voltage, in N/m.
    k0: f64,
}

impl<'a> Elastic<'a> {
    /// `model` under `forcing`, at the parameters of a continuation's drive family: the period
    /// may differ from the forcing's own.
    pub(crate) fn new(
        model: &'a Model,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<Self, AnalysisError> {
        let a = model.actuator();
        let k0 = a
            .stiffness(a.reference_position(), 0.0)?
            .abs()
            .max(f64::MIN_POSITIVE);
        let l0 = a.geometry().support_length();
        Ok(Self {
            actuator: a,
            drive: forcing.to_drive(),
            bias: forcing.bias(),
            block: Block {
                frequency: forcing.frequency(),
                period,
                mass: model.mass(),
                damping: model.damping().at_frequency(forcing.frequency()),
                force_scale: k0 * l0,
                length_scale: l0,
            },
            k0,
        })
    }
}

impl HarmonicProblem for Elastic<'_> {
    fn block(&self) -> Block {
        self.block
    }
    fn flow_scales(&self) -> &[f64] {
        &[]
    }
    fn groups(&self) -> &[Range<usize>] {
        &[]
    }
    fn evaluate(
        &self,
        tau: f64,
        d: f64,
        _: &[f64],
        _: &mut Rates<'_>,
    ) -> Result<[f64; 2], DynamicsError> {
        let phi = self.drive.voltage(tau);
        let s = self.actuator.split(d)?;
        Ok([s.restoring_force(phi), s.stiffness(phi)])
    }
    fn stiffness_near(&self, mean: f64) -> f64 {
        let (lo, hi) = self.actuator.evaluable_travel();
        self.actuator
            .stiffness(mean.clamp(lo, hi), self.bias)
            .unwrap_or(self.k0)
            .abs()
            .max(f64::MIN_POSITIVE)
    }
}

/// Newton's method of [`super::harmonic_balance_in`], without the orbit's extremes: the
/// forcing checked below failure, the guess by default the equilibrium at the drive's
/// root-mean-square voltage.
pub(crate) fn converge_in(
    ws: &mut HarmonicWorkspace,
    model: &Model,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &HarmonicOptions,
) -> Result<Converged, AnalysisError> {
    options.validate()?;
    check_workspace(ws, options.harmonics)?;
    forcing.check_below_failure(model)?;
    let guess = match guess {
        Some(g) => g.to_vec(),
        None => {
            let mut c = vec![0.0; 2 * options.harmonics.get() + 1];
            c[0] = forcing.rms_position(model)?;
            c
        }
    };
    let elastic = Elastic::new(model, forcing, forcing.period())?;
    problem::converge(
        ws,
        &elastic,
        guess,
        options.tolerance,
        options.max_iterations,
    )
}

/// The orbit of converged coefficients: its extremes, residual on the fine grid and start.
pub(crate) fn orbit_of(
    ws: &HarmonicWorkspace,
    model: &Model,
    forcing: &SineForcing,
    converged: Converged,
) -> Result<HarmonicOrbit, AnalysisError> {
    let elastic = Elastic::new(model, forcing, forcing.period())?;
    Ok(orbit(forcing, problem::finish(ws, &elastic, converged)))
}

/// The elastic orbit of a solution. A fine-grid sample the film cannot evaluate is left out
/// of the residual, as it always was for the elastic film.
fn orbit(forcing: &SineForcing, s: HarmonicSolution) -> HarmonicOrbit {
    HarmonicOrbit {
        frequency: forcing.frequency(),
        period: forcing.period(),
        amplitude: s.amplitude,
        mean: s.mean,
        max: s.max,
        min: s.min,
        start: [s.start[0], s.start[1]],
        residual_force: s.residual_force,
        error_estimate: s.error_estimate,
        iterations: s.iterations,
        force_evaluations: s.force_evaluations,
        coefficients: s.coefficients,
    }
}
