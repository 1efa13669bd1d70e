//! The extremes of a sampled trajectory, refined between samples.
//!
//! Between two samples (D, Ḋ) the cubic Hermite interpolant is accurate to O(h⁴) in the sample
//! spacing h; where Ḋ changes sign its extreme is found in closed form, so a periodic orbit's
//! amplitude is not limited to the sample grid.

/// The largest and smallest D of a trajectory sampled at even spacing h (s) with positions
/// and velocities: the samples' extremes, refined between samples by the cubic Hermite
/// interpolant through (D, Ḋ) wherever Ḋ changes sign (error O(h⁴)).
///
/// # Example
/// ```
/// use dea_analysis::extremes::sampled_extremes;
/// // sin t sampled every 0.5: the largest sample is 0.997, the interpolated peak 1 to O(h⁴).
/// let t: Vec<f64> = (0..13).map(|i| 0.5 * f64::from(i)).collect();
/// let (d, v): (Vec<f64>, Vec<f64>) = t.iter().map(|t| (t.sin(), t.cos())).unzip();
/// let (max, min) = sampled_extremes(&d, &v, 0.5);
/// assert!((max - 1.0).abs() < 2e-3 && (min + 1.0).abs() < 2e-3);
/// assert!(max > d.iter().cloned().fold(f64::MIN, f64::max));
/// ```
#[must_use]
pub fn sampled_extremes(position: &[f64], velocity: &[f64], spacing: f64) -> (f64, f64) {
    let mut max = position.iter().copied().fold(f64::MIN, f64::max);
    let mut min = position.iter().copied().fold(f64::MAX, f64::min);
    for i in 0..position.len().min(velocity.len()).saturating_sub(1) {
        let (d, v) = (position, velocity);
        if let Some(e) = hermite_extremum(d[i], v[i], d[i + 1], v[i + 1], spacing) {
            max = max.max(e);
            min = min.min(e);
        }
    }
    (max, min)
}

/// The extreme value of the cubic Hermite interpolant through (0, d0, v0) and (h, d1, v1) where
/// its derivative vanishes inside the interval, if it does.
fn hermite_extremum(d0: f64, v0: f64, d1: f64, v1: f64, h: f64) -> Option<f64> {
    if v0.signum() == v1.signum() && v0 != 0.0 && v1 != 0.0 {
        return None;
    }
    // p(s) = d0 + m0 s + (3Δ − 2m0 − m1) s² + (m0 + m1 − 2Δ) s³ on s ∈ [0, 1], m = h v.
    let (m0, m1, delta) = (h * v0, h * v1, d1 - d0);
    let c2 = 3.0 * delta - 2.0 * m0 - m1;
    let c3 = m0 + m1 - 2.0 * delta;
    // p'(s) = m0 + 2 c2 s + 3 c3 s².
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, m0);
    let roots: [Option<f64>; 2] = if qa.abs() < 1e-300 {
        [(qb != 0.0).then(|| -qc / qb), None]
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            [None, None]
        } else {
            let sq = disc.sqrt();
            let q = -0.5 * (qb + sq.copysign(qb));
            [Some(q / qa), (q != 0.0).then(|| qc / q)]
        }
    };
    roots
        .into_iter()
        .flatten()
        .filter(|s| (0.0..=1.0).contains(s))
        .map(|s| d0 + s * (m0 + s * (c2 + s * c3)))
        .reduce(|a, b| {
            if (a - d0).abs() > (b - d0).abs() {
                a
            } else {
                b
            }
        })
}
