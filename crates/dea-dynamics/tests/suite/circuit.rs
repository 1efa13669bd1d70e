//! The driving circuit against closed forms: with the block held (a very large mass, so that
//! the capacitance stays C(D0)), the film's voltage follows the RC step and sine responses,
//! with a leakage resistance the divider's, and a current limit gives the linear ramp I t / C
//! up to the switch the event locates. With the block free, the energy of every run balances
//! to the solver's tolerance, and a fast circuit leaves the motion without one.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_dynamics::{
    Actuator, Circuit, CurrentMode, Damping, Drive, DynamicsError, Method, Model, Sampling,
    SimulationOptions, SolverOptions, simulate, simulate_circuit,
};
use proptest::prelude::*;

/// The paper's actuator with a block of `mass` (kg) and its Fig. 6 damping.
fn model(mass: f64) -> Model {
    Model::new(Actuator::paper(), mass, Damping::Constant(0.181)).unwrap()
}

fn options(method: Method, rtol: f64) -> SimulationOptions {
    SimulationOptions {
        solver: SolverOptions {
            method,
            rtol,
            ..SolverOptions::default()
        },
        ..SimulationOptions::default()
    }
}

/// C(D0) of the paper's actuator, in F.
fn rest_capacitance() -> f64 {
    let a = Actuator::paper();
    a.capacitance(a.reference_position()).unwrap().capacitance
}

/// The largest |v(t) − expected(t)| over the run's samples, in V.
fn worst(run: &dea_dynamics::CircuitTrajectory, expected: impl Fn(f64) -> f64) -> f64 {
    assert!(run.motion.time.len() > 10);
    run.motion
        .time
        .iter()
        .zip(&run.film_voltage)
        .map(|(&t, &v)| (v - expected(t)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_held_block_charges_as_an_rc_step() {
    let c = rest_capacitance();
    let circuit = Circuit::new(10e6, None, None).unwrap();
    let tau = circuit.time_constant(c);
    assert_eq!(tau, 10e6 * c);
    let phi = 2e3;
    let run = simulate_circuit(
        &model(1e6),
        &circuit,
        &Drive::Constant { voltage: phi },
        &Sampling::Rate {
            rate: 1e4,
            duration: 8.0 * tau,
        },
        &options(Method::Dop853, 1e-10),
    )
    .unwrap();
    assert!(run.motion.event.is_none() && run.switches.is_empty());
    let err = worst(&run, |t| phi * (1.0 - (-t / tau).exp()));
    assert!(err < 1e-6 * phi, "{err} V");
    // The current is the voltage's rate times C, and starts at Φ/Rs.
    assert!((run.current[0] - phi / 10e6).abs() < 1e-12 * phi / 10e6);
}

#[test]
fn a_leaky_film_charges_to_the_divider_with_the_parallel_time_constant() {
    let c = rest_capacitance();
    let (rs, rl) = (10e6, 40e6);
    let circuit = Circuit::new(rs, Some(rl), None).unwrap();
    let tau = c * rs * rl / (rs + rl);
    assert!((circuit.time_constant(c) - tau).abs() < 1e-15 * tau);
    let phi = 3e3;
    let end = phi * rl / (rs + rl);
    let run = simulate_circuit(
        &model(1e6),
        &circuit,
        &Drive::Constant { voltage: phi },
        &Sampling::Rate {
            rate: 2e4,
            duration: 10.0 * tau,
        },
        &options(Method::Dop853, 1e-10),
    )
    .unwrap();
    let err = worst(&run, |t| end * (1.0 - (-t / tau).exp()));
    assert!(err < 1e-6 * phi, "{err} V");
    // The leakage dissipates v²/Rl: positive, and the balance closes.
    assert!(run.energy.leakage_loss > 0.0);
    assert!(run.energy.residual.abs() < 1e-7 * run.energy.delivered);
}

#[test]
fn a_held_block_follows_the_rc_sine_response_from_rest() {
    let c = rest_capacitance();
    let circuit = Circuit::new(20e6, None, None).unwrap();
    let tau = circuit.time_constant(c);
    let (amplitude, frequency) = (1.5e3, 30.0);
    let w = std::f64::consts::TAU * frequency;
    let a = w * tau;
    let run = simulate_circuit(
        &model(1e6),
        &circuit,
        &Drive::Sine {
            bias: 0.0,
            amplitude,
            frequency,
        },
        &Sampling::Rate {
            rate: 5e3,
            duration: 0.2,
        },
        &options(Method::Dop853, 1e-10),
    )
    .unwrap();
    let err = worst(&run, |t| {
        amplitude / (1.0 + a * a) * ((w * t).sin() - a * (w * t).cos() + a * (-t / tau).exp())
    });
    assert!(err < 1e-6 * amplitude, "{err} V");
    // The steady gain is the transfer function's.
    let (gain, phase) = circuit.transfer(c, frequency);
    assert!((gain - 1.0 / a.hypot(1.0)).abs() < 1e-15 && (phase + a.atan()).abs() < 1e-15);
}

#[test]
fn a_current_limit_ramps_the_voltage_then_lets_it_settle() {
    let c = rest_capacitance();
    let (rs, limit, phi) = (1e6, 1e-4, 2e3);
    let circuit = Circuit::new(rs, None, Some(limit)).unwrap();
    let tau = rs * c;
    // Held while (Φ − v)/Rs > I: up to v = Φ − I Rs, at t1 = C (Φ − I Rs) / I.
    let t1 = c * (phi - limit * rs) / limit;
    for method in [Method::Dop853, Method::Bdf, Method::Auto] {
        let run = simulate_circuit(
            &model(1e6),
            &circuit,
            &Drive::Constant { voltage: phi },
            &Sampling::Rate {
                rate: 1e5,
                duration: t1 + 10.0 * tau,
            },
            &options(method, 1e-10),
        )
        .unwrap();
        assert_eq!(run.switches.len(), 1, "{method:?}: {:?}", run.switches);
        let s = run.switches[0];
        assert_eq!(s.mode, CurrentMode::Free);
        assert!(
            (s.time - t1).abs() < 1e-8 * t1,
            "{method:?}: {} vs {t1}",
            s.time
        );
        let tol = if method == Method::Dop853 { 1e-6 } else { 1e-4 };
        let err = worst(&run, |t| {
            if t <= t1 {
                limit * t / c
            } else {
                phi - limit * rs * (-(t - t1) / tau).exp()
            }
        });
        assert!(err < tol * phi, "{method:?}: {err} V");
        // The current is held at the limit up to the switch, and never passes it.
        for (&t, &i) in run.motion.time.iter().zip(&run.current) {
            assert!(i <= limit * (1.0 + 1e-12), "{method:?}: {i} A at {t} s");
            if t < t1 {
                assert_eq!(i, limit);
            }
        }
    }
}

#[test]
fn a_fast_circuit_leaves_the_motion_as_without_one() {
    // τ = 0.7 µs against a 41 ms period: the film's voltage lags the drive by 0.7 µs.
    let circuit = Circuit::new(1e3, None, None).unwrap();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 0.3,
    };
    let m = model(0.01516);
    let with = simulate_circuit(
        &m,
        &circuit,
        &drive,
        &sampling,
        &options(Method::Auto, 1e-8),
    )
    .unwrap();
    let without = simulate(&m, &drive, &sampling, &options(Method::Dop853, 1e-10)).unwrap();
    assert_eq!(with.motion.time, without.time);
    let d0 = m.actuator().reference_position();
    let stroke = without
        .position
        .iter()
        .map(|d| (d - d0).abs())
        .fold(0.0, f64::max);
    let gap = with
        .motion
        .position
        .iter()
        .zip(&without.position)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        stroke > 1e-4 && gap < 1e-3 * stroke,
        "gap {gap} m, stroke {stroke} m"
    );
}

#[test]
fn bad_circuits_and_methods_are_refused_by_name() {
    for (rs, rl, i, name) in [
        (0.0, None, None, "series_resistance"),
        (f64::NAN, None, None, "series_resistance"),
        (1e6, Some(-1.0), None, "leakage_resistance"),
        (1e6, Some(f64::INFINITY), None, "leakage_resistance"),
        (1e6, None, Some(0.0), "current_limit"),
    ] {
        let Err(DynamicsError::Circuit(p)) = Circuit::new(rs, rl, i) else {
            panic!("{rs} {rl:?} {i:?} accepted");
        };
        assert_eq!(p.name, name);
    }
    let circuit = Circuit::new(1e6, None, None).unwrap();
    let e = simulate_circuit(
        &model(0.01516),
        &circuit,
        &Drive::Constant { voltage: 1e3 },
        &Sampling::Times(vec![0.0, 0.01]),
        &options(Method::Tsit45, 1e-8),
    )
    .unwrap_err();
    assert!(
        matches!(e, DynamicsError::CircuitMethod { method: "tsit45" }),
        "{e}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Over random circuits, drives and dampings, what the source delivers is the change of the
    /// stored energies plus the losses, to a small multiple of the tolerance.
    #[test]
    fn the_energy_balances(
        rs in 1e5..5e7_f64,
        rl in prop::option::of(2e6..1e9_f64),
        limit in prop::option::of(5e-5..1e-3_f64),
        bias in 0.0..2e3_f64,
        amplitude in 200.0..2e3_f64,
        frequency in 5.0..80.0_f64,
        zeta in 0.02..0.5_f64,
    ) {
        let m = Model::new(Actuator::paper(), 0.01516, Damping::Constant(zeta)).unwrap();
        let circuit = Circuit::new(rs, rl, limit).unwrap();
        let run = simulate_circuit(
            &m,
            &circuit,
            &Drive::Sine { bias, amplitude, frequency },
            &Sampling::Rate { rate: 2e3, duration: 0.25 },
            &options(Method::Auto, 1e-9),
        )
        .unwrap();
        let e = run.energy;
        prop_assert!(e.delivered > 0.0 && e.damping_loss > 0.0 && e.series_loss > 0.0);
        prop_assert!(e.residual.abs() < 1e-6 * e.delivered, "{e:?}");
        if limit.is_none() {
            prop_assert!(run.switches.is_empty());
        }
    }
}

/// The flow map's state is the run's, and its Jacobian (from the variational equations) is the
/// flow's central difference in each start state.
#[test]
fn the_flow_maps_jacobian_is_its_central_difference() {
    use dea_dynamics::{circuit_flow_map, simulate_circuit_from};
    let m = model(0.01516);
    let circuit = Circuit::new(8e6, Some(2e8), None).unwrap();
    let drive = Drive::Sine {
        bias: 1500.0,
        amplitude: 800.0,
        frequency: 30.0,
    };
    let solver = SolverOptions {
        rtol: 1e-11,
        atol: 1e-15,
        ..SolverOptions::default()
    };
    let d0 = m.actuator().reference_position();
    let start = [d0 + 2e-4, -3e-3, 900.0];
    let duration = 1.0 / 30.0;
    let map = circuit_flow_map(&m, &circuit, &drive, 0.0, start, duration, &solver).unwrap();
    let run = simulate_circuit_from(
        &m,
        &circuit,
        &drive,
        start,
        &Sampling::Times(vec![0.0, duration]),
        &SimulationOptions {
            solver,
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    let end = [
        run.motion.position[1],
        run.motion.velocity[1],
        run.film_voltage[1],
    ];
    for k in 0..3 {
        assert!(
            (map.state[k] - end[k]).abs() <= 1e-8 * end[k].abs().max(1e-6),
            "{k}: {map:?} {end:?}"
        );
    }
    let steps = [1e-7, 1e-5, 1e-2];
    for c in 0..3 {
        let shifted = |s: f64| {
            let mut x = start;
            x[c] += s * steps[c];
            circuit_flow_map(&m, &circuit, &drive, 0.0, x, duration, &solver)
                .unwrap()
                .state
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        for r in 0..3 {
            let fd = (plus[r] - minus[r]) / (2.0 * steps[c]);
            let j = map.jacobian[r][c];
            let scale = map.jacobian[r].iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert!((j - fd).abs() <= 1e-5 * scale, "d{r}/d{c}: {j} vs {fd}");
        }
    }
    // A current limit has no smooth flow.
    let limited = Circuit::new(8e6, None, Some(1e-4)).unwrap();
    assert!(matches!(
        circuit_flow_map(&m, &limited, &drive, 0.0, start, duration, &solver),
        Err(DynamicsError::Circuit(p)) if p.name == "current_limit"
    ));
}
