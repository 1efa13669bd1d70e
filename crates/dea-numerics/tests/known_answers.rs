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

mod chebyshev {
    use dea_numerics::chebyshev::{Series1, Series2, lobatto_points};

    fn sampled(lo: f64, hi: f64, n: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        lobatto_points(lo, hi, n).into_iter().map(f).collect()
    }

    /// A polynomial of degree n is its own interpolant of degree n, slope and all.
    #[test]
    fn a_polynomial_is_reproduced_exactly() {
        let p = |x: f64| 3.0 - 2.0 * x + 0.5 * x.powi(3) - 0.1 * x.powi(5);
        let dp = |x: f64| -2.0 + 1.5 * x * x - 0.5 * x.powi(4);
        let s = Series1::interpolate((-1.0, 3.0), &sampled(-1.0, 3.0, 5, p)).unwrap();
        for x in [-1.0, -0.3, 0.7, 2.2, 3.0] {
            let (f, df) = s.value_and_slope(x);
            assert!((f - p(x)).abs() < 1e-12 * p(x).abs().max(1.0), "{x}");
            assert!((df - dp(x)).abs() < 1e-11 * dp(x).abs().max(1.0), "{x}");
        }
        // T5's coefficient is the leading one's share: x⁵ = (10 T1 + 5 T3 + T5)/16 on [-1, 1];
        // here x = 1 + 2t, so c5 = −0.1 · 2⁵/16.
        assert!((s.coefficients()[5] + 0.1 * 32.0 / 16.0).abs() < 1e-12);
    }

    /// eˣ: the error falls geometrically with n, and the tail bounds it.
    #[test]
    fn a_smooth_function_converges_geometrically_and_its_tail_says_how_far() {
        let grid: Vec<f64> = (0..=200)
            .map(|i| -2.0 + 4.0 * f64::from(i) / 200.0)
            .collect();
        let error = |n: usize| {
            let s = Series1::interpolate((-2.0, 2.0), &sampled(-2.0, 2.0, n, f64::exp)).unwrap();
            let e = grid
                .iter()
                .map(|&x| (s.value(x) - x.exp()).abs())
                .fold(0.0, f64::max);
            (e, s.tail())
        };
        let (e6, t6) = error(6);
        let (e10, _) = error(10);
        assert!(e10 < 1e-3 * e6, "{e6} {e10}");
        assert!(e6 < t6 && t6 < 100.0 * e6, "error {e6}, tail {t6}");
    }

    /// A product on a rectangle, its x-slope too; a polynomial exactly.
    #[test]
    fn a_rectangle_s_series_is_the_tensor_product() {
        let (nx, ny) = (6, 3);
        let f = |x: f64, y: f64| x.powi(3) * y * y - 2.0 * x * y + 1.0;
        let fx = |x: f64, y: f64| 3.0 * x * x * y * y - 2.0 * y;
        let (xs, ys) = (lobatto_points(0.5, 2.0, nx), lobatto_points(-1.0, 1.0, ny));
        let v: Vec<f64> = ys
            .iter()
            .flat_map(|&y| xs.iter().map(move |&x| f(x, y)))
            .collect();
        let s = Series2::interpolate((0.5, 2.0), (-1.0, 1.0), nx, ny, &v).unwrap();
        for (x, y) in [(0.5, -1.0), (1.1, 0.3), (2.0, 1.0), (1.7, -0.6)] {
            let (g, gx) = s.value_and_slope_x(x, y);
            assert!((g - f(x, y)).abs() < 1e-12, "{x} {y}");
            assert!((gx - fx(x, y)).abs() < 1e-11, "{x} {y}");
        }
        let (tx, ty) = s.tails();
        // Degree 3 in x of 6, 2 in y of 3: the last two x coefficients vanish, and the last y
        // one does.
        assert!(tx < 1e-12, "{tx}");
        assert!(ty > 0.1, "{ty}");
    }

    #[test]
    fn bad_input_is_named() {
        let e = Series1::interpolate((1.0, 1.0), &[1.0, 2.0]).unwrap_err();
        assert_eq!(e.name, "domain");
        let e = Series1::interpolate((0.0, 1.0), &[1.0]).unwrap_err();
        assert_eq!(e.name, "values");
        let e = Series1::interpolate((0.0, 1.0), &[1.0, f64::NAN]).unwrap_err();
        assert_eq!(e.name, "values");
        let e = Series2::interpolate((0.0, 1.0), (0.0, 1.0), 2, 2, &[0.0; 8]).unwrap_err();
        assert_eq!(e.name, "values");
        let e = Series2::interpolate((0.0, 1.0), (0.0, 1.0), 2, 33, &[0.0; 102]).unwrap_err();
        assert_eq!(e.name, "ny");
    }
}
