//! The switch on problems with closed forms whose stiffness changes along the run.

use super::*;
use std::cell::Cell;

/// Prothero and Robinson's trick for a damped oscillator: y′ = A(t) (y − g) + g′ with
/// A = [[0, 1], [−ω₀², −c(t)]] and g = (sin Ωt, Ω cos Ωt) has y = g from y(0) = g(0) for any
/// c(t) (Ω below ω₀ = 50 s⁻¹). Here c = 0.1 s⁻¹ while |t − 5| < 3.5 (lightly damped, the eigenvalues ±50i) and 10⁴
/// outside (overdamped: −10⁴ and −0.25), as the film under Eq. 12 in the Fig. 7c sweep.
struct Changing {
    omega: f64,
    calls: Cell<u64>,
    /// c outside the middle: 10⁴, or 0.1 for a run that is nowhere stiff.
    outside: f64,
}

const OMEGA0: f64 = 50.0;

impl Changing {
    fn damping(&self, t: f64) -> f64 {
        if (t - 5.0).abs() < 3.5 {
            0.1
        } else {
            self.outside
        }
    }
    fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        [(w * t).sin(), w * (w * t).cos()]
    }
}

impl Ode<2> for Changing {
    fn derivative(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        self.calls.set(self.calls.get() + 1);
        let w = self.omega;
        let g = self.exact(t);
        let dg = [w * (w * t).cos(), -w * w * (w * t).sin()];
        let e = [x[0] - g[0], x[1] - g[1]];
        dx[0] = e[1] + dg[0];
        dx[1] = -OMEGA0 * OMEGA0 * e[0] - self.damping(t) * e[1] + dg[1];
    }
    fn roots(&self, _t: f64, x: &[f64; 2], g: &mut [f64]) {
        // Positive until y first reaches 0.99 (y = sin Ωt: at Ωt = asin 0.99).
        if let Some(g0) = g.first_mut() {
            *g0 = 0.99 - x[0];
        }
    }
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, t: f64, _x: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        crate::stepper::leading(j, [[0.0, -OMEGA0 * OMEGA0], [1.0, -self.damping(t)]]);
        true
    }
}

fn settings(roots: usize) -> Settings {
    Settings {
        rtol: 1e-10,
        atol: 1e-10,
        max_steps: 10_000_000,
        roots,
        pause_after: usize::MAX,
    }
}

/// The largest error in y₁ over 2001 samples in [0, 10], the force evaluations and the
/// counts.
/// `method` None: the switch.
fn run(method: Option<Choice>, omega: f64, outside: f64) -> (f64, u64, Counts) {
    let ode = Changing {
        omega,
        calls: Cell::new(0),
        outside,
    };
    let times: Vec<f64> = (0..=2000).map(|i| f64::from(i) / 200.0).collect();
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let mut sampler = |upto: f64, at: &mut dyn FnMut(f64) -> [f64; 2]| {
        while next < times.len() && times[next] <= upto {
            let t = times[next];
            worst = worst.max((at(t)[0] - (omega * t).sin()).abs());
            next += 1;
        }
    };
    let s = settings(0);
    let y0 = ode.exact(0.0);
    let (end, counts) = match method {
        None => integrate(&ode, &s, y0, 0.0, 10.0, &mut sampler),
        Some(Choice::Dop853) => rk8::integrate(&ode, &s, y0, 0.0, 10.0, &mut sampler),
        Some(Choice::Bdf) => bdf::integrate(&ode, &s, y0, 0.0, 10.0, &mut sampler),
    }
    .unwrap();
    assert_eq!(end, End::Reached);
    assert_eq!(next, times.len());
    (worst, ode.calls.get(), counts)
}

/// Stiff, then lightly damped, then stiff again: the switch meets the tolerance as each
/// method does, with a fifth fewer force evaluations than DOP853 alone (which pays for the
/// stiff stretches) and a fifth fewer steps than BDF alone (which pays for the oscillatory
/// one).
#[test]
fn a_run_stiff_in_parts_costs_less_than_either_method() {
    // At Ω = 20 s⁻¹ BDF alone, of order 6 there, follows the middle in fewer steps than the
    // switch (5193 against 5493), whose BDF trials start again at order 1; at 30 s⁻¹ the
    // middle is the explicit pair's (auto 5202 steps, BDF alone 7821).
    let omega = 30.0;
    let (e_auto, n_auto, c_auto) = run(None, omega, 1e4);
    let (e_rk, n_rk, c_rk) = run(Some(Choice::Dop853), omega, 1e4);
    let (e_bdf, n_bdf, c_bdf) = run(Some(Choice::Bdf), omega, 1e4);
    let all = format!(
        "auto {e_auto:e} {n_auto} {c_auto:?}, dop853 {e_rk:e} {n_rk} {c_rk:?}, bdf {e_bdf:e} {n_bdf} {c_bdf:?}"
    );
    for e in [e_auto, e_rk, e_bdf] {
        assert!(e < 2e-8, "{all}");
    }
    let steps = |c: Counts| c.accepted + c.rejected;
    assert!(5 * n_auto < 4 * n_rk, "{all}");
    assert!(5 * steps(c_auto) < 4 * steps(c_bdf), "{all}");
}

/// The run stops at the root where the closed form says, in the smooth middle stretch after
/// the switch has run the stiff start: y = sin ωt first reaches 0.99 at ωt = asin 0.99, t ≈
/// 2.86 s for ω = 1/2.
#[test]
fn the_run_stops_at_the_root() {
    let omega = 0.5;
    let ode = Changing {
        omega,
        calls: Cell::new(0),
        outside: 1e4,
    };
    let y0 = ode.exact(0.0);
    let (end, _) = integrate(&ode, &settings(1), y0, 0.0, 10.0, &mut |_, _| {}).unwrap();
    let End::Root { time, index, state } = end else {
        panic!("no root: {end:?}");
    };
    let exact = 0.99_f64.asin() / omega;
    assert_eq!(index, 0);
    assert!(
        (time - exact).abs() < 1e-6,
        "root at {time}, closed form {exact}"
    );
    assert!((state[0] - 0.99).abs() < 1e-7, "{state:?}");
}

/// Where the run is nowhere stiff (c = 0.1 throughout, h ρ far below `GATE`) the switch
/// never tries BDF: DOP853 alone, restarted at each stretch, within a few per cent of its
/// evaluations and with its accuracy.
#[test]
fn a_run_that_is_nowhere_stiff_stays_with_dop853() {
    let (e_auto, n_auto, c_auto) = run(None, 20.0, 0.1);
    let (e_rk, n_rk, c_rk) = run(Some(Choice::Dop853), 20.0, 0.1);
    let all = format!("auto {e_auto:e} {n_auto} {c_auto:?}, dop853 {e_rk:e} {n_rk} {c_rk:?}");
    assert_eq!(c_auto.newton_iterations, 0, "{all}");
    assert!(e_auto < 3.0 * e_rk.max(1e-10), "{all}");
    assert!(100 * n_auto < 105 * n_rk, "{all}");
}
