//! The hot paths, each with the target it must reach on the project's 2-core machine (see
//! docs/performance.md). Run with `cargo bench -p dea-analysis`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::harmonic::{
    HarmonicOptions, HarmonicWorkspace, Harmonics, harmonic_balance, harmonic_balance_in,
};
use dea_analysis::maps::{frame_support_grid, map_designs};
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::statics::static_curve;
use dea_dynamics::SineVoltages;
use dea_dynamics::{
    Actuator, Damping, Drive, Method, Model, Sampling, SimulationOptions, SolverOptions, simulate,
};
use dea_geometry::Geometry;
use dea_material::Material;

fn statics(c: &mut Criterion) {
    let a = Actuator::paper();
    c.bench_function("force evaluation (split: R and dR/dD)", |b| {
        b.iter(|| a.split(black_box(0.0141)).unwrap())
    });
    // Target ≤ 100 µs.
    c.bench_function("static curve, 1000 points", |b| {
        b.iter(|| static_curve(black_box(&a), 1000).unwrap())
    });
    // Target ≤ 50 µs.
    c.bench_function("failure of one design", |b| {
        b.iter(|| failure(black_box(&a), &FailureOptions::default()).unwrap())
    });
    // Target ≤ 0.5 s.
    let axis = |lo: f64, hi: f64| {
        (0..100)
            .map(|i| lo + (hi - lo) * f64::from(i) / 99.0)
            .collect::<Vec<f64>>()
    };
    let grid = frame_support_grid(&Geometry::paper(), &axis(0.02, 0.05), &axis(0.02, 0.04));
    let m = Material::oppo_band_8003();
    c.bench_function("failure map, 100 x 100", |b| {
        b.iter(|| map_designs(&grid, &m, |a| failure(a, &FailureOptions::default())))
    });
}

fn dynamics(c: &mut Criterion) {
    let model = Model::paper();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 2.0,
    };
    // Target ≤ 5 ms, by the default method; Tsit45 beside it for the comparison.
    for (name, method) in [
        (
            "Fig. 6 transient, 2 s at 1 kHz, DOP853 rtol 1e-8",
            Method::Dop853,
        ),
        (
            "Fig. 6 transient, 2 s at 1 kHz, Tsit45 rtol 1e-8",
            Method::Tsit45,
        ),
    ] {
        let opts = SimulationOptions {
            solver: SolverOptions {
                method,
                rtol: 1e-8,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            ..SimulationOptions::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| simulate(&model, &drive, &sampling, &opts).unwrap())
        });
    }
    let m12 = model.with_damping(Damping::paper_eq12()).unwrap();
    let res = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 23.59,
    })
    .unwrap();
    // Target ≤ 1 ms, at 1e-6 relative error (see the T2 table for the settings' errors).
    let shoot = ShootingOptions {
        solver: SolverOptions {
            rtol: 1e-8,
            atol: 1e-14,
            ..SolverOptions::default()
        },
        tolerance: 1e-8,
        samples: 256,
        ..ShootingOptions::default()
    };
    c.bench_function("steady amplitude at resonance, shooting rtol 1e-8", |b| {
        b.iter(|| periodic_orbit(&m12, &res, None, &shoot).unwrap())
    });
    // Target ≤ 0.1 ms, at 1e-6 relative error.
    let hb = HarmonicOptions {
        harmonics: Harmonics::new(4).unwrap(),
        ..HarmonicOptions::default()
    };
    c.bench_function(
        "steady amplitude at resonance, harmonic balance H = 4",
        |b| b.iter(|| harmonic_balance(&m12, &res, None, &hb).unwrap()),
    );
    // The same in a workspace built once (as a frequency response does).
    let mut ws = HarmonicWorkspace::new(hb.harmonics).unwrap();
    c.bench_function(
        "steady amplitude at resonance, harmonic balance H = 4, reused workspace",
        |b| b.iter(|| harmonic_balance_in(&mut ws, &m12, &res, None, &hb).unwrap()),
    );
    let hb8 = HarmonicOptions::default();
    c.bench_function(
        "steady amplitude at resonance, harmonic balance H = 8",
        |b| b.iter(|| harmonic_balance(&m12, &res, None, &hb8).unwrap()),
    );
    let mut ws8 = HarmonicWorkspace::new(hb8.harmonics).unwrap();
    c.bench_function(
        "steady amplitude at resonance, harmonic balance H = 8, reused workspace",
        |b| b.iter(|| harmonic_balance_in(&mut ws8, &m12, &res, None, &hb8).unwrap()),
    );
    // Target ≤ 50 ms.
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .unwrap();
    let f: Vec<f64> = (0..200)
        .map(|i| 15.0 + 20.0 * f64::from(i) / 199.0)
        .collect();
    c.bench_function(
        "frequency response, 200 frequencies (default: HB, H = 8)",
        |b| b.iter(|| frequency_response(&m12, &drive, &f, &ResponseOptions::default()).unwrap()),
    );
}

/// Large drives on the paper's design with zeta = 0.05 (issue 12's targets).
fn large_drives(c: &mut Criterion) {
    use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
    use dea_analysis::envelope::{EnvelopeOptions, envelope};
    let light = Model::paper()
        .with_damping(Damping::Constant(0.05))
        .unwrap();
    // Target ≤ 100 ms: the 5 kV response traced by continuation from 15 to 35 Hz, with its
    // stability (Hill) and fold detection, the resonance refined on the branch.
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 5e3,
    })
    .unwrap();
    c.bench_function(
        "large drives: 5 kV response traced by continuation, 15-35 Hz, zeta 0.05",
        |b| {
            b.iter(|| {
                dea_analysis::traced::traced_response(
                    &light,
                    &drive,
                    (15.0, 35.0),
                    &dea_analysis::traced::TraceOptions::default(),
                )
                .unwrap()
            })
        },
    );
    // The same response point by point on a grid of 200 frequencies.
    let f: Vec<f64> = (0..200)
        .map(|i| 15.0 + 20.0 * f64::from(i) / 199.0)
        .collect();
    c.bench_function(
        "large drives: 5 kV response, 200 frequencies, zeta 0.05",
        |b| b.iter(|| frequency_response(&light, &drive, &f, &ResponseOptions::default()).unwrap()),
    );
    // Target ≤ 1 s.
    let f50: Vec<f64> = (0..50).map(|i| 15.0 + 20.0 * f64::from(i) / 49.0).collect();
    c.bench_function("large drives: envelope of 50 frequencies, zeta 0.05", |b| {
        b.iter(|| envelope(&light, 0.0, &f50, &EnvelopeOptions::default()).unwrap())
    });
    // Target ≤ 5 s.
    let amplitudes: Vec<f64> = (0..200).map(|i| 50.0 * f64::from(i + 1)).collect();
    c.bench_function(
        "large drives: bifurcation diagram, 200 amplitudes x 100 points, 24.1 Hz, zeta 0.05",
        |b| {
            b.iter(|| {
                bifurcation_diagram(
                    &light,
                    0.0,
                    24.1,
                    &amplitudes,
                    &BifurcationOptions::default(),
                )
                .unwrap()
            })
        },
    );
}

/// One film as a membrane (issue 33): a direct solve at the paper's rest position under 3 kV,
/// cold (from the small-deflection profile) and warm (from the solution 10 µm away, as a
/// static curve or a map steps). Target (issue 33): ≤ 50 µs warm to 1e-10 in F.
fn membrane(c: &mut Criterion) {
    use dea_dynamics::membrane::{MembraneFilm, MembraneOptions};
    let film = MembraneFilm::new(&Material::oppo_band_8003(), 0.224e-3, 1.5, 0.015, 0.035).unwrap();
    let options = MembraneOptions::default();
    let near = film.solve(0.01401, 3e3, &options, None).unwrap().start;
    c.bench_function("membrane solve, cold", |b| {
        b.iter(|| film.solve(black_box(0.014), 3e3, &options, None).unwrap())
    });
    c.bench_function("membrane solve, warm (10 µm away)", |b| {
        b.iter(|| {
            film.solve(black_box(0.014), 3e3, &options, Some(near))
                .unwrap()
        })
    });
}

/// The membrane actuator's surrogate (issue 33, item 4) on the paper's design, D from 12 to
/// 18 mm (D0 = 14 mm) and |Φ| up to 11 kV (its first failure), to 1e-8: one build, and one
/// evaluation of R and ∂R/∂D. Targets: built in ≤ 100 ms, evaluated in ≤ 150 ns. And the
/// membrane's first failure on its static path (the walk written once for both shapes).
fn membrane_surrogate(c: &mut Criterion) {
    use dea_analysis::failure::{MembranePath, first_failure};
    use dea_dynamics::membrane::{
        MembraneActuator, MembraneOptions, MembraneSurrogate, SurrogateDomain,
    };
    let paper = Actuator::paper();
    let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
    let options = MembraneOptions::default();
    let domain = SurrogateDomain {
        positions: (0.012, 0.018),
        max_voltage: 11e3,
        tolerance: 1e-8,
    };
    c.bench_function("membrane surrogate, build to 1e-8", |b| {
        b.iter(|| MembraneSurrogate::build(&a, black_box(&domain), &options).unwrap())
    });
    let s = MembraneSurrogate::build(&a, &domain, &options).unwrap();
    c.bench_function("membrane surrogate, one R and dR/dD", |b| {
        b.iter(|| s.force_unchecked(black_box(0.0145), black_box(2e3)))
    });
    // The Fig. 6 transient in the membrane shape (2 s at 1 kHz, DOP853 rtol 1e-8 as the
    // cone's benchmark), its films built once: target within 2x of the cone's.
    let films = dea_dynamics::membrane::MembraneFilms::new(a, 2e3, 1e-8, options).unwrap();
    let model = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let fig6 = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let opts = SimulationOptions {
        solver: SolverOptions {
            method: Method::Dop853,
            rtol: 1e-8,
            atol: 1e-14,
            ..SolverOptions::default()
        },
        ..SimulationOptions::default()
    };
    c.bench_function(
        "Fig. 6 transient in the membrane shape, DOP853 rtol 1e-8",
        |b| {
            b.iter(|| {
                dea_dynamics::simulate_films(
                    &model,
                    &fig6,
                    &Sampling::Rate {
                        rate: 1e3,
                        duration: 2.0,
                    },
                    &opts,
                )
                .unwrap()
            })
        },
    );
    c.bench_function("membrane first failure", |b| {
        b.iter(|| {
            let path = MembranePath::new(&a, options).unwrap();
            first_failure(&path, &FailureOptions::default()).unwrap()
        })
    });
}

/// Steady states in the membrane shape through the generic shooting and harmonic balance: the
/// Fig. 7b drive (2 kV, ζ = 0.181 N s/m) at 29 Hz, near the membrane's 2f resonance, one orbit
/// each (with its margins along the cycle), against the cone's at the same drive.
fn membrane_steady(c: &mut Criterion) {
    use dea_analysis::films::SteadyMembrane;
    use dea_analysis::forcing::{Sine, SineForcing};
    use dea_analysis::harmonic::{HarmonicOptions, harmonic_balance};
    use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
    use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
    let paper = Actuator::paper();
    let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
    let films = MembraneFilms::new(a, 2e3, 1e-8, MembraneOptions::default()).unwrap();
    let films = SteadyMembrane::new(films, &FailureOptions::default()).unwrap();
    let membrane = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let cone = Model::paper();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 29.0,
    })
    .unwrap();
    let (s, h) = (ShootingOptions::default(), HarmonicOptions::default());
    c.bench_function("membrane orbit by shooting, 2 kV at 29 Hz", |b| {
        b.iter(|| periodic_orbit(&membrane, black_box(&forcing), None, &s).unwrap())
    });
    c.bench_function("cone orbit by shooting, 2 kV at 29 Hz", |b| {
        b.iter(|| periodic_orbit(&cone, black_box(&forcing), None, &s).unwrap())
    });
    c.bench_function("membrane orbit by harmonic balance, 2 kV at 29 Hz", |b| {
        b.iter(|| harmonic_balance(&membrane, black_box(&forcing), None, &h).unwrap())
    });
    c.bench_function("cone orbit by harmonic balance, 2 kV at 29 Hz", |b| {
        b.iter(|| harmonic_balance(&cone, black_box(&forcing), None, &h).unwrap())
    });
}

/// The Fig. 6 drive through 10 MΩ (τ = 6.7 ms): the transient with the film's voltage and the
/// energies as states, and the orbit through the circuit by shooting and by harmonic balance
/// (8 harmonics of f, its multipliers from one variational run) with its cycle, each beside
/// the same question without a circuit (the bench `dynamics`' transient).
fn circuit(c: &mut Criterion) {
    use dea_analysis::circuit::{CircuitMethod, circuit_harmonic_balance, circuit_orbit};
    use dea_analysis::forcing::{Sine, SineForcing};
    use dea_analysis::harmonic::{HarmonicOptions, HarmonicWorkspace};
    use dea_analysis::shooting::ShootingOptions;
    use dea_dynamics::{Circuit, simulate_circuit};
    let model = Model::paper();
    let circuit = Circuit::new(10e6, None, None).unwrap();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 2.0,
    };
    let opts = SimulationOptions {
        solver: SolverOptions {
            rtol: 1e-8,
            atol: 1e-14,
            ..SolverOptions::default()
        },
        ..SimulationOptions::default()
    };
    c.bench_function(
        "Fig. 6 transient through 10 MOhm, 2 s at 1 kHz, DOP853 rtol 1e-8",
        |b| b.iter(|| simulate_circuit(&model, &circuit, &drive, &sampling, &opts).unwrap()),
    );
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .unwrap();
    let s = ShootingOptions::default();
    c.bench_function("orbit through 10 MOhm by shooting, 2 kV at 24.1 Hz", |b| {
        b.iter(|| circuit_orbit(&model, &circuit, black_box(&forcing), None, &s).unwrap())
    });
    let h = HarmonicOptions::default();
    let CircuitMethod::Harmonic { stability, .. } = CircuitMethod::harmonic(h, s) else {
        unreachable!("CircuitMethod::harmonic is the harmonic method")
    };
    let mut ws = HarmonicWorkspace::new(h.harmonics).unwrap();
    c.bench_function(
        "orbit through 10 MOhm by harmonic balance (8 harmonics of f), 2 kV at 24.1 Hz",
        |b| {
            b.iter(|| {
                circuit_harmonic_balance(
                    &mut ws,
                    &model,
                    &circuit,
                    black_box(&forcing),
                    None,
                    (&h, &stability),
                )
                .unwrap()
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    targets = statics, dynamics, membrane, membrane_surrogate, membrane_steady, circuit
}
criterion_group! {
    name = slow;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    targets = large_drives
}
criterion_main!(benches, slow);
