//! What the crate's integrators ([`crate::rk8`], [`crate::bdf`], [`crate::switch`]) share:
//! the system they integrate ([`Ode`]), their settings and results, the sampler protocol, the
//! first step, and events located on a step's interpolant.

/// A sampler, as the integrators call it: after each accepted step, with the time reached and
/// an interpolant valid over the step up to it. The integrators do not call it at the start:
/// the caller has the initial state. A sampler that wants a value at some time τ in the step calls
/// the interpolant at τ; the dense output is built only in the steps where it is called.
pub type Sampler<'s, const N: usize> = dyn FnMut(f64, &mut dyn FnMut(f64) -> [f64; N]) + 's;

/// A system that the crate's integrators solve: x′ = f(t, x), with root functions that stop a
/// run where one of them reaches zero from above.
pub trait Ode<const N: usize> {
    /// f(t, x).
    fn derivative(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]);
    /// The root functions at (t, x), `g.len()` of them, each positive while the run may go on.
    fn roots(&self, t: f64, x: &[f64; N], g: &mut [f64]);
    /// [`Ode::roots`], except that a root function the system can show to be positive at
    /// (t, x) more cheaply than it can evaluate it may be given as [`UNSEEN`]. The
    /// integrators watch each step's end with this, and work an unseen value out only in a
    /// step at whose end that root function has reached zero (see `after_step`).
    fn screened_roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        self.roots(t, x, g);
    }
    /// True once a derivative could not be evaluated: the run stops after the step.
    fn failed(&self) -> bool;
    /// Fills `j` with the leading `j.len()` (at most N) columns of ∂f/∂x at (t, x), `j[c]` =
    /// ∂f/∂x_c, and returns true; or returns false where the system has no Jacobian (DOP853's
    /// step is then not capped for stability; BDF cannot go on). The integrators ask for all N
    /// columns (BDF's Newton) or for the [`Ode::spectral_states`] leading ones (the
    /// eigenvalue tests). `j` is on the heap ([`columns`]): N × N grows with the model.
    fn jacobian(&self, t: f64, x: &[f64; N], j: &mut [[f64; N]]) -> bool {
        let _ = (t, x, j);
        false
    }
    /// The number k of leading states whose k × k block of the Jacobian has every eigenvalue
    /// of the whole Jacobian among its own: N, or for a system carried with its variational
    /// equations the base system's states (the Jacobian is block triangular with that block
    /// on its diagonal, so the rest of its spectrum repeats the block's). The step caps and
    /// the stiffness tests work on that block alone.
    fn spectral_states(&self) -> usize {
        N
    }
}

/// `k` zeroed columns of N entries on the heap: Jacobians and iteration matrices, whose N × N
/// entries grow with the model (a variational system of six Maxwell branches has N = 702, a
/// 3.9 MB matrix that a 2 MiB thread's stack cannot hold).
pub fn columns<const N: usize>(k: usize) -> Vec<[f64; N]> {
    vec![[0.0; N]; k]
}

/// Copies the leading `j.len()` columns of the small matrix `all` into `j`: an
/// [`Ode::jacobian`] whose Jacobian is known whole.
#[cfg(test)]
pub(crate) fn leading<const N: usize>(j: &mut [[f64; N]], all: [[f64; N]; N]) {
    let k = j.len();
    j.copy_from_slice(&all[..k]);
}

/// An integrator's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The relative tolerance of the local error, per state.
    pub rtol: f64,
    /// The absolute tolerance of the local error, per state.
    pub atol: f64,
    /// The largest number of steps, accepted and rejected.
    pub max_steps: usize,
    /// How many of [`Ode::roots`] to watch (at most [`MAX_ROOTS`]); 0 watches none.
    pub roots: usize,
    /// The run pauses ([`End::Paused`]) after this many accepted steps; `usize::MAX` runs
    /// to the end.
    pub pause_after: usize,
}

impl Default for Settings {
    /// rtol 10⁻⁶, atol 10⁻⁹, 10⁶ steps, no roots watched, no pause.
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            max_steps: 1_000_000,
            roots: 0,
            pause_after: usize::MAX,
        }
    }
}

impl Settings {
    /// Checks the settings and the span of a run from `t0` to `t_end`.
    ///
    /// # Errors
    /// [`StepError::Invalid`] naming the first setting that is out of range: a tolerance
    /// that is not positive and finite (rtol may not reach 1), more roots than
    /// [`MAX_ROOTS`], or a span that is not finite and forward.
    pub fn check(&self, t0: f64, t_end: f64) -> Result<(), StepError> {
        let invalid = |name, value| Err(StepError::Invalid { name, value });
        if !(self.rtol > 0.0 && self.rtol < 1.0) {
            return invalid("rtol", self.rtol);
        }
        if !(self.atol > 0.0 && self.atol.is_finite()) {
            return invalid("atol", self.atol);
        }
        #[allow(clippy::cast_precision_loss, reason = "a count, named in a message")]
        if self.roots > MAX_ROOTS {
            return invalid("roots", self.roots as f64);
        }
        if !t0.is_finite() {
            return invalid("t0", t0);
        }
        if !(t_end.is_finite() && t_end > t0) {
            return invalid("t_end", t_end);
        }
        Ok(())
    }
}

/// The most root functions one run watches.
pub const MAX_ROOTS: usize = 8;

/// A root function's value from [`Ode::screened_roots`] where it is positive but was not
/// evaluated.
pub const UNSEEN: f64 = f64::INFINITY;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End<const N: usize> {
    /// It reached t_end.
    Reached,
    /// A watched root function reached zero.
    Root {
        /// Where, located on the step's interpolant to a few units of round-off.
        time: f64,
        /// Which root function (the earliest in the step where several did).
        index: usize,
        /// The state there, from the interpolant.
        state: [f64; N],
    },
    /// The run took [`Settings::pause_after`] steps, every step up to there handed to the
    /// sampler.
    Paused {
        /// Where it stopped.
        time: f64,
        /// The state there.
        state: [f64; N],
    },
    /// A derivative (or BDF's Jacobian) failed ([`Ode::failed`]).
    Failed {
        /// The end of the step in which it failed.
        time: f64,
    },
}

/// The cost of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large, or BDF's Newton iteration did not converge).
    pub rejected: usize,
    /// Newton iterations (BDF).
    pub newton_iterations: usize,
    /// LU factorisations of the iteration matrix (BDF).
    pub factorisations: usize,
}

/// Why a run could not go on.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A setting or the span is out of range ([`Settings::check`]): `name` is `rtol`, `atol`,
    /// `roots`, `t0` or `t_end`.
    #[error("{name} = {value:e} is out of range")]
    Invalid {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The run took [`Settings::max_steps`] steps, accepted and rejected, before t_end.
    #[error("more than max_steps = {max_steps} steps")]
    TooManySteps {
        /// Where the run stood.
        time: f64,
        /// The budget it spent.
        max_steps: usize,
    },
    /// The step fell below what moves t in floating point (a tenth of a step at t is under
    /// the round-off of t): the solution is not smooth there, or the tolerances cannot be met.
    #[error("step size {step:e} s too small")]
    StepTooSmall {
        /// Where the run stood.
        time: f64,
        /// The step it could not take.
        step: f64,
    },
}

impl StepError {
    /// The time at which the run stopped; none for settings refused before it started.
    #[must_use]
    pub fn time(&self) -> Option<f64> {
        match *self {
            Self::TooManySteps { time, .. } | Self::StepTooSmall { time, .. } => Some(time),
            Self::Invalid { .. } => None,
        }
    }

    /// The checks at the top of every step: the step budget, and a step that no longer moves
    /// t.
    ///
    /// # Errors
    /// [`StepError::TooManySteps`] once `counts` has spent the budget of `settings`;
    /// [`StepError::StepTooSmall`] where a tenth of `h` is under the round-off of `t`.
    pub fn check(counts: &Counts, settings: &Settings, t: f64, h: f64) -> Result<(), Self> {
        if counts.accepted + counts.rejected >= settings.max_steps {
            return Err(Self::TooManySteps {
                time: t,
                max_steps: settings.max_steps,
            });
        }
        if 0.1 * h.abs() <= t.abs() * f64::EPSILON {
            return Err(Self::StepTooSmall { time: t, step: h });
        }
        Ok(())
    }
}

/// The sum of squares of `v` scaled by `sk` (atol + rtol |y| for an error).
pub(crate) fn scaled_squares<const N: usize>(v: &[f64; N], sk: &[f64; N]) -> f64 {
    v.iter().zip(sk).map(|(a, s)| (a / s) * (a / s)).sum()
}

/// The first step of a method of order `order`: Hairer's estimate from the first two
/// derivatives.
pub(crate) fn initial_step<const N: usize>(
    ode: &impl Ode<N>,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    settings: &Settings,
    h_max: f64,
    order: i32,
) -> f64 {
    let sk: [f64; N] = std::array::from_fn(|i| settings.atol + settings.rtol * y0[i].abs());
    let dnf = scaled_squares(f0, &sk);
    let dny = scaled_squares(y0, &sk);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let y1: [f64; N] = std::array::from_fn(|i| y0[i] + h * f0[i]);
    let mut f1 = [0.0; N];
    ode.derivative(t0 + h, &y1, &mut f1);
    let diff: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let der2 = scaled_squares(&diff, &sk).sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    (100.0 * h).min(h1).min(h_max)
}

/// What follows an accepted step over `span` = (t, h) that ended at `t_new` in `y_new`, with
/// the interpolant `at` over it and the root functions `g_old` at its start (in the state
/// `y_old`) and `g_new` at its end, both from [`Ode::screened_roots`]: the run ends at the
/// first root in the step (the sampler handed the step up to the root), or the sampler is
/// handed the whole step and the run ends if it was the `last` or the pause is due. None:
/// the run goes on.
#[allow(clippy::too_many_arguments)]
pub(crate) fn after_step<const N: usize>(
    ode: &impl Ode<N>,
    at: &mut impl FnMut(f64) -> [f64; N],
    span: (f64, f64),
    (t_new, y_new): (f64, [f64; N]),
    (g_old, g_new, y_old): (&[f64], &[f64], &[f64; N]),
    last: bool,
    paused: bool,
    sampler: &mut Sampler<'_, N>,
) -> Option<End<N>> {
    if let Some((time, index)) = first_root(ode, at, span, (g_old, y_old), g_new) {
        sampler(time, at);
        let state = at(time);
        return Some(End::Root { time, index, state });
    }
    sampler(t_new, at);
    if last {
        Some(End::Reached)
    } else if paused {
        Some(End::Paused {
            time: t_new,
            state: y_new,
        })
    } else {
        None
    }
}

/// The earliest root in the step [t, t + h] of the root functions that went from positive
/// (`g_old`, at the step's start in the state `y_old`) to zero or below (`g_new`), located on
/// the step's interpolant `at`. An [`UNSEEN`] start value is worked out there first, so that
/// the root is found from the same values as without the screen.
fn first_root<const N: usize>(
    ode: &impl Ode<N>,
    at: &mut impl FnMut(f64) -> [f64; N],
    (t, h): (f64, f64),
    (g_old, y_old): (&[f64], &[f64; N]),
    g_new: &[f64],
) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    let mut seen: Option<[f64; MAX_ROOTS]> = None;
    for (index, (&a, &b)) in g_old.iter().zip(g_new).enumerate() {
        if !(a > 0.0 && b <= 0.0) {
            continue;
        }
        let a = if a == UNSEEN {
            let g = seen.get_or_insert_with(|| {
                let mut g = [1.0; MAX_ROOTS];
                ode.roots(t, y_old, &mut g[..g_old.len()]);
                g
            });
            g[index]
        } else {
            a
        };
        let time = locate(ode, at, (t, h), index, g_old.len(), (a, b));
        if best.is_none_or(|(t, _)| time < t) {
            best = Some((time, index));
        }
    }
    best
}

/// The time in the step at which root function `index` reaches zero, by the Illinois method
/// on the interpolant: the bracket [lo, hi] with g(lo) > 0 ≥ g(hi) shrinks until it is a few
/// units of round-off wide; the upper end (where the function has reached zero) is returned.
fn locate<const N: usize>(
    ode: &impl Ode<N>,
    at: &mut impl FnMut(f64) -> [f64; N],
    (t, h): (f64, f64),
    index: usize,
    count: usize,
    (g_lo, g_hi): (f64, f64),
) -> f64 {
    let (mut lo, mut hi) = (t, t + h);
    let (mut f_lo, mut f_hi) = (g_lo, g_hi);
    let width = 4.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(h);
    let mut side = 0i8;
    let mut g = [1.0; MAX_ROOTS];
    for _ in 0..200 {
        if hi - lo <= width || f_hi == 0.0 {
            break;
        }
        let mut m = hi - f_hi * (hi - lo) / (f_hi - f_lo);
        if !(m > lo && m < hi) {
            m = 0.5 * (lo + hi);
        }
        let x = at(m);
        ode.roots(m, &x, &mut g[..count]);
        let fm = g[index];
        if fm > 0.0 {
            lo = m;
            f_lo = fm;
            if side == 1 {
                f_hi *= 0.5;
            }
            side = 1;
        } else {
            hi = m;
            f_hi = fm;
            if side == -1 {
                f_lo *= 0.5;
            }
            side = -1;
        }
    }
    hi
}

#[cfg(test)]
mod tests;
