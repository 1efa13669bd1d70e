//! Tests that drive the `dea` binary: good scenes checked against the library, and every
//! class of hostile input.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::expect_used,
    missing_docs
)]

use std::path::{Path, PathBuf};
use std::process::Output;

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_cli::Scene;
use proptest::prelude::*;

use crate::common;

use common::{PAPER, dea};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dea-cli-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn scene_file(name: &str, contents: &[u8]) -> PathBuf {
    let p = scratch(name);
    std::fs::write(&p, contents).unwrap();
    p
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "dea failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// An input error: status 2, nothing on stdout, one line on stderr that contains `needle`.
fn assert_input_error(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        out.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(err.trim_end().lines().count(), 1, "stderr: {err}");
    assert!(err.contains(needle), "{needle:?} not in: {err}");
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn shipped_scene_is_the_papers_actuator() {
    assert_eq!(
        Scene::from_toml(PAPER).unwrap().actuator().unwrap(),
        dea_dynamics::Actuator::paper()
    );
}

#[test]
fn equilibrium_json_matches_the_library() {
    let p = scene_file("paper.toml", PAPER.as_bytes());
    let v = json(&dea(&["equilibrium", path(&p), "--voltage", "3000"]));
    let eq = equilibrium(
        &dea_dynamics::Actuator::paper(),
        3000.0,
        &EquilibriumOptions::default(),
    )
    .unwrap();
    for (k, x) in [
        ("voltage", eq.voltage),
        ("position", eq.position),
        ("displacement", eq.displacement),
        ("active_radial_stretch", eq.active_radial_stretch),
        ("passive_radial_stretch", eq.passive_radial_stretch),
    ] {
        assert_eq!(v[k].as_f64().unwrap(), x, "{k}");
    }
    assert_eq!(v["stable"], serde_json::Value::Bool(true));
}

#[test]
fn static_failure_and_natural_frequency() {
    let p = scene_file("paper2.toml", PAPER.as_bytes());
    let v = json(&dea(&["static", path(&p), "--voltages", "0:6000:4"]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 4);
    assert_eq!(pts[3]["voltage"].as_f64().unwrap(), 6000.0);
    let v = json(&dea(&["failure", path(&p)]));
    let f = failure(&dea_dynamics::Actuator::paper(), &FailureOptions::default()).unwrap();
    assert_eq!(v["mode"], "electrical-breakdown");
    assert_eq!(v["voltage"].as_f64().unwrap(), f.voltage);
    assert_eq!(v["displacement"].as_f64().unwrap(), f.displacement);
    // Each mode's own first voltage on the path: the first failure's is its own; the cone's
    // film is uniform, so no location.
    assert_eq!(v["voltages"]["electrical-breakdown"], v["voltage"]);
    assert!(v["voltages"]["loss-of-tension"].as_f64().unwrap() > f.voltage);
    assert!(v.get("location").is_none());
    let v = json(&dea(&["natural-frequency", path(&p), "--bias", "0"]));
    assert!((v["frequency"].as_f64().unwrap() / 47.28 - 1.0).abs() < 2e-3);
    assert_eq!(v["bias"].as_f64().unwrap(), 0.0);
}

/// `dea failure` on a membrane scene: the library's membrane path, with the place it fails.
#[test]
fn failure_of_a_membrane_names_its_place() {
    use dea_analysis::failure::{MembranePath, failure_report};
    use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
    let p = scene_file(
        "membrane.toml",
        PAPER
            .replace("[actuator]", "[actuator]\nshape = \"membrane\"")
            .as_bytes(),
    );
    let v = json(&dea(&["failure", path(&p)]));
    let paper = dea_dynamics::Actuator::paper();
    let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
    let path_ = MembranePath::new(&a, MembraneOptions::default()).unwrap();
    let r = failure_report(&path_, &FailureOptions::default()).unwrap();
    assert_eq!(v["mode"], r.first.mode.name());
    assert_eq!(v["voltage"].as_f64().unwrap(), r.first.voltage);
    let place = r.first.location.unwrap();
    assert_eq!(
        v["location"]["reference_radius"].as_f64().unwrap(),
        place.reference_radius
    );
    assert_eq!(v["location"]["radius"].as_f64().unwrap(), place.radius);
    assert_eq!(
        v["voltages"]["loss-of-tension"].as_f64().unwrap(),
        r.loss_of_tension.unwrap().voltage
    );
    assert_eq!(
        v["voltages"]["electrical-breakdown"].as_f64().unwrap(),
        r.breakdown.unwrap().voltage
    );
}

#[test]
fn response_and_simulate() {
    let p = scene_file("paper3.toml", PAPER.as_bytes());
    let v = json(&dea(&[
        "response",
        path(&p),
        "--amplitude",
        "2000",
        "--frequencies",
        "22:25:7",
    ]));
    assert_eq!(v["points"].as_array().unwrap().len(), 7);
    let f = v["resonance"]["frequency"].as_f64().unwrap();
    assert!(f > 22.0 && f < 25.0);
    // Shooting and harmonic balance agree on the resonance.
    let w = json(&dea(&[
        "response",
        path(&p),
        "--amplitude",
        "2000",
        "--frequencies",
        "22:25:7",
        "--method",
        "shooting",
    ]));
    let g = w["resonance"]["frequency"].as_f64().unwrap();
    assert!((f / g - 1.0).abs() < 1e-6, "{f} vs {g}");
    let out = dea(&[
        "simulate",
        path(&p),
        "--amplitude",
        "2000",
        "--frequency",
        "24.1",
        "--duration",
        "0.1",
        "--sample-rate",
        "1000",
        "--csv",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "time,displacement,velocity");
    assert_eq!(lines.count(), 101);
    // The file form is written whole.
    let target = scratch("sim.json");
    let out = dea(&[
        "simulate",
        path(&p),
        "--amplitude",
        "2000",
        "--frequency",
        "24.1",
        "--duration",
        "0.05",
        "--sample-rate",
        "1000",
        "--output",
        path(&target),
    ]);
    assert!(out.status.success() && out.stdout.is_empty());
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&target).unwrap()).unwrap();
    assert_eq!(v["time"].as_array().unwrap().len(), 51);
}

#[test]
fn help_says_what_and_in_which_units() {
    let out = dea(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for sub in [
        "equilibrium",
        "static",
        "failure",
        "natural-frequency",
        "response",
        "simulate",
    ] {
        assert!(text.contains(sub), "{sub} missing from --help");
    }
    let out = dea(&["response", "--help"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("Hz"));
}

#[test]
fn unanswerable_questions_exit_1() {
    let p = scene_file("paper4.toml", PAPER.as_bytes());
    for args in [
        vec!["equilibrium", path(&p), "--voltage", "1e6"],
        vec!["natural-frequency", path(&p), "--bias", "20000"],
        vec![
            "simulate",
            path(&p),
            "--amplitude",
            "30000",
            "--frequency",
            "24",
            "--duration",
            "1",
            "--sample-rate",
            "100",
        ],
    ] {
        let out = dea(&args);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stdout.is_empty());
        assert_eq!(
            String::from_utf8_lossy(&out.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
}

/// Each hostile scene gives status 2 and a line naming what is wrong.
#[test]
fn hostile_scenes() {
    let with = |from: &str, to: &str| PAPER.replacen(from, to, 1);
    let huge = format!("{PAPER}\n# {}\n", "x".repeat(2 << 20));
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", Vec::new(), "actuator"),
        (
            "truncated",
            // Cut in the middle of a key of [actuator].
            PAPER.as_bytes()[..PAPER.find("thickness").unwrap() + 5].to_vec(),
            "scene file",
        ),
        (
            "unknown key",
            with("mass = 0.01516", "mass = 0.01516\ncolour = 1").into_bytes(),
            "colour",
        ),
        (
            "wrong type",
            with("thickness = 0.224e-3", "thickness = \"thin\"").into_bytes(),
            "thickness",
        ),
        (
            "duplicate table",
            format!("{PAPER}\n[damping]\ncoefficient = 1.0\n").into_bytes(),
            "damping",
        ),
        (
            "nan",
            with("support_length = 0.028", "support_length = nan").into_bytes(),
            "actuator.support_length",
        ),
        (
            "infinity",
            with("block_radius = 0.015", "block_radius = inf").into_bytes(),
            "actuator.block_radius",
        ),
        (
            "negative",
            with("thickness = 0.224e-3", "thickness = -0.224e-3").into_bytes(),
            "actuator.thickness",
        ),
        (
            "zero",
            with("frame_radius = 0.035", "frame_radius = 0.0").into_bytes(),
            "actuator.frame_radius",
        ),
        (
            "absurd",
            with("active_prestretch = 1.5", "active_prestretch = 1e300").into_bytes(),
            "active_prestretch",
        ),
        (
            "pre-compressed",
            with("passive_prestretch = 1.5", "passive_prestretch = 0.5").into_bytes(),
            "actuator.passive_prestretch",
        ),
        (
            "block past frame",
            with("block_radius = 0.015", "block_radius = 0.05").into_bytes(),
            "actuator.block_radius",
        ),
        (
            "unknown preset",
            with("\"oppo-band-8003\"", "\"butter\"").into_bytes(),
            "material.preset",
        ),
        (
            "bad modulus",
            with(
                "preset = \"oppo-band-8003\"",
                "preset = \"oppo-band-8003\"\nshear_modulus = -5",
            )
            .into_bytes(),
            "material.shear_modulus",
        ),
        (
            "lock-up",
            with(
                "preset = \"oppo-band-8003\"",
                "preset = \"oppo-band-8003\"\nlimiting_stretch = 1.0",
            )
            .into_bytes(),
            "limiting_stretch",
        ),
        ("non-utf8", vec![0x5b, 0x61, 0xff, 0xfe, 0x5d], "UTF-8"),
        ("very large", huge.into_bytes(), "bytes"),
        (
            "no material",
            PAPER
                .replace("[material]\npreset = \"oppo-band-8003\"", "")
                .into_bytes(),
            "material",
        ),
        (
            "bad solver",
            with("rtol = 1e-8", "rtol = 0").into_bytes(),
            "solver.rtol",
        ),
        (
            "bad method",
            with("method = \"dop853\"", "method = \"euler\"").into_bytes(),
            "method",
        ),
    ];
    for (name, bytes, needle) in cases {
        let p = scene_file(&format!("hostile-{}.toml", name.replace(' ', "-")), &bytes);
        let out = dea(&["failure", path(&p)]);
        assert_input_error(&out, needle);
        // None writes an output file.
        let target = scratch(&format!("out-{}.json", name.replace(' ', "-")));
        let out = dea(&["failure", path(&p), "--output", path(&target)]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(!target.exists(), "{name}: an output file was written");
    }
}

/// Dynamic questions name the table a static scene lacks; damping must be one thing.
#[test]
fn dynamic_keys_are_required_only_by_dynamic_analyses() {
    let static_scene = PAPER
        .replace("mass = 0.01516", "")
        .replace("[damping]\ncoefficient = 0.181", "");
    let p = scene_file("static.toml", static_scene.as_bytes());
    assert!(dea(&["failure", path(&p)]).status.success());
    assert!(
        dea(&["equilibrium", path(&p), "--voltage", "1000"])
            .status
            .success()
    );
    assert_input_error(&dea(&["natural-frequency", path(&p)]), "actuator.mass");
    let no_damping = PAPER.replace("[damping]\ncoefficient = 0.181", "");
    let p = scene_file("nodamp.toml", no_damping.as_bytes());
    assert_input_error(
        &dea(&[
            "response",
            path(&p),
            "--amplitude",
            "1000",
            "--frequencies",
            "20:25:3",
        ]),
        "damping",
    );
    let both = PAPER.replace(
        "coefficient = 0.181",
        "coefficient = 0.181\npolynomial = [1.0]",
    );
    let p = scene_file("both.toml", both.as_bytes());
    assert_input_error(
        &dea(&[
            "simulate",
            path(&p),
            "--amplitude",
            "1",
            "--frequency",
            "1",
            "--duration",
            "1",
            "--sample-rate",
            "10",
        ]),
        "damping",
    );
    let negative = PAPER.replace("coefficient = 0.181", "coefficient = -1.0");
    let p = scene_file("negdamp.toml", negative.as_bytes());
    assert_input_error(
        &dea(&[
            "response",
            path(&p),
            "--amplitude",
            "1000",
            "--frequencies",
            "20:25:3",
        ]),
        "damping.coefficient",
    );
}

/// Malformed ranges and arguments.
#[test]
fn hostile_arguments() {
    let p = scene_file("paper5.toml", PAPER.as_bytes());
    for (range, needle) in [
        ("3:1:0", "N must be"),
        ("a:b:c", "START is not a number"),
        ("1:2", "three fields"),
        ("1:2:3:4", "three fields"),
        ("nan:1:3", "finite"),
        ("0:1:-1", "whole number"),
        ("0:1:99999999999", "N must be"),
    ] {
        assert_input_error(&dea(&["static", path(&p), "--voltages", range]), needle);
    }
    assert_input_error(
        &dea(&["equilibrium", path(&p), "--voltage", "nan"]),
        "voltage",
    );
    assert_input_error(
        &dea(&[
            "response",
            path(&p),
            "--amplitude",
            "2000",
            "--frequencies",
            "0:10:3",
        ]),
        "frequencies = 0",
    );
    assert_input_error(
        &dea(&[
            "simulate",
            path(&p),
            "--amplitude",
            "1",
            "--frequency",
            "-1",
            "--duration",
            "1",
            "--sample-rate",
            "10",
        ]),
        "frequency",
    );
    assert_input_error(
        &dea(&[
            "simulate",
            path(&p),
            "--amplitude",
            "1",
            "--frequency",
            "1",
            "--duration",
            "0",
            "--sample-rate",
            "10",
        ]),
        "duration",
    );
    assert_input_error(&dea(&["failure", "/no/such/scene.toml"]), "cannot read");
    assert_eq!(dea(&["equilibrium", path(&p)]).status.code(), Some(2));
    assert_eq!(dea(&["frobnicate"]).status.code(), Some(2));
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48),
        ..ProptestConfig::default()
    })]
    /// Mutated scenes (a value replaced by an arbitrary token) never crash the command: the exit
    /// status is 0, 1 or 2, and a failure prints one line.
    #[test]
    fn mutated_scenes_never_crash(line in 0usize..20, token in prop_oneof![
        Just("nan".to_string()), Just("-inf".to_string()), Just("\"x\"".to_string()), Just("[]".to_string()),
        Just("1e999".to_string()), Just("0".to_string()), Just("-1".to_string()), Just("{}".to_string()),
        (-1e3..1e3_f64).prop_map(|x| format!("{x:e}")), "[a-z=\\[\\] ]{0,8}",
    ]) {
        let lines: Vec<&str> = PAPER.lines().collect();
        let mut edited: Vec<String> = lines.iter().map(|s| (*s).to_string()).collect();
        let i = line % edited.len();
        if let Some(eq) = edited[i].find('=') {
            edited[i] = format!("{} = {token}", &edited[i][..eq].trim_end());
        } else {
            edited[i] = token.clone();
        }
        let p = scene_file(&format!("mut-{i}.toml"), edited.join("\n").as_bytes());
        let out = dea(&["failure", path(&p)]);
        let code = out.status.code();
        prop_assert!(matches!(code, Some(0..=2)), "status {code:?}: {}", String::from_utf8_lossy(&out.stderr));
        if code != Some(0) {
            prop_assert_eq!(String::from_utf8_lossy(&out.stderr).trim_end().lines().count(), 1);
            prop_assert!(out.stdout.is_empty());
        }
    }
}

/// A response past the static failure at every frequency is still a curve (exit 0): each
/// point names the mode, and there is no resonance.
#[test]
fn a_response_past_failure_names_the_mode_at_every_point() {
    let p = scene_file("paper-past.toml", PAPER.as_bytes());
    let v = json(&dea(&[
        "response",
        path(&p),
        "--amplitude",
        "30000",
        "--frequencies",
        "20:25:3",
    ]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    for q in points {
        assert_eq!(q["failure"]["kind"], "electrical-breakdown", "{q}");
    }
    assert!(v["resonance"].is_null());
}

/// A response at a drive where the block reaches a frame at one frequency: exit 0, that point
/// names the failure, the others keep their steady state.
#[test]
fn response_points_without_a_steady_state_say_why() {
    let scene = scene_file(
        "light.toml",
        PAPER
            .replace("coefficient = 0.181", "coefficient = 0.05")
            .as_bytes(),
    );
    let args = [
        "response",
        path(&scene),
        "--amplitude",
        "6000",
        "--frequencies",
        "23.36:23.40:3",
    ];
    let out = dea(&args);
    let v = json(&out);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let failed: Vec<&serde_json::Value> = points
        .iter()
        .filter(|p| p.get("failure").is_some())
        .collect();
    assert!(!failed.is_empty(), "{v}");
    for p in failed {
        let kind = p["failure"]["kind"].as_str().unwrap();
        assert!(
            [
                "lower-frame",
                "upper-frame",
                "no-orbit",
                "loss-of-tension",
                "electrical-breakdown"
            ]
            .contains(&kind)
        );
        assert!(p.get("amplitude").is_none());
    }
    let mut args = args.to_vec();
    args.push("--csv");
    let csv = String::from_utf8(dea(&args).stdout).unwrap();
    assert!(csv.starts_with("frequency,amplitude,mean,stable,failure\n"));
    assert!(csv.lines().skip(1).any(|l| l.ends_with("frame")), "{csv}");
}

/// `dea envelope`: one point per frequency with its limit; bad ranges are exit 2 naming the
/// argument.
#[test]
fn envelope_names_the_limit_at_each_frequency() {
    let p = scene_file("paper-envelope.toml", PAPER.as_bytes());
    let v = json(&dea(&["envelope", path(&p), "--frequencies", "20:26:3"]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let known = [
        "loss-of-tension",
        "electrical-breakdown",
        "lower-frame",
        "upper-frame",
        "unstable",
        "fold",
        "static-failure",
        "search-bound",
    ];
    for q in points {
        assert!(known.contains(&q["limit"].as_str().unwrap()), "{q}");
        let a = q["amplitude_limit"].as_f64().unwrap();
        // Past the static failure voltage (12.51 kV) where the orbit stays inside every limit.
        assert!(a > 0.0 && a < 4.0 * 12.51e3, "{q}");
        assert!(q["stroke"].as_f64().unwrap() > 0.0);
    }
    for (range, needle) in [
        ("26:20:3", "frequencies"),
        ("0:20:3", "frequencies"),
        ("1:2", "--frequencies"),
    ] {
        let out = dea(&["envelope", path(&p), "--frequencies", range]);
        assert_input_error(&out, needle);
    }
}

/// `dea bifurcation`: the paper's 2 kV orbit is period 1 with a negative exponent; bad input
/// is exit 2 naming the argument.
#[test]
fn bifurcation_reports_period_and_exponent() {
    let p = scene_file("paper-bifurcation.toml", PAPER.as_bytes());
    let v = json(&dea(&[
        "bifurcation",
        path(&p),
        "--frequency",
        "24.1",
        "--amplitudes",
        "1000:2000:2",
        "--points",
        "10",
    ]));
    for q in v["points"].as_array().unwrap() {
        assert_eq!(q["period"], 1, "{q}");
        assert!(q["lyapunov"].as_f64().unwrap() < 0.0);
        assert_eq!(q["section"].as_array().unwrap().len(), 10);
    }
    for (args, needle) in [
        (
            vec!["--frequency", "0", "--amplitudes", "1:2:2"],
            "frequency",
        ),
        (
            vec!["--frequency", "24", "--amplitudes", "1:2"],
            "--amplitudes",
        ),
        (
            vec![
                "--frequency",
                "24",
                "--amplitudes",
                "1:2:2",
                "--points",
                "0",
            ],
            "points",
        ),
    ] {
        let mut a = vec!["bifurcation", path(&p)];
        a.extend(args);
        assert_input_error(&dea(&a), needle);
    }
}

/// The drive commands take Φac, Φdc and f from the scene's `[drive]` where a flag is absent,
/// a flag overrides it, and with neither a needed value is exit 2 naming the flag and the key.
#[test]
fn the_drive_commands_default_to_the_scenes_drive() {
    let design = PAPER.split("[[study]]").next().unwrap();
    let with = design.replace(
        "[drive]\namplitude = 2000.0",
        "[drive]\namplitude = 1500.0\nbias = 500.0\nfrequency = 24.0",
    );
    assert_ne!(with, design, "the paper scene's [drive] table moved");
    let scene = scene_file("drive.toml", with.as_bytes());
    let bare = scene_file(
        "no-drive.toml",
        design.replace("[drive]\namplitude = 2000.0", "").as_bytes(),
    );
    let s = path(&scene);
    let same = |a: &[&str], b: &[&str]| {
        let (x, y) = (dea(a), dea(b));
        assert_eq!(json(&x), json(&y), "{a:?} against {b:?}");
    };
    same(
        &["response", s, "--frequencies", "20:24:3"],
        &[
            "response",
            s,
            "--frequencies",
            "20:24:3",
            "--amplitude",
            "1500",
            "--bias",
            "500",
        ],
    );
    same(
        &["simulate", s, "--duration", "0.05", "--sample-rate", "200"],
        &[
            "simulate",
            s,
            "--duration",
            "0.05",
            "--sample-rate",
            "200",
            "--amplitude",
            "1500",
            "--frequency",
            "24",
            "--bias",
            "500",
        ],
    );
    same(
        &["envelope", s, "--frequencies", "20:30:2"],
        &["envelope", s, "--frequencies", "20:30:2", "--bias", "500"],
    );
    same(
        &[
            "bifurcation",
            s,
            "--amplitudes",
            "1000:1500:2",
            "--points",
            "4",
        ],
        &[
            "bifurcation",
            s,
            "--amplitudes",
            "1000:1500:2",
            "--points",
            "4",
            "--frequency",
            "24",
            "--bias",
            "500",
        ],
    );
    same(
        &[
            "branch",
            s,
            "--parameter",
            "amplitude",
            "--from",
            "1000",
            "--to",
            "1200",
        ],
        &[
            "branch",
            s,
            "--parameter",
            "amplitude",
            "--from",
            "1000",
            "--to",
            "1200",
            "--frequency",
            "24",
            "--bias",
            "500",
        ],
    );
    same(
        &[
            "sweep",
            s,
            "--start",
            "20",
            "--rate",
            "10",
            "--duration",
            "0.2",
            "--sample-rate",
            "500",
        ],
        &[
            "sweep",
            s,
            "--start",
            "20",
            "--rate",
            "10",
            "--duration",
            "0.2",
            "--sample-rate",
            "500",
            "--amplitude",
            "1500",
            "--bias",
            "500",
        ],
    );
    // A flag overrides the scene.
    let over = json(&dea(&[
        "response",
        s,
        "--frequencies",
        "24:24:1",
        "--amplitude",
        "1000",
    ]));
    let at = json(&dea(&["response", s, "--frequencies", "24:24:1"]));
    assert_ne!(over["points"][0]["amplitude"], at["points"][0]["amplitude"]);
    // Neither: exit 2 naming both; Φdc alone has a default, 0 V.
    let b = path(&bare);
    assert_input_error(
        &dea(&["response", b, "--frequencies", "20:24:3"]),
        "--amplitude: give it, or drive.amplitude",
    );
    assert_input_error(
        &dea(&[
            "simulate",
            b,
            "--amplitude",
            "100",
            "--duration",
            "0.1",
            "--sample-rate",
            "10",
        ]),
        "--frequency: give it, or drive.frequency",
    );
    assert_input_error(
        &dea(&["branch", b, "--from", "20", "--to", "24"]),
        "--amplitude: give it, or drive.amplitude",
    );
    json(&dea(&["envelope", b, "--frequencies", "20:30:2"]));
}
