//! Periodic orbits through a driving circuit: a fast circuit leaves the orbit without one; the
//! energy over a cycle balances; the monodromy matrix's determinant is Liouville's; the small
//! signal response is the circuit's transfer function times the mechanical one on both sides
//! of the corner; the distortion is a direct DFT's.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_analysis::circuit::circuit_orbit;
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_dynamics::{Actuator, Circuit, Damping, Model};
use proptest::prelude::*;

fn forcing(bias: f64, amplitude: f64, frequency: f64) -> SineForcing {
    SineForcing::new(Sine {
        bias,
        amplitude,
        frequency,
    })
    .unwrap()
}

#[test]
fn a_fast_circuit_leaves_the_orbit_as_without_one() {
    let m = Model::paper();
    let f = forcing(1000.0, 800.0, 30.0);
    let fast = Circuit::new(1e3, None, None).unwrap();
    let with = circuit_orbit(&m, &fast, &f, None, &ShootingOptions::default()).unwrap();
    let without = periodic_orbit(&m, &f, None, &ShootingOptions::default()).unwrap();
    assert!(with.stable && without.stable);
    // τ = 0.7 µs: the film lags the drive by ω τ = 1.3e-4 rad.
    let rel = (with.amplitude / without.amplitude - 1.0).abs();
    assert!(rel < 1e-3, "{} vs {}", with.amplitude, without.amplitude);
    // The motion's loss is the same; the source's current now also heats the resistance.
    let plain = dea_analysis::characterise::cycle(&m, &f, &Default::default()).unwrap();
    assert!((with.cycle.damping_loss / plain.damping_loss - 1.0).abs() < 1e-3);
    assert!((with.cycle.peak_current / plain.peak_current - 1.0).abs() < 1e-3);
    let expected_series = plain.rms_current.powi(2) * 1e3 / f.frequency();
    assert!((with.cycle.series_loss / expected_series - 1.0).abs() < 1e-3);
}

#[test]
fn the_monodromy_determinant_is_liouvilles() {
    // tr J = −ζ/M − (1/Rs + 1/Rl)/C − Ḋ ∂C/∂D / C, and ∮ Ḋ ∂C/∂D / C dt = ∮ d ln C = 0.
    let m = Model::paper();
    let (rs, rl) = (5e6, 5e7);
    let circuit = Circuit::new(rs, Some(rl), None).unwrap();
    let f = forcing(1500.0, 1000.0, 40.0);
    let orbit = circuit_orbit(&m, &circuit, &f, None, &ShootingOptions::default()).unwrap();
    let a = m.actuator();
    let run = dea_dynamics::simulate_circuit_from(
        &m,
        &circuit,
        &f.to_drive(),
        orbit.start,
        &dea_dynamics::Sampling::Times(
            (0..=2048)
                .map(|k| orbit.period * f64::from(k) / 2048.0)
                .collect(),
        ),
        &dea_dynamics::SimulationOptions::default(),
    )
    .unwrap();
    let per_c: f64 = run.motion.position[..2048]
        .iter()
        .map(|d| 1.0 / a.capacitance(*d).unwrap().capacitance)
        .sum::<f64>()
        * orbit.period
        / 2048.0;
    let expected = (-0.181 / 0.01516 * orbit.period - (1.0 / rs + 1.0 / rl) * per_c).exp();
    let det: f64 = orbit.multipliers.iter().product();
    assert!((det / expected - 1.0).abs() < 1e-5, "{det} vs {expected}");
}

#[test]
fn the_small_signal_response_is_the_circuits_transfer_times_the_mechanical() {
    // A well-damped block under a small sine about a bias: its motion is linear in the film's
    // voltage, whose gain is the circuit's |H| with C at the bias's equilibrium. What is left,
    // the motional current Φb ∂C/∂D Ḋ beside C dv/dt, goes with Φb²: the gap at 2 kV is four
    // times that at 1 kV.
    let m = Model::new(Actuator::paper(), 0.01516, Damping::Constant(2.0)).unwrap();
    let circuit = Circuit::new(20e6, None, None).unwrap();
    let a = m.actuator();
    let gap = |bias: f64, factor: f64| {
        let d = dea_analysis::statics::equilibrium(a, bias, &Default::default()).unwrap();
        let c = a.capacitance(d.position).unwrap().capacitance;
        let corner = circuit.corner_frequency(c);
        assert!((corner - 1.0 / (std::f64::consts::TAU * 20e6 * c)).abs() < 1e-12 * corner);
        let f = forcing(bias, 20.0, factor * corner);
        let with = circuit_orbit(&m, &circuit, &f, None, &ShootingOptions::default()).unwrap();
        let without = periodic_orbit(&m, &f, None, &ShootingOptions::default()).unwrap();
        let (gain, _) = circuit.transfer(c, f.frequency());
        with.amplitude / without.amplitude / gain - 1.0
    };
    for factor in [0.3, 1.0, 3.0] {
        let (low, high) = (gap(1000.0, factor), gap(2000.0, factor));
        assert!(low.abs() < 2.5e-3, "{factor} x corner: {low}");
        assert!(
            (high / low - 4.0).abs() < 0.4,
            "{factor} x corner: {high} / {low}"
        );
    }
}

#[test]
fn the_distortion_is_a_direct_dfts() {
    // Without a bias the motion's fundamental is 2f; its harmonics from a 4096-point DFT of a
    // finer sampling of the same orbit.
    let m = Model::paper();
    let circuit = Circuit::new(5e6, None, None).unwrap();
    let f = forcing(0.0, 3000.0, 20.0);
    let orbit = circuit_orbit(&m, &circuit, &f, None, &ShootingOptions::default()).unwrap();
    assert_eq!(orbit.cycle.distortion_fundamental, 40.0);
    let n = 4096;
    let run = dea_dynamics::simulate_circuit_from(
        &m,
        &circuit,
        &f.to_drive(),
        orbit.start,
        &dea_dynamics::Sampling::Times(
            (0..=n)
                .map(|k| orbit.period * f64::from(k) / f64::from(n))
                .collect(),
        ),
        &dea_dynamics::SimulationOptions::default(),
    )
    .unwrap();
    let d = &run.motion.position[..n as usize];
    let x = |k: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in d.iter().enumerate() {
            let p = std::f64::consts::TAU * (k * j) as f64 / f64::from(n);
            re += v * p.cos();
            im += v * p.sin();
        }
        re.hypot(im)
    };
    let rest: f64 = (2..40).map(|h| x(2 * h).powi(2)).sum();
    let thd = rest.sqrt() / x(2);
    let got = orbit.cycle.thd.unwrap();
    assert!((got / thd - 1.0).abs() < 1e-4, "{got} vs {thd}");
    // The odd harmonics of f vanish: the orbit has the half-period symmetry.
    assert!(
        x(1) < 1e-6 * x(2) && x(3) < 1e-6 * x(2),
        "{} {} {}",
        x(1),
        x(2),
        x(3)
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// Over random circuits and drives, what the source delivers over a cycle is what the
    /// damping, the series resistance and the leakage dissipate.
    #[test]
    fn the_cycles_energy_balances(
        rs in 1e5..3e7_f64,
        rl in prop::option::of(1e7..1e9_f64),
        bias in 0.0..2e3_f64,
        amplitude in 300.0..1.5e3_f64,
        frequency in 8.0..60.0_f64,
    ) {
        let circuit = Circuit::new(rs, rl, None).unwrap();
        let f = forcing(bias, amplitude, frequency);
        let o = circuit_orbit(&Model::paper(), &circuit, &f, None, &ShootingOptions::default()).unwrap();
        let c = o.cycle;
        let losses = c.damping_loss + c.series_loss + c.leakage_loss;
        prop_assert!((c.electrical_energy / losses - 1.0).abs() < 1e-6, "{c:?}");
        prop_assert!(c.residual.abs() < 1e-7 * c.electrical_energy);
        prop_assert!(o.stable && o.multipliers.len() == 3);
    }
}
