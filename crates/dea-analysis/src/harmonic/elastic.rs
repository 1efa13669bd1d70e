//! The elastic film's harmonic-balance problem: D's balance M D̈ + ζ Ḋ + R(D, Φ(τ)) alone, no
//! internal states ([`super::problem`] solves it), the [`HarmonicModel`] of [`Model`].

use std::ops::Range;

use dea_dynamics::{Actuator, Drive, DynamicsError, Model};

use super::problem::{Block, Converged, HarmonicProblem, Rates};
use super::solution::{HarmonicModel, HarmonicSolution, converge_model, finish};
use super::{HarmonicOptions, HarmonicOrbit, HarmonicWorkspace, check_workspace};
use crate::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineForcing;

/// An elastic film model under one sine forcing: its [`HarmonicProblem`].
pub struct ElasticProblem<'a, F = Actuator> {
    films: &'a F,
    drive: Drive,
    bias: f64,
    block: Block,
    /// k0, the stiffness at D0 without voltage, in N/m.
    k0: f64,
}

impl<'a, F: SteadyFilms> ElasticProblem<'a, F> {
    /// `model` under `forcing`, at the parameters of a continuation's drive family: the period
    /// may differ from the forcing's own.
    pub(crate) fn new(
        model: &'a Model<F>,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<Self, AnalysisError> {
        let block = film_block(model, forcing, period)?;
        Ok(Self {
            films: model.films(),
            drive: forcing.to_drive(),
            bias: forcing.bias(),
            k0: block.stiffness,
            block,
        })
    }
}

/// The block's terms of `model` under `forcing` over orbits of `period`, with the film's
/// scales (k0 at D0 without voltage, L0): every film's problem has them.
pub(crate) fn film_block<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    period: f64,
) -> Result<Block, AnalysisError> {
    let a = model.films();
    Ok(Block {
        frequency: forcing.frequency(),
        period,
        mass: model.mass(),
        damping: model.damping().at_frequency(forcing.frequency()),
        stiffness: a
            .force_and_stiffness(a.reference_position(), 0.0)?
            .1
            .abs()
            .max(f64::MIN_POSITIVE),
        length_scale: a.support_length(),
    })
}

impl<F: SteadyFilms> HarmonicProblem for ElasticProblem<'_, F> {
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
        let (force, stiffness) = self.films.force_and_stiffness(d, self.drive.voltage(tau))?;
        Ok([force, stiffness])
    }
    fn stiffness_near(&self, mean: f64) -> f64 {
        let (lo, hi) = self.films.evaluable_travel();
        self.films
            .force_and_stiffness(mean.clamp(lo, hi), self.bias)
            .map_or(self.k0, |(_, k)| k)
            .abs()
            .max(f64::MIN_POSITIVE)
    }
}

impl<F: SteadyFilms> HarmonicModel for Model<F> {
    type Problem<'a>
        = ElasticProblem<'a, F>
    where
        F: 'a;

    fn problem(
        &self,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<ElasticProblem<'_, F>, AnalysisError> {
        ElasticProblem::new(self, forcing, period)
    }

    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError> {
        forcing.check_below_failure(self.films())
    }

    fn first_guess(
        &self,
        forcing: &SineForcing,
        harmonics: usize,
    ) -> Result<Vec<f64>, AnalysisError> {
        let mut c = vec![0.0; 2 * harmonics + 1];
        c[0] = forcing.rms_position(self.films())?;
        Ok(c)
    }
}

/// Newton's method of [`super::harmonic_balance_in`], without the orbit's extremes.
pub(crate) fn converge_in<F: SteadyFilms>(
    ws: &mut HarmonicWorkspace,
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &HarmonicOptions,
) -> Result<Converged, AnalysisError> {
    options.validate()?;
    check_workspace(ws, options.harmonics)?;
    converge_model(
        ws,
        model,
        forcing,
        guess,
        (options.tolerance, options.max_iterations),
    )
}

/// The orbit of converged coefficients: its extremes, residual on the fine grid and start.
pub(crate) fn orbit_of<F: SteadyFilms>(
    ws: &HarmonicWorkspace,
    model: &Model<F>,
    forcing: &SineForcing,
    converged: Converged,
) -> Result<HarmonicOrbit, AnalysisError> {
    let elastic = ElasticProblem::new(model, forcing, forcing.period())?;
    Ok(orbit(forcing, finish(ws, &elastic, converged)))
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
