//! `dea optimise`: the contract's JSON and its refusals (exit 2 for a bad box or key, exit 1
//! for a margin no design of the box meets).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use crate::common;

use common::dea;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper.toml");

fn run(extra: &[&str]) -> (Option<i32>, String, String) {
    let mut a = vec![
        "optimise",
        SCENE,
        "--objective",
        "static-stroke",
        "--voltage",
        "3000",
    ];
    a.extend(extra);
    let out = dea(&a);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn the_best_design_under_a_margin_with_the_contract_fields() {
    let (code, out, err) = run(&[
        "--vary",
        "actuator.frame_radius=0.02:0.05",
        "--vary",
        "actuator.support_length=0.02:0.04",
        "--margin",
        "4.5",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(
        v["parameters"]["actuator.frame_radius"].as_f64().is_some(),
        "{v}"
    );
    assert!(
        v["parameters"]["actuator.support_length"]
            .as_f64()
            .is_some(),
        "{v}"
    );
    assert!(v["objective"].as_f64().unwrap() > 0.0, "{v}");
    assert!(
        v["critical_voltage"].as_f64().unwrap() >= 13.5e3 * (1.0 - 1e-9),
        "{v}"
    );
    assert_eq!(v["margin_active"], true, "{v}");
    assert!(v["evaluations"].as_u64().unwrap() > 0, "{v}");
}

#[test]
fn refusals_name_what_is_wrong() {
    for (extra, code, needle) in [
        (
            &["--vary", "actuator.frame_radius=0.05:0.02"][..],
            2,
            "LO < HI",
        ),
        (&["--vary", "actuator.frame_radius"], 2, "KEY=LO:HI"),
        (&["--vary", "actuator.nothing=0:1"], 2, "actuator.nothing"),
        (
            &[
                "--vary",
                "actuator.frame_radius=0.02:0.05",
                "--margin",
                "100",
            ],
            1,
            "margin",
        ),
    ] {
        let (got, _, err) = run(extra);
        assert_eq!(got, Some(code), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    let out = dea(&[
        "optimise",
        SCENE,
        "--objective",
        "natural-frequency",
        "--vary",
        "actuator.support_length=0.02:0.04",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--target"));
}
