//! The Pareto front against a known answer: with the support length alone varied (the frame
//! at 50 mm), the stroke at 3 kV grows with L0 and the first failure voltage falls with it, so
//! the whole box is the front, and the front's point at a floor V is the design whose first
//! failure is exactly V. That design is found here by bisection on L0, through the library's
//! own failure analysis, never through the optimiser. Refusals name their key.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_scene::optimise::{Objective, Vary};
use dea_scene::pareto::{Floors, pareto_front};
use dea_scene::{Scene, SceneError};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn scene() -> Scene {
    let mut s = Scene::from_toml(PAPER).unwrap();
    s.set("actuator.frame_radius", 0.05).unwrap();
    s
}

/// (stroke at 3 kV, first failure voltage) at support length `l`.
fn design(l: f64) -> (f64, f64) {
    let mut s = scene();
    s.set("actuator.support_length", l).unwrap();
    let a = s.actuator().unwrap();
    let fail = failure(&a, &FailureOptions::default()).unwrap().voltage;
    let e = equilibrium(&a, 3e3, &EquilibriumOptions::default()).unwrap();
    (e.position - a.reference_position(), fail)
}

fn support() -> Vec<Vary> {
    vec![Vary {
        key: "actuator.support_length".into(),
        low: 0.02,
        high: 0.04,
    }]
}

#[test]
fn a_one_key_front_is_the_box_traced_by_its_failure_voltage() {
    let (lo, hi) = (0.02, 0.04);
    let (s_lo, v_lo) = design(lo);
    let (s_hi, v_hi) = design(hi);
    assert!(
        s_hi > s_lo && v_hi < v_lo,
        "the trade-off this test rests on"
    );
    let points = pareto_front(
        &scene(),
        &support(),
        Objective::StaticStroke { voltage: 3e3 },
        &Floors::Spread(6),
        4,
    )
    .unwrap();
    assert_eq!(points.len(), 6);
    // The ends: the longest support (largest stroke) and the shortest (largest failure voltage).
    let first = points[0].optimum.as_ref().unwrap();
    let last = points[5].optimum.as_ref().unwrap();
    assert!((first.parameters[0].1 - hi).abs() < 1e-6, "{first:?}");
    assert!((last.parameters[0].1 - lo).abs() < 1e-6, "{last:?}");
    assert!((first.critical_voltage - v_hi).abs() < 1e-6 * v_hi);
    assert!((last.critical_voltage - v_lo).abs() < 1e-6 * v_lo);
    for (i, p) in points.iter().enumerate() {
        let o = p.optimum.as_ref().unwrap();
        assert!(!p.dominated, "point {i}");
        assert!(o.critical_voltage >= p.floor * (1.0 - 1e-8), "point {i}");
        // The design whose first failure is the floor, by bisection on L0.
        let (mut a, mut b) = (lo, hi);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if design(m).1 >= p.floor { a = m } else { b = m }
        }
        let l = 0.5 * (a + b);
        let (stroke, _) = design(l);
        let found = o.parameters[0].1;
        assert!(
            (found - l).abs() < 2e-6 * (hi - lo) / 0.02,
            "point {i}: L0 {found} against {l}"
        );
        assert!(
            (o.objective - stroke).abs() < 1e-5 * stroke,
            "point {i}: {} against {stroke}",
            o.objective
        );
        if i > 0 {
            let before = points[i - 1].optimum.as_ref().unwrap();
            assert!(o.critical_voltage > before.critical_voltage && o.objective < before.objective);
        }
    }
}

#[test]
fn given_floors_are_met_and_one_above_the_box_is_infeasible() {
    let (_, v_lo) = design(0.02);
    let points = pareto_front(
        &scene(),
        &support(),
        Objective::StaticStroke { voltage: 3e3 },
        &Floors::Given(vec![13_000.0, 1.01 * v_lo]),
        4,
    )
    .unwrap();
    let o = points[0].optimum.as_ref().unwrap();
    assert!(o.critical_voltage >= 13_000.0 * (1.0 - 1e-8) && o.margin_active);
    assert!(points[1].optimum.is_err());
}

#[test]
fn refusals_name_the_key() {
    let key = |r: Result<_, dea_scene::optimise::OptimiseError>| match r {
        Err(dea_scene::optimise::OptimiseError::Input(
            SceneError::Invalid { key, .. } | SceneError::Missing { key, .. },
        )) => key,
        other => panic!("{other:?}"),
    };
    let s = scene();
    let stroke = Objective::StaticStroke { voltage: 3e3 };
    assert_eq!(
        key(pareto_front(
            &s,
            &support(),
            Objective::CriticalVoltage,
            &Floors::Spread(5),
            2
        )),
        "objective"
    );
    assert_eq!(
        key(pareto_front(
            &s,
            &support(),
            Objective::NaturalFrequency {
                target: 40.0,
                bias: 0.0
            },
            &Floors::Spread(5),
            2
        )),
        "objective"
    );
    assert_eq!(
        key(pareto_front(&s, &support(), stroke, &Floors::Spread(1), 2)),
        "points"
    );
    assert_eq!(
        key(pareto_front(
            &s,
            &support(),
            stroke,
            &Floors::Given(vec![]),
            2
        )),
        "floors"
    );
    assert_eq!(
        key(pareto_front(
            &s,
            &support(),
            stroke,
            &Floors::Given(vec![f64::NAN]),
            2
        )),
        "floors"
    );
    let mut bad = support();
    bad[0].high = 0.01;
    assert_eq!(
        key(pareto_front(&s, &bad, stroke, &Floors::Spread(5), 2)),
        "vary.actuator.support_length"
    );
}
