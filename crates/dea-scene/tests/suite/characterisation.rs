//! The `characterisation` study and `dea characterise`'s question: the library's static
//! characterisation and cycle, number for number, its tables and summary, and its keys
//! refused by name.

#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp, missing_docs)]

use dea_analysis::characterise::{StaticOptions, cycle, static_characterisation};
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::harmonic::HarmonicOptions;
use dea_dynamics::{Actuator, Model};
use dea_scene::Scene;
use dea_scene::engine::{Outcome, prepare};

use super::engine::DESIGN as PAPER;

fn scene(study: &str) -> Result<Scene, dea_scene::SceneError> {
    Scene::from_toml(&format!(
        "{PAPER}\n[[study]]\nname = \"c\"\nkind = \"characterisation\"\n{study}"
    ))
}

#[test]
fn the_study_is_the_librarys_characterisation() {
    let s = scene("voltages = \"0:12000:5\"\ncapacitance_noise = 1e-13\namplitude = 2000.0\nfrequency = 30.0\nbias = 500.0").unwrap();
    let result = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let tables = result.tables();
    let summary = result.summary();
    let Outcome::Characterisation(c) = result.outcome else {
        panic!("kind")
    };
    let options = StaticOptions {
        capacitance_noise: 1e-13,
        ..StaticOptions::default()
    };
    let voltages = [0.0, 3000.0, 6000.0, 9000.0, 12000.0];
    let expected = static_characterisation(&Actuator::paper(), &voltages, &options).unwrap();
    assert_eq!(c.points.len(), 5);
    for ((v, p), q) in c.points.iter().zip(&expected) {
        match (p, q) {
            (Ok(p), Ok(q)) => assert_eq!(p, q),
            // 12 kV is short of the paper's 12.51 kV breakdown: every point has its figures.
            _ => panic!("{v} V: {p:?} against {q:?}"),
        }
    }
    let forcing = SineForcing::new(Sine {
        bias: 500.0,
        amplitude: 2000.0,
        frequency: 30.0,
    })
    .unwrap();
    let expected = cycle(&Model::paper(), &forcing, &HarmonicOptions::default()).unwrap();
    assert_eq!(c.cycle.unwrap().unwrap().direct().unwrap(), &expected);
    assert_eq!(
        summary["cycle"]["electrical_energy"],
        expected.electrical_energy
    );
    assert_eq!(summary["cycle"]["thd_fundamental"], 30.0);
    assert_eq!(summary["static"]["points"].as_array().unwrap().len(), 5);
    // The points table and the force–stroke lines (11 points a voltage).
    assert_eq!(tables[0].rows.len(), 5);
    assert_eq!(tables[1].rows.len(), 5 * 11);
}

#[test]
fn a_voltage_past_failure_keeps_its_row_and_says_why() {
    let s = scene("voltages = [1000.0, 20000.0]").unwrap();
    let result = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let tables = result.tables();
    let Outcome::Characterisation(c) = result.outcome else {
        panic!("kind")
    };
    assert!(c.points[0].1.is_ok() && c.points[1].1.is_err());
    assert!(c.cycle.is_none());
    assert_eq!(tables[0].rows[1].last().unwrap(), "past-failure");
}

#[test]
fn bad_keys_are_refused_by_name() {
    let refused = |study: &str, key: &str| {
        let e = match scene(study) {
            Err(e) => e.to_string(),
            Ok(s) => prepare(&s, &s.studies[0]).unwrap_err().to_string(),
        };
        assert!(e.contains(key), "{study}: {e}");
    };
    refused(
        "voltages = [1000.0]\ncapacitance_noise = 0.0",
        "capacitance_noise",
    );
    refused("voltages = [1000.0]\namplitude = 2000.0", "frequency");
    refused("voltages = [1000.0]\nfrequency = 20.0", "amplitude");
    refused("voltages = [1000.0]\nbias = 20.0", "amplitude");
    refused("voltages = [1000.0]\nvoltage = 20.0", "voltage");
    refused(
        "voltages = [1000.0]\namplitude = 2000.0\nfrequency = -1.0",
        "frequency",
    );
}

/// On a membrane scene the static figures are the membrane actuator's (its capacitance from
/// its meridian) and the cycle's delivered energy is what its damping dissipates.
#[test]
fn a_membrane_scene_is_characterised_by_its_membranes() {
    use dea_dynamics::membrane::MembraneActuator;
    use dea_geometry::Geometry;
    use dea_material::Material;
    let s = Scene::from_toml(&format!(
        "{}\n[[study]]\nname = \"c\"\nkind = \"characterisation\"\nvoltages = [0.0, 4000.0]\namplitude = 2000.0\nfrequency = 29.0",
        PAPER.replace("[actuator]", "[actuator]\nshape = \"membrane\"")
    ))
    .unwrap();
    let result = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let Outcome::Characterisation(c) = result.outcome else {
        panic!("kind")
    };
    let a = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let expected = static_characterisation(&a, &[0.0, 4000.0], &StaticOptions::default()).unwrap();
    for ((_, p), q) in c.points.iter().zip(&expected) {
        assert_eq!(p.as_ref().unwrap(), q.as_ref().unwrap());
    }
    // The membrane's whole annulus holds charge: more capacitance than the cone model's.
    let cone = Actuator::paper().capacitance(0.014).unwrap().capacitance;
    assert!(c.points[0].1.as_ref().unwrap().capacitance > 1.5 * cone);
    let figures = c.cycle.unwrap().unwrap();
    let cycle = figures.direct().unwrap();
    assert!(
        (cycle.electrical_energy / cycle.damping_loss - 1.0).abs() < 1e-5,
        "{} J delivered, {} J dissipated",
        cycle.electrical_energy,
        cycle.damping_loss
    );
}
