//! The viscoelastic study kinds (`creep`, `modes`, `dynamic-stiffness`, a `frequency-response`
//! of a film with branches) run through the engine give exactly the direct library calls'
//! numbers, and are refused before any work naming the study's key.
#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp, missing_docs)]

use dea_analysis::forcing::SineDrive;
use dea_analysis::response::SteadyMethod;
use dea_analysis::viscous::{
    ViscousResponseOptions, ViscousShootingOptions, creep, dynamic_stiffness, viscous_modes,
    viscous_response,
};
use dea_dynamics::SineVoltages;
use dea_scene::engine::{Outcome, prepare};
use dea_scene::study::{
    CreepOutcome, DynamicStiffnessOutcome, FrequencyResponseOutcome, ModesOutcome,
};
use dea_scene::{Scene, SceneError};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn text(branches: &str, study: &str) -> String {
    let design = PAPER.split("[[study]]").next().unwrap();
    let design = design.replace("[damping]", &format!("{branches}\n[damping]"));
    format!("{design}\n[[study]]\nname = \"s\"\n{study}")
}

const BRANCH: &str = "[[material.branch]]\nshear_modulus = 300e3\nrelaxation_time = 0.05\n";

fn run(study: &str) -> (Scene, Outcome) {
    let s = Scene::from_toml(&text(BRANCH, study)).unwrap();
    let r = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    (s, r.outcome)
}

#[test]
fn each_viscous_kind_is_its_library_call() {
    let (s, v) = run("kind = \"creep\"\nvoltage = 3000.0\nduration = 1.0\nsample_rate = 50.0");
    let vm = s.viscous_model().unwrap();
    let direct = creep(&vm, 3000.0, 1.0, 50.0, &s.viscous_solver().unwrap()).unwrap();
    let Outcome::Creep(CreepOutcome { creep: c, .. }) = v else {
        panic!()
    };
    assert_eq!(*c, direct);

    let (_, v) = run("kind = \"modes\"\nbiases = [0.0, 2000.0]");
    let Outcome::Modes(ModesOutcome { points }) = v else {
        panic!()
    };
    assert_eq!(
        *points[1].1.as_ref().unwrap(),
        viscous_modes(&vm, 2000.0).unwrap()
    );

    let (_, v) = run("kind = \"dynamic-stiffness\"\nfrequencies = [1.0, 10.0, 100.0]");
    let Outcome::DynamicStiffness(DynamicStiffnessOutcome { points, .. }) = v else {
        panic!()
    };
    assert_eq!(
        points,
        dynamic_stiffness(&vm, 0.0, &[1.0, 10.0, 100.0]).unwrap()
    );

    let (_, v) = run("kind = \"frequency-response\"\nfrequencies = [23.0, 24.0]");
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Viscous(r)) = v else {
        panic!()
    };
    let points = r.points;
    // The expectation from the library's documented defaults, not from the engine's own
    // options: the paper's scene sets no solver, and one branch of 50 ms is far slower than
    // the period, so the scene's viscous solver is the default one.
    assert_eq!(
        s.viscous_solver().unwrap(),
        dea_dynamics::SolverOptions::default()
    );
    let options = ViscousResponseOptions {
        method: SteadyMethod::HarmonicBalance(dea_analysis::harmonic::Harmonics::DEFAULT),
        ..ViscousResponseOptions::default()
    };
    let direct = viscous_response(
        &vm,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2000.0,
        })
        .unwrap(),
        &[23.0, 24.0],
        &options,
    );
    assert_eq!((points.len(), direct.len()), (2, 2));
    for ((f, o), (g, p)) in points.iter().zip(&direct) {
        assert_eq!(f, g);
        assert_eq!(o.as_ref().unwrap(), p.as_ref().unwrap());
    }

    // Relative frequencies are multiples of the vibration mode's natural frequency; shooting
    // on request; a tolerance from the study's scene gives each point its estimate.
    let (_, v) = run(
        "kind = \"frequency-response\"\nmethod = \"shooting\"\nfrequencies = { natural = 0.5, factors = [0.9, 1.1] }",
    );
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Viscous(r)) = v else {
        panic!()
    };
    let points = r.points;
    let fn_ = viscous_modes(&vm, 0.0).unwrap().frequency;
    // Shooting integrates with the scene's solver (`Scene::viscous_solver`: the paper's scene
    // sets none, so the default one), not with the shooting options' own tighter default as
    // an elastic film's response does: a difference of the two paths that issue 31 is about.
    let shooting = ViscousResponseOptions {
        method: SteadyMethod::Shooting,
        shooting: ViscousShootingOptions {
            solver: dea_dynamics::SolverOptions::default(),
            ..ViscousShootingOptions::default()
        },
        ..ViscousResponseOptions::default()
    };
    let direct = viscous_response(
        &vm,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2000.0,
        })
        .unwrap(),
        &[0.45 * fn_, 0.55 * fn_],
        &shooting,
    );
    assert_eq!((points.len(), direct.len()), (2, 2));
    for ((f, o), (g, p)) in points.iter().zip(&direct) {
        assert!((f / g - 1.0).abs() < 1e-15, "{f} against {g}");
        assert_eq!(o.as_ref().unwrap(), p.as_ref().unwrap());
    }
}

fn refused(branches: &str, study: &str) -> String {
    let s = match Scene::from_toml(&text(branches, study)) {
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
fn bad_viscous_studies_name_their_key() {
    for (branches, study, want) in [
        (
            "",
            "kind = \"creep\"\nvoltage = 1.0\nduration = 1.0\nsample_rate = 10.0",
            "study[0].material.branch",
        ),
        (
            BRANCH,
            "kind = \"creep\"\nvoltage = 1.0\nduration = -1.0\nsample_rate = 10.0",
            "study[0].duration",
        ),
        (
            BRANCH,
            "kind = \"creep\"\nvoltage = 1.0\nduration = 1e6\nsample_rate = 1e3",
            "study[0].sample_rate",
        ),
        (
            BRANCH,
            "kind = \"modes\"\nbiases = \"0:1:x\"",
            "study[0].biases",
        ),
        (
            BRANCH,
            "kind = \"dynamic-stiffness\"\nfrequencies = [2.0, 1.0]",
            "study[0].frequencies",
        ),
        (
            BRANCH,
            "kind = \"frequency-response\"\nfrequencies = [20.0]\nharmonics = 0",
            "study[0].harmonics",
        ),
        (
            BRANCH,
            "kind = \"natural-frequency\"\nbiases = [0.0]",
            "study[0].material.branch",
        ),
        (
            BRANCH,
            "kind = \"transient\"\nfrequency = 24.0\nperiods = 10\nsamples_per_period = 10",
            "study[0].material.branch",
        ),
    ] {
        let got = refused(branches, study);
        assert!(got.contains(want), "{study}: {got}");
    }
}

#[test]
fn six_branches_run_every_viscous_kind_on_a_parallel_studys_stack() {
    // Six branches of 300 kPa relaxing in 1 ms … 100 s (the most a scene takes), each study
    // on a thread with the 2 MiB stack of a parallel study's threads: the flow map's 702
    // variational states once overflowed it.
    let branches: String = (0..6)
        .map(|i| {
            let tau = 10f64.powf(-3.0 + f64::from(i));
            format!("[[material.branch]]\nshear_modulus = 300e3\nrelaxation_time = {tau}\n")
        })
        .collect();
    for study in [
        "kind = \"creep\"\nvoltage = 3000.0\nduration = 2.0\nsample_rate = 50.0",
        "kind = \"modes\"\nbiases = [0.0, 2000.0]",
        "kind = \"dynamic-stiffness\"\nfrequencies = [1.0, 10.0, 100.0]",
        "kind = \"frequency-response\"\nfrequencies = [20.0, 30.0]",
        "kind = \"frequency-response\"\nmethod = \"shooting\"\nfrequencies = [20.0, 30.0]",
        "kind = \"static-curve\"\nvoltages = \"0:4000:5\"",
    ] {
        let s = Scene::from_toml(&text(&branches, study)).unwrap();
        let answered = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || {
                let r = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
                match r.outcome {
                    Outcome::FrequencyResponse(FrequencyResponseOutcome::Viscous(r)) => r
                        .points
                        .iter()
                        .all(|(_, o)| o.as_ref().is_ok_and(|o| o.multipliers.len() == 26)),
                    Outcome::Modes(ModesOutcome { points }) => points
                        .iter()
                        .all(|(_, m)| m.as_ref().is_ok_and(|m| m.real_modes.len() == 24)),
                    _ => true,
                }
            })
            .unwrap()
            .join()
            .unwrap();
        assert!(answered, "{study}: a point without an answer");
    }
}
