//! Harmonic balance with the internal states against what is known: shooting with the same
//! states (an independent method: time integration of the ODE), the linear response of the
//! dynamic stiffness for a small drive, and the elastic orbit when the branches relax as they
//! load.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::f64::consts::TAU;

use dea_analysis::forcing::Sine;
use dea_analysis::forcing::SineForcing;
use dea_analysis::harmonic::{HarmonicOptions, Harmonics, harmonic_balance};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_analysis::viscous::{
    ViscousHarmonicOptions, ViscousShootingOptions, complex_stiffness, viscous_harmonic_balance,
    viscous_orbit,
};
use dea_dynamics::{Actuator, Damping, Method, Model, SolverOptions, ViscousModel};
use dea_material::viscous::vhb_4910_branches;
use dea_material::{ElasticModel, MaxwellBranch, NeoHookean};

/// The paper's actuator with neo-Hookean branches of `ratio` × 620 kPa and times `taus`.
fn paper_viscous(taus: &[f64], ratio: f64, zeta: f64) -> ViscousModel {
    let model = Model::new(Actuator::paper(), 0.01516, Damping::Constant(zeta)).unwrap();
    let b = taus
        .iter()
        .map(|t| {
            MaxwellBranch::new(
                ElasticModel::NeoHookean(NeoHookean::new(ratio * 620e3).unwrap()),
                *t,
            )
            .unwrap()
        })
        .collect();
    ViscousModel::new(model, b).unwrap()
}

#[test]
fn harmonic_balance_agrees_with_shooting_on_strong_branches() {
    // Branches as stiff as half the film, with times about the period and far from it: the
    // orbit is far from the elastic one, and the two methods share only the force balance.
    let v = paper_viscous(&[0.004, 0.05, 3.0], 0.3, 0.1);
    let shooting = ViscousShootingOptions::default();
    for (bias, ac, f) in [
        (0.0, 2000.0, 20.0),
        (0.0, 2500.0, 34.0),
        (1500.0, 1000.0, 60.0),
    ] {
        let forcing = SineForcing::new(Sine {
            bias,
            amplitude: ac,
            frequency: f,
        })
        .unwrap();
        let hb = viscous_harmonic_balance(
            &v,
            &forcing,
            None,
            &ViscousHarmonicOptions {
                harmonics: Harmonics::new(12).unwrap(),
                ..ViscousHarmonicOptions::default()
            },
        )
        .unwrap();
        let sh = viscous_orbit(&v, &forcing, None, &shooting).unwrap();
        let rel = (hb.amplitude / sh.amplitude - 1.0).abs();
        assert!(
            rel < 1e-7,
            "{f} Hz: {} against {} ({rel:e})",
            hb.amplitude,
            sh.amplitude
        );
        assert!(
            (hb.mean - sh.mean).abs() < 1e-7 * sh.amplitude,
            "{f} Hz mean"
        );
        for (i, (p, q)) in hb.start.iter().zip(&sh.start).enumerate() {
            let scale = if i == 1 {
                TAU * f * sh.amplitude
            } else if i == 0 {
                sh.amplitude
            } else {
                1e-3
            };
            assert!(
                (p - q).abs() < 1e-6 * scale,
                "{f} Hz start[{i}]: {p} against {q}"
            );
        }
        assert_eq!(hb.multipliers.len(), sh.multipliers.len());
        for (p, q) in hb.multipliers.iter().zip(&sh.multipliers) {
            assert!(
                (p - q).abs() < 1e-5,
                "{f} Hz multipliers {:?} against {:?}",
                hb.multipliers,
                sh.multipliers
            );
        }
        assert_eq!(hb.stable, sh.stable);
        // Shooting's own error (its sampled extremes) is about 1e-10 of the amplitude: the
        // difference is below it, and so is the estimate.
        assert!(
            hb.error_estimate < 1e-9 * sh.amplitude,
            "{f} Hz: estimate {}",
            hb.error_estimate
        );
    }
}

#[test]
fn fewer_harmonics_give_larger_errors_and_estimates_that_see_them() {
    // The reference: 32 harmonics, itself checked against shooting (good to about 1e-10).
    let v = ViscousModel::new(Model::paper(), vhb_4910_branches()).unwrap();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2500.0,
        frequency: 24.0,
    })
    .unwrap();
    let at = |h: usize| {
        let options = ViscousHarmonicOptions {
            harmonics: Harmonics::new(h).unwrap(),
            ..ViscousHarmonicOptions::default()
        };
        viscous_harmonic_balance(&v, &forcing, None, &options).unwrap()
    };
    let reference = at(32);
    let shooting = viscous_orbit(&v, &forcing, None, &ViscousShootingOptions::default()).unwrap();
    assert!((reference.amplitude / shooting.amplitude - 1.0).abs() < 1e-9);
    let mut last = f64::INFINITY;
    for h in [1, 2, 4, 6] {
        let o = at(h);
        let truth = (o.amplitude - reference.amplitude).abs();
        assert!(
            o.error_estimate >= 0.3 * truth,
            "H = {h}: estimate {} below {truth}",
            o.error_estimate
        );
        assert!(truth < last, "H = {h}: error {truth} after {last}");
        last = truth;
    }
    assert!(last < 1e-6 * reference.amplitude);
}

#[test]
fn a_small_biased_drive_is_the_linear_response_of_the_dynamic_stiffness() {
    let v = paper_viscous(&[0.02, 0.5], 0.4, 0.181);
    let (bias, ac, f) = (2000.0, 0.1, 30.0);
    let a = v.model().actuator();
    let eq = equilibrium(a, bias, &EquilibriumOptions::default()).unwrap();
    let r1 = a.split(eq.position).unwrap().electrical;
    let w = TAU * f;
    let (kr, ki) = complex_stiffness(&v, bias, (0.0, w)).unwrap();
    let m = v.model().mass();
    let linear = (2.0 * bias * ac * r1).abs() / (kr - m * w * w).hypot(ki + 0.181 * w);
    let o = viscous_harmonic_balance(
        &v,
        &SineForcing::new(Sine {
            bias,
            amplitude: ac,
            frequency: f,
        })
        .unwrap(),
        None,
        &ViscousHarmonicOptions::default(),
    )
    .unwrap();
    // The drive's square adds a second harmonic of relative size about ac / (4 bias).
    assert!(
        (o.amplitude / linear - 1.0).abs() < 1e-4,
        "{} against {linear}",
        o.amplitude
    );
    assert!((o.mean - eq.position).abs() < 1e-3 * o.amplitude);
    assert!(o.stable && o.multipliers.len() == 10);
}

#[test]
fn branches_that_relax_as_they_load_leave_the_elastic_orbit() {
    // τ = 1e-7 s: the flow rows, scaled by τ, stay of order one, so harmonic balance is not
    // stiff; the stability integration is, and takes BDF.
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    })
    .unwrap();
    let elastic =
        harmonic_balance(&Model::paper(), &forcing, None, &HarmonicOptions::default()).unwrap();
    let v = paper_viscous(&[1e-7], 0.5, 0.181);
    let o = viscous_harmonic_balance(
        &v,
        &forcing,
        None,
        &ViscousHarmonicOptions {
            stability_solver: SolverOptions {
                method: Method::Bdf,
                rtol: 1e-8,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            ..ViscousHarmonicOptions::default()
        },
    )
    .unwrap();
    assert!(
        (o.amplitude / elastic.amplitude - 1.0).abs() < 1e-4,
        "{} against {}",
        o.amplitude,
        elastic.amplitude
    );
    assert!(o.stable);
}

#[test]
fn bad_calls_are_refused_naming_the_argument() {
    let v = paper_viscous(&[0.1], 0.3, 0.181);
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    })
    .unwrap();
    let e = viscous_harmonic_balance(
        &v,
        &forcing,
        Some(&[0.0; 3]),
        &ViscousHarmonicOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("guess"), "{e}");
    // No harmonics are refused where the number is made, by name.
    let e = Harmonics::new(0).unwrap_err();
    assert_eq!(e.name, "harmonics");
}
