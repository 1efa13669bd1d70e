//! The pair on problems with closed forms: a harmonic oscillator's samples, the orders of
//! the step and of the dense output, a root's time, the step cap.

use super::*;
use std::cell::Cell;

/// x″ = −ω² x from x = 1 at rest: x = cos ωt. The root function x + 1/2 first reaches
/// zero at t = (2π/3)/ω.
struct Oscillator {
    omega: f64,
    calls: Cell<u64>,
}

impl Ode<2> for Oscillator {
    fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        self.calls.set(self.calls.get() + 1);
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
    fn roots(&self, _t: f64, x: &[f64; 2], g: &mut [f64]) {
        if let Some(g0) = g.first_mut() {
            *g0 = x[0] + 0.5;
        }
    }
    fn failed(&self) -> bool {
        false
    }
}

fn settings(rtol: f64, roots: usize) -> Settings {
    Settings {
        rtol,
        atol: rtol,
        max_steps: 1_000_000,
        roots,
        pause_after: usize::MAX,
    }
}

/// The largest error over samples at 1000 times in [0, t_end], and the accepted steps.
fn run(omega: f64, rtol: f64, t_end: f64) -> (f64, usize) {
    let ode = Oscillator {
        omega,
        calls: Cell::new(0),
    };
    let times: Vec<f64> = (0..=1000).map(|i| t_end * f64::from(i) / 1000.0).collect();
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let (end, counts) = integrate(
        &ode,
        &settings(rtol, 0),
        [1.0, 0.0],
        0.0,
        t_end,
        &mut |upto, interp| {
            while next < times.len() && times[next] <= upto {
                let t = times[next];
                let x = interp(t);
                worst = worst
                    .max((x[0] - (omega * t).cos()).abs())
                    .max((x[1] + omega * (omega * t).sin()).abs() / omega);
                next += 1;
            }
        },
    )
    .unwrap();
    assert_eq!(end, End::Reached);
    assert_eq!(next, times.len());
    (worst, counts.accepted)
}

/// The samples (from the dense output between steps) follow the closed form to about the
/// tolerance, and the error falls as the tolerance does.
#[test]
fn follows_the_closed_form() {
    let mut previous = f64::INFINITY;
    for rtol in [1e-5, 1e-8, 1e-11] {
        let (err, steps) = run(2.0 * std::f64::consts::PI, rtol, 10.0);
        assert!(
            err < 200.0 * rtol,
            "rtol {rtol}: error {err:e} in {steps} steps"
        );
        assert!(err < previous);
        previous = err;
    }
}

/// Steps of fixed length (tolerance out of play): the method is of order 8 and its dense
/// output of order 7, so halving h divides one step's end error by at least 2⁹ and the
/// mid-step error by at least 2⁸ (local errors; on this linear problem the stability
/// polynomial happens to match one more term, 2¹⁰).
#[test]
fn the_orders_are_eight_and_seven() {
    let ode = Oscillator {
        omega: 1.0,
        calls: Cell::new(0),
    };
    let errors = |h: f64| -> (f64, f64) {
        let mut step = Step {
            t: 0.0,
            h,
            y: [1.0, 0.0],
            y_new: [0.0; 2],
            k: [[0.0; 2]; STAGES],
            dense: None,
        };
        ode.derivative(0.0, &step.y, &mut step.k[0]);
        for i in 1..STEP_STAGES {
            let x = combine(&step.y, h, &A[i], &step.k, i);
            ode.derivative(C[i] * h, &x, &mut step.k[i]);
        }
        let y: [f64; 2] = std::array::from_fn(|n| {
            step.y[n] + h * (0..STEP_STAGES).map(|j| B[j] * step.k[j][n]).sum::<f64>()
        });
        step.y_new = y;
        ode.derivative(h, &y, &mut step.k[STEP_STAGES]);
        let mid = step.at(&ode, 0.3 * h);
        ((y[0] - h.cos()).abs(), (mid[0] - (0.3 * h).cos()).abs())
    };
    let (e1, m1) = errors(1.0);
    let (e2, m2) = errors(0.5);
    let end_ratio = e1 / e2;
    let mid_ratio = m1 / m2;
    assert!(
        end_ratio > 2f64.powf(8.7),
        "end: {e1:e} / {e2:e} = {end_ratio}"
    );
    assert!(
        mid_ratio > 2f64.powf(7.7),
        "mid-step: {m1:e} / {m2:e} = {mid_ratio}"
    );
}

/// At a tight tolerance the pair takes few steps on a smooth problem: 10 periods at 10⁻¹⁰
/// in fewer than 40 steps a period.
#[test]
fn takes_long_steps() {
    let (_, steps) = run(2.0 * std::f64::consts::PI, 1e-10, 10.0);
    assert!(steps < 400, "{steps} steps");
}

/// The root x = −1/2 of cos ωt is found at (2π/3)/ω, the run stops there, and the last
/// sample is the state at the root.
// The last sample is the root's own time and state, not a value near them.
#[allow(clippy::float_cmp)]
#[test]
fn locates_a_root() {
    let omega = 3.0;
    let ode = Oscillator {
        omega,
        calls: Cell::new(0),
    };
    let mut last = (0.0, [0.0; 2]);
    let (end, _) = integrate(
        &ode,
        &settings(1e-10, 1),
        [1.0, 0.0],
        0.0,
        5.0,
        &mut |upto, interp| last = (upto, interp(upto)),
    )
    .unwrap();
    let want = 2.0 * std::f64::consts::PI / 3.0 / omega;
    let End::Root { time, index, state } = end else {
        panic!("no root: {end:?}");
    };
    assert_eq!(index, 0);
    assert!((time - want).abs() < 1e-9, "{time} against {want}");
    assert_eq!(last.0, time);
    assert_eq!(last.1, state);
    assert!((state[0] + 0.5).abs() < 1e-9);
}

/// The step cap is an error that names it.
#[test]
fn the_step_cap_is_an_error() {
    let ode = Oscillator {
        omega: 100.0,
        calls: Cell::new(0),
    };
    let mut s = settings(1e-10, 0);
    s.max_steps = 10;
    let e = integrate(&ode, &s, [1.0, 0.0], 0.0, 10.0, &mut |_, _| {}).unwrap_err();
    let Some(time) = e.time() else {
        panic!("{e:?} has no time")
    };
    assert_eq!(
        e,
        StepError::TooManySteps {
            time,
            max_steps: 10
        }
    );
    assert!(time > 0.0 && time < 10.0, "{e:?}");
}

/// x″ = −ω² x − 2γ x′, with or without its Jacobian.
struct Damped {
    omega: f64,
    gamma: f64,
    with_jacobian: bool,
}

impl Ode<2> for Damped {
    fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0] - 2.0 * self.gamma * x[1];
    }
    fn roots(&self, _t: f64, _x: &[f64; 2], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, _x: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        crate::stepper::leading(
            j,
            [[0.0, -self.omega * self.omega], [1.0, -2.0 * self.gamma]],
        );
        self.with_jacobian
    }
}

/// The largest error against the closed form at 10 samples a second from t = 80 (where the
/// oscillation has decayed below 10⁻¹⁷), and the rejected steps before and after t = 80, of
/// a damped oscillation from x = 1 at rest held to t = 200 at rtol 1e-8, atol 1e-12.
fn hold(with_jacobian: bool) -> (f64, usize, usize) {
    let (omega, gamma) = (2.0 * std::f64::consts::PI * 10.0, 0.5);
    let ode = Damped {
        omega,
        gamma,
        with_jacobian,
    };
    let wd = (omega * omega - gamma * gamma).sqrt();
    let exact = |t: f64| (-gamma * t).exp() * ((wd * t).cos() + gamma / wd * (wd * t).sin());
    let s = Settings {
        rtol: 1e-8,
        atol: 1e-12,
        max_steps: 10_000_000,
        roots: 0,
        pause_after: usize::MAX,
    };
    let run = |t_end: f64, worst: &mut f64| {
        let mut next = 800_u32;
        let (end, counts) = integrate(&ode, &s, [1.0, 0.0], 0.0, t_end, &mut |upto, interp| {
            while f64::from(next) * 0.1 <= upto {
                let t = f64::from(next) * 0.1;
                *worst = worst.max((interp(t)[0] - exact(t)).abs());
                next += 1;
            }
        })
        .unwrap();
        assert_eq!(end, End::Reached);
        counts.rejected
    };
    let mut worst = 0.0;
    let before = run(80.0, &mut 0.0);
    let all = run(200.0, &mut worst);
    (worst, before, all - before)
}

/// Held at rest, the step is kept inside the stability region by the Jacobian: the hold takes
/// no rejected step and stays within the absolute tolerance. Without the Jacobian the step
/// hunts at the region's edge (measured: 401 of some 1400 steps rejected) and the error
/// passes 20 atol.
#[test]
fn a_hold_at_rest_stays_inside_the_stability_region() {
    let (worst, _, rejected) = hold(true);
    assert!(worst <= 1e-12, "{worst:e} off");
    assert_eq!(rejected, 0);
    let (worst, _, rejected) = hold(false);
    assert!(
        worst > 1e-12 && rejected > 100,
        "{worst:e}, {rejected} rejected"
    );
}
