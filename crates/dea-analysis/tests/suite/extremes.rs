//! The extremes of docs/numerics.md that the other suites do not already cover: voltages just
//! below and above failure, no or tiny damping, very high drive frequencies, and solver
//! failures reported as errors.

#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::panic, missing_docs)]

use dea_analysis::AnalysisError;
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::SineForcing;
use dea_analysis::harmonic::{HarmonicOptions, harmonic_balance};
use dea_analysis::linear::natural_frequency;
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{Damping, EventKind, Model};

/// Just below the failure voltage every analysis answers; just above it, each says which
/// failure and where.
#[test]
fn just_below_and_just_above_failure() {
    let m = Model::paper();
    let f = failure(m.actuator(), &FailureOptions::default()).unwrap();
    let below = f.voltage * (1.0 - 1e-9);
    let above = f.voltage * (1.0 + 1e-9);
    assert!(natural_frequency(&m.oscillator(), below).is_ok());
    match natural_frequency(&m.oscillator(), above) {
        Err(AnalysisError::PastFailure {
            mode,
            critical_voltage,
            ..
        }) => {
            assert_eq!(mode, f.mode);
            assert_eq!(critical_voltage, f.voltage);
        }
        other => panic!("expected PastFailure, got {other:?}"),
    }
    // The static equilibrium itself still exists past failure (it is mechanics); its
    // displacement there is the failure displacement to within the walk's tolerance.
    let eq = equilibrium(m.actuator(), f.voltage, &EquilibriumOptions::default()).unwrap();
    let l0 = m.actuator().geometry().support_length();
    assert!((eq.displacement - f.displacement).abs() < 1e-9 * l0);
    assert!(matches!(
        periodic_orbit(
            &m,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: above,
                frequency: 10.0
            })
            .unwrap(),
            None,
            &ShootingOptions::default()
        ),
        Err(AnalysisError::PastFailure { .. })
    ));
    assert!(matches!(
        harmonic_balance(
            &m,
            &SineForcing::new(Sine {
                bias: above,
                amplitude: 0.0,
                frequency: 10.0
            })
            .unwrap(),
            None,
            &HarmonicOptions::default()
        ),
        Err(AnalysisError::PastFailure { .. })
    ));
}

/// Without damping the orbit is found away from resonance with both multipliers on the unit
/// circle (their product is exactly 1), and with a tiny damping just inside it.
#[test]
fn undamped_and_barely_damped_orbits() {
    for (zeta, product) in [
        (0.0, 1.0),
        (1e-6, (-1e-6 * (0.5 / 15.0) / Model::paper().mass()).exp()),
    ] {
        let m = Model::paper()
            .with_damping(Damping::Constant(zeta))
            .unwrap();
        let o = periodic_orbit(
            &m,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: 15.0,
            })
            .unwrap(),
            None,
            &ShootingOptions::default(),
        )
        .unwrap();
        let [a, b] = o.multipliers;
        let p = a.re * b.re - a.im * b.im;
        assert!((p - product).abs() < 1e-7, "zeta {zeta}: product {p}");
        assert!((a.modulus() - 1.0).abs() < 1e-5);
        // Harmonic balance finds the same orbit.
        let h = harmonic_balance(
            &m,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: 15.0,
            })
            .unwrap(),
            None,
            &HarmonicOptions::default(),
        )
        .unwrap();
        assert!((h.amplitude / o.amplitude - 1.0).abs() < 1e-7);
    }
    // At the undamped resonance there is no bounded periodic answer to trust: shooting either
    // converges or says it did not; it never returns a guess.
    let m = Model::paper().with_damping(Damping::Constant(0.0)).unwrap();
    let fr = natural_frequency(&m.oscillator(), 0.0).unwrap().frequency;
    match periodic_orbit(
        &m,
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 0.5 * fr,
        })
        .unwrap(),
        None,
        &ShootingOptions::default(),
    ) {
        Ok(o) => assert!(o.residual <= 1e-12 && o.amplitude.is_finite()),
        Err(e) => assert_honest_failure(&e),
    }
}

/// The errors a steady-state method may honestly give on a valid question, each checked for
/// what it carries: a Newton that stalled (a finite, positive residual), an iterate that left
/// the admissible travel (a lock-up or a position past a frame), or a settling run that hit a
/// frame.
fn assert_honest_failure(e: &AnalysisError) {
    match e {
        AnalysisError::NoPeriodicOrbit { residual, .. } => {
            assert!(residual.is_finite() && *residual > 0.0, "{e}");
        }
        AnalysisError::OrbitLeavesTravel { cause, .. } => {
            assert!(cause.is_outside_travel(), "{e}");
        }
        AnalysisError::TransientStopped(event) => assert!(
            matches!(event.kind, EventKind::LowerFrame | EventKind::UpperFrame),
            "{e}"
        ),
        other => panic!("unexpected error {other}"),
    }
}

/// Far above resonance the block barely moves: the amplitude tends to the mass-controlled
/// limit F/(M Ω²) with Ω = 2 · 2πf the forcing's angular frequency.
#[test]
fn very_high_drive_frequency() {
    let m = Model::paper();
    let a = m.actuator();
    let f = 2000.0;
    let o = harmonic_balance(
        &m,
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: f,
        })
        .unwrap(),
        None,
        &HarmonicOptions::default(),
    )
    .unwrap();
    let eq = equilibrium(a, 2e3 / 2f64.sqrt(), &EquilibriumOptions::default()).unwrap();
    let force = a.split(eq.position).unwrap().electrical.abs() * 0.5 * 2e3 * 2e3;
    let omega = 2.0 * std::f64::consts::TAU * f;
    let limit = force / (m.mass() * omega * omega);
    assert!(
        (o.amplitude / limit - 1.0).abs() < 2e-3,
        "{} vs {}",
        o.amplitude,
        limit
    );
    // Far below the quasi-static response to the same forcing (F/k).
    let k = a.stiffness(eq.position, eq.voltage).unwrap();
    assert!(o.amplitude < 1e-3 * force / k);
}

/// A Newton that does not converge is an error with its residual, for both methods.
#[test]
fn non_convergence_is_an_error_with_the_residual() {
    let m = Model::paper();
    let drive = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .unwrap();
    let opts = ShootingOptions {
        max_iterations: 1,
        tolerance: 1e-300,
        ..ShootingOptions::default()
    };
    match periodic_orbit(&m, &drive, None, &opts) {
        Err(AnalysisError::NoPeriodicOrbit {
            frequency,
            iterations,
            residual,
        }) => {
            assert_eq!(frequency, 24.1);
            assert!(iterations >= 1 && residual.is_finite() && residual > 0.0);
        }
        other => panic!("expected NoPeriodicOrbit, got {other:?}"),
    }
    let hb = HarmonicOptions {
        max_iterations: 1,
        tolerance: 1e-300,
        ..HarmonicOptions::default()
    };
    match harmonic_balance(&m, &drive, None, &hb) {
        Err(AnalysisError::NoPeriodicOrbit {
            frequency,
            residual,
            ..
        }) => assert!(frequency == 24.1 && residual.is_finite() && residual > 0.0),
        other => panic!("expected NoPeriodicOrbit, got {other:?}"),
    }
}

/// Huge damping (stiff): the orbit is the quasi-static response, found without trouble.
#[test]
fn huge_damping() {
    let m = Model::paper().with_damping(Damping::Constant(1e3)).unwrap();
    let o = harmonic_balance(
        &m,
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 5.0,
        })
        .unwrap(),
        None,
        &HarmonicOptions::default(),
    )
    .unwrap();
    let s = periodic_orbit(
        &m,
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 5.0,
        })
        .unwrap(),
        None,
        &ShootingOptions {
            solver: dea_dynamics::SolverOptions {
                method: dea_dynamics::Method::Bdf,
                rtol: 1e-10,
                atol: 1e-16,
                ..Default::default()
            },
            ..ShootingOptions::default()
        },
    )
    .unwrap();
    assert!(
        (o.amplitude / s.amplitude - 1.0).abs() < 1e-6,
        "{} vs {}",
        o.amplitude,
        s.amplitude
    );
    assert!(s.stable);
}

mod any_design {
    use super::*;
    use dea_dynamics::strategies::actuator;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32),
        ..ProptestConfig::default()
    })]
        /// Every public analysis on any valid design: a finite answer that satisfies the model's
        /// identities, or a typed error; never a panic or a NaN.
        #[test]
        fn every_analysis_answers_or_says_why(a in actuator(), mass in 1e-3..1.0_f64, zeta in 0.01..10.0_f64, fr in 0.1..3.0_f64, load in 0.05..0.5_f64) {
            let model = Model::new(a, mass, Damping::Constant(zeta)).unwrap();
            let f = failure(&a, &FailureOptions::default()).unwrap();
            prop_assert!(f.voltage.is_finite() && f.voltage >= 0.0 && f.displacement >= 0.0);
            let n = natural_frequency(&model.oscillator(), 0.0).unwrap();
            prop_assert!(n.frequency.is_finite() && n.frequency > 0.0);
            let phi = load * f.voltage;
            let eq = equilibrium(&a, phi, &EquilibriumOptions::default()).unwrap();
            prop_assert!(eq.stable && eq.displacement >= 0.0);
            // The equilibrium balances the force: to the electrostatic term's rounding, plus the
            // rounding of r0, a difference of the two films' nearly equal pulls (about 1e-12 of
            // k0 L0, where the static inverse itself is ill-conditioned near D0).
            let s = a.split(eq.position).unwrap();
            let k0 = a.stiffness(a.reference_position(), 0.0).unwrap();
            let bound = 1e-9 * (phi * phi * s.electrical).abs() + 1e-12 * k0 * a.geometry().support_length();
            prop_assert!(s.restoring_force(phi).abs() <= bound, "R = {} > {bound}", s.restoring_force(phi));
            let drive = SineForcing::new(Sine { bias: 0.0, amplitude: phi, frequency: fr * n.frequency }).unwrap();
            for result in [
                harmonic_balance(&model, &drive, None, &HarmonicOptions::default()).map(|o| (o.amplitude, o.mean)),
                periodic_orbit(&model, &drive, None, &ShootingOptions::default()).map(|o| (o.amplitude, o.mean)),
            ] {
                match result {
                    Ok((amp, mean)) => prop_assert!(amp.is_finite() && amp >= 0.0 && mean.is_finite()),
                    Err(e) => assert_honest_failure(&e),
                }
            }
        }
    }
}
