//! Property tests of the force balance over the whole valid design space, and the paper's
//! actuator.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use approx::assert_relative_eq;
use dea_dynamics::strategies::{actuator, extreme_actuator};
use dea_dynamics::{Actuator, DynamicsError, Model};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::{ElasticModel, Gent, Material, MaterialError, StrainEnergy};
use dea_numerics::ParameterError;
use proptest::prelude::*;

/// The natural voltage scale of a film, H0 √(μ/ε), in V.
fn voltage_scale(a: &Actuator) -> f64 {
    a.geometry().thickness()
        * (a.material().elastic().shear_modulus() / a.material().permittivity()).sqrt()
}

/// A position inside the admissible travel, a fraction u of the way along it.
fn inside(a: &Actuator, u: f64) -> f64 {
    let (lo, hi) = a.travel();
    lo + u * (hi - lo)
}

/// The size of the forces at D, for relative tolerances.
fn force_scale(a: &Actuator, d: f64, phi: f64) -> f64 {
    let s = a.split(d).unwrap();
    let (ta, tp) = (
        s.active.sin_theta.max(1e-300),
        s.passive.sin_theta.max(1e-300),
    );
    // r0 is a difference of two pulls; their sizes bound its rounding.
    let pull = |c: &dea_geometry::Cone, t: f64| {
        let [w1, _] = a
            .material()
            .elastic()
            .gradient(c.radial_stretch, c.hoop_stretch)
            .unwrap();
        2.0 * std::f64::consts::PI * a.geometry().block_radius() * a.geometry().thickness() * w1 * t
            / c.hoop_stretch
    };
    pull(&s.active, ta) + pull(&s.passive, tp) + (phi * phi * s.electrical).abs()
}

proptest! {
    /// R = M G = ∂Π/∂D, against a central difference of the potential.
    #[test]
    fn force_is_gradient_of_potential(a in actuator(), u in 0.02..0.98_f64, v in 0.0..2.0_f64) {
        let d = inside(&a, u);
        let phi = v * voltage_scale(&a);
        let (lo, hi) = a.travel();
        let h = 1e-4 * (hi - lo).min(a.geometry().film_width());
        let (pp, pm) = (a.potential(d + h, phi).unwrap(), a.potential(d - h, phi).unwrap());
        let fd = (pp - pm) / (2.0 * h);
        let r = a.restoring_force(d, phi).unwrap();
        let scale = force_scale(&a, d, phi);
        // Truncation of the difference, plus its rounding: Π itself can be many times R h
        // (flat cones, where R ≈ T D / w while Π ≈ T w), and each Π carries a few ulps.
        let rounding = 8.0 * f64::EPSILON * (pp.abs() + pm.abs()) / (2.0 * h);
        prop_assert!((r - fd).abs() <= 1e-5 * scale + rounding, "R {r} vs dPi/dD {fd} (scale {scale})");
    }

    /// The analytic stiffness ∂R/∂D equals a central difference of R.
    #[test]
    fn stiffness_matches_finite_difference(a in actuator(), u in 0.02..0.98_f64, v in 0.0..2.0_f64) {
        let d = inside(&a, u);
        let phi = v * voltage_scale(&a);
        let (lo, hi) = a.travel();
        let h = 1e-6 * (hi - lo).min(a.geometry().film_width());
        let fd = (a.restoring_force(d + h, phi).unwrap() - a.restoring_force(d - h, phi).unwrap())
            / (2.0 * h);
        let k = a.stiffness(d, phi).unwrap();
        let scale = force_scale(&a, d, phi) / (hi - lo).min(a.geometry().film_width());
        prop_assert!((k - fd).abs() <= 1e-4 * (k.abs() + scale), "k {k} vs fd {fd}");
    }

    /// The reference position has no net force, lies inside the travel, and the static inverse
    /// holds the block in equilibrium (zero net force) everywhere above it.
    #[test]
    fn static_inverse_is_an_equilibrium(a in actuator(), u in 0.0..=1.0_f64) {
        let d0 = a.reference_position();
        let (lo, hi) = a.travel();
        prop_assert!(d0 > lo && d0 < hi);
        prop_assert!(a.restoring_force(d0, 0.0).unwrap().abs() <= 1e-9 * force_scale(&a, d0, 0.0));
        let d = d0 + u * (0.999 * hi + 0.001 * d0 - d0);
        let phi = a.static_voltage(d).unwrap();
        prop_assert!(phi.is_finite() && phi >= 0.0);
        let r = a.restoring_force(d, phi).unwrap();
        prop_assert!(r.abs() <= 1e-9 * force_scale(&a, d, phi), "R = {r} at D = {d}, phi = {phi}");
        // Below D0 no voltage holds the block: Φ² would be negative.
        let below = d0 - u.max(1e-3) * 0.999 * (d0 - lo);
        prop_assert!(
            matches!(a.static_voltage(below), Err(DynamicsError::BelowReference { .. })),
            "{:?} at D = {below}", a.static_voltage(below)
        );
    }

    /// Below the reference position no voltage holds the block: a typed error with both numbers.
    #[test]
    fn below_reference_is_an_error(a in actuator(), u in 0.01..0.99_f64) {
        let (lo, _) = a.travel();
        let d0 = a.reference_position();
        let d = lo + u * (d0 - lo);
        prop_assume!(d < d0 * (1.0 - 1e-9));
        match a.static_voltage(d) {
            Err(DynamicsError::BelowReference { position, reference }) => {
                prop_assert_eq!(position, d);
                prop_assert_eq!(reference, d0);
            }
            other => prop_assert!(false, "expected BelowReference, got {other:?}"),
        }
    }

    /// Equal pre-stretches make the actuator symmetric: D0 = L0 / 2.
    #[test]
    fn equal_prestretches_rest_half_way(a in actuator(), pre in 1.0..4.0_f64) {
        let mut p: GeometryParameters = (*a.geometry()).into();
        p.active_prestretch = pre;
        p.passive_prestretch = pre;
        let g = Geometry::new(p).unwrap();
        // A pre-stretch the material cannot hold (past its lock-up) has no actuator: a draw
        // that proptest sets aside and counts, not one that passes unseen.
        let sym = match Actuator::new(g, *a.material()) {
            Ok(sym) => sym,
            Err(e) => return Err(proptest::test_runner::TestCaseError::reject(format!("{e}"))),
        };
        let l0 = g.support_length();
        prop_assert!((sym.reference_position() - 0.5 * l0).abs() <= 1e-12 * l0);
    }

    /// At the extremes of the design space (pre-stretch 1 or 10, steep or flat cones) the force
    /// balance is finite everywhere on the travel, or the right typed error at its ends.
    #[test]
    fn extremes_are_finite(a in extreme_actuator(), u in 0.0..=1.0_f64, v in 0.0..100.0_f64) {
        let d = inside(&a, u);
        let phi = v * voltage_scale(&a);
        match a.split(d) {
            Ok(s) => {
                for x in [s.mechanical, s.electrical, s.d_mechanical, s.d_electrical] {
                    prop_assert!(x.is_finite(), "{s:?}");
                }
                prop_assert!(a.restoring_force(d, phi).unwrap().is_finite());
                prop_assert!(a.potential(d, phi).unwrap().is_finite());
            }
            // Only an end of the travel where a film locks up may fail, and only by lock-up.
            Err(DynamicsError::Material(MaterialError::LockUp { .. })) => {
                prop_assert!(u == 0.0 || u == 1.0);
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

#[test]
fn papers_actuator_reference_and_natural_frequency() {
    let a = Actuator::paper();
    // Equal films rest half way (the paper's 14 mm).
    let l0 = a.geometry().support_length();
    assert_relative_eq!(a.reference_position(), 0.5 * l0, max_relative = 1e-12);
    // The paper's block mass; the FFT peak of its Fig. 7d is 47.28 Hz.
    let k = a.stiffness(a.reference_position(), 0.0).unwrap();
    let fn_hz = (k / Model::paper().mass()).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        (fn_hz / 47.28 - 1.0).abs() < 2e-3,
        "natural frequency {fn_hz} Hz"
    );
}

#[test]
fn prestretch_exactly_one() {
    let mut p: GeometryParameters = Geometry::paper().into();
    p.active_prestretch = 1.0;
    let a = Actuator::new(Geometry::new(p).unwrap(), Material::oppo_band_8003()).unwrap();
    // The slacker active film lets the passive film pull the block past the middle.
    let l0 = a.geometry().support_length();
    assert!(a.reference_position() > 0.5 * l0);
    let phi = a
        .static_voltage(0.5 * (a.reference_position() + l0))
        .unwrap();
    assert!(phi.is_finite() && phi > 0.0);
    // Both films at pre-stretch 1: the symmetric actuator still rests half way.
    p.passive_prestretch = 1.0;
    let b = Actuator::new(Geometry::new(p).unwrap(), Material::oppo_band_8003()).unwrap();
    assert_relative_eq!(b.reference_position(), 0.5 * l0, max_relative = 1e-12);
}

#[test]
fn ends_of_travel_are_finite() {
    let a = Actuator::paper();
    // At D = 0 the active film is flat: its pull has no axial part and voltage does nothing.
    let s0 = a.split(0.0).unwrap();
    assert_relative_eq!(s0.electrical, 0.0);
    assert!(s0.mechanical < 0.0);
    let l0 = a.geometry().support_length();
    let s1 = a.split(l0).unwrap();
    assert!(s1.mechanical > 0.0 && s1.d_mechanical > 0.0);
    assert!(matches!(
        a.split(l0 * 1.004),
        Err(DynamicsError::Geometry(_))
    ));
    assert!(matches!(a.split(-1e-9), Err(DynamicsError::Geometry(_))));
}

#[test]
fn near_lock_up_the_travel_ends_before_the_frame() {
    // A film with a small J_lim locks up before the block reaches the frame: the travel ends
    // there, the force stays finite just inside, and the end itself is the lock-up error.
    let m = Material::new(
        ElasticModel::Gent(Gent::new(620e3, 3.0).unwrap()),
        2.7,
        *Material::oppo_band_8003().breakdown(),
    )
    .unwrap();
    let mut p: GeometryParameters = Geometry::paper().into();
    p.support_length = 0.025;
    let a = Actuator::new(Geometry::new(p).unwrap(), m).unwrap();
    let (lo, hi) = a.travel();
    assert!(lo > 0.0 && hi < 0.025, "travel {lo}..{hi}");
    let just_inside = hi - 1e-9 * (hi - lo);
    let s = a.split(just_inside).unwrap();
    assert!(s.mechanical.is_finite() && s.mechanical > 0.0);
    assert!(matches!(
        a.split(hi),
        Err(DynamicsError::Material(MaterialError::LockUp { .. }))
    ));
    // The static inverse climbs steeply towards the lock-up and stays finite.
    assert!(a.static_voltage(just_inside).unwrap().is_finite());
}

#[test]
fn locked_everywhere_is_an_error() {
    // A pre-stretch of 2 is past the lock-up of J_lim = 3 (I = 2·4 + 1/16 − 3 > 3).
    let m = Material::new(
        ElasticModel::Gent(Gent::new(620e3, 3.0).unwrap()),
        2.7,
        *Material::oppo_band_8003().breakdown(),
    )
    .unwrap();
    let mut p: GeometryParameters = Geometry::paper().into();
    p.active_prestretch = 2.0;
    assert!(matches!(
        Actuator::new(Geometry::new(p).unwrap(), m),
        Err(DynamicsError::PrestretchLocked { film: "active", .. })
    ));
}

#[test]
fn voltage_far_past_failure_is_finite_and_non_finite_voltage_is_an_error() {
    let a = Actuator::paper();
    // 1 MV, hundreds of times any failure voltage: the force is a large finite number.
    let r = a.restoring_force(0.02, 1e6).unwrap();
    assert!(r.is_finite() && r < 0.0);
    assert!(matches!(
        a.restoring_force(0.02, f64::NAN),
        Err(DynamicsError::InvalidParameter(ParameterError {
            name: "voltage",
            ..
        }))
    ));
}
