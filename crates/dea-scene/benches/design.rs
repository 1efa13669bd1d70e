//! The designer's questions of issue 15, each with its target on the project's 2-core machine
//! (docs/performance.md): a static fit of one parameter to 20 points ≤ 10 ms, a dynamic fit of
//! one damping coefficient to 10 amplitudes ≤ 0.5 s, a two-parameter static optimisation with
//! a margin constraint ≤ 1 s. Run with `cargo bench -p dea-scene --bench design`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use dea_analysis::forcing::SineDrive;
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::SineVoltages;
use dea_scene::Scene;
use dea_scene::fit::{Measured, fit};
use dea_scene::optimise::{Objective, Vary, optimise};
use dea_scene::pareto::{Floors, pareto_front};

const PAPER: &str = include_str!("../../../scenes/paper.toml");

fn with(key: &str, value: f64) -> Scene {
    let mut s = Scene::from_toml(PAPER).unwrap();
    s.set(key, value).unwrap();
    s
}

fn design(c: &mut Criterion) {
    let paper = Scene::from_toml(PAPER).unwrap();
    // Data of the model at other parameters (no noise: the cost does not depend on it).
    let a = with("material.shear_modulus", 700e3).actuator().unwrap();
    let d0 = a.reference_position();
    let curve = Measured::Static(
        (1..=20)
            .map(|i| {
                let v = 300.0 * f64::from(i);
                [
                    v,
                    equilibrium(&a, v, &EquilibriumOptions::default())
                        .unwrap()
                        .position
                        - d0,
                ]
            })
            .collect(),
    );
    let keys = ["material.shear_modulus".to_string()];
    c.bench_function("fit: one modulus to a static curve of 20 points", |b| {
        b.iter(|| fit(&paper, &keys, &curve).unwrap())
    });
    let f: Vec<f64> = (0..10).map(|i| 20.0 + 0.9 * f64::from(i)).collect();
    let model = with("damping.coefficient", 0.25).model().unwrap();
    let r = frequency_response(
        &model,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        &f,
        &ResponseOptions::default(),
    )
    .unwrap();
    let amplitudes = Measured::Amplitudes {
        points: r
            .points
            .iter()
            .map(|p| [p.frequency, p.amplitude])
            .collect(),
        amplitude: 2e3,
        bias: 0.0,
    };
    let damping = ["damping.coefficient".to_string()];
    c.bench_function("fit: one damping coefficient to 10 amplitudes", |b| {
        b.iter(|| fit(&paper, &damping, &amplitudes).unwrap())
    });
    let vary = [
        Vary {
            key: "actuator.frame_radius".into(),
            low: 0.02,
            high: 0.05,
        },
        Vary {
            key: "actuator.support_length".into(),
            low: 0.02,
            high: 0.04,
        },
    ];
    c.bench_function(
        "optimise: static stroke at 3 kV, two keys, margin 4.5 (8 starts)",
        |b| {
            b.iter(|| {
                optimise(
                    &paper,
                    &vary,
                    Objective::StaticStroke { voltage: 3e3 },
                    4.5,
                    8,
                )
                .unwrap()
            })
        },
    );
    c.bench_function(
        "pareto front: static stroke at 3 kV against critical voltage, two keys, 11 points (4 starts)",
        |b| {
            b.iter(|| {
                pareto_front(
                    &paper,
                    &vary,
                    Objective::StaticStroke { voltage: 3e3 },
                    &Floors::Spread(11),
                    4,
                )
                .unwrap()
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5));
    targets = design
}
criterion_main!(benches);
