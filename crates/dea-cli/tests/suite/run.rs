//! `dea run`: every study of a scene, written to a directory whole or not at all; bad studies
//! refused before any work with one line naming the key path; interrupted runs that leave the
//! previous complete run or the new one.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used, missing_docs)]

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use proptest::prelude::*;

use crate::common;

use common::dea;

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
[drive]
amplitude = 2000.0
"#;

/// The two studies of the issue's contract.
const CONTRACT: &str = r#"
[[study]]
name = "curve"
kind = "static-curve"
voltages = "0:6000:7"

[[study]]
name = "modes"
kind = "failure-map"
x = { key = "actuator.frame_radius", values = "0.02:0.04:5" }
y = { key = "actuator.support_length", values = "0.015:0.03:4" }
"#;

fn write_scene(dir: &Path, name: &str, studies: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, format!("{DESIGN}{studies}")).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn the_contract_studies_write_their_tables_charts_report_and_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write_scene(tmp.path(), "s.toml", CONTRACT);
    let out = tmp.path().join("out");
    let r = dea(&["run", s(&scene), "--out", s(&out)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
    assert!(curve.starts_with("voltage,position,displacement,"));
    assert_eq!(curve.lines().count(), 8);
    // The same numbers as `dea static --csv`, column for column.
    let st = dea(&["static", s(&scene), "--voltages", "0:6000:7", "--csv"]);
    let direct = String::from_utf8(st.stdout).unwrap();
    for (a, b) in curve.lines().skip(1).zip(direct.lines().skip(1)) {
        let a: Vec<f64> = a.split(',').take(6).map(|x| x.parse().unwrap()).collect();
        let b: Vec<f64> = b.split(',').take(6).map(|x| x.parse().unwrap()).collect();
        assert_eq!(a, b);
    }
    let modes = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    let mut lines = modes.lines();
    assert_eq!(
        lines.next(),
        Some("actuator.frame_radius,actuator.support_length,mode,voltage,displacement")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 20);
    let known = [
        "loss-of-tension",
        "electrical-breakdown",
        "pull-in",
        "none",
        "invalid-design",
    ];
    for r in &rows {
        let mode = r.split(',').nth(2).unwrap();
        assert!(known.contains(&mode), "{r}");
    }
    let files = names(&out);
    for f in [
        "curve.svg",
        "modes.svg",
        "report.md",
        "summary.json",
        ".dea-run",
    ] {
        assert!(files.contains(f), "{f} missing from {files:?}");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["curve"]["failure"]["voltage"].as_f64().unwrap() > 6000.0);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("![") && report.contains("modes.svg"));
    // --only runs one study, and a second run replaces the first whole.
    let r = dea(&["run", s(&scene), "--out", s(&out), "--only", "curve"]);
    assert!(r.status.success());
    assert!(!names(&out).contains("modes.csv"));
    // The same numbers with one thread or two.
    let one = tmp.path().join("one");
    let r = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(["run", s(&scene), "--out", s(&one)])
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(r.status.success());
    assert_eq!(
        std::fs::read(one.join("modes.csv")).unwrap(),
        modes.as_bytes()
    );
}

#[test]
fn refused_scenes_and_outputs_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "[[study]]\nname = \"a\"\nkind = \"rainbow\"\n",
            "study[0].kind",
        ),
        (
            "[[study]]\nname = \"a\"\nkind = \"static-curve\"\nvoltages = \"0:1:2\"\n[[study]]\nname = \"b\"\nkind = \"failure-map\"\nx = { key = \"actuator.frame_radius\", values = \"0.02:0.05:x\" }\ny = { key = \"actuator.thickness\", values = [1e-4] }\n",
            "study[1].x.values",
        ),
        (
            "[[study]]\nname = \"a\"\nkind = \"identify-damping\"\ndata = \"nowhere.csv\"\n",
            "study[0].data",
        ),
        (
            "[[study]]\nname = \"a\"\nkind = \"identify-damping\"\ndata = \"empty.csv\"\n",
            "study[0].data",
        ),
        (
            "[[study]]\nname = \"a\"\nkind = \"identify-damping\"\ndata = \"text.csv\"\n",
            "study[0].data",
        ),
        (
            "[[study]]\nname = \"a\"\nkind = \"identify-damping\"\ndata = \"unsorted.csv\"\n",
            "study[0].data",
        ),
    ];
    std::fs::write(tmp.path().join("empty.csv"), "").unwrap();
    std::fs::write(
        tmp.path().join("text.csv"),
        "frequency,amplitude\nabc,def\n",
    )
    .unwrap();
    std::fs::write(
        tmp.path().join("unsorted.csv"),
        "frequency,amplitude\n24,1e-4\n22,1e-4\n23,1e-4\n",
    )
    .unwrap();
    for (i, (studies, key)) in cases.iter().enumerate() {
        let scene = write_scene(tmp.path(), &format!("bad{i}.toml"), studies);
        let out = tmp.path().join(format!("out{i}"));
        let r = dea(&["run", s(&scene), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(key), "{key} not in {err}");
        assert!(!out.exists(), "{} was written", out.display());
    }
    // An --only that names no study, and an --out that holds someone's files.
    let scene = write_scene(tmp.path(), "good.toml", CONTRACT);
    let r = dea(&[
        "run",
        s(&scene),
        "--out",
        s(&tmp.path().join("x")),
        "--only",
        "nope",
    ]);
    assert_eq!(r.status.code(), Some(2));
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep me").unwrap();
    let r = dea(&["run", s(&scene), "--out", s(&mine)]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("not a dea run"));
    assert_eq!(names(&mine), BTreeSet::from(["notes.txt".to_string()]));
}

#[test]
fn a_failed_study_writes_nothing_or_with_keep_going_the_rest() {
    let tmp = tempfile::tempdir().unwrap();
    // A transient at 6 kV with little damping reaches the frame: no answer at all.
    let studies = format!(
        "{CONTRACT}\n[[study]]\nname = \"hit\"\nkind = \"transient\"\namplitude = 6000.0\nfrequency = 23.38\n\
         periods = 80\nsamples_per_period = 10\nset = {{ \"damping.coefficient\" = 0.05 }}\n"
    );
    let scene = write_scene(tmp.path(), "s.toml", &studies);
    let out = tmp.path().join("out");
    let r = dea(&["run", s(&scene), "--out", s(&out)]);
    assert_eq!(
        r.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(!out.exists());
    let r = dea(&["run", s(&scene), "--out", s(&out), "--keep-going"]);
    assert_eq!(r.status.code(), Some(1));
    let files = names(&out);
    assert!(files.contains("curve.csv") && files.contains("modes.csv"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## hit (failed)"), "{report}");
}

/// Study tables with one value replaced by junk, one key dropped or one key added.
fn mutated_study() -> impl Strategy<Value = String> {
    let studies = vec![
        "name = \"a\"\nkind = \"static-curve\"\nvoltages = \"0:4000:5\"",
        "name = \"a\"\nkind = \"design-map\"\nvoltage = 2000.0\nx = { key = \"actuator.frame_radius\", values = [0.02, 0.04] }\ny = { key = \"actuator.active_prestretch\", values = \"1:2:2\" }",
        "name = \"a\"\nkind = \"failure-map\"\nx = { key = \"actuator.support_length\", values = [0.02, 0.03] }\ny = { key = \"material.shear_modulus\", values = [1e5, 6e5] }",
        "name = \"a\"\nkind = \"parameter-study\"\nparameter = \"actuator.thickness\"\nvalues = [1e-4, 2e-4]\nvoltage = 1000.0\nreport = [\"displacement\", \"failure\"]",
        "name = \"a\"\nkind = \"natural-frequency\"\nbiases = [0.0, 1000.0]",
        "name = \"a\"\nkind = \"frequency-response\"\nfrequencies = [20.0, 23.0, 26.0]",
        "name = \"a\"\nkind = \"transient\"\nfrequency = 24.1\nperiods = 3\nsamples_per_period = 5",
        "name = \"a\"\nkind = \"swept-sine\"\nstart = 20.0\nrate = 2.0\nduration = 1.0\nsample_rate = 200.0",
        "name = \"a\"\nkind = \"identify-damping\"\ndegree = 0\ndata = [[23.5, 8e-4]]",
        "name = \"a\"\nkind = \"resonance-study\"\nparameter = \"actuator.frame_radius\"\nvalues = [0.03, 0.035]\nfrequencies = [22.0, 24.0]",
    ];
    let junk = vec![
        "-1",
        "0",
        "nan",
        "inf",
        "1e300",
        "\"text\"",
        "[]",
        "\"1:2\"",
        "\"0:1:0\"",
        "[1.0, 2.0]",
        "{ key = \"actuator.mass\", values = [0.0] }",
        "\"rainbow\"",
        "true",
    ];
    (
        proptest::sample::select(studies),
        0..8usize,
        proptest::sample::select(junk),
        0..3u8,
    )
        .prop_map(|(study, line, junk, how)| {
            let mut lines: Vec<String> = study.lines().map(String::from).collect();
            let i = line % lines.len();
            match how {
                0 => {
                    let key = lines[i].split('=').next().unwrap_or("").trim().to_string();
                    lines[i] = format!("{key} = {junk}");
                }
                1 => {
                    lines.remove(i);
                }
                _ => lines.push(format!("extra = {junk}")),
            }
            lines.join("\n")
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48),
        ..ProptestConfig::default()
    })]
    #[test]
    fn mutated_studies_exit_0_1_or_2_and_write_nothing_on_2(study in mutated_study()) {
        let tmp = tempfile::tempdir().unwrap();
        let scene = write_scene(tmp.path(), "m.toml", &format!("\n[[study]]\n{study}\n"));
        let out = tmp.path().join("out");
        let r = dea(&["run", s(&scene), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&r.stderr);
        prop_assert!(!err.contains("panicked"), "{study}\n{err}");
        let code = r.status.code();
        prop_assert!(matches!(code, Some(0..=2)), "{code:?} {study}\n{err}");
        if code == Some(2) {
            prop_assert!(!out.exists(), "written on a refusal: {study}");
            prop_assert_eq!(err.trim_end().lines().count(), 1, "{}", err);
        }
        if code == Some(0) {
            prop_assert!(out.join("summary.json").is_file());
        }
    }
}

/// A run long enough to interrupt: a long swept sine and a map, many output files.
const LONG: &str = r#"
[[study]]
name = "sweep"
kind = "swept-sine"
start = 5.0
rate = 0.5
duration = 60.0
sample_rate = 2000.0

[[study]]
name = "modes"
kind = "failure-map"
x = { key = "actuator.frame_radius", values = "0.02:0.05:12" }
y = { key = "actuator.support_length", values = "0.015:0.04:12" }
"#;

/// `dea run` killed with `signal` at spread points of its life: the directory holds the
/// previous complete run or the new complete run, never a mix, and (for SIGTERM) no temporary
/// directory is left beside it.
fn interrupted(signal: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let old_scene = write_scene(tmp.path(), "old.toml", CONTRACT);
    let new_scene = write_scene(tmp.path(), "new.toml", LONG);
    // The new run's files, from one run to the end.
    let reference = tmp.path().join("reference");
    let start = Instant::now();
    assert!(
        dea(&["run", s(&new_scene), "--out", s(&reference)])
            .status
            .success()
    );
    let life = start.elapsed();
    let new_files = names(&reference);
    let out = tmp.path().join("out");
    assert!(
        dea(&["run", s(&old_scene), "--out", s(&out)])
            .status
            .success()
    );
    let old_files = names(&out);
    let mut seen = BTreeSet::new();
    for k in 0..10u32 {
        let child = Command::new(env!("CARGO_BIN_EXE_dea"))
            .args(["run", s(&new_scene), "--out", s(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // From early in the computation to past the end of writing.
        std::thread::sleep(life.mul_f64(0.2 + 0.1 * f64::from(k)));
        let _ = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        let status = child.wait_with_output().unwrap().status;
        let now = names(&out);
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        if now == old_files {
            assert!(summary.get("curve").is_some());
            seen.insert("previous");
        } else {
            assert_eq!(
                now, new_files,
                "a mix after {signal} at step {k} ({status:?})"
            );
            assert!(summary.get("sweep").is_some());
            seen.insert("new");
            // Start the next trial from the previous run again.
            assert!(
                dea(&["run", s(&old_scene), "--out", s(&out)])
                    .status
                    .success()
            );
        }
        if signal == "-TERM" {
            let left: Vec<String> = names(tmp.path())
                .into_iter()
                .filter(|n| n.ends_with(".tmp"))
                .collect();
            assert!(left.is_empty(), "left behind after SIGTERM: {left:?}");
        }
    }
    eprintln!("{signal}: a run of {life:?}; outcomes seen: {seen:?}");
}

#[test]
fn an_interrupted_run_leaves_the_previous_run_or_the_new_one_after_sigterm() {
    interrupted("-TERM");
}

#[test]
fn an_interrupted_run_leaves_the_previous_run_or_the_new_one_after_sigkill() {
    interrupted("-KILL");
}

/// The repository root (the examples' scene paths are relative to it).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Whether two CSV cells agree: numbers to 1e-6 relative (or 1e-12 of the column's scale),
/// text exactly.
fn same_cell(a: &str, b: &str, scale: f64) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= 1e-6 * x.abs().max(y.abs()) + 1e-12 * scale,
        _ => a == b,
    }
}

fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => same_cell(&x.to_string(), &y.to_string(), 0.0),
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(v, w)| same_json(v, w))
        }
        _ => a == b,
    }
}

/// Each example scene runs, and gives the numbers of its committed run in docs/examples
/// (regenerate with `dea run scenes/NAME.toml --out docs/examples/NAME`).
#[test]
fn example_scenes_reproduce_their_committed_runs() {
    let tmp = tempfile::tempdir().unwrap();
    for name in [
        "vhb-4910",
        "silicone",
        "large-drives",
        "design",
        "vhb-4910-viscoelastic",
        "paper-viscoelastic",
        "paper-membrane",
        "paper-electrical",
        "paper-circuit",
    ] {
        let out = tmp.path().join(name);
        let r = Command::new(env!("CARGO_BIN_EXE_dea"))
            .current_dir(root())
            .args(["run", &format!("scenes/{name}.toml"), "--out", s(&out)])
            .output()
            .unwrap();
        assert!(
            r.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let committed = root().join("docs/examples").join(name);
        assert_eq!(names(&out), names(&committed), "{name}: the files differ");
        let json = |d: &Path| -> serde_json::Value {
            serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap()
        };
        assert!(
            same_json(&json(&out), &json(&committed)),
            "{name}: summary.json differs"
        );
        for f in names(&committed).iter().filter(|f| f.ends_with(".csv")) {
            let a = std::fs::read_to_string(committed.join(f)).unwrap();
            let b = std::fs::read_to_string(out.join(f)).unwrap();
            let rows = |t: &str| -> Vec<Vec<String>> {
                t.lines()
                    .map(|l| l.split(',').map(String::from).collect())
                    .collect()
            };
            let (ra, rb) = (rows(&a), rows(&b));
            assert_eq!(ra.len(), rb.len(), "{name}/{f}: rows");
            assert_eq!(ra[0], rb[0], "{name}/{f}: header");
            let cols = ra[0].len();
            let scale: Vec<f64> = (0..cols)
                .map(|c| {
                    ra[1..]
                        .iter()
                        .filter_map(|r| r.get(c)?.parse::<f64>().ok())
                        .fold(0.0, |m: f64, x| m.max(x.abs()))
                })
                .collect();
            for (i, (x, y)) in ra.iter().zip(&rb).enumerate().skip(1) {
                let ok = x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .enumerate()
                        .all(|(c, (p, q))| same_cell(p, q, scale[c]));
                assert!(
                    ok,
                    "{name}/{f} row {}: committed {x:?}, computed {y:?}",
                    i + 1
                );
            }
        }
    }
}
