//! The designer's study kinds (`fit`, `optimise`, `pareto-front`) run through the engine give
//! exactly the numbers of the direct library calls, write the tables the docs name, and are
//! refused before any work naming the study's key.

// Exact equality is the point: the engine and the direct call are one computation.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::expect_used,
    clippy::float_cmp,
    missing_docs
)]

use dea_scene::engine::{Outcome, StudyResult, prepare};
use dea_scene::fit::{Measured, fit};
use dea_scene::optimise::{Objective, Vary, optimise};
use dea_scene::pareto::{Floors, pareto_front};
use dea_scene::study::{FitOutcome, OptimiseOutcome, ParetoFrontOutcome};
use dea_scene::{Scene, SceneError};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn examples(file: &str) -> String {
    format!(
        "{}/../../docs/examples/calibration/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The paper's design (without its studies) with one study.
fn scene(study: &str) -> Scene {
    let design = PAPER.split("[[study]]").next().unwrap();
    Scene::from_toml(&format!("{design}\n[[study]]\nname = \"s\"\n{study}")).unwrap()
}

fn run(scene: &Scene) -> StudyResult {
    prepare(scene, &scene.studies[0])
        .unwrap()
        .run(&|_| {})
        .unwrap()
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

const BOX: &str = r#"vary = { "actuator.frame_radius" = [0.02, 0.05], "actuator.support_length" = [0.02, 0.04] }"#;

#[test]
fn a_fit_study_is_the_fit_of_its_data() {
    let s = scene(&format!(
        "kind = \"fit\"\ndata = {:?}\nparameters = [\"damping.coefficient\", \"material.shear_modulus\"]",
        examples("amplitudes.csv")
    ));
    let r = run(&s);
    let (_, points) =
        dea_scene::data::read_measurements(None, &examples("amplitudes.csv")).unwrap();
    let keys = vec![
        "damping.coefficient".to_string(),
        "material.shear_modulus".to_string(),
    ];
    // The study's Φac is the scene's [drive] amplitude, 2 kV.
    let direct = fit(
        &s,
        &keys,
        &Measured::Amplitudes {
            points,
            amplitude: 2000.0,
            bias: 0.0,
        },
    )
    .unwrap();
    let Outcome::Fit(FitOutcome { fit: f, .. }) = &r.outcome else {
        panic!()
    };
    assert_eq!(**f, direct);
    let t = r.tables();
    assert_eq!(t[0].header, ["frequency", "amplitude", "fitted_amplitude"]);
    assert_eq!(t[0].rows.len(), 10);
    assert_eq!(t[1].name, "s_parameters");
    assert_eq!(t[1].rows[0][0], "damping.coefficient");
    let summary = r.summary();
    assert_eq!(
        summary["parameters"]["material.shear_modulus"]["value"],
        serde_json::json!(direct.parameters[1].1.value)
    );
    assert!(!r.charts().unwrap().is_empty());
}

#[test]
fn an_optimise_study_is_the_optimum_of_its_box() {
    let s = scene(&format!(
        "kind = \"optimise\"\nobjective = \"static-stroke\"\nvoltage = 3000.0\nmargin = 4.5\n{BOX}"
    ));
    let r = run(&s);
    let direct = optimise(
        &s,
        &boxes(),
        Objective::StaticStroke { voltage: 3e3 },
        4.5,
        8,
    )
    .unwrap();
    let Outcome::Optimise(OptimiseOutcome { optimum, .. }) = &r.outcome else {
        panic!()
    };
    assert_eq!(*optimum, direct);
    assert!(direct.margin_active);
    let t = r.tables();
    assert_eq!(
        t[0].header,
        [
            "actuator.frame_radius",
            "actuator.support_length",
            "objective",
            "critical_voltage",
            "margin_active",
            "evaluations"
        ]
    );
}

#[test]
fn a_pareto_study_is_the_front_of_its_box() {
    let s = scene(&format!(
        "kind = \"pareto-front\"\nobjective = \"static-stroke\"\nvoltage = 3000.0\npoints = 5\n{BOX}"
    ));
    let r = run(&s);
    let direct = pareto_front(
        &s,
        &boxes(),
        Objective::StaticStroke { voltage: 3e3 },
        &Floors::Spread(5),
        4,
    )
    .unwrap();
    let Outcome::ParetoFront(ParetoFrontOutcome { points, .. }) = &r.outcome else {
        panic!()
    };
    assert_eq!(*points, direct);
    // Along the front the stroke falls as the critical voltage rises.
    let ok: Vec<_> = direct.iter().map(|p| p.optimum.as_ref().unwrap()).collect();
    for w in ok.windows(2) {
        assert!(w[1].critical_voltage > w[0].critical_voltage && w[1].objective < w[0].objective);
    }
    let t = r.tables();
    assert_eq!(t[0].rows.len(), 5);
    assert_eq!(t[0].header[0], "floor");
    assert_eq!(t[0].header.last().unwrap(), "status");
    assert_eq!(r.charts().unwrap().len(), 1);
}

fn refused(study: &str) -> String {
    let design = PAPER.split("[[study]]").next().unwrap();
    let s = match Scene::from_toml(&format!("{design}\n[[study]]\nname = \"s\"\n{study}")) {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match prepare(&s, &s.studies[0]) {
        Err(SceneError::Invalid { key, .. } | SceneError::Missing { key, .. }) => key,
        Err(other) => other.to_string(),
        Ok(_) => panic!("{study}: not refused"),
    }
}

#[test]
fn bad_design_studies_name_their_key() {
    let bad_header = std::env::temp_dir().join("dea-design-studies-header.csv");
    std::fs::write(&bad_header, "force,displacement\n1,1e-6\n2,2e-6\n").unwrap();
    let static_data = examples("static.csv");
    let cases = [
        (format!("kind = \"fit\"\ndata = {bad_header:?}\nparameters = [\"material.shear_modulus\"]"), "study[0].data"),
        (format!("kind = \"fit\"\ndata = {static_data:?}\nparameters = [\"material.nothing\"]"), "study[0].parameters"),
        (format!("kind = \"fit\"\ndata = {static_data:?}\nparameters = []"), "study[0].parameters"),
        ("kind = \"fit\"\ndata = \"no-such-file.csv\"\nparameters = [\"material.shear_modulus\"]".to_string(), "study[0].data"),
        (format!("kind = \"optimise\"\nobjective = \"static-stroke\"\n{BOX}"), "study[0].voltage"),
        (format!("kind = \"optimise\"\nobjective = \"static-stroke\"\nvoltage = 3e3\nmargin = 0.5\n{BOX}"), "study[0].margin"),
        (format!("kind = \"optimise\"\nobjective = \"static-stroke\"\nvoltage = 3e3\nstarts = 0\n{BOX}"), "study[0].starts"),
        (format!("kind = \"optimise\"\nobjective = \"natural-frequency\"\n{BOX}"), "study[0].target"),
        (
            "kind = \"optimise\"\nobjective = \"static-stroke\"\nvoltage = 3e3\nvary = { \"actuator.frame_radius\" = [0.05, 0.02] }".to_string(),
            "study[0].vary.actuator.frame_radius",
        ),
        (format!("kind = \"optimise\"\nobjective = \"tallest\"\n{BOX}"), "tallest"),
        (format!("kind = \"pareto-front\"\nobjective = \"natural-frequency\"\ntarget = 3.0\n{BOX}"), "target"),
        (format!("kind = \"pareto-front\"\nobjective = \"critical-voltage\"\n{BOX}"), "study[0].objective"),
        (format!("kind = \"pareto-front\"\nobjective = \"stroke-before-failure\"\npoints = 1\n{BOX}"), "study[0].points"),
        (
            format!("kind = \"pareto-front\"\nobjective = \"stroke-before-failure\"\npoints = 3\nfloors = [1e4]\n{BOX}"),
            "study[0].points",
        ),
    ];
    for (study, want) in cases {
        let got = refused(&study);
        assert!(got.contains(want), "{study}: {got}");
    }
}
