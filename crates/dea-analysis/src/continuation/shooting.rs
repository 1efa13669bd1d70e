//! The actuator's periodic orbits as a shooting problem for continuation: u is the start
//! (D, Ḋ) scaled by L0 and L0·ω_ref, G(u, p) = P(u) − u for the period map P over one (or,
//! doubled, two) periods, and ∂G/∂u = M − I from the variational equations.

use std::f64::consts::TAU;

use dea_dynamics::{Model, RunStats, SolverOptions, flow_map};
use faer::Mat;
use serde::{Deserialize, Serialize};

use super::{BranchProblem, Evaluation, PeriodMap};
use crate::error::AnalysisError;
use crate::floquet::{Multiplier, multipliers};
use crate::forcing::Sine;
use crate::forcing::{SineDrive, SineForcing};

/// The drive parameter a branch is continued in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DriveParameter {
    /// The drive frequency f, in Hz.
    Frequency,
    /// The AC amplitude Φac, in V.
    Amplitude,
    /// The DC bias Φdc, in V. The orbit's period is 1/f throughout, also at Φdc = 0.
    Bias,
}

/// The drive of a branch: the drive and frequency it starts from, the parameter that varies,
/// and that parameter's scale (p = value / scale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveFamily {
    /// Φdc and Φac where they do not vary.
    pub drive: SineDrive,
    /// f where it does not vary, in Hz.
    pub frequency: f64,
    /// What varies.
    pub parameter: DriveParameter,
    /// The parameter's unit in the continuation (Hz or V): p = value / scale.
    pub scale: f64,
}

impl DriveFamily {
    /// The parameter's physical value at scaled p.
    #[must_use]
    pub fn value(&self, p: f64) -> f64 {
        p * self.scale
    }

    /// The scaled p of a physical value.
    #[must_use]
    pub fn scaled(&self, value: f64) -> f64 {
        value / self.scale
    }

    /// The forcing at scaled p.
    pub fn forcing(&self, p: f64) -> Result<SineForcing, AnalysisError> {
        let v = self.value(p);
        let (bias, amplitude, frequency) = match self.parameter {
            DriveParameter::Frequency => (self.drive.bias(), self.drive.amplitude(), v),
            DriveParameter::Amplitude => (self.drive.bias(), v, self.frequency),
            DriveParameter::Bias => (v, self.drive.amplitude(), self.frequency),
        };
        SineForcing::new(Sine {
            bias,
            amplitude,
            frequency,
        })
    }

    /// The period of the branch's orbits at scaled p: the forcing's, except in Φdc, where it
    /// is 1/f so that it does not jump at Φdc = 0.
    pub fn period(&self, p: f64) -> Result<f64, AnalysisError> {
        let forcing = self.forcing(p)?;
        Ok(match self.parameter {
            DriveParameter::Bias => 1.0 / forcing.frequency(),
            _ => forcing.period(),
        })
    }
}

/// The actuator's period map as a [`BranchProblem`].
#[derive(Debug, Clone)]
pub struct ShootingBranch<'m> {
    model: &'m Model,
    family: DriveFamily,
    periods: u32,
    solver: SolverOptions,
    l0: f64,
    vscale: f64,
    /// The monodromy matrix of the last evaluation and where it was taken.
    last: Option<(Vec<f64>, f64, [[f64; 2]; 2])>,
    /// The cost of the integrations so far.
    pub stats: RunStats,
}

impl<'m> ShootingBranch<'m> {
    /// The period map of `model` under the drive `family` over one period, integrated with
    /// `solver`; velocities are scaled by L0·2π·f at the family's frequency.
    pub fn new(
        model: &'m Model,
        family: DriveFamily,
        solver: SolverOptions,
    ) -> Result<Self, AnalysisError> {
        solver.validate()?;
        dea_numerics::check::positive("scale", family.scale)?;
        let l0 = model.actuator().geometry().support_length();
        let f = dea_numerics::check::positive("frequency", family.frequency)?;
        Ok(Self {
            model,
            family,
            periods: 1,
            solver,
            l0,
            vscale: l0 * TAU * f,
            last: None,
            stats: RunStats::default(),
        })
    }

    /// The drive family.
    #[must_use]
    pub fn family(&self) -> &DriveFamily {
        &self.family
    }

    /// How many periods the map spans (1, or 2 when doubled).
    #[must_use]
    pub fn periods(&self) -> u32 {
        self.periods
    }

    /// The physical start (D, Ḋ) of scaled unknowns u.
    #[must_use]
    pub fn state(&self, u: &[f64]) -> [f64; 2] {
        [u[0] * self.l0, u[1] * self.vscale]
    }

    /// The scaled unknowns of a physical start (D, Ḋ).
    #[must_use]
    pub fn unknowns(&self, x: [f64; 2]) -> Vec<f64> {
        vec![x[0] / self.l0, x[1] / self.vscale]
    }
}

impl ShootingBranch<'_> {
    /// G, ∂G/∂u and the monodromy matrix M at (u, p).
    fn map(&mut self, u: &[f64], p: f64) -> Result<(Evaluation, [[f64; 2]; 2]), AnalysisError> {
        let forcing = self.family.forcing(p)?;
        if self.family.parameter != DriveParameter::Frequency {
            forcing.check_below_failure(self.model)?;
        }
        let period = self.family.period(p)? * f64::from(self.periods);
        let x = self.state(u);
        let map = flow_map(
            self.model,
            &forcing.to_drive(),
            0.0,
            x,
            period,
            &self.solver,
        )?;
        self.stats = self.stats + map.stats;
        let j = map.jacobian;
        // G = S(P(x) − x) with S = diag(1/L0, 1/vscale); ∂G/∂u = S (M − I) S⁻¹.
        let s = [1.0 / self.l0, 1.0 / self.vscale];
        let inv = [self.l0, self.vscale];
        let residual = vec![(map.state[0] - x[0]) * s[0], (map.state[1] - x[1]) * s[1]];
        let jacobian = Mat::<f64>::from_fn(2, 2, |r, c| {
            s[r] * (j[r][c] - if r == c { 1.0 } else { 0.0 }) * inv[c]
        });
        self.last = Some((u.to_vec(), p, j));
        Ok((Evaluation { residual, jacobian }, j))
    }
}

impl BranchProblem for ShootingBranch<'_> {
    fn dimension(&self) -> usize {
        2
    }

    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        Ok(self.map(u, p)?.0)
    }

    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError> {
        #[allow(clippy::float_cmp)] // the same point, bit for bit, as the last evaluation
        let j = match &self.last {
            Some((lu, lp, j)) if lu.as_slice() == u && *lp == p => *j,
            _ => self.map(u, p)?.1,
        };
        Ok(multipliers(j).to_vec())
    }
}

impl PeriodMap for ShootingBranch<'_> {
    fn doubled(&self) -> Self {
        Self {
            periods: 2 * self.periods,
            last: None,
            stats: RunStats::default(),
            ..self.clone()
        }
    }
}
