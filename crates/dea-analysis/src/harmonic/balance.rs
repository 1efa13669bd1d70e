//! The balance's residual in Fourier coefficients (AFT: evaluated in time, transformed by FFT)
//! and its Jacobian, shared by Newton's method ([`super::harmonic_balance_in`]) and the
//! continuation's harmonic-balance problem.

use std::f64::consts::TAU;

use dea_dynamics::{Actuator, Drive, DynamicsError};
use faer::Mat;
use rustfft::num_complex::Complex;

use super::HarmonicWorkspace;

/// The terms of the balance M D̈ + ζ Ḋ + R(D, Φ(τ)) at one forcing.
pub(crate) struct Terms<'d> {
    /// Φ(t).
    pub(crate) drive: &'d Drive,
    /// The orbit's period T, in s; ω = 2π/T.
    pub(crate) period: f64,
    /// M, in kg.
    pub(crate) mass: f64,
    /// ζ, in N s/m.
    pub(crate) damping: f64,
}

/// The first 2H + 1 Fourier coefficients of the balance's residual for the series `c`, into
/// `res` (N), by FFT of its values on the workspace's grid; leaves ∂R/∂D at each sample in the
/// workspace for [`jacobian`]. Returns the number of force evaluations.
pub(crate) fn balance(
    ws: &mut HarmonicWorkspace,
    a: &Actuator,
    terms: &Terms<'_>,
    c: &[f64],
    res: &mut [f64],
) -> Result<u64, DynamicsError> {
    let HarmonicWorkspace {
        coarse,
        fft,
        buf,
        residual: r,
        stiffness: kj,
        ..
    } = ws;
    let (n, h) = (coarse.n, coarse.h);
    let omega = TAU / terms.period;
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    for j in 0..n {
        let [d, v, acc] = coarse.state(c, omega, j);
        #[allow(clippy::cast_precision_loss)]
        let tau = terms.period * j as f64 / nf;
        let phi = terms.drive.voltage(tau);
        let s = a.split(d)?;
        r[j] = terms.mass * acc + terms.damping * v + s.restoring_force(phi);
        kj[j] = s.stiffness(phi);
    }
    for (b, &x) in buf.iter_mut().zip(r.iter()) {
        *b = Complex::new(x, 0.0);
    }
    fft.process(buf);
    res[0] = buf[0].re / nf;
    for k in 1..=h {
        res[2 * k - 1] = 2.0 * buf[k].re / nf;
        res[2 * k] = -2.0 * buf[k].im / nf;
    }
    #[allow(clippy::cast_possible_truncation)]
    Ok(n as u64)
}

/// The Jacobian of [`balance`]'s coefficients in the series' coefficients, in N/m: the
/// projection of ∂R/∂D (left in the workspace by the last [`balance`]) onto the basis plus
/// the linear part, diagonal per harmonic. It represents p ↦ M p̈ + ζ ṗ + ∂R/∂D(τ) p.
pub(crate) fn jacobian(ws: &HarmonicWorkspace, terms: &Terms<'_>) -> Mat<f64> {
    let (coarse, kj) = (&ws.coarse, &ws.stiffness);
    let (n, h) = (coarse.n, coarse.h);
    let dim = 2 * h + 1;
    let omega = TAU / terms.period;
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    let basis = |j: usize, col: usize| -> f64 {
        if col == 0 {
            1.0
        } else {
            let k = col.div_ceil(2);
            if col % 2 == 1 {
                coarse.cos[j * h + k - 1]
            } else {
                coarse.sin[j * h + k - 1]
            }
        }
    };
    let mut jac = Mat::<f64>::zeros(dim, dim);
    for row in 0..dim {
        let w = if row == 0 { 1.0 / nf } else { 2.0 / nf };
        for col in 0..dim {
            let sum: f64 = kj
                .iter()
                .enumerate()
                .map(|(j, k)| basis(j, row) * k * basis(j, col))
                .sum();
            jac[(row, col)] = w * sum;
        }
    }
    let (m, zeta) = (terms.mass, terms.damping);
    for k in 1..=h {
        #[allow(clippy::cast_precision_loss)]
        let kw = k as f64 * omega;
        let (ia, ib) = (2 * k - 1, 2 * k);
        jac[(ia, ia)] -= m * kw * kw;
        jac[(ia, ib)] += zeta * kw;
        jac[(ib, ib)] -= m * kw * kw;
        jac[(ib, ia)] -= zeta * kw;
    }
    jac
}

/// Adds `scale` times the projection of the signal `g` (its N samples on the workspace's grid)
/// onto the basis to the (2H + 1)-square block of `jac` at (`row`, `col`): the matrix of
/// p ↦ g(τ) p(τ) on the series' coefficients, as [`jacobian`] builds for ∂R/∂D. It is computed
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
