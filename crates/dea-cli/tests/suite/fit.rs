//! `dea fit`: the contract's JSON, the CSV of data beside the fit, and its refusals (exit 1
//! for parameters the data cannot tell apart, naming them; exit 2 for bad data or keys).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use crate::common;

use common::{PAPER, dea};

fn file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dea-fit-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A static curve of the paper's design with a modulus of 700 kPa (exact, no noise but the
/// printing's).
fn static_csv() -> String {
    let truth = file(
        "truth.toml",
        &PAPER.replace(
            "preset = \"oppo-band-8003\"",
            "preset = \"oppo-band-8003\"\nshear_modulus = 700e3",
        ),
    );
    let out = dea(&[
        "static",
        truth.to_str().unwrap(),
        "--voltages",
        "500:6000:12",
        "--csv",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut csv = String::from("voltage,displacement\n");
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        csv.push_str(&format!("{},{}\n", c[0], c[2]));
    }
    csv
}

#[test]
fn a_static_fit_gives_the_modulus_back_with_the_contract_fields() {
    let scene = file("paper.toml", PAPER);
    let data = file("static.csv", &static_csv());
    let args = [
        "fit",
        scene.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--parameters",
        "material.shear_modulus",
    ];
    let out = dea(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &v["parameters"]["material.shear_modulus"];
    let (value, error) = (
        p["value"].as_f64().unwrap(),
        p["std_error"].as_f64().unwrap(),
    );
    assert!((value / 700e3 - 1.0).abs() < 1e-6, "{v}");
    assert!((0.0..1.0).contains(&error), "{v}");
    for key in ["residual_rms", "condition_number"] {
        assert!(v[key].as_f64().is_some(), "{key}: {v}");
    }
    assert_eq!(v["correlation"][0][0].as_f64(), Some(1.0));
    let mut with_csv = args.to_vec();
    with_csv.push("--csv");
    let csv = String::from_utf8(dea(&with_csv).stdout).unwrap();
    assert!(
        csv.starts_with("voltage,displacement,fitted_displacement\n"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 13);
}

#[test]
fn refusals_name_what_is_wrong() {
    let scene = file("paper-refusals.toml", PAPER);
    let data = file("static-refusals.csv", &static_csv());
    let run = |data: &std::path::Path, keys: &str, extra: &[&str]| {
        let mut a = vec![
            "fit",
            scene.to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
            "--parameters",
            keys,
        ];
        a.extend(extra);
        let out = dea(&a);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (code, err) = run(
        &data,
        "material.shear_modulus,material.relative_permittivity",
        &[],
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("material.shear_modulus") && err.contains("material.relative_permittivity"),
        "{err}"
    );
    for (text, keys, extra, needle) in [
        ("", "material.shear_modulus", &[][..], "empty"),
        (
            "voltage,displacement\n1,abc\n",
            "material.shear_modulus",
            &[],
            "two numbers",
        ),
        (
            "voltage,displacement\n2,1e-6\n1,1e-6\n2.5,1e-6\n",
            "material.shear_modulus",
            &[],
            "sorted",
        ),
        (
            "force,displacement\n1,1e-6\n2,1e-6\n",
            "material.shear_modulus",
            &[],
            "header",
        ),
        (
            "frequency,amplitude\n20,1e-4\n21,1e-4\n",
            "damping.coefficient",
            &[],
            "--amplitude",
        ),
    ] {
        let d = file("bad.csv", text);
        let (code, err) = run(&d, keys, extra);
        assert_eq!(code, Some(2), "{text:?}: {err}");
        assert!(err.contains(needle), "{text:?}: {err}");
    }
    let (code, err) = run(&data, "material.nothing", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("material.nothing"), "{err}");
}
