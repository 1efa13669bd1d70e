//! Property tests of the material laws over their whole valid space.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use approx::assert_relative_eq;
use dea_material::strategies::{elastic_model, gent, log_uniform, material};
use dea_material::{ElasticModel, Gent, Material, MaterialError, NeoHookean, StrainEnergy};
use dea_numerics::ParameterError;
use proptest::prelude::*;

/// Central finite difference of f at x with a relative step.
fn central(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    let h = 1e-5 * x;
    (f(x + h) - f(x - h)) / (2.0 * h)
}

/// 1 − I/J_lim, or 1 for laws without a limit.
fn margin(model: &ElasticModel, l1: f64, l2: f64) -> f64 {
    match model {
        ElasticModel::Gent(g) => 1.0 - dea_material::invariant(l1, l2) / g.limiting_stretch(),
        ElasticModel::NeoHookean(_) => 1.0,
    }
}

proptest! {
    /// The gradient is the derivative of the energy, and the second derivative that of the
    /// gradient, wherever the energy is defined well away from lock-up; at or past lock-up every
    /// method returns the lock-up error.
    #[test]
    fn derivatives_match_finite_differences(
        model in elastic_model(), l1 in 1.0..6.0_f64, l2 in 1.0..6.0_f64,
    ) {
        let q = margin(&model, l1, l2);
        if q <= 0.0 {
            let is_lockup = matches!(model.energy(l1, l2), Err(MaterialError::LockUp { .. }));
            prop_assert!(is_lockup);
            let is_lockup = matches!(model.gradient(l1, l2), Err(MaterialError::LockUp { .. }));
            prop_assert!(is_lockup);
            return Ok(());
        }
        // Finite differences lose their accuracy right at the lock-up singularity.
        prop_assume!(q > 0.02);
        let [w1, w2] = model.gradient(l1, l2).unwrap();
        let fd1 = central(|x| model.energy(x, l2).unwrap(), l1);
        let fd2 = central(|x| model.energy(l1, x).unwrap(), l2);
        let scale = model.shear_modulus() * (l1 + l2) / q;
        prop_assert!((w1 - fd1).abs() <= 1e-6 * scale, "dW/dl1 {w1} vs {fd1}");
        prop_assert!((w2 - fd2).abs() <= 1e-6 * scale, "dW/dl2 {w2} vs {fd2}");
        let w11 = model.second_derivative_11(l1, l2).unwrap();
        let fd11 = central(|x| model.gradient(x, l2).unwrap()[0], l1);
        prop_assert!((w11 - fd11).abs() <= 1e-5 * scale / q, "d2W/dl1^2 {w11} vs {fd11}");
        // The mixed derivative both ways: ∂/∂λ2 of ∂W/∂λ1 and ∂/∂λ1 of ∂W/∂λ2.
        let w12 = model.second_derivative_12(l1, l2).unwrap();
        let fd12 = central(|x| model.gradient(l1, x).unwrap()[0], l2);
        let fd21 = central(|x| model.gradient(x, l2).unwrap()[1], l1);
        prop_assert!((w12 - fd12).abs() <= 1e-5 * scale / q, "d2W/dl1dl2 {w12} vs {fd12}");
        prop_assert!((w12 - fd21).abs() <= 1e-5 * scale / q, "d2W/dl2dl1 {w12} vs {fd21}");
    }

    /// The stresses are λ ∂W/∂λ minus the Maxwell stress, with ∂W/∂λ taken by a finite
    /// difference of the energy rather than from the gradient the stresses use.
    #[test]
    fn stresses_are_energy_derivatives_minus_maxwell(
        m in material(), l1 in 1.0..4.0_f64, l2 in 1.0..4.0_f64, field in 0.0..3e8_f64,
    ) {
        let q = margin(m.elastic(), l1, l2);
        prop_assume!(q > 0.02);
        let [s1, s2] = m.cauchy_stresses(l1, l2, field).unwrap();
        let w = |a: f64, b: f64| m.elastic().energy(a, b).unwrap();
        let maxwell = dea_material::VACUUM_PERMITTIVITY * m.relative_permittivity() * field * field;
        let e1 = l1 * central(|x| w(x, l2), l1) - maxwell;
        let e2 = l2 * central(|x| w(l1, x), l2) - maxwell;
        let scale = m.elastic().shear_modulus() * (l1 * l1 + l2 * l2) / q + maxwell;
        prop_assert!((s1 - e1).abs() <= 1e-6 * scale, "sigma1 {s1} vs {e1}");
        prop_assert!((s2 - e2).abs() <= 1e-6 * scale, "sigma2 {s2} vs {e2}");
    }

    /// Gent tends to neo-Hookean as J_lim grows: W_Gent − W_nH = (μ/2) I (I/(2 J_lim) + ...),
    /// so the relative difference is below I / J_lim for I < J_lim / 2.
    #[test]
    fn gent_tends_to_neo_hookean(
        mu in log_uniform(1e3, 1e8), j in log_uniform(1e3, 1e12),
        l1 in 1.0..6.0_f64, l2 in 1.0..6.0_f64,
    ) {
        let i = dea_material::invariant(l1, l2);
        prop_assume!(i > 1e-6 && i < 0.5 * j);
        let g = Gent::new(mu, j).unwrap();
        let n = NeoHookean::new(mu).unwrap();
        let (wg, wn) = (g.energy(l1, l2).unwrap(), n.energy(l1, l2).unwrap());
        prop_assert!(wg >= wn * (1.0 - 1e-12), "Gent stiffens: {wg} < {wn}");
        prop_assert!((wg - wn) / wn <= i / j + 1e-9, "rel diff {} vs I/J {}", (wg - wn) / wn, i / j);
        let (gg, gn) = (g.gradient(l1, l2).unwrap(), n.gradient(l1, l2).unwrap());
        prop_assert!((gg[0] - gn[0]).abs() <= 2.0 * i / j * gn[0].abs() + 1e-9 * mu);
    }

    /// At the loss-of-tension voltage the hoop stress is zero; just below it is positive.
    #[test]
    fn hoop_stress_vanishes_at_loss_of_tension(
        m in material(), h0 in log_uniform(1e-6, 1e-2), l1 in 1.0..4.0_f64, l2 in 1.0..4.0_f64,
    ) {
        prop_assume!(margin(m.elastic(), l1, l2) > 1e-3);
        let phi = m.loss_of_tension_voltage(h0, l1, l2).unwrap();
        prop_assert!(phi.is_finite() && phi >= 0.0);
        let [w1, w2] = m.elastic().gradient(l1, l2).unwrap();
        let hoop0 = l2 * w2;
        let at = m.cauchy_stresses(l1, l2, m.true_field(phi, h0, l1, l2).unwrap()).unwrap()[1];
        prop_assert!(at.abs() <= 1e-9 * (hoop0 + (l1 * w1).abs()), "hoop {at} vs {hoop0}");
        if phi > 0.0 {
            let below = m.true_field(0.99 * phi, h0, l1, l2).unwrap();
            prop_assert!(m.cauchy_stresses(l1, l2, below).unwrap()[1] > 0.0);
        }
    }

    /// At the breakdown voltage the true field equals the law's critical field.
    #[test]
    fn breakdown_voltage_gives_critical_field(
        m in material(), h0 in log_uniform(1e-6, 1e-2), l1 in 1.0..6.0_f64, l2 in 1.0..6.0_f64,
    ) {
        let phi = m.breakdown_voltage(h0, l1, l2).unwrap();
        let field = m.true_field(phi, h0, l1, l2).unwrap();
        let critical = m.breakdown().critical_field(l1, l2).unwrap();
        prop_assert!((field - critical).abs() <= 1e-12 * critical);
    }

    /// `holds` is sound: where it says |Φ| is below both critical voltages, both (from their
    /// own methods, with the square root and the power) exceed |Φ|. And it decides: below
    /// Φ_LT and below Φ_EB shrunk by its bound's documented slack, √(a^f / (1 + f (a − 1)))
    /// for the area stretch a and f the fraction of 2n, each by 10⁻⁶, it says so.
    #[test]
    fn holds_is_sound_and_decides(
        m in material(), h0 in log_uniform(1e-6, 1e-2), l1 in 1.0..4.0_f64, l2 in 1.0..4.0_f64,
        r in 0.5..1.5_f64, sign in prop_oneof![Just(1.0), Just(-1.0)],
    ) {
        prop_assume!(margin(m.elastic(), l1, l2) > 1e-6);
        let lt = m.loss_of_tension_voltage(h0, l1, l2).unwrap();
        let eb = m.breakdown_voltage(h0, l1, l2).unwrap();
        let phi = sign * r * lt.min(eb);
        if m.holds(h0, l1, l2, phi) {
            prop_assert!(phi.abs() < lt && phi.abs() < eb, "Φ = {phi}, Φ_LT = {lt}, Φ_EB = {eb}");
        }
        let (a, e) = (l1 * l2, 2.0 * m.breakdown().exponent());
        let f = e - e.floor();
        let slack = (a.powf(f) / (1.0 + f * (a - 1.0))).sqrt();
        let below = (1.0 - 1e-6) * lt.min(eb * slack);
        prop_assert!(m.holds(h0, l1, l2, sign * below), "Φ = {below}, Φ_LT = {lt}, Φ_EB = {eb}");
        prop_assert!(!m.holds(h0, l1, l2, lt) && !m.holds(h0, l1, l2, -eb));
    }

    /// The limit stretch of a Gent law is where the invariant reaches J_lim: just inside it the
    /// energy is defined, just outside it is the lock-up error carrying I and J_lim.
    #[test]
    fn lock_up_boundary_is_exact(g in gent(), l2 in 1.0..3.0_f64) {
        let limit = g.limit_stretch_1(l2).unwrap();
        prop_assume!(limit > l2 * (1.0 + 1e-6));
        let inside = g.energy(limit * (1.0 - 1e-9), l2);
        prop_assert!(inside.clone().is_ok_and(f64::is_finite), "inside: {inside:?}");
        match g.energy(limit * (1.0 + 1e-9), l2) {
            Err(MaterialError::LockUp { invariant, limit: j }) => {
                prop_assert!(invariant >= j);
                prop_assert_eq!(j, g.limiting_stretch());
            }
            other => prop_assert!(false, "expected lock-up, got {other:?}"),
        }
    }
}

#[test]
fn unstretched_film_is_stress_free() {
    let m = Material::oppo_band_8003();
    let [s1, s2] = m.cauchy_stresses(1.0, 1.0, 0.0).unwrap();
    assert_relative_eq!(s1, 0.0, epsilon = 1e-9);
    assert_relative_eq!(s2, 0.0, epsilon = 1e-9);
    // With no stretch there is no hoop tension to lose.
    assert_relative_eq!(
        m.loss_of_tension_voltage(1e-4, 1.0, 1.0).unwrap(),
        0.0,
        epsilon = 1e-9
    );
}

#[test]
fn paper_eq9_in_the_papers_form() {
    // Eq. 9 as printed, evaluated independently of the crate's general form.
    let m = Material::oppo_band_8003();
    let (h0, lr, lp): (f64, f64, f64) = (0.224e-3, 1.6, 1.5);
    let (mu, j, eps): (f64, f64, f64) = (620e3, 538.0, 2.7 * 8.854_187_812_8e-12);
    let i = lr * lr + lp * lp + 1.0 / (lr * lr * lp * lp) - 3.0;
    let eq9 = h0 * (mu / eps * (lr.powi(-2) - lp.powi(-4) * lr.powi(-4)) / (1.0 - i / j)).sqrt();
    assert_relative_eq!(
        m.loss_of_tension_voltage(h0, lr, lp).unwrap(),
        eq9,
        max_relative = 1e-13
    );
    let eq10 = 97e6 * h0 * (lr * lp).powf(-0.52);
    assert_relative_eq!(
        m.breakdown_voltage(h0, lr, lp).unwrap(),
        eq10,
        max_relative = 1e-13
    );
}

#[test]
fn invalid_parameters_name_themselves() {
    let cases: Vec<(Result<(), MaterialError>, &str, f64)> = vec![
        (Gent::new(-1.0, 10.0).map(drop), "shear_modulus", -1.0),
        (Gent::new(1e5, 0.0).map(drop), "limiting_stretch", 0.0),
        (
            Gent::new(f64::NAN, 10.0).map(drop),
            "shear_modulus",
            f64::NAN,
        ),
        (
            NeoHookean::new(f64::INFINITY).map(drop),
            "shear_modulus",
            f64::INFINITY,
        ),
        (
            dea_material::BreakdownLaw::new(0.0, 0.5).map(drop),
            "breakdown_strength",
            0.0,
        ),
        (
            dea_material::BreakdownLaw::new(1e7, f64::NAN).map(drop),
            "breakdown_exponent",
            f64::NAN,
        ),
        (
            Material::new(
                *Material::oppo_band_8003().elastic(),
                0.5,
                *Material::oppo_band_8003().breakdown(),
            )
            .map(drop),
            "relative_permittivity",
            0.5,
        ),
    ];
    for (result, name, value) in cases {
        match result {
            Err(
                e @ MaterialError::InvalidParameter(ParameterError {
                    name: n, value: v, ..
                }),
            ) => {
                assert_eq!(n, name);
                assert!(v.to_bits() == value.to_bits(), "{name}: {v} vs {value}");
                assert!(e.to_string().contains(name), "{e}");
            }
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
}

#[test]
fn bad_states_are_errors_not_nan() {
    let m = Material::oppo_band_8003();
    for (l1, l2) in [
        (0.0, 1.0),
        (-1.0, 1.5),
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
    ] {
        assert!(matches!(
            m.elastic().energy(l1, l2),
            Err(MaterialError::InvalidState { .. })
        ));
        assert!(matches!(
            m.cauchy_stresses(l1, l2, 0.0),
            Err(MaterialError::InvalidState { .. })
        ));
    }
    assert!(matches!(
        m.cauchy_stresses(1.5, 1.5, f64::NAN),
        Err(MaterialError::InvalidState { name: "field", .. })
    ));
    assert!(matches!(
        m.true_field(f64::INFINITY, 1e-4, 1.5, 1.5),
        Err(MaterialError::InvalidState {
            name: "voltage",
            ..
        })
    ));
    // A neo-Hookean film stretched absurdly overflows: an error, not an infinity.
    let nh = NeoHookean::new(1e6).unwrap();
    assert!(nh.energy(1e200, 1e200).is_err());
}

#[test]
fn presets_round_trip_through_serde() {
    for m in [Material::oppo_band_8003(), Material::vhb_4910()] {
        let text = serde_json::to_string(&m).unwrap();
        assert_eq!(serde_json::from_str::<Material>(&text).unwrap(), m);
    }
}

#[test]
fn serde_rejects_invalid_materials() {
    let text = serde_json::to_string(&Material::oppo_band_8003()).unwrap();
    let base: serde_json::Value = serde_json::from_str(&text).unwrap();
    // Each invalid value is refused while deserializing, the key named in the message.
    let mut cases: Vec<(&str, serde_json::Value)> = Vec::new();
    let mut v = base.clone();
    v["relative_permittivity"] = serde_json::json!(0.5);
    cases.push(("relative_permittivity", v));
    let mut v = base.clone();
    v["breakdown_strength"] = serde_json::json!(-1.0);
    cases.push(("breakdown_strength", v));
    for key in ["shear_modulus", "limiting_stretch"] {
        let mut v = base.clone();
        assert!(v["elastic"].get(key).is_some(), "no {key} in {base}");
        v["elastic"][key] = serde_json::json!(0.0);
        cases.push((key, v));
    }
    for (key, v) in cases {
        let err = serde_json::from_value::<Material>(v)
            .unwrap_err()
            .to_string();
        assert!(err.contains(key), "{key}: {err}");
    }
}

proptest! {
    /// The combined radial derivatives equal the separate ones.
    #[test]
    fn radial_derivatives_are_gradient_and_second_derivative(m in elastic_model(), l1 in 1.0..6.0_f64, l2 in 1.0..6.0_f64) {
        match (m.radial_derivatives(l1, l2), m.gradient(l1, l2), m.second_derivative_11(l1, l2)) {
            (Ok([a, b]), Ok([g, _]), Ok(h)) => {
                prop_assert!((a - g).abs() <= 1e-12 * g.abs().max(1e-300));
                prop_assert!((b - h).abs() <= 1e-12 * h.abs());
            }
            (Err(e1), Err(e2), _) => prop_assert_eq!(e1, e2),
            other => prop_assert!(false, "{other:?}"),
        }
    }

    /// The four together equal each alone (the Gent law shares one invariant among them).
    #[test]
    fn energy_and_derivatives_are_each_alone(m in elastic_model(), l1 in 1.0..6.0_f64, l2 in 1.0..6.0_f64) {
        match m.energy_and_derivatives(l1, l2) {
            Ok(d) => {
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1e-300);
                prop_assert!(close(d.energy, m.energy(l1, l2).unwrap()));
                let g = m.gradient(l1, l2).unwrap();
                prop_assert!(close(d.gradient[0], g[0]) && close(d.gradient[1], g[1]));
                prop_assert!(close(d.second_11, m.second_derivative_11(l1, l2).unwrap()));
                prop_assert!(close(d.second_12, m.second_derivative_12(l1, l2).unwrap()));
            }
            Err(e) => prop_assert_eq!(Err(e), m.gradient(l1, l2)),
        }
    }
}
