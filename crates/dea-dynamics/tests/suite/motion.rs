//! Tests of the equation of motion: conservation, limits, agreement between solvers, stiffness,
//! events and long runs.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use dea_numerics::ParameterError;
use std::f64::consts::TAU;
use std::sync::Arc;

use dea_dynamics::strategies::actuator;
use dea_dynamics::{
    Actuator, Damping, Drive, DynamicsError, EventKind, Events, Method, Model, Sampling,
    SimulationOptions, simulate,
};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::{BreakdownLaw, Material};
use proptest::prelude::*;

use crate::common;
use common::options;
use dea_dynamics::SineVoltages;

/// The largest relative change of ½MV² + Π over a run, as a fraction of the oscillation's
/// energy above the potential's minimum.
fn energy_drift(model: &Model, phi: f64, run: &dea_dynamics::Trajectory, floor: f64) -> f64 {
    let a = model.actuator();
    let e: Vec<f64> = run
        .position
        .iter()
        .zip(&run.velocity)
        .map(|(&d, &v)| 0.5 * model.mass() * v * v + a.potential(d, phi).unwrap())
        .collect();
    let e0 = e[0];
    e.iter().map(|x| (x - e0).abs()).fold(0.0, f64::max) / (e0 - floor)
}

/// With ζ = 0 and a constant voltage the energy ½MV² + Π is conserved: over 1000 periods of
/// the paper's actuator, for every solver, to within a bound set by the tolerance.
#[test]
fn energy_is_conserved_over_1000_periods() {
    let model = Model::paper().with_damping(Damping::Constant(0.0)).unwrap();
    let a = model.actuator();
    let phi = 3e3;
    let d_eq = a.reference_position() + 0.05e-3; // near the equilibrium at 3 kV
    let floor = a
        .potential(d_eq, phi)
        .unwrap()
        .min(a.potential(a.reference_position(), phi).unwrap());
    // The small-signal period 2π √(M / (∂R/∂D)) near the equilibrium.
    let period = std::f64::consts::TAU * (model.mass() / a.stiffness(d_eq, phi).unwrap()).sqrt();
    let duration = 1000.0 * period;
    for (method, rtol, bound) in [
        (Method::Tsit45, 1e-10, 1e-4),
        (Method::Bdf, 1e-10, 1e-3),
        (Method::Esdirk34, 1e-9, 1e-3),
        (Method::TrBdf2, 1e-8, 1e-2),
    ] {
        let mut opts = options(method, rtol, 1e-14);
        opts.initial = Some([a.reference_position() + 1e-3, 0.0]);
        let run = simulate(
            &model,
            &Drive::Constant { voltage: phi },
            &Sampling::Rate {
                rate: 200.0,
                duration,
            },
            &opts,
        )
        .unwrap();
        assert!(run.event.is_none(), "{method:?}: {:?}", run.event);
        let drift = energy_drift(&model, phi, &run, floor);
        assert!(
            drift < bound,
            "{method:?}: energy drift {drift:e} over 1000 periods"
        );
        // The motion is a real oscillation, not a run that stood still.
        let (lo, hi) = run
            .position
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &d| (l.min(d), h.max(d)));
        assert!(hi - lo > 1e-3, "{method:?}: swing {}", hi - lo);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(16),
        ..ProptestConfig::default()
    })]
    /// Energy conservation across the design space: 50 periods from a displaced start.
    #[test]
    fn energy_is_conserved_for_any_design(a in actuator(), u in 0.1..0.9_f64, mass in 1e-3..1.0_f64) {
        let model = Model::new(a, mass, Damping::Constant(0.0)).unwrap();
        let d0 = a.reference_position();
        let (lo, hi) = a.travel();
        // A start well inside the travel on both sides of D0; a very asymmetric potential may
        // still carry the block to a frame, which ends the run with an event (checked below).
        let start = d0 + u * 0.25 * (hi - d0).min(d0 - lo);
        let k0 = a.stiffness(d0, 0.0).unwrap();
        if k0 <= 0.0 { return Ok(()) }
        let fr = (k0 / mass).sqrt() / std::f64::consts::TAU;
        let mut opts = options(Method::Tsit45, 1e-10, 1e-14 * (hi - lo));
        opts.initial = Some([start, 0.0]);
        let run = simulate(
            &model,
            &Drive::Constant { voltage: 0.0 },
            &Sampling::Rate { rate: 20.0 * fr, duration: 50.0 / fr },
            &opts,
        ).unwrap();
        if let Some(ev) = run.event {
            prop_assert!(matches!(ev.kind, EventKind::LowerFrame | EventKind::UpperFrame), "{ev:?}");
        }
        prop_assert!(run.time.len() > 20);
        let floor = a.potential(d0, 0.0).unwrap();
        // Energy differences are resolvable only above the rounding of Π itself: a start a few
        // picometres from D0 (D0 pressed against a frame) has an oscillation energy below it.
        // Near the Gent lock-up Π's rounding grows by κ = 1 + I/(J_lim q), q = 1 − I/J_lim
        // (the relative error of the invariant, magnified by the logarithm's slope); found by a
        // 100 000-case run, where a film within 0.15 % of lock-up gave a drift of 5e-5 that no
        // tolerance changed.
        let e_osc = a.potential(start, 0.0).unwrap() - floor;
        let s = a.split(start).unwrap();
        let kappa = match a.material().elastic() {
            dea_material::ElasticModel::Gent(g) => [s.active, s.passive]
                .iter()
                .map(|c| {
                    let i = dea_material::invariant(c.radial_stretch, c.hoop_stretch);
                    let j = g.limiting_stretch();
                    1.0 + i / (j - i)
                })
                .fold(1.0, f64::max),
            _ => 1.0,
        };
        prop_assume!(e_osc > 1e6 * f64::EPSILON * floor.abs() * kappa);
        let drift = energy_drift(&model, 0.0, &run, floor);
        prop_assert!(drift < 1e-5, "drift {drift:e}");
    }
}

/// Far below resonance the block follows the static curve: the static inverse of D(t) gives
/// back the drive voltage Φ(t), up to the dynamic terms of relative size (f/fn)² and ζω/k.
#[test]
fn quasi_static_drive_follows_static_curve() {
    let model = Model::paper();
    let a = model.actuator();
    let (amp, f) = (3e3, 0.2);
    let run = simulate(
        &model,
        &Drive::Sine {
            bias: 0.0,
            amplitude: amp,
            frequency: f,
        },
        &Sampling::Rate {
            rate: 200.0,
            duration: 7.0,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: amp,
        frequency: f,
    };
    let mut worst: f64 = 0.0;
    for (&t, &d) in run.time.iter().zip(&run.position) {
        if t < 2.0 {
            continue; // the start-up transient decays as exp(−ζ t / 2M), in about 0.2 s
        }
        let phi = drive.voltage(t);
        let back = if d > a.reference_position() {
            a.static_voltage(d).unwrap()
        } else {
            0.0
        };
        worst = worst.max((back * back - phi * phi).abs() / (amp * amp));
    }
    assert!(
        worst < 2e-3,
        "static inverse misses the drive by {worst:e} of Φac²"
    );
}

/// A small sine around a DC bias gives the response of the linear oscillator with stiffness
/// ∂R/∂D at that bias: amplitude and phase.
#[test]
fn small_signal_matches_linear_oscillator() {
    let model = Model::paper();
    let a = model.actuator();
    let d_eq = a.reference_position() + 1e-3;
    let bias = a.static_voltage(d_eq).unwrap();
    let small = 1e-3 * bias;
    let s = a.split(d_eq).unwrap();
    let k = s.stiffness(bias);
    // ∂R/∂Φ = 2 Φ r1: the force per volt of the small signal.
    let force = 2.0 * bias * s.electrical * small;
    for f in [10.0, 47.0, 80.0] {
        let w = TAU * f;
        let (m, z) = (model.mass(), model.damping().at_frequency(f));
        // M x'' + ζ x' + k x = −force sin(wt): x = X sin(wt − φ) with
        let x_amp = force.abs() / ((k - m * w * w).powi(2) + (z * w).powi(2)).sqrt();
        let phase = (z * w).atan2(k - m * w * w);
        let mut opts = SimulationOptions::default();
        opts.initial = Some([d_eq, 0.0]);
        let settle = 3.0;
        let periods = 20.0;
        let times: Vec<f64> = (0..=2000)
            .map(|i| settle + periods / f * f64::from(i) / 2000.0)
            .collect();
        let run = simulate(
            &model,
            &Drive::Sine {
                bias,
                amplitude: small,
                frequency: f,
            },
            &Sampling::Times(times),
            &opts,
        )
        .unwrap();
        // Least-squares projection on sin and cos over whole periods.
        let (mut sa, mut ca, mut n) = (0.0, 0.0, 0.0);
        for (&t, &d) in run.time.iter().zip(&run.position).skip(1) {
            sa += (d - d_eq) * (w * t).sin();
            ca += (d - d_eq) * (w * t).cos();
            n += 1.0;
        }
        let (bs, bc) = (2.0 * sa / n, 2.0 * ca / n);
        let amp = bs.hypot(bc);
        // The force −force sin(wt) with force < 0 pushes up: x = X sin(wt − φ).
        let got_phase = (-bc).atan2(bs);
        assert!(
            (amp / x_amp - 1.0).abs() < 1e-2,
            "f = {f}: amplitude {amp:e} vs linear {x_amp:e}"
        );
        assert!(
            (got_phase - phase).abs() < 1e-2,
            "f = {f}: phase {got_phase} vs linear {phase}"
        );
    }
}

/// All four solvers agree on the paper's Fig. 6 case to within their tolerances.
#[test]
fn all_solvers_agree_on_fig6() {
    let model = Model::paper();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 1.0,
    };
    let reference = simulate(
        &model,
        &drive,
        &sampling,
        &options(Method::Tsit45, 1e-12, 1e-16),
    )
    .unwrap();
    let swing = reference.position.iter().fold(f64::MIN, |m, &d| m.max(d)) - reference.position[0];
    assert!(swing > 1e-5);
    for (method, rtol) in [
        (Method::Tsit45, 1e-8),
        (Method::Bdf, 1e-8),
        (Method::Esdirk34, 1e-8),
        (Method::TrBdf2, 1e-8),
    ] {
        let run = simulate(&model, &drive, &sampling, &options(method, rtol, 1e-12)).unwrap();
        assert_eq!(run.time.len(), reference.time.len());
        let worst = run
            .position
            .iter()
            .zip(&reference.position)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // The tolerance is relative to |D| (about 14 mm); the global error after some 50 periods
        // stays within a thousand times the local tolerance.
        assert!(
            worst < 1e3 * rtol * Model::paper().actuator().reference_position(),
            "{method:?}: {worst:e} m from the reference"
        );
        eprintln!("{method:?} at rtol {rtol:e}: {worst:e} m from the reference");
        assert!(run.stats.steps > 0 && run.stats.force_evaluations > 0);
    }
}

/// The stiff end: Eq. 12 at 0.1 Hz gives ζ ≈ 67.6 N s/m, ζ/M ≈ 4500 1/s. Each solver handles it.
#[test]
fn stiff_damping_at_low_frequency() {
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let z = model.damping().at_frequency(0.1);
    assert!((z - 67.596).abs() < 0.01, "zeta(0.1 Hz) = {z}");
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 0.1,
    };
    let sampling = Sampling::Rate {
        rate: 100.0,
        duration: 2.0,
    };
    let mut last = Vec::new();
    for method in Method::ALL {
        let run = simulate(&model, &drive, &sampling, &options(method, 1e-7, 1e-12)).unwrap();
        assert!(run.event.is_none());
        last.push(*run.position.last().unwrap());
    }
    for d in &last {
        assert!((d - last[0]).abs() < 1e-9, "{last:?}");
    }
}

/// The paper's sweep (50 s at 1 kHz, 0.1 → 50.1 Hz, ζ of Eq. 12) runs to the end, and its
/// response peaks where the sweep crosses the 2f resonance.
#[test]
fn fifty_second_sweep_completes() {
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let run = simulate(
        &model,
        &Drive::paper_sweep(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        }),
        &Sampling::Rate {
            rate: 1e3,
            duration: 50.0,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    assert_eq!(run.time.len(), 50_001);
    assert!(run.event.is_none());
    assert!((run.time[50_000] - 50.0).abs() < 1e-12);
    assert!(run.position.iter().all(|d| d.is_finite()));
    // The response peaks as the sweep passes the 2f resonance: the drive's frequency
    // f(t) = 0.1 + t Hz (1 Hz/s) reaches half the small-signal natural frequency at t*, and
    // the swing's largest excursion follows it, late by at most the few periods the envelope
    // takes to build at this rate; well past it the swing is a small fraction of the peak.
    let a = model.actuator();
    let d0 = a.reference_position();
    let k = a.stiffness(d0, 0.0).unwrap();
    let natural = (k / model.mass()).sqrt() / std::f64::consts::TAU;
    let crossing = 0.5 * natural - 0.1;
    let (peak, excursion) = run
        .position
        .iter()
        .enumerate()
        .map(|(i, d)| (run.time[i], (d - d0).abs()))
        .fold((0.0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    assert!(
        peak > crossing - 0.5 && peak < crossing + 3.0,
        "peak at {peak} s, the 2f resonance crossed at {crossing} s"
    );
    let late = run.position[45_000..]
        .iter()
        .fold(0.0_f64, |m, d| m.max((d - d0).abs()));
    assert!(
        late < 0.2 * excursion,
        "{late} late against {excursion} at the peak"
    );
}

/// A block thrown at a frame stops there, with the event, its time and the state.
#[test]
fn frame_events() {
    let model = Model::paper().with_damping(Damping::Constant(0.0)).unwrap();
    let l0 = model.actuator().geometry().support_length();
    for (v0, kind, at) in [
        (-10.0, EventKind::LowerFrame, 0.0),
        (10.0, EventKind::UpperFrame, l0),
    ] {
        let mut opts = SimulationOptions::default();
        opts.initial = Some([model.actuator().reference_position(), v0]);
        let run = simulate(
            &model,
            &Drive::Constant { voltage: 0.0 },
            &Sampling::Rate {
                rate: 1e4,
                duration: 0.1,
            },
            &opts,
        )
        .unwrap();
        let ev = run.event.unwrap();
        assert_eq!(ev.kind, kind);
        assert!((ev.position - at).abs() < 1e-9, "{ev:?}");
        assert!(ev.time > 0.0 && ev.time < 0.01);
        // No sample lies past the event.
        assert!(run.time.iter().all(|&t| t <= ev.time));
        assert!(ev.time - run.time.last().unwrap() < 1e-4);
    }
}

/// A voltage ramp stops at breakdown for the paper's film, and at loss of tension for a film
/// that does not break down; at the event the voltage equals that failure voltage there.
#[test]
fn failure_events() {
    let ramp = Drive::Custom(Arc::new(|t| 2e4 * t));
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 2.0,
    };
    let paper = Model::paper();
    let ev = simulate(&paper, &ramp, &sampling, &SimulationOptions::default())
        .unwrap()
        .event
        .unwrap();
    assert_eq!(ev.kind, EventKind::ElectricalBreakdown);
    let a = paper.actuator();
    let c = a.geometry().active_cone(ev.position).unwrap();
    let eb = a
        .material()
        .breakdown_voltage(a.geometry().thickness(), c.radial_stretch, c.hoop_stretch)
        .unwrap();
    assert!((ev.voltage / eb - 1.0).abs() < 1e-6, "{ev:?} vs {eb}");

    let strong = Material::new(
        *Material::oppo_band_8003().elastic(),
        2.7,
        BreakdownLaw::new(1e10, 0.52).unwrap(),
    )
    .unwrap();
    let model = Model::new(
        Actuator::new(Geometry::paper(), strong).unwrap(),
        Model::paper().mass(),
        Model::paper().damping().clone(),
    )
    .unwrap();
    let ev = simulate(&model, &ramp, &sampling, &SimulationOptions::default())
        .unwrap()
        .event
        .unwrap();
    assert_eq!(ev.kind, EventKind::LossOfTension);
    let c = model
        .actuator()
        .geometry()
        .active_cone(ev.position)
        .unwrap();
    let lt = strong
        .loss_of_tension_voltage(
            Geometry::paper().thickness(),
            c.radial_stretch,
            c.hoop_stretch,
        )
        .unwrap();
    assert!((ev.voltage / lt - 1.0).abs() < 1e-6, "{ev:?} vs {lt}");

    // With failure events off the same run goes on to the end.
    let mut opts = SimulationOptions::default();
    opts.events = Events {
        frames: true,
        failure: false,
    };
    let run = simulate(
        &model,
        &ramp,
        &Sampling::Rate {
            rate: 1e3,
            duration: 0.5,
        },
        &opts,
    )
    .unwrap();
    assert!(run.event.is_none());
}

/// Starting past failure is an event at t = 0, not a run with meaningless numbers.
#[test]
fn start_past_failure_stops_at_once() {
    let run = simulate(
        &Model::paper(),
        &Drive::Constant { voltage: 5e4 },
        &Sampling::Rate {
            rate: 1e3,
            duration: 1.0,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    let ev = run.event.unwrap();
    assert_eq!(ev.time, 0.0);
    assert_eq!(run.time, vec![0.0]);
}

/// Bad input is an error naming the parameter.
#[test]
fn bad_input_is_a_named_error() {
    let m = Model::paper();
    let s = Sampling::Rate {
        rate: 1e3,
        duration: 0.1,
    };
    let o = SimulationOptions::default();
    let name = |r: Result<dea_dynamics::Trajectory, DynamicsError>| match r {
        Err(DynamicsError::InvalidParameter(ParameterError { name, .. })) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(
        name(simulate(
            &m,
            &Drive::Sine {
                bias: 0.0,
                amplitude: 1e3,
                frequency: 0.0
            },
            &s,
            &o
        )),
        "frequency"
    );
    assert_eq!(
        name(simulate(
            &m,
            &Drive::Sine {
                bias: f64::NAN,
                amplitude: 1e3,
                frequency: 10.0
            },
            &s,
            &o
        )),
        "bias"
    );
    assert_eq!(
        name(simulate(
            &m,
            &Drive::Constant { voltage: 1.0 },
            &Sampling::Rate {
                rate: -1.0,
                duration: 1.0
            },
            &o
        )),
        "sample_rate"
    );
    assert_eq!(
        name(simulate(
            &m,
            &Drive::Constant { voltage: 1.0 },
            &Sampling::Times(vec![0.1, 0.05]),
            &o
        )),
        "times"
    );
    let mut bad = o;
    bad.solver.rtol = 0.0;
    assert_eq!(
        name(simulate(&m, &Drive::Constant { voltage: 1.0 }, &s, &bad)),
        "rtol"
    );
    // Frequency-dependent damping needs a drive with a frequency.
    let m12 = m.with_damping(Damping::paper_eq12()).unwrap();
    assert!(matches!(
        simulate(&m12, &Drive::Constant { voltage: 1.0 }, &s, &o),
        Err(DynamicsError::DampingNeedsFrequency)
    ));
    // A law that turns negative over the run's frequencies.
    let neg = m
        .with_damping(Damping::Polynomial(vec![1.0, -1.0]))
        .unwrap();
    // The damping law's and the mass's errors say whose they are by their variant, and name
    // the parameter as its owner does (dea-scene adds the key path).
    assert!(matches!(
        simulate(
            &neg,
            &Drive::Sine {
                bias: 0.0,
                amplitude: 1e3,
                frequency: 5.0
            },
            &s,
            &o
        ),
        Err(DynamicsError::Damping(ParameterError {
            name: "polynomial",
            within: None,
            ..
        }))
    ));
    assert!(matches!(
        Model::new(*m.actuator(), 0.0, Damping::Constant(0.1)),
        Err(DynamicsError::Mass(ParameterError { name: "mass", .. }))
    ));
    assert!(matches!(
        Model::new(*m.actuator(), 1.0, Damping::Constant(-0.1)),
        Err(DynamicsError::Damping(ParameterError {
            name: "coefficient",
            ..
        }))
    ));
    // A custom drive that returns NaN is caught, not integrated.
    let nan = Drive::Custom(Arc::new(|t| if t > 0.01 { f64::NAN } else { 0.0 }));
    assert_eq!(name(simulate(&m, &nan, &s, &o)), "drive voltage");
    // An initial position outside the travel.
    let mut off = o;
    off.initial = Some([0.03, 0.0]);
    assert!(matches!(
        simulate(&m, &Drive::Constant { voltage: 0.0 }, &s, &off),
        Err(DynamicsError::Geometry(_))
    ));
}

/// A step cap that is reached is an error that says so and when, never a truncated result.
#[test]
fn step_cap_is_an_error() {
    for method in Method::ALL {
        let mut o = SimulationOptions::default();
        o.solver.method = method;
        o.solver.max_steps = 100;
        match simulate(
            &Model::paper(),
            &Drive::Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: 24.1,
            },
            &Sampling::Rate {
                rate: 1e3,
                duration: 2.0,
            },
            &o,
        ) {
            Err(DynamicsError::Solver {
                solver,
                time,
                message,
            }) => {
                assert_eq!(solver, method.name());
                assert!(time > 0.0 && time < 2.0, "{method:?}: {time}");
                assert!(!message.is_empty());
            }
            other => panic!("{method:?}: expected a solver error, got {other:?}"),
        }
    }
}

#[test]
fn geometry_of_an_unequal_design_integrates() {
    let mut p: GeometryParameters = Geometry::paper().into();
    p.active_prestretch = 1.2;
    p.passive_prestretch = 2.5;
    let a = Actuator::new(Geometry::new(p).unwrap(), Material::oppo_band_8003()).unwrap();
    let paper = Model::paper();
    let m = Model::new(a, paper.mass(), paper.damping().clone()).unwrap();
    let run = simulate(
        &m,
        &Drive::Sine {
            bias: 500.0,
            amplitude: 1e3,
            frequency: 30.0,
        },
        &Sampling::Rate {
            rate: 1e3,
            duration: 0.5,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    assert!(run.event.is_none() && run.position.iter().all(|d| d.is_finite()));
}

/// A long hold after a DC step: once the vibration has decayed, an explicit method's step grows
/// to the edge of its stability region, where it must not let the error run past the
/// tolerance. Over 100 s at 3 kV (some 2400 periods, the last 2000 at rest) each explicit
/// method at rtol 1e-8 stays within 1e-7 of the stroke of a run at rtol 1e-13. (DOP853 is
/// 1.1e-8 of the stroke off, 2.2e-12 m, with its step held inside the stability region by the
/// Jacobian; without that it hunts at the region's edge and was 4e-7 off. Tsit45 is 1e-8.)
#[test]
fn a_long_hold_keeps_its_tolerance() {
    let model = Model::paper();
    let drive = Drive::Constant { voltage: 3e3 };
    let sampling = Sampling::Rate {
        rate: 100.0,
        duration: 100.0,
    };
    let reference = simulate(
        &model,
        &drive,
        &sampling,
        &options(Method::Dop853, 1e-13, 1e-17),
    )
    .unwrap();
    let d0 = model.actuator().reference_position();
    let stroke = reference
        .position
        .iter()
        .map(|d| (d - d0).abs())
        .fold(0.0, f64::max);
    for method in [Method::Dop853, Method::Tsit45] {
        let run = simulate(&model, &drive, &sampling, &options(method, 1e-8, 1e-12)).unwrap();
        let worst = run
            .position
            .iter()
            .zip(&reference.position)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-7 * stroke,
            "{method:?}: {worst:e} m off, stroke {stroke:e} m"
        );
    }
}
