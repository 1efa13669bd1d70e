//! The integrators of dea-ode ([`dea_ode::rk8`], [`dea_ode::bdf`] and the switch,
//! [`dea_ode::switch`]) on a
//! [`System`]: the adapter that shows them the system as an [`Ode`], and the run that hands
//! them the same sampler protocol, events and statistics as the diffsol path of
//! [`super::run`].

use super::{event, event_at_start};
use crate::events::ROOTS;
use crate::system::System;
use crate::trajectory::Sampler;
use crate::{DynamicsError, Event, Events, Method, RunStats, SimulationOptions};
use dea_ode::{Counts, End, Ode, Settings, bdf, rk8, switch};

/// A [`System`] as the crate's own integrators see it.
struct Own<'s, S> {
    sys: &'s S,
    events: Events,
}

impl<S: System, const N: usize> Ode<N> for Own<'_, S> {
    #[inline]
    fn derivative(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]) {
        self.sys.rhs(x, t, dx);
    }
    /// A run watches all of [`ROOTS`] or none ([`run_own`]'s settings), so `g` is either
    /// whole or empty and is filled in place (a buffer copied into it by a length known only
    /// at run time was a memcpy, 2 % of the T3 sweep).
    fn roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        debug_assert!(g.is_empty() || g.len() == ROOTS.len() + S::SWITCHES);
        if !g.is_empty() {
            self.sys.roots(x, t, self.events, g);
        }
    }
    fn screened_roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        debug_assert!(g.is_empty() || g.len() == ROOTS.len() + S::SWITCHES);
        if !g.is_empty() {
            self.sys.screened_roots(x, t, self.events, g);
        }
    }
    fn failed(&self) -> bool {
        self.sys.field().has_failed()
    }
    /// The columns J e_c, for DOP853's cap, the switch's stiffness test and BDF's Newton: built
    /// at once where the system can ([`System::jacobian_columns`]: the elastic and viscous
    /// systems, from one evaluation of the force), else as products J e_c (the variational
    /// systems). A Jacobian that fails at a state whose force was evaluated is reported as
    /// none: its error is not the run's, and is dropped (DOP853's step is left uncapped; BDF
    /// stops).
    fn jacobian(&self, t: f64, x: &[f64; N], j: &mut [[f64; N]]) -> bool {
        let field = self.sys.field();
        if field.has_failed() {
            return false;
        }
        if !self.sys.jacobian_columns(x, t, j.as_flattened_mut()) {
            for (c, column) in j.iter_mut().enumerate() {
                let mut e = [0.0; N];
                e[c] = 1.0;
                self.sys.jacobian(x, t, &e, column);
            }
        }
        field.failure.take().is_none()
    }
    fn spectral_states(&self) -> usize {
        S::SPECTRAL_STATES
    }
}

/// [`super::run`] by dea-ode's DOP853 ([`dea_ode::rk8`]), BDF ([`dea_ode::bdf`]) or the switch
/// between them ([`dea_ode::switch`]): the same sampler protocol, events and statistics as
/// the diffsol path.
pub(super) fn run_own<S: System, const N: usize>(
    sys: &S,
    options: &SimulationOptions,
    x0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(Option<Event>, RunStats), DynamicsError> {
    let field = sys.field();
    sampler(t0, &mut |_| x0);
    if t_end > t0
        && let Some(ev) = event_at_start(sys, options.events, t0, &x0)
    {
        return Ok((Some(ev), field.stats(Counts::default())));
    }
    let (end, stats) = integrate_own(sys, options, x0, t0, t_end, sampler)?;
    match end {
        End::Root { time, index, state } if index < ROOTS.len() => {
            Ok((Some(event(field, index, time, state[0], state[1])), stats))
        }
        // Reached, or a switch of the system's mode (none for these systems); integrate_own
        // returns a failure as its error and never pauses.
        _ => Ok((None, stats)),
    }
}

/// A run of `sys` from (t0, x0) to t_end by dea-ode's integrators, each step handed to
/// `sampler` (but not the start: the caller's), that ends where it reached t_end or where a
/// root function of `crate::events::ROOTS` or one of the system's switches
/// ([`System::SWITCHES`]) reached zero. A failure of the right-hand side is returned as the
/// error it kept.
pub(crate) fn integrate_own<S: System, const N: usize>(
    sys: &S,
    options: &SimulationOptions,
    x0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(End<N>, RunStats), DynamicsError> {
    let field = sys.field();
    let events = options.events;
    let so = options.solver;
    if t_end <= t0 {
        return Ok((End::Reached, field.stats(Counts::default())));
    }
    let settings = Settings {
        rtol: so.rtol,
        atol: so.atol,
        max_steps: so.max_steps,
        roots: if events.frames || events.failure || S::SWITCHES > 0 {
            ROOTS.len() + S::SWITCHES
        } else {
            0
        },
        pause_after: usize::MAX,
    };
    let ode = Own { sys, events };
    let result = match so.method {
        Method::Auto => switch::integrate(&ode, &settings, x0, t0, t_end, sampler),
        Method::Bdf => bdf::integrate(&ode, &settings, x0, t0, t_end, sampler),
        _ => rk8::integrate(&ode, &settings, x0, t0, t_end, sampler),
    };
    let (end, counts) = result.map_err(|e| DynamicsError::Solver {
        solver: so.method.name(),
        time: e.time().unwrap_or(t0),
        message: e.to_string(),
    })?;
    if let Some(e) = field.failure.take() {
        return Err(e);
    }
    match end {
        End::Failed { time } => Err(DynamicsError::Solver {
            solver: so.method.name(),
            time,
            message: "the right-hand side failed".into(),
        }),
        End::Paused { .. } => unreachable!("these runs do not pause (pause_after MAX)"),
        end => Ok((end, field.stats(counts))),
    }
}
