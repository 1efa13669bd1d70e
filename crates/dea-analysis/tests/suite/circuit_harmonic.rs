//! Harmonic balance through a driving circuit, against known answers through the same code
//! path: with the block held, the film voltage's series is the RC circuit's closed-form sine
//! response; a fast circuit leaves the balance without one; the orbit and its cycle are
//! shooting's through the circuit; the energy over a cycle balances; a current limit is refused
//! by name.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_analysis::AnalysisError;
use dea_analysis::circuit::{CircuitMethod, circuit_harmonic_balance, circuit_orbit};
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::harmonic::{HarmonicOptions, HarmonicWorkspace, Harmonics, harmonic_balance};
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::{Actuator, Circuit, Damping, DynamicsError, Model, SolverOptions};
use proptest::prelude::*;

fn forcing(bias: f64, amplitude: f64, frequency: f64) -> SineForcing {
    SineForcing::new(Sine {
        bias,
        amplitude,
        frequency,
    })
    .unwrap()
}

fn options(harmonics: usize) -> HarmonicOptions {
    HarmonicOptions {
        harmonics: Harmonics::new(harmonics).unwrap(),
        ..HarmonicOptions::default()
    }
}

fn stability() -> SolverOptions {
    SolverOptions {
        rtol: 1e-9,
        atol: 1e-14,
        ..SolverOptions::default()
    }
}

fn balance(
    m: &Model,
    circuit: &Circuit,
    f: &SineForcing,
    harmonics: usize,
) -> Result<dea_analysis::circuit::CircuitOrbit, AnalysisError> {
    let o = options(harmonics);
    let mut ws = HarmonicWorkspace::new(o.harmonics).unwrap();
    circuit_harmonic_balance(&mut ws, m, circuit, f, None, (&o, &stability()))
}

#[test]
fn with_the_block_held_the_film_voltage_is_the_rc_sine_response() {
    // A block of 10⁶ kg barely moves about its mean (the bias's equilibrium, whatever the
    // mass), so C stays C at the mean and v is the linear RC response to the source:
    // v1 = A Rl/(Rs + Rl)/(1 + jωτ), and the bias divided by Rs + Rl.
    let m = Model::new(Actuator::paper(), 1e6, Damping::Constant(1.0)).unwrap();
    let a = m.actuator();
    let c0 = a.capacitance(a.reference_position()).unwrap().capacitance;
    let circuit = Circuit::new(1e7, Some(4e7), None).unwrap();
    for factor in [0.25, 1.0, 4.0] {
        let f = forcing(600.0, 300.0, factor * circuit.corner_frequency(c0));
        let o = balance(&m, &circuit, &f, 4).unwrap();
        let c0 = a.capacitance(o.mean).unwrap().capacitance;
        let v = &o.series.as_ref().unwrap().film_voltage;
        let (gain, phase) = circuit.transfer(c0, f.frequency());
        let divider = 4e7 / 5e7;
        assert!((v[0] / (600.0 * divider) - 1.0).abs() < 1e-6, "{}", v[0]);
        // A gain sin(ωt + φ) = A gain (sin φ cos ωt + cos φ sin ωt).
        let (a1, b1) = (300.0 * gain * phase.sin(), 300.0 * gain * phase.cos());
        assert!(
            (v[1] - a1).abs() < 1e-6 * 300.0,
            "{factor}: {} vs {a1}",
            v[1]
        );
        assert!(
            (v[2] - b1).abs() < 1e-6 * 300.0,
            "{factor}: {} vs {b1}",
            v[2]
        );
        // The source's current i = (Φs − v)/Rs; its rms is that of the closed form's phasor
        // and the divider's steady current.
        let w = std::f64::consts::TAU * f.frequency();
        let (re, im) = (1.0 - gain * phase.cos(), -gain * phase.sin());
        let ac = 300.0 * re.hypot(im) / 1e7;
        let dc = 600.0 / 5e7;
        let rms = (dc * dc + 0.5 * ac * ac).sqrt();
        assert!(
            (o.cycle.rms_current / rms - 1.0).abs() < 1e-5,
            "{} vs {rms} (ω {w})",
            o.cycle.rms_current
        );
    }
}

#[test]
fn a_fast_circuit_leaves_the_balance_as_without_one() {
    // τ = 0.7 µs. Without a bias the direct orbit's period is 1/(2f), so its H harmonics are
    // the circuit's 2H of f.
    let m = Model::paper();
    let fast = Circuit::new(1e3, None, None).unwrap();
    for (bias, h) in [(0.0, 16), (1000.0, 8)] {
        let f = forcing(bias, 1500.0, 24.1);
        let with = balance(&m, &fast, &f, h).unwrap();
        let direct_h = if bias == 0.0 { h / 2 } else { h };
        let without = harmonic_balance(&m, &f, None, &options(direct_h)).unwrap();
        let rel = (with.amplitude / without.amplitude - 1.0).abs();
        assert!(
            rel < 1e-3,
            "{bias}: {} vs {}",
            with.amplitude,
            without.amplitude
        );
        assert!((with.mean - without.mean).abs() < 1e-3 * without.amplitude);
    }
}

#[test]
fn the_balance_is_shootings_orbit_through_the_circuit() {
    let m = Model::paper();
    let circuit = Circuit::new(1e7, Some(5e8), None).unwrap();
    let shooting = ShootingOptions {
        solver: SolverOptions {
            rtol: 1e-10,
            atol: 1e-15,
            ..SolverOptions::default()
        },
        ..ShootingOptions::default()
    };
    for (bias, amplitude, frequency) in [
        (0.0, 2000.0, 24.1),
        (1200.0, 800.0, 30.0),
        (0.0, 1000.0, 8.0),
    ] {
        let f = forcing(bias, amplitude, frequency);
        let h = balance(&m, &circuit, &f, 24).unwrap();
        let s = circuit_orbit(&m, &circuit, &f, None, &shooting).unwrap();
        let series = h.series.as_ref().unwrap();
        assert!(
            series.error_estimate < 1e-7 * h.amplitude,
            "{frequency}: {}",
            series.error_estimate
        );
        assert!(h.iterations <= 12, "{}", h.iterations);
        let close = |a: f64, b: f64, tol: f64, what: &str| {
            assert!(
                (a - b).abs() <= tol * b.abs().max(1e-300),
                "{frequency} Hz {what}: {a} vs {b}"
            );
        };
        close(h.amplitude, s.amplitude, 1e-6, "amplitude");
        assert!((h.mean - s.mean).abs() < 1e-6 * s.amplitude);
        for (x, y) in h.start.iter().zip(&s.start) {
            assert!(
                (x - y).abs() < 1e-5 * y.abs().max(1e-3 * s.amplitude.max(1.0)),
                "start {x} vs {y}"
            );
        }
        let (hc, sc) = (&h.cycle, &s.cycle);
        close(hc.electrical_energy, sc.electrical_energy, 1e-5, "energy");
        close(hc.rms_current, sc.rms_current, 1e-6, "rms current");
        close(hc.peak_current, sc.peak_current, 1e-4, "peak current");
        close(hc.series_loss, sc.series_loss, 1e-5, "series loss");
        close(hc.damping_loss, sc.damping_loss, 1e-5, "damping loss");
        close(hc.leakage_loss, sc.leakage_loss, 1e-5, "leakage loss");
        close(
            hc.film_voltage_swing,
            sc.film_voltage_swing,
            1e-4,
            "film swing",
        );
        close(hc.thd.unwrap(), sc.thd.unwrap(), 1e-3, "thd");
        assert_eq!(h.stable, s.stable);
        for (x, y) in h.multipliers.iter().zip(&s.multipliers) {
            assert!((x - y).abs() < 1e-5, "multiplier {x} vs {y}");
        }
    }
}

#[test]
fn a_current_limit_is_refused_by_name() {
    let circuit = Circuit::new(1e7, None, Some(1e-4)).unwrap();
    let e = balance(&Model::paper(), &circuit, &forcing(0.0, 1000.0, 20.0), 8).unwrap_err();
    assert!(
        matches!(&e, AnalysisError::Dynamics(DynamicsError::Circuit(p)) if p.name == "current_limit"),
        "{e:?}"
    );
}

#[test]
fn a_response_by_harmonic_balance_is_each_points_own_balance() {
    // Each point from its neighbour's series converges to the orbit found from scratch.
    let m = Model::paper();
    let circuit = Circuit::new(1e7, None, None).unwrap();
    let drive = forcing(0.0, 1500.0, 20.0).drive();
    let freqs = [20.0, 20.5, 21.0, 21.5];
    let method = CircuitMethod::harmonic(options(16), ShootingOptions::default());
    let points = dea_analysis::circuit::circuit_response(
        &m,
        &circuit,
        &drive,
        &freqs,
        &method,
        &mut |_, _| {},
    );
    let alone = balance(&m, &circuit, &forcing(0.0, 1500.0, 21.5), 16).unwrap();
    let last = points[3].as_ref().unwrap();
    assert!(last.series.is_some());
    assert!((last.amplitude / alone.amplitude - 1.0).abs() < 1e-9);
    assert!((last.cycle.average_power / alone.cycle.average_power - 1.0).abs() < 1e-9);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// ∮ Φs i dt = ∮ ζ Ḋ² dt + ∮ i² Rs dt + ∮ v²/Rl dt over a period of the balance's orbit, to
    /// a small multiple of its error.
    #[test]
    fn the_balances_cycle_energy_closes(
        rs in 1e6_f64..3e7,
        rl in 5e7_f64..1e9,
        bias in 0.0_f64..1500.0,
        amplitude in 200.0_f64..1200.0,
        frequency in 5.0_f64..60.0,
    ) {
        let circuit = Circuit::new(rs, Some(rl), None).unwrap();
        let o = balance(&Model::paper(), &circuit, &forcing(bias, amplitude, frequency), 24).unwrap();
        let c = &o.cycle;
        prop_assert!(c.residual.abs() < 1e-8 * c.electrical_energy.abs(),
            "residual {} of {}", c.residual, c.electrical_energy);
        prop_assert!(c.series_loss > 0.0 && c.leakage_loss > 0.0 && c.damping_loss > 0.0);
    }
}

/// The envelope through a circuit: a fast one leaves the direct envelope, and through 10 MΩ
/// the source may pass the static failure voltage where the film, behind the circuit, stays
/// below it; its limit is then met on the film's own voltage.
#[test]
fn the_envelope_through_a_circuit() {
    use dea_analysis::circuit::circuit_envelope;
    use dea_analysis::envelope::{EnvelopeOptions, Limit, envelope};
    let m = Model::paper();
    let options = EnvelopeOptions::default();
    // Above the 2f resonance, where the limit is the film's on the orbit. (Just below it, at
    // 23 Hz, the upper frame ends both, 1.5 % apart at 100 kΩ: the motional current through
    // the resistance damps the block, and the stroke there is most sensitive to damping.)
    let freqs = [30.0, 40.0];
    let direct = envelope(&m, 0.0, &freqs, &options).unwrap();
    // τ = 67 µs: ωτ = 0.013 at 30 Hz (a faster circuit is as close, and stiffer to shoot).
    let fast = Circuit::new(1e5, None, None).unwrap();
    let through = circuit_envelope(&m, &fast, 0.0, &freqs, &options).unwrap();
    let static_voltage = 12.51e3;
    for (d, t) in direct.iter().zip(&through) {
        let (d, t) = (d.as_ref().unwrap(), t.as_ref().unwrap());
        assert_eq!(d.limit, t.limit, "{} Hz", d.frequency);
        // Both located to 1e-4 of the static failure voltage; the film's gain, 1 − 8e-5 at
        // 30 Hz, shifts the rest.
        assert!(
            (d.amplitude_limit - t.amplitude_limit).abs() < 5e-4 * static_voltage,
            "{} Hz: {} vs {}",
            d.frequency,
            d.amplitude_limit,
            t.amplitude_limit
        );
    }
    let slow = Circuit::new(1e7, None, None).unwrap();
    let behind = circuit_envelope(&m, &slow, 0.0, &[30.0], &options).unwrap();
    let b = behind[0].as_ref().unwrap();
    let d = direct[0].as_ref().unwrap();
    assert!(
        b.amplitude_limit > d.amplitude_limit,
        "{} vs {}",
        b.amplitude_limit,
        d.amplitude_limit
    );
    // At the limit the film's peak voltage is the margin's, below the source's amplitude.
    let margin = match b.limit {
        Limit::ElectricalBreakdown => b.margins.breakdown,
        Limit::LossOfTension => b.margins.loss_of_tension,
        other => panic!("{other:?}"),
    };
    assert!(
        margin.value >= 0.0 && margin.value < 2e-3 * static_voltage,
        "{margin:?}"
    );
    assert!(
        margin.voltage.abs() < 0.9 * b.amplitude_limit,
        "{margin:?} at {}",
        b.amplitude_limit
    );
    let limited = Circuit::new(1e7, None, Some(1e-4)).unwrap();
    assert!(circuit_envelope(&m, &limited, 0.0, &[30.0], &options).is_err());
}

/// A branch in f through a circuit: each of its points is the orbit through the circuit that
/// shooting finds from scratch there, and its resonance lies within a grid step of the fine
/// grid's largest amplitude, at least as high.
#[test]
fn a_branch_through_a_circuit_is_its_orbits() {
    use dea_analysis::circuit::{CircuitBranchOptions, circuit_branch};
    use dea_analysis::continuation::shooting::DriveParameter;
    let m = Model::paper();
    let circuit = Circuit::new(1e7, None, None).unwrap();
    let drive = forcing(0.0, 2000.0, 22.0).drive();
    let b = circuit_branch(
        &m,
        &circuit,
        &drive,
        22.0,
        DriveParameter::Frequency,
        (22.0, 25.0),
        &CircuitBranchOptions::default(),
    )
    .unwrap();
    assert!(b.points.len() > 10, "{}", b.points.len());
    assert!(
        matches!(b.end, dea_analysis::continuation::BranchEnd::Bound { parameter } if (parameter - 25.0).abs() < 1e-9),
        "{:?}",
        b.end
    );
    for p in b.points.iter().step_by(b.points.len() / 4) {
        let alone = circuit_orbit(
            &m,
            &circuit,
            &forcing(0.0, 2000.0, p.parameter),
            None,
            &ShootingOptions::default(),
        )
        .unwrap();
        assert!(
            (p.orbit.amplitude / alone.amplitude - 1.0).abs() < 1e-7,
            "{} Hz: {} vs {}",
            p.parameter,
            p.orbit.amplitude,
            alone.amplitude
        );
    }
    let peak = b.resonance.unwrap();
    assert!(peak.bracketed);
    let grid: Vec<f64> = (0..=30).map(|k| 22.0 + 0.1 * f64::from(k)).collect();
    let on_grid = dea_analysis::circuit::circuit_response(
        &m,
        &circuit,
        &drive,
        &grid,
        &CircuitMethod::Shooting(ShootingOptions::default()),
        &mut |_, _| {},
    );
    let (k, best) = on_grid
        .iter()
        .enumerate()
        .map(|(k, o)| (k, o.as_ref().unwrap().amplitude))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(peak.amplitude >= best * (1.0 - 1e-9), "{peak:?} vs {best}");
    assert!(
        (peak.frequency - grid[k]).abs() <= 0.1 + 1e-9,
        "{peak:?} vs {}",
        grid[k]
    );
}
