//! Pseudo-arclength continuation of periodic orbits, with their stability and special points.
//!
//! A branch of periodic orbits is the solution curve of G(u, p) = 0, u the orbit's unknowns
//! (the start of a shooting orbit, or its Fourier coefficients) and p one drive parameter (the
//! frequency, Φac or Φdc). Parametrised by its arclength s, the curve passes folds where p
//! turns back, which a sweep in p cannot. Each step (Keller's method):
//!
//! 1. **predict** along the unit tangent t: z = z_k + h t (z = (u, p));
//! 2. **correct** by Newton's method on G(z) = 0 together with t · (z − z_pred) = 0, whose
//!    bordered Jacobian `[[G_u, G_p], [tᵀ]]` stays regular at a fold;
//! 3. the new **tangent** solves `[[G_u, G_p], [t_kᵀ]] t = (0, 1)`, normalised, so it keeps
//!    the branch's orientation through a fold;
//! 4. **step control**: the step grows by 1.5 after a corrector that needed two iterations or
//!    fewer, shrinks by 0.7 after five or more, and is halved and retried when the corrector
//!    fails or the tangent turns by more than [`ContinuationOptions::max_turn`].
//!
//! G_p comes from a forward difference (one extra evaluation per point); G_u from the problem.
//!
//! **Special points** are where a test function changes sign between two points, located by
//! the Illinois method on the arclength between them ([`detect`]):
//! - a **fold** (saddle-node, a multiplier through +1): the tangent's p-component;
//! - **period doubling** (a multiplier through −1): Re Π(μᵢ + 1) = det(M + I);
//! - **Neimark–Sacker** (a complex pair through the unit circle): Re Π_{i<j}(μᵢμⱼ − 1), counted
//!   only where the crossing pair is complex (otherwise it is a neutral saddle). A damped
//!   one-degree-of-freedom oscillator has none: its multipliers' product is below 1.
//!
//! At a period doubling, [`switch_to_doubled`] follows the orbit of twice the period that
//! bifurcates there: it starts from the point along the multiplier −1's eigenvector.
//!
//! The problems live beside this module: [`shooting::ShootingBranch`] and
//! [`harmonic::HarmonicBranch`] for the actuator; any other system (the tests' Duffing and
//! Mathieu oscillators) implements [`BranchProblem`] and goes through the same code.

mod arclength;
pub mod detect;
pub mod harmonic;
pub mod shooting;
mod switch;
mod tracer;

use dea_numerics::check;
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::floquet::Multiplier;

pub use arclength::{continue_branch, point_along};
pub use switch::switch_to_doubled;

/// A system whose periodic orbits are continued: the residual G(u, p) of an orbit with
/// unknowns u at parameter p, both scaled by the problem to order one.
pub trait BranchProblem {
    /// The number of unknowns, the length of u.
    fn dimension(&self) -> usize;

    /// G(u, p) (length [`Self::dimension`]) and ∂G/∂u. An error means there is no orbit
    /// near (u, p) that this problem can evaluate (the cycle leaves the travel, a solver
    /// failed); the continuation takes a shorter step.
    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError>;

    /// The Floquet multipliers of the orbit at (u, p), a solution, called right after the
    /// corrector's last evaluation there.
    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError>;
}

/// A shooting problem: G(u, p) = P(u) − u for the period map P, so its multipliers are the
/// eigenvalues of ∂G/∂u + I, and an orbit of twice the period is a fixed point of P∘P.
pub trait PeriodMap: BranchProblem + Sized {
    /// The same system with the period map over twice the period.
    fn doubled(&self) -> Self;
}

/// The residual of a problem and its Jacobian in u.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// G(u, p).
    pub residual: Vec<f64>,
    /// ∂G/∂u, square of the problem's dimension.
    pub jacobian: Mat<f64>,
}

/// Options of a continuation, in the problem's scaled units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContinuationOptions {
    /// The first step's arclength.
    pub initial_step: f64,
    /// The shortest step: a corrector that fails at this step ends the branch.
    pub min_step: f64,
    /// The longest step.
    pub max_step: f64,
    /// The most points on a branch.
    pub max_points: usize,
    /// The corrector stops when the largest |G| is below this.
    pub tolerance: f64,
    /// Newton iterations of the corrector.
    pub max_iterations: usize,
    /// The largest angle (rad) between successive tangents; a larger turn halves the step, so
    /// that a fold is passed in small steps and the corrector does not jump between branches.
    pub max_turn: f64,
    /// Special points are located to this arclength.
    pub locate_tolerance: f64,
    /// A Neimark–Sacker test whose magnitude stays below this at both ends is a conservative
    /// system's pair on the unit circle, not a crossing.
    pub neutral_tolerance: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            initial_step: 0.01,
            min_step: 1e-7,
            max_step: 0.05,
            max_points: 5000,
            tolerance: 1e-10,
            max_iterations: 8,
            max_turn: 0.2,
            locate_tolerance: 1e-7,
            neutral_tolerance: 1e-9,
        }
    }
}

impl ContinuationOptions {
    /// Checks every option: positive steps with min ≤ initial ≤ max, at least two points, a
    /// positive tolerance, at least one iteration, a turn in (0, π/2) and positive location
    /// and neutral tolerances.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::positive("min_step", self.min_step)?;
        check::positive("initial_step", self.initial_step)?;
        check::positive("max_step", self.max_step)?;
        if self.initial_step < self.min_step {
            return Err(dea_numerics::ParameterError::new(
                "initial_step",
                self.initial_step,
                "at least min_step",
            )
            .into());
        }
        if self.max_step < self.initial_step {
            return Err(dea_numerics::ParameterError::new(
                "max_step",
                self.max_step,
                "at least initial_step",
            )
            .into());
        }
        check::count("max_points", self.max_points, 2, usize::MAX, "at least 2")?;
        check::positive("tolerance", self.tolerance)?;
        check::at_least_one("max_iterations", self.max_iterations)?;
        check::positive("max_turn", self.max_turn)?;
        if self.max_turn >= std::f64::consts::FRAC_PI_2 {
            return Err(
                dea_numerics::ParameterError::new("max_turn", self.max_turn, "below π/2").into(),
            );
        }
        check::positive("locate_tolerance", self.locate_tolerance)?;
        check::positive("neutral_tolerance", self.neutral_tolerance)?;
        Ok(())
    }
}

/// Where a branch starts and which way it goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// A guess of the orbit's unknowns at `parameter`; corrected at fixed p first.
    pub state: Vec<f64>,
    /// The starting parameter, inside the branch's range.
    pub parameter: f64,
    /// Whether the branch sets off towards larger p.
    pub increasing: bool,
}

/// A point of a branch: an orbit with its tangent and stability.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// The parameter p (scaled).
    pub parameter: f64,
    /// The orbit's unknowns u (scaled).
    pub state: Vec<f64>,
    /// The unit tangent (du/ds, dp/ds) in the branch's direction.
    pub tangent: Vec<f64>,
    /// The Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// The arclength from the branch's start.
    pub arclength: f64,
}

/// The kind of a special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpecialKind {
    /// The branch turns back in p; a multiplier passes through +1.
    Fold,
    /// A multiplier passes through −1; an orbit of twice the period bifurcates.
    PeriodDoubling,
    /// A complex pair of multipliers passes through the unit circle.
    NeimarkSacker,
}

impl SpecialKind {
    /// The kind's name in JSON and CSV: `fold`, `period-doubling`, `neimark-sacker`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Fold => "fold",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
        }
    }
}

/// A located special point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecialPoint {
    /// What happens there.
    pub kind: SpecialKind,
    /// The orbit there, with its tangent and multipliers.
    pub point: BranchPoint,
    /// The index of the branch point before it.
    pub after: usize,
}

/// Why a branch stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum BranchEnd {
    /// The branch reached an end of its parameter range; its last point lies on it.
    Bound {
        /// The end reached.
        parameter: f64,
    },
    /// The branch has [`ContinuationOptions::max_points`] points.
    MaxPoints,
    /// The corrector failed at the shortest step.
    Stopped {
        /// The parameter of the last point.
        parameter: f64,
        /// What the last attempt met (a cycle leaving the travel, no convergence).
        message: String,
    },
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// The points in branch order.
    pub points: Vec<BranchPoint>,
    /// The special points in branch order.
    pub special: Vec<SpecialPoint>,
    /// Why the branch stopped.
    pub end: BranchEnd,
    /// The error of the last failed attempt when the branch stopped early
    /// ([`BranchEnd::Stopped`]), as a typed value.
    #[serde(skip)]
    pub stop: Option<AnalysisError>,
    /// Evaluations of the problem.
    pub evaluations: usize,
}
