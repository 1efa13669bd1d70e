//! Scalar searches on a bracket, shared by every analysis that needs one: the static
//! equilibrium and the reference position (Newton), the failure crossing and the damping
//! identification (bisection), the resonance peak (golden section).
//!
//! Each search takes the function as a closure that may fail (`Result<_, E>`), so a model
//! error met inside a search is returned as it is, not turned into a number.

/// The root of an increasing function g on the bracket [lo, hi], with g(lo) < 0 ≤ g(hi), by
/// Newton's method safeguarded by the bracket: `g_and_slope(x)` returns (g(x), g′(x)); a Newton
/// step that leaves the bracket, or a slope that is not positive, is replaced by bisection.
/// The bracket shrinks at each step. Stops when a step or the bracket is within `tolerance`
/// (in x), and after `max_iterations` returns the last iterate.
///
/// # Example
/// ```
/// use dea_numerics::roots::newton_bracketed;
/// use approx::assert_relative_eq;
/// // The cube root of 3: x³ − 3 is increasing, negative at 1 and positive at 2.
/// let r = newton_bracketed(|x| Ok::<_, ()>((x * x * x - 3.0, 3.0 * x * x)), (1.0, 2.0), 1e-15, 100)?;
/// assert_relative_eq!(r, 3f64.cbrt(), max_relative = 1e-14);
/// # Ok::<(), ()>(())
/// ```
#[inline]
pub fn newton_bracketed<E>(
    mut g_and_slope: impl FnMut(f64) -> Result<(f64, f64), E>,
    (mut lo, mut hi): (f64, f64),
    tolerance: f64,
    max_iterations: usize,
) -> Result<f64, E> {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..max_iterations {
        let (g, slope) = g_and_slope(x)?;
        if g < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - g / slope;
        let next = if slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= tolerance || hi - lo <= tolerance {
            return Ok(next);
        }
        x = next;
    }
    Ok(x)
}

/// Bisection of a bracket [lo, hi] on which g changes sign, g(lo) > 0 ≥ g(hi) (`g_lo` is
/// g(lo), already known). Halves the bracket, keeping g > 0 at its lower end, until it is
/// within `tolerance` in x and g at its lower end is within `g_tolerance` of zero (pass
/// infinity to stop on x alone), or it can no longer be split in floating point. Returns the
/// final bracket.
///
/// # Example
/// ```
/// use dea_numerics::roots::bisect;
/// // 1 − x² falls through zero at x = 1.
/// let g = |x: f64| Ok::<_, ()>(1.0 - x * x);
/// let (lo, hi) = bisect(g, (0.0, 3.0), 1.0, 1e-12, f64::INFINITY)?;
/// assert!(lo <= 1.0 && 1.0 <= hi && hi - lo <= 1e-12);
/// # Ok::<(), ()>(())
/// ```
#[inline]
pub fn bisect<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    (mut lo, mut hi): (f64, f64),
    mut g_lo: f64,
    tolerance: f64,
    g_tolerance: f64,
) -> Result<(f64, f64), E> {
    loop {
        if hi - lo <= tolerance && g_lo <= g_tolerance {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let gm = g(mid)?;
        if gm > 0.0 {
            lo = mid;
            g_lo = gm;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// The maximum of a unimodal function f on [a, b] (0 < a < b) by golden-section search, until
/// the bracket is narrower than `relative_tolerance` times its midpoint. Returns the better of
/// the two interior points and its value. `f` is called once per step after the first two.
///
/// # Example
/// ```
/// use dea_numerics::roots::golden_section_max;
/// use approx::assert_relative_eq;
/// let (x, fx) = golden_section_max(|x| Ok::<_, ()>(-(x - 2.0) * (x - 2.0)), (1.0, 4.0), 1e-10)?;
/// assert_relative_eq!(x, 2.0, max_relative = 1e-9);
/// assert!(fx <= 0.0);
/// # Ok::<(), ()>(())
/// ```
pub fn golden_section_max<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (mut a, mut b): (f64, f64),
    relative_tolerance: f64,
) -> Result<(f64, f64), E> {
    let inv_phi = 0.5 * (5.0_f64.sqrt() - 1.0);
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let mut fc = f(c)?;
    let mut fd = f(d)?;
    while (b - a) > relative_tolerance * 0.5 * (a + b) {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc > fd { (c, fc) } else { (d, fd) })
}
