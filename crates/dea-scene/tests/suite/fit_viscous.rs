//! Calibrating a viscoelastic film: a creep record made by the model with known branch
//! parameters gives them back through `dea_scene::fit` (the same code path as `dea fit`),
//! within the reported standard errors.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use dea_dynamics::{Drive, Sampling, SimulationOptions, simulate_viscous};
use dea_scene::Scene;
use dea_scene::fit::{Measured, fit};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

fn scene(mu: f64, tau: f64) -> Scene {
    let design = PAPER.split("[[study]]").next().unwrap().replace(
        "[damping]",
        &format!("[[material.branch]]\nshear_modulus = {mu}\nrelaxation_time = {tau}\n\n[damping]"),
    );
    // A well-damped block, so that the record is creep rather than ring-down.
    Scene::from_toml(&design.replace("coefficient = 0.181", "coefficient = 4.0")).unwrap()
}

#[test]
fn a_creep_record_gives_its_branch_back() {
    let truth = scene(200e3, 1.5);
    let v = truth.viscous_model().unwrap();
    let times: Vec<f64> = (1..=40).map(|i| 0.25 * f64::from(i)).collect();
    let run = simulate_viscous(
        &v,
        &Drive::Constant { voltage: 4000.0 },
        &Sampling::Times(times.clone()),
        &SimulationOptions {
            solver: truth.viscous_solver().unwrap(),
            ..SimulationOptions::default()
        },
        None,
    )
    .unwrap();
    let d0 = v.model().actuator().reference_position();
    // Seeded noise of 20 nm on each sample (a fraction of the 100 µm creep).
    let mut state: u64 = 12_345;
    let mut noise = || {
        let mut u = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            #[allow(clippy::cast_precision_loss)]
            let x = (state >> 11) as f64 / (1_u64 << 53) as f64;
            x.max(1e-300)
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos() * 20e-9
    };
    let points: Vec<[f64; 2]> = times
        .iter()
        .zip(&run.trajectory.position)
        .map(|(t, d)| [*t, d - d0 + noise()])
        .collect();
    let start = scene(120e3, 0.8);
    let keys = vec![
        "material.branch[0].shear_modulus".to_string(),
        "material.branch[0].relaxation_time".to_string(),
    ];
    let f = fit(
        &start,
        &keys,
        &Measured::Transient {
            points,
            bias: 4000.0,
            amplitude: 0.0,
            frequency: None,
        },
    )
    .unwrap();
    for ((key, got), want) in f.parameters.iter().zip([200e3, 1.5]) {
        let z = (got.value - want) / got.std_error;
        assert!(
            z.abs() < 4.0,
            "{key}: {} ± {} against {want}",
            got.value,
            got.std_error
        );
        assert!(
            (got.value / want - 1.0).abs() < 0.02,
            "{key}: {}",
            got.value
        );
    }
    assert!(f.residual_rms < 40e-9, "{}", f.residual_rms);
}
