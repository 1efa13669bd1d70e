//! The `branch` study, run through the engine, gives exactly the library's traced branch, and a
//! bad branch study is refused naming its key path.

// Exact equality is the point: the engine and the direct call are one computation.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::expect_used,
    clippy::float_cmp,
    missing_docs
)]

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::traced::{TraceOptions, traced_branch, traced_response};
use dea_dynamics::Model;
use dea_dynamics::SineVoltages;
use dea_scene::engine::{Outcome, prepare};
use dea_scene::study::BranchOutcome;
use dea_scene::{Scene, SceneError};

const DESIGN: &str = r#"
[actuator]
block_radius = 0.015
frame_radius = 0.035
support_length = 0.028
thickness = 0.224e-3
active_prestretch = 1.5
passive_prestretch = 1.5
mass = 0.01516
[material]
preset = "oppo-band-8003"
[damping]
coefficient = 0.181
[solver]
rtol = 1e-10
atol = 1e-14
[drive]
amplitude = 2000.0
frequency = 24.0
"#;

fn scene(study: &str) -> Scene {
    Scene::from_toml(&format!("{DESIGN}\n[[study]]\nname = \"s\"\n{study}")).unwrap()
}

fn outcome(study: &str) -> Outcome {
    let s = scene(study);
    prepare(&s, &s.studies[0])
        .unwrap()
        .run(&|_| {})
        .unwrap()
        .outcome
}

#[test]
fn a_branch_study_is_the_library_traced_branch() {
    let Outcome::Branch(BranchOutcome {
        branch, resonance, ..
    }) = outcome("kind = \"branch\"\nfrom = 22.0\nto = 26.0")
    else {
        panic!("kind")
    };
    let direct = traced_response(
        &Model::paper(),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        (22.0, 26.0),
        &TraceOptions::default(),
    )
    .unwrap();
    assert_eq!(branch, direct.branch);
    assert_eq!(resonance, direct.resonance);
    let Outcome::Branch(BranchOutcome {
        branch, resonance, ..
    }) = outcome(
        "kind = \"branch\"\nparameter = \"amplitude\"\nfrom = 0.0\nto = 2500.0\nmethod = \"shooting\"",
    )
    else {
        panic!("kind")
    };
    let options = TraceOptions {
        method: dea_analysis::response::SteadyMethod::Shooting,
        ..TraceOptions::default()
    };
    let direct = traced_branch(
        &Model::paper(),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 0.0,
        })
        .unwrap(),
        24.0,
        DriveParameter::Amplitude,
        (0.0, 2500.0),
        &options,
    )
    .unwrap();
    assert_eq!(branch, direct);
    assert!(resonance.is_none());
}

#[test]
fn bad_branch_studies_name_their_key_path() {
    for (study, key) in [
        ("kind = \"branch\"\nfrom = 22.0\nto = 22.0", "study[0].to"),
        ("kind = \"branch\"\nfrom = 0.0\nto = 22.0", "study[0].from"),
        (
            "kind = \"branch\"\nfrom = 22.0\nto = 24.0\nharmonics = 0",
            "study[0].harmonics",
        ),
        (
            "kind = \"branch\"\nparameter = \"volume\"\nfrom = 22.0\nto = 24.0",
            "study[0]",
        ),
    ] {
        let s = match Scene::from_toml(&format!("{DESIGN}\n[[study]]\nname = \"s\"\n{study}")) {
            Ok(s) => s,
            Err(e) => {
                assert!(
                    e.to_string().contains("parameter") || e.to_string().contains(key),
                    "{study}: {e}"
                );
                continue;
            }
        };
        let e: SceneError = prepare(&s, &s.studies[0]).expect_err("refused");
        assert!(e.to_string().contains(key), "{study}: {e}");
    }
    // Without [drive] frequency a branch in Φac names the frequency.
    let text = DESIGN.replace("frequency = 24.0\n", "");
    let s = Scene::from_toml(&format!("{text}\n[[study]]\nname = \"s\"\nkind = \"branch\"\nparameter = \"bias\"\nfrom = 0.0\nto = 100.0")).unwrap();
    let e = prepare(&s, &s.studies[0]).expect_err("refused");
    assert!(e.to_string().contains("study[0].frequency"), "{e}");
}
