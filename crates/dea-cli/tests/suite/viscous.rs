//! Viscoelastic films through `dea`: `creep`, `modes` and `response` on a scene with
//! `[[material.branch]]` tables give the library's answers with their contract fields, bad
//! branches are exit 2 naming the key, and the analyses that have only the elastic model
//! refuse a viscous scene rather than drop its branches.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use crate::common;

use common::{PAPER, dea};

/// The paper's design (without its studies) with `branches` appended to `[material]`.
fn scene(branches: &str) -> std::path::PathBuf {
    let design = PAPER.split("[[study]]").next().unwrap();
    let text = design.replace("[damping]", &format!("{branches}\n[damping]"));
    let dir = std::env::temp_dir().join(format!("dea-viscous-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    let p = dir.join(format!("s{n}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

const ONE: &str = "[[material.branch]]\nshear_modulus = 300e3\nrelaxation_time = 0.05\n";

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn creep_modes_and_response_answer_with_their_fields() {
    let p = scene(ONE);
    let s = p.to_str().unwrap();
    let c = json(&dea(&[
        "creep",
        s,
        "--voltage",
        "3000",
        "--duration",
        "2",
        "--sample-rate",
        "100",
    ]));
    let (i, r, f) = (
        c["instantaneous_position"].as_f64().unwrap(),
        c["relaxed_position"].as_f64().unwrap(),
        c["final_position"].as_f64().unwrap(),
    );
    // τ = 0.05 s: after 2 s (40 τ, and a dozen ring-down times) the block is at the relaxed end.
    assert!(i < r && (f - r).abs() < 1e-4 * (r - i), "{c}");
    assert_eq!(c["samples"], 201);
    let m = json(&dea(&["modes", s]));
    assert!(m["frequency"].as_f64().unwrap() > 0.0);
    assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
    assert_eq!(m["real_modes"].as_array().unwrap().len(), 4);
    let resp = json(&dea(&[
        "response",
        s,
        "--amplitude",
        "2000",
        "--frequencies",
        "22:28:4",
    ]));
    assert_eq!(resp["method"], "harmonic-balance-8");
    let points = resp["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    assert!(
        points
            .iter()
            .all(|p| p["amplitude"].as_f64().unwrap() > 0.0)
    );
    assert!(resp["resonance"]["frequency"].as_f64().is_some());
    // To a tolerance: every point within it of shooting at tight settings, with its estimate.
    let amplitudes = |extra: &[&str]| -> Vec<serde_json::Value> {
        let mut args = vec![
            "response",
            s,
            "--amplitude",
            "2000",
            "--frequencies",
            "22:28:4",
        ];
        args.extend(extra);
        json(&dea(&args))["points"].as_array().unwrap().clone()
    };
    let reference = amplitudes(&["--method", "shooting"]);
    let accurate = amplitudes(&["--tolerance", "1e-6"]);
    for (p, q) in accurate.iter().zip(&reference) {
        let (a, b) = (
            p["amplitude"].as_f64().unwrap(),
            q["amplitude"].as_f64().unwrap(),
        );
        assert!((a / b - 1.0).abs() < 1e-6, "{p} against {q}");
        let estimate = p["error_estimate"].as_f64().unwrap();
        assert!(estimate > 0.0 && estimate <= 1e-6, "{p}");
        assert!(p["chosen"]["method"].as_str().is_some(), "{p}");
    }
    // Below the floor double precision delivers: exit 2, naming the flag and the floor.
    let out = dea(&[
        "response",
        s,
        "--amplitude",
        "2000",
        "--frequencies",
        "22:28:4",
        "--tolerance",
        "1e-14",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tolerance"));
}

#[test]
fn bad_branches_are_exit_2_naming_the_key() {
    for (branch, key) in [
        (
            "[[material.branch]]\nshear_modulus = 3e5\nrelaxation_time = 0.0\n",
            "material.branch[0].relaxation_time",
        ),
        (
            "[[material.branch]]\nshear_modulus = 3e5\nrelaxation_time = -1.0\n",
            "material.branch[0].relaxation_time",
        ),
        (
            "[[material.branch]]\nshear_modulus = -3e5\nrelaxation_time = 1.0\n",
            "material.branch[0].shear_modulus",
        ),
        (
            "[[material.branch]]\nshear_modulus = 3e5\nlimiting_stretch = 0.0\nrelaxation_time = 1.0\n",
            "material.branch[0].limiting_stretch",
        ),
        (
            "[[material.branch]]\nshear_modulus = 3e5\n",
            "material.branch[0].relaxation_time",
        ),
        (
            &format!("{ONE}[[material.branch]]\nrelaxation_time = 1.0\n"),
            "material.branch[1].shear_modulus",
        ),
    ] {
        let p = scene(branch);
        let out = dea(&["modes", p.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{branch}: {err}");
        assert!(err.contains(key), "{branch}: {err}");
    }
}

#[test]
fn elastic_only_analyses_refuse_a_viscous_scene_and_elastic_scenes_refuse_viscous_ones() {
    let p = scene(ONE);
    let s = p.to_str().unwrap();
    for args in [
        vec!["natural-frequency", s],
        vec![
            "simulate",
            s,
            "--amplitude",
            "2000",
            "--frequency",
            "24",
            "--duration",
            "0.1",
            "--sample-rate",
            "100",
        ],
    ] {
        let out = dea(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("material.branch"),
            "{args:?}"
        );
    }
    // The static analyses are the relaxed limit: the elastic film's numbers.
    let elastic = scene("");
    let mut a = json(&dea(&["failure", s]));
    let b = json(&dea(&["failure", elastic.to_str().unwrap()]));
    // The instantaneous film (branches frozen) is stiffer: its failure needs more voltage.
    let frozen = a["instantaneous"]["voltage"].as_f64().unwrap();
    assert!(frozen > b["voltage"].as_f64().unwrap(), "{a}");
    a.as_object_mut().unwrap().remove("instantaneous");
    assert_eq!(a, b);
    // An elastic scene has no creep.
    let out = dea(&[
        "creep",
        elastic.to_str().unwrap(),
        "--voltage",
        "1000",
        "--duration",
        "1",
        "--sample-rate",
        "10",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("material.branch"));
}
