//! Periodic steady states by harmonic balance with alternating frequency–time (AFT).
//!
//! D(τ) over one forcing period T (1/f, or 1/(2f) without bias) is sought as a truncated
//! Fourier series with H harmonics of ω = 2π/T,
//!
//! ```text
//! D(τ) = a0 + Σ_{k=1..H} (a_k cos kωτ + b_k sin kωτ)
//! ```
//!
//! The residual M D̈ + ζ Ḋ + R(D, Φ(τ)) is evaluated at N equally spaced times (the Gent force
//! is not polynomial, so it is evaluated in time), transformed by FFT (rustfft), and its
//! first 2H + 1 Fourier coefficients are driven to zero by Newton's method with a dense LU
//! (faer). The Jacobian is exact: the linear terms are diagonal per harmonic, and the force's
//! part is the projection of ∂R/∂D(τ_j) onto the basis. N is the smallest power of two at
//! least 4H and 16, which keeps the aliasing of the force's higher harmonics below the
//! truncation error.
//!
//! **Error estimate.** The residual of the Fourier solution is evaluated on a grid eight times
//! finer than N; divided by the stiffness at the mean position it is an estimate, in m, of how
//! far the truncated series is from an exact orbit: [`HarmonicOrbit::error_estimate`].
//!
//! **Workspace.** The basis tables on both grids, the FFT plan and the buffers depend only on
//! H; a [`HarmonicWorkspace`] holds them, built once and passed by `&mut` to
//! [`harmonic_balance_in`], so a frequency response reuses them at every point.

use std::f64::consts::TAU;

use dea_dynamics::Model;
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineForcing;

mod balance;
mod elastic;
mod newton;
pub mod problem;
mod solution;
mod workspace;

pub(crate) use balance::project;
pub use elastic::ElasticProblem;
pub(crate) use elastic::{converge_in, film_block, orbit_of};
pub(crate) use problem::Converged;
pub use problem::{Block, HarmonicProblem, Rates};
pub use solution::{HarmonicModel, HarmonicSolution, harmonic_balance_of};
pub(crate) use solution::{converge_model, finish};
pub(crate) use workspace::Basis;
pub use workspace::HarmonicWorkspace;
pub(crate) use workspace::default_samples;

/// H, a number of harmonics for harmonic balance: 1 to [`Harmonics::MAX`], checked once where
/// it is made ([`Harmonics::new`], or when read from a file), so that every analysis that takes
/// one takes it as it is. It reads and writes as the bare number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "usize", into = "usize")]
pub struct Harmonics(usize);

impl Harmonics {
    /// The most harmonics a balance takes.
    pub const MAX: usize = 256;
    /// The harmonics of every analysis that is not told otherwise: 8.
    pub const DEFAULT: Self = Self(8);

    /// `n` harmonics.
    ///
    /// # Errors
    /// [`ParameterError`] naming `harmonics` where `n` is not between 1 and [`Harmonics::MAX`].
    ///
    /// ```
    /// use dea_analysis::harmonic::Harmonics;
    /// assert_eq!(Harmonics::new(32).unwrap().get(), 32);
    /// assert_eq!(Harmonics::new(0).unwrap_err().name, "harmonics");
    /// ```
    pub fn new(n: usize) -> Result<Self, ParameterError> {
        check::count("harmonics", n, 1, Self::MAX, "between 1 and 256").map(Self)
    }

    /// The number.
    #[must_use]
    pub fn get(self) -> usize {
        self.0
    }

    /// `n` harmonics that the crate has already checked: a rung of its ladder (where a
    /// constant out of range does not compile) or a method's harmonics passed on as a number.
    pub(crate) const fn trusted(n: usize) -> Self {
        assert!(n >= 1 && n <= Self::MAX, "harmonics between 1 and 256");
        Self(n)
    }
}

impl Default for Harmonics {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl TryFrom<usize> for Harmonics {
    type Error = ParameterError;
    fn try_from(n: usize) -> Result<Self, ParameterError> {
        Self::new(n)
    }
}

impl From<Harmonics> for usize {
    fn from(h: Harmonics) -> usize {
        h.0
    }
}

impl std::fmt::Display for Harmonics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// Options of harmonic balance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HarmonicOptions {
    /// H, the number of harmonics.
    pub harmonics: Harmonics,
    /// Newton stops when the largest Fourier coefficient of the residual is below this
    /// fraction of k0 L0 (k0 the stiffness at D0, L0 the support length).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
}

impl HarmonicOptions {
    /// Checks every option: a positive tolerance, at least one iteration (the harmonics are
    /// checked where they were made).
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::positive("tolerance", self.tolerance)?;
        check::at_least_one("max_iterations", self.max_iterations)?;
        Ok(())
    }
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        Self {
            harmonics: Harmonics::DEFAULT,
            tolerance: 1e-12,
            max_iterations: 40,
        }
    }
}

/// A periodic steady state by harmonic balance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicOrbit {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// The orbit's period, in s.
    pub period: f64,
    /// [a0, a1, b1, ..., aH, bH], in m.
    pub coefficients: Vec<f64>,
    /// Half the peak-to-peak of D, in m.
    pub amplitude: f64,
    /// The mean of D (a0), in m.
    pub mean: f64,
    /// The largest D over the period, in m.
    pub max: f64,
    /// The smallest D over the period, in m.
    pub min: f64,
    /// (D, Ḋ) at τ = 0, in m and m/s: a starting point for shooting.
    pub start: [f64; 2],
    /// The largest residual force on the fine grid, in N.
    pub residual_force: f64,
    /// The residual force over the stiffness at the mean: an estimate of the error in D, in m.
    pub error_estimate: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Evaluations of the force balance.
    pub force_evaluations: u64,
}

impl HarmonicOrbit {
    /// D at time `time` (s) of the orbit, from its Fourier series, in m.
    #[must_use]
    pub fn position_at(&self, time: f64) -> f64 {
        series_at(
            &self.coefficients,
            std::f64::consts::TAU / self.period,
            time,
        )[0]
    }

    /// (D, Ḋ) at time `time` (s) of the orbit, from its Fourier series, in m and m/s.
    #[must_use]
    pub fn state_at(&self, time: f64) -> [f64; 2] {
        let [d, v, _] = series_at(
            &self.coefficients,
            std::f64::consts::TAU / self.period,
            time,
        );
        [d, v]
    }
}

/// The harmonic-balance orbit of `model` under a sine `forcing`, starting from `guess`
/// (2H + 1 coefficients; by default the equilibrium at the drive's root-mean-square voltage).
/// Builds a workspace for the call; [`harmonic_balance_in`] reuses one.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::harmonic::{harmonic_balance, HarmonicOptions};
/// use dea_dynamics::{Actuator, Drive, DynamicsError, Model};
/// let forcing = SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 })?;
/// let o = harmonic_balance(&Model::paper(), &forcing, None, &HarmonicOptions::default())?;
/// assert!(o.error_estimate < 1e-6 * o.amplitude);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn harmonic_balance<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &HarmonicOptions,
) -> Result<HarmonicOrbit, AnalysisError> {
    let mut ws = HarmonicWorkspace::new(options.harmonics)?;
    harmonic_balance_in(&mut ws, model, forcing, guess, options)
}

/// [`harmonic_balance`] in a workspace built for `options.harmonics`.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::harmonic::{harmonic_balance_in, HarmonicOptions, HarmonicWorkspace};
/// use dea_dynamics::{Actuator, Drive, DynamicsError, Model};
/// let options = HarmonicOptions::default();
/// let mut ws = HarmonicWorkspace::new(options.harmonics)?;
/// let drive = SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 })?;
/// let mut guess: Option<Vec<f64>> = None;
/// for f in [23.0, 23.5, 24.0] {
///     let o = harmonic_balance_in(&mut ws, &Model::paper(), &drive.at(f)?, guess.as_deref(), &options)?;
///     assert!(o.error_estimate < 1e-6 * o.amplitude);
///     guess = Some(o.coefficients);
/// }
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn harmonic_balance_in<F: SteadyFilms>(
    ws: &mut HarmonicWorkspace,
    model: &Model<F>,
    forcing: &SineForcing,
    guess: Option<&[f64]>,
    options: &HarmonicOptions,
) -> Result<HarmonicOrbit, AnalysisError> {
    let converged = converge_in(ws, model, forcing, guess, options)?;
    orbit_of(ws, model, forcing, converged)
}

/// Checks that `ws` was built for `harmonics`.
pub(crate) fn check_workspace(
    ws: &HarmonicWorkspace,
    harmonics: Harmonics,
) -> Result<(), AnalysisError> {
    if ws.harmonics() == harmonics.get() {
        Ok(())
    } else {
        Err(ParameterError::count(
            "harmonics",
            harmonics.get(),
            "equal to the workspace's number of harmonics",
        )
        .into())
    }
}

/// The largest and smallest D of the series `c` over its period (s): every local extreme of the
/// workspace's fine grid, polished by Newton's method on Ḋ(τ) = 0 with the series' exact
/// derivatives.
pub(crate) fn series_extremes(ws: &HarmonicWorkspace, c: &[f64], period: f64) -> (f64, f64) {
    let omega = TAU / period;
    let nf = ws.fine.n;
    let ds: Vec<f64> = (0..nf).map(|j| ws.fine.state(c, omega, j)[0]).collect();
    #[allow(clippy::cast_precision_loss)]
    let nfine = nf as f64;
    #[allow(clippy::cast_precision_loss)]
    let polish = |j: usize| -> f64 {
        let mut tau = period * j as f64 / nfine;
        for _ in 0..8 {
            let [_, v, acc] = series_at(c, omega, tau);
            if acc == 0.0 {
                break;
            }
            let step = v / acc;
            // Stay within one fine-grid interval of the sample.
            tau -= step.clamp(-period / nfine, period / nfine);
        }
        series_at(c, omega, tau)[0]
    };
    // Not only the largest sample: a response with two nearly equal peaks a period (a small
    // bias) can hide the higher one between samples.
    let (mut max, mut min) = (f64::MIN, f64::MAX);
    for j in 0..nf {
        let (p, d, q) = (ds[(j + nf - 1) % nf], ds[j], ds[(j + 1) % nf]);
        if d >= p && d >= q {
            max = max.max(polish(j).max(d));
        }
        if d <= p && d <= q {
            min = min.min(polish(j).min(d));
        }
    }
    (max, min)
}

/// Half the peak-to-peak of the series `c` over the workspace's N samples, in m: the amplitude
/// to within the sampling, without the extremes' polishing.
pub(crate) fn sampled_amplitude(ws: &HarmonicWorkspace, c: &[f64]) -> f64 {
    let (max, min) = (0..ws.coarse.n)
        .map(|j| ws.coarse.state(c, 1.0, j)[0])
        .fold((f64::MIN, f64::MAX), |(hi, lo), d| (hi.max(d), lo.min(d)));
    0.5 * (max - min)
}

/// (D, Ḋ, D̈) of the series at any τ. sin kωτ and cos kωτ come from one `sin_cos` by the
/// angle-addition recurrence (its error grows like k ε, below 1e-13 for H ≤ 256).
fn series_at(c: &[f64], omega: f64, tau: f64) -> [f64; 3] {
    let (mut d, mut v, mut a) = (c[0], 0.0, 0.0);
    let (s1, c1) = (omega * tau).sin_cos();
    let (mut sk, mut ck) = (s1, c1);
    for k in 1..=(c.len() - 1) / 2 {
        #[allow(clippy::cast_precision_loss)]
        let kw = k as f64 * omega;
        if k > 1 {
            (sk, ck) = (sk * c1 + ck * s1, ck * c1 - sk * s1);
        }
        let (ak, bk) = (c[2 * k - 1], c[2 * k]);
        d += ak * ck + bk * sk;
        v += kw * (bk * ck - ak * sk);
        a -= kw * kw * (ak * ck + bk * sk);
    }
    [d, v, a]
}
