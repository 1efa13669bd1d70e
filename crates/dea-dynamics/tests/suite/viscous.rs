//! Viscoelastic films through the same code path as the ODE: the branches' force is the
//! gradient of their springs' energy, the analytic Jacobian equals finite differences, and
//! without drive or damping the total energy never increases while its fall equals the
//! dashpots' dissipation integrated over time.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use approx::assert_relative_eq;
use dea_dynamics::{
    Actuator, Damping, Drive, DynamicsError, Model, Sampling, SimulationOptions, SolverOptions,
    ViscousModel, simulate, simulate_viscous,
};
use dea_material::{ElasticModel, Gent, MaxwellBranch, NeoHookean};

fn branches() -> Vec<MaxwellBranch> {
    vec![
        MaxwellBranch::new(ElasticModel::Gent(Gent::new(300e3, 80.0).unwrap()), 0.05).unwrap(),
        MaxwellBranch::new(
            ElasticModel::NeoHookean(NeoHookean::new(150e3).unwrap()),
            0.6,
        )
        .unwrap(),
    ]
}

fn viscous(zeta: f64) -> ViscousModel {
    let model = Model::new(Actuator::paper(), 0.01516, Damping::Constant(zeta)).unwrap();
    ViscousModel::new(model, branches()).unwrap()
}

#[test]
fn the_branch_force_is_the_gradient_of_the_springs_energy_and_the_jacobian_is_exact() {
    let v = viscous(0.181);
    let d0 = v.model().actuator().reference_position();
    let z: Vec<f64> = (0..8).map(|i| 0.01 * (f64::from(i) - 3.5)).collect();
    for d in [d0, d0 + 2e-3, d0 - 3e-3] {
        let b = v.branch_forces(d, &z).unwrap();
        let h = 1e-7;
        let at = |d: f64, z: &[f64]| v.branch_forces(d, z).unwrap();
        let (p, m) = (at(d + h, &z), at(d - h, &z));
        assert_relative_eq!(
            b.force,
            (p.energy - m.energy) / (2.0 * h),
            max_relative = 1e-6
        );
        assert_relative_eq!(
            b.d_position,
            (p.force - m.force) / (2.0 * h),
            max_relative = 1e-6
        );
        for i in 0..8 {
            let fd = (p.rates[i] - m.rates[i]) / (2.0 * h);
            assert_relative_eq!(
                b.rates_d_position[i],
                fd,
                max_relative = 1e-5,
                epsilon = 1e-9
            );
        }
        let hz = 1e-7;
        for j in 0..8 {
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[j] += hz;
            zm[j] -= hz;
            let (p, m) = (at(d, &zp), at(d, &zm));
            let fd = (p.force - m.force) / (2.0 * hz);
            assert_relative_eq!(b.d_internal[j], fd, max_relative = 1e-6, epsilon = 1e-12);
            // Rates depend on the states of their own (branch, film) pair only.
            for i in 0..8 {
                let fd = (p.rates[i] - m.rates[i]) / (2.0 * hz);
                let pair = i - i % 2;
                let want = if j == pair {
                    b.rates_d_internal[i][0]
                } else if j == pair + 1 {
                    b.rates_d_internal[i][1]
                } else {
                    0.0
                };
                assert_relative_eq!(want, fd, max_relative = 1e-5, epsilon = 1e-9);
            }
        }
    }
}

#[test]
fn relaxed_branches_at_d0_carry_nothing() {
    let v = viscous(0.181);
    let d0 = v.model().actuator().reference_position();
    let b = v.branch_forces(d0, &v.relaxed_at(d0).unwrap()).unwrap();
    assert!(b.force.abs() < 1e-12 && b.energy.abs() < 1e-12 && b.dissipation == 0.0);
    assert!(v.relaxed_at(d0).unwrap().iter().all(|z| z.abs() < 1e-15));
}

#[test]
fn without_drive_or_damping_the_energy_falls_by_exactly_the_dissipation() {
    let v = viscous(0.0);
    let a = v.model().actuator();
    let m = v.model().mass();
    let d0 = a.reference_position();
    let rate = 40_000.0;
    let run = simulate_viscous(
        &v,
        &Drive::Constant { voltage: 0.0 },
        &Sampling::Rate {
            rate,
            duration: 0.25,
        },
        &SimulationOptions {
            initial: Some([d0 + 1.5e-3, 0.0]),
            solver: SolverOptions {
                rtol: 1e-11,
                atol: 1e-15,
                ..SolverOptions::default()
            },
            ..SimulationOptions::default()
        },
        None,
    )
    .unwrap();
    let t = &run.trajectory;
    assert!(t.event.is_none());
    let energy: Vec<f64> = (0..t.time.len())
        .map(|k| {
            let b = v.branch_forces(t.position[k], &run.internal[k]).unwrap();
            0.5 * m * t.velocity[k].powi(2) + a.potential(t.position[k], 0.0).unwrap() + b.energy
        })
        .collect();
    let power: Vec<f64> = (0..t.time.len())
        .map(|k| {
            v.branch_forces(t.position[k], &run.internal[k])
                .unwrap()
                .dissipation
        })
        .collect();
    let scale = energy[0] - a.potential(d0, 0.0).unwrap();
    for w in energy.windows(2) {
        assert!(
            w[1] <= w[0] + 1e-9 * scale,
            "the energy rose: {} -> {}",
            w[0],
            w[1]
        );
    }
    // Simpson's rule over the samples (an even number of intervals).
    let n = power.len() - 1;
    let n = n - n % 2;
    let h = 1.0 / rate;
    let dissipated: f64 = (0..n / 2)
        .map(|i| h / 3.0 * (power[2 * i] + 4.0 * power[2 * i + 1] + power[2 * i + 2]))
        .sum();
    let fall = energy[0] - energy[n];
    assert!(
        fall > 0.2 * scale,
        "the dashpots dissipate a good part: {fall} of {scale}"
    );
    assert_relative_eq!(fall, dissipated, max_relative = 1e-6);
}

#[test]
fn elastic_models_keep_two_states_and_their_numbers() {
    // An elastic model never builds a viscous one: its run is the plain two-state run.
    let model = Model::paper();
    let run = simulate(
        &model,
        &Drive::Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 24.1,
        },
        &Sampling::Rate {
            rate: 1e3,
            duration: 0.2,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    assert_eq!(run.time.len(), 201);
    // A viscous model is refused without branches, by a typed count (dea-scene names the key,
    // `material.branch`).
    let e = ViscousModel::new(model, vec![]).unwrap_err();
    assert!(
        matches!(e, DynamicsError::BranchCount { count: 0, max: 6 }),
        "{e}"
    );
}
