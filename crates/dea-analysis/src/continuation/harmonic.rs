//! A film model's periodic orbits as a harmonic-balance problem for continuation: u is the
//! Fourier coefficients [a0, a1, b1, …] over L0, G(u, p) the residual's coefficients over
//! k0 L0 ([`crate::harmonic::problem`]), and the multipliers come from Hill's method
//! ([`crate::hill`]).

use dea_dynamics::Model;
use faer::Mat;

use super::shooting::{DriveFamily, DriveParameter};
use super::{BranchProblem, Evaluation};
use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::floquet::Multiplier;
use crate::forcing::SineForcing;
use crate::harmonic::problem::residual_and_jacobian;
use crate::harmonic::{
    Block, HarmonicModel, HarmonicOptions, HarmonicOrbit, HarmonicProblem, HarmonicWorkspace,
    Harmonics, harmonic_balance_in,
};
use crate::hill::hill_multipliers;

/// The harmonic-balance residual of a film model without internal states as a
/// [`BranchProblem`]: the actuator's by default, any [`HarmonicModel`] alike (the tests'
/// Duffing oscillator). Hill's multipliers are those of one degree of freedom.
pub struct HarmonicBranch<'m, M: HarmonicModel = Model> {
    model: &'m M,
    family: DriveFamily,
    ws: HarmonicWorkspace,
    l0: f64,
    k0: f64,
    /// The physical Jacobian and the block's terms of the last evaluation, and where.
    last: Option<(Vec<f64>, f64, Mat<f64>, Block)>,
    /// Evaluations of the force balance so far.
    pub force_evaluations: u64,
}

impl<M: HarmonicModel> std::fmt::Debug for HarmonicBranch<'_, M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HarmonicBranch")
            .field("family", &self.family)
            .field("harmonics", &self.ws.harmonics())
            .field("force_evaluations", &self.force_evaluations)
            .finish_non_exhaustive()
    }
}

impl<'m, M: HarmonicModel> HarmonicBranch<'m, M> {
    /// The balance of `model` under the drive `family` with `harmonics` harmonics, scaled by
    /// the model's length and stiffness scales at the family's own drive.
    pub fn new(
        model: &'m M,
        family: DriveFamily,
        harmonics: Harmonics,
    ) -> Result<Self, AnalysisError> {
        dea_numerics::check::positive("scale", family.scale)?;
        let value = match family.parameter {
            DriveParameter::Frequency => family.frequency,
            DriveParameter::Amplitude => family.drive.amplitude(),
            DriveParameter::Bias => family.drive.bias(),
        };
        let p = family.scaled(value);
        let problem = model.problem(&family.forcing(p)?, family.period(p)?)?;
        if !problem.flow_scales().is_empty() {
            return Err(dea_numerics::ParameterError::count(
                "internal states",
                problem.flow_scales().len(),
                "none: the continuation's Hill multipliers are those of one degree of freedom",
            )
            .into());
        }
        let block = problem.block();
        Ok(Self {
            model,
            family,
            ws: HarmonicWorkspace::new(harmonics)?,
            l0: block.length_scale,
            k0: block.stiffness,
            last: None,
            force_evaluations: 0,
        })
    }

    /// The drive family.
    #[must_use]
    pub fn family(&self) -> &DriveFamily {
        &self.family
    }

    /// H, the number of harmonics.
    #[must_use]
    pub fn harmonics(&self) -> usize {
        self.ws.harmonics()
    }

    /// The physical Fourier coefficients (m) of scaled unknowns u.
    #[must_use]
    pub fn coefficients(&self, u: &[f64]) -> Vec<f64> {
        u.iter().map(|x| x * self.l0).collect()
    }

    /// The scaled unknowns of physical Fourier coefficients (m).
    #[must_use]
    pub fn unknowns(&self, c: &[f64]) -> Vec<f64> {
        c.iter().map(|x| x / self.l0).collect()
    }

    /// G and the physical Jacobian at (u, p), with the block's terms there.
    fn residual(
        &mut self,
        u: &[f64],
        p: f64,
    ) -> Result<(Vec<f64>, Mat<f64>, Block), AnalysisError> {
        let forcing = self.family.forcing(p)?;
        if self.family.parameter != DriveParameter::Frequency {
            self.model.check_forcing(&forcing)?;
        }
        let period = self.family.period(p)?;
        let problem = self.model.problem(&forcing, period)?;
        let c = self.coefficients(u);
        let (res, jac, evaluations) =
            residual_and_jacobian(&mut self.ws, &problem, &c).map_err(|e| {
                AnalysisError::OrbitLeavesTravel {
                    frequency: forcing.frequency(),
                    cause: Box::new(e.into()),
                }
            })?;
        self.force_evaluations += evaluations;
        let scale = 1.0 / (self.k0 * self.l0);
        Ok((
            res.iter().map(|r| r * scale).collect(),
            jac,
            problem.block(),
        ))
    }
}

impl<F: SteadyFilms> HarmonicBranch<'_, Model<F>> {
    /// The harmonic-balance orbit under `forcing` from the coefficients `guess` (m; by default
    /// the equilibrium at the drive's root-mean-square voltage), solved in this branch's
    /// workspace, with its extremes and error estimate.
    pub fn orbit(
        &mut self,
        forcing: &SineForcing,
        guess: Option<&[f64]>,
        options: &HarmonicOptions,
    ) -> Result<HarmonicOrbit, AnalysisError> {
        harmonic_balance_in(&mut self.ws, self.model, forcing, guess, options)
    }
}

impl<M: HarmonicModel> BranchProblem for HarmonicBranch<'_, M> {
    fn dimension(&self) -> usize {
        2 * self.ws.harmonics() + 1
    }

    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        let (residual, jac, block) = self.residual(u, p)?;
        // ∂G/∂u = (1/(k0 L0)) J L0.
        let jacobian = Mat::<f64>::from_fn(jac.nrows(), jac.ncols(), |r, c| jac[(r, c)] / self.k0);
        self.last = Some((u.to_vec(), p, jac, block));
        Ok(Evaluation { residual, jacobian })
    }

    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError> {
        #[allow(clippy::float_cmp)] // the same point, bit for bit, as the last evaluation
        if let Some((lu, lp, jac, b)) = &self.last
            && lu.as_slice() == u
            && *lp == p
        {
            return hill_multipliers(jac, b.mass, b.damping, b.period);
        }
        let (_, jac, b) = self.residual(u, p)?;
        hill_multipliers(&jac, b.mass, b.damping, b.period)
    }
}
