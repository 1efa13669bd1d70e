//! The searches and checks on problems with known answers.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_numerics::{ParameterError, check, roots};
use proptest::prelude::*;

proptest! {
    /// Newton in a bracket finds the root of x³ + p x − q (increasing for p > 0) to its
    /// tolerance, checked by the residual's size against the slope.
    #[test]
    fn newton_finds_cubic_roots(p in 0.1_f64..10.0, root in -5.0_f64..5.0) {
        let q = root * root * root + p * root;
        let g = |x: f64| Ok::<_, ()>((x * x * x + p * x - q, 3.0 * x * x + p));
        let x = roots::newton_bracketed(g, (-6.0, 6.0), 1e-14, 200).unwrap();
        prop_assert!((x - root).abs() <= 1e-12 * (1.0 + root.abs()), "{x} vs {root}");
    }

    /// Bisection brackets the root of a decreasing line to the tolerance.
    #[test]
    fn bisection_brackets_the_root(root in 0.01_f64..0.99, tol in 1e-14_f64..1e-3) {
        let (lo, hi) = roots::bisect(|x| Ok::<_, ()>(root - x), (0.0, 1.0), root, tol, f64::INFINITY).unwrap();
        prop_assert!(lo <= root && root <= hi);
        prop_assert!(hi - lo <= tol);
    }

    /// Golden section finds the vertex of a parabola.
    #[test]
    fn golden_section_finds_the_vertex(top in 1.5_f64..9.5, rtol in 1e-10_f64..1e-4) {
        let (x, _) = roots::golden_section_max(|x| Ok::<_, ()>(-(x - top).powi(2)), (1.0, 10.0), rtol).unwrap();
        prop_assert!((x - top).abs() <= rtol * 10.0);
    }

    /// Every rule refuses what it must and names the parameter.
    #[test]
    fn checks_refuse_and_name(v in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), -1e9_f64..=0.0]) {
        prop_assert_eq!(check::positive("mass", v).unwrap_err().name, "mass");
        prop_assert!(check::fraction("rtol", v).is_err());
        if !v.is_finite() {
            prop_assert!(check::finite("bias", v).is_err());
        }
        if v < 0.0 || !v.is_finite() {
            prop_assert!(check::non_negative("zeta", v).is_err());
        }
    }
}

#[test]
fn errors_from_searches_pass_through() {
    let r = roots::newton_bracketed(|_| Err::<(f64, f64), _>("model"), (0.0, 1.0), 1e-9, 10);
    assert_eq!(r, Err("model"));
}

#[test]
fn lists_and_counts() {
    assert_eq!(
        check::increasing_positive("frequencies", &[]),
        Err(ParameterError::new(
            "frequencies",
            0.0,
            "a list of at least one value"
        ))
    );
    assert_eq!(
        check::increasing_positive("frequencies", &[2.0, 1.0])
            .unwrap_err()
            .value,
        1.0
    );
    assert_eq!(check::non_decreasing("times", &[0.0, 0.0, 1.0]), Ok(()));
    assert!(check::non_decreasing("times", &[-1.0]).is_err());
    assert_eq!(
        check::count("harmonics", 0, 1, 256, "between 1 and 256")
            .unwrap_err()
            .value,
        0.0
    );
    assert_eq!(check::fraction("rtol", 1.0).unwrap_err().name, "rtol");
    let text = ParameterError::new("mass", -1.0, "finite and greater than zero").to_string();
    assert_eq!(
        text,
        "invalid parameter mass = -1: must be finite and greater than zero"
    );
}
