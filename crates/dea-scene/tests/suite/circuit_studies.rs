//! A `frequency-response` study through a scene's `[circuit]` gives exactly the library's
//! response through the circuit, by harmonic balance (the default) and by shooting, and is
//! refused before any work where it cannot serve (a tolerance, naming `method`).
#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp, missing_docs)]

use dea_analysis::circuit::{CircuitMethod, circuit_response};
use dea_analysis::forcing::SineDrive;
use dea_analysis::harmonic::{HarmonicOptions, Harmonics};
use dea_analysis::shooting::ShootingOptions;
use dea_dynamics::SineVoltages;
use dea_scene::engine::{Outcome, prepare};
use dea_scene::study::FrequencyResponseOutcome;
use dea_scene::{Scene, SceneError};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn scene(solver: &str, study: &str) -> Scene {
    let design = PAPER.split("[[study]]").next().unwrap();
    // The paper's own [solver] gives way to the test's.
    let design = design.replace(
        "[solver]\nmethod = \"dop853\"\nrtol = 1e-8\natol = 1e-12\n",
        "",
    );
    assert!(!design.contains("[solver]"));
    Scene::from_toml(&format!(
        "{design}\n[solver]\n{solver}\n[circuit]\nseries_resistance = 1e7\nleakage_resistance = 2e8\n\
         [[study]]\nname = \"s\"\nkind = \"frequency-response\"\namplitude = 1500.0\n\
         frequencies = [22.0, 23.0, 24.0]\n{study}"
    ))
    .unwrap()
}

fn response(s: &Scene) -> dea_scene::study::CircuitResponse {
    let r = prepare(s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Circuit(r)) = r.outcome else {
        panic!("not a circuit response")
    };
    r
}

#[test]
fn a_frequency_response_through_a_circuit_is_the_librarys() {
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 1500.0,
    })
    .unwrap();
    let freqs = [22.0, 23.0, 24.0];
    // Shooting with the scene's solver (here rtol 1e-9, atol 1e-13), and the balance of the
    // harmonics of f the study asks, shot by the same where it fails.
    let shooting = ShootingOptions {
        solver: dea_dynamics::SolverOptions {
            rtol: 1e-9,
            atol: 1e-13,
            ..dea_dynamics::SolverOptions::default()
        },
        ..ShootingOptions::default()
    };
    for (keys, method) in [
        (
            "harmonics = 12",
            CircuitMethod::harmonic(
                HarmonicOptions {
                    harmonics: Harmonics::new(12).unwrap(),
                    ..HarmonicOptions::default()
                },
                shooting,
            ),
        ),
        ("method = \"shooting\"", CircuitMethod::Shooting(shooting)),
    ] {
        let s = scene("rtol = 1e-9\natol = 1e-13", keys);
        let (model, circuit) = s.circuit_model().unwrap();
        let r = response(&s);
        let direct = circuit_response(&model, &circuit, &drive, &freqs, &method, &mut |_, _| {});
        assert_eq!(r.points.len(), 3, "{keys}");
        assert_eq!(direct.len(), 3);
        for ((f, o), d) in r.points.iter().zip(&direct) {
            let (o, d) = (o.as_ref().unwrap(), d.as_ref().unwrap());
            assert_eq!(o, d, "{keys} at {f} Hz");
            assert_eq!(o.series.is_some(), keys.starts_with("harmonics"));
        }
    }
}

#[test]
fn a_response_to_a_tolerance_through_a_circuit_is_refused_naming_method() {
    let s = scene("tolerance = 1e-6", "");
    let e = prepare(&s, &s.studies[0]).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("method"), "{text}");
    assert!(
        matches!(&e, SceneError::Invalid { key, .. } if key.ends_with("method")),
        "{e:?}"
    );
}
