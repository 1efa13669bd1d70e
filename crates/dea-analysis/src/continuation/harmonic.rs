//! The actuator's periodic orbits as a harmonic-balance problem for continuation: u is the
//! Fourier coefficients [a0, a1, b1, …] over L0, G(u, p) the residual's coefficients over
//! k0 L0 ([`crate::harmonic`]), and the multipliers come from Hill's method ([`crate::hill`]).

use dea_dynamics::Model;
use faer::Mat;

use super::shooting::{DriveFamily, DriveParameter};
use super::{BranchProblem, Evaluation};
use crate::error::AnalysisError;
use crate::floquet::Multiplier;
use crate::forcing::SineForcing;
use crate::harmonic::problem::residual_and_jacobian;
use crate::harmonic::{
    ElasticProblem, HarmonicOptions, HarmonicOrbit, HarmonicWorkspace, Harmonics,
    harmonic_balance_in,
};
use crate::hill::hill_multipliers;

/// The harmonic-balance residual of the actuator as a [`BranchProblem`].
#[derive(Debug)]
pub struct HarmonicBranch<'m> {
    model: &'m Model,
    family: DriveFamily,
    ws: HarmonicWorkspace,
    l0: f64,
    k0: f64,
    /// The physical Jacobian, mass, damping and period of the last evaluation, and where.
    last: Option<(Vec<f64>, f64, Mat<f64>, f64)>,
    /// Evaluations of the force balance so far.
    pub force_evaluations: u64,
}

impl<'m> HarmonicBranch<'m> {
    /// The balance of `model` under the drive `family` with `harmonics` harmonics.
    pub fn new(
        model: &'m Model,
        family: DriveFamily,
        harmonics: Harmonics,
    ) -> Result<Self, AnalysisError> {
        dea_numerics::check::positive("scale", family.scale)?;
        let a = model.actuator();
        let k0 = a
            .stiffness(a.reference_position(), 0.0)?
            .abs()
            .max(f64::MIN_POSITIVE);
        Ok(Self {
            model,
            family,
            ws: HarmonicWorkspace::new(harmonics)?,
            l0: a.geometry().support_length(),
            k0,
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

    /// G and the physical Jacobian at (u, p), with the damping and period there.
    fn residual(&mut self, u: &[f64], p: f64) -> Result<(Vec<f64>, Mat<f64>, f64), AnalysisError> {
        let forcing = self.family.forcing(p)?;
        if self.family.parameter != DriveParameter::Frequency {
            forcing.check_below_failure(self.model)?;
        }
        let period = self.family.period(p)?;
        let problem = ElasticProblem::new(self.model, &forcing, period)?;
        let c = self.coefficients(u);
        let (res, jac, evaluations) =
            residual_and_jacobian(&mut self.ws, &problem, &c).map_err(|e| {
                AnalysisError::OrbitLeavesTravel {
                    frequency: forcing.frequency(),
                    cause: Box::new(e.into()),
                }
            })?;
        self.force_evaluations += evaluations;
        let damping = self.model.damping().at_frequency(forcing.frequency());
        let scale = 1.0 / (self.k0 * self.l0);
        Ok((res.iter().map(|r| r * scale).collect(), jac, damping))
    }
}

impl BranchProblem for HarmonicBranch<'_> {
    fn dimension(&self) -> usize {
        2 * self.ws.harmonics() + 1
    }

    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        let (residual, jac, zeta) = self.residual(u, p)?;
        // ∂G/∂u = (1/(k0 L0)) J L0.
        let jacobian = Mat::<f64>::from_fn(jac.nrows(), jac.ncols(), |r, c| jac[(r, c)] / self.k0);
        self.last = Some((u.to_vec(), p, jac, zeta));
        Ok(Evaluation { residual, jacobian })
    }

    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError> {
        let period = self.family.period(p)?;
        #[allow(clippy::float_cmp)] // the same point, bit for bit, as the last evaluation
        if let Some((lu, lp, jac, zeta)) = &self.last
            && lu.as_slice() == u
            && *lp == p
        {
            return hill_multipliers(jac, self.model.mass(), *zeta, period);
        }
        let (_, jac, zeta) = self.residual(u, p)?;
        hill_multipliers(&jac, self.model.mass(), zeta, period)
    }
}
