//! `Method::Auto`: the crate's DOP853 ([`crate::rk8`]) and BDF ([`crate::bdf`]) by turns, each
//! stretch of a run by whichever of the two has lately cost less per second of simulated time.
//!
//! Neither wins everywhere. On the Fig. 7c sweep under Eq. 12 the film is overdamped at both
//! ends (ζ/M some 5000 s⁻¹) and lightly damped near resonance: at the ends BDF takes about one
//! force evaluation a step where DOP853 takes 14 on steps hardly longer, and near resonance
//! DOP853's steps are ten times BDF's. LSODA solves the same problem by switching between
//! Adams and BDF on estimates of each one's next step; here each method's cost is measured
//! instead, on the run itself:
//! - a run alternates stretches by the current choice with short trials of the other, each
//!   started afresh from the state reached (DOP853 from an estimated first step, BDF from
//!   order 1);
//! - a stretch or trial's cost is its force evaluations plus a per-step overhead of each
//!   method (`STEP_COST`), per second of simulated time it covered;
//! - BDF is tried only where the run is stiff where it stands (`GATE`: DOP853's step times the
//!   Jacobian's fastest decay rate, not its oscillations); elsewhere DOP853 goes on;
//! - after a trial the cheaper of the two takes the next stretch; each trial that loses
//!   doubles the stretch before the next one (up to `MAX_DOUBLINGS` times), so a run that
//!   one method suits throughout spends a few per cent of its cost on trials.
//!
//! Every stretch meets the run's tolerances with its own method, so the choice changes the
//! cost of an answer, not what it is accurate to. Counting evaluations rather than timing them
//! keeps a run's choices, and so its numbers, the same from one run to the next.

use std::cell::Cell;

use crate::rk8::stability::largest_decay_rate;
use crate::stepper::Sampler;
use crate::stepper::{Counts, End, Ode, Settings, StepError, columns};
use crate::{bdf, rk8};

/// The crate's two integrators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Choice {
    Dop853 = 0,
    Bdf = 1,
}

impl Choice {
    fn other(self) -> Self {
        match self {
            Choice::Dop853 => Choice::Bdf,
            Choice::Bdf => Choice::Dop853,
        }
    }
}

/// Accepted steps of a trial, by method; a stretch is [`STRETCH`] trials long.
const TRIAL: [usize; 2] = [50, 300];
/// A stretch's length in trials, before any doubling.
const STRETCH: usize = 8;
/// The most times a stretch doubles.
const MAX_DOUBLINGS: u32 = 3;
/// BDF is tried only where DOP853's mean step h over its stretch and the fastest decay rate
/// at the stretch's end, the largest |Re λ| of the Jacobian's eigenvalues, have h |Re λ| at
/// least this. Below it the run is not stiff where it stands: its fast modes, if any, are
/// oscillations (the film near resonance: λ ≈ −5 ± 297i s⁻¹ under Eq. 12, h |λ| ≈ 0.6 but h
/// |Re λ| ≈ 0.01), for which BDF needs several times the steps, and a trial would only add
/// BDF's larger global error on lightly damped motion (the Fig. 6 transient: 2.4e-10 m at
/// rtol 1e-8 with trials, 1.7e-11 m by DOP853 alone). At the overdamped ends of the sweep
/// h |Re λ| is 0.7 to 3.
const GATE: f64 = 0.5;
/// The work of a step besides its force evaluations, in force evaluations, by method: the
/// stages' combinations and the error estimate for DOP853, the predictor, the linear solve,
/// the rescaling of the differences and the order choice for BDF; both evaluate the root
/// functions once a step (from profiles of the T3 sweep, docs/performance.md).
const STEP_COST: [f64; 2] = [9.0, 3.5];

/// An [`Ode`] that counts its derivative evaluations (a Jacobian as N of them).
struct Counting<'o, O> {
    ode: &'o O,
    evaluations: Cell<u64>,
}

impl<O: Ode<N>, const N: usize> Ode<N> for Counting<'_, O> {
    #[inline]
    fn derivative(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]) {
        self.evaluations.set(self.evaluations.get() + 1);
        self.ode.derivative(t, x, dx);
    }
    fn roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        self.ode.roots(t, x, g);
    }
    fn screened_roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        self.ode.screened_roots(t, x, g);
    }
    fn failed(&self) -> bool {
        self.ode.failed()
    }
    fn jacobian(&self, t: f64, x: &[f64; N], j: &mut [[f64; N]]) -> bool {
        self.evaluations
            .set(self.evaluations.get() + j.len() as u64);
        self.ode.jacobian(t, x, j)
    }
    fn spectral_states(&self) -> usize {
        self.ode.spectral_states()
    }
}

/// Integrates `ode` from (t0, y0) to t_end (> t0) as [`rk8::integrate`] and
/// [`bdf::integrate`] do, by stretches of each (module docs); it does not pause itself
/// (`settings.pause_after` is not used). The counts are the sums over the stretches.
///
/// # Errors
/// As [`rk8::integrate`]; a spent budget names the run's `max_steps`, not a stretch's.
pub fn integrate<const N: usize>(
    ode: &impl Ode<N>,
    settings: &Settings,
    y0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(End<N>, Counts), StepError> {
    settings.check(t0, t_end)?;
    let ode = Counting {
        ode,
        evaluations: Cell::new(0),
    };
    let mut total = Counts::default();
    let (mut t, mut y) = (t0, y0);
    let mut choice = Choice::Dop853;
    // The cost per second of the last stretch or trial of each method.
    let mut rates = [f64::INFINITY; 2];
    let mut trial = false;
    let mut doublings = 0;
    loop {
        let steps = if trial {
            TRIAL[choice as usize]
        } else {
            (TRIAL[choice as usize] * STRETCH) << doublings
        };
        let part = Settings {
            pause_after: steps,
            max_steps: settings
                .max_steps
                .saturating_sub(total.accepted + total.rejected),
            ..*settings
        };
        if part.max_steps == 0 {
            return Err(StepError::TooManySteps {
                time: t,
                max_steps: settings.max_steps,
            });
        }
        let before = ode.evaluations.get();
        let (end, counts) = match choice {
            Choice::Dop853 => rk8::integrate(&ode, &part, y, t, t_end, sampler),
            Choice::Bdf => bdf::integrate(&ode, &part, y, t, t_end, sampler),
        }
        .map_err(|e| match e {
            // A stretch spends what is left of the run's budget: the error names the run's.
            StepError::TooManySteps { time, .. } => StepError::TooManySteps {
                time,
                max_steps: settings.max_steps,
            },
            e => e,
        })?;
        total.accepted += counts.accepted;
        total.rejected += counts.rejected;
        total.newton_iterations += counts.newton_iterations;
        total.factorisations += counts.factorisations;
        let End::Paused { time, state } = end else {
            return Ok((end, total));
        };
        #[allow(clippy::cast_precision_loss)]
        let cost = (ode.evaluations.get() - before) as f64
            + STEP_COST[choice as usize] * (counts.accepted + counts.rejected) as f64;
        rates[choice as usize] = cost / (time - t);
        #[allow(clippy::cast_precision_loss)]
        let accepted = counts.accepted as f64;
        let t_start = t;
        t = time;
        y = state;
        if trial {
            let other = choice.other();
            if rates[other as usize] <= rates[choice as usize] {
                // The trial lost: back to the other, for a longer stretch.
                choice = other;
                doublings = (doublings + 1).min(MAX_DOUBLINGS);
            } else {
                doublings = 0;
            }
            trial = false;
        } else if choice == Choice::Bdf || stiff(&ode, time, &state, (time - t_start) / accepted) {
            choice = choice.other();
            trial = true;
        }
    }
}

/// Whether the run is stiff enough at (t, y), for DOP853's mean step `h`, for BDF to be
/// worth a trial (`GATE`); a system without a Jacobian stays with DOP853 (BDF needs one).
fn stiff<const N: usize>(ode: &impl Ode<N>, t: f64, y: &[f64; N], h: f64) -> bool {
    let mut j = columns::<N>(ode.spectral_states());
    if !ode.jacobian(t, y, &mut j) {
        return false;
    }
    largest_decay_rate(&j).is_none_or(|rate| h * rate >= GATE)
}

#[cfg(test)]
mod tests;
