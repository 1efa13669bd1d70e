//! Viscoelastic films at their limits, over random designs: with every relaxation time far
//! below the motion's time scale the branches relax as they load and the run is the elastic
//! one; far above it they are springs frozen about the reference state, so a damped step
//! settles at the instantaneous equilibrium and the modes are those of the frozen stiffness.
//! Creep on the paper's design runs from the instantaneous to the relaxed equilibrium, and at
//! fixed D each branch relaxes with its own time constant.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::f64::consts::TAU;

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::harmonic::Harmonics;
use dea_analysis::linear::natural_frequency;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_analysis::viscous::{creep, instantaneous_equilibrium, viscous_modes};
use dea_dynamics::SineVoltages;
use dea_dynamics::strategies::actuator;
use dea_dynamics::{
    Actuator, Damping, Drive, Method, Model, Oscillator, Sampling, SimulationOptions,
    SolverOptions, ViscousModel, simulate, simulate_viscous,
};
use dea_material::{ElasticModel, MaxwellBranch, NeoHookean, StrainEnergy};
use proptest::prelude::*;

/// Branches with moduli `ratios` × μ and relaxation time τ.
fn with_branches(model: Model, ratios: &[f64], tau: f64) -> ViscousModel {
    let mu = model.actuator().material().elastic().shear_modulus();
    let b = ratios
        .iter()
        .map(|r| {
            MaxwellBranch::new(
                ElasticModel::NeoHookean(NeoHookean::new(r * mu).unwrap()),
                tau,
            )
            .unwrap()
        })
        .collect();
    ViscousModel::new(model, b).unwrap()
}

/// A model of `a` with mass 15 g and damping ratio 0.3 at its natural frequency, and its
/// period.
fn damped(a: Actuator) -> Option<(Model, f64)> {
    let m = 0.015;
    let f = natural_frequency(&Oscillator::new(a, m).ok()?, 0.0)
        .ok()?
        .frequency;
    let k = m * (TAU * f).powi(2);
    let zeta = 2.0 * 0.3 * (k * m).sqrt();
    Some((Model::new(a, m, Damping::Constant(zeta)).ok()?, 1.0 / f))
}

fn bdf(rtol: f64) -> SolverOptions {
    SolverOptions {
        method: Method::Bdf,
        rtol,
        atol: 1e-14,
        ..SolverOptions::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        // PROPTEST_CASES where it is set: the soak (`cargo xtask soak`).
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(6),
        ..ProptestConfig::default()
    })]

    #[test]
    fn fast_branches_give_the_elastic_run(a in actuator(), r in 0.1_f64..1.0) {
        let Some((model, period)) = damped(a) else { return Ok(()) };
        let Ok(fail) = failure(&a, &FailureOptions::default()) else { return Ok(()) };
        let drive = Drive::Constant { voltage: 0.5 * fail.voltage };
        let sampling = Sampling::Rate { rate: 40.0 / period, duration: 4.0 * period };
        let opts = SimulationOptions { solver: bdf(1e-9), ..SimulationOptions::default() };
        let elastic = simulate(&model, &drive, &sampling, &opts).unwrap();
        let v = with_branches(model, &[r, 0.5 * r], 1e-7 * period);
        let run = simulate_viscous(&v, &drive, &sampling, &opts, None).unwrap();
        let d0 = a.reference_position();
        let stroke = elastic.position.iter().map(|d| (d - d0).abs()).fold(0.0, f64::max);
        // Two BDF runs agree to their tolerances, not to D's round-off: each holds the
        // displacement to rtol of itself and atol (1e-14 m) absolutely, and a global error is
        // some ten local ones. A stroke of picometres (L0 = 1 m, H0 = 10 µm, 1 kPa: 0.16 pm)
        // is then held to about 1e-13 m, which a floor of 4 ε L0 (9e-16 m) asked to beat.
        let floor = 100.0 * opts.solver.atol + 4.0 * f64::EPSILON * a.geometry().support_length();
        for (p, q) in run.trajectory.position.iter().zip(&elastic.position) {
            prop_assert!((p - q).abs() <= 1e-4 * stroke + floor, "{p} against {q}, stroke {stroke}");
        }
    }

    #[test]
    fn slow_branches_are_springs_frozen_about_the_reference(a in actuator(), r in 0.1_f64..1.0) {
        let Some((model, period)) = damped(a) else { return Ok(()) };
        let Ok(fail) = failure(&a, &FailureOptions::default()) else { return Ok(()) };
        let phi = 0.5 * fail.voltage;
        let v = with_branches(model, &[r], 1e7 * period);
        let inst = instantaneous_equilibrium(v.film(), phi).unwrap();
        let relaxed = equilibrium(&a, phi, &EquilibriumOptions::default()).unwrap().position;
        let d0 = a.reference_position();
        // A stroke within a few units of D's round-off cannot order the three positions.
        if relaxed - d0 < 1e-9 * a.geometry().support_length() {
            return Ok(());
        }
        // The frozen springs may stiffen the film by less than the two equilibria's tolerances
        // (1e-13 L0 and 1e-15 of the travel's end): a soak drew a film pre-stretched 5.4 times,
        // whose tension's stiffness leaves the branch's 1.6e-16 m against a stroke of 1.7e-11 m.
        let slack = 1e-12 * a.geometry().support_length();
        prop_assert!(
            inst > d0 && inst < relaxed + slack,
            "the frozen film strokes less: {d0} {inst} {relaxed}"
        );
        let run = simulate_viscous(
            &v,
            &Drive::Constant { voltage: phi },
            &Sampling::Times(vec![0.0, 30.0 * period]),
            &SimulationOptions { solver: bdf(1e-10), ..SimulationOptions::default() },
            None,
        )
        .unwrap();
        let end = run.trajectory.position[1];
        // With a floor at the run's absolute tolerance (1e-14 m, a global error some ten
        // local ones) rather than D's round-off: a thin film at a small voltage strokes by
        // picometres.
        let floor = 100.0 * 1e-14 + 4.0 * f64::EPSILON * a.geometry().support_length();
        prop_assert!((end - inst).abs() <= 1e-5 * (relaxed - d0) + floor, "{end} against {inst}");
        // The modes: the frozen stiffness, by a central difference of the frozen force.
        let zero = vec![0.0; 4];
        let h = 1e-7 * a.geometry().support_length();
        let k = (v.restoring_force(d0 + h, 0.0, &zero).unwrap()
            - v.restoring_force(d0 - h, 0.0, &zero).unwrap())
            / (2.0 * h);
        let m = v.model().mass();
        let modes = viscous_modes(&v, 0.0).unwrap();
        let f = (k / m).sqrt() / TAU;
        prop_assert!((modes.frequency / f - 1.0).abs() < 1e-5, "{} against {f}", modes.frequency);
        let zeta = v.model().damping().at_frequency(0.0);
        let ratio = zeta / (2.0 * (k * m).sqrt());
        let got = modes.damping_ratio;
        prop_assert!(got.is_some_and(|g| (g / ratio - 1.0).abs() < 1e-4), "{got:?} against {ratio}");
    }
}

fn paper_viscous(taus: &[f64], ratio: f64, zeta: f64) -> ViscousModel {
    let model = Model::new(Actuator::paper(), 0.01516, Damping::Constant(zeta)).unwrap();
    let mu = 620e3;
    let b = taus
        .iter()
        .map(|t| {
            MaxwellBranch::new(
                ElasticModel::NeoHookean(NeoHookean::new(ratio * mu).unwrap()),
                *t,
            )
            .unwrap()
        })
        .collect();
    ViscousModel::new(model, b).unwrap()
}

#[test]
fn fast_branches_leave_the_elastic_modes() {
    let v = paper_viscous(&[1e-9], 0.5, 0.181);
    let modes = viscous_modes(&v, 1000.0).unwrap();
    let elastic = natural_frequency(&Oscillator::paper(), 1000.0).unwrap();
    assert!(
        (modes.frequency / elastic.frequency - 1.0).abs() < 1e-6,
        "{modes:?}"
    );
    assert!((modes.position - elastic.position).abs() < 1e-15);
}

#[test]
fn creep_runs_from_the_instantaneous_to_the_relaxed_equilibrium() {
    // One branch of half the modulus relaxing in 2 s; the ring-down (damping ratio about 0.5)
    // is over within 0.2 s.
    let v = paper_viscous(&[2.0], 0.5, 4.0);
    let c = creep(&v, 4000.0, 60.0, 50.0, &bdf(1e-9)).unwrap();
    let d0 = Actuator::paper().reference_position();
    assert!(d0 < c.instantaneous && c.instantaneous < c.relaxed);
    let d = &c.run.trajectory.position;
    let gap = c.relaxed - c.instantaneous;
    // At 0.3 s the block is near the instantaneous end (a fraction 1 − e^(−0.3/τ') of the
    // way, τ' the creep time, longer than τ); at 60 s it is at the relaxed end.
    let early = d[15];
    assert!(
        early > c.instantaneous - 1e-3 * gap && early < c.instantaneous + 0.2 * gap,
        "{early}"
    );
    assert!(
        (d.last().unwrap() - c.relaxed).abs() < 1e-6 * gap,
        "{} against {}",
        d.last().unwrap(),
        c.relaxed
    );
    // Creep is monotone once the ring-down is over.
    for w in d[15..].windows(2) {
        assert!(w[1] >= w[0] - 1e-12 * gap);
    }
}

#[test]
fn at_fixed_position_each_branch_relaxes_with_its_own_time() {
    // Weak branches barely couple to the motion: the real modes are −1/τ of each branch, four
    // times (two films, two directions), to the coupling's order.
    let taus = [0.1, 1.0, 10.0];
    let v = paper_viscous(&taus, 1e-5, 0.181);
    let modes = viscous_modes(&v, 0.0).unwrap();
    assert_eq!(modes.real_modes.len(), 12);
    for (i, t) in taus.iter().enumerate() {
        for r in &modes.real_modes[4 * i..4 * i + 4] {
            assert!((r * t + 1.0).abs() < 1e-3, "{r} against {}", -1.0 / t);
        }
    }
}

#[test]
fn the_dynamic_stiffness_meets_the_modes_and_both_limits() {
    use dea_analysis::viscous::{complex_stiffness, dynamic_stiffness};
    let v = paper_viscous(&[0.02, 0.3], 0.4, 0.181);
    let m = v.model().mass();
    let zeta = 0.181;
    // The vibration's eigenvalue solves M λ² + ζ λ + K*(λ) = 0.
    let modes = viscous_modes(&v, 0.0).unwrap();
    let (lr, li) = (
        -modes.damping_ratio.unwrap() * modes.frequency * TAU,
        modes.damped_frequency.unwrap() * TAU,
    );
    let (kr, ki) = complex_stiffness(&v, 0.0, (lr, li)).unwrap();
    let (l2r, l2i) = (lr * lr - li * li, 2.0 * lr * li);
    let (rr, ri) = (m * l2r + zeta * lr + kr, m * l2i + zeta * li + ki);
    assert!(rr.hypot(ri) < 1e-8 * kr.hypot(ki), "{rr} {ri}");
    // Slow motion sees the relaxed stiffness, fast motion the frozen springs; in between the
    // branches dissipate.
    let a = v.model().actuator();
    let relaxed = a.stiffness(a.reference_position(), 0.0).unwrap();
    let zero = vec![0.0; 8];
    let d0 = a.reference_position();
    let h = 1e-9;
    let frozen = (v.restoring_force(d0 + h, 0.0, &zero).unwrap()
        - v.restoring_force(d0 - h, 0.0, &zero).unwrap())
        / (2.0 * h);
    let d = dynamic_stiffness(&v, 0.0, &[1e-6, 10.0, 1e7]).unwrap();
    assert!(
        (d[0].storage / relaxed - 1.0).abs() < 1e-6,
        "{d:?} {relaxed}"
    );
    assert!((d[2].storage / frozen - 1.0).abs() < 1e-6, "{d:?} {frozen}");
    assert!(d.iter().all(|p| p.equivalent_damping > 0.0));
    assert!(d[1].storage > d[0].storage && d[1].storage < d[2].storage);
}

#[test]
fn fast_branches_give_the_elastic_orbit() {
    use dea_analysis::forcing::SineForcing;
    use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
    use dea_analysis::viscous::{ViscousShootingOptions, viscous_orbit};
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    })
    .unwrap();
    let elastic =
        periodic_orbit(&Model::paper(), &forcing, None, &ShootingOptions::default()).unwrap();
    let v = paper_viscous(&[1e-7], 0.5, 0.181);
    let opts = ViscousShootingOptions {
        solver: bdf(1e-10),
        ..ViscousShootingOptions::default()
    };
    let o = viscous_orbit(&v, &forcing, None, &opts).unwrap();
    assert!(o.stable);
    assert!(
        (o.amplitude / elastic.amplitude - 1.0).abs() < 1e-4,
        "{} against {}",
        o.amplitude,
        elastic.amplitude
    );
    assert!((o.mean - elastic.mean).abs() < 1e-4 * elastic.amplitude);
}

/// A branch relaxing in 4.7e-4 of the natural period, the films the viscous rule gives to
/// BDF, shot at the scene's default rtol 1e-8: there the flow map wanders by 1e-10 to 5e-10
/// of L0 from one start to the next, above shooting's tolerance of 1e-11, and before the
/// stopping rule took that into account Newton's method stalled at 3 of these 5
/// frequencies. Each orbit is found in a few iterations and agrees with the one shot at
/// rtol 1e-10, which meets the tolerance outright.
#[test]
fn viscous_shooting_with_fast_branches() {
    use dea_analysis::forcing::SineForcing;
    use dea_analysis::viscous::{ViscousShootingOptions, viscous_orbit};
    let v = paper_viscous(&[1e-5], 300e3 / 620e3, 0.181);
    let shooting = |rtol: f64, atol: f64| ViscousShootingOptions {
        solver: SolverOptions { atol, ..bdf(rtol) },
        ..ViscousShootingOptions::default()
    };
    let (default, tight) = (shooting(1e-8, 1e-12), shooting(1e-10, 1e-14));
    for frequency in [22.0, 23.0, 24.0, 25.0, 26.0] {
        let forcing = SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2000.0,
            frequency,
        })
        .unwrap();
        let o = viscous_orbit(&v, &forcing, None, &default)
            .unwrap_or_else(|e| panic!("{frequency} Hz at rtol 1e-8: {e}"));
        let reference = viscous_orbit(&v, &forcing, None, &tight)
            .unwrap_or_else(|e| panic!("{frequency} Hz at rtol 1e-10: {e}"));
        assert!(
            o.iterations <= 6,
            "{frequency} Hz: {} iterations",
            o.iterations
        );
        assert!(
            (o.amplitude / reference.amplitude - 1.0).abs() < 1e-6,
            "{frequency} Hz: {} against {}",
            o.amplitude,
            reference.amplitude
        );
        assert!(o.stable && reference.stable);
    }
}

#[test]
fn a_small_biased_drive_is_the_linear_response_of_the_dynamic_stiffness() {
    use dea_analysis::forcing::SineForcing;
    use dea_analysis::viscous::{ViscousShootingOptions, complex_stiffness, viscous_orbit};
    let v = paper_viscous(&[0.02, 0.5], 0.4, 0.181);
    let (bias, ac, f) = (2000.0, 0.1, 30.0);
    let a = v.model().actuator();
    let eq = equilibrium(a, bias, &EquilibriumOptions::default()).unwrap();
    let r1 = a.split(eq.position).unwrap().electrical;
    let w = TAU * f;
    let (kr, ki) = complex_stiffness(&v, bias, (0.0, w)).unwrap();
    let m = v.model().mass();
    let denominator = (kr - m * w * w).hypot(ki + 0.181 * w);
    let linear = (2.0 * bias * ac * r1).abs() / denominator;
    let o = viscous_orbit(
        &v,
        &SineForcing::new(Sine {
            bias,
            amplitude: ac,
            frequency: f,
        })
        .unwrap(),
        None,
        &ViscousShootingOptions::default(),
    )
    .unwrap();
    assert!(
        (o.amplitude / linear - 1.0).abs() < 1e-3,
        "{} against {linear}",
        o.amplitude
    );
    assert!(o.stable && o.multipliers.len() == 10);
}

#[test]
fn the_instantaneous_path_is_the_frozen_equilibria_and_weak_branches_leave_the_elastic_failure() {
    use dea_analysis::failure::StaticPath;
    use dea_analysis::viscous::{InstantaneousPath, instantaneous_failure};
    let v = paper_viscous(&[1.0], 0.5, 0.181);
    let path = InstantaneousPath(v.film());
    let d0 = Actuator::paper().reference_position();
    for d in [d0 + 0.5e-3, d0 + 1.5e-3] {
        let phi = path.point(d).unwrap().voltage;
        let back = instantaneous_equilibrium(v.film(), phi).unwrap();
        assert!((back - d).abs() < 1e-12, "{back} against {d}");
    }
    let relaxed = failure(&Actuator::paper(), &FailureOptions::default()).unwrap();
    let frozen = instantaneous_failure(v.film(), &FailureOptions::default()).unwrap();
    assert!(frozen.voltage > relaxed.voltage, "{frozen:?} {relaxed:?}");
    let weak = paper_viscous(&[1.0], 1e-9, 0.181);
    let w = instantaneous_failure(weak.film(), &FailureOptions::default()).unwrap();
    assert_eq!(w.mode, relaxed.mode);
    assert!(
        (w.voltage / relaxed.voltage - 1.0).abs() < 1e-7,
        "{w:?} {relaxed:?}"
    );
}

/// g(s) = M s² + ζ s + K*(s) on the real axis, the small-signal problem's characteristic
/// function (its roots are the vibration's eigenvalues; `complex_stiffness` eliminates the
/// branches' states by Cramer's rule, not by an eigendecomposition), with its scale.
fn characteristic(v: &ViscousModel, bias: f64, zeta: f64, s: (f64, f64)) -> ((f64, f64), f64) {
    use dea_analysis::viscous::complex_stiffness;
    let m = v.model().mass();
    let (kr, ki) = complex_stiffness(v, bias, s).unwrap();
    let (sr, si) = s;
    let (s2r, s2i) = (sr * sr - si * si, 2.0 * sr * si);
    let g = (m * s2r + zeta * sr + kr, m * s2i + zeta * si + ki);
    (
        g,
        m * sr.hypot(si).powi(2) + zeta * sr.hypot(si) + kr.hypot(ki),
    )
}

/// Runs `f` on a thread with a 2 MiB stack, the size of a parallel study's threads.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap()
}

/// The paper's film with Maxwell branches of 300 kPa relaxing in 1 ms … 100 s (log-spaced,
/// `k` of them), as the defects issue tried.
fn log_spaced(k: usize, damping: Damping) -> ViscousModel {
    let model = Model::new(Actuator::paper(), 0.01516, damping).unwrap();
    let b = (0..k)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let tau = 10f64.powf(-3.0 + 5.0 * i as f64 / (k - 1).max(1) as f64);
            MaxwellBranch::new(
                ElasticModel::NeoHookean(NeoHookean::new(300e3).unwrap()),
                tau,
            )
            .unwrap()
        })
        .collect();
    ViscousModel::new(model, b).unwrap()
}

#[test]
fn six_branches_answer_on_a_two_mebibyte_stack() {
    use dea_analysis::forcing::SineDrive;
    use dea_analysis::response::SteadyMethod;
    use dea_analysis::viscous::{ViscousResponseOptions, viscous_response};
    on_small_stack(|| {
        let v = log_spaced(6, Damping::Constant(0.181));
        // The modes: the pair solves the small-signal problem M λ² + ζ λ + K*(λ) = 0.
        let modes = viscous_modes(&v, 1000.0).unwrap();
        assert_eq!(modes.real_modes.len(), 24);
        let (f, zr) = (modes.frequency, modes.damping_ratio.unwrap());
        let lambda = (-zr * f * TAU, modes.damped_frequency.unwrap() * TAU);
        let (g, scale) = characteristic(&v, 1000.0, 0.181, lambda);
        assert!(g.0.hypot(g.1) < 1e-9 * scale, "{g:?} of {scale}");
        // Harmonic balance against shooting, about the resonance.
        let drive = SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2000.0,
        })
        .unwrap();
        let at = [0.4 * f, 0.5 * f, 0.6 * f];
        let by = |method| {
            let options = ViscousResponseOptions {
                method,
                ..ViscousResponseOptions::default()
            };
            viscous_response(&v, &drive, &at, &options)
        };
        let hb = by(SteadyMethod::HarmonicBalance(Harmonics::DEFAULT));
        let shot = by(SteadyMethod::Shooting);
        for ((_, p), (_, q)) in hb.iter().zip(&shot) {
            let (p, q) = (p.as_ref().unwrap(), q.as_ref().unwrap());
            assert!(
                (p.amplitude / q.amplitude - 1.0).abs() < 1e-6,
                "{} against {}",
                p.amplitude,
                q.amplitude
            );
            assert_eq!(q.multipliers.len(), 26);
            assert!(p.stable && q.stable);
        }
        // Creep ends at the relaxed equilibrium (the slowest branch relaxes in 100 s; after
        // 20 of its times e⁻²⁰ of the way is left).
        let c = creep(&v, 3000.0, 2000.0, 0.05, &SolverOptions::default()).unwrap();
        let end = *c.run.trajectory.position.last().unwrap();
        let gap = c.relaxed - c.instantaneous;
        assert!(
            (end - c.relaxed).abs() < 1e-6 * gap,
            "{end} against {}",
            c.relaxed
        );
    });
}

#[test]
fn a_creep_near_the_relaxed_state_ends() {
    // The defects issue's creep: one branch of 300 kPa relaxing in 50 ms beside a Gent spring
    // of 300 kPa. Its step cap met a Jacobian on which nalgebra's Schur iteration never ended
    // past 1.5 s; to 10 s it must now end, at the relaxed equilibrium, and agree with a run at
    // a tenth of the tolerance.
    use dea_material::{Gent, Material};
    let paper = Actuator::paper();
    let gent = ElasticModel::Gent(Gent::new(300e3, 538.0).unwrap());
    let material = Material::new(
        gent,
        paper.material().relative_permittivity(),
        *paper.material().breakdown(),
    )
    .unwrap();
    let a = Actuator::new(*paper.geometry(), material).unwrap();
    let model = Model::new(a, 0.01516, Damping::Constant(0.181)).unwrap();
    let branch = MaxwellBranch::new(gent, 0.05).unwrap();
    let v = ViscousModel::new(model, vec![branch]).unwrap();
    let at = |rtol: f64| {
        let solver = SolverOptions {
            rtol,
            ..SolverOptions::default()
        };
        creep(&v, 3000.0, 10.0, 100.0, &solver).unwrap()
    };
    let (c, fine) = (at(1e-8), at(1e-9));
    let gap = c.relaxed - c.instantaneous;
    let end = *c.run.trajectory.position.last().unwrap();
    assert!(
        (end - c.relaxed).abs() < 1e-8 * gap,
        "{end} against {}",
        c.relaxed
    );
    let worst = c
        .run
        .trajectory
        .position
        .iter()
        .zip(&fine.run.trajectory.position)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6 * gap, "{worst} of a creep of {gap}");
}

#[test]
fn eq12_on_a_viscous_film_is_overdamped_not_unstable() {
    // Eq. 12 gives 68 N s/m at 0 Hz and some 90 N s/m near the film's 50 Hz: far above the
    // critical 2 M ω ≈ 10 N s/m. The vibration's two eigenvalues are real, and they are the
    // real roots of the small-signal problem, found here by bisection on its sign changes;
    // every one of its roots is among the modes.
    let v = log_spaced(1, Damping::paper_eq12());
    let modes = viscous_modes(&v, 0.0).unwrap();
    assert!(modes.overdamped, "{modes:?}");
    assert_eq!((modes.damped_frequency, modes.damping_ratio), (None, None));
    assert_eq!(modes.real_modes.len(), 6);
    let zeta = v.model().damping().at_frequency(modes.frequency);
    let g = |s: f64| characteristic(&v, 0.0, zeta, (s, 0.0)).0.0;
    let mut roots = Vec::new();
    #[allow(clippy::cast_precision_loss)]
    let grid: Vec<f64> = (0..=4000)
        .map(|i| -10f64.powf(-1.0 + 6.0 * i as f64 / 4000.0))
        .collect();
    for w in grid.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        if g(lo).signum() == g(hi).signum() {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid).signum() == g(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = 0.5 * (lo + hi);
        // A root, not a pole of K* (where the sign changes through infinity).
        let (_, scale) = characteristic(&v, 0.0, zeta, (s, 0.0));
        if g(s).abs() < 1e-6 * scale {
            roots.push(s);
        }
    }
    // The two of the vibration and one of the branch that couples to the motion (the others,
    // −1/τ, cancel between K* and the branch's block): degree 2 + 4 less three.
    assert_eq!(roots.len(), 3, "{roots:?}");
    for r in roots {
        assert!(
            modes.real_modes.iter().any(|m| (m / r - 1.0).abs() < 1e-8),
            "{r} not among {:?}",
            modes.real_modes
        );
    }
}

#[test]
fn eq12_where_it_is_light_gives_the_fixed_point_of_the_pair() {
    // A block of 60 g lowers the vibration into Eq. 12's light band (15–35 Hz), where ζ is a
    // few N s/m at most and the vibration underdamped. The pair solves the small-signal
    // problem at ζ evaluated at its own damped frequency.
    let model = Model::new(Actuator::paper(), 0.06, Damping::paper_eq12()).unwrap();
    let branch = MaxwellBranch::new(
        ElasticModel::NeoHookean(NeoHookean::new(100e3).unwrap()),
        0.05,
    )
    .unwrap();
    let v = ViscousModel::new(model, vec![branch]).unwrap();
    let modes = viscous_modes(&v, 0.0).unwrap();
    assert!(!modes.overdamped, "{modes:?}");
    let fd = modes.damped_frequency.unwrap();
    let zeta = v.model().damping().at_frequency(fd);
    let lambda = (
        -modes.damping_ratio.unwrap() * modes.frequency * TAU,
        fd * TAU,
    );
    let (g, scale) = characteristic(&v, 0.0, zeta, lambda);
    assert!(g.0.hypot(g.1) < 1e-9 * scale, "{g:?} of {scale} at {fd} Hz");
}
