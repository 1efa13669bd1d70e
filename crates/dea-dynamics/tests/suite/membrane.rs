//! The membrane film against answers known without it: the flat film, the small-deflection
//! (logarithmic) profile, the narrow annulus that is the paper's cone, the energy whose
//! derivative the force is, and the solution at two tolerances.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::f64::consts::TAU;

use dea_dynamics::membrane::{MembraneError, MembraneFilm, MembraneOptions, Slack};
use dea_material::Material;
use proptest::prelude::*;

const H0: f64 = 0.224e-3;

fn material() -> Material {
    Material::oppo_band_8003()
}

/// The paper's film: A = 15 mm, B = 35 mm, λ = 1.5.
fn paper() -> MembraneFilm {
    MembraneFilm::new(&material(), H0, 1.5, 0.015, 0.035).unwrap()
}

/// T = σ1 h of the flat film at Φ, from the material's own Cauchy stress (not the membrane
/// code): h = H0/λ², E = Φ λ²/H0.
fn tension(m: &Material, thickness: f64, prestretch: f64, voltage: f64) -> f64 {
    let l = prestretch;
    let field = voltage * l * l / thickness;
    m.cauchy_stresses(l, l, field).unwrap()[0] * thickness / (l * l)
}

/// The cone's pull (Eq. 2's axial part) on the block at D: λ1 = λ √(1 + D²/w²), the hoop
/// stretch at λ, F = 2π A h σ1 sin θ with h = H0/(λ1 λ), from the material's Cauchy stress.
fn cone_force(m: &Material, a: f64, b: f64, prestretch: f64, d: f64, voltage: f64) -> f64 {
    let w = b - a;
    let l1 = prestretch * (1.0 + (d / w).powi(2)).sqrt();
    let field = voltage * l1 * prestretch / H0;
    let sigma = m.cauchy_stresses(l1, prestretch, field).unwrap()[0];
    TAU * a * H0 / (l1 * prestretch) * sigma * d / (d * d + w * w).sqrt()
}

#[test]
fn the_flat_film_is_uniform_and_pulls_nothing() {
    let film = paper();
    let options = MembraneOptions::default();
    for voltage in [0.0, 3000.0] {
        let e = film.solve(0.0, voltage, &options, None).unwrap();
        assert!(e.force.abs() < 1e-14, "F = {}", e.force);
        for p in film.profile(&e, 9, options.tolerance).unwrap() {
            assert!((p.stretch_1 - 1.5).abs() < 1e-12, "{p:?}");
            assert!((p.stretch_2 - 1.5).abs() < 1e-12, "{p:?}");
            assert!(p.height.abs() < 1e-15, "{p:?}");
            assert!((p.radius - 1.5 * p.reference_radius).abs() < 1e-15, "{p:?}");
        }
    }
}

#[test]
fn small_deflections_follow_the_logarithmic_profile() {
    // F/D → 2π T / ln(B/A), with an error that shrinks like D².
    let m = material();
    let options = MembraneOptions::default();
    for (a, b, voltage) in [
        (0.015, 0.035, 0.0),
        (0.015, 0.035, 3000.0),
        (0.01, 0.04, 1000.0),
    ] {
        let film = MembraneFilm::new(&m, H0, 1.5, a, b).unwrap();
        let expected = TAU * tension(&m, H0, 1.5, voltage) / (b / a).ln();
        let error = |d: f64| {
            let e = film.solve(d, voltage, &options, None).unwrap();
            (e.force / d / expected - 1.0).abs()
        };
        let (coarse, fine) = (error(4e-4), error(2e-4));
        assert!(fine < 2e-3, "A {a}, B {b}, Φ {voltage}: error {fine}");
        let ratio = coarse / fine;
        assert!(
            (3.6..4.4).contains(&ratio),
            "error ratio {ratio}, not 4 (D²)"
        );
    }
}

#[test]
fn a_narrow_annulus_is_the_cone() {
    // At one slope D/(B − A) = 0.6, the membrane's pull tends to the cone's as (B − A)/A → 0,
    // the difference shrinking in proportion.
    let m = material();
    let options = MembraneOptions::default();
    let a = 0.02;
    let difference = |width: f64, voltage: f64| {
        let b = a + width;
        let d = 0.6 * width;
        let film = MembraneFilm::new(&m, H0, 1.5, a, b).unwrap();
        let f = film.solve(d, voltage, &options, None).unwrap().force;
        (f / cone_force(&m, a, b, 1.5, d, voltage) - 1.0).abs()
    };
    for voltage in [0.0, 2000.0] {
        // (B − A)/A = 0.2, 0.05, 0.0125: the difference falls fourfold each time (it is about
        // (B − A)/(2A), as the small-deflection factor (B − A)/(A ln(B/A)) − 1 is).
        let d = [0.004, 0.001, 0.00025].map(|w| difference(w, voltage));
        for k in 0..2 {
            let ratio = d[k] / d[k + 1];
            assert!((3.5..4.5).contains(&ratio), "Φ {voltage}: {d:?}");
        }
        assert!(d[2] < 8e-3, "Φ {voltage}: {d:?}");
    }
}

#[test]
fn two_tolerances_agree_to_the_looser() {
    let film = paper();
    let tight = film
        .solve(0.01, 3000.0, &MembraneOptions::default(), None)
        .unwrap();
    let loose = film
        .solve(
            0.01,
            3000.0,
            &MembraneOptions {
                tolerance: 1e-7,
                ..MembraneOptions::default()
            },
            None,
        )
        .unwrap();
    let rel = (loose.force / tight.force - 1.0).abs();
    assert!(rel < 1e-6, "{rel}");
    assert!(rel > 0.0, "the two tolerances gave the same bits");
    // A warm start lands on the same equilibrium in fewer iterations.
    let warm = film
        .solve(0.01, 3000.0, &MembraneOptions::default(), Some(loose.start))
        .unwrap();
    assert!((warm.force / tight.force - 1.0).abs() < 1e-9);
    assert!(warm.iterations <= tight.iterations);
}

#[test]
fn bad_films_and_slack_films_are_refused_by_name() {
    let m = material();
    assert!(matches!(
        MembraneFilm::new(&m, H0, 1.5, 0.03, 0.02),
        Err(MembraneError::Annulus { .. })
    ));
    let Err(MembraneError::Invalid(p)) = MembraneFilm::new(&m, -1.0, 1.5, 0.01, 0.02) else {
        panic!("a negative thickness")
    };
    assert_eq!(p.name, "thickness");
    // Twice the voltage whose Maxwell stress cancels the flat film's tension: no taut film.
    let film = paper();
    let t0 = tension(&m, H0, 1.5, 0.0);
    let slack = (t0 * H0 / (m.permittivity() * 1.5 * 1.5)).sqrt();
    let e = film.solve(0.005, 2.0 * slack, &MembraneOptions::default(), None);
    assert!(
        matches!(
            e,
            Err(MembraneError::NoTautMembrane {
                reason: Slack::MeridionalStress | Slack::MeridionalStiffness,
                ..
            })
        ),
        "{e:?}"
    );
    let Err(MembraneError::Invalid(p)) =
        film.solve(f64::NAN, 0.0, &MembraneOptions::default(), None)
    else {
        panic!("a NaN deflection")
    };
    assert_eq!(p.name, "deflection");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// F = ∂Π/∂D, by a central difference of the equilibrium energy over random films and
    /// voltages (up to half the voltage that would make the flat film slack), and the hoop
    /// stretch is the pre-stretch at both rims.
    #[test]
    fn the_force_is_the_derivative_of_the_energy(
        a in 0.005..0.03_f64,
        ratio in 1.2..4.0_f64,
        thickness in 0.05e-3..1e-3_f64,
        prestretch in 1.1..3.0_f64,
        slope in 0.05..1.0_f64,
        voltage_fraction in 0.0..0.5_f64,
    ) {
        let m = material();
        let b = a * ratio;
        let film = MembraneFilm::new(&m, thickness, prestretch, a, b).unwrap();
        // The flat film's tension at Φ: T(0) − ε Φ² λ² / H0 (Maxwell stress times h); half of
        // the voltage that cancels it.
        let t0 = tension(&m, thickness, prestretch, 0.0);
        let slack = (t0 * thickness / (m.permittivity() * prestretch * prestretch)).sqrt();
        let voltage = voltage_fraction * slack;
        let d = slope * (b - a);
        let options = MembraneOptions::default();
        let e = film.solve(d, voltage, &options, None).unwrap();
        let h = 1e-4 * (b - a);
        let energy = |x: f64| film.solve(x, voltage, &options, Some(e.start)).unwrap().energy;
        let derivative = (energy(d + h) - energy(d - h)) / (2.0 * h);
        prop_assert!((derivative / e.force - 1.0).abs() < 1e-5, "dΠ/dD {derivative} vs F {}", e.force);
        let p = film.profile(&e, 3, options.tolerance).unwrap();
        prop_assert!((p[0].stretch_2 - prestretch).abs() < 1e-12);
        prop_assert!((p[2].stretch_2 - prestretch).abs() < 1e-8, "{}", p[2].stretch_2);
        prop_assert!((p[2].radius - b).abs() < 1e-8 * b);
        prop_assert!(p[2].height.abs() < 1e-8 * b, "{}", p[2].height);
    }
}

/// At the rest position of symmetric designs (both films alike, D0 = L0/2 = 14 mm, no
/// voltage) the membrane's stiffness over the cone's (the crate's `Actuator`, Eq. 8) is within
/// 1 % of the small-deflection factor (B − A)/(A ln(B/A)), though D0 is far from small: the
/// cone is too soft by about that factor, and its natural frequency by its square root
/// (docs/errata.md).
#[test]
fn at_rest_the_membrane_is_stiffer_than_the_cone_by_the_logarithmic_factor() {
    use dea_dynamics::Actuator;
    use dea_geometry::{Geometry, GeometryParameters};
    let m = material();
    let options = MembraneOptions::default();
    for (a, b) in [(0.015, 0.035), (0.010, 0.040), (0.020, 0.030)] {
        let film = MembraneFilm::new(&m, H0, 1.5, a, b).unwrap();
        let rest = film.solve(0.014, 0.0, &options, None).unwrap();
        // Both films pull alike at D0: the actuator's stiffness is twice one film's.
        let membrane = 2.0 * film.stiffness(&rest, &options).unwrap();
        let cone = Actuator::new(
            Geometry::new(GeometryParameters {
                block_radius: a,
                frame_radius: b,
                ..Geometry::paper().into()
            })
            .unwrap(),
            m,
        )
        .unwrap();
        assert!((cone.reference_position() - 0.014).abs() < 1e-12);
        let ratio = membrane / cone.stiffness(0.014, 0.0).unwrap();
        let factor = (b - a) / (a * (b / a).ln());
        assert!(
            (ratio / factor - 1.0).abs() < 0.01,
            "A {a}, B {b}: ratio {ratio}, factor {factor}"
        );
    }
}

/// The local margins (least stress, largest breakdown ratio, each with its place, and the two
/// critical voltages at the film's stretches) are the extremes of a fine scan of the meridian,
/// found from a coarse one.
#[test]
fn local_margins_are_the_extremes_of_the_meridian() {
    let m = material();
    let film = paper();
    let options = MembraneOptions::default();
    for (d, voltage) in [(0.014, 3000.0), (0.005, 1000.0), (0.02, 4000.0)] {
        let e = film.solve(d, voltage, &options, None).unwrap();
        let margins = film.local_margins(&e, 65, options.tolerance).unwrap();
        let fine = film.profile(&e, 4001, options.tolerance).unwrap();
        let (mut least, mut least_at) = (f64::INFINITY, 0.0);
        let (mut ratio, mut ratio_at) = (0.0_f64, 0.0);
        // The critical voltages at each point's stretches: Eq. 10's breakdown voltage, and the
        // voltage whose Maxwell stress ε (Φ λ1 λ2/H0)² equals the least stress without a field.
        let (mut breakdown, mut slack) = (f64::INFINITY, f64::INFINITY);
        for p in &fine {
            let s = p.stress_1.min(p.stress_2);
            if s < least {
                (least, least_at) = (s, p.reference_radius);
            }
            let critical = m
                .breakdown()
                .critical_field(p.stretch_1, p.stretch_2)
                .unwrap();
            let r = p.field / critical;
            if r > ratio {
                (ratio, ratio_at) = (r, p.reference_radius);
            }
            let b = m.breakdown().voltage(H0, p.stretch_1, p.stretch_2).unwrap();
            breakdown = breakdown.min(b);
            let [s1, s2] = m.cauchy_stresses(p.stretch_1, p.stretch_2, 0.0).unwrap();
            let v = H0 / (p.stretch_1 * p.stretch_2) * (s1.min(s2) / m.permittivity()).sqrt();
            slack = slack.min(v);
        }
        assert!(
            (margins.breakdown_voltage / breakdown - 1.0).abs() < 1e-6,
            "{margins:?} vs {breakdown}"
        );
        assert!(
            (margins.loss_of_tension_voltage / slack - 1.0).abs() < 1e-6,
            "{margins:?} vs {slack}"
        );
        let spacing = (fine[fine.len() - 1].reference_radius - fine[0].reference_radius) / 64.0;
        assert!(
            (margins.least_stress / least - 1.0).abs() < 1e-6,
            "{margins:?} vs {least}"
        );
        assert!((margins.least_stress_at.reference_radius - least_at).abs() <= spacing);
        assert!(
            (margins.breakdown_ratio / ratio - 1.0).abs() < 1e-6,
            "{margins:?} vs {ratio}"
        );
        assert!((margins.breakdown_at.reference_radius - ratio_at).abs() <= spacing);
    }
}

/// Both films alike: the block rests at mid-travel, by symmetry; the voltage softens the
/// active film, so the passive one pulls the block further (D grows with Φ), and the
/// actuator's stiffness at rest is twice one film's.
#[test]
fn the_membrane_actuator_rests_at_mid_travel_and_the_voltage_moves_it() {
    use dea_dynamics::membrane::MembraneActuator;
    use dea_geometry::Geometry;
    let actuator = MembraneActuator::new(&Geometry::paper(), &material()).unwrap();
    let options = MembraneOptions::default();
    let rest = actuator.equilibrium(0.0, &options).unwrap();
    assert!((rest.position - 0.014).abs() < 1e-9, "{}", rest.position);
    assert!(
        rest.restoring_force.abs() < 1e-8 * rest.active.force,
        "{}",
        rest.restoring_force
    );
    let film = actuator.active().stiffness(&rest.active, &options).unwrap();
    assert!((rest.stiffness / (2.0 * film) - 1.0).abs() < 1e-6);
    let mut last = rest.position;
    for voltage in [2000.0, 4000.0, 6000.0] {
        let e = actuator.equilibrium(voltage, &options).unwrap();
        assert!(e.restoring_force.abs() < 1e-8 * e.active.force, "{e:?}");
        assert!(
            e.position > last,
            "Φ {voltage}: D {} after {last}",
            e.position
        );
        assert!(e.stiffness > 0.0);
        last = e.position;
    }
}

/// The flat film's critical voltages are the uniform film's: Eq. 10's at λ, and the voltage
/// whose Maxwell stress equals the pre-stress, from the material's own laws.
#[test]
fn the_flat_films_critical_voltages_are_the_uniform_films() {
    let m = material();
    let film = paper();
    let options = MembraneOptions::default();
    let l = 1.5;
    let [s, _] = m.cauchy_stresses(l, l, 0.0).unwrap();
    let slack = H0 / (l * l) * (s / m.permittivity()).sqrt();
    let breakdown = m.breakdown().voltage(H0, l, l).unwrap();
    for voltage in [0.0, 3000.0] {
        let e = film.solve(0.0, voltage, &options, None).unwrap();
        let c = film.local_margins(&e, 9, options.tolerance).unwrap();
        assert!(
            (c.breakdown_voltage / breakdown - 1.0).abs() < 1e-12,
            "{c:?}"
        );
        assert!(
            (c.loss_of_tension_voltage / slack - 1.0).abs() < 1e-12,
            "{c:?}"
        );
    }
}

mod surrogate {
    use dea_dynamics::membrane::{
        MembraneActuator, MembraneError, MembraneFilm, MembraneOptions, MembraneSurrogate,
        SurrogateDomain,
    };
    use dea_geometry::{Geometry, GeometryParameters};
    use proptest::prelude::*;

    use super::material;

    /// The voltage that would make the flat film of `film` slack.
    fn flat_slack(film: &MembraneFilm) -> f64 {
        let o = MembraneOptions::default();
        let flat = film.solve(0.0, 0.0, &o, None).unwrap();
        film.local_margins(&flat, 9, o.tolerance)
            .unwrap()
            .loss_of_tension_voltage
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]

        /// Over random designs, the surrogate built to a tolerance agrees with the direct
        /// solution to it at random points of its domain (none of them a node), force and
        /// stiffness, and its own error estimate is within the tolerance.
        #[test]
        fn the_surrogate_agrees_with_the_direct_solution(
            a in 0.008..0.025_f64,
            ratio in 1.3..3.0_f64,
            l0 in 0.01..0.04_f64,
            prestretch in 1.2..2.5_f64,
            points in proptest::collection::vec((0.0..1.0_f64, 0.0..1.0_f64), 12),
        ) {
            let mut p: GeometryParameters = Geometry::paper().into();
            (p.block_radius, p.frame_radius, p.support_length) = (a, a * ratio, l0);
            (p.active_prestretch, p.passive_prestretch) = (prestretch, prestretch);
            let g = Geometry::new(p).unwrap();
            let actuator = MembraneActuator::new(&g, &material()).unwrap();
            let o = MembraneOptions::default();
            let tolerance = 1e-6;
            let domain = SurrogateDomain {
                positions: (0.3 * l0, 0.7 * l0),
                max_voltage: 0.4 * flat_slack(actuator.active()),
                tolerance,
            };
            let s = MembraneSurrogate::build(&actuator, &domain, &o).unwrap();
            prop_assert!(s.error() <= tolerance, "{s:?}");
            let mut scale = 0.0_f64;
            let mut worst = (0.0_f64, 0.0_f64);
            for (x, y) in points {
                let d = 0.3 * l0 + 0.4 * l0 * x;
                let v = domain.max_voltage * y;
                let b = actuator.balance(d, v, &o, None).unwrap();
                let (r, k) = s.restoring_force(d, v).unwrap();
                scale = scale.max(b.active.force.abs());
                worst.0 = worst.0.max((r - b.restoring_force).abs());
                worst.1 = worst.1.max(((k - b.stiffness) / b.stiffness).abs());
            }
            // The estimate is the worst of 35 points; these are others, so allow it twice.
            prop_assert!(worst.0 <= 2.0 * tolerance * scale, "force {worst:?} of {scale}");
            // The stiffness is the series' derivative: one order of the series less accurate.
            prop_assert!(worst.1 <= 1e-4, "stiffness {worst:?}");
        }
    }

    #[test]
    fn a_bad_domain_is_refused_by_name() {
        let actuator = MembraneActuator::new(&Geometry::paper(), &material()).unwrap();
        let o = MembraneOptions::default();
        let build = |positions, max_voltage, tolerance| {
            MembraneSurrogate::build(
                &actuator,
                &SurrogateDomain {
                    positions,
                    max_voltage,
                    tolerance,
                },
                &o,
            )
        };
        let name = |e: MembraneError| match e {
            MembraneError::Invalid(p) => p.name,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            name(build((0.0, 0.02), 1e3, 1e-8).unwrap_err()),
            "positions"
        );
        assert_eq!(
            name(build((0.02, 0.01), 1e3, 1e-8).unwrap_err()),
            "positions"
        );
        assert_eq!(
            name(build((0.01, 0.03), 1e3, 1e-8).unwrap_err()),
            "positions"
        );
        assert_eq!(
            name(build((0.01, 0.02), -1.0, 1e-8).unwrap_err()),
            "max_voltage"
        );
        assert_eq!(
            name(build((0.01, 0.02), 1e3, 0.0).unwrap_err()),
            "tolerance"
        );
        // A domain whose films cannot all be taut: the film's own refusal, with its D and Φ.
        let e = build((0.01, 0.02), 60e3, 1e-6).unwrap_err();
        assert!(
            matches!(
                e,
                MembraneError::NoTautMembrane { .. } | MembraneError::NotConverged { .. }
            ),
            "{e:?}"
        );
        let s = build((0.012, 0.016), 5e3, 1e-6).unwrap();
        assert_eq!(name(s.restoring_force(0.017, 0.0).unwrap_err()), "position");
        assert_eq!(name(s.restoring_force(0.014, 6e3).unwrap_err()), "voltage");
    }
}

/// The block's motion on membrane films, through the same integrators as the cone's.
mod motion {
    use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
    use dea_dynamics::{
        Actuator, Damping, Drive, DynamicsError, Films, Model, Sampling, SimulationOptions,
        SolverOptions, simulate_films as simulate,
    };

    const MASS: f64 = 0.01516;

    fn films(max_voltage: f64) -> MembraneFilms {
        let paper = Actuator::paper();
        let a = MembraneActuator::new(paper.geometry(), paper.material()).unwrap();
        MembraneFilms::new(a, max_voltage, 1e-8, MembraneOptions::default()).unwrap()
    }

    fn tight() -> SimulationOptions {
        SimulationOptions {
            solver: SolverOptions {
                rtol: 1e-10,
                atol: 1e-14,
                ..SolverOptions::default()
            },
            ..SimulationOptions::default()
        }
    }

    /// A small free vibration about the rest position has the period 2π √(M/k), with k the
    /// direct solution's stiffness at rest (not the surrogate's).
    #[test]
    fn a_small_free_vibration_has_the_direct_stiffness_period() {
        let f = films(1e3);
        let o = MembraneOptions::default();
        let rest = f.actuator().equilibrium(0.0, &o).unwrap();
        let period = std::f64::consts::TAU * (MASS / rest.stiffness).sqrt();
        let model = Model::new(f, MASS, Damping::Constant(0.0)).unwrap();
        let d0 = model.films().reference_position();
        let mut options = tight();
        options.initial = Some([d0 + 1e-7, 0.0]);
        let times: Vec<f64> = (0..=4000)
            .map(|i| 5.0 * period * f64::from(i) / 4000.0)
            .collect();
        let run = simulate(
            &model,
            &Drive::Constant { voltage: 0.0 },
            &Sampling::Times(times.clone()),
            &options,
        )
        .unwrap();
        // Downward crossings of D0, interpolated linearly between samples.
        let x: Vec<f64> = run.position.iter().map(|d| d - d0).collect();
        let crossings: Vec<f64> = (1..x.len())
            .filter(|&i| x[i - 1] > 0.0 && x[i] <= 0.0)
            .map(|i| times[i - 1] + (times[i] - times[i - 1]) * x[i - 1] / (x[i - 1] - x[i]))
            .collect();
        assert!(crossings.len() >= 4, "{crossings:?}");
        let measured =
            (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        assert!(
            (measured / period - 1.0).abs() < 1e-5,
            "period {measured} s against {period} s"
        );
    }

    /// Under a constant voltage with heavy damping the block settles at the direct solution's
    /// equilibrium.
    #[test]
    fn a_damped_run_settles_at_the_direct_equilibrium() {
        let f = films(3e3);
        let o = MembraneOptions::default();
        let expected = f.actuator().equilibrium(3e3, &o).unwrap().position;
        let model = Model::new(f, MASS, Damping::Constant(5.0)).unwrap();
        let run = simulate(
            &model,
            &Drive::Constant { voltage: 3e3 },
            &Sampling::Times(vec![0.0, 2.0]),
            &tight(),
        )
        .unwrap();
        let end = run.position[1];
        assert!((end - expected).abs() < 1e-9, "{end} against {expected}");
        assert!((end - model.films().reference_position()) > 1e-4);
    }

    /// Leaving the surrogate's domain, or a voltage above it, stops the run with an error
    /// that names the position or the voltage: never an extrapolated force.
    #[test]
    fn outside_the_surrogates_domain_is_an_error_by_name() {
        let model = Model::new(films(2e3), MASS, Damping::Constant(0.0)).unwrap();
        let d0 = model.films().reference_position();
        let name = |r: Result<_, DynamicsError>| match r {
            Err(DynamicsError::InvalidParameter(p)) => p.name,
            other => panic!("{other:?}"),
        };
        let options = SimulationOptions {
            initial: Some([d0, 30.0]),
            ..SimulationOptions::default()
        };
        let run = simulate(
            &model,
            &Drive::Constant { voltage: 0.0 },
            &Sampling::Times(vec![0.0, 0.01]),
            &options,
        );
        assert_eq!(name(run), "position");
        let run = simulate(
            &model,
            &Drive::Sine {
                bias: 0.0,
                amplitude: 3e3,
                frequency: 24.1,
            },
            &Sampling::Times(vec![0.0, 0.05]),
            &SimulationOptions::default(),
        );
        assert_eq!(name(run), "voltage");
    }

    /// A slow ramp of the voltage: the run stops at the active film's breakdown, where the
    /// film's own local margin (a direct solve) says the field reaches the law, near the
    /// static path's first failure (11.09 kV).
    #[test]
    fn a_ramp_stops_at_breakdown() {
        let f = films(12e3);
        let film = *f.actuator().active();
        let model = Model::new(f, MASS, Damping::Constant(0.181)).unwrap();
        let ramp = Drive::Custom(std::sync::Arc::new(|t| 2e4 * t));
        let run = simulate(
            &model,
            &ramp,
            &Sampling::Times(vec![0.0, 0.59]),
            &SimulationOptions::default(),
        )
        .unwrap();
        let ev = run.event.unwrap();
        assert_eq!(
            ev.kind,
            dea_dynamics::EventKind::ElectricalBreakdown,
            "{ev:?}"
        );
        let o = MembraneOptions::default();
        let e = film.solve(ev.position, ev.voltage, &o, None).unwrap();
        let m = film.local_margins(&e, 65, o.tolerance).unwrap();
        assert!((m.breakdown_ratio - 1.0).abs() < 1e-6, "{ev:?} {m:?}");
        assert!((ev.voltage / 11.09e3 - 1.0).abs() < 0.02, "{ev:?}");
    }
}
