//! A scene's `[circuit]` from the command line: bad values exit 2 naming `circuit.KEY`, the
//! analyses that do not take a circuit yet refuse it by name rather than ignore it, and
//! `dea simulate` through a circuit is the library's `simulate_circuit`, number for number.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)]

use std::path::PathBuf;

use dea_dynamics::{Circuit, Drive, Sampling, SimulationOptions, simulate_circuit};
use dea_scene::Scene;

use crate::common::{PAPER, dea};

fn scene_file(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn with_circuit(table: &str) -> String {
    format!("{PAPER}\n[circuit]\n{table}\n")
}

/// Exit 2, one line on stderr that holds `needle`, nothing on stdout.
fn refused(out: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(out.stdout.is_empty());
    assert_eq!(err.trim_end().lines().count(), 1, "stderr: {err}");
    assert!(err.contains(needle), "{needle:?} not in: {err}");
}

#[test]
fn bad_circuit_values_exit_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (table, key) in [
        ("series_resistance = 0.0", "circuit.series_resistance"),
        ("series_resistance = -1e6", "circuit.series_resistance"),
        ("series_resistance = nan", "circuit.series_resistance"),
        ("series_resistance = inf", "circuit.series_resistance"),
        ("leakage_resistance = 1e9", "circuit.series_resistance"),
        (
            "series_resistance = 1e6\nleakage_resistance = 0.0",
            "circuit.leakage_resistance",
        ),
        (
            "series_resistance = 1e6\nleakage_resistance = -inf",
            "circuit.leakage_resistance",
        ),
        (
            "series_resistance = 1e6\ncurrent_limit = -1e-3",
            "circuit.current_limit",
        ),
        (
            "series_resistance = 1e6\ncurrent_limit = nan",
            "circuit.current_limit",
        ),
        (
            "series_resistance = 1e6\ninductance = 1.0",
            "circuit.inductance",
        ),
        (
            "series_resistance = \"10 MOhm\"",
            "circuit.series_resistance",
        ),
    ] {
        let p = scene_file(&dir, "bad.toml", &with_circuit(table));
        // Every command reads the whole scene, a static one too.
        for args in [
            vec!["failure", p.to_str().unwrap()],
            vec![
                "simulate",
                p.to_str().unwrap(),
                "--amplitude",
                "1000",
                "--frequency",
                "20",
                "--duration",
                "0.1",
                "--sample-rate",
                "100",
            ],
        ] {
            let out = dea(&args);
            refused(&out, key);
        }
    }
}

#[test]
fn a_membrane_with_a_circuit_is_refused_naming_the_shape() {
    let dir = tempfile::tempdir().unwrap();
    // A membrane's films have no capacitance in motion yet.
    let membrane = with_circuit("series_resistance = 1e7")
        .replace("[actuator]\n", "[actuator]\nshape = \"membrane\"\n");
    let m = scene_file(&dir, "rc-membrane.toml", &membrane);
    refused(&dea(&["failure", m.to_str().unwrap()]), "actuator.shape");
}

/// `dea branch` through a circuit is the library's `circuit_branch` by shooting; harmonic
/// balance (the default) is refused naming `method`.
#[test]
fn a_branch_through_a_circuit_is_the_librarys() {
    use dea_analysis::circuit::{CircuitBranchOptions, circuit_branch};
    use dea_analysis::continuation::shooting::DriveParameter;
    use dea_analysis::forcing::SineDrive;
    use dea_dynamics::SineVoltages;
    let dir = tempfile::tempdir().unwrap();
    let text = with_circuit("series_resistance = 1e7");
    let p = scene_file(&dir, "rc.toml", &text);
    let p = p.to_str().unwrap();
    let args = [
        "branch",
        p,
        "--from",
        "23",
        "--to",
        "24.5",
        "--amplitude",
        "2000",
    ];
    refused(&dea(&args), "method");
    let mut shooting = args.to_vec();
    shooting.extend(["--method", "shooting"]);
    let out = dea(&shooting);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let scene = Scene::from_toml(&text).unwrap();
    let (model, circuit) = scene.circuit_model().unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2000.0,
    })
    .unwrap();
    let options = CircuitBranchOptions {
        shooting: dea_analysis::shooting::ShootingOptions {
            solver: scene.solver().unwrap(),
            ..Default::default()
        },
        ..Default::default()
    };
    let b = circuit_branch(
        &model,
        &circuit,
        &drive,
        23.0,
        DriveParameter::Frequency,
        (23.0, 24.5),
        &options,
    )
    .unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), b.points.len());
    assert!(!points.is_empty());
    for (j, p) in points.iter().zip(&b.points) {
        assert_eq!(j["amplitude"].as_f64().unwrap(), p.orbit.amplitude);
        assert_eq!(j["parameter"].as_f64().unwrap(), p.parameter);
    }
    let r = b.resonance.unwrap();
    assert_eq!(
        json["resonance"]["frequency"].as_f64().unwrap(),
        r.frequency
    );
}

/// `dea envelope` through a circuit is the library's `circuit_envelope`, and says so; a
/// current limit is refused naming `circuit.current_limit`.
#[test]
fn the_envelope_through_a_circuit_is_the_librarys() {
    use dea_analysis::circuit::circuit_envelope;
    let dir = tempfile::tempdir().unwrap();
    let text = with_circuit("series_resistance = 1e7");
    let p = scene_file(&dir, "rc.toml", &text);
    let out = dea(&["envelope", p.to_str().unwrap(), "--frequencies", "30:30:1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["through_circuit"]["series_resistance"], 1e7);
    let (model, circuit) = Scene::from_toml(&text).unwrap().circuit_model().unwrap();
    let direct = circuit_envelope(&model, &circuit, 0.0, &[30.0], &Default::default()).unwrap();
    let d = direct[0].as_ref().unwrap();
    let point = &json["points"][0];
    assert_eq!(
        point["amplitude_limit"].as_f64().unwrap(),
        d.amplitude_limit
    );
    assert_eq!(point["limit"], d.limit.name());
    let limited = scene_file(
        &dir,
        "limited.toml",
        &with_circuit("series_resistance = 1e7\ncurrent_limit = 1e-4"),
    );
    refused(
        &dea(&[
            "envelope",
            limited.to_str().unwrap(),
            "--frequencies",
            "30:30:1",
        ]),
        "circuit.current_limit",
    );
}

#[test]
fn simulate_through_a_circuit_is_the_librarys_run() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        with_circuit("series_resistance = 1e7\nleakage_resistance = 1e9\ncurrent_limit = 1.2e-4");
    let p = scene_file(&dir, "rc.toml", &text);
    let out = dea(&[
        "simulate",
        p.to_str().unwrap(),
        "--amplitude",
        "2000",
        "--frequency",
        "24.1",
        "--duration",
        "0.2",
        "--sample-rate",
        "500",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let scene = Scene::from_toml(&text).unwrap();
    let model = scene.circuit_model().unwrap().0;
    let circuit = Circuit::new(1e7, Some(1e9), Some(1.2e-4)).unwrap();
    let run = simulate_circuit(
        &model,
        &circuit,
        &Drive::Sine {
            bias: 0.0,
            amplitude: 2000.0,
            frequency: 24.1,
        },
        &Sampling::Rate {
            rate: 500.0,
            duration: 0.2,
        },
        &SimulationOptions {
            solver: scene.solver().unwrap(),
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    let numbers = |key: &str| -> Vec<f64> {
        json[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    assert_eq!(numbers("time"), run.motion.time);
    assert_eq!(numbers("film_voltage"), run.film_voltage);
    assert_eq!(numbers("current"), run.current);
    assert_eq!(numbers("charge"), run.charge);
    // The limit holds the current: the drive's free current would reach 2000 V / 10 MOhm.
    assert!(!run.switches.is_empty());
    assert_eq!(
        json["circuit"]["switches"].as_array().unwrap().len(),
        run.switches.len()
    );
    let e = &json["circuit"]["energy"];
    assert_eq!(e["residual"].as_f64().unwrap(), run.energy.residual);
    assert!(run.energy.residual.abs() < 1e-7 * run.energy.delivered);
}

/// `dea characterise` through a circuit: the corner frequency at rest, and the cycle of the
/// library's orbit through the circuit, field for field.
#[test]
fn characterise_through_a_circuit_is_the_librarys_orbit() {
    use dea_analysis::circuit::circuit_orbit;
    use dea_analysis::forcing::{Sine, SineForcing};
    let dir = tempfile::tempdir().unwrap();
    let text = with_circuit("series_resistance = 1e7");
    let p = scene_file(&dir, "rc.toml", &text);
    let out = dea(&[
        "characterise",
        p.to_str().unwrap(),
        "--voltages",
        "0:2000:3",
        "--amplitude",
        "2000",
        "--frequency",
        "24.1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let scene = Scene::from_toml(&text).unwrap();
    let (model, circuit) = scene.circuit_model().unwrap();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    })
    .unwrap();
    let orbit = circuit_orbit(&model, &circuit, &forcing, None, &Default::default()).unwrap();
    let c = &json["cycle"];
    for (key, value) in [
        ("electrical_energy", orbit.cycle.electrical_energy),
        ("average_power", orbit.cycle.average_power),
        ("peak_current", orbit.cycle.peak_current),
        ("rms_current", orbit.cycle.rms_current),
        ("series_loss", orbit.cycle.series_loss),
        ("amplitude", orbit.amplitude),
    ] {
        assert_eq!(c[key].as_f64().unwrap(), value, "{key}");
    }
    assert_eq!(c["thd"].as_f64(), orbit.cycle.thd);
    let a = model.actuator();
    let c0 = a.capacitance(a.reference_position()).unwrap().capacitance;
    let corner = json["circuit"]["corner_frequency"].as_f64().unwrap();
    assert_eq!(corner, circuit.corner_frequency(c0));
    assert!((corner - 1.0 / (std::f64::consts::TAU * 1e7 * c0)).abs() < 1e-12 * corner);
    assert_eq!(json["circuit"]["roll_off"].as_array().unwrap().len(), 5);
}

/// `dea response` through a circuit: by shooting and by harmonic balance (the default), each
/// point the library's orbit through the circuit with its cycle; a tolerance refused by
/// `method`.
#[test]
fn response_through_a_circuit_is_the_librarys_orbits() {
    use dea_analysis::circuit::{CircuitMethod, circuit_response};
    use dea_analysis::forcing::SineDrive;
    use dea_analysis::harmonic::HarmonicOptions;
    use dea_dynamics::SineVoltages;
    let dir = tempfile::tempdir().unwrap();
    let text = with_circuit("series_resistance = 1e7\nleakage_resistance = 5e8");
    let p = scene_file(&dir, "rc.toml", &text);
    let p = p.to_str().unwrap();
    refused(
        &dea(&[
            "response",
            p,
            "--amplitude",
            "2000",
            "--frequencies",
            "20:30:3",
            "--tolerance",
            "1e-4",
        ]),
        "method",
    );
    let out = dea(&[
        "response",
        p,
        "--amplitude",
        "2000",
        "--frequencies",
        "20:30:3",
        "--method",
        "shooting",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (model, circuit) = Scene::from_toml(&text).unwrap().circuit_model().unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2000.0,
    })
    .unwrap();
    let scene = Scene::from_toml(&text).unwrap();
    let options = dea_analysis::shooting::ShootingOptions {
        solver: scene.solver().unwrap(),
        ..Default::default()
    };
    let orbits = circuit_response(
        &model,
        &circuit,
        &drive,
        &[20.0, 25.0, 30.0],
        &CircuitMethod::Shooting(options),
        &mut |_, _| {},
    );
    let out = dea(&[
        "response",
        p,
        "--amplitude",
        "2000",
        "--frequencies",
        "20:30:3",
        "--harmonics",
        "16",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let balanced: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let harmonic = circuit_response(
        &model,
        &circuit,
        &drive,
        &[20.0, 25.0, 30.0],
        &CircuitMethod::harmonic(
            HarmonicOptions {
                harmonics: dea_analysis::harmonic::Harmonics::new(16).unwrap(),
                ..Default::default()
            },
            options,
        ),
        &mut |_, _| {},
    );
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    assert_eq!(balanced["points"].as_array().unwrap().len(), 3);
    for ((p, o), (q, h)) in points
        .iter()
        .zip(&orbits)
        .zip(balanced["points"].as_array().unwrap().iter().zip(&harmonic))
    {
        let h = h.as_ref().unwrap();
        assert_eq!(q["method"], "harmonic-balance");
        assert_eq!(q["amplitude"].as_f64().unwrap(), h.amplitude);
        assert_eq!(
            q["cycle"]["average_power"].as_f64().unwrap(),
            h.cycle.average_power
        );
        // The two methods agree on the orbit (16 harmonics of f, rtol 1e-6 shooting).
        let o = o.as_ref().unwrap();
        assert!(
            (h.amplitude - o.amplitude).abs() < 1e-4 * o.amplitude,
            "{} against {}",
            h.amplitude,
            o.amplitude
        );
        assert_eq!(p["amplitude"].as_f64().unwrap(), o.amplitude);
        assert_eq!(
            p["cycle"]["average_power"].as_f64().unwrap(),
            o.cycle.average_power
        );
        assert_eq!(
            p["cycle"]["leakage_loss"].as_f64().unwrap(),
            o.cycle.leakage_loss
        );
        assert!(o.cycle.leakage_loss > 0.0);
    }
}
