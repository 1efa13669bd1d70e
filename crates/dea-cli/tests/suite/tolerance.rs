//! `dea simulate --tolerance`: D within the tolerance of a far tighter run, with the settings
//! used and the estimate in `accuracy`; a tolerance that is not a finite positive length, or
//! below the floor of double precision, is exit 2 naming it.
// The tolerance comes back as it went in: exact comparison is right.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    missing_docs
)]

use crate::common;

use common::{PAPER, dea};

fn scene(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dea-tolerance-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn displacement(v: &serde_json::Value) -> Vec<f64> {
    v["displacement"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn a_transient_to_a_tolerance_meets_it_and_says_how() {
    let paper = scene("paper.toml", PAPER);
    let tight = scene(
        "tight.toml",
        &PAPER
            .replace("rtol = 1e-8", "rtol = 1e-13")
            .replace("atol = 1e-12", "atol = 1e-15"),
    );
    let args = [
        "--amplitude",
        "2000",
        "--frequency",
        "24.1",
        "--duration",
        "1",
        "--sample-rate",
        "500",
    ];
    let run = |p: &std::path::Path, extra: &[&str]| {
        let mut a = vec!["simulate", p.to_str().unwrap()];
        a.extend(args);
        a.extend(extra);
        let out = dea(&a);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let reference = displacement(&run(&tight, &[]));
    for tolerance in [1e-7, 1e-9, 1e-11] {
        let v = run(&paper, &["--tolerance", &tolerance.to_string()]);
        let acc = &v["accuracy"];
        assert_eq!(acc["tolerance"].as_f64().unwrap(), tolerance);
        let estimate = acc["error_estimate"].as_f64().unwrap();
        assert!(estimate <= tolerance, "{acc}");
        let truth = displacement(&v)
            .iter()
            .zip(&reference)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(truth <= tolerance, "true error {truth} against {tolerance}");
        assert!(
            estimate >= truth / 3.0,
            "estimate {estimate} against true error {truth}"
        );
        assert!(acc["rtol"].as_f64().unwrap() > 0.0 && acc["method"] == "tsit45");
    }
    // Without --tolerance, no accuracy block.
    assert!(run(&paper, &[]).get("accuracy").is_none());
}

#[test]
fn bad_tolerances_are_exit_2_naming_it() {
    let paper = scene("bad.toml", PAPER);
    for (t, needle) in [
        ("-1", "--tolerance"),
        ("0", "--tolerance"),
        ("nan", "--tolerance"),
        ("inf", "--tolerance"),
        ("1e-17", "1e-13 L0"),
    ] {
        let out = dea(&[
            "simulate",
            paper.to_str().unwrap(),
            "--amplitude",
            "2000",
            "--frequency",
            "24.1",
            "--duration",
            "0.1",
            "--sample-rate",
            "100",
            "--tolerance",
            t,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{t}: {err}");
        assert!(
            err.contains(needle) && err.contains("tolerance"),
            "{t}: {err}"
        );
    }
}

fn response(p: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "response",
        p.to_str().unwrap(),
        "--amplitude",
        "2000",
        "--frequencies",
        "20:28:9",
    ];
    a.extend(extra);
    dea(&a)
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn points(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[key].as_f64().unwrap())
        .collect()
}

#[test]
fn a_response_to_a_tolerance_meets_it_at_every_point_and_says_how() {
    let paper = scene("response.toml", PAPER);
    let tight = scene(
        "response-tight.toml",
        &PAPER
            .replace("rtol = 1e-8", "rtol = 1e-13")
            .replace("atol = 1e-12", "atol = 1e-16"),
    );
    let reference = json(&response(&tight, &["--method", "shooting"]));
    for tolerance in [1e-4, 1e-6, 1e-8] {
        let v = json(&response(&paper, &["--tolerance", &tolerance.to_string()]));
        let (amplitude, mean) = (points(&v, "amplitude"), points(&v, "mean"));
        let (want_a, want_m) = (points(&reference, "amplitude"), points(&reference, "mean"));
        for (i, p) in v["points"].as_array().unwrap().iter().enumerate() {
            assert_eq!(p["tolerance"].as_f64().unwrap(), tolerance);
            assert!(p["error_estimate"].as_f64().unwrap() <= tolerance, "{p}");
            assert!(p["chosen"]["method"].is_string(), "{p}");
            let truth = ((amplitude[i] - want_a[i]) / want_a[i])
                .abs()
                .max(((mean[i] - want_m[i]) / want_m[i]).abs());
            assert!(truth <= tolerance, "{tolerance}: point {i} off by {truth}");
        }
    }
    // The CSV carries the estimate and the method chosen.
    let csv = response(&paper, &["--tolerance", "1e-6", "--csv"]);
    let text = String::from_utf8(csv.stdout).unwrap();
    assert!(
        text.starts_with("frequency,amplitude,mean,stable,error_estimate,method,failure\n"),
        "{text}"
    );
    assert!(
        text.lines().nth(1).unwrap().contains(",harmonic-balance-"),
        "{text}"
    );
    // Without a tolerance, neither.
    let v = json(&response(&paper, &[]));
    assert!(v["points"][0].get("error_estimate").is_none());
}

#[test]
fn the_scene_can_ask_for_a_tolerance_instead_of_solver_settings() {
    let base = PAPER
        .replace("rtol = 1e-8\n", "")
        .replace("atol = 1e-12\n", "");
    let with = scene(
        "with-tolerance.toml",
        &base.replace("[solver]\n", "[solver]\ntolerance = 1e-7\n"),
    );
    let v = json(&response(&with, &[]));
    for p in v["points"].as_array().unwrap() {
        assert_eq!(p["tolerance"].as_f64().unwrap(), 1e-7, "{p}");
        assert!(p["error_estimate"].as_f64().unwrap() <= 1e-7, "{p}");
    }
    // An explicit method wins over the scene's tolerance.
    let v = json(&response(&with, &["--harmonics", "8"]));
    assert!(v["points"][0].get("error_estimate").is_none());
    // A tolerance beside rtol is refused naming both.
    let both = scene(
        "both.toml",
        &PAPER.replace("[solver]\n", "[solver]\ntolerance = 1e-7\n"),
    );
    let out = response(&both, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("solver.rtol") && err.contains("solver.tolerance"),
        "{err}"
    );
}

#[test]
fn bad_response_tolerances_are_exit_2_naming_it() {
    let paper = scene("bad-response.toml", PAPER);
    for (extra, needle) in [
        (&["--tolerance", "-1"][..], "--tolerance"),
        (&["--tolerance", "0"], "--tolerance"),
        (&["--tolerance", "nan"], "--tolerance"),
        (&["--tolerance", "1e-12"], "1e-10"),
        (&["--tolerance", "1e-6", "--harmonics", "4"], "--harmonics"),
    ] {
        let out = response(&paper, extra);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains(needle) && err.contains("tolerance"),
            "{extra:?}: {err}"
        );
    }
}
