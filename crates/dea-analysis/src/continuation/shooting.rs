//! A film model's periodic orbits as a shooting problem for continuation: u is the start
//! scaled state by state (the actuator's (D, Ḋ) by L0 and L0·2πf), G(u, p) = P(u) − u for the
//! period map P over one (or, doubled, two) periods, and ∂G/∂u = M − I from the variational
//! equations.

use dea_dynamics::{Model, RunStats, SolverOptions};
use faer::Mat;
use serde::{Deserialize, Serialize};

use super::{BranchProblem, Evaluation, PeriodMap};
use crate::error::AnalysisError;
use crate::floquet::{Multiplier, multipliers};
use crate::forcing::Sine;
use crate::forcing::{SineDrive, SineForcing};
use crate::periodic::PeriodicModel;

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
        self.period_of(p, SineForcing::period)
    }

    /// [`DriveFamily::period`] for a model whose orbits under a forcing take `own` (1/f for a
    /// circuit's even without a bias).
    pub fn period_of(
        &self,
        p: f64,
        own: impl FnOnce(&SineForcing) -> f64,
    ) -> Result<f64, AnalysisError> {
        let forcing = self.forcing(p)?;
        Ok(match self.parameter {
            DriveParameter::Bias => 1.0 / forcing.frequency(),
            _ => own(&forcing),
        })
    }
}

/// A film model's period map as a [`BranchProblem`]: the actuator's by default, any
/// [`PeriodicModel`] (the viscous film, the tests' reference oscillators) alike.
pub struct ShootingBranch<'m, M: PeriodicModel = Model> {
    model: &'m M,
    family: DriveFamily,
    periods: u32,
    solver: SolverOptions,
    /// Each state's unit in u: the model's residual scale at the period 1/f of the family's
    /// frequency.
    scales: Vec<f64>,
    /// The monodromy matrix of the last evaluation and where it was taken.
    last: Option<(Vec<f64>, f64, Vec<Vec<f64>>)>,
    /// The cost of the integrations so far.
    pub stats: RunStats,
}

impl<M: PeriodicModel> Clone for ShootingBranch<'_, M> {
    fn clone(&self) -> Self {
        Self {
            model: self.model,
            family: self.family,
            periods: self.periods,
            solver: self.solver,
            scales: self.scales.clone(),
            last: self.last.clone(),
            stats: self.stats,
        }
    }
}

impl<M: PeriodicModel> std::fmt::Debug for ShootingBranch<'_, M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShootingBranch")
            .field("family", &self.family)
            .field("periods", &self.periods)
            .field("scales", &self.scales)
            .finish_non_exhaustive()
    }
}

impl<'m, M: PeriodicModel> ShootingBranch<'m, M> {
    /// The period map of `model` under the drive `family` over one period, integrated with
    /// `solver`; each state is scaled by the model's residual scale at the period 1/f of the
    /// family's frequency (L0 and L0·2π·f for the actuator).
    pub fn new(
        model: &'m M,
        family: DriveFamily,
        solver: SolverOptions,
    ) -> Result<Self, AnalysisError> {
        solver.validate()?;
        dea_numerics::check::positive("scale", family.scale)?;
        let f = dea_numerics::check::positive("frequency", family.frequency)?;
        Ok(Self {
            model,
            family,
            periods: 1,
            solver,
            scales: (0..model.states())
                .map(|i| model.scale(i, 1.0 / f))
                .collect(),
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

    /// The physical start (D, Ḋ, …) of scaled unknowns u.
    #[must_use]
    pub fn state(&self, u: &[f64]) -> Vec<f64> {
        u.iter().zip(&self.scales).map(|(u, s)| u * s).collect()
    }

    /// The scaled unknowns of a physical start (D, Ḋ, …).
    #[must_use]
    pub fn unknowns(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(&self.scales).map(|(x, s)| x / s).collect()
    }

    /// G, ∂G/∂u and the monodromy matrix M at (u, p).
    fn map(&mut self, u: &[f64], p: f64) -> Result<(Evaluation, Vec<Vec<f64>>), AnalysisError> {
        let forcing = self.family.forcing(p)?;
        if self.family.parameter != DriveParameter::Frequency {
            self.model.check_forcing(&forcing)?;
        }
        let period = self.family.period_of(p, |f| self.model.period(f))? * f64::from(self.periods);
        let x = self.state(u);
        let map = self
            .model
            .period_map(&forcing.to_drive(), &x, period, &self.solver)?;
        self.stats = self.stats + map.stats;
        let j = map.jacobian;
        // G = S⁻¹(P(x) − x) with S = diag(scales); ∂G/∂u = S⁻¹ (M − I) S.
        let s = &self.scales;
        let residual = (0..x.len())
            .map(|i| (map.state[i] - x[i]) * (1.0 / s[i]))
            .collect();
        let jacobian = Mat::<f64>::from_fn(x.len(), x.len(), |r, c| {
            (1.0 / s[r]) * (j[r][c] - if r == c { 1.0 } else { 0.0 }) * s[c]
        });
        self.last = Some((u.to_vec(), p, j.clone()));
        Ok((Evaluation { residual, jacobian }, j))
    }
}

impl<M: PeriodicModel> BranchProblem for ShootingBranch<'_, M> {
    fn dimension(&self) -> usize {
        self.scales.len()
    }

    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        Ok(self.map(u, p)?.0)
    }

    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError> {
        #[allow(clippy::float_cmp)] // the same point, bit for bit, as the last evaluation
        let j = match &self.last {
            Some((lu, lp, j)) if lu.as_slice() == u && *lp == p => j.clone(),
            _ => self.map(u, p)?.1,
        };
        eigenvalues(&j)
    }
}

impl<M: PeriodicModel> PeriodMap for ShootingBranch<'_, M> {
    fn doubled(&self) -> Self {
        Self {
            periods: 2 * self.periods,
            last: None,
            stats: RunStats::default(),
            ..self.clone()
        }
    }
}

/// The eigenvalues of a monodromy matrix (rows), largest modulus first: in closed form for
/// two states, by faer's eigen-solver for more.
fn eigenvalues(j: &[Vec<f64>]) -> Result<Vec<Multiplier>, AnalysisError> {
    let n = j.len();
    if n == 2 {
        return Ok(multipliers([[j[0][0], j[0][1]], [j[1][0], j[1][1]]]).to_vec());
    }
    let m = Mat::<f64>::from_fn(n, n, |r, c| j[r][c]);
    let mut out: Vec<Multiplier> = m
        .eigenvalues()
        .map_err(|_| AnalysisError::ViscousEigenvalues { size: n })?
        .iter()
        .map(|c| Multiplier { re: c.re, im: c.im })
        .collect();
    out.sort_by(|p, q| q.modulus().total_cmp(&p.modulus()));
    Ok(out)
}
