//! The standard characterisation against answers known without it: the energy balance of a
//! periodic orbit, the distortion of a settled transient by a direct Fourier transform, the
//! blocked force from the capacitance, and bad input by name.

#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::panic, missing_docs)]

use std::f64::consts::TAU;

use dea_analysis::AnalysisError;
use dea_analysis::characterise::{StaticOptions, cycle, static_characterisation};
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::harmonic::HarmonicOptions;
use dea_dynamics::{
    Actuator, Damping, Model, Sampling, SimulationOptions, SolverOptions, simulate,
};
use proptest::prelude::*;

fn forcing(bias: f64, amplitude: f64, frequency: f64) -> SineForcing {
    SineForcing::new(Sine {
        bias,
        amplitude,
        frequency,
    })
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Without a circuit, what the source delivers over a period, ∮ Φ i dt, the damping
    /// dissipates, ∮ ζ Ḋ² dt: the current from the capacitance, the loss from the motion.
    #[test]
    fn the_source_delivers_what_the_damping_dissipates(
        f in 5.0..60.0_f64, amplitude in 0.5e3..3e3_f64, bias in 0.0..2e3_f64, zeta in 0.1..2.0_f64,
    ) {
        let model = Model::paper().with_damping(Damping::Constant(zeta)).unwrap();
        let c = cycle(&model, &forcing(bias, amplitude, f), &HarmonicOptions::default()).unwrap();
        prop_assert!(c.damping_loss > 0.0);
        prop_assert!((c.electrical_energy / c.damping_loss - 1.0).abs() < 1e-6,
            "{} J delivered, {} J dissipated", c.electrical_energy, c.damping_loss);
        prop_assert!((c.average_power - c.electrical_energy * f).abs() <= 1e-15 * c.average_power);
        prop_assert!(c.peak_current >= c.rms_current && c.rms_current > 0.0);
        let pf = c.power_factor.unwrap();
        prop_assert!(pf > 0.0 && pf <= 1.0);
    }
}

/// The distortion from the orbit's coefficients equals that of a long transient's last
/// periods by a direct discrete Fourier transform, with and without a bias (where the motion's
/// fundamental is 2f).
#[test]
fn the_distortion_is_the_settled_transients() {
    let model = Model::paper();
    for (bias, amplitude, f) in [(0.0, 3e3, 20.0), (1e3, 2e3, 40.0), (2e3, 1.5e3, 15.0)] {
        let forcing = forcing(bias, amplitude, f);
        let c = cycle(&model, &forcing, &HarmonicOptions::default()).unwrap();
        assert_eq!(
            c.distortion_fundamental,
            if bias == 0.0 { 2.0 * f } else { f }
        );
        // 2M/ζ = 0.17 s: 6 s is 36 decay times; then one period of the motion, 256 samples.
        let period = 1.0 / c.distortion_fundamental;
        let settle = (6.0 / period).ceil() * period;
        let n = 256;
        let times: Vec<f64> = (0..=n)
            .map(|k| settle + period * f64::from(k) / f64::from(n))
            .collect();
        let run = simulate(
            &model,
            &forcing.to_drive(),
            &Sampling::Times([vec![0.0], times].concat()),
            &SimulationOptions {
                solver: SolverOptions {
                    rtol: 1e-11,
                    atol: 1e-15,
                    ..SolverOptions::default()
                },
                ..SimulationOptions::default()
            },
        )
        .unwrap();
        let d = &run.position[1..=n as usize];
        let harmonic = |k: usize| {
            let (mut a, mut b) = (0.0, 0.0);
            for (j, x) in d.iter().enumerate() {
                let w = TAU * (k * j) as f64 / f64::from(n);
                a += x * w.cos();
                b += x * w.sin();
            }
            2.0 * a.hypot(b) / f64::from(n)
        };
        let first = harmonic(1);
        let rest: f64 = (2..=32).map(|k| harmonic(k).powi(2)).sum();
        let expected = rest.sqrt() / first;
        let thd = c.thd.unwrap();
        assert!(
            (thd - expected).abs() < 1e-4 * expected + 1e-9,
            "{bias} V, {amplitude} V, {f} Hz: {thd} against {expected}"
        );
    }
}

/// At the rest position the films' pulls balance, so the blocked force is the electrostatic
/// force alone, ½ Φ² dC/dD; the force–stroke line runs from it to zero at the free stroke.
#[test]
fn the_blocked_force_is_the_electrostatic_force_at_rest() {
    let a = Actuator::paper();
    let o = StaticOptions::default();
    let points = static_characterisation(&a, &[1e3, 3e3, 6e3], &o).unwrap();
    let slope0 = a.capacitance(a.reference_position()).unwrap().slope;
    for p in points {
        let p = p.unwrap();
        let expected = 0.5 * p.voltage * p.voltage * slope0;
        assert!(
            (p.blocked_force / expected - 1.0).abs() < 1e-9,
            "{} vs {expected}",
            p.blocked_force
        );
        assert_eq!(p.charge, p.capacitance * p.voltage);
        assert_eq!(p.force_stroke.len(), o.line_points);
        assert_eq!(p.force_stroke[0], [0.0, p.blocked_force]);
        let [stroke, last] = p.force_stroke[o.line_points - 1];
        assert!((stroke - p.displacement).abs() < 1e-15);
        assert!(last.abs() < 1e-9 * p.blocked_force, "{last}");
        assert!((p.position_resolution - o.capacitance_noise / p.capacitance_slope).abs() < 1e-30);
    }
}

/// Bad options and voltages are refused by name; a voltage past the first failure has no point
/// and says why, without costing the others theirs.
#[test]
fn bad_input_is_refused_by_name() {
    let a = Actuator::paper();
    let name = |r: Result<_, AnalysisError>| match r {
        Err(AnalysisError::InvalidParameter(p)) => p.name,
        other => panic!("{other:?}"),
    };
    let bad = StaticOptions {
        capacitance_noise: 0.0,
        ..StaticOptions::default()
    };
    assert_eq!(
        name(static_characterisation(&a, &[1e3], &bad)),
        "capacitance_noise"
    );
    let bad = StaticOptions {
        line_points: 1,
        ..StaticOptions::default()
    };
    assert_eq!(
        name(static_characterisation(&a, &[1e3], &bad)),
        "line_points"
    );
    assert_eq!(
        name(static_characterisation(
            &a,
            &[f64::NAN],
            &StaticOptions::default()
        )),
        "voltages"
    );
    let points = static_characterisation(&a, &[1e3, 20e3], &StaticOptions::default()).unwrap();
    assert!(points[0].is_ok());
    assert!(matches!(points[1], Err(AnalysisError::PastFailure { .. })));
}
