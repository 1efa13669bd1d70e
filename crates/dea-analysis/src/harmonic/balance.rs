//! The projection of a signal onto the Fourier basis: each block of harmonic balance's
//! Jacobian ([`super::problem`]).

use faer::Mat;
use rustfft::num_complex::Complex;

use super::HarmonicWorkspace;

/// Adds `scale` times the projection of the signal `g` (its N samples on the workspace's grid)
/// onto the basis to the (2H + 1)-square block of `jac` at (`row`, `col`): the matrix of
/// p ↦ g(τ) p(τ) on the series' coefficients (for ∂R/∂D, say). It is computed
/// from g's own Fourier coefficients up to 2H (a product of two basis functions is a sum of
/// two harmonics, and 2H < N keeps the grid's sums exact), in O(H²) after one FFT instead of
/// O(N H²). Uses the workspace's FFT buffer.
pub(crate) fn project(
    ws: &mut HarmonicWorkspace,
    g: &[f64],
    jac: &mut Mat<f64>,
    (row, col): (usize, usize),
    scale: f64,
) {
    let (n, h) = (ws.coarse.n, ws.coarse.h);
    debug_assert!(2 * h < n && g.len() == n);
    for (b, &x) in ws.buf.iter_mut().zip(g) {
        *b = Complex::new(x, 0.0);
    }
    ws.fft.process(&mut ws.buf);
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    // The mean of g cos mωτ and of g sin mωτ, for m = −2H..2H.
    let gc = |m: isize| ws.buf[m.unsigned_abs()].re / nf;
    let gs = |m: isize| -ws.buf[m.unsigned_abs()].im / nf * (m.signum() as f64);
    // Basis function `i`: 0 the constant, 2k − 1 cos kωτ, 2k sin kωτ; its (harmonic, is_sin).
    let kind = |i: usize| -> (isize, bool) {
        #[allow(clippy::cast_possible_wrap)]
        let k = i.div_ceil(2) as isize;
        (k, i > 0 && i.is_multiple_of(2))
    };
    let dim = 2 * h + 1;
    for r in 0..dim {
        let (k, rs) = kind(r);
        // The coefficient rows: the mean (×1) and the harmonics (×2).
        let w = scale * if r == 0 { 1.0 } else { 2.0 };
        for c in 0..dim {
            let (l, cs) = kind(c);
            // Mean over the period of g × basis_r × basis_c, with cos 0 = 1 for the constant.
            let mean = match (rs, cs) {
                (false, false) => {
                    if r == 0 || c == 0 {
                        gc(k + l)
                    } else {
                        0.5 * (gc(k - l) + gc(k + l))
                    }
                }
                (false, true) => {
                    if r == 0 {
                        gs(l)
                    } else {
                        0.5 * (gs(l + k) + gs(l - k))
                    }
                }
                (true, false) => {
                    if c == 0 {
                        gs(k)
                    } else {
                        0.5 * (gs(k + l) + gs(k - l))
                    }
                }
                (true, true) => 0.5 * (gc(k - l) - gc(k + l)),
            };
            jac[(row + r, col + c)] += w * mean;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::harmonic::Harmonics;

    /// The projection from g's Fourier coefficients equals the direct sums over the grid.
    #[test]
    fn projection_equals_the_direct_sums() {
        let mut ws = HarmonicWorkspace::new(Harmonics::new(5).unwrap()).unwrap();
        let n = ws.coarse.n;
        #[allow(clippy::cast_precision_loss)]
        let g: Vec<f64> = (0..n)
            .map(|j| {
                let x = TAU * j as f64 / n as f64;
                1.3 + (2.0 * x).cos() - 0.7 * (3.0 * x).sin()
                    + 0.2 * (9.0 * x).cos()
                    + 0.01 * (j % 3) as f64
            })
            .collect();
        let dim = 11;
        let mut jac = Mat::<f64>::zeros(dim + 2, dim + 3);
        project(&mut ws, &g, &mut jac, (2, 3), 2.0);
        let basis = |j: usize, i: usize| -> f64 {
            if i == 0 {
                1.0
            } else {
                let k = i.div_ceil(2);
                if i % 2 == 1 {
                    ws.coarse.cos[j * 5 + k - 1]
                } else {
                    ws.coarse.sin[j * 5 + k - 1]
                }
            }
        };
        #[allow(clippy::cast_precision_loss)]
        for r in 0..dim {
            let w = if r == 0 { 1.0 } else { 2.0 } / n as f64;
            for c in 0..dim {
                let direct: f64 = (0..n).map(|j| basis(j, r) * g[j] * basis(j, c)).sum();
                let got = jac[(2 + r, 3 + c)];
                assert!(
                    (got - 2.0 * w * direct).abs() < 1e-13,
                    "({r}, {c}): {got} against {}",
                    2.0 * w * direct
                );
            }
        }
    }
}
