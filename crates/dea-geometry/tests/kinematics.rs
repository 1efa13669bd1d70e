//! Property tests of the cone kinematics.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use approx::assert_relative_eq;
use dea_geometry::strategies::{extreme_geometry, geometry};
use dea_geometry::{Geometry, GeometryError, GeometryParameters};
use dea_numerics::ParameterError;
use proptest::prelude::*;

proptest! {
    /// λr = λpre / cos θ, sin²θ + cos²θ = 1, and the derivatives match central differences,
    /// for both films anywhere on the travel.
    #[test]
    fn cone_identities(g in geometry(), u in 0.0..=1.0_f64) {
        let l0 = g.support_length();
        let d = u * l0;
        let w = g.film_width();
        for (cone, pre, height) in [
            (g.active_cone(d).unwrap(), g.active_prestretch(), d),
            (g.passive_cone(d).unwrap(), g.passive_prestretch(), l0 - d),
        ] {
            let cos = w / (w * w + height * height).sqrt();
            prop_assert!((cone.radial_stretch - pre / cos).abs() <= 1e-12 * cone.radial_stretch);
            prop_assert!((cone.sin_theta.powi(2) + cos * cos - 1.0).abs() <= 1e-12);
            prop_assert_eq!(cone.hoop_stretch, pre);
        }
        // Derivatives, away from the ends where a central difference would leave the travel.
        let h = 1e-6 * l0;
        if d > 2.0 * h && d < l0 - 2.0 * h {
            let (am, ap) = (g.active_cone(d - h).unwrap(), g.active_cone(d + h).unwrap());
            let (pm, pp) = (g.passive_cone(d - h).unwrap(), g.passive_cone(d + h).unwrap());
            let (a, p) = (g.active_cone(d).unwrap(), g.passive_cone(d).unwrap());
            let fd = |x: f64, y: f64| (y - x) / (2.0 * h);
            let tol = |v: f64, scale: f64| 1e-6 * (v.abs() + scale);
            let s = 1.0 / w.min(l0);
            prop_assert!((a.d_radial_stretch - fd(am.radial_stretch, ap.radial_stretch)).abs()
                <= tol(a.d_radial_stretch, g.active_prestretch() * s));
            prop_assert!((a.d_sin_theta - fd(am.sin_theta, ap.sin_theta)).abs()
                <= tol(a.d_sin_theta, s));
            prop_assert!((p.d_radial_stretch - fd(pm.radial_stretch, pp.radial_stretch)).abs()
                <= tol(p.d_radial_stretch, g.passive_prestretch() * s));
            prop_assert!((p.d_sin_theta - fd(pm.sin_theta, pp.sin_theta)).abs()
                <= tol(p.d_sin_theta, s));
        }
    }

    /// At the extremes (steep or flat cones, pre-stretch 1 or 10) every value is finite, the
    /// stretches are at least the pre-stretch and the sines lie in [0, 1].
    #[test]
    fn extremes_stay_finite(g in extreme_geometry(), u in 0.0..=1.0_f64) {
        let d = u * g.support_length();
        for c in [g.active_cone(d).unwrap(), g.passive_cone(d).unwrap()] {
            prop_assert!(c.radial_stretch.is_finite() && c.radial_stretch >= c.hoop_stretch);
            prop_assert!((0.0..=1.0).contains(&c.sin_theta));
            prop_assert!(c.d_radial_stretch.is_finite() && c.d_sin_theta.is_finite());
        }
    }

    /// The inverse of Eq. 5 returns the height that gives the stretch.
    #[test]
    fn height_inverts_eq5(g in geometry(), u in 0.0..=1.0_f64) {
        let d = u * g.support_length();
        let c = g.active_cone(d).unwrap();
        let back = g.height_at_radial_stretch(g.active_prestretch(), c.radial_stretch).unwrap();
        prop_assert!((back - d).abs() <= 1e-6 * g.film_width() + 1e-9 * d);
    }
}

#[test]
fn ends_of_travel() {
    let g = Geometry::paper();
    // D = 0: the active film is flat, at its pre-stretch, and pulls with no axial component.
    let a = g.active_cone(0.0).unwrap();
    assert_relative_eq!(a.radial_stretch, 1.5);
    assert_relative_eq!(a.sin_theta, 0.0);
    assert_relative_eq!(a.d_radial_stretch, 0.0);
    // D = L0: the passive film is flat.
    let l0 = g.support_length();
    let p = g.passive_cone(l0).unwrap();
    assert_relative_eq!(p.radial_stretch, 1.5);
    assert_relative_eq!(p.sin_theta, 0.0);
    for d in [-1e-12, l0 * (1.0 + 1e-12), f64::NAN, f64::INFINITY] {
        assert!(matches!(
            g.active_cone(d),
            Err(GeometryError::PositionOutOfRange { .. })
        ));
        assert!(matches!(
            g.passive_cone(d),
            Err(GeometryError::PositionOutOfRange { .. })
        ));
    }
}

#[test]
fn invalid_geometries_name_the_parameter() {
    let base: GeometryParameters = Geometry::paper().into();
    type Edit = fn(&mut GeometryParameters);
    let cases: [(&str, Edit, f64); 8] = [
        ("block_radius", |p| p.block_radius = 0.0, 0.0),
        ("frame_radius", |p| p.frame_radius = f64::NAN, f64::NAN),
        ("support_length", |p| p.support_length = -1.0, -1.0),
        ("thickness", |p| p.thickness = f64::INFINITY, f64::INFINITY),
        ("active_prestretch", |p| p.active_prestretch = 0.99, 0.99),
        (
            "passive_prestretch",
            |p| p.passive_prestretch = f64::NAN,
            f64::NAN,
        ),
        ("thickness", |p| p.thickness = 0.0, 0.0),
        (
            "support_length",
            |p| p.support_length = f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
    ];
    for (name, edit, value) in cases {
        let mut p = base;
        edit(&mut p);
        match Geometry::new(p) {
            Err(
                e @ GeometryError::InvalidParameter(ParameterError {
                    name: n, value: v, ..
                }),
            ) => {
                assert_eq!(n, name);
                assert_eq!(v.to_bits(), value.to_bits());
                assert!(e.to_string().contains(name), "{e}");
            }
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
    let mut p = base;
    p.block_radius = p.frame_radius;
    assert!(matches!(
        Geometry::new(p),
        Err(GeometryError::BlockLargerThanFrame { .. })
    ));
}

#[test]
fn serde_rejects_invalid_geometry() {
    // The paper's design round-trips through JSON.
    let text = serde_json::to_string(&Geometry::paper()).unwrap();
    assert_eq!(
        serde_json::from_str::<Geometry>(&text).unwrap(),
        Geometry::paper()
    );
    // Each invalid value is refused while deserializing, with the key named in the message.
    for (key, bad) in [
        ("block_radius", "-0.015"),
        ("support_length", "0.0"),
        ("thickness", "-0.0001"),
        ("active_prestretch", "0.5"),
        ("passive_prestretch", "0.99"),
    ] {
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v[key] = serde_json::from_str(bad).unwrap();
        let err = serde_json::from_value::<Geometry>(v)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(key) && err.contains(bad.trim_end_matches(".0")),
            "{key}: {err}"
        );
    }
    // A block as wide as the frame.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["block_radius"] = serde_json::json!(Geometry::paper().frame_radius());
    let err = serde_json::from_value::<Geometry>(v)
        .unwrap_err()
        .to_string();
    assert!(err.contains("block"), "{err}");
}
