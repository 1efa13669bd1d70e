//! Chebyshev series on an interval and on a rectangle: interpolation at the Chebyshev–Lobatto
//! points, evaluation with the first derivative by Clenshaw's recurrence.
//!
//! On [lo, hi] with t = (2x − lo − hi)/(hi − lo), a series is f(x) = Σ_k c_k T_k(t). The n + 1
//! Lobatto points are x_m = (lo + hi)/2 − (hi − lo)/2 cos(π m/n), m = 0..n (increasing, both
//! ends included, and those of n among those of 2n). The interpolant through values there has
//! c_k = (2/n) Σ″_m f_m cos(π k (n − m)/n), the end terms of the sum and c_0, c_n halved (the
//! discrete cosine transform of type I). The derivative series follows from
//! c′_{k−1} = c′_{k+1} + 2k c_k. A smooth function's coefficients fall geometrically, so the
//! last ones estimate the truncation error ([`Series1::tail`]).
//!
//! A rectangle's series is the tensor product, f(x, y) = Σ_k Σ_j a_kj T_j(t_x) T_k(t_y), with
//! values on the grid of Lobatto points of both; it is evaluated as the bilinear form of the
//! T_j(t_x) and T_k(t_y), each from its three-term recurrence.

use crate::ParameterError;
use crate::check;

/// The most Lobatto intervals in the y direction of a [`Series2`] (its evaluation keeps one
/// value a y coefficient on the stack).
pub const MAX_Y_INTERVALS: usize = 32;

/// The n + 1 Chebyshev–Lobatto points of [lo, hi], increasing, both ends included.
///
/// # Example
/// ```
/// use dea_numerics::chebyshev::lobatto_points;
/// let x = lobatto_points(0.0, 2.0, 2);
/// assert_eq!(x.len(), 3);
/// assert!((x[0]).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15 && (x[2] - 2.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn lobatto_points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    #[allow(clippy::cast_precision_loss)]
    let nf = n.max(1) as f64;
    (0..=n)
        .map(|m| {
            if m == 0 {
                lo
            } else if m == n {
                hi
            } else {
                #[allow(clippy::cast_precision_loss)]
                let theta = std::f64::consts::PI * m as f64 / nf;
                mid - half * theta.cos()
            }
        })
        .collect()
}

/// The coefficients of the interpolant through `values` at the Lobatto points (n = len − 1).
fn transform(values: &[f64]) -> Vec<f64> {
    let n = values.len() - 1;
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    (0..=n)
        .map(|k| {
            let mut sum = 0.0;
            for (m, &f) in values.iter().enumerate() {
                let w = if m == 0 || m == n { 0.5 } else { 1.0 };
                // cos(π k (n − m)/n), its argument reduced to a multiple of π/n in [0, 2n).
                let j = (k * (n - m)) % (2 * n);
                #[allow(clippy::cast_precision_loss)]
                let c = (std::f64::consts::PI * j as f64 / nf).cos();
                sum += w * f * c;
            }
            let c = 2.0 * sum / nf;
            if k == 0 || k == n { 0.5 * c } else { c }
        })
        .collect()
}

/// The derivative series in t of the series `c`.
fn derivative(c: &[f64]) -> Vec<f64> {
    let n = c.len() - 1;
    let mut d = vec![0.0; n + 2];
    for k in (1..=n).rev() {
        #[allow(clippy::cast_precision_loss)]
        let kf = k as f64;
        d[k - 1] = d[k + 1] + 2.0 * kf * c[k];
    }
    d[0] *= 0.5;
    d.truncate(n.max(1));
    d
}

/// Σ_k c_k T_k(t) by Clenshaw's recurrence.
#[inline]
fn clenshaw(c: &[f64], t: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c.iter().skip(1).rev() {
        let b = ck + 2.0 * t * b1 - b2;
        b2 = b1;
        b1 = b;
    }
    c.first().copied().unwrap_or(0.0) + t * b1 - b2
}

/// Checks an interval: finite ends, lo < hi.
fn interval(name: &'static str, (lo, hi): (f64, f64)) -> Result<(), ParameterError> {
    check::finite(name, lo)?;
    check::finite(name, hi)?;
    if lo < hi {
        Ok(())
    } else {
        Err(ParameterError::new(name, hi, "an interval with lo < hi"))
    }
}

/// Checks that `values` holds at least two finite numbers.
fn samples(name: &'static str, values: &[f64]) -> Result<(), ParameterError> {
    #[allow(clippy::cast_precision_loss)]
    if values.len() < 2 {
        return Err(ParameterError::new(
            name,
            values.len() as f64,
            "at least 2 values (n ≥ 1)",
        ));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(ParameterError::new(name, *v, "finite"));
    }
    Ok(())
}

/// A Chebyshev series on an interval.
///
/// # Example
/// ```
/// use dea_numerics::chebyshev::{lobatto_points, Series1};
/// // eˣ on [0, 1] from 17 points: to rounding.
/// let x = lobatto_points(0.0, 1.0, 16);
/// let s = Series1::interpolate((0.0, 1.0), &x.iter().map(|v| v.exp()).collect::<Vec<_>>())?;
/// let (f, df) = s.value_and_slope(0.3);
/// assert!((f - 0.3f64.exp()).abs() < 1e-14 && (df - 0.3f64.exp()).abs() < 1e-12);
/// # Ok::<(), dea_numerics::ParameterError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Series1 {
    lo: f64,
    hi: f64,
    coefficients: Vec<f64>,
    slope: Vec<f64>,
}

impl Series1 {
    /// The interpolant on `domain` (lo, hi) through `values` at its `values.len()` Lobatto
    /// points ([`lobatto_points`]).
    ///
    /// # Errors
    /// An empty or reversed domain, fewer than two values, or a value that is not finite.
    pub fn interpolate(domain: (f64, f64), values: &[f64]) -> Result<Self, ParameterError> {
        interval("domain", domain)?;
        samples("values", values)?;
        let coefficients = transform(values);
        let scale = 2.0 / (domain.1 - domain.0);
        let mut slope: Vec<f64> = derivative(&coefficients)
            .into_iter()
            .map(|c| c * scale)
            .collect();
        slope.resize(coefficients.len(), 0.0);
        Ok(Self {
            lo: domain.0,
            hi: domain.1,
            coefficients,
            slope,
        })
    }

    fn t(&self, x: f64) -> f64 {
        (2.0 * x - self.lo - self.hi) / (self.hi - self.lo)
    }

    /// f(x).
    #[must_use]
    pub fn value(&self, x: f64) -> f64 {
        clenshaw(&self.coefficients, self.t(x))
    }

    /// f(x) and f′(x).
    #[must_use]
    pub fn value_and_slope(&self, x: f64) -> (f64, f64) {
        clenshaw_pair(&self.coefficients, &self.slope, self.t(x))
    }

    /// The sum of the magnitudes of the last two coefficients: the size of the truncation
    /// error of a series that has converged.
    #[must_use]
    pub fn tail(&self) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .take(2)
            .map(|c| c.abs())
            .sum()
    }

    /// The coefficients c_k.
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }
}

/// A Chebyshev series on a rectangle.
///
/// # Example
/// ```
/// use dea_numerics::chebyshev::{lobatto_points, Series2};
/// // sin(x) e^y on [0, 1] × [0, 2].
/// let (x, y) = (lobatto_points(0.0, 1.0, 16), lobatto_points(0.0, 2.0, 16));
/// let v: Vec<f64> = y.iter().flat_map(|y| x.iter().map(move |x| x.sin() * y.exp())).collect();
/// let s = Series2::interpolate((0.0, 1.0), (0.0, 2.0), 16, 16, &v)?;
/// let (f, fx) = s.value_and_slope_x(0.4, 1.3);
/// assert!((f - 0.4f64.sin() * 1.3f64.exp()).abs() < 1e-13);
/// assert!((fx - 0.4f64.cos() * 1.3f64.exp()).abs() < 1e-11);
/// # Ok::<(), dea_numerics::ParameterError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Series2 {
    x: (f64, f64),
    y: (f64, f64),
    /// ny + 1.
    height: usize,
    /// a_kj by columns: column j (x) of ny + 1 coefficients (y), one after another.
    coefficients: Vec<f64>,
    /// The x-derivative's coefficients, in the same order.
    slope: Vec<f64>,
}

impl Series2 {
    /// The interpolant on `x` × `y` through `values` at the grid of nx + 1 by ny + 1 Lobatto
    /// points, row by row: `values[k (nx + 1) + j]` at (x_j, y_k).
    ///
    /// # Errors
    /// An empty or reversed interval; nx or ny zero, ny above [`MAX_Y_INTERVALS`], a count of
    /// values that is not (nx + 1)(ny + 1), or a value that is not finite.
    pub fn interpolate(
        x: (f64, f64),
        y: (f64, f64),
        nx: usize,
        ny: usize,
        values: &[f64],
    ) -> Result<Self, ParameterError> {
        interval("x", x)?;
        interval("y", y)?;
        #[allow(clippy::cast_precision_loss)]
        {
            if nx == 0 {
                return Err(ParameterError::new("nx", 0.0, "at least 1"));
            }
            if ny == 0 || ny > MAX_Y_INTERVALS {
                return Err(ParameterError::new("ny", ny as f64, "from 1 to 32"));
            }
            if values.len() != (nx + 1) * (ny + 1) {
                return Err(ParameterError::new(
                    "values",
                    values.len() as f64,
                    "(nx + 1)(ny + 1) values",
                ));
            }
        }
        samples("values", values)?;
        let width = nx + 1;
        let height = ny + 1;
        // Along x within each row, then along y within each column.
        let rows: Vec<Vec<f64>> = values.chunks_exact(width).map(transform).collect();
        let scale = 2.0 / (x.1 - x.0);
        let mut a = vec![vec![0.0; width]; height];
        for j in 0..width {
            let column: Vec<f64> = rows.iter().map(|r| r[j]).collect();
            for (k, c) in transform(&column).into_iter().enumerate() {
                a[k][j] = c;
            }
        }
        // Stored by columns of x (each column's ny + 1 coefficients together), so that the
        // evaluation runs the recurrences of all rows side by side.
        let mut coefficients = vec![0.0; width * height];
        let mut slope = vec![0.0; width * height];
        for (k, row) in a.iter().enumerate() {
            for (j, (&c, d)) in row
                .iter()
                .zip(derivative(row).into_iter().chain(std::iter::repeat(0.0)))
                .enumerate()
            {
                coefficients[j * height + k] = c;
                slope[j * height + k] = d * scale;
            }
        }
        Ok(Self {
            x,
            y,
            height,
            coefficients,
            slope,
        })
    }

    /// f(x, y) and ∂f/∂x, as the bilinear form Σ_j T_j(t_x) Σ_k a_kj T_k(t_y): the T_k by
    /// their three-term recurrence (bounded by 1 on the domain, so its rounding grows only
    /// linearly with the order), and every product independent of the others, which a
    /// recurrence like Clenshaw's is not.
    #[must_use]
    #[inline]
    pub fn value_and_slope_x(&self, x: f64, y: f64) -> (f64, f64) {
        const W: usize = MAX_Y_INTERVALS + 1;
        let tx = (2.0 * x - self.x.0 - self.x.1) / (self.x.1 - self.x.0);
        let ty = (2.0 * y - self.y.0 - self.y.1) / (self.y.1 - self.y.0);
        let n = self.height;
        let mut ts = [0.0; W];
        ts[0] = 1.0;
        if n > 1 {
            ts[1] = ty;
        }
        for k in 2..n {
            ts[k] = 2.0 * ty * ts[k - 1] - ts[k - 2];
        }
        let ts = &ts[..n];
        let (mut value, mut slope) = (0.0, 0.0);
        let (mut t0, mut t1) = (1.0, tx);
        for (j, (ca, cb)) in self
            .coefficients
            .chunks_exact(n)
            .zip(self.slope.chunks_exact(n))
            .enumerate()
        {
            let tj = match j {
                0 => 1.0,
                1 => tx,
                _ => {
                    let t = 2.0 * tx * t1 - t0;
                    (t0, t1) = (t1, t);
                    t
                }
            };
            let (mut g, mut h) = (0.0, 0.0);
            for k in 0..n {
                g += ca[k] * ts[k];
                h += cb[k] * ts[k];
            }
            value += g * tj;
            slope += h * tj;
        }
        (value, slope)
    }

    /// The truncation error's size in each direction: the largest sum of the magnitudes of the
    /// last two coefficients along x (over the rows) and along y (over the columns).
    #[must_use]
    pub fn tails(&self) -> (f64, f64) {
        let h = self.height;
        let w = self.coefficients.len() / h;
        let at = |j: usize, k: usize| self.coefficients[j * h + k].abs();
        let along_x = (0..h)
            .map(|k| (w.saturating_sub(2)..w).map(|j| at(j, k)).sum::<f64>())
            .fold(0.0, f64::max);
        let along_y = (0..w)
            .map(|j| (h.saturating_sub(2)..h).map(|k| at(j, k)).sum::<f64>())
            .fold(0.0, f64::max);
        (along_x, along_y)
    }
}

/// Two series of one length at one t, in one pass (`b` may end in zeros).
#[inline]
fn clenshaw_pair(a: &[f64], b: &[f64], t: f64) -> (f64, f64) {
    let (mut a1, mut a2, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0);
    let t2 = 2.0 * t;
    for k in (1..a.len()).rev() {
        let an = a[k] + t2 * a1 - a2;
        let bn = b[k] + t2 * b1 - b2;
        a2 = a1;
        a1 = an;
        b2 = b1;
        b1 = bn;
    }
    (a[0] + t * a1 - a2, b[0] + t * b1 - b2)
}
