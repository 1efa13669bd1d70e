//! The backward differences of [`super`]'s steps: their rescaling for a new step (ode15s's
//! matrices) and the interpolant through them (the dense output).

// One index runs over the states of several arrays at once.
#![allow(clippy::needless_range_loop)]

use super::{MAX_ORDER, ROWS, order_f64};

/// A matrix of the backward differences' rescaling, orders 0..=k by 0..=k.
pub(super) type Square = [[f64; MAX_ORDER + 1]; MAX_ORDER + 1];

/// ode15s's matrix R(k, ρ): R_ij = Π_{m=1..i} (m − 1 − ρ j) / m, with R_0j = 1.
pub(super) fn change_matrix(order: usize, factor: f64) -> Square {
    let mut r = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    r[0][..=order].fill(1.0);
    for i in 1..order + 1 {
        let m = order_f64(i);
        let inverse = 1.0 / m;
        for j in 1..order + 1 {
            r[i][j] = r[i - 1][j] * (m - 1.0 - factor * order_f64(j)) * inverse;
        }
    }
    r
}

/// Rescales the differences `d` of order `order` for a step `factor` times as long: the new
/// differences are (R(k, ρ) U_k)ᵀ times the old, U_k = R(k, 1) (`Coefficients::unit` of [`super`]),
/// applied as Uᵀ (Rᵀ d): for the few states of this crate's systems two products with the
/// differences cost less than the matrix product R U.
/// (Its loops, like the step's, run over `0..order + 1`: the inclusive range's iterator is
/// slower in loops this short.)
pub(super) fn rescale<const N: usize>(
    d: &mut [[f64; N]; ROWS],
    order: usize,
    factor: f64,
    unit: &Square,
) {
    let r = change_matrix(order, factor);
    let apply = |m: &Square, d: &[[f64; N]]| {
        let mut out = [[0.0; N]; MAX_ORDER + 1];
        for i in 0..order + 1 {
            for k in 0..order + 1 {
                for n in 0..N {
                    out[k][n] += m[i][k] * d[i][n];
                }
            }
        }
        out
    };
    let rd = apply(&r, &d[..=order]);
    let new = apply(unit, &rd[..=order]);
    d[..=order].copy_from_slice(&new[..=order]);
}

/// The interpolant of the step that ended at `t` with step `h`: the polynomial of degree
/// `order` through the backward differences `d`.
pub(super) fn interpolate<const N: usize>(
    d: &[[f64; N]; ROWS],
    order: usize,
    t: f64,
    h: f64,
    tau: f64,
) -> [f64; N] {
    let mut y = d[0];
    let mut p = 1.0;
    for j in 0..order {
        p *= (tau - (t - h * order_f64(j))) / (h * order_f64(j + 1));
        for n in 0..N {
            y[n] += p * d[j + 1][n];
        }
    }
    y
}
