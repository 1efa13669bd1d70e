//! The failure walk's report of every mode, on paths built with known crossings, and on the
//! membrane actuator, where the crossings are checked against the film's own local margins.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_analysis::AnalysisError;
use dea_analysis::failure::{
    ActuatorPath, FailureMode, FailureOptions, MembranePath, PathPoint, StaticPath, failure_report,
    first_failure,
};
use dea_dynamics::Actuator;
use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};

/// Φ = 1 kV a millimetre of D; breakdown at 2.5 kV, loss of tension at 4 kV; the path cannot
/// be evaluated past `end` (m).
struct Line {
    end: f64,
}

impl StaticPath for Line {
    fn span(&self) -> (f64, f64) {
        (0.0, 0.01)
    }
    fn point(&self, d: f64) -> Result<PathPoint, AnalysisError> {
        if d > self.end {
            return Err(AnalysisError::InvalidParameter(
                dea_numerics::ParameterError::new("position", d, "on the path"),
            ));
        }
        Ok(PathPoint {
            voltage: 1e6 * d,
            loss_of_tension: 4e3,
            breakdown: 2.5e3,
            stiffness: 1.0,
            places: None,
        })
    }
}

#[test]
fn the_report_gives_each_modes_own_first_crossing() {
    let o = FailureOptions::default();
    let r = failure_report(&Line { end: 1.0 }, &o).unwrap();
    assert_eq!(r.first.mode, FailureMode::ElectricalBreakdown);
    assert!((r.first.position - 2.5e-3).abs() < 1e-11, "{r:?}");
    assert_eq!(r.breakdown, Some(r.first));
    let lt = r.loss_of_tension.unwrap();
    assert_eq!(lt.mode, FailureMode::LossOfTension);
    assert!((lt.position - 4e-3).abs() < 1e-11, "{lt:?}");
    assert_eq!(lt.voltage, 4e3);
    assert!(r.pull_in.is_none());
    // The first failure is the walk that stops there.
    assert_eq!(first_failure(&Line { end: 1.0 }, &o).unwrap(), r.first);
    // A path that cannot be followed past 3 mm: the mode beyond is not met, not an error.
    let r = failure_report(&Line { end: 3e-3 }, &o).unwrap();
    assert!((r.first.position - 2.5e-3).abs() < 1e-11);
    assert!(r.loss_of_tension.is_none(), "{r:?}");
    // Before any failure, such a path is an error.
    assert!(failure_report(&Line { end: 1e-3 }, &o).is_err());
}

/// The cone's report: its first failure is `failure`'s, and each mode's crossing is where
/// the holding voltage meets that critical voltage.
#[test]
fn the_cones_report_meets_each_critical_voltage() {
    let a = Actuator::paper();
    let o = FailureOptions::default();
    let r = failure_report(&ActuatorPath(&a), &o).unwrap();
    assert_eq!(r.first, dea_analysis::failure::failure(&a, &o).unwrap());
    for f in [r.loss_of_tension.unwrap(), r.breakdown.unwrap()] {
        let s = a.split(f.position).unwrap();
        let phi = s.holding_voltage().unwrap();
        assert!((phi / f.voltage - 1.0).abs() < 1e-8, "{f:?}: Φ = {phi}");
        assert!(f.location.is_none());
    }
}

/// The membrane's first failure lies where the active film's local margins cross: just before
/// it on the path the film holds everywhere, just after it the mode reported has crossed, at
/// the place reported.
#[test]
fn the_membranes_failure_is_where_its_local_margins_cross() {
    let paper = Actuator::paper();
    let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
    let options = MembraneOptions::default();
    let path = MembranePath::new(&a, options).unwrap();
    let r = failure_report(&path, &FailureOptions::default()).unwrap();
    let margins = |d: f64| {
        let b = path.holding(d).unwrap();
        assert!(b.restoring_force.abs() < 1e-8 * b.active.force, "{b:?}");
        (
            b,
            a.active()
                .local_margins(&b.active, 65, options.tolerance)
                .unwrap(),
        )
    };
    for f in [r.breakdown.unwrap(), r.loss_of_tension.unwrap()] {
        let place = f.location.unwrap();
        let span = f.position - path.reference_position();
        let (_, below) = margins(f.position - 1e-6 * span);
        let (b, above) = margins(f.position + 1e-6 * span);
        match f.mode {
            FailureMode::ElectricalBreakdown => {
                assert!(below.breakdown_ratio < 1.0, "{below:?}");
                assert!(above.breakdown_ratio > 1.0, "{above:?}");
                assert!(
                    (above.breakdown_at.reference_radius - place.reference_radius).abs() < 1e-4
                );
            }
            FailureMode::LossOfTension => {
                assert!(below.least_stress > 0.0, "{below:?}");
                assert!(above.least_stress < 0.0, "{above:?}");
                assert!(
                    (above.least_stress_at.reference_radius - place.reference_radius).abs() < 1e-4
                );
            }
            other => panic!("{other:?}"),
        }
        assert!((b.voltage / f.voltage - 1.0).abs() < 1e-5, "{b:?} {f:?}");
    }
    // Breakdown first, as for the cone, but below the cone's voltage.
    assert_eq!(r.first, r.breakdown.unwrap());
    let cone = dea_analysis::failure::failure(&paper, &FailureOptions::default()).unwrap();
    assert!(r.first.voltage < cone.voltage);
}
