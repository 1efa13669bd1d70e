//! Steady states and responses to a requested relative tolerance, over random designs and
//! drives: each point's true error (against shooting at rtol 1e-13, an independent method at a
//! far tighter setting) is within the tolerance, and its reported estimate is not below the
//! true error by more than a factor of 20 (docs/numerics.md records the large runs; the
//! default suite draws 12 cases from a fixed seed, `DEA_ACCURACY_CASES` more, and
//! `DEA_ACCURACY_RANDOM=1` a fresh seed).
// The tolerance comes back as it went in: exact comparison is right.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    missing_docs
)]

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency;
use dea_analysis::reasons::FailureKind;
use dea_analysis::response::{
    ChosenMethod, ResponseOptions, ResponsePoint, SteadyMethod, frequency_response,
};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_dynamics::SineVoltages;
use dea_dynamics::strategies::actuator;
use dea_dynamics::{Damping, Model, SolverOptions};

/// The factor by which an estimate may fall below the true error: over 8496 points of 3000
/// random cases (docs/numerics.md) the estimate was within a factor 3 at 8491, and the worst
/// fell below the true error by 17 (0.0586 of it); the true error was within the tolerance at
/// every point.
const ESTIMATE_FACTOR: f64 = 20.0;

/// The reference's own resolution (rtol 1e-13 over a period, extremes from 8192 samples):
/// a true error below it is not measured, and an estimate below it is not judged.
const REFERENCE_RESOLUTION: f64 = 1e-10;

fn cases() -> u32 {
    std::env::var("DEA_ACCURACY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12)
}

/// The reference orbit's amplitude and mean at one point: shooting at rtol 1e-13, Newton to
/// 1e-15 L0, 8192 samples, started from shooting's default answer;
/// None where shooting does not converge to that tightness.
fn reference(model: &Model, drive: &SineDrive, p: &ResponsePoint) -> Option<(f64, f64)> {
    let tight = ShootingOptions {
        solver: SolverOptions {
            rtol: 1e-13,
            atol: 1e-13 * 1e-3 * p.amplitude,
            ..SolverOptions::default()
        },
        tolerance: 1e-15,
        samples: 8192,
        ..ShootingOptions::default()
    };
    let forcing = drive.at(p.frequency).unwrap();
    let first = periodic_orbit(model, &forcing, None, &ShootingOptions::default()).ok()?;
    let o = periodic_orbit(model, &forcing, Some(first.start), &tight).ok()?;
    Some((o.amplitude, o.mean))
}

fn relative_error(p: &ResponsePoint, (amplitude, mean): (f64, f64)) -> f64 {
    ((p.amplitude - amplitude).abs() / amplitude).max((p.mean - mean).abs() / mean.abs())
}

/// One point compared: true error, estimate, tolerance, whether shooting answered.
type Compared = (f64, f64, f64, bool);

/// One random case: the points that could not be certified (`tolerance-not-met`, where the
/// round-off of D is a large part of the amplitude) and for each other point of a
/// three-frequency response with a reference, the true error, the estimate, the tolerance
/// and whether shooting answered; None where the design has no natural frequency or no point
/// has an orbit inside the limits.
fn case(
    a: dea_dynamics::Actuator,
    (mass, zeta): (f64, f64),
    (drive_fraction, bias_fraction): (f64, f64),
    frequency_ratio: f64,
    log_tolerance: f64,
) -> Option<(usize, Vec<Compared>)> {
    let model = Model::new(a, mass, Damping::Constant(zeta)).unwrap();
    let fail = failure(model.actuator(), &FailureOptions::default())
        .unwrap()
        .voltage;
    let bias = bias_fraction * fail;
    let drive = SineDrive::new(SineVoltages {
        bias,
        amplitude: drive_fraction * (fail - bias),
    })
    .unwrap();
    let fn0 = natural_frequency(&model.oscillator(), 0.0).ok()?.frequency;
    let f0 = frequency_ratio * fn0;
    let frequencies = [f0, 1.02 * f0, 1.04 * f0];
    let tolerance = 10f64.powf(log_tolerance);
    let options = ResponseOptions {
        method: SteadyMethod::Tolerance(tolerance),
        ..ResponseOptions::default()
    };
    let r = frequency_response(&model, &drive, &frequencies, &options).ok()?;
    let missed = r
        .failures
        .iter()
        .filter(|f| f.failure.kind == FailureKind::ToleranceNotMet)
        .count();
    Some((
        missed,
        r.points
            .iter()
            .filter_map(|p| {
                let acc = p
                    .accuracy
                    .expect("every point to a tolerance has its accuracy");
                assert_eq!(acc.tolerance, tolerance);
                let truth = relative_error(p, reference(&model, &drive, p)?);
                let shooting = matches!(acc.chosen, ChosenMethod::Shooting { .. });
                Some((truth, acc.error_estimate, tolerance, shooting))
            })
            .collect(),
    ))
}

/// Over `DEA_ACCURACY_CASES` random cases (12 by default; docs/numerics.md records 10 000,
/// `DEA_ACCURACY_CASES=10000 cargo test --release -p dea-analysis --test steady_accuracy -- --nocapture`):
/// at every point compared, the true error and the estimate are within the tolerance, and the
/// estimate at most a factor [`ESTIMATE_FACTOR`] below the true error wherever that error is
/// above [`REFERENCE_RESOLUTION`]. Prints how often each
/// held and the worst ratios, then asserts that all held.
#[test]
fn every_point_meets_the_tolerance_and_its_estimate_is_honest() {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    #[derive(Default)]
    struct Counts {
        compared: u32,
        within: u32,
        estimate_within: u32,
        honest: u32,
        skipped: u32,
        missed: usize,
        shooting: u32,
        within_3: u32,
        worst: f64,
        smallest_ratio: Option<f64>,
    }
    let n = cases();
    let config = Config {
        cases: n,
        ..Config::default()
    };
    // A fixed seed unless asked: the rare estimates far below the truth (two in 8496 points)
    // must not make the default suite fail one run in a hundred.
    let mut runner = if std::env::var_os("DEA_ACCURACY_RANDOM").is_some() {
        TestRunner::new(config)
    } else {
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
    };
    let counts = std::cell::RefCell::new(Counts::default());
    let drawn = (
        actuator(),
        (0.005_f64..0.03, 0.02_f64..1.0),
        (0.01_f64..0.6, 0.0_f64..0.3),
        0.3_f64..1.5,
        -9.0_f64..-3.0,
    );
    runner
        .run(&drawn, |(a, damped, drive, ratio, tol)| {
            let mut c = counts.borrow_mut();
            match case(a, damped, drive, ratio, tol) {
                None => c.skipped += 1,
                Some((missed, points)) => {
                    c.missed += missed;
                    for (truth, estimate, tolerance, shooting) in points {
                        c.compared += 1;
                        c.shooting += u32::from(shooting);
                        c.within += u32::from(truth <= tolerance);
                        c.estimate_within += u32::from(estimate <= tolerance);
                        let judged = truth > REFERENCE_RESOLUTION;
                        c.honest += u32::from(!judged || estimate * ESTIMATE_FACTOR >= truth);
                        c.within_3 += u32::from(!judged || estimate * 3.0 >= truth);
                        c.worst = c.worst.max(truth / tolerance);
                        if truth > 0.0 {
                            let r = estimate / truth;
                            c.smallest_ratio = Some(c.smallest_ratio.map_or(r, |m| m.min(r)));
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let c = counts.into_inner();
    println!(
        "{n} cases: {} points compared ({} by shooting), {} cases without a point, {} points not \
         certified; true error within the \
         tolerance at {}, estimate within the tolerance at {}, estimate within \
         {ESTIMATE_FACTOR}x of the true error at {} (within 3x at {}); worst true error / tolerance {:.3e}, \
         smallest estimate / true error {:?}",
        c.compared,
        c.shooting,
        c.skipped,
        c.missed,
        c.within,
        c.estimate_within,
        c.honest,
        c.within_3,
        c.worst,
        c.smallest_ratio
    );
    assert!(c.compared > 0);
    assert!(
        c.missed * 4 <= c.compared as usize,
        "too many points not certified"
    );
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

/// The paper's Fig. 7b response (2 kV, Eq. 12's damping) to 1e-6, against the reference at
/// every fourth point: within the tolerance, harmonic balance chosen with few harmonics.
#[test]
fn the_paper_response_meets_1e_minus_6() {
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .unwrap();
    let f: Vec<f64> = (0..50).map(|i| 15.0 + 20.0 * f64::from(i) / 49.0).collect();
    let options = ResponseOptions {
        method: SteadyMethod::Tolerance(1e-6),
        ..ResponseOptions::default()
    };
    let r = frequency_response(&model, &drive, &f, &options).unwrap();
    assert_eq!(r.points.len(), 50);
    for p in r.points.iter().step_by(4) {
        let acc = p.accuracy.unwrap();
        let truth = relative_error(p, reference(&model, &drive, p).unwrap());
        assert!(
            truth <= 1e-6 && acc.error_estimate <= 1e-6,
            "{p:?}: {truth}"
        );
        assert!(
            matches!(acc.chosen, ChosenMethod::HarmonicBalance { harmonics } if harmonics <= 8),
            "{acc:?}"
        );
    }
}

/// A tolerance that is not finite and positive, or below the floor, is refused naming it and
/// the floor.
#[test]
fn tolerances_out_of_range_are_refused() {
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .unwrap();
    for t in [0.0, -1e-6, f64::NAN, f64::INFINITY, 1e-11, 1.0] {
        let options = ResponseOptions {
            method: SteadyMethod::Tolerance(t),
            ..ResponseOptions::default()
        };
        let e = frequency_response(&Model::paper(), &drive, &[24.0], &options).unwrap_err();
        assert!(e.to_string().contains("tolerance"), "{t}: {e}");
    }
    let options = ResponseOptions {
        method: SteadyMethod::Tolerance(1e-11),
        ..ResponseOptions::default()
    };
    let e = frequency_response(&Model::paper(), &drive, &[24.0], &options).unwrap_err();
    assert!(e.to_string().contains("1e-10"), "{e}");
}
