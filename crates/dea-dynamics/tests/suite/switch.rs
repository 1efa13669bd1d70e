//! `Method::Auto` (DOP853 and the crate's BDF, of order up to 6, by turns) against DOP853
//! alone on random designs whose damping overdamps them, where the switch runs BDF.
//!
//! The damping stays below 30 times critical and the drive above a third of the corner
//! frequency so that DOP853, held by stability there, finishes: at 294 times critical and
//! a tenth of the corner it did not within 2·10⁷ steps, where auto took 1626.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_dynamics::strategies::actuator;
use dea_dynamics::{Damping, Drive, Method, Model, Sampling, simulate};
use proptest::prelude::*;

use crate::common;
use common::options;

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(16),
        ..ProptestConfig::default()
    })]
    /// An overdamped film (ζ / (2 M ω₀) from 3 to 30) under a sine from a third of its corner
    /// frequency to ten times it, for ten periods, at a voltage below a third of the critical
    /// ones at D0: auto and
    /// DOP853 at rtol 1e-8 give the same motion to within 1e-6 of its swing (plus 100 atol).
    #[test]
    fn auto_follows_dop853_on_overdamped_films(
        a in actuator(),
        mass in 1e-3..1.0_f64,
        over in 3.0..30.0_f64,
        f_ratio in -0.5..1.0_f64,
        u in 0.05..1.0_f64,
    ) {
        let d0 = a.reference_position();
        let k0 = a.stiffness(d0, 0.0).unwrap();
        prop_assume!(k0 > 0.0);
        let w0 = (k0 / mass).sqrt();
        let zeta = over * 2.0 * mass * w0;
        let model = Model::new(a, mass, Damping::Constant(zeta)).unwrap();
        // The corner of the overdamped response: k/ζ.
        let corner = k0 / zeta / std::f64::consts::TAU;
        let f = corner * 10f64.powf(f_ratio);
        let c = a.critical_voltages(d0).unwrap();
        let phi = u * c.loss_of_tension.min(c.breakdown) / 3.0;
        let drive = Drive::Sine { bias: 0.0, amplitude: phi, frequency: f };
        let sampling = Sampling::Rate { rate: 50.0 * f, duration: 10.0 / f };
        let (lo, hi) = a.travel();
        let atol = 1e-14 * (hi - lo);
        let run = |m| simulate(&model, &drive, &sampling, &options(m, 1e-8, atol));
        let (auto, rk) = (run(Method::Auto), run(Method::Dop853));
        // A film whose motion is below a few atol (a soak drew one that moves by 1e-16 m on
        // a travel of 1 m): the step is set by the force's round-off, and auto's BDF stops
        // with "step size too small" where DOP853 gets through rejecting three steps in five.
        // Not what this property is about; the integrators' own tests are (docs/numerics.md).
        if let Ok(r) = &rk {
            let (mn, mx) = r.position.iter().fold((f64::MAX, f64::MIN), |(l, h), &d| (l.min(d), h.max(d)));
            prop_assume!(mx - mn > 10.0 * atol);
        }
        let (auto, rk) = match (auto, rk) {
            (Ok(x), Ok(y)) => (x, y),
            (x, y) => panic!("auto {x:?}, dop853 {y:?}"),
        };
        prop_assume!(auto.event.is_none() && rk.event.is_none());
        let (mn, mx) = rk.position.iter().fold((f64::MAX, f64::MIN), |(l, h), &d| (l.min(d), h.max(d)));
        let swing = mx - mn;
        let worst = auto.position.iter().zip(&rk.position).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        // The absolute tolerance's part: a swing of a few hundred atol (a film that barely
        // moves) agrees to some ten atol, not to 1e-6 of the swing.
        prop_assert!(
            worst <= 1e-6 * swing + 100.0 * atol,
            "{worst:e} of a swing {swing:e} ({:?} against {:?})", auto.stats, rk.stats
        );
    }
}
