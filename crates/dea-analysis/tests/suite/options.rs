//! Every option of every analysis is validated and refused, never clamped: for each rule, an
//! invalid value drawn from the whole space of invalid values is refused with an error that
//! names the option.

#![allow(clippy::unwrap_used, clippy::panic, missing_docs)]

use dea_analysis::AnalysisError;
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::harmonic::{HarmonicOptions, Harmonics, harmonic_balance};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::poincare::{PoincareOptions, poincare_section};
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::settle::{SettleOptions, settled_amplitude};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::spectrum::{Sweep, SweepOptions, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium, static_curve};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Model, SolverOptions};
use proptest::prelude::*;

/// The key of the parameter an analysis refused (its name within its option's path), or a
/// failure of the test.
fn refused<T: std::fmt::Debug>(r: Result<T, AnalysisError>) -> String {
    match r {
        Err(AnalysisError::InvalidParameter(p)) => p.key(),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

/// Not a positive finite number: zero, negative, infinite or NaN.
fn not_positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        -1e300..0.0_f64,
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::NAN),
    ]
}

/// Not in (0, 1).
fn not_fraction() -> impl Strategy<Value = f64> {
    prop_oneof![not_positive(), 1.0..1e300_f64]
}

/// A solver with one invalid setting, and the setting's name.
fn bad_solver() -> impl Strategy<Value = (SolverOptions, &'static str)> {
    prop_oneof![
        not_fraction().prop_map(|rtol| (
            SolverOptions {
                rtol,
                ..SolverOptions::default()
            },
            "rtol"
        )),
        not_positive().prop_map(|atol| (
            SolverOptions {
                atol,
                ..SolverOptions::default()
            },
            "atol"
        )),
        Just((
            SolverOptions {
                max_steps: 0,
                ..SolverOptions::default()
            },
            "max_steps"
        )),
    ]
}

/// Shooting options with one invalid setting, and its name.
fn bad_shooting() -> impl Strategy<Value = (ShootingOptions, &'static str)> {
    let d = ShootingOptions::default();
    prop_oneof![
        not_positive().prop_map(move |tolerance| (ShootingOptions { tolerance, ..d }, "tolerance")),
        Just((
            ShootingOptions {
                max_iterations: 0,
                ..d
            },
            "max_iterations"
        )),
        (0..8_usize).prop_map(move |samples| (ShootingOptions { samples, ..d }, "samples")),
        bad_solver().prop_map(move |(solver, name)| (ShootingOptions { solver, ..d }, name)),
    ]
}

fn forcing() -> SineForcing {
    SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64),
        ..ProptestConfig::default()
    })]

    #[test]
    fn equilibrium_options(tolerance in not_positive(), zero_segments in any::<bool>()) {
        let o = if zero_segments {
            EquilibriumOptions { scan_segments: 0, ..EquilibriumOptions::default() }
        } else {
            EquilibriumOptions { tolerance, ..EquilibriumOptions::default() }
        };
        let want = if zero_segments { "scan_segments" } else { "tolerance" };
        prop_assert_eq!(refused(equilibrium(Model::paper().actuator(), 1e3, &o)), want);
    }

    #[test]
    fn static_curve_points(points in 0..2_usize) {
        prop_assert_eq!(refused(static_curve(Model::paper().actuator(), points)), "points");
    }

    #[test]
    fn failure_options(bad in not_positive(), which in 0..3_usize) {
        let d = FailureOptions::default();
        let (o, want) = match which {
            0 => (FailureOptions { steps: 0, ..d }, "steps"),
            1 => (FailureOptions { tolerance: bad, ..d }, "tolerance"),
            _ => (FailureOptions { margin_tolerance: bad, ..d }, "margin_tolerance"),
        };
        prop_assert_eq!(refused(failure(Model::paper().actuator(), &o)), want);
    }

    #[test]
    fn shooting_options((o, want) in bad_shooting()) {
        prop_assert_eq!(refused(periodic_orbit(&Model::paper(), &forcing(), None, &o)), want);
    }

    #[test]
    fn harmonic_options(harmonics in prop_oneof![Just(0_usize), 257..100_000_usize], bad in not_positive(), which in 0..3_usize) {
        let d = HarmonicOptions::default();
        if which == 0 {
            // The harmonics are refused where the number is made, by name.
            prop_assert_eq!(Harmonics::new(harmonics).map_err(|p| p.name), Err("harmonics"));
            return Ok(());
        }
        let (o, want) = match which {
            1 => (HarmonicOptions { tolerance: bad, ..d }, "tolerance"),
            _ => (HarmonicOptions { max_iterations: 0, ..d }, "max_iterations"),
        };
        prop_assert_eq!(refused(harmonic_balance(&Model::paper(), &forcing(), None, &o)), want);
    }

    #[test]
    fn response_options(
        (shooting, shooting_name) in bad_shooting(),
        (solver, solver_name) in bad_solver(),
        tolerance in not_fraction(),
        harmonics in prop_oneof![Just(0_usize), 257..100_000_usize],
        which in 0..4_usize,
    ) {
        let d = ResponseOptions::default();
        let stability = match solver_name {
            "rtol" => "stability_solver.rtol",
            "atol" => "stability_solver.atol",
            _ => "stability_solver.max_steps",
        };
        if which == 3 {
            // The harmonics are refused where the number is made, by name.
            prop_assert_eq!(Harmonics::new(harmonics).map_err(|p| p.name), Err("harmonics"));
            return Ok(());
        }
        let (o, want) = match which {
            0 => (ResponseOptions { shooting, ..d }, shooting_name),
            1 => (ResponseOptions { stability_solver: solver, ..d }, stability),
            _ => (ResponseOptions { resonance_tolerance: tolerance, ..d }, "resonance_tolerance"),
        };
        let drive = SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 }).unwrap();
        prop_assert_eq!(refused(frequency_response(&Model::paper(), &drive, &[20.0, 21.0], &o)), want);
    }

    #[test]
    fn response_frequencies(f in prop::collection::vec(-1e3..1e3_f64, 0..6), bad in not_positive()) {
        // Any list that is empty, holds a value that is not positive, or does not increase.
        let mut f = f;
        if !f.is_empty() && f.windows(2).all(|w| w[1] > w[0]) && f[0] > 0.0 {
            f.push(bad);
        }
        let drive = SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 }).unwrap();
        prop_assert_eq!(refused(frequency_response(&Model::paper(), &drive, &f, &ResponseOptions::default())), "frequencies");
    }

    #[test]
    fn identify_options(bad in not_positive(), which in 0..4_usize, (shooting, shooting_name) in bad_shooting()) {
        let d = IdentifyOptions::default();
        let (o, want) = match which {
            0 => (IdentifyOptions { lower: bad, ..d }, "lower"),
            1 => (IdentifyOptions { upper: d.lower * 0.5, ..d }, "upper"),
            2 => (IdentifyOptions { tolerance: bad, ..d }, "tolerance"),
            _ => (IdentifyOptions { shooting, ..d }, shooting_name),
        };
        prop_assert_eq!(refused(identify_damping(&Model::paper(), &forcing(), 1e-4, &o)), want);
    }

    #[test]
    fn settle_options(bad in not_positive(), few in 0..8_usize, which in 0..3_usize) {
        let d = SettleOptions::default();
        let (o, want) = match which {
            0 => (SettleOptions { change: bad, ..d }, "change"),
            1 => (SettleOptions { samples_per_period: few, ..d }, "samples_per_period"),
            _ => (SettleOptions { max_periods: few.min(1), ..d }, "max_periods"),
        };
        prop_assert_eq!(refused(settled_amplitude(&Model::paper(), &forcing(), None, &o)), want);
    }

    #[test]
    fn poincare_counts(zero_periods in any::<bool>()) {
        let (periods, spp, want) = if zero_periods { (0, 20, "periods") } else { (10, 0, "samples_per_period") };
        let o = PoincareOptions { periods, samples_per_period: spp, ..PoincareOptions::default() };
        let r = poincare_section(&Model::paper(), &forcing(), &o);
        prop_assert_eq!(refused(r), want);
    }

    #[test]
    fn sweep_settings(bad in not_positive(), which in 0..2_usize) {
        let sweep = Sweep::paper(SineVoltages { bias: 0.0, amplitude: 2e3 }).unwrap();
        let (duration, rate, want) = if which == 0 { (bad, 1e3, "duration") } else { (1.0, bad, "sample_rate") };
        let o = SweepOptions { duration, sample_rate: rate, ..SweepOptions::default() };
        prop_assert_eq!(refused(swept_sine(&Model::paper(), &sweep, &o)), want);
    }
}
