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
use dea_dynamics::{Damping, Model, Sampling, SimulationOptions, simulate};

fn model(zeta: f64) -> Model {
    Model::paper()
        .with_damping(Damping::Constant(zeta))
        .unwrap()
}

/// ζ = 0.02 and Φac = 3 kV: the resonance folds (softening) between about 23.42 and 23.45 Hz.
fn folded() -> (Model, SineDrive, TracedResponse) {
    let (m, drive) = (model(0.02), SineDrive::new(0.0, 3e3).unwrap());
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
        &SineDrive::new(0.0, 6e3).unwrap(),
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
