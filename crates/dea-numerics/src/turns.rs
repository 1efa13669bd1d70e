//! The sine of an angle given in turns (cycles), sin(2π p), reduced in turns rather than in
//! radians.
//!
//! A drive's phase is worked out in cycles (f t, or f0 t + k t²/2 for a sweep), and every
//! force evaluation of a run asks for its sine. `(TAU * p).sin()` rounds 2π p first, an error
//! of half an ulp of 2π p (4.5e-13 rad at the end of the Fig. 7c sweep, 1255 cycles), and
//! then reduces that large argument by multiples of π/2, which took a tenth of the sweep's time
//! (docs/performance.md). In turns the reduction is exact: 4p rounded to the nearest integer q
//! leaves t = 4p − q with |t| ≤ ½, exactly, and sin(2π p) = ±sin(π t/2) or ±cos(π t/2) by q
//! mod 4; the two series on |π t/2| ≤ π/4 are Taylor's, truncated where their next term is
//! below 1e-16 of the result.

/// sin(2π p) for an angle p in turns; NaN for a p that is not finite.
///
/// Within 3 ulp of the exact sine of the p held, at any size of p (tested against a
/// double-double reference over 200 000 angles, whose worst was 2 ulp); `(TAU * p).sin()`
/// is off by up to half an ulp of 2π p in the angle, far more near a zero of a large p.
///
/// # Example
/// ```
/// use dea_numerics::turns::sin_turns;
/// assert_eq!(sin_turns(0.25), 1.0);
/// assert_eq!(sin_turns(1000.5), 0.0);
/// assert!((sin_turns(1.0 / 12.0) - 0.5).abs() <= 2.0 * f64::EPSILON * 0.5);
/// ```
#[must_use]
pub fn sin_turns(p: f64) -> f64 {
    // 4p + 1.5·2⁵² lies where the doubles are the integers, so the sum rounds 4p to the
    // nearest quarter turn q (exactly: 4p is exact), and its low bits hold q mod 4. This keeps
    // `f64::round` out of the common path: on the baseline x86-64 target it is a call into
    // libm, which a profile of the Fig. 7c sweep showed at 5 % of its time.
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    const LIMIT: f64 = 2_251_799_813_685_248.0; // 2⁵¹
    let scaled = 4.0 * p;
    if scaled.abs() >= LIMIT || scaled.is_nan() {
        // A multiple of 1/8 turn, or not finite: the whole turns off first.
        return if p.is_finite() {
            sin_turns(p - p.round())
        } else {
            f64::NAN
        };
    }
    let shifted = scaled + SHIFT;
    // t = 4p − q, exact (a multiple of 4p's ulp with |t| ≤ ½): sin(2π p) = ±sin(π t / 2)
    // or ±cos(π t / 2), by q mod 4.
    let t = scaled - (shifted - SHIFT);
    match shifted.to_bits() & 3 {
        0 => sin_quarter(t),
        1 => cos_quarter(t),
        2 => -sin_quarter(t),
        _ => -cos_quarter(t),
    }
}

/// sin(π t / 2) for |t| ≤ ½: the Taylor series of sin x at x = π t / 2 to x¹⁵, the powers of
/// π/2 folded into the coefficients (the next term is below 7e-17 of the result). The
/// polynomial in z = t² is evaluated by Estrin's scheme, in powers z, z², z⁴ whose products
/// are independent, rather than by Horner's chain of seven dependent multiply-adds: the caller
/// waits on the sine. (`f64::mul_add` is a call into libm on the baseline x86-64 target, so
/// none is used.)
#[inline]
fn sin_quarter(t: f64) -> f64 {
    let z = t * t;
    SIN[0] * t + (t * z) * estrin(z, [SIN[1], SIN[2], SIN[3], SIN[4], SIN[5], SIN[6], SIN[7]])
}

/// cos(π t / 2) for |t| ≤ ½: the Taylor series to x¹⁶ (the next term is below 3e-18).
#[inline]
fn cos_quarter(t: f64) -> f64 {
    let z = t * t;
    // 1 − x²/2 + x⁴ q, the last addition the largest.
    (1.0 + COS[1] * z)
        + (z * z) * estrin(z, [COS[2], COS[3], COS[4], COS[5], COS[6], COS[7], COS[8]])
}

/// c0 + c1 z + … + c6 z⁶ by Estrin's scheme.
#[inline]
fn estrin(z: f64, c: [f64; 7]) -> f64 {
    let z2 = z * z;
    let z4 = z2 * z2;
    (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z) + z4 * ((c[4] + c[5] * z) + z2 * c[6])
}

/// π/2 and its square.
const H: f64 = std::f64::consts::FRAC_PI_2;
const H2: f64 = H * H;
/// (−1)^k (π/2)^(2k+1) / (2k + 1)!, k = 0…7: sin(π t / 2) = Σ SIN[k] t^(2k+1).
const SIN: [f64; 8] = [
    H,
    -H * H2 / 6.0,
    H * H2 * H2 / 120.0,
    -H * H2 * H2 * H2 / 5040.0,
    H * H2 * H2 * H2 * H2 / 362_880.0,
    -H * H2 * H2 * H2 * H2 * H2 / 39_916_800.0,
    H * H2 * H2 * H2 * H2 * H2 * H2 / 6_227_020_800.0,
    -H * H2 * H2 * H2 * H2 * H2 * H2 * H2 / 1_307_674_368_000.0,
];
/// (−1)^k (π/2)^(2k) / (2k)!, k = 0…8: cos(π t / 2) = Σ COS[k] t^(2k).
const COS: [f64; 9] = [
    1.0,
    -H2 / 2.0,
    H2 * H2 / 24.0,
    -H2 * H2 * H2 / 720.0,
    H2 * H2 * H2 * H2 / 40_320.0,
    -H2 * H2 * H2 * H2 * H2 / 3_628_800.0,
    H2 * H2 * H2 * H2 * H2 * H2 / 479_001_600.0,
    -H2 * H2 * H2 * H2 * H2 * H2 * H2 / 87_178_291_200.0,
    H2 * H2 * H2 * H2 * H2 * H2 * H2 * H2 / 20_922_789_888_000.0,
];

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// sin(2π s) for |s| ≤ 1/2 in double-double: 2π s as hi + lo (the product's rounding
    /// error by fma, and 2π's own error), then sin(hi) + cos(hi) lo.
    fn reference(s: f64) -> f64 {
        // 2π − TAU, the error of TAU's rounding.
        const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;
        let hi = TAU * s;
        let lo = TAU.mul_add(s, -hi) + TAU_LO * s;
        hi.sin() + hi.cos() * lo
    }

    /// |got − want| in ulps of want (the spacing of doubles at |want|).
    fn ulps(got: f64, want: f64) -> f64 {
        let w = want.abs().max(f64::MIN_POSITIVE);
        let ulp = f64::from_bits(w.to_bits() + 1) - w;
        (got - want).abs() / ulp
    }

    #[test]
    fn it_is_within_three_ulp_of_a_double_double_reference() {
        // A deterministic walk over s in [−1/2, 1/2], added to integers of every size: the
        // reference needs s alone, as sin(2π (n + s)) = sin(2π s) exactly.
        let mut worst: f64 = 0.0;
        let mut u: u64 = 0x9E37_79B9_7F4A_7C15;
        for i in 0..200_000 {
            u = u
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            #[allow(clippy::cast_precision_loss)]
            let s = (u >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let n = [0.0, 1.0, -3.0, 1255.0, 1.0e6, -7.0e9, 2.8e14][i % 7];
            // n + s rounds s to p's ulp; the reference takes the s that p holds.
            let p = n + s;
            let s_held = p - n;
            let want = reference(s_held);
            let got = sin_turns(p);
            worst = worst.max(ulps(got, want));
            assert!(ulps(got, want) <= 3.0, "p = {p}: {got} against {want}");
        }
        // It is not exact everywhere either: a worst case of half an ulp or more shows that
        // the comparison sees rounding at all.
        assert!(worst >= 0.5, "worst {worst} ulp");
    }

    #[test]
    #[allow(clippy::float_cmp)] // exact values, compared exactly
    fn it_has_the_sines_exact_values_and_symmetry() {
        for n in [0.0, 1.0, 1255.0, -40.0] {
            assert_eq!(sin_turns(n), 0.0);
            assert_eq!(sin_turns(n + 0.25), 1.0);
            assert_eq!(sin_turns(n - 0.25), -1.0);
            assert_eq!(sin_turns(n + 0.5).abs(), 0.0);
        }
        for s in [1e-300, 1e-9, 0.01, 0.1, 0.2, 0.3, 0.45] {
            assert_eq!(sin_turns(-s), -sin_turns(s));
        }
        // From 2⁴⁹ turns on a double is a multiple of 1/8 turn: the other branch of the
        // rounding.
        assert_eq!(sin_turns(2_251_799_813_685_248.5).abs(), 0.0);
        assert_eq!(sin_turns(-1.0e17), 0.0);
        let eighth = sin_turns(2f64.powi(49) + 0.125);
        assert!(
            ulps(eighth, std::f64::consts::FRAC_1_SQRT_2) <= 3.0,
            "{eighth}"
        );
        assert!(sin_turns(f64::NAN).is_nan());
        assert!(sin_turns(f64::INFINITY).is_nan());
        assert!(sin_turns(f64::NEG_INFINITY).is_nan());
    }
}
