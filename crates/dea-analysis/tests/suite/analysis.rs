//! Tests of the analyses: identities, limits, the paper's numbers, and bad input.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use dea_analysis::AnalysisError;
use dea_analysis::failure::{
    FailureMode, FailureOptions, PathPoint, StaticPath, failure, first_failure,
};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::linear::natural_frequency;
use dea_analysis::maps::{frame_support_grid, map_designs, prestretch_grid};
use dea_analysis::poincare::{PoincareOptions, poincare_section};
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::spectrum::SweepParameters;
use dea_analysis::spectrum::{Sweep, SweepOptions, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium, static_curve};
use dea_dynamics::SineVoltages;
use dea_dynamics::strategies::actuator;
use dea_dynamics::{
    Actuator, Damping, Drive, Model, Sampling, SimulationOptions, fit_polynomial, simulate,
};
use dea_geometry::Geometry;
use dea_material::Material;
use dea_numerics::ParameterError;
use proptest::prelude::*;

proptest! {
    /// The equilibrium at the static inverse's voltage is the position it came from, and it is
    /// stable on this model's rising static path.
    #[test]
    fn equilibrium_inverts_static_voltage(a in actuator(), u in 0.01..0.99_f64) {
        let (_, end) = a.evaluable_travel();
        let d = a.reference_position() + u * (end - a.reference_position());
        let phi = a.static_voltage(d).unwrap();
        let eq = equilibrium(&a, phi, &EquilibriumOptions::default()).unwrap();
        let l0 = a.geometry().support_length();
        prop_assert!((eq.position - d).abs() <= 1e-9 * l0, "{} vs {}", eq.position, d);
        prop_assert!(eq.stable);
    }

    /// At a located failure the critical voltage of the failing mode equals the holding voltage,
    /// and no mode has failed earlier on the path.
    #[test]
    fn failure_is_the_first_crossing(a in actuator()) {
        let f = failure(&a, &FailureOptions::default()).unwrap();
        let (d0, end) = (a.reference_position(), a.evaluable_travel().1);
        prop_assert!(f.position >= d0 && f.position <= end);
        let m = a.material();
        let h0 = a.geometry().thickness();
        let check = |d: f64| {
            let c = a.geometry().active_cone(d).unwrap();
            let phi = a.static_voltage(d).unwrap();
            (phi, m.loss_of_tension_voltage(h0, c.radial_stretch, c.hoop_stretch).unwrap(),
             m.breakdown_voltage(h0, c.radial_stretch, c.hoop_stretch).unwrap())
        };
        // The holding voltage can be compared with the critical ones unless the crossing lies
        // within the first millionth of the path. There Φ² = −r0/r1 is ill-conditioned: r0 is
        // the difference of the two films' nearly equal pulls, whose rounding (about 1e-12 of
        // each pull, measured) is no longer small next to r0 itself, and Φ jumps by parts per
        // million between neighbouring D (a draw with its crossing at Φ = 0.016 V had Φ above
        // the breakdown voltage by 1e-7 just before it).
        let unresolved = f.position - d0 < 1e-6 * (end - d0);
        // Just before the failure every margin is positive.
        let before = d0 + (f.position - d0) * (1.0 - 1e-6);
        if f.position > d0 && !unresolved {
            let (phi, lt, eb) = check(before);
            prop_assert!(phi < lt && phi < eb, "{phi} {lt} {eb}");
        }
        let (phi, lt, eb) = check(f.position);
        let close = |crit: f64| unresolved || (crit / phi - 1.0).abs() < 1e-6;
        match f.mode {
            FailureMode::LossOfTension => {
                prop_assert!(close(lt), "{phi} vs LT {lt}");
                prop_assert!((f.voltage / lt - 1.0).abs() < 1e-12);
            }
            FailureMode::ElectricalBreakdown => {
                prop_assert!(close(eb), "{phi} vs EB {eb}");
                prop_assert!((f.voltage / eb - 1.0).abs() < 1e-12);
            }
            FailureMode::None => prop_assert!((f.position - end).abs() < 1e-12 * end),
            FailureMode::PullIn => prop_assert!(false, "this model has no fold: {f:?}"),
        }
    }

    /// The product of the Floquet multipliers is exp(−ζT/M) (Liouville) and both lie inside
    /// the unit circle for ζ > 0.
    #[test]
    fn floquet_product_is_liouville(f in 5.0..80.0_f64, zeta in 0.05..5.0_f64, amp in 0.5e3..3e3_f64) {
        let model = Model::paper().with_damping(Damping::Constant(zeta)).unwrap();
        let o = periodic_orbit(&model, &SineForcing::new(Sine { bias: 0.0, amplitude: amp, frequency: f }).unwrap(), None, &ShootingOptions::default()).unwrap();
        let [m1, m2] = o.multipliers;
        let product = m1.re * m2.re - m1.im * m2.im;
        let expected = (-zeta * o.period / model.mass()).exp();
        prop_assert!((product / expected - 1.0).abs() < 1e-6, "{product} vs {expected}");
        prop_assert!(m1.modulus() < 1.0 && m2.modulus() < 1.0 && o.stable);
    }
}

/// The shooting orbit equals the last period of a long transient that has settled.
#[test]
fn shooting_equals_settled_transient() {
    let model = Model::paper();
    let forcing = SineForcing::new(Sine {
        bias: 500.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .unwrap();
    let drive = forcing.to_drive();
    let o = periodic_orbit(&model, &forcing, None, &ShootingOptions::default()).unwrap();
    assert_eq!(o.period, 1.0 / 24.1);
    // The transient decays as exp(−ζt/2M), time constant 0.17 s: 200 periods (8.3 s) is 50 of them.
    let n = 200.0;
    let t_end = n * o.period;
    let run = simulate(
        &model,
        &drive,
        &Sampling::Times(vec![0.0, t_end]),
        &SimulationOptions {
            solver: ShootingOptions::default().solver,
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    let (d, v) = (run.position[1], run.velocity[1]);
    let l0 = model.actuator().geometry().support_length();
    assert!((d - o.start[0]).abs() < 1e-9 * l0, "{d} vs {}", o.start[0]);
    assert!(
        (v - o.start[1]).abs() < 1e-9 * l0 * forcing.frequency() * 6.3,
        "{v} vs {}",
        o.start[1]
    );
}

/// The exact static curve agrees with a dynamic run at 0.01 Hz.
#[test]
fn static_curve_agrees_with_slow_dynamics() {
    let model = Model::paper();
    let a = model.actuator();
    let amp = 8e3;
    let run = simulate(
        &model,
        &Drive::Sine {
            bias: 0.0,
            amplitude: amp,
            frequency: 0.01,
        },
        &Sampling::Rate {
            rate: 2.0,
            duration: 50.0,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for (&t, &d) in run.time.iter().zip(&run.position) {
        let phi = amp * (std::f64::consts::TAU * 0.01 * t).sin();
        let eq = equilibrium(a, phi, &EquilibriumOptions::default()).unwrap();
        worst = worst.max((d - eq.position).abs());
    }
    let top = equilibrium(a, amp, &EquilibriumOptions::default())
        .unwrap()
        .displacement;
    assert!(
        worst < 1e-4 * top,
        "dynamic run leaves the static curve by {worst:e} m of {top:e}"
    );
}

/// A path built with a fold: Φ(D) = 10 kV sin(πD/L) for D in [0, L] peaks at D = L/2, and the
/// stiffness (∝ dΦ/dD on a static path) is its derivative; the critical voltages are out of
/// reach. The detector finds the fold at L/2 and 10 kV.
#[test]
fn fold_detector_finds_a_built_fold() {
    struct Folding;
    impl StaticPath for Folding {
        fn span(&self) -> (f64, f64) {
            (0.0, 0.01)
        }
        fn point(&self, d: f64) -> Result<PathPoint, AnalysisError> {
            let x = std::f64::consts::PI * d / 0.01;
            Ok(PathPoint {
                voltage: 1e4 * x.sin(),
                loss_of_tension: 1e9,
                breakdown: 1e9,
                stiffness: 100.0 * x.cos(),
                places: None,
            })
        }
    }
    let f = first_failure(&Folding, &FailureOptions::default()).unwrap();
    assert_eq!(f.mode, FailureMode::PullIn);
    assert!((f.position - 0.005).abs() < 1e-11, "{}", f.position);
    assert!((f.voltage - 1e4).abs() < 1e-6);
    // With a breakdown voltage below the fold, breakdown comes first.
    struct Breaking;
    impl StaticPath for Breaking {
        fn span(&self) -> (f64, f64) {
            (0.0, 0.01)
        }
        fn point(&self, d: f64) -> Result<PathPoint, AnalysisError> {
            let p = Folding.point(d)?;
            Ok(PathPoint {
                breakdown: 5e3,
                ..p
            })
        }
    }
    let f = first_failure(&Breaking, &FailureOptions::default()).unwrap();
    assert_eq!(f.mode, FailureMode::ElectricalBreakdown);
    assert!((f.voltage - 5e3).abs() < 1e-3);
}

/// The paper's Fig. 7b: with Eq. 12 the resonance lies within 0.5 % of 23.59 Hz.
#[test]
fn papers_resonance_with_eq12() {
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let f: Vec<f64> = (0..21).map(|i| 20.0 + 0.4 * f64::from(i)).collect();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .unwrap();
    let r = frequency_response(&model, &drive, &f, &ResponseOptions::default()).unwrap();
    assert!(r.resonance.bracketed);
    assert!(
        (r.resonance.frequency / 23.59 - 1.0).abs() < 5e-3,
        "{:?}",
        r.resonance
    );
    // The refined peak is at least the best grid value.
    let best = r.points.iter().map(|p| p.amplitude).fold(0.0, f64::max);
    assert!(r.resonance.amplitude >= best);
}

/// The paper's Fig. 7d: the swept response's spectrum peaks within 1 % of 47.28 Hz.
#[test]
fn papers_swept_spectrum() {
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let s = swept_sine(
        &model,
        &Sweep::paper(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        &SweepOptions::default(),
    )
    .unwrap();
    assert!(
        (s.spectral_peak / 47.28 - 1.0).abs() < 1e-2,
        "{}",
        s.spectral_peak
    );
    // The response peaks near 24 s, when the drive passes the resonance.
    assert!(s.peak_time > 22.0 && s.peak_time < 26.0, "{}", s.peak_time);
}

/// The Poincaré section converges to the shooting fixed point (Fig. 6c).
#[test]
fn poincare_section_converges_to_fixed_point() {
    let p = poincare_section(
        &Model::paper(),
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 24.1,
        })
        .unwrap(),
        &PoincareOptions {
            periods: 120,
            samples_per_period: 20,
            ..PoincareOptions::default()
        },
    )
    .unwrap();
    assert_eq!(p.section.len(), 121);
    assert!(p.distances[120] < 1e-6, "{}", p.distances[120]);
    // Geometric convergence at the rate of the largest multiplier, over the middle of the run.
    let rate = p.orbit.multipliers[0].modulus();
    let observed = (p.distances[80] / p.distances[40]).powf(1.0 / 40.0);
    assert!((observed / rate - 1.0).abs() < 0.05, "{observed} vs {rate}");
}

/// The damping identification round trip: amplitudes generated with Eq. 12 at five
/// frequencies give ζ back at each, and the quadratic fit of those gives Eq. 12 back.
#[test]
fn damping_identification_round_trip() {
    let law = Damping::paper_eq12();
    let f = [21.0, 22.5, 23.5, 24.5, 26.0];
    let opts = ShootingOptions::default();
    let identify = IdentifyOptions::default();
    let mut zetas = Vec::new();
    for &fi in &f {
        let z = law.at_frequency(fi);
        let m = Model::paper().with_damping(Damping::Constant(z)).unwrap();
        let measured = periodic_orbit(
            &m,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: fi,
            })
            .unwrap(),
            None,
            &opts,
        )
        .unwrap()
        .amplitude;
        let forcing = SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: fi,
        })
        .unwrap();
        let back = identify_damping(&Model::paper(), &forcing, measured, &identify).unwrap();
        assert!((back / z - 1.0).abs() < 1e-6, "f = {fi}: {back} vs {z}");
        zetas.push(back);
    }
    let fit = fit_polynomial(&f, &zetas, 2).unwrap();
    let Damping::Polynomial(eq12) = law else {
        panic!("Eq. 12 is a polynomial")
    };
    for (c, e) in fit.coefficients.iter().zip(eq12) {
        assert!((c / e - 1.0).abs() < 1e-3, "{:?}", fit.coefficients);
    }
}

/// Parallel maps give the same results as a serial loop.
#[test]
fn parallel_map_equals_serial() {
    let base = Geometry::paper();
    let b: Vec<f64> = (0..8).map(|i| 0.02 + 0.004 * f64::from(i)).collect();
    let l: Vec<f64> = (0..8).map(|i| 0.02 + 0.003 * f64::from(i)).collect();
    let grid = frame_support_grid(&base, &b, &l);
    let m = Material::oppo_band_8003();
    let opts = FailureOptions::default();
    let parallel = map_designs(&grid, &m, |a| failure(a, &opts));
    let mut serial = Vec::new();
    for (i, &bi) in b.iter().enumerate() {
        for (j, &lj) in l.iter().enumerate() {
            // Each cell is the design with B and L0 from its row and column.
            let g = grid.get(i, j).unwrap().as_ref().unwrap();
            assert_eq!((g.frame_radius(), g.support_length()), (bi, lj));
            serial.push(((i, j), failure(&Actuator::new(*g, m).unwrap(), &opts)));
        }
    }
    assert_eq!(parallel.iter().count(), 64);
    assert_eq!((parallel.rows(), parallel.columns()), (&b[..], &l[..]));
    for ((pi, p), (si, s)) in parallel.iter().zip(&serial) {
        assert_eq!(pi, *si);
        assert_eq!(p.as_ref().unwrap(), s.as_ref().unwrap());
    }
    assert_eq!(parallel.row(2).len(), 8);
    assert_eq!(parallel.column(3).count(), 8);
    assert!(parallel.get(8, 0).is_none() && parallel.row(8).is_empty());
    // Invalid grid cells stay in place as errors: B = A.
    let bad = frame_support_grid(&base, &[base.block_radius()], &[base.support_length()]);
    let r = map_designs(&bad, &m, |a| failure(a, &opts));
    assert!(matches!(
        r.get(0, 0),
        Some(Err(AnalysisError::InvalidDesign {
            row: 0,
            column: 0,
            ..
        }))
    ));
    let pre = prestretch_grid(&base, &[1.0, 2.0], &[1.0, 2.0]);
    assert_eq!(pre.iter().count(), 4);
    let g = pre.get(1, 0).unwrap().as_ref().unwrap();
    assert_eq!((g.active_prestretch(), g.passive_prestretch()), (2.0, 1.0));
}

/// The static curve rises monotonically and starts at D0.
#[test]
fn static_curve_of_the_paper() {
    let a = Actuator::paper();
    let c = static_curve(&a, 500).unwrap();
    assert_eq!(c[0].position, a.reference_position());
    assert!(
        c.windows(2)
            .all(|w| w[1].voltage > w[0].voltage && w[1].stable)
    );
    assert!(matches!(
        static_curve(&a, 1),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "points",
            ..
        }))
    ));
}

/// Bad input: a voltage past failure, a frequency of zero or below, a non-sine drive, a
/// voltage no equilibrium reaches.
#[test]
fn bad_input_gives_typed_errors() {
    let m = Model::paper();
    assert!(matches!(
        natural_frequency(&m.oscillator(), 2e4),
        Err(AnalysisError::PastFailure {
            mode: FailureMode::ElectricalBreakdown,
            ..
        })
    ));
    assert!(matches!(
        natural_frequency(&m.oscillator(), f64::NAN),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "bias",
            ..
        }))
    ));
    let o = ShootingOptions::default();
    // A forcing is validated once, where it is built; a non-sine drive does not compile.
    for f in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: f
            }),
            Err(AnalysisError::InvalidParameter(ParameterError {
                name: "frequency",
                ..
            }))
        ));
    }
    assert!(matches!(
        SineForcing::new(Sine {
            bias: f64::NAN,
            amplitude: 2e3,
            frequency: 5.0
        }),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "bias",
            ..
        }))
    ));
    assert!(matches!(
        SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: f64::INFINITY
        }),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "amplitude",
            ..
        }))
    ));
    assert!(matches!(
        periodic_orbit(
            &m,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 3e4,
                frequency: 20.0
            })
            .unwrap(),
            None,
            &o
        ),
        Err(AnalysisError::PastFailure { .. })
    ));
    let r = ResponseOptions::default();
    assert!(matches!(
        frequency_response(
            &m,
            &SineDrive::new(SineVoltages {
                bias: 0.0,
                amplitude: 1e3
            })
            .unwrap(),
            &[20.0, 10.0],
            &r
        ),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "frequencies",
            ..
        }))
    ));
    assert!(matches!(
        frequency_response(
            &m,
            &SineDrive::new(SineVoltages {
                bias: 0.0,
                amplitude: 1e3
            })
            .unwrap(),
            &[],
            &r
        ),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "frequencies",
            ..
        }))
    ));
    // 1 MV would hold the block past the end of the travel: no equilibrium.
    assert!(matches!(
        equilibrium(m.actuator(), 1e6, &EquilibriumOptions::default()),
        Err(AnalysisError::NoEquilibrium { .. })
    ));
    // A sweep down that would pass 0 Hz, a rate of zero, a record too short for a spectrum.
    let down = Sweep::new(SweepParameters {
        bias: 0.0,
        amplitude: 1e3,
        start_frequency: 5.0,
        rate: -1.0,
    })
    .unwrap();
    assert!(matches!(
        swept_sine(
            &m,
            &down,
            &SweepOptions {
                duration: 10.0,
                ..SweepOptions::default()
            }
        ),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "duration",
            ..
        }))
    ));
    assert!(matches!(
        Sweep::new(SweepParameters {
            bias: 0.0,
            amplitude: 1e3,
            start_frequency: 5.0,
            rate: 0.0
        }),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "rate",
            ..
        }))
    ));
    assert!(matches!(
        swept_sine(
            &m,
            &down,
            &SweepOptions {
                duration: 0.002,
                ..SweepOptions::default()
            }
        ),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "duration",
            ..
        }))
    ));
}

proptest! {
    /// The evidence that this model has no fold: along the whole static path of any design,
    /// extremes included, the stiffness at the holding voltage stays positive (equivalently
    /// Φ(D) rises monotonically from D0 to the end of the travel).
    #[test]
    fn no_fold_anywhere(a in dea_dynamics::strategies::extreme_actuator()) {
        let (d0, end) = (a.reference_position(), a.evaluable_travel().1);
        for i in 1..=200 {
            let d = d0 + (end - d0) * f64::from(i) / 200.0;
            let Ok(s) = a.split(d.min(end)) else { continue };
            let phi = s.holding_voltage().unwrap_or(0.0);
            // Positive to rounding: with a slack passive film and flat cones the stiffness tends
            // to zero (the Maxwell stress cancels the active film's radial tension), and there
            // its computed value is rounding noise of the two terms it is the sum of.
            let scale = s.d_mechanical.abs() + phi * phi * s.d_electrical.abs();
            let k = s.stiffness(phi);
            prop_assert!(k > -1e-12 * scale, "fold near D = {d}: k = {k} of {scale}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(12),
        ..ProptestConfig::default()
    })]
    /// Harmonic balance with 8 harmonics agrees with shooting on the amplitude, and its error
    /// estimate is honest (the true difference lies within it, plus shooting's own error).
    /// Shooting integrates to rtol 1e-10 of the position D itself, not of the vibration about
    /// it: for a response of micrometres about a mean of millimetres its error is some
    /// 1e-10 of the mean (a soak drew an amplitude of 8.4 µm, where the two differ by 1.6e-13 m,
    /// twice what 1e-8 of the amplitude allowed).
    #[test]
    fn harmonic_balance_agrees_with_shooting(f in 10.0..40.0_f64, zeta in 0.1..2.0_f64, amp in 0.5e3..3e3_f64, bias in 0.0..2e3_f64) {
        use dea_analysis::harmonic::{harmonic_balance, HarmonicOptions};
        let model = Model::paper().with_damping(Damping::Constant(zeta)).unwrap();
        let drive = SineForcing::new(Sine { bias, amplitude: amp, frequency: f }).unwrap();
        let s = periodic_orbit(&model, &drive, None, &ShootingOptions::default()).unwrap();
        let h = harmonic_balance(&model, &drive, None, &HarmonicOptions::default()).unwrap();
        let diff = (h.amplitude - s.amplitude).abs();
        let shooting_error = 1e-8 * s.amplitude + 1e-10 * s.mean;
        prop_assert!(diff <= 2.0 * h.error_estimate + shooting_error, "HB {} vs shooting {} (estimate {:e})", h.amplitude, s.amplitude, h.error_estimate);
        prop_assert!((h.mean - s.mean).abs() <= 1e-8 * s.mean);
    }
}

/// More harmonics, smaller error estimate (until rounding), and bad input is an error.
#[test]
fn harmonic_balance_converges_with_harmonics() {
    use dea_analysis::harmonic::{HarmonicOptions, Harmonics, harmonic_balance};
    let model = Model::paper().with_damping(Damping::paper_eq12()).unwrap();
    let drive = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 23.59,
    })
    .unwrap();
    let est: Vec<f64> = [1, 2, 4, 8]
        .iter()
        .map(|&h| {
            harmonic_balance(
                &model,
                &drive,
                None,
                &HarmonicOptions {
                    harmonics: Harmonics::new(h).unwrap(),
                    ..HarmonicOptions::default()
                },
            )
            .unwrap()
            .error_estimate
        })
        .collect();
    assert!(est.windows(2).all(|w| w[1] < w[0]), "{est:?}");
    // No harmonics, or more than 256, are refused where the number is made.
    for bad in [0, 257] {
        assert_eq!(Harmonics::new(bad).unwrap_err().name, "harmonics");
    }
    // A guess with the wrong number of coefficients is refused, not silently replaced.
    assert!(matches!(
        harmonic_balance(
            &model,
            &drive,
            Some(&[0.014, 0.0]),
            &HarmonicOptions::default()
        ),
        Err(AnalysisError::InvalidParameter(ParameterError {
            name: "guess",
            value: 2.0,
            ..
        }))
    ));
    assert!(matches!(
        harmonic_balance(
            &model,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 3e4,
                frequency: 20.0
            })
            .unwrap(),
            None,
            &HarmonicOptions::default()
        ),
        Err(AnalysisError::PastFailure { .. })
    ));
}
