//! Dormand and Prince's explicit Runge–Kutta pair of order 8(5,3), written for this crate's
//! small fixed-size systems (two states for an elastic film, up to 26 with viscous branches).
//!
//! diffsol's explicit solver takes a Butcher tableau of at most 8 stages, and this pair has
//! 12 (16 with its dense output), so the method is written here: Hairer's step-size control
//! (the error of order 5 blended with the order-3 estimate, safety 0.9, the step changed by a
//! factor between 1/3 and 6), the step held inside the stability region by the Jacobian's
//! spectral radius ([`stability`]), the seventh-order dense output built only in the steps
//! where a sample or an event asks for it, and events located on that interpolant by the
//! Illinois method. On the Fig. 6 transient at rtol 10⁻⁸ it takes a third of Tsit45's force
//! evaluations (for 1.7e-11 m against 6.8e-12 m; for the same error Tsit45 needs some 2.5
//! times as many), and it has none of diffsol's per-step work (see docs/performance.md).
//!
//! The method is tested on problems with closed forms (harmonic oscillators: the order of the
//! step and of the dense output, the event time, a hold at rest) before the actuator's tests
//! run it.

pub mod stability;
pub mod tableau;

use tableau::{A, B, BHH, C, D, E5, STAGES, STEP_STAGES};

use crate::stepper::Sampler;
use crate::stepper::{Counts, End, Ode, Settings, StepError};
use crate::stepper::{MAX_ROOTS, after_step, initial_step, scaled_squares};

const SAFETY: f64 = 0.9;
/// The step grows by at most 1/FAC_MIN = 6 and shrinks by at most 1/FAC_MAX ≈ 1/3 a step.
const FAC_MIN: f64 = 1.0 / 6.0;
const FAC_MAX: f64 = 1.0 / 0.333;

/// One accepted step: its start, its length, its stages, and the dense output once built.
struct Step<const N: usize> {
    t: f64,
    h: f64,
    y: [f64; N],
    y_new: [f64; N],
    k: [[f64; N]; STAGES],
    dense: Option<[[f64; N]; 8]>,
}

impl<const N: usize> Step<N> {
    /// The state at `tau` in [t, t + h]; the end itself exactly.
    fn at(&mut self, ode: &impl Ode<N>, tau: f64) -> [f64; N] {
        if tau >= self.t + self.h {
            return self.y_new;
        }
        if tau <= self.t {
            return self.y;
        }
        let c = match self.dense {
            Some(c) => c,
            None => {
                let c = self.build_dense(ode);
                self.dense = Some(c);
                c
            }
        };
        let s = (tau - self.t) / self.h;
        let s1 = 1.0 - s;
        std::array::from_fn(|i| {
            let par = c[4][i] + s * (c[5][i] + s1 * (c[6][i] + s * c[7][i]));
            c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * par)))
        })
    }

    /// The three extra stages and the interpolant's eight coefficients (Hairer's CONTD8).
    // One index runs over the states of several arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn build_dense(&mut self, ode: &impl Ode<N>) -> [[f64; N]; 8] {
        for i in STEP_STAGES + 1..STAGES {
            let x = combine(&self.y, self.h, &A[i], &self.k, i);
            ode.derivative(self.t + C[i] * self.h, &x, &mut self.k[i]);
        }
        let h = self.h;
        let mut c = [[0.0; N]; 8];
        for n in 0..N {
            let diff = self.y_new[n] - self.y[n];
            let bspl = h * self.k[0][n] - diff;
            c[0][n] = self.y[n];
            c[1][n] = diff;
            c[2][n] = bspl;
            c[3][n] = diff - h * self.k[STEP_STAGES][n] - bspl;
            for (r, row) in D.iter().enumerate() {
                let mut s = 0.0;
                for (j, &d) in row.iter().enumerate() {
                    if d != 0.0 {
                        s += d * self.k[j][n];
                    }
                }
                c[4 + r][n] = h * s;
            }
        }
        c
    }
}

/// y + h Σ_{j < upto} a_j k_j.
#[inline]
fn combine<const N: usize>(
    y: &[f64; N],
    h: f64,
    a: &[f64; STAGES],
    k: &[[f64; N]; STAGES],
    upto: usize,
) -> [f64; N] {
    let mut x = *y;
    for n in 0..N {
        let mut s = 0.0;
        for j in 0..upto {
            if a[j] != 0.0 {
                s += a[j] * k[j][n];
            }
        }
        x[n] += h * s;
    }
    x
}

/// The error measure of a step, per unit h (Hairer's): the sums of squares over the states of
/// the fifth-order estimate, E₅, and of the third-order one, E₃, each state scaled by its
/// tolerance, blended as E₅ / √(N (E₅ + 0.01 E₃)).
fn blended_error<const N: usize>(err5: &[f64; N], err3: &[f64; N], sk: &[f64; N]) -> f64 {
    #[allow(clippy::cast_precision_loss)]
    let n = N as f64;
    let e5 = scaled_squares(err5, sk);
    let e3 = scaled_squares(err3, sk);
    let deno = e5 + 0.01 * e3;
    if deno > 0.0 {
        e5 / (n * deno).sqrt()
    } else {
        0.0
    }
}

/// Integrates `ode` from (t0, y0) to t_end (> t0), handing each accepted step to `sampler`
/// with the time reached and the interpolant over the step ([`Sampler`]). Stops at the first
/// root of the watched root functions (located to a few units of round-off in t) or when a
/// derivative fails ([`End`]).
///
/// # Errors
/// As [`StepError`] says: settings out of range, the step budget spent, or a step too small.
// Longer than 100 lines because it is one step loop (stages, error estimate, step control,
// dense output, roots) over locals that every phase reads and updates.
pub fn integrate<const N: usize>(
    ode: &impl Ode<N>,
    settings: &Settings,
    y0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(End<N>, Counts), StepError> {
    settings.check(t0, t_end)?;
    let nr = settings.roots;
    let mut counts = Counts::default();
    let h_max = t_end - t0;
    let mut f0 = [0.0; N];
    ode.derivative(t0, &y0, &mut f0);
    let mut h = initial_step(ode, t0, &y0, &f0, settings, h_max, 8);
    if ode.failed() {
        return Ok((End::Failed { time: t0 }, counts));
    }
    let mut g_old = [1.0; MAX_ROOTS];
    ode.screened_roots(t0, &y0, &mut g_old[..nr]);
    let mut step = Step {
        t: t0,
        h: 0.0,
        y: y0,
        y_new: y0,
        k: [[0.0; N]; STAGES],
        dense: None,
    };
    step.k[0] = f0;
    let mut rejected_last = false;
    let mut cap = stability::Cap::new();
    loop {
        let t = step.t;
        StepError::check(&counts, settings, t, h)?;
        let last = t + 1.01 * h >= t_end;
        if last {
            h = t_end - t;
        }
        for i in 1..STEP_STAGES {
            let x = combine(&step.y, h, &A[i], &step.k, i);
            ode.derivative(t + C[i] * h, &x, &mut step.k[i]);
        }
        let mut y_new = step.y;
        let mut err5 = [0.0; N];
        let mut err3 = [0.0; N];
        for n in 0..N {
            let (mut b, mut e) = (0.0, 0.0);
            for j in 0..STEP_STAGES {
                b += B[j] * step.k[j][n];
                e += E5[j] * step.k[j][n];
            }
            y_new[n] += h * b;
            err5[n] = e;
            err3[n] = b - BHH[0] * step.k[0][n] - BHH[1] * step.k[8][n] - BHH[2] * step.k[11][n];
        }
        let sk: [f64; N] = std::array::from_fn(|i| {
            settings.atol + settings.rtol * step.y[i].abs().max(y_new[i].abs())
        });
        // A state that overflowed scales its own error away (its scale is infinite): it is
        // rejected as a NaN error is.
        let err = if y_new.iter().all(|v| v.is_finite()) {
            h.abs() * blended_error(&err5, &err3, &sk)
        } else {
            f64::NAN
        };
        if ode.failed() {
            return Ok((End::Failed { time: t + h }, counts));
        }
        let fac11 = err.powf(1.0 / 8.0);
        if err <= 1.0 {
            // Accepted.
            counts.accepted += 1;
            let mut f_new = [0.0; N];
            ode.derivative(t + h, &y_new, &mut f_new);
            step.k[STEP_STAGES] = f_new;
            step.h = h;
            step.y_new = y_new;
            step.dense = None;
            if ode.failed() {
                return Ok((End::Failed { time: t + h }, counts));
            }
            let t_new = if last { t_end } else { t + h };
            let mut g_new = [1.0; MAX_ROOTS];
            ode.screened_roots(t_new, &y_new, &mut g_new[..nr]);
            let span = (step.t, step.h);
            let y_start = step.y;
            let mut at = |tau| step.at(ode, tau);
            let paused = counts.accepted >= settings.pause_after;
            let g = (&g_old[..nr], &g_new[..nr], &y_start);
            if let Some(end) =
                after_step(ode, &mut at, span, (t_new, y_new), g, last, paused, sampler)
            {
                return Ok((end, counts));
            }
            // The next step starts here, its first stage this step's last.
            step.t = t_new;
            step.y = y_new;
            step.k[0] = f_new;
            g_old = g_new;
            let fac = (fac11 / SAFETY).clamp(FAC_MIN, FAC_MAX);
            let mut h_new = (h / fac).min(h_max);
            if rejected_last {
                h_new = h_new.min(h);
            }
            h = cap.limit(h_new, rejected_last, ode.spectral_states(), |j| {
                ode.jacobian(t_new, &y_new, j)
            });
            rejected_last = false;
        } else {
            counts.rejected += 1;
            rejected_last = true;
            // A NaN error (a derivative that was not finite) shrinks the step by the most.
            let shrink = if fac11.is_nan() {
                FAC_MAX
            } else {
                FAC_MAX.min(fac11 / SAFETY)
            };
            h /= shrink;
        }
    }
}

#[cfg(test)]
mod tests;
