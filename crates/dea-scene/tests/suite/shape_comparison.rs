//! The `shape-comparison` study: each shape's answers are the library's own calls for that
//! shape, the differences are the membrane's from the cone in percent, and its keys are
//! refused by name.

#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp, missing_docs)]

use std::f64::consts::TAU;

use dea_analysis::failure::{ActuatorPath, FailureOptions, MembranePath, failure_report};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::Actuator;
use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::Material;
use dea_scene::Scene;
use dea_scene::engine::{Outcome, prepare};

use super::engine::DESIGN;

fn run(study: &str) -> (dea_scene::study::ShapeComparisonOutcome, serde_json::Value) {
    let s = Scene::from_toml(&format!(
        "{DESIGN}\n[[study]]\nname = \"s\"\nkind = \"shape-comparison\"\n{study}"
    ))
    .unwrap();
    let r = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let summary = r.summary();
    let Outcome::ShapeComparison(o) = r.outcome else {
        panic!("kind")
    };
    (o, summary)
}

#[test]
fn each_shape_is_its_library_call() {
    let (o, summary) = run("voltage = 4000.0\nfrequencies = \"22:32:11\"");
    assert_eq!(o.points.len(), 1);
    let c = o.points[0].1.cone.as_ref().unwrap();
    let m = o.points[0].1.membrane.as_ref().unwrap();
    let a = Actuator::paper();
    let d0 = a.reference_position();
    assert_eq!(c.rest_position, d0);
    let at = equilibrium(&a, 4000.0, &EquilibriumOptions::default()).unwrap();
    assert_eq!(c.stroke, at.position - d0);
    assert_eq!(
        c.natural_frequency,
        (a.stiffness(d0, 0.0).unwrap() / 0.01516).sqrt() / TAU
    );
    let r = failure_report(&ActuatorPath(&a), &FailureOptions::default()).unwrap();
    assert_eq!(c.breakdown, r.breakdown.map(|f| f.voltage));
    let ma = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let options = MembraneOptions::default();
    let rest = ma.equilibrium(0.0, &options).unwrap();
    assert_eq!(m.rest_position, rest.position);
    assert_eq!(m.stiffness, rest.stiffness);
    assert_eq!(
        m.stroke,
        ma.equilibrium(4000.0, &options).unwrap().position - rest.position
    );
    let r = failure_report(
        &MembranePath::new(&ma, options).unwrap(),
        &FailureOptions::default(),
    )
    .unwrap();
    assert_eq!(m.loss_of_tension, r.loss_of_tension.map(|f| f.voltage));
    // The resonances at the scene's 2 kV drive: the cone's near 23.6 Hz, the membrane's near
    // 29.6 Hz (the grid's peaks, refined).
    let (fc, fm) = (c.resonance.unwrap().0, m.resonance.unwrap().0);
    assert!(
        (23.0..24.5).contains(&fc) && (29.0..30.5).contains(&fm),
        "{fc} {fm}"
    );
    // The summary's percentages are the membrane's difference from the cone.
    let p = &summary["points"][0]["natural_frequency"];
    let expected = 100.0 * (m.natural_frequency - c.natural_frequency) / c.natural_frequency;
    assert_eq!(p["difference_percent"], expected);
    assert!(expected > 20.0);
}

#[test]
fn along_a_key_each_value_is_its_design() {
    let (o, _) =
        run("voltage = 3000.0\nparameter = \"actuator.frame_radius\"\nvalues = [0.03, 0.04]");
    assert_eq!(o.key.as_deref(), Some("actuator.frame_radius"));
    for (v, c) in &o.points {
        let mut p: GeometryParameters = Geometry::paper().into();
        p.frame_radius = v.unwrap();
        let a = Actuator::new(Geometry::new(p).unwrap(), Material::oppo_band_8003()).unwrap();
        let cone = c.cone.as_ref().unwrap();
        assert_eq!(cone.rest_position, a.reference_position());
        assert!(cone.resonance.is_none());
        // The wider the annulus, the stiffer the membrane against the cone.
        assert!(c.membrane.as_ref().unwrap().stiffness > cone.stiffness);
    }
    let ratio = |i: usize| {
        let c = &o.points[i].1;
        c.membrane.as_ref().unwrap().stiffness / c.cone.as_ref().unwrap().stiffness
    };
    assert!(ratio(1) > ratio(0));
}

/// A stroke at 0 V is zero in both shapes: it has no relative difference, and says so
/// (empty, null), not NaN.
#[test]
fn a_zero_stroke_has_no_percentage() {
    let (o, summary) = run("voltage = 0.0");
    let c = &o.points[0].1;
    assert_eq!(c.cone.as_ref().unwrap().stroke, 0.0);
    assert!(summary["points"][0]["stroke"]["difference_percent"].is_null());
    assert!(summary["points"][0]["stiffness"]["difference_percent"].is_f64());
}

#[test]
fn bad_keys_are_refused_by_name() {
    let refused = |design: &str, study: &str, key: &str| {
        let text =
            format!("{design}\n[[study]]\nname = \"s\"\nkind = \"shape-comparison\"\n{study}");
        let e = match Scene::from_toml(&text) {
            Err(e) => e.to_string(),
            Ok(s) => prepare(&s, &s.studies[0]).unwrap_err().to_string(),
        };
        assert!(e.contains(key), "{study}: {e}");
    };
    refused(
        DESIGN,
        "voltage = 1000.0\nparameter = \"actuator.frame_radius\"",
        "values",
    );
    refused(DESIGN, "voltage = 1000.0\nvalues = [0.03]", "parameter");
    refused(DESIGN, "parameter = \"actuator.frame_radius\"", "voltage");
    refused(
        &DESIGN.replace("mass = 0.01516\n", ""),
        "voltage = 1000.0",
        "actuator.mass",
    );
    refused(
        &DESIGN.replace("[damping]\ncoefficient = 0.181\n", ""),
        "voltage = 1000.0\nfrequencies = \"20:30:3\"",
        "damping",
    );
}

/// The meridians: the membrane's films end on the block's rim and the frames, with the hoop
/// stretch at the pre-stretch at both rims; the cone's are straight lines through its own rim
/// height; at rest the active film sags below its chord by over a millimetre.
#[test]
fn the_meridians_end_on_the_rims_and_the_cone_is_straight() {
    let (o, summary) = run("voltage = 4000.0\nmeridians = [0.0, 6000.0]");
    assert_eq!(o.meridians.len(), 2);
    let (a, b, l0) = (0.015, 0.035, 0.028);
    for (v, m) in &o.meridians {
        let m = m.as_ref().unwrap();
        assert_eq!(m.voltage, *v);
        let (rim, frame) = (m.active.first().unwrap(), m.active.last().unwrap());
        assert!((rim.radius - a).abs() < 1e-9 && (rim.height - m.membrane_position).abs() < 1e-9);
        assert!((frame.radius - b).abs() < 1e-9 && frame.height.abs() < 1e-9);
        let (rim, frame) = (m.passive.first().unwrap(), m.passive.last().unwrap());
        assert!((rim.height - m.membrane_position).abs() < 1e-9);
        assert!((frame.height - l0).abs() < 1e-9);
        for p in [m.active[0], *m.active.last().unwrap()] {
            assert!((p.stretch_2 - 1.5).abs() < 1e-9, "{}", p.stretch_2);
        }
    }
    let rest = o.meridians[0].1.as_ref().unwrap();
    assert!(rest.sag() > 1e-3 && rest.sag() < 2e-3, "{}", rest.sag());
    assert_eq!(summary["meridians"][0]["active_sag"], rest.sag());
    // The table's cone heights lie on the straight line from (A, D) to (B, 0).
    let s = Scene::from_toml(&format!(
        "{DESIGN}\n[[study]]\nname = \"s\"\nkind = \"shape-comparison\"\nvoltage = 1000.0\nmeridians = [3000.0]"
    ))
    .unwrap();
    let r = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let tables = r.tables();
    let t = tables.iter().find(|t| t.name == "s_meridians").unwrap();
    let Outcome::ShapeComparison(o) = r.outcome else {
        panic!("kind")
    };
    let d = o.meridians[0].1.as_ref().unwrap().cone_position;
    for row in t.rows.iter().filter(|r| r[1] == "active") {
        let (r, z): (f64, f64) = (row[2].parse().unwrap(), row[4].parse().unwrap());
        assert!((z - d * (b - r) / (b - a)).abs() < 1e-12, "{row:?}");
    }
    // Meridians with a parameter are refused by name.
    let s = Scene::from_toml(&format!(
        "{DESIGN}\n[[study]]\nname = \"s\"\nkind = \"shape-comparison\"\nvoltage = 1000.0\nmeridians = [0.0]\nparameter = \"actuator.frame_radius\"\nvalues = [0.03]"
    ))
    .unwrap();
    let e = prepare(&s, &s.studies[0]).unwrap_err().to_string();
    assert!(e.contains("meridians"), "{e}");
}
