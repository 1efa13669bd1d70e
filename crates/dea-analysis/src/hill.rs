//! Hill's method: the Floquet multipliers of a harmonic-balance orbit without integrating.
//!
//! A perturbation y of the orbit obeys M ÿ + ζ ẏ + k(τ) y = 0, k = ∂R/∂D along the orbit.
//! Floquet's ansatz y = e^{λτ} q(τ), q T-periodic, in the orbit's Fourier basis, gives the
//! quadratic eigenproblem (J + λ(2M𝒟 + ζ) + λ²M) q = 0, where J is the harmonic-balance
//! Jacobian (the operator q ↦ M q̈ + ζ q̇ + k q in the basis) and 𝒟 the basis's derivative.
//! Its companion form `[[0, I], [−J/M, −(2𝒟 + ζ/M)]]` is a real matrix of size 2(2H + 1) whose
//! eigenvalues are the Floquet exponents repeated by λ + i n ω; the two exponents of the
//! oscillator are those of smallest |Im λ| that are not copies of each other (copies have the
//! same real part and imaginary parts a multiple of ω apart), and the multipliers are
//! μ = e^{λT} (Peletan et al., Nonlinear Dyn. 2013; Lazarus & Thomas, C. R. Méc. 2010).

use std::f64::consts::TAU;

use faer::Mat;

use crate::error::AnalysisError;
use crate::floquet::Multiplier;

/// The two Floquet multipliers of a harmonic-balance orbit of period `period` (s) from its
/// Jacobian `jacobian` (2H + 1 square, in N/m), the mass M (kg) and damping ζ (N s/m),
/// largest modulus first.
///
/// # Example
/// ```
/// use dea_analysis::hill::hill_multipliers;
/// // A linear oscillator M ÿ + ζ ẏ + k y = 0 with one harmonic: J = diag(k, k − Mω², k − Mω²)
/// // plus ±ζω off the diagonal; its multipliers are e^{λT}, λ = −ζ/2M ± i√(k/M − ζ²/4M²).
/// let (m, zeta, k, period) = (1.0, 0.1, 4.0, 1.0);
/// let w = std::f64::consts::TAU / period;
/// let j = faer::mat![[k, 0.0, 0.0], [0.0, k - m * w * w, zeta * w], [0.0, -zeta * w, k - m * w * w]];
/// let mu = hill_multipliers(&j, m, zeta, period)?;
/// let modulus = (-zeta / (2.0 * m) * period).exp();
/// assert!((mu[0].modulus() - modulus).abs() < 1e-12 && (mu[1].modulus() - modulus).abs() < 1e-12);
/// let angle = (k / m - zeta * zeta / 4.0).sqrt() * period;
/// assert!((mu[0].im.abs() - modulus * angle.sin().abs()).abs() < 1e-12);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn hill_multipliers(
    jacobian: &Mat<f64>,
    mass: f64,
    damping: f64,
    period: f64,
) -> Result<Vec<Multiplier>, AnalysisError> {
    let dim = jacobian.nrows();
    let omega = TAU / period;
    let n = 2 * dim;
    // The derivative operator of the basis [a0, a1, b1, …]: (a_k, b_k) ↦ (kω b_k, −kω a_k).
    let derivative = |row: usize, col: usize| -> f64 {
        if row == 0 || col == 0 {
            return 0.0;
        }
        let k = row.div_ceil(2);
        #[allow(clippy::cast_precision_loss)]
        let kw = k as f64 * omega;
        if row % 2 == 1 && col == row + 1 {
            kw
        } else if row.is_multiple_of(2) && col + 1 == row {
            -kw
        } else {
            0.0
        }
    };
    let a = Mat::<f64>::from_fn(n, n, |r, c| match (r < dim, c < dim) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(c - dim == r)),
        (false, true) => -jacobian[(r - dim, c)] / mass,
        (false, false) => {
            let (i, j) = (r - dim, c - dim);
            -2.0 * derivative(i, j) - if i == j { damping / mass } else { 0.0 }
        }
    });
    let mut exponents: Vec<(f64, f64)> = a
        .eigenvalues()
        .map_err(|_| AnalysisError::HillEigenvalues { size: n })?
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    exponents.sort_by(|x, y| x.1.abs().total_cmp(&y.1.abs()).then(y.0.total_cmp(&x.0)));
    let copies = |x: (f64, f64), y: (f64, f64)| {
        let shift = (x.1 - y.1) / omega;
        (x.0 - y.0).abs() <= 1e-6 * (x.0.abs() + omega) && (shift - shift.round()).abs() < 1e-6
    };
    let first = exponents[0];
    let second = exponents
        .iter()
        .skip(1)
        .find(|&&z| !copies(z, first))
        .copied()
        .unwrap_or(exponents[1]);
    let mut mu: Vec<Multiplier> = [first, second]
        .iter()
        .map(|&(re, im)| {
            let r = (re * period).exp();
            Multiplier {
                re: r * (im * period).cos(),
                im: r * (im * period).sin(),
            }
        })
        .collect();
    mu.sort_by(|x, y| y.modulus().total_cmp(&x.modulus()));
    Ok(mu)
}
