//! Traced responses of the actuator: the folded curve against brute force (settled transients
//! on each stable branch), Hill's multipliers against the monodromy matrix's, and a branch
//! that ends where the block reaches a frame.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_analysis::continuation::SpecialKind;
use dea_analysis::forcing::SineDrive;
use dea_analysis::reasons::FailureKind;
use dea_analysis::response::SteadyMethod;
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::traced::{TraceEnd, TraceOptions, TracedResponse, traced_response};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Damping, Model, Sampling, SimulationOptions, simulate};

fn model(zeta: f64) -> Model {
    Model::paper()
        .with_damping(Damping::Constant(zeta))
        .unwrap()
}

/// ζ = 0.02 and Φac = 3 kV: the resonance folds (softening) between about 23.42 and 23.45 Hz.
fn folded() -> (Model, SineDrive, TracedResponse) {
    let (m, drive) = (
        model(0.02),
        SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 3e3,
        })
        .unwrap(),
    );
    let r = traced_response(&m, &drive, (20.0, 27.0), &TraceOptions::default()).unwrap();
    (m, drive, r)
}

#[test]
fn the_folded_curve_is_what_settled_transients_find_on_each_stable_branch() {
    let (m, drive, r) = folded();
    let b = &r.branch;
    assert_eq!(b.end, TraceEnd::Bound { parameter: 27.0 });
    let folds: Vec<_> = b
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", b.special);
    let index = |s: &dea_analysis::traced::TracedSpecial| {
        b.points
            .iter()
            .position(|(p, _)| (p.parameter - s.parameter).abs() < 1e-3 && !p.forward)
    };
    let (lo, hi) = (folds[1].parameter, folds[0].parameter);
    assert!(lo < hi && hi - lo < 0.1, "{lo} {hi}");
    assert!(index(folds[0]).is_some());
    // One branch point on each part of the S inside the fold interval, nearest its middle.
    let mid = 0.5 * (lo + hi);
    let parts = [
        b.points
            .iter()
            .take_while(|(p, _)| p.forward)
            .collect::<Vec<_>>(),
        b.points
            .iter()
            .skip_while(|(p, _)| p.forward)
            .take_while(|(p, _)| !p.forward)
            .collect(),
        b.points
            .iter()
            .skip_while(|(p, _)| p.forward)
            .skip_while(|(p, _)| !p.forward)
            .collect(),
    ];
    let nearest: Vec<_> = parts
        .iter()
        .map(|part| {
            part.iter()
                .min_by(|x, y| {
                    (x.0.parameter - mid)
                        .abs()
                        .total_cmp(&(y.0.parameter - mid).abs())
                })
                .unwrap()
                .0
        })
        .collect();
    for p in &nearest {
        assert!(p.parameter > lo && p.parameter < hi, "{p:?}");
    }
    let (lower, middle, upper) = (nearest[0], nearest[1], nearest[2]);
    assert!(lower.orbit.stable && !middle.orbit.stable && upper.orbit.stable);
    assert!(
        lower.orbit.amplitude < middle.orbit.amplitude
            && middle.orbit.amplitude < upper.orbit.amplitude
    );
    // Brute force: a transient from 1 % off the orbit (in D), integrated over about twenty
    // damping times 2M/ζ (1000 periods), settles on the same branch, and shooting from where
    // it ended finds the traced orbit.
    let shooting = ShootingOptions::default();
    let settled_orbit = |p: dea_analysis::traced::TracedPoint, off: f64| {
        let forcing = drive.at(p.parameter).unwrap();
        let start = p.start;
        let kick = [start[0] + off * p.orbit.amplitude, start[1]];
        let run = simulate(
            &m,
            &forcing.to_drive(),
            &Sampling::Times(vec![0.0, 1000.0 * forcing.period()]),
            &SimulationOptions {
                initial: Some(kick),
                ..SimulationOptions::default()
            },
        )
        .unwrap();
        assert!(run.event.is_none());
        let end = [run.position[1], run.velocity[1]];
        periodic_orbit(&m, &forcing, Some(end), &shooting).unwrap()
    };
    for p in [lower, upper] {
        let o = settled_orbit(p, -0.01);
        assert!(o.stable);
        assert!(
            (o.amplitude / p.orbit.amplitude - 1.0).abs() < 1e-7,
            "{} Hz: settled and shot {} against traced {}",
            p.parameter,
            o.amplitude,
            p.orbit.amplitude
        );
    }
    // From the unstable orbit, kicked, the transient leaves for one of the stable branches.
    let o = settled_orbit(middle, 0.02);
    assert!(o.stable);
    assert!((o.amplitude / middle.orbit.amplitude - 1.0).abs() > 0.1);
    // The stable branches lie below the first fold's amplitude and above the second's.
    let outside = o.amplitude < folds[0].amplitude || o.amplitude > folds[1].amplitude;
    assert!(
        outside,
        "{} not on a stable branch ({folds:?})",
        o.amplitude
    );
}

#[test]
fn hill_multipliers_agree_with_the_monodromy_matrix_along_the_branch() {
    let (m, drive, r) = folded();
    let shooting = ShootingOptions::default();
    let mut checked = 0;
    for (p, _) in r.branch.points.iter().step_by(5) {
        let start = p.start;
        let o =
            periodic_orbit(&m, &drive.at(p.parameter).unwrap(), Some(start), &shooting).unwrap();
        for (h, f) in p.orbit.multipliers.iter().zip(&o.multipliers) {
            let gap = (h.re - f.re).hypot(h.im - f.im);
            assert!(
                gap < 1e-6,
                "{} Hz: Hill {h:?} against Floquet {f:?}",
                p.parameter
            );
        }
        assert_eq!(p.orbit.stable, o.stable);
        checked += 1;
    }
    assert!(checked > 10);
}

#[test]
fn shooting_and_harmonic_balance_trace_the_same_fold() {
    let (m, drive, r) = folded();
    let options = TraceOptions {
        method: SteadyMethod::Shooting,
        ..TraceOptions::default()
    };
    let s = traced_response(&m, &drive, (20.0, 27.0), &options).unwrap();
    assert_eq!(s.branch.special.len(), r.branch.special.len());
    for (a, b) in s.branch.special.iter().zip(&r.branch.special) {
        assert_eq!(a.kind, b.kind);
        assert!(
            (a.parameter / b.parameter - 1.0).abs() < 1e-7,
            "{a:?} against {b:?}"
        );
        assert!(
            (a.amplitude / b.amplitude - 1.0).abs() < 1e-5,
            "{a:?} against {b:?}"
        );
    }
    let (ra, rb) = (s.resonance.unwrap(), r.resonance.unwrap());
    assert!(
        (ra.frequency / rb.frequency - 1.0).abs() < 1e-6
            && (ra.amplitude / rb.amplitude - 1.0).abs() < 1e-6
    );
}

#[test]
fn a_branch_that_reaches_the_frame_ends_there_with_the_frame_named() {
    // Issue 12's case: 6 kV with ζ = 0.05; the block reaches the upper frame near 23.1 Hz.
    let r = traced_response(
        &model(0.05),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 6e3,
        })
        .unwrap(),
        (15.0, 35.0),
        &TraceOptions::default(),
    )
    .unwrap();
    let TraceEnd::Stopped { parameter, failure } = &r.branch.end else {
        panic!("{:?}", r.branch.end);
    };
    assert_eq!(failure.kind, FailureKind::UpperFrame);
    assert!(*parameter > 22.0 && *parameter < 24.0);
    let (last, _) = r.branch.points.last().unwrap();
    assert!(last.orbit.max < 0.028 && last.orbit.max > 0.027, "{last:?}");
    assert!(!r.resonance.unwrap().bracketed);
}

#[test]
#[allow(clippy::float_cmp)] // the orbits of a grid frequency carry it exactly
fn a_grid_response_through_a_fold_reports_the_branch_peak_and_every_orbit() {
    use dea_analysis::response::ResponseOptions;
    use dea_analysis::traced::response_through_folds;
    use dea_numerics::roots::golden_section_max;
    // The defects issue's curve: ζ = 0.02 N s/m, 3 kV; the grid 23.0 … 23.8 Hz steps from the
    // lower branch (5.03 mm at 23.44 Hz) to the upper (11.50 mm at 23.46 Hz).
    let model = Model::paper()
        .with_damping(Damping::Constant(0.02))
        .unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 3000.0,
    })
    .unwrap();
    let grid: Vec<f64> = (0..41).map(|i| 23.0 + 0.02 * f64::from(i)).collect();
    let r = response_through_folds(
        &model,
        &drive,
        &grid,
        &ResponseOptions::default(),
        &mut |_, _| {},
    )
    .unwrap();
    let shooting = ShootingOptions::default();
    let shoot = |f: f64, guess: Option<[f64; 2]>| {
        periodic_orbit(&model, &drive.at(f).unwrap(), guess, &shooting)
    };
    // Brute force at 23.44 Hz: shooting from a grid of starts finds the stable orbits there.
    let f = grid[22];
    let d0 = model.actuator().reference_position();
    let mut found: Vec<f64> = Vec::new();
    for i in 0..12 {
        for v in [-0.6, -0.3, 0.0, 0.3, 0.6] {
            let start = [d0 - 0.004 + 0.0015 * f64::from(i), v];
            if let Ok(o) = shoot(f, Some(start))
                && o.stable
                && !found.iter().any(|a| (a / o.amplitude - 1.0).abs() < 1e-6)
            {
                found.push(o.amplitude);
            }
        }
    }
    found.sort_by(f64::total_cmp);
    let at: Vec<_> = r.points.iter().filter(|p| p.frequency == f).collect();
    let stable: Vec<f64> = at
        .iter()
        .filter(|p| p.stable)
        .map(|p| p.amplitude)
        .collect();
    assert_eq!(stable.len(), found.len(), "{stable:?} against {found:?}");
    for (a, b) in stable.iter().zip(&found) {
        assert!((a / b - 1.0).abs() < 1e-6, "{a} against {b}");
    }
    assert_eq!(at.len(), 3, "lower, middle (unstable) and upper: {at:?}");
    assert!(!at[1].stable);
    // The peak of the upper branch by shooting, continued from its orbit at 23.44 Hz down to
    // the fold at 23.423 Hz, by golden-section search: the response's resonance.
    let upper = shoot(f, Some([d0 - 0.004 + 0.0015 * 11.0, 0.0])).unwrap();
    assert!((upper.amplitude / found[found.len() - 1] - 1.0).abs() < 1e-6);
    let last = std::cell::Cell::new(upper.start);
    let amplitude = |g: f64| -> Result<f64, dea_analysis::AnalysisError> {
        let o = shoot(g, Some(last.get()))?;
        last.set(o.start);
        Ok(o.amplitude)
    };
    let (fp, ap) = golden_section_max(amplitude, (23.426, 23.44), 1e-9).unwrap();
    let peak = r.resonance;
    assert!(peak.bracketed);
    assert!(
        (peak.frequency - fp).abs() < 1e-4,
        "{peak:?} against {fp} Hz"
    );
    assert!(
        (peak.amplitude / ap - 1.0).abs() < 1e-6,
        "{peak:?} against {ap} m"
    );
}
