//! Calibration: data made by the model with known parameters and seeded Gaussian noise give
//! those parameters back within the reported standard errors about as often as they should
//! (over many seeds, not one); parameters the data cannot tell apart are refused naming them;
//! bad input names what is wrong.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use dea_analysis::forcing::SineDrive;
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::SineVoltages;
use dea_scene::Scene;
use dea_scene::fit::{FitError, Measured, fit};

const PAPER: &str = include_str!("../../../../scenes/paper.toml");

/// A seeded normal generator (xorshift64* and Box–Muller): the noise of the round trips.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        #[allow(clippy::cast_precision_loss)]
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        u.max(1e-300)
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

fn paper() -> Scene {
    Scene::from_toml(PAPER).unwrap()
}

fn with(scene: &Scene, key: &str, value: f64) -> Scene {
    let mut s = scene.clone();
    s.set(key, value).unwrap();
    s
}

/// A static curve of 20 voltages to 6 kV made with a modulus `mu`, plus noise of 1 µm.
fn static_data(mu: f64, noise: &mut Noise) -> Measured {
    let a = with(&paper(), "material.shear_modulus", mu)
        .actuator()
        .unwrap();
    let d0 = a.reference_position();
    Measured::Static(
        (0..20)
            .map(|i| {
                let v = 300.0 * f64::from(i + 1);
                let d = equilibrium(&a, v, &EquilibriumOptions::default())
                    .unwrap()
                    .position
                    - d0;
                [v, d + 1e-6 * noise.normal()]
            })
            .collect(),
    )
}

#[test]
fn static_round_trips_land_within_their_errors() {
    let (mut within1, mut within2, n) = (0, 0, 40);
    for seed in 0..n {
        let mut noise = Noise(0x9E37_79B9_7F4A_7C15 ^ (seed + 1));
        let mu = 450e3 + 400e3 * noise.uniform();
        let f = fit(
            &paper(),
            &["material.shear_modulus".into()],
            &static_data(mu, &mut noise),
        )
        .unwrap();
        let p = &f.parameters[0].1;
        let z = (p.value - mu).abs() / p.std_error;
        within1 += u32::from(z <= 1.0);
        within2 += u32::from(z <= 2.0);
        assert!(f.residual_rms < 2e-6, "{}", f.residual_rms);
    }
    // Of 40 seeds a normal error lands within 1σ about 27 times and within 2σ about 38.
    assert!(
        (19..=35).contains(&within1),
        "within 1 sigma: {within1} of {n}"
    );
    assert!(within2 >= 34, "within 2 sigma: {within2} of {n}");
}

#[test]
fn amplitude_round_trips_give_damping_and_modulus_back() {
    let frequencies: Vec<f64> = (0..10).map(|i| 20.0 + 0.9 * f64::from(i)).collect();
    let keys = [
        "damping.coefficient".to_string(),
        "material.shear_modulus".into(),
    ];
    let (mut within2, mut total) = (0, 0);
    for seed in 0..8u64 {
        let mut noise = Noise(0xD1B5_4A32_D192_ED03 ^ (seed + 1));
        let zeta = 0.12 + 0.2 * noise.uniform();
        let mu = 550e3 + 150e3 * noise.uniform();
        let truth = with(
            &with(&paper(), "damping.coefficient", zeta),
            "material.shear_modulus",
            mu,
        );
        let drive = SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap();
        let r = frequency_response(
            &truth.model().unwrap(),
            &drive,
            &frequencies,
            &ResponseOptions::default(),
        )
        .unwrap();
        let points = r
            .points
            .iter()
            .map(|p| [p.frequency, p.amplitude + 2e-6 * noise.normal()])
            .collect();
        let data = Measured::Amplitudes {
            points,
            amplitude: 2e3,
            bias: 0.0,
        };
        let f = fit(&paper(), &keys, &data).unwrap();
        for ((_, p), want) in f.parameters.iter().zip([zeta, mu]) {
            total += 1;
            within2 += u32::from((p.value - want).abs() <= 2.0 * p.std_error);
        }
        assert!(f.condition_number < 100.0, "{}", f.condition_number);
    }
    assert!(
        within2 * 10 >= total * 8,
        "within 2 sigma: {within2} of {total}"
    );
}

#[test]
fn parameters_the_data_cannot_tell_apart_are_refused_naming_them() {
    let data = static_data(700e3, &mut Noise(7));
    // The static curve depends on the modulus and the permittivity only through their ratio.
    let keys = [
        "material.shear_modulus".to_string(),
        "material.relative_permittivity".into(),
    ];
    match fit(&paper(), &keys, &data) {
        Err(FitError::NotIdentifiable {
            keys: named,
            condition,
        }) => {
            assert_eq!(named, keys, "{condition}");
        }
        other => panic!("{other:?}"),
    }
    // And through μ H0² with the thickness.
    let keys = [
        "material.shear_modulus".to_string(),
        "actuator.thickness".into(),
    ];
    assert!(matches!(
        fit(&paper(), &keys, &data),
        Err(FitError::NotIdentifiable { .. })
    ));
}

#[test]
fn bad_requests_name_what_is_wrong() {
    let data = static_data(700e3, &mut Noise(3));
    for (keys, needle) in [
        (vec![], "at least one key"),
        (vec!["material.nothing".to_string()], "material.nothing"),
        (vec!["drive.bias".to_string()], "drive.bias"),
        (
            vec![
                "material.shear_modulus".to_string(),
                "material.shear_modulus".into(),
            ],
            "distinct",
        ),
        (
            vec!["damping.polynomial[0]".to_string()],
            "damping.polynomial[0]",
        ),
    ] {
        let e = fit(&paper(), &keys, &data).unwrap_err();
        assert!(matches!(e, FitError::Input(_)), "{keys:?}: {e}");
        assert!(e.to_string().contains(needle), "{keys:?}: {e}");
    }
    // No more points than parameters.
    let one = Measured::Static(vec![[1e3, 1e-5]]);
    let e = fit(&paper(), &["material.shear_modulus".into()], &one).unwrap_err();
    assert!(e.to_string().contains("more points than parameters"), "{e}");
    // Data files: empty, not numbers, unsorted, duplicated.
    for (text, needle) in [
        ("", "empty"),
        ("voltage,displacement\n1,x\n", "two numbers"),
        ("voltage,displacement\n2,1e-6\n1,1e-6\n", "sorted"),
        (
            "voltage,displacement\n1,1e-6\n1,2e-6\n",
            "without duplicates",
        ),
        ("voltage\n1\n", "two column names"),
    ] {
        let e = dea_scene::data::parse_pairs(text, "d.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn a_step_response_gives_modulus_and_damping_back() {
    use dea_dynamics::{Drive, Sampling, SimulationOptions, simulate};
    let truth = with(
        &with(&paper(), "material.shear_modulus", 700e3),
        "damping.coefficient",
        0.3,
    );
    let model = truth.model().unwrap();
    let times: Vec<f64> = (1..=60).map(|i| 0.005 * f64::from(i)).collect();
    let run = simulate(
        &model,
        &Drive::Constant { voltage: 3e3 },
        &Sampling::Times(times.clone()),
        &SimulationOptions::default(),
    )
    .unwrap();
    let d0 = model.actuator().reference_position();
    let data = Measured::Transient {
        points: times
            .iter()
            .zip(&run.position)
            .map(|(&t, &d)| [t, d - d0])
            .collect(),
        bias: 3e3,
        amplitude: 0.0,
        frequency: None,
    };
    let keys = [
        "material.shear_modulus".to_string(),
        "damping.coefficient".into(),
    ];
    let f = fit(&paper(), &keys, &data).unwrap();
    assert!(
        (f.parameters[0].1.value / 700e3 - 1.0).abs() < 1e-6,
        "{:?}",
        f.parameters
    );
    assert!(
        (f.parameters[1].1.value / 0.3 - 1.0).abs() < 1e-6,
        "{:?}",
        f.parameters
    );
}
