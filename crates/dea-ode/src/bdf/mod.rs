//! Variable-order, variable-step backward differentiation for this crate's small fixed-size
//! systems: the numerical differentiation formulas (NDF) of orders 1 to 5 of Shampine and
//! Reichelt's ode15s ("The MATLAB ODE Suite", SIAM J. Sci. Comput. 18, 1997), and the BDF of
//! order 6 where the Jacobian's eigenvalues allow it, in backward differences, with a modified
//! Newton iteration on the system's analytic Jacobian.
//!
//! Where Eq. 12's damping makes the film overdamped (ζ/M some 5000 s⁻¹ at both ends of the
//! Fig. 7c sweep, against ω₀ ≈ 297 s⁻¹) an explicit pair's error is no longer of its order
//! in h: its stages are accurate to first order only, and h λ of order one carries their
//! error into the step. There DOP853 takes steps a third of the stability limit, at 14 force
//! evaluations each, where a multistep formula, with no stages, keeps its order and takes
//! about one evaluation a step (docs/performance.md has the measured trade).
//!
//! The method:
//! - the step to t + h solves y − c f(t + h, y) = predictor terms for the correction d from
//!   the predicted y, c = h / α_k, by Newton's method on (I − c J), J the Jacobian reused
//!   from step to step until the iteration fails to converge;
//! - the error estimate is the error constant of order k times the correction, in the RMS
//!   norm weighted by atol + rtol max(|y|, |y_new|) over the step's two ends (as DOP853's
//!   norm is: a state crossing zero does not shrink its weight to atol at one end);
//! - the step and the order change only after k + 1 steps of one size (the backward
//!   differences are rescaled for a new step by ode15s's matrix), to the order of k − 1, k,
//!   k + 1 that allows the longest step;
//! - order 6 is taken only where its step keeps every eigenvalue of the Jacobian inside the
//!   region where BDF6 is stable (`SIXTH_TAN`, `SIXTH_RADIUS`). ode15s stops at 5 because
//!   BDF6 is stable only within 17.8° of the negative real axis (and near the origin); the
//!   overdamped film's eigenvalues are real, and there order 6 takes a third fewer steps than
//!   order 5 (the end of the Fig. 7c sweep, docs/performance.md);
//! - the dense output is the interpolating polynomial of the backward differences, of the
//!   method's order, and events are located on it as in [`crate::rk8`].
//!
//! It is tested on problems with closed forms (a stiff Prothero–Robinson equation, a heavily
//! damped oscillator, a root's time, a motion at the absolute tolerance's floor whose force
//! has round-off) and on the standard stiff problems (`tests/standard_problems.rs`) before
//! the actuator's tests run it. It is dea-dynamics' `Method::Bdf` and serves the switch
//! ([`crate::switch`], `Method::Auto`).

// One index runs over the states of several arrays at once.
#![allow(clippy::needless_range_loop)]

mod differences;
mod lu;

use differences::{Square, change_matrix, interpolate, rescale};
use lu::Lu;

use crate::stepper::Sampler;
use crate::stepper::{
    Counts, End, MAX_ROOTS, Ode, Settings, StepError, after_step, columns, initial_step,
};

/// The highest order.
const MAX_ORDER: usize = 6;
/// tan 17°: BDF6 is stable for every h λ within 17° of the negative real axis (its A(α)
/// angle is 17.84°; tested below).
const SIXTH_TAN: f64 = 0.3057;
/// BDF6 is stable for |h λ| up to 0.72 at every angle of the left half-plane (tested below);
/// order 6 is used only where h |λ| is at most this for every eigenvalue λ outside the sector
/// of `SIXTH_TAN`.
const SIXTH_RADIUS: f64 = 0.5;
/// Backward differences kept: orders 0 to k, and two more for the order change.
const ROWS: usize = MAX_ORDER + 3;
/// Newton iterations before a step is retried with a new Jacobian, then a shorter step.
const NEWTON_MAXITER: usize = 4;
/// The most that one step change shrinks or grows the step by.
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// The NDFs' κ (Shampine and Reichelt, Table 1; κ = 0 gives the BDFs, as at orders 5 and 6).
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0, 0.0];
/// The Newton iteration has converged when its remaining error, estimated from its rate of
/// convergence, is below this fraction of the tolerance.
const NEWTON_TOL: f64 = 0.03;
/// A correction, after the first, below this fraction of the tolerance ends the iteration
/// as converged whatever its rate. There the iterates wander in the round-off of f, not
/// towards a solution: the damped film's force is a difference of films' tensions, so its
/// round-off is ε times a tension. Take a stroke of picometres held to atol 1e-14 m. The
/// correction of a step of 1e-12 s is then some 1e-7 of the tolerance, and its rate is 1.02.
/// The rate test alone rejects that step, and then every shorter one, down to a step of
/// 1e-18 s (`tests::a_motion_at_the_tolerance_floor_ends_despite_the_force_round_off`).
/// At a tenth of `NEWTON_TOL` the floor is no looser than the rate test at any rate up to
/// 0.9: the remaining error that the rate test estimates, rate/(1 − rate) times the
/// correction, is then below `NEWTON_TOL`. It leaves every step of the standard problems and
/// of T2 and T3 as it was, bit for bit.
const NEWTON_NOISE: f64 = 0.1 * NEWTON_TOL;
/// Accepted steps after which the Jacobian is evaluated again (CVODE's default), so that a
/// Jacobian that drifts with the run (a damping law of the drive frequency in a sweep) keeps
/// the iteration converging in two or three iterations.
const JACOBIAN_AGE: usize = 20;

/// The formulas' coefficients, by order: γ_k = Σ_{j≤k} 1/j, α_k = (1 − κ_k) γ_k, and the error
/// constant κ_k γ_k + 1/(k + 1).
struct Coefficients {
    gamma: [f64; MAX_ORDER + 1],
    alpha: [f64; MAX_ORDER + 1],
    error: [f64; MAX_ORDER + 1],
    /// U_k = R(k, 1) of [`change_matrix`], by order k.
    unit: [Square; MAX_ORDER + 1],
}

impl Coefficients {
    fn new() -> Self {
        let mut gamma = [0.0; MAX_ORDER + 1];
        for k in 1..=MAX_ORDER {
            gamma[k] = gamma[k - 1] + 1.0 / order_f64(k);
        }
        Coefficients {
            gamma,
            alpha: std::array::from_fn(|k| (1.0 - KAPPA[k]) * gamma[k]),
            error: std::array::from_fn(|k| KAPPA[k] * gamma[k] + 1.0 / order_f64(k + 1)),
            unit: std::array::from_fn(|k| change_matrix(k, 1.0)),
        }
    }
}

/// A small count as a float.
fn order_f64(k: usize) -> f64 {
    // k ≤ ROWS, exact in f64.
    #[allow(clippy::cast_precision_loss)]
    let x = k as f64;
    x
}

/// The root mean square of `v` scaled by 1/`per_scale`.
fn rms<const N: usize>(v: &[f64; N], per_scale: &[f64; N]) -> f64 {
    let squares: f64 = v
        .iter()
        .zip(per_scale)
        .map(|(a, p)| (a * p) * (a * p))
        .sum();
    (squares / order_f64(N)).sqrt()
}

/// The larger magnitude of each state's two values.
fn larger<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| a[i].abs().max(b[i].abs()))
}

/// 1/(atol + rtol |y|), by state: the step's norms multiply by it (a division fewer on the
/// path of each Newton iteration).
fn per_scale_of<const N: usize>(y: &[f64; N], settings: &Settings) -> [f64; N] {
    std::array::from_fn(|i| 1.0 / (settings.atol + settings.rtol * y[i].abs()))
}

/// The outcome of the Newton iteration of one step.
struct Newton<const N: usize> {
    converged: bool,
    iterations: usize,
    /// The correction from the predicted state.
    d: [f64; N],
}

/// Solves y − c f(t, y) = y_pred − ψ for y = y_pred + d by modified Newton with the factored
/// iteration matrix `lu`. Convergence is judged from the rate measured in this step, so a
/// step iterates at least twice: a rate carried over from earlier steps would let a stale
/// Jacobian pass its first, too small, correction as converged (where the Jacobian changes
/// abruptly, the step would then be the predictor's extrapolation; tested in the switch's
/// tests, whose stiffness jumps).
fn newton<const N: usize>(
    ode: &impl Ode<N>,
    t: f64,
    y_pred: &[f64; N],
    psi: &[f64; N],
    c: f64,
    lu: &Lu<N>,
    per_scale: &[f64; N],
) -> Newton<N> {
    let mut d = [0.0; N];
    let mut y = *y_pred;
    let mut last_norm: Option<f64> = None;
    for k in 0..NEWTON_MAXITER {
        let mut f = [0.0; N];
        ode.derivative(t, &y, &mut f);
        if ode.failed() || !f.iter().all(|v| v.is_finite()) {
            return Newton {
                converged: false,
                iterations: k + 1,
                d,
            };
        }
        let rhs: [f64; N] = std::array::from_fn(|i| c * f[i] - psi[i] - d[i]);
        let dy = lu.solve(&rhs);
        let norm = rms(&dy, per_scale);
        let rate = last_norm.map(|old| norm / old);
        // A second correction this small is the round-off of f, not a diverging iteration.
        let noise = rate.is_some() && norm <= NEWTON_NOISE;
        if let Some(rate) = rate.filter(|_| !noise) {
            let left = i32::try_from(NEWTON_MAXITER - k).unwrap_or(i32::MAX);
            if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * norm > NEWTON_TOL {
                return Newton {
                    converged: false,
                    iterations: k + 1,
                    d,
                };
            }
        }
        for i in 0..N {
            y[i] += dy[i];
            d[i] += dy[i];
        }
        if norm == 0.0 || noise || rate.is_some_and(|r| r / (1.0 - r) * norm < NEWTON_TOL) {
            return Newton {
                converged: true,
                iterations: k + 1,
                d,
            };
        }
        last_norm = Some(norm);
    }
    Newton {
        converged: false,
        iterations: NEWTON_MAXITER,
        d,
    }
}

/// Whether a step `h` at order 6 keeps every eigenvalue of the Jacobian `jac` inside BDF6's
/// region of stability: within the sector of `SIXTH_TAN`, or of |h λ| ≤ `SIXTH_RADIUS`.
/// `outside` remembers the largest |λ| outside the sector for this Jacobian (None: not yet
/// worked out; infinite where the eigenvalues are not finite).
fn sixth_fits<const N: usize>(
    jac: &[[f64; N]],
    states: usize,
    outside: &mut Option<f64>,
    h: f64,
) -> bool {
    let rho = *outside.get_or_insert_with(|| {
        crate::rk8::stability::outside_sector(&jac[..states], SIXTH_TAN).unwrap_or(f64::INFINITY)
    });
    h * rho <= SIXTH_RADIUS
}

/// The iteration matrix I − c J (rows, on the heap) from the columns of J.
fn iteration_matrix<const N: usize>(jac: &[[f64; N]], c: f64) -> Vec<[f64; N]> {
    (0..N)
        .map(|r| std::array::from_fn(|col| f64::from(u8::from(r == col)) - c * jac[col][r]))
        .collect()
}

/// Integrates `ode` from (t0, y0) to t_end (> t0), handing each accepted step to `sampler`
/// with the time reached and the interpolant over the step, as [`crate::rk8::integrate`]
/// does. Stops at the first root of the watched root functions or when a derivative or the
/// Jacobian fails. The order goes up to 6 ([`integrate_up_to`] caps it lower).
///
/// # Errors
/// As [`StepError`] says: settings out of range, the step budget spent, or a step too small.
pub fn integrate<const N: usize>(
    ode: &impl Ode<N>,
    settings: &Settings,
    y0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(End<N>, Counts), StepError> {
    integrate_up_to(ode, settings, MAX_ORDER, y0, t0, t_end, sampler)
}

/// [`integrate`] with the order held at or below `max_order` (1 to 6): for a method of one
/// order (its convergence measured alone), or where higher orders are not wanted.
///
/// # Errors
/// As [`integrate`]; [`StepError::Invalid`] names `max_order` outside 1 to 6.
// Longer than 100 lines because it is one step loop: the step size, the order, the history
// of differences, the error norms of the orders beside it and the Jacobian's age are locals
// that each phase (predict, Newton, error test, order choice, sampling) reads and updates;
// split into functions, each would take most of that state by reference.
pub fn integrate_up_to<const N: usize>(
    ode: &impl Ode<N>,
    settings: &Settings,
    max_order: usize,
    y0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(End<N>, Counts), StepError> {
    settings.check(t0, t_end)?;
    if !(1..=MAX_ORDER).contains(&max_order) {
        #[allow(
            clippy::cast_precision_loss,
            reason = "a small count, named in a message"
        )]
        return Err(StepError::Invalid {
            name: "max_order",
            value: max_order as f64,
        });
    }
    let co = Coefficients::new();
    let nr = settings.roots;
    let mut counts = Counts::default();
    let h_max = t_end - t0;
    let mut f0 = [0.0; N];
    ode.derivative(t0, &y0, &mut f0);
    // The first step of the first-order formula, whose local error is O(h²).
    let mut h = initial_step(ode, t0, &y0, &f0, settings, h_max, 2);
    let mut jac = columns::<N>(N);
    let spectral = ode.spectral_states();
    if ode.failed() || !ode.jacobian(t0, &y0, &mut jac) {
        return Ok((End::Failed { time: t0 }, counts));
    }
    let mut g_old = [1.0; MAX_ROOTS];
    ode.screened_roots(t0, &y0, &mut g_old[..nr]);
    let mut y_old = y0;
    let mut d = [[0.0; N]; ROWS];
    d[0] = y0;
    d[1] = std::array::from_fn(|i| h * f0[i]);
    let mut order = 1;
    let mut equal_steps = 0;
    let mut t = t0;
    let mut jac_current = true;
    let mut jac_age = 0;
    let mut lu: Option<Lu<N>> = None;
    let mut outside = None;
    loop {
        StepError::check(&counts, settings, t, h)?;
        if jac_age >= JACOBIAN_AGE {
            if !ode.jacobian(t, &d[0], &mut jac) {
                return Ok((End::Failed { time: t }, counts));
            }
            jac_current = true;
            jac_age = 0;
            lu = None;
            outside = None;
        }
        if order == MAX_ORDER && !sixth_fits(&jac, spectral, &mut outside, h) {
            // A new Jacobian has eigenvalues that BDF6 would not damp at this step.
            order -= 1;
            equal_steps = 0;
            lu = None;
        }
        let last = t + 1.01 * h >= t_end;
        if last {
            // The last step ends at t_end (a factor of one leaves the differences as they are).
            let to_end = t_end - t;
            rescale(&mut d, order, to_end / h, &co.unit[order]);
            h = to_end;
            lu = None;
        }
        let t_new = if last { t_end } else { t + h };
        let c = h / co.alpha[order];
        let y_pred: [f64; N] = std::array::from_fn(|n| (0..order + 1).map(|j| d[j][n]).sum());
        let psi: [f64; N] = std::array::from_fn(|n| {
            (1..order + 1).map(|j| co.gamma[j] * d[j][n]).sum::<f64>() / co.alpha[order]
        });
        let per_scale_pred = per_scale_of(&larger(&y_old, &y_pred), settings);
        let mut solved = None;
        loop {
            if lu.is_none() {
                lu = Lu::factor(&iteration_matrix(&jac, c));
                counts.factorisations += 1;
            }
            if let Some(m) = &lu {
                let step = newton(ode, t_new, &y_pred, &psi, c, m, &per_scale_pred);
                counts.newton_iterations += step.iterations;
                if step.converged {
                    solved = Some(step);
                    break;
                }
            }
            if jac_current || ode.failed() {
                break;
            }
            if !ode.jacobian(t_new, &y_pred, &mut jac) {
                return Ok((End::Failed { time: t_new }, counts));
            }
            jac_current = true;
            jac_age = 0;
            lu = None;
            outside = None;
        }
        if ode.failed() {
            return Ok((End::Failed { time: t_new }, counts));
        }
        let Some(step) = solved else {
            // Newton did not converge with a fresh Jacobian: halve the step.
            counts.rejected += 1;
            rescale(&mut d, order, 0.5, &co.unit[order]);
            h *= 0.5;
            equal_steps = 0;
            lu = None;
            continue;
        };
        let safety = 0.9 * order_f64(2 * NEWTON_MAXITER + 1)
            / order_f64(2 * NEWTON_MAXITER + step.iterations);
        let y_new: [f64; N] = std::array::from_fn(|n| y_pred[n] + step.d[n]);
        let per_scale = per_scale_of(&larger(&y_old, &y_new), settings);
        let err_vec: [f64; N] = std::array::from_fn(|n| co.error[order] * step.d[n]);
        let err = rms(&err_vec, &per_scale);
        if err.is_nan() || err > 1.0 {
            counts.rejected += 1;
            let factor = if err.is_nan() {
                MIN_FACTOR
            } else {
                MIN_FACTOR.max(safety * err.powf(-1.0 / order_f64(order + 1)))
            };
            rescale(&mut d, order, factor, &co.unit[order]);
            h *= factor;
            equal_steps = 0;
            lu = None;
            continue;
        }
        // Accepted: the differences of the new step.
        counts.accepted += 1;
        equal_steps += 1;
        jac_current = false;
        jac_age += 1;
        let t_old = t;
        t = t_new;
        for n in 0..N {
            d[order + 2][n] = step.d[n] - d[order + 1][n];
            d[order + 1][n] = step.d[n];
        }
        for i in (0..order + 1).rev() {
            for n in 0..N {
                d[i][n] += d[i + 1][n];
            }
        }
        let y_end = d[0];
        let mut g_new = [1.0; MAX_ROOTS];
        ode.screened_roots(t, &y_end, &mut g_new[..nr]);
        let mut at = |tau: f64| interpolate(&d, order, t, h, tau);
        let paused = counts.accepted >= settings.pause_after;
        let g = (&g_old[..nr], &g_new[..nr], &y_old);
        if let Some(end) = after_step(
            ode,
            &mut at,
            (t_old, h),
            (t, y_end),
            g,
            last,
            paused,
            sampler,
        ) {
            return Ok((end, counts));
        }
        g_old = g_new;
        y_old = y_end;
        if equal_steps <= order {
            continue;
        }
        // The order of k − 1, k, k + 1 that allows the longest next step.
        let norm_at = |k: usize, row: usize| {
            let v: [f64; N] = std::array::from_fn(|n| co.error[k] * d[row][n]);
            rms(&v, &per_scale)
        };
        let lower = if order > 1 {
            norm_at(order - 1, order).powf(-1.0 / order_f64(order))
        } else {
            0.0
        };
        let same = err.powf(-1.0 / order_f64(order + 1));
        let higher = if order < max_order {
            norm_at(order + 1, order + 2).powf(-1.0 / order_f64(order + 2))
        } else {
            0.0
        };
        let (mut next, mut best) = if lower > same && lower >= higher {
            (order - 1, lower)
        } else if higher > same && higher > lower {
            (order + 1, higher)
        } else {
            (order, same)
        };
        let factor_of = |best: f64| MAX_FACTOR.min(safety * best).min(h_max / h);
        if next == MAX_ORDER && !sixth_fits(&jac, spectral, &mut outside, h * factor_of(best)) {
            next = MAX_ORDER - 1;
            best = if order == MAX_ORDER { lower } else { same };
        }
        order = next;
        let factor = factor_of(best);
        rescale(&mut d, order, factor, &co.unit[order]);
        h *= factor;
        equal_steps = 0;
        lu = None;
    }
}

#[cfg(test)]
mod tests;
