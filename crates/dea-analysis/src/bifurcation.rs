//! Stroboscopic bifurcation diagrams and the largest Lyapunov exponent, as the literature on
//! voltage-driven DE oscillators shows them: for each drive amplitude Φac in turn, the response
//! is settled (starting from the previous amplitude's last state, so a branch is followed), N
//! Poincaré points are recorded once a forcing period, and the largest Lyapunov exponent is
//! computed from the variational equations along the same N periods (the monodromy of each
//! period applied to a tangent vector, renormalised every period).
//!
//! **Settling.** At least `settle_periods`, then in chunks of 20 periods until the
//! stroboscopic point is still, or at most `settle_damping_times` damping times 2M/ζ. After
//! three damping times (the transient's overshoot, where it may reach a frame, is over), when
//! Newton's method on the period map reaches a stable orbit from the current state in a few
//! iterations, the settling jumps onto it and the next chunk checks that it is still: the
//! slow remainder of the decay onto that orbit is skipped, not integrated.
//!
//! A period-1 orbit shows one point and a negative exponent equal to ln|μ|/T with μ its
//! largest Floquet multiplier; period doubling shows two points; chaos, a cloud of points
//! and a positive exponent.

use dea_dynamics::SineVoltages;
use dea_dynamics::{Drive, Model, Sampling, SimulationOptions, SolverOptions, flow_map, simulate};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::forcing::{SineDrive, SineForcing};
use crate::shooting::{ShootingOptions, nearby_stable_orbit};

/// Periods integrated at a time while settling: a multiple of the short periods (1, 2, 4, 5,
/// 10, 20) that a settled section repeats after.
const SETTLE_CHUNK: usize = 20;

/// Options of a bifurcation diagram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BifurcationOptions {
    /// Forcing periods integrated before recording, at least, at each amplitude (≥ 1); then
    /// the settling goes on in chunks of 20 periods until one moves the stroboscopic point by
    /// less than a thousandth of `period_tolerance`.
    pub settle_periods: usize,
    /// The most damping times 2M/ζ integrated before recording: a transient decays by
    /// e^(−this) (≥ 0).
    pub settle_damping_times: f64,
    /// Poincaré points recorded at each amplitude, one a period (≥ 1).
    pub points: usize,
    /// The integrator of the settling and of the variational equations.
    pub solver: SolverOptions,
    /// Two section points closer than this fraction of L0 are the same point, when the period
    /// of the recorded sequence is found.
    pub period_tolerance: f64,
}

impl Default for BifurcationOptions {
    /// At least 40 settling periods and at most 15 damping times (a transient decays by
    /// 3e-7), 100 points, the default solver (Tsit45, rtol 1e-8), points the same to 1e-6 L0.
    fn default() -> Self {
        Self {
            settle_periods: 40,
            settle_damping_times: 15.0,
            points: 100,
            solver: SolverOptions::default(),
            period_tolerance: 1e-6,
        }
    }
}

impl BifurcationOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::at_least_one("settle_periods", self.settle_periods)?;
        check::non_negative("settle_damping_times", self.settle_damping_times)?;
        check::at_least_one("points", self.points)?;
        check::fraction("period_tolerance", self.period_tolerance)?;
        self.solver.validate()?;
        Ok(())
    }
}

/// One amplitude of a diagram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BifurcationSlice {
    /// Φac, in V.
    pub amplitude: f64,
    /// The recorded (D, Ḋ), once a forcing period, in m and m/s.
    pub section: Vec<[f64; 2]>,
    /// The largest Lyapunov exponent over the recorded periods, in 1/s.
    pub lyapunov: f64,
    /// The smallest p ≤ 16 with every recorded point p periods from the next the same point
    /// (1: a period-1 orbit, 2: period doubled), or `None` (no short period: quasi-periodic,
    /// chaotic, or not settled).
    pub period: Option<usize>,
}

/// The diagram of `model` under `drive`'s Φdc at drive frequency f (`frequency`, Hz) over the
/// Φac of `amplitudes` (V, in the order given; each continues from the previous one's last
/// state). An amplitude where the run stops (a frame, a failure) gives its error in its place
/// and the next starts again from rest.
///
/// # Example
/// ```
/// use dea_analysis::bifurcation::{bifurcation_diagram, BifurcationOptions};
/// use dea_dynamics::Model;
/// let options = BifurcationOptions { settle_periods: 100, points: 20, ..BifurcationOptions::default() };
/// let d = bifurcation_diagram(&Model::paper(), 0.0, 24.1, &[2e3], &options)?;
/// let s = d[0].as_ref().unwrap();
/// // The paper's 2 kV orbit: period 1, and nearby motions converge to it.
/// assert_eq!(s.period, Some(1));
/// assert!(s.lyapunov < 0.0);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn bifurcation_diagram(
    model: &Model,
    bias: f64,
    frequency: f64,
    amplitudes: &[f64],
    options: &BifurcationOptions,
) -> Result<Vec<Result<BifurcationSlice, AnalysisError>>, AnalysisError> {
    options.validate()?;
    // The bias and the frequency are checked once, before any work.
    SineDrive::new(SineVoltages {
        bias,
        amplitude: 0.0,
    })?
    .at(frequency)?;
    for &a in amplitudes {
        check::finite("amplitudes", a)?;
    }
    let rest = [model.actuator().reference_position(), 0.0];
    let mut state = rest;
    let mut out = Vec::with_capacity(amplitudes.len());
    for &a in amplitudes {
        let slice = slice_at(model, bias, a, frequency, state, options);
        state = match &slice {
            Ok((_, last)) => *last,
            Err(_) => rest,
        };
        out.push(slice.map(|(s, _)| s));
    }
    Ok(out)
}

fn slice_at(
    model: &Model,
    bias: f64,
    amplitude: f64,
    frequency: f64,
    start: [f64; 2],
    options: &BifurcationOptions,
) -> Result<(BifurcationSlice, [f64; 2]), AnalysisError> {
    let forcing = SineDrive::new(SineVoltages { bias, amplitude })?.at(frequency)?;
    forcing.check_below_failure(model.films())?;
    let settled = settle(model, &forcing, start, options)?;
    let period = forcing.period();
    let (section, lyapunov, end) = record(model, &forcing.to_drive(), period, settled, options)?;
    let l0 = model.actuator().geometry().support_length();
    let same = |a: &[f64; 2], b: &[f64; 2]| {
        (a[0] - b[0]).abs() <= options.period_tolerance * l0
            && (a[1] - b[1]).abs() * period <= options.period_tolerance * l0
    };
    let period_of = (1..=16.min(section.len().saturating_sub(1)).max(1)).find(|&p| {
        section.len() > p && (0..section.len() - p).all(|k| same(&section[k], &section[k + p]))
    });
    Ok((
        BifurcationSlice {
            amplitude,
            section,
            lyapunov,
            period: period_of,
        },
        end,
    ))
}

/// The stroboscopic point after the transient from `start` has settled under `forcing`.
fn settle(
    model: &Model,
    forcing: &SineForcing,
    start: [f64; 2],
    options: &BifurcationOptions,
) -> Result<[f64; 2], AnalysisError> {
    let drive = forcing.to_drive();
    let period = forcing.period();
    let frequency = forcing.frequency();
    let zeta = model.damping().at_frequency(frequency);
    let damping_time = if zeta > 0.0 {
        2.0 * model.mass() / zeta
    } else {
        0.0
    };
    // Settle in chunks of whole periods (so that recording starts at the drive's phase 0):
    // at least `settle_periods`, then until a chunk moves the stroboscopic point by less than
    // a thousandth of the period tolerance, or for at most `settle_damping_times` damping
    // times (a transient that has decayed by e^-15 has settled whatever it looks like).
    #[allow(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss
    )]
    let cap = (options.settle_damping_times * damping_time / period)
        .ceil()
        .max(0.0) as usize;
    let cap = cap.max(options.settle_periods);
    let l0 = model.actuator().geometry().support_length();
    let still = 1e-3 * options.period_tolerance * l0;
    // After three damping times of settling (at least `settle_periods`), the transient's
    // overshoot is over and what is left is the slow decay onto an attractor. When Newton's
    // method on the period map (a few iterations, no restart) reaches a stable orbit from the
    // current state, that orbit is where the decay is headed: the settling jumps there and the
    // next chunk checks that it is still, instead of waiting out the last factors of e^-15.
    // No convergence, or an unstable orbit, and the settling goes on as before.
    let shooting = ShootingOptions {
        solver: options.solver,
        max_iterations: 8,
        ..ShootingOptions::default()
    };
    #[allow(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss
    )]
    let jump_at = ((3.0 * damping_time / period).ceil().max(0.0) as usize)
        .max(options.settle_periods)
        .min(cap);
    let mut jumped = false;
    let mut x = start;
    let mut done = 0;
    while done < cap {
        if !jumped && done >= jump_at {
            jumped = true;
            if let Some(orbit) = nearby_stable_orbit(model, forcing, x, &shooting) {
                x = orbit;
            }
        }
        let n = SETTLE_CHUNK.min(cap - done);
        #[allow(clippy::cast_precision_loss)]
        let run = simulate(
            model,
            &drive,
            &Sampling::Times(vec![0.0, period * n as f64]),
            &SimulationOptions {
                solver: options.solver,
                initial: Some(x),
                ..SimulationOptions::default()
            },
        )?;
        if let Some(ev) = run.event {
            return Err(AnalysisError::TransientStopped(ev));
        }
        let next = [run.position[1], run.velocity[1]];
        let moved = (next[0] - x[0]).abs().max((next[1] - x[1]).abs() * period);
        x = next;
        done += n;
        if done >= options.settle_periods && n == SETTLE_CHUNK && moved <= still {
            break;
        }
    }
    Ok(x)
}

/// What [`record`] gives: the stroboscopic points, the largest Lyapunov exponent (1/s), and
/// the state after the last period.
type Record = (Vec<[f64; 2]>, f64, [f64; 2]);

/// `options.points` stroboscopic points from `x` under `drive` of `period`, the largest
/// Lyapunov exponent along them, and the state after the last period.
fn record(
    model: &Model,
    drive: &Drive,
    period: f64,
    mut x: [f64; 2],
    options: &BifurcationOptions,
) -> Result<Record, AnalysisError> {
    let mut section = Vec::with_capacity(options.points);
    // A tangent vector of unit length in scaled units (m, and m/s over the angular frequency
    // of the period), in which a near-harmonic rotation is nearly circular, so that the
    // growth per period oscillates little about its mean.
    let scale = period / std::f64::consts::TAU;
    let scaled = |w: [f64; 2]| (w[0] * w[0] + (w[1] * scale) * (w[1] * scale)).sqrt();
    let mut v = [1.0, 0.0];
    let mut log_growth = 0.0;
    for _ in 0..options.points {
        section.push(x);
        // The drive is periodic with the period, so every period starts at phase 0.
        let map = flow_map(model, drive, 0.0, x, period, &options.solver)?;
        let j = map.jacobian;
        let w = [
            j[0][0] * v[0] + j[0][1] * v[1],
            j[1][0] * v[0] + j[1][1] * v[1],
        ];
        let norm = scaled(w);
        log_growth += norm.ln();
        v = [w[0] / norm, w[1] / norm];
        x = map.state;
    }
    #[allow(clippy::cast_precision_loss)]
    let lyapunov = log_growth / (period * options.points as f64);
    Ok((section, lyapunov, x))
}
