//! The LU factors, with partial pivoting, of a dense matrix held on the heap: BDF's iteration
//! matrix I − c J, two by two for an elastic film, up to 26 by 26 with viscous branches and
//! 702 by 702 for their variational equations (3.9 MB, more than a 2 MiB thread's stack),
//! factored whenever the step or the order changes.

// One index runs over rows of the factors and of the right-hand side at once.
#![allow(clippy::needless_range_loop)]

/// P A = L U, L unit lower triangular and U upper, stored together row by row.
pub struct Lu<const N: usize> {
    factors: Vec<[f64; N]>,
    /// Row i of P A is row `pivots[i]` of A.
    pivots: [usize; N],
    /// 1 / U_ii: each solve multiplies by them (a Newton iteration solves once).
    inverse_diagonal: [f64; N],
}

impl<const N: usize> Lu<N> {
    /// The factors of `a` (its N rows), or None where a pivot is zero, not finite or too small
    /// to invert.
    pub fn factor(a: &[[f64; N]]) -> Option<Self> {
        debug_assert_eq!(a.len(), N);
        let mut f = a.to_vec();
        let mut pivots: [usize; N] = std::array::from_fn(|i| i);
        for k in 0..N {
            let p = (k..N).max_by(|&i, &j| f[i][k].abs().total_cmp(&f[j][k].abs()))?;
            if !(f[p][k].is_finite() && f[p][k] != 0.0) {
                return None;
            }
            f.swap(k, p);
            pivots.swap(k, p);
            let pivot = f[k][k];
            for i in k + 1..N {
                let l = f[i][k] / pivot;
                f[i][k] = l;
                for j in k + 1..N {
                    f[i][j] -= l * f[k][j];
                }
            }
        }
        let inverse_diagonal: [f64; N] = std::array::from_fn(|i| 1.0 / f[i][i]);
        if !inverse_diagonal.iter().all(|x| x.is_finite()) {
            // A subnormal pivot.
            return None;
        }
        Some(Lu {
            factors: f,
            pivots,
            inverse_diagonal,
        })
    }

    /// x with A x = b.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let f = &self.factors;
        let mut x: [f64; N] = std::array::from_fn(|i| b[self.pivots[i]]);
        for i in 0..N {
            for j in 0..i {
                x[i] -= f[i][j] * x[j];
            }
        }
        for i in (0..N).rev() {
            for j in i + 1..N {
                x[i] -= f[i][j] * x[j];
            }
            x[i] *= self.inverse_diagonal[i];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_solves_a_system_that_needs_a_row_exchange() {
        // The first pivot is zero: without the exchange the factorisation would divide by it.
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [4.0, -1.0, 3.0]];
        let x_true = [1.0, -2.0, 0.5];
        let b: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| a[i][j] * x_true[j]).sum());
        let lu = Lu::factor(&a).expect("a is not singular");
        let x = lu.solve(&b);
        for (got, want) in x.iter().zip(x_true) {
            assert!((got - want).abs() < 1e-14, "{x:?}");
        }
    }

    #[test]
    fn a_singular_or_not_finite_matrix_has_no_factors() {
        assert!(Lu::factor(&[[1.0, 2.0], [2.0, 4.0]]).is_none());
        assert!(Lu::factor(&[[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
    }
}
