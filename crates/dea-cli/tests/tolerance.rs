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

mod common;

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
