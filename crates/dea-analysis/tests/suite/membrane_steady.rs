//! Steady states of a membrane actuator through the same shooting, harmonic balance and
//! response code as the cone's ([`dea_analysis::films::SteadyFilms`]), each against an answer
//! known without them: Liouville's formula, a settled transient, the other method, and the
//! linear resonance of the direct solution's stiffness.

#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::panic, missing_docs)]

use std::f64::consts::TAU;
use std::sync::OnceLock;

use dea_analysis::AnalysisError;
use dea_analysis::failure::FailureOptions;
use dea_analysis::films::{SteadyFilms, SteadyMembrane};
use dea_analysis::forcing::{Sine, SineDrive, SineForcing, SineVoltages};
use dea_analysis::harmonic::{HarmonicOptions, harmonic_balance};
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
use dea_dynamics::{Actuator, Damping, Films, Model, Sampling, SimulationOptions, simulate_films};

const MASS: f64 = 0.01516;
const ZETA: f64 = 0.181;

/// The paper's design in the membrane shape, its surrogate to 4 kV (built once: 0.2 s).
fn model() -> &'static Model<SteadyMembrane> {
    static MODEL: OnceLock<Model<SteadyMembrane>> = OnceLock::new();
    MODEL.get_or_init(|| {
        let paper = Actuator::paper();
        let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
        let films = MembraneFilms::new(a, 4e3, 1e-8, MembraneOptions::default()).unwrap();
        let films = SteadyMembrane::new(films, &FailureOptions::default()).unwrap();
        Model::new(films, MASS, Damping::Constant(ZETA)).unwrap()
    })
}

fn forcing(bias: f64, amplitude: f64, frequency: f64) -> SineForcing {
    SineForcing::new(Sine {
        bias,
        amplitude,
        frequency,
    })
    .unwrap()
}

/// Shooting's orbit is the end of a long transient from rest, and its multipliers' product is
/// exp(−ζT/M) whatever the films.
#[test]
fn a_membrane_orbit_is_the_settled_transient_and_obeys_liouville() {
    let model = model();
    let forcing = forcing(500.0, 2e3, 29.0);
    let o = periodic_orbit(model, &forcing, None, &ShootingOptions::default()).unwrap();
    let [m1, m2] = o.multipliers;
    let product = m1.re * m2.re - m1.im * m2.im;
    let expected = (-ZETA * o.period / MASS).exp();
    assert!(
        (product / expected - 1.0).abs() < 1e-6,
        "{product} vs {expected}"
    );
    assert!(o.stable && !o.crosses_failure);
    // 2M/ζ = 0.17 s: 150 periods (5.2 s) is 31 decay times.
    let run = simulate_films(
        model,
        &forcing.to_drive(),
        &Sampling::Times(vec![0.0, 150.0 * o.period]),
        &SimulationOptions {
            solver: ShootingOptions::default().solver,
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    let l0 = model.films().support_length();
    assert!(
        (run.position[1] - o.start[0]).abs() < 1e-9 * l0,
        "{} vs {}",
        run.position[1],
        o.start[0]
    );
    assert!((run.velocity[1] - o.start[1]).abs() < 1e-9 * l0 * TAU * forcing.frequency());
}

/// Harmonic balance and shooting are two methods for one orbit: on membrane films they agree
/// to their tolerances, without a bias (the motion at 2f) and with one.
#[test]
fn harmonic_balance_agrees_with_shooting_on_membrane_films() {
    let model = model();
    for (bias, frequency) in [(0.0, 24.1), (0.0, 29.0), (1e3, 45.0)] {
        let forcing = forcing(bias, 2e3, frequency);
        let s = periodic_orbit(model, &forcing, None, &ShootingOptions::default()).unwrap();
        let h = harmonic_balance(model, &forcing, None, &HarmonicOptions::default()).unwrap();
        assert!(
            (h.amplitude / s.amplitude - 1.0).abs() < 1e-6,
            "{bias} V, {frequency} Hz: {} against {}",
            h.amplitude,
            s.amplitude
        );
        assert!((h.mean - s.mean).abs() < 1e-9 * model.films().support_length());
    }
}

/// A small drive about a bias is a linear oscillator of the direct solution's stiffness at
/// the bias's equilibrium: its amplitude peaks at ω² = k/M − ζ²/(2M²).
#[test]
fn a_small_drive_peaks_at_the_direct_stiffness_resonance() {
    let model = model();
    let bias = 1e3;
    let rest = model
        .films()
        .actuator()
        .equilibrium(bias, &MembraneOptions::default())
        .unwrap();
    let omega2 = rest.stiffness / MASS - ZETA * ZETA / (2.0 * MASS * MASS);
    let expected = omega2.sqrt() / TAU;
    let drive = SineDrive::new(SineVoltages {
        bias,
        amplitude: 20.0,
    })
    .unwrap();
    let grid: Vec<f64> = (0..11).map(|i| 54.0 + f64::from(i)).collect();
    let r = frequency_response(model, &drive, &grid, &ResponseOptions::default()).unwrap();
    assert!(r.resonance.bracketed);
    assert!(
        (r.resonance.frequency / expected - 1.0).abs() < 2e-4,
        "{} Hz against {expected} Hz",
        r.resonance.frequency
    );
    // The membrane is stiffer than the cone: its resonance lies well above the cone's.
    let cone = Actuator::paper();
    let k = cone
        .stiffness(cone.equilibrium_position(bias).unwrap(), bias)
        .unwrap();
    assert!(expected > 1.2 * (k / MASS).sqrt() / TAU);
}

/// A drive whose peak reaches the membrane's own static failure (11.09 kV) is refused, as a
/// cone's is at its own, with the membrane's critical voltage.
#[test]
fn a_drive_past_the_membranes_static_failure_is_refused() {
    let model = model();
    let first = model.films().static_failure().unwrap();
    let forcing = forcing(first.voltage - 100.0, 200.0, 30.0);
    match periodic_orbit(model, &forcing, None, &ShootingOptions::default()) {
        Err(AnalysisError::PastFailure {
            critical_voltage, ..
        }) => assert_eq!(critical_voltage, first.voltage),
        other => panic!("{other:?}"),
    }
    match harmonic_balance(model, &forcing, None, &HarmonicOptions::default()) {
        Err(AnalysisError::PastFailure { .. }) => {}
        other => panic!("{other:?}"),
    }
}

/// Films that evaluate their critical voltages on every `1`-th sample of an orbit: the full
/// scan the membrane's strided search must equal.
struct Strided<'a, F>(&'a F, usize);

impl<F: Films> Films for Strided<'_, F> {
    fn evaluable_travel(&self) -> (f64, f64) {
        self.0.evaluable_travel()
    }
    fn reference_position(&self) -> f64 {
        self.0.reference_position()
    }
    fn support_length(&self) -> f64 {
        self.0.support_length()
    }
    fn force_and_stiffness(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<(f64, f64), dea_dynamics::DynamicsError> {
        self.0.force_and_stiffness(position, voltage)
    }
    fn critical_voltages(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<dea_dynamics::CriticalVoltages, dea_dynamics::DynamicsError> {
        self.0.critical_voltages(position, voltage)
    }
    fn margin_stride(&self) -> usize {
        self.1
    }
    fn failure_margins(&self, position: f64, voltage: f64, screen: bool) -> Option<[f64; 2]> {
        self.0.failure_margins(position, voltage, screen)
    }
}

/// The least margins of an orbit found from every 16th sample and those near the least equal
/// the scan of every sample, for the membrane (whose stride it is) and for the cone, with and
/// without a bias.
#[test]
fn strided_orbit_margins_equal_the_full_scan() {
    use dea_analysis::margins::orbit_margins;
    let membrane = model();
    let cone = Model::paper();
    for (bias, frequency) in [(0.0, 29.0), (1e3, 45.0), (2e3, 20.0)] {
        let forcing = forcing(bias, 2e3, frequency);
        let drive = forcing.to_drive();
        let o = periodic_orbit(membrane, &forcing, None, &ShootingOptions::default()).unwrap();
        let times: Vec<f64> = (0..=1024)
            .map(|i| o.period * f64::from(i) / 1024.0)
            .collect();
        let run = simulate_films(
            membrane,
            &drive,
            &Sampling::Times(times.clone()),
            &SimulationOptions {
                initial: Some(o.start),
                ..SimulationOptions::default()
            },
        )
        .unwrap();
        for stride in [16, 7] {
            let full = orbit_margins(&Strided(membrane.films(), 1), &drive, &times, &run.position);
            let strided = orbit_margins(
                &Strided(membrane.films(), stride),
                &drive,
                &times,
                &run.position,
            );
            assert_eq!(strided.unwrap(), full.unwrap(), "{bias} V, {frequency} Hz");
            let full = orbit_margins(&Strided(cone.actuator(), 1), &drive, &times, &run.position);
            let strided = orbit_margins(
                &Strided(cone.actuator(), stride),
                &drive,
                &times,
                &run.position,
            );
            assert_eq!(strided.unwrap(), full.unwrap());
        }
        assert_eq!(membrane.films().margin_stride(), 16);
    }
}
