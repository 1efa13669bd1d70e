//! `dea branch`: a folded response traced whole with its folds and unstable part, the library's
//! numbers in the JSON, a branch that ends at the frame named, and bad input refused naming the
//! argument.
// The JSON carries the library's numbers bit for bit: exact comparison is right.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    missing_docs
)]

use std::path::PathBuf;

use dea_analysis::forcing::SineDrive;
use dea_analysis::traced::{TraceOptions, traced_response};
use dea_cli::Scene;

use crate::common;

use common::{PAPER, dea};
use dea_dynamics::SineVoltages;

fn scene(name: &str, zeta: &str) -> (PathBuf, Scene) {
    let dir = std::env::temp_dir().join(format!("dea-branch-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = PAPER.replace("coefficient = 0.181", &format!("coefficient = {zeta}"));
    let p = dir.join(name);
    std::fs::write(&p, &text).unwrap();
    (p, Scene::from_toml(&text).unwrap())
}

fn run(args: &[&str]) -> serde_json::Value {
    let out = dea(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_folded_response_is_traced_whole_with_its_folds() {
    let (p, s) = scene("folded.toml", "0.02");
    let args = [
        "branch",
        p.to_str().unwrap(),
        "--from",
        "20",
        "--to",
        "27",
        "--amplitude",
        "3000",
    ];
    let v = run(&args);
    assert_eq!(v["parameter"], "frequency");
    assert_eq!(v["end"]["reason"], "bound");
    let kinds: Vec<&str> = v["special"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["fold", "fold"]);
    let points = v["points"].as_array().unwrap();
    assert!(
        points
            .iter()
            .any(|p| p["stable"] == false && p["forward"] == false)
    );
    for p in points {
        for key in [
            "parameter",
            "frequency",
            "amplitude",
            "mean",
            "max",
            "min",
            "multipliers",
            "margins",
            "start",
        ] {
            assert!(p.get(key).is_some(), "{key} missing in {p}");
        }
        assert!(p["failure"].is_null());
    }
    // The library's numbers, as they are.
    let r = traced_response(
        &s.model().unwrap(),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 3e3,
        })
        .unwrap(),
        (20.0, 27.0),
        &TraceOptions::default(),
    )
    .unwrap();
    assert_eq!(points.len(), r.branch.points.len());
    let peak = r.resonance.unwrap();
    assert_eq!(
        v["resonance"]["frequency"].as_f64().unwrap(),
        peak.frequency
    );
    assert_eq!(
        v["resonance"]["amplitude"].as_f64().unwrap(),
        peak.amplitude
    );
    // CSV: a row per point and per special point.
    let mut csv_args = args.to_vec();
    csv_args.push("--csv");
    let csv = String::from_utf8(dea(&csv_args).stdout).unwrap();
    assert!(csv.starts_with(
        "parameter,frequency,amplitude,mean,max,min,stable,forward,failure,special\n"
    ));
    assert_eq!(csv.lines().count(), 1 + points.len() + 2);
    assert_eq!(csv.lines().filter(|l| l.ends_with(",fold")).count(), 2);
}

#[test]
fn a_branch_to_the_frame_names_it_and_a_branch_in_the_amplitude_runs() {
    let (p, _) = scene("light.toml", "0.05");
    let p = p.to_str().unwrap();
    let v = run(&[
        "branch",
        p,
        "--from",
        "15",
        "--to",
        "35",
        "--amplitude",
        "6000",
    ]);
    assert_eq!(v["end"]["reason"], "stopped");
    assert_eq!(v["end"]["failure"]["kind"], "upper-frame");
    let v = run(&[
        "branch",
        p,
        "--parameter",
        "amplitude",
        "--from",
        "0",
        "--to",
        "3000",
        "--frequency",
        "20",
    ]);
    assert_eq!(v["parameter"], "amplitude");
    assert_eq!(v["end"]["parameter"].as_f64().unwrap(), 3000.0);
    assert!(v["resonance"].is_null());
}

#[test]
fn bad_branch_arguments_are_exit_2_naming_them() {
    let (p, _) = scene("bad.toml", "0.05");
    let p = p.to_str().unwrap();
    for (args, needle) in [
        (vec!["--from", "20", "--to", "20"], "--to"),
        (vec!["--from", "0", "--to", "20"], "--from"),
        (vec!["--from", "20", "--to", "-1"], "--to"),
        (vec!["--from", "nan", "--to", "20"], "--from"),
        (
            vec!["--parameter", "amplitude", "--from", "0", "--to", "20"],
            "--frequency",
        ),
        (
            vec![
                "--parameter",
                "bias",
                "--from",
                "0",
                "--to",
                "20",
                "--frequency",
                "0",
            ],
            "--frequency",
        ),
        (
            vec!["--from", "20", "--to", "25", "--harmonics", "0"],
            "--harmonics",
        ),
    ] {
        let mut full = vec!["branch", p];
        full.extend(args.iter().copied());
        let out = dea(&full);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{full:?}: {err}");
        assert!(out.stdout.is_empty());
        assert!(err.contains(needle), "{needle:?} not in {err}");
    }
}
