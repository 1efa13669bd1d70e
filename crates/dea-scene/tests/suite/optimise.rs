//! Design optimisation against brute force: on a two-parameter problem whose margin constraint
//! is active, the optimum equals a fine grid search refined along the constraint, and the
//! returned design meets the constraint; a tuning problem hits its target; bad boxes and an
//! infeasible margin are refused naming them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::linear::natural_frequency;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_scene::Scene;
use dea_scene::optimise::{Objective, OptimiseError, Vary, optimise};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn paper() -> Scene {
    Scene::from_toml(PAPER).unwrap()
}

/// (stroke at 3 kV, first failure voltage) of the paper's design with frame radius `b` and
/// support length `l`.
fn design(b: f64, l: f64) -> (f64, f64) {
    let mut s = paper();
    s.set("actuator.frame_radius", b).unwrap();
    s.set("actuator.support_length", l).unwrap();
    let a = s.actuator().unwrap();
    let fail = failure(&a, &FailureOptions::default()).unwrap().voltage;
    let e = equilibrium(&a, 3e3, &EquilibriumOptions::default()).unwrap();
    (e.position - a.reference_position(), fail)
}

fn boxes() -> Vec<Vary> {
    vec![
        Vary {
            key: "actuator.frame_radius".into(),
            low: 0.02,
            high: 0.05,
        },
        Vary {
            key: "actuator.support_length".into(),
            low: 0.02,
            high: 0.04,
        },
    ]
}

#[test]
fn an_active_margin_optimum_equals_brute_force() {
    // Stroke at 3 kV with the first failure at least 4.5 × 3 kV = 13.5 kV.
    let need = 13.5e3;
    let o = optimise(
        &paper(),
        &boxes(),
        Objective::StaticStroke { voltage: 3e3 },
        4.5,
        8,
    )
    .unwrap();
    assert!(o.margin_active, "{o:?}");
    assert!(o.critical_voltage >= need * (1.0 - 1e-9), "{o:?}");
    // Brute force: a 61 × 61 grid of the box, the best feasible cell.
    let n = 61;
    let mut best = (0.0_f64, 0.0, 0.0);
    for i in 0..n {
        for j in 0..n {
            let b = 0.02 + 0.03 * f64::from(i) / f64::from(n - 1);
            let l = 0.02 + 0.02 * f64::from(j) / f64::from(n - 1);
            let (stroke, fail) = design(b, l);
            if fail >= need && stroke > best.0 {
                best = (stroke, b, l);
            }
        }
    }
    // The grid's best lies on the frame-radius bound: refine along the constraint there, the
    // support length where the first failure is exactly 13.5 kV.
    assert!((best.1 - 0.05).abs() < 1e-12, "{best:?}");
    let (mut lo, mut hi) = (0.02, 0.04);
    // The first failure falls as the support grows (and the stroke rises).
    assert!(design(0.05, lo).1 > need && design(0.05, hi).1 < need);
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if design(0.05, mid).1 >= need {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let l = lo;
    let refined = design(0.05, l).0;
    assert!(
        o.objective >= best.0 * (1.0 - 1e-9),
        "{} against the grid's {}",
        o.objective,
        best.0
    );
    assert!(
        ((o.objective - refined) / refined).abs() < 1e-5,
        "{} against {refined}",
        o.objective
    );
    assert!(
        (o.parameters[1].1 - l).abs() < 1e-5 * l,
        "{:?} against {l}",
        o.parameters
    );
}

#[test]
fn the_largest_critical_voltage_beats_every_cell_of_a_grid() {
    let o = optimise(&paper(), &boxes(), Objective::CriticalVoltage, 1.0, 8).unwrap();
    assert!(!o.margin_active, "no operating voltage, no margin: {o:?}");
    assert!((o.objective - o.critical_voltage).abs() <= 1e-12 * o.critical_voltage);
    let n = 31;
    let mut best = 0.0_f64;
    for i in 0..n {
        for j in 0..n {
            let b = 0.02 + 0.03 * f64::from(i) / f64::from(n - 1);
            let l = 0.02 + 0.02 * f64::from(j) / f64::from(n - 1);
            best = best.max(design(b, l).1);
        }
    }
    assert!(o.objective >= best * (1.0 - 1e-9), "{o:?} against {best}");
    // And it is the design the optimiser names.
    let (_, at) = design(o.parameters[0].1, o.parameters[1].1);
    assert!((at - o.objective).abs() < 1e-9 * at);
}

#[test]
fn a_design_is_tuned_to_a_natural_frequency() {
    let vary = [Vary {
        key: "actuator.support_length".into(),
        low: 0.02,
        high: 0.04,
    }];
    let o = optimise(
        &paper(),
        &vary,
        Objective::NaturalFrequency {
            target: 47.0,
            bias: 0.0,
        },
        1.0,
        4,
    )
    .unwrap();
    let mut s = paper();
    s.set("actuator.support_length", o.parameters[0].1).unwrap();
    let f = natural_frequency(&s.model().unwrap().oscillator(), 0.0)
        .unwrap()
        .frequency;
    // f_n runs from 46.6 Hz at L0 = 20 mm to 47.6 Hz at 40 mm.
    assert!((f - 47.0).abs() < 1e-3, "{f} Hz at {:?}", o.parameters);
    assert!((o.objective - (f - 47.0).abs()).abs() < 1e-9);
}

#[test]
fn bad_boxes_and_infeasible_margins_are_refused_naming_them() {
    let stroke = Objective::StaticStroke { voltage: 3e3 };
    let bad =
        |vary: Vec<Vary>, margin: f64| optimise(&paper(), &vary, stroke, margin, 2).unwrap_err();
    let one = |key: &str, low: f64, high: f64| Vary {
        key: key.into(),
        low,
        high,
    };
    for (e, needle) in [
        (bad(vec![], 1.0), "at least one"),
        (
            bad(vec![one("actuator.frame_radius", 0.05, 0.02)], 1.0),
            "LO < HI",
        ),
        (
            bad(vec![one("actuator.frame_radius", 0.03, 0.03)], 1.0),
            "vary.actuator.frame_radius",
        ),
        (
            bad(vec![one("actuator.nothing", 0.0, 1.0)], 1.0),
            "actuator.nothing",
        ),
        (bad(vec![one("drive.bias", 0.0, 1.0)], 1.0), "drive.bias"),
        (bad(boxes(), 0.5), "margin"),
    ] {
        assert!(matches!(e, OptimiseError::Input(_)), "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
    // No design of the box fails above 100 × 3 kV.
    let e = bad(boxes(), 100.0);
    assert!(matches!(e, OptimiseError::Infeasible(_)), "{e}");
    assert!(e.to_string().contains("margin"), "{e}");
}
