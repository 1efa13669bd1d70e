//! Tests of the least-squares damping fit.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use dea_dynamics::{Damping, DynamicsError, fit_polynomial};
use proptest::prelude::*;

proptest! {
    /// Points on a polynomial give that polynomial back, with residuals at rounding level, over
    /// frequency bands and coefficients of any size.
    #[test]
    fn exact_points_give_the_polynomial_back(
        c in proptest::collection::vec(-100.0..100.0_f64, 1..=4),
        f0 in 0.1..50.0_f64, span in 1.0..100.0_f64, extra in 1usize..6,
    ) {
        let degree = c.len() - 1;
        let n = c.len() + extra;
        let law = Damping::Polynomial(c.clone());
        #[allow(clippy::cast_precision_loss)]
        let f: Vec<f64> = (0..n).map(|i| f0 + span * i as f64 / (n - 1) as f64).collect();
        let z: Vec<f64> = f.iter().map(|&x| law.at_frequency(x)).collect();
        let fit = fit_polynomial(&f, &z, degree).unwrap();
        let zscale = z.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        prop_assert!(fit.rms_residual <= 1e-9 * zscale, "rms {}", fit.rms_residual);
        // The fitted law reproduces the data to the accuracy the conditioning allows.
        for (&x, &zi) in f.iter().zip(&z) {
            let back = fit.damping().at_frequency(x);
            prop_assert!((back - zi).abs() <= 1e-9 * zscale * fit.condition_number.max(1.0));
        }
        prop_assert!(fit.condition_number >= 1.0 && fit.condition_number.is_finite());
    }
}

#[test]
fn noisy_data_leave_their_noise_in_the_residuals() {
    // Eq. 12's law at five frequencies with ±0.01 N s/m alternating offsets: a quadratic fit
    // cannot absorb them all, so the rms residual is of that size and the coefficients are near
    // Eq. 12's.
    let f = [18.0, 21.0, 24.0, 27.0, 30.0];
    let law = Damping::paper_eq12();
    let z: Vec<f64> = f
        .iter()
        .enumerate()
        .map(|(i, &x)| law.at_frequency(x) + if i % 2 == 0 { 0.01 } else { -0.01 })
        .collect();
    let fit = fit_polynomial(&f, &z, 2).unwrap();
    assert!(
        fit.rms_residual > 1e-3 && fit.rms_residual < 0.01,
        "{}",
        fit.rms_residual
    );
    assert!((fit.coefficients[2] - 0.1229).abs() < 0.01);
    // Residuals sum to zero for a fit with a constant term.
    assert!(fit.residuals.iter().sum::<f64>().abs() < 1e-9);
}

#[test]
fn ill_posed_fits_are_errors() {
    let ill = |r| matches!(r, Err(DynamicsError::IllPosedFit { .. }));
    assert!(ill(fit_polynomial(&[1.0, 2.0], &[1.0, 2.0], 2)));
    assert!(ill(fit_polynomial(&[1.0, 2.0, 3.0], &[1.0, 2.0], 1)));
    assert!(ill(fit_polynomial(&[5.0, 5.0, 5.0], &[1.0, 2.0, 3.0], 1)));
    assert!(ill(fit_polynomial(&[0.0, 0.0], &[1.0, 2.0], 0)));
    assert!(ill(fit_polynomial(
        &[1.0, f64::NAN, 3.0],
        &[1.0, 2.0, 3.0],
        1
    )));
}
