//! Periodic orbits of viscous actuators by harmonic balance with the internal states.
//!
//! Every state is a truncated Fourier series of H harmonics of ω = 2π/T: the block's D and
//! each internal state z_i (4 a branch). Two kinds of residual are evaluated at the N samples
//! of the period and driven to zero in their first 2H + 1 Fourier coefficients:
//!
//! ```text
//! force:  M D̈ + ζ Ḋ + R(D, Φ) + B(D, z)          (N)
//! flow:   τβ (ż_i − r_i(D, z))                    (dimensionless, i in branch β)
//! ```
//!
//! The flow residual is scaled by its branch's relaxation time, so that its mean is about the
//! error of z's mean (∂r/∂z is of order 1/τβ) whatever τβ. Newton's method with a dense LU
//! (faer) on all (1 + 4 nβ)(2H + 1) coefficients; the Jacobian is exact: each block is the
//! projection of one time-domain derivative (∂R/∂D + ∂B/∂D, ∂B/∂z_i, τβ ∂r_i/∂D, τβ ∂r_i/∂z_j
//! within the film's pair) onto the basis, plus the linear parts, diagonal per harmonic. A
//! slow branch (τβ ≫ T) makes its flow rows nearly those of ż alone, whose mean row is
//! τβ ∂r/∂z: of order one, so the mean of z stays determined.
//!
//! **Error estimate.** On the workspace's grid eight times finer, the force residual plus the
//! force that the flow residual's z error makes (|∂B/∂z_i| |flow residual_i|, the z error
//! taken as the scaled residual itself), over the equilibrium spring's stiffness at the mean
//! (the branches only stiffen the film, so this over-estimates): an estimate of the error in
//! D, in m ([`ViscousHarmonicOrbit::error_estimate`]).
//!
//! **Stability.** Harmonic balance gives no multipliers of its own: one variational
//! integration over the period from the orbit's start ([`dea_dynamics::viscous_flow_map`],
//! the options' `stability_solver`) gives the monodromy matrix and its eigenvalues.

mod balance;

use dea_dynamics::{RunStats, SolverOptions, ViscousModel, viscous_flow_map};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use super::monodromy_moduli;
use crate::AnalysisError;
use crate::forcing::SineForcing;
use crate::harmonic::{
    Converged, HarmonicWorkspace, Harmonics, check_workspace, converge_model, finish,
};
pub use balance::ViscousProblem;
use balance::balance_of;

/// Options of viscous harmonic balance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViscousHarmonicOptions {
    /// H, the number of harmonics of every state (1 to 256).
    pub harmonics: Harmonics,
    /// Newton stops when the largest force coefficient of the residual is below this fraction
    /// of k0 L0 and the largest flow coefficient below it (dimensionless).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// The solver of the one variational integration that gives the Floquet multipliers. The
    /// default, rtol 1e-8 and atol 1e-14, decides stability whenever no multiplier's modulus
    /// is within about 1e-7 of 1 (a branch of τβ = 61 s at 25 Hz has 1 − 7e-4).
    pub stability_solver: SolverOptions,
}

impl Default for ViscousHarmonicOptions {
    fn default() -> Self {
        Self {
            harmonics: Harmonics::DEFAULT,
            tolerance: 1e-12,
            max_iterations: 40,
            stability_solver: SolverOptions {
                rtol: 1e-8,
                atol: 1e-14,
                ..SolverOptions::default()
            },
        }
    }
}

impl ViscousHarmonicOptions {
    /// Checks every option: a positive tolerance, at least one iteration, the stability
    /// solver (the harmonics are checked where they were made).
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::positive("tolerance", self.tolerance)?;
        check::at_least_one("max_iterations", self.max_iterations)?;
        self.stability_solver.validate()?;
        Ok(())
    }
}

/// A periodic orbit of a viscous actuator by harmonic balance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViscousHarmonicOrbit {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// The orbit's period, 1/f or 1/(2f) without bias, in s.
    pub period: f64,
    /// The Fourier coefficients [a0, a1, b1, …, aH, bH] of D (m), then of each internal state
    /// z_i in the order of [`dea_dynamics::ViscousModel`]'s state: blocks of 2H + 1.
    pub coefficients: Vec<f64>,
    /// Half the peak-to-peak of D, in m.
    pub amplitude: f64,
    /// The mean of D (a0), in m.
    pub mean: f64,
    /// The largest D over the period, in m.
    pub max: f64,
    /// The smallest D over the period, in m.
    pub min: f64,
    /// The state (D, Ḋ, z) at τ = 0.
    pub start: Vec<f64>,
    /// The moduli of the Floquet multipliers, largest first.
    pub multipliers: Vec<f64>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// The largest force residual on the fine grid, in N.
    pub residual_force: f64,
    /// An estimate of the error in D, in m (module docs).
    pub error_estimate: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Evaluations of the force balance with the branches.
    pub force_evaluations: u64,
    /// The cost of the stability integration.
    pub stats: RunStats,
}

impl ViscousHarmonicOrbit {
    /// H, the number of harmonics.
    #[must_use]
    pub fn harmonics(&self) -> usize {
        (self.coefficients.len() / (self.start.len() - 1) - 1) / 2
    }
}

/// The harmonic-balance orbit of `viscous` under `forcing`, from `guess` (the coefficients of
/// every state, as [`ViscousHarmonicOrbit::coefficients`]; by default the relaxed equilibrium
/// under the root-mean-square voltage with the branches relaxed there). Builds a workspace
/// for the call; [`viscous_harmonic_balance_in`] reuses one.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::viscous::{ViscousHarmonicOptions, viscous_harmonic_balance};
/// use dea_dynamics::{Model, ViscousModel};
/// use dea_material::viscous::vhb_4910_branches;
/// let v = ViscousModel::new(Model::paper(), vhb_4910_branches().to_vec())?;
/// let o = viscous_harmonic_balance(&v, &SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 30.0 })?, None, &ViscousHarmonicOptions::default())?;
/// assert!(o.stable && o.error_estimate < 1e-6 * o.amplitude);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn viscous_harmonic_balance(
    viscous: &ViscousModel,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &ViscousHarmonicOptions,
) -> Result<ViscousHarmonicOrbit, AnalysisError> {
    let mut ws = HarmonicWorkspace::new(options.harmonics)?;
    viscous_harmonic_balance_in(&mut ws, viscous, forcing, guess, options)
}

/// [`viscous_harmonic_balance`] in a workspace built for `options.harmonics`.
pub fn viscous_harmonic_balance_in(
    ws: &mut HarmonicWorkspace,
    viscous: &ViscousModel,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &ViscousHarmonicOptions,
) -> Result<ViscousHarmonicOrbit, AnalysisError> {
    let (c, iterations, evaluations) = converge(ws, viscous, forcing, guess, options)?;
    orbit_of(ws, viscous, forcing, c, iterations, evaluations, options)
}

/// Newton's method: the converged coefficients, the iterations and the force evaluations.
pub(super) fn converge(
    ws: &mut HarmonicWorkspace,
    viscous: &ViscousModel,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &ViscousHarmonicOptions,
) -> Result<(Vec<f64>, usize, u64), AnalysisError> {
    options.validate()?;
    check_workspace(ws, options.harmonics)?;
    let c = converge_model(
        ws,
        viscous,
        forcing,
        guess,
        (options.tolerance, options.max_iterations),
    )?;
    Ok((c.coefficients, c.iterations, c.force_evaluations))
}

/// The orbit of converged coefficients: extremes, error estimate, start and multipliers.
pub(super) fn orbit_of(
    ws: &HarmonicWorkspace,
    viscous: &ViscousModel,
    forcing: &SineForcing,
    c: Vec<f64>,
    iterations: usize,
    evaluations: u64,
    options: &ViscousHarmonicOptions,
) -> Result<ViscousHarmonicOrbit, AnalysisError> {
    let p = balance_of(viscous, forcing)?;
    let (frequency, period) = (forcing.frequency(), forcing.period());
    let s = finish(
        ws,
        &p,
        Converged {
            coefficients: c,
            iterations,
            force_evaluations: evaluations,
        },
    );
    // Where a sample of the fine grid cannot be evaluated the orbit leaves the travel between
    // the coarse samples.
    if let Some((_, e)) = s.unevaluated {
        return Err(AnalysisError::OrbitLeavesTravel {
            frequency,
            cause: Box::new(e.into()),
        });
    }
    let map = viscous_flow_map(
        viscous,
        &p.drive,
        0.0,
        &s.start,
        period,
        &options.stability_solver,
    )?;
    let multipliers = monodromy_moduli(&map.jacobian)?;
    Ok(ViscousHarmonicOrbit {
        frequency,
        period,
        amplitude: s.amplitude,
        mean: s.mean,
        max: s.max,
        min: s.min,
        start: s.start,
        stable: multipliers.first().is_some_and(|m| *m < 1.0),
        multipliers,
        residual_force: s.residual_force,
        error_estimate: s.error_estimate,
        iterations: s.iterations,
        force_evaluations: s.force_evaluations,
        stats: map.stats,
        coefficients: s.coefficients,
    })
}
