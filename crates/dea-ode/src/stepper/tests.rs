//! The root screen ([`Ode::screened_roots`]) on a problem with a closed form: a run whose
//! root functions are screened stops at the same root, bit for bit, as one whose root
//! functions are all evaluated, by both integrators.

use super::*;
use crate::{bdf, rk8};

/// x″ = −x from x = 1 at rest, x = cos t, with the root functions x + 1/2 (zero first at
/// t = 2π/3) and 2 − x (never zero). With `screen`, every positive root value at a step's
/// end is given as [`UNSEEN`]: the screen at its most aggressive, so that the step in which
/// the root lies starts from an unseen value.
struct Oscillator {
    screen: bool,
}

impl Ode<2> for Oscillator {
    fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = -x[0];
    }
    fn roots(&self, _t: f64, x: &[f64; 2], g: &mut [f64]) {
        g[0] = x[0] + 0.5;
        g[1] = 2.0 - x[0];
    }
    fn screened_roots(&self, t: f64, x: &[f64; 2], g: &mut [f64]) {
        self.roots(t, x, g);
        if self.screen {
            for v in g.iter_mut().filter(|v| **v > 0.0) {
                *v = UNSEEN;
            }
        }
    }
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, _x: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        crate::stepper::leading(j, [[0.0, -1.0], [1.0, 0.0]]);
        true
    }
}

type Integrate = fn(
    &Oscillator,
    &Settings,
    [f64; 2],
    f64,
    f64,
    &mut Sampler<'_, 2>,
) -> Result<(End<2>, Counts), StepError>;

/// How the run ended, its counts and every sample it handed over (at 100 Hz).
fn run(integrate: Integrate, screen: bool) -> (End<2>, Counts, Vec<[f64; 2]>) {
    let settings = Settings {
        rtol: 1e-9,
        atol: 1e-12,
        max_steps: 100_000,
        roots: 2,
        pause_after: usize::MAX,
    };
    let mut samples = Vec::new();
    let mut next = 0.0;
    let (end, counts) = integrate(
        &Oscillator { screen },
        &settings,
        [1.0, 0.0],
        0.0,
        10.0,
        &mut |upto, at| {
            while next <= upto {
                samples.push(at(next));
                next += 0.01;
            }
        },
    )
    .unwrap();
    (end, counts, samples)
}

#[test]
fn a_screened_root_is_found_bit_for_bit_as_an_evaluated_one() {
    let methods: [(&str, Integrate); 2] = [
        ("dop853", rk8::integrate::<2>),
        ("bdf", bdf::integrate::<2>),
    ];
    for (name, integrate) in methods {
        let screened = run(integrate, true);
        let plain = run(integrate, false);
        let End::Root { time, index, state } = screened.0 else {
            panic!("{name}: no root: {:?}", screened.0);
        };
        assert_eq!(index, 0, "{name}");
        let want = 2.0 * std::f64::consts::PI / 3.0;
        assert!(
            (time - want).abs() < 1e-6,
            "{name}: root at {time}, not {want}"
        );
        assert!((state[0] + 0.5).abs() < 1e-9, "{name}: {state:?}");
        assert_eq!(screened, plain, "{name}");
    }
}
