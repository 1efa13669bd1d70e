//! Accuracy on request for transients, over random designs and drives: the answer's true error
//! (against a run at rtol 1e-13) is within the requested tolerance, and the reported estimate
//! is not below the true error by more than a factor of 3 (docs/numerics.md records a large
//! run; the default suite draws 12 cases, `DEA_ACCURACY_CASES` more).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_analysis::AnalysisError;
use dea_analysis::accuracy::simulate_to_tolerance;
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::linear::natural_frequency;
use dea_dynamics::strategies::actuator;
use dea_dynamics::{Damping, Drive, Model, Sampling, SimulationOptions, SolverOptions, simulate};
use proptest::prelude::Strategy;

/// The factor by which an estimate may fall below the true error.
const ESTIMATE_FACTOR: f64 = 3.0;

fn cases() -> u32 {
    std::env::var("DEA_ACCURACY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12)
}

/// One random case: the true error, the estimate and the tolerance, or None where the run
/// stops at an event (no tolerance question) or the design has no natural frequency.
#[allow(clippy::too_many_arguments)]
fn case(
    a: dea_dynamics::Actuator,
    mass: f64,
    zeta: f64,
    drive_fraction: f64,
    bias_fraction: f64,
    frequency_ratio: f64,
    log_tolerance: f64,
) -> Option<(f64, f64, f64)> {
    let model = Model::new(a, mass, Damping::Constant(zeta)).unwrap();
    let fail = failure(model.actuator(), &FailureOptions::default())
        .unwrap()
        .voltage;
    let bias = bias_fraction * fail;
    let amplitude = drive_fraction * (fail - bias);
    let f = frequency_ratio * 0.5 * natural_frequency(&model.oscillator(), 0.0).ok()?.frequency;
    let drive = Drive::Sine {
        bias,
        amplitude,
        frequency: f,
    };
    let sampling = Sampling::Rate {
        rate: 20.0 * f,
        duration: 10.0 / f,
    };
    let l0 = model.actuator().geometry().support_length();
    let tolerance = 10f64.powf(log_tolerance) * l0;
    let answer = simulate_to_tolerance(
        &model,
        &drive,
        &sampling,
        tolerance,
        &SimulationOptions::default(),
    );
    let (run, acc) = match answer {
        Ok(r) => r,
        // A run that stops at a frame or a film limit has no tolerance question.
        Err(AnalysisError::TransientStopped(_)) => return None,
        Err(e) => panic!("{e}"),
    };
    let reference = simulate(
        &model,
        &drive,
        &sampling,
        &SimulationOptions {
            solver: SolverOptions {
                rtol: 1e-13,
                atol: 1e-15,
                ..SolverOptions::default()
            },
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    if reference.event.is_some() {
        return None;
    }
    let truth = run
        .position
        .iter()
        .zip(&reference.position)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    Some((truth, acc.error_estimate, tolerance))
}

fn drawn() -> impl Strategy<Value = (dea_dynamics::Actuator, f64, f64, f64, f64, f64, f64)> {
    (
        actuator(),
        0.005_f64..0.03,
        0.02_f64..1.0,
        0.05_f64..0.6,
        0.0_f64..0.3,
        0.2_f64..1.5,
        -10.0_f64..-5.0,
    )
}

/// Over `DEA_ACCURACY_CASES` random cases (12 by default; docs/numerics.md records 10 000,
/// `DEA_ACCURACY_CASES=10000 cargo test --release -p dea-analysis --test accuracy -- --nocapture`):
/// in every case compared, the true error is within the tolerance, the estimate within it too,
/// and the estimate at most a factor [`ESTIMATE_FACTOR`] below the true error. Prints how often
/// each held and the worst ratios, then asserts that all held.
#[test]
fn the_answer_meets_the_tolerance_and_the_estimate_is_honest() {
    use proptest::test_runner::{Config, TestRunner};
    let n = cases();
    let mut runner = TestRunner::new(Config {
        cases: n,
        ..Config::default()
    });
    #[derive(Default)]
    struct Counts {
        compared: u32,
        within: u32,
        estimate_within: u32,
        honest: u32,
        stopped: u32,
        worst: f64,
        smallest_ratio: Option<f64>,
    }
    let counts = std::cell::RefCell::new(Counts::default());
    runner
        .run(&drawn(), |d| {
            let mut c = counts.borrow_mut();
            match case(d.0, d.1, d.2, d.3, d.4, d.5, d.6) {
                None => c.stopped += 1,
                Some((truth, estimate, tolerance)) => {
                    c.compared += 1;
                    c.within += u32::from(truth <= tolerance);
                    c.estimate_within += u32::from(estimate <= tolerance);
                    c.honest += u32::from(estimate * ESTIMATE_FACTOR >= truth);
                    c.worst = c.worst.max(truth / tolerance);
                    if truth > 0.0 {
                        let r = estimate / truth;
                        c.smallest_ratio = Some(c.smallest_ratio.map_or(r, |m| m.min(r)));
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let c = counts.into_inner();
    println!(
        "{n} cases: {} compared, {} stopped at an event; true error within the tolerance in {}, \
         estimate within the tolerance in {}, estimate within {ESTIMATE_FACTOR}x of the true \
         error in {}; worst true error / tolerance {:.3e}, smallest estimate / true error {:?}",
        c.compared, c.stopped, c.within, c.estimate_within, c.honest, c.worst, c.smallest_ratio
    );
    assert!(c.compared > 0);
    assert_eq!(c.within, c.compared, "a true error above the tolerance");
    assert_eq!(
        c.estimate_within, c.compared,
        "an estimate above the tolerance"
    );
    assert_eq!(
        c.honest, c.compared,
        "an estimate more than {ESTIMATE_FACTOR}x below the true error"
    );
}

#[test]
fn targets_that_cannot_be_met_are_refused_naming_the_floor() {
    let (model, drive) = (
        Model::paper(),
        Drive::Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 24.1,
        },
    );
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 0.1,
    };
    let o = SimulationOptions::default();
    for t in [0.0, -1e-9, f64::NAN, f64::INFINITY, 1e-16] {
        let e = simulate_to_tolerance(&model, &drive, &sampling, t, &o).unwrap_err();
        assert!(e.to_string().contains("tolerance"), "{t}: {e}");
    }
    let e = simulate_to_tolerance(&model, &drive, &sampling, 1e-16, &o).unwrap_err();
    assert!(e.to_string().contains("1e-13 L0"), "{e}");
}
