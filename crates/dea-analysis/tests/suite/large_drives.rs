//! Large drives: a frequency response reports each frequency without a steady state (and why)
//! instead of aborting, and every orbit carries its margins to the film's failure and the
//! frames over the cycle.

// Grid frequencies come back as they went in: exact comparison is right.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::expect_used,
    clippy::float_cmp,
    missing_docs
)]

use dea_analysis::AnalysisError;
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::harmonic::{HarmonicOptions, harmonic_balance};
use dea_analysis::reasons::FailureKind;
use dea_analysis::response::{ResponseOptions, SteadyMethod, frequency_response};
use dea_analysis::shooting::{ShootingOptions, orbit_past_static_failure, periodic_orbit};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Damping, Model};

fn light() -> Model {
    Model::paper()
        .with_damping(Damping::Constant(0.05))
        .unwrap()
}

#[test]
fn a_frequency_where_the_block_reaches_a_frame_is_reported_and_the_curve_completes() {
    // Issue 12's case: at 6 kV with zeta = 0.05 the block reaches a frame near 23.38 Hz.
    let f = [15.0, 20.0, 23.38, 30.0, 40.0];
    let r = frequency_response(
        &light(),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 6e3,
        })
        .unwrap(),
        &f,
        &ResponseOptions::default(),
    )
    .unwrap();
    assert_eq!(r.points.len() + r.failures.len(), f.len());
    let failed = r
        .failures
        .iter()
        .find(|p| p.frequency == 23.38)
        .expect("23.38 Hz fails");
    let kind = failed.failure.kind;
    assert!(
        matches!(kind, FailureKind::LowerFrame | FailureKind::UpperFrame),
        "{kind:?}"
    );
    let d = failed.failure.position.unwrap();
    // Where: at a frame plane.
    assert!(d.abs() < 1e-9 || (d - 0.028).abs() < 1e-9, "D = {d}");
    assert!(
        r.points.iter().any(|p| p.frequency == 15.0)
            && r.points.iter().any(|p| p.frequency == 40.0)
    );
}

#[test]
fn a_drive_past_the_static_failure_names_the_mode_at_every_frequency() {
    // Phi_dc + Phi_ac = 13.5 kV, past the paper's static breakdown at 12.51 kV.
    let r = frequency_response(
        &Model::paper(),
        &SineDrive::new(SineVoltages {
            bias: 11.5e3,
            amplitude: 2e3,
        })
        .unwrap(),
        &[20.0, 30.0],
        &ResponseOptions::default(),
    );
    let Err(AnalysisError::NoSteadyState { failures }) = r else {
        panic!("{r:?}")
    };
    assert_eq!(failures.len(), 2);
    for p in &failures {
        assert_eq!(
            p.failure.kind,
            FailureKind::ElectricalBreakdown,
            "{:?}",
            p.failure
        );
        assert!((p.failure.voltage.unwrap() / 12.51e3 - 1.0).abs() < 1e-3);
    }
}

#[test]
fn margins_are_the_orbit_extremes_and_the_critical_voltages_on_it() {
    let model = Model::paper();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .unwrap();
    let o = periodic_orbit(&model, &forcing, None, &ShootingOptions::default()).unwrap();
    let m = o.margins;
    let l0 = 0.028;
    // The frames: the orbit's extremes, to the sampling (1024 samples a period: a sampled
    // extreme lies inside the interpolated one by at most about (pi/1024)^2 of the swing).
    assert!(m.lower_frame.value >= o.min && m.lower_frame.value - o.min < 1e-7 * l0);
    assert!(m.upper_frame.value >= l0 - o.max && m.upper_frame.value - (l0 - o.max) < 1e-7 * l0);
    // The film: critical voltage minus |Phi| at the recorded place, and nowhere smaller.
    let a = model.actuator();
    let at = m.loss_of_tension;
    let c = a.critical_voltages(at.position).unwrap();
    assert!((at.value - (c.loss_of_tension - at.voltage.abs())).abs() < 1e-9 * c.loss_of_tension);
    assert!(m.breakdown.value > 0.0 && m.loss_of_tension.value > 0.0 && !o.crosses_failure);
    // Harmonic balance samples its own cycle: the same margins to its accuracy.
    let hb = frequency_response(
        &model,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        &[24.1],
        &ResponseOptions::default(),
    )
    .unwrap();
    let sh = frequency_response(
        &model,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        &[24.1],
        &ResponseOptions {
            method: SteadyMethod::Shooting,
            ..ResponseOptions::default()
        },
    )
    .unwrap();
    let (h, s) = (hb.points[0].margins, sh.points[0].margins);
    for (x, y, scale) in [
        (h.lower_frame.value, s.lower_frame.value, l0),
        (h.upper_frame.value, s.upper_frame.value, l0),
        (
            h.loss_of_tension.value,
            s.loss_of_tension.value,
            c.loss_of_tension,
        ),
        (h.breakdown.value, s.breakdown.value, c.breakdown),
    ] {
        assert!((x - y).abs() < 1e-5 * scale, "{x} vs {y}");
    }
    assert_eq!(hb.points[0].multipliers.len(), 2);
}

#[test]
fn the_harmonic_series_starts_where_the_orbit_starts() {
    let forcing = SineForcing::new(Sine {
        bias: 500.0,
        amplitude: 2e3,
        frequency: 40.0,
    })
    .unwrap();
    let o = harmonic_balance(&Model::paper(), &forcing, None, &HarmonicOptions::default()).unwrap();
    assert!((o.position_at(0.0) - o.start[0]).abs() < 1e-15);
    assert!((o.position_at(o.period) - o.start[0]).abs() < 1e-12);
    assert!(
        o.max >= o.mean && o.mean >= o.min && (0.5 * (o.max - o.min) - o.amplitude).abs() < 1e-15
    );
}

#[test]
fn the_envelope_limit_is_where_a_margin_crosses_zero() {
    use dea_analysis::envelope::{EnvelopeOptions, Limit, SEARCH_BOUND, envelope};
    let model = light();
    let options = EnvelopeOptions::default();
    let freqs = [12.0, 23.0, 40.0];
    let e: Vec<_> = envelope(&model, 0.0, &freqs, &options)
        .unwrap()
        .into_iter()
        .map(Result::unwrap)
        .collect();
    let tol = options.tolerance * 12.51e3;
    for p in &e {
        // The orbit is continued past the static failure voltage where it stays inside.
        assert!(
            p.amplitude_limit > 0.0 && p.amplitude_limit < SEARCH_BOUND * 12.51e3,
            "{p:?}"
        );
        assert!(p.stroke > 0.0);
        let at = |phi: f64| {
            let forcing = SineDrive::new(SineVoltages {
                bias: 0.0,
                amplitude: phi,
            })
            .unwrap()
            .at(p.frequency)
            .unwrap();
            orbit_past_static_failure(&model, &forcing, None, &ShootingOptions::default())
        };
        // Just below: inside every limit.
        let below = at(p.amplitude_limit).unwrap();
        let m = below.margins;
        assert!(below.stable && m.lower_frame.value > 0.0 && m.upper_frame.value > 0.0);
        assert!(m.loss_of_tension.value > 0.0 && m.breakdown.value > 0.0);
        // Just above: outside the named one (or no orbit there at all).
        assert!(
            !matches!(p.limit, Limit::StaticFailure | Limit::SearchBound),
            "{p:?}"
        );
        match at(p.amplitude_limit + 2.0 * tol) {
            Ok(o) => {
                let m = o.margins;
                let outside = match p.limit {
                    Limit::LowerFrame => m.lower_frame.value <= 0.0,
                    Limit::UpperFrame => m.upper_frame.value <= 0.0,
                    Limit::LossOfTension => m.loss_of_tension.value < 0.0,
                    Limit::ElectricalBreakdown => m.breakdown.value < 0.0,
                    Limit::Unstable => !o.stable,
                    Limit::Fold | Limit::StaticFailure | Limit::SearchBound => false,
                };
                assert!(
                    outside,
                    "{p:?}: the orbit above is inside ({m:?}, stable {})",
                    o.stable
                );
            }
            Err(e) => assert!(
                matches!(p.limit, Limit::Fold | Limit::LowerFrame | Limit::UpperFrame),
                "{p:?}: {e}"
            ),
        }
    }
    // Near the 2f resonance the film survives far less drive than far from it.
    assert!(
        e[1].amplitude_limit < e[0].amplitude_limit.min(e[2].amplitude_limit),
        "{e:?}"
    );
}

#[test]
fn the_lyapunov_exponent_of_a_periodic_orbit_is_the_log_of_its_multiplier_over_the_period() {
    use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
    let model = Model::paper();
    for (amplitude, frequency) in [(2e3, 24.1), (4e3, 30.0)] {
        let o = periodic_orbit(
            &model,
            &SineForcing::new(Sine {
                bias: 0.0,
                amplitude,
                frequency,
            })
            .unwrap(),
            None,
            &ShootingOptions::default(),
        )
        .unwrap();
        let mu = o
            .multipliers
            .iter()
            .map(|m| m.re.hypot(m.im))
            .fold(0.0, f64::max);
        let expected = mu.ln() / o.period;
        let options = BifurcationOptions {
            points: 400,
            ..BifurcationOptions::default()
        };
        let d = bifurcation_diagram(&model, 0.0, frequency, &[amplitude], &options).unwrap();
        let s = d[0].as_ref().unwrap();
        assert_eq!(s.period, Some(1), "{amplitude} V, {frequency} Hz");
        // The tangent vector's growth averages to ln|mu| per period up to a bounded
        // transient of the rotation, O(1/N).
        assert!(
            (s.lyapunov / expected - 1.0).abs() < 0.02,
            "{} vs {expected} 1/s",
            s.lyapunov
        );
        // The section sits on the shooting fixed point.
        assert!(
            (s.section[0][0] - o.start[0]).abs() < 1e-8,
            "{:?} vs {:?}",
            s.section[0],
            o.start
        );
    }
}

/// At 22.5 Hz the paper's design (ζ = 0.181 N s/m) strokes to within a few micrometres of the
/// upper frame at its envelope limit, where shooting one step further stops converging: the
/// limit is the frame, not a fold, whichever explicit method integrates the orbits, and the
/// two methods put it at the same Φac.
#[test]
fn an_envelope_that_ends_grazing_a_frame_names_the_frame() {
    use dea_analysis::envelope::{EnvelopeOptions, Limit, envelope};
    use dea_dynamics::Method;
    let mut limits = Vec::new();
    for method in [Method::Dop853, Method::Tsit45] {
        let mut options = EnvelopeOptions::default();
        options.shooting.solver.method = method;
        let p = envelope(&Model::paper(), 0.0, &[22.5], &options).unwrap()[0]
            .clone()
            .unwrap();
        assert_eq!(p.limit, Limit::UpperFrame, "{method:?}: {p:?}");
        assert!(p.margins.upper_frame.value < 1e-3 * 0.028, "{p:?}");
        limits.push(p.amplitude_limit);
    }
    let tol = EnvelopeOptions::default().tolerance * 12.51e3;
    assert!((limits[0] - limits[1]).abs() <= tol, "{limits:?}");
}

#[test]
fn above_the_2f_resonance_the_envelope_passes_the_static_failure_voltage() {
    // At 30 Hz with ζ = 0.05 N s/m the orbit stays inside every limit past the static
    // breakdown at 12.51 kV: an independent continuation in Φac (the defects issue) finds it
    // crossing breakdown on the orbit at 12.93 kV.
    use dea_analysis::envelope::{EnvelopeOptions, Limit, envelope};
    let model = Model::paper()
        .with_damping(Damping::Constant(0.05))
        .unwrap();
    let e = envelope(&model, 0.0, &[30.0], &EnvelopeOptions::default()).unwrap();
    let p = e[0].as_ref().unwrap();
    assert_eq!(p.limit, Limit::ElectricalBreakdown, "{p:?}");
    assert!((p.amplitude_limit / 12.93e3 - 1.0).abs() < 5e-3, "{p:?}");
    assert!(p.amplitude_limit > 12.51e3, "{p:?}");
}
