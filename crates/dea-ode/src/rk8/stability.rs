//! The step held inside the pair's region of absolute stability.
//!
//! Where the solution has settled (a hold after its vibration has decayed, the slow creep of a
//! viscous film) the error estimate alone lets the step grow until h λ leaves the stability
//! region for the Jacobian's largest eigenvalue λ; there the step hunts, rejected about one
//! time in three, and the pooled error estimate lets errors through far above the tolerance
//! (a 100 s hold of the paper's design at 3 kV: 8.2e-11 m off at rtol 1e-8, against 2e-12 for
//! Tsit45). The pair's region reaches at least [`RADIUS`] along every ray of the left
//! half-plane (5.96 on the imaginary axis, 6.39 on the negative real axis: tested below), so a
//! step with h ρ ≤ 0.9 [`RADIUS`], ρ the Jacobian's spectral radius, is stable for every
//! eigenvalue with Re λ ≤ 0. ρ is worked out from the Jacobian where the step comes near that
//! cap or a step was rejected, at most every `REFRESH` accepted steps: where accuracy sets
//! the step (a forced vibration, a sweep) it costs one Jacobian in the whole run.

/// The smallest radius at which the pair's stability function |R(z)| first exceeds one, over
/// the rays z = r e^{iθ}, π/2 ≤ θ ≤ π (to within 0.005, below the true 5.96).
pub const RADIUS: f64 = 5.9;
/// The fraction of [`RADIUS`] that a step may use.
const SAFETY: f64 = 0.9;
/// The fewest accepted steps between two refreshes of ρ.
const REFRESH: usize = 16;

/// The largest |λ| over the eigenvalues of the matrix whose columns are `j`, or None where an
/// entry is not finite.
pub fn spectral_radius<const N: usize>(j: &[[f64; N]]) -> Option<f64> {
    largest(
        j,
        |half, disc, det| {
            if disc < 0.0 {
                det.sqrt()
            } else {
                half.abs() + disc.sqrt()
            }
        },
        |l| l.re.hypot(l.im),
    )
}

/// The largest |Re λ| over the eigenvalues of the matrix whose columns are `j` (the fastest
/// decay, the stiffness that an oscillation's imaginary part is not), or None where an entry
/// is not finite.
pub fn largest_decay_rate<const N: usize>(j: &[[f64; N]]) -> Option<f64> {
    largest(
        j,
        |half, disc, _| {
            if disc < 0.0 {
                half.abs()
            } else {
                half.abs() + disc.sqrt()
            }
        },
        |l| l.re.abs(),
    )
}

/// The largest |λ| over the eigenvalues of the matrix whose columns are `j` that lie outside
/// the sector |Im λ| ≤ `tan` (−Re λ) about the negative real axis (0 where all lie inside), or
/// None where an entry is not finite: what bounds the step of a formula that is stable
/// within that sector only near the origin (BDF6, [`crate::bdf`]).
pub fn outside_sector<const N: usize>(j: &[[f64; N]], tan: f64) -> Option<f64> {
    largest(
        j,
        |half, disc, det| {
            if disc < 0.0 {
                // half ± i √−disc, of modulus √det.
                if (-disc).sqrt() <= -tan * half {
                    0.0
                } else {
                    det.sqrt()
                }
            } else {
                // Real: only a positive one lies outside, the larger of the two.
                (half + disc.sqrt()).max(0.0)
            }
        },
        |l| {
            if l.im.abs() <= -tan * l.re {
                0.0
            } else {
                l.re.hypot(l.im)
            }
        },
    )
}

/// The largest `measure` over the eigenvalues of the leading k × k block of the matrix whose
/// leading k = `j.len()` columns are `j` (the block of [`crate::stepper::Ode::spectral_states`]):
/// for k = 2 `two` from the closed form of λ² − tr λ + det = 0 (given tr/2, (tr/2)² − det and
/// det), beyond two from faer's eigenvalues. faer's QR iteration has a cap and returns an
/// error where it does not converge (nalgebra's Schur form loops without one on some
/// matrices: a creep run that never returned); there the measure is bounded by
/// [`norm_bound`], which every measure here is at most, so that a step cap or a stiffness test
/// errs on the safe side. None where an entry or an eigenvalue is not finite.
fn largest<const N: usize>(
    j: &[[f64; N]],
    two: impl Fn(f64, f64, f64) -> f64,
    measure: impl Fn(&faer::complex::Complex<f64>) -> f64,
) -> Option<f64> {
    let k = j.len();
    debug_assert!(k <= N);
    if !j.iter().all(|c| c[..k].iter().all(|x| x.is_finite())) {
        return None;
    }
    if k == 2 {
        let (a, b, c, d) = (j[0][0], j[1][0], j[0][1], j[1][1]);
        let half = 0.5 * (a + d);
        let det = a * d - b * c;
        return Some(two(half, half * half - det, det));
    }
    let m = faer::Mat::<f64>::from_fn(k, k, |r, c| j[c][r]);
    match m.eigenvalues() {
        Ok(l) => l
            .iter()
            .map(measure)
            .try_fold(0.0_f64, |a, x| x.is_finite().then(|| a.max(x))),
        Err(_) => Some(norm_bound(j)),
    }
}

/// min(‖B‖₁, ‖B‖∞) of the leading k × k block B of the matrix whose leading k = `j.len()`
/// columns are `j`: a bound on every |λ| of B that needs no decomposition (each induced norm
/// bounds the spectral radius).
pub fn norm_bound<const N: usize>(j: &[[f64; N]]) -> f64 {
    let k = j.len();
    let one = j
        .iter()
        .map(|c| c[..k].iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let infinity = (0..k)
        .map(|r| j.iter().map(|c| c[r].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    one.min(infinity)
}

/// The cap on the step from the last ρ, and when to work it out again.
pub(crate) struct Cap {
    rho: Option<f64>,
    since: usize,
    available: bool,
}

impl Cap {
    pub(crate) fn new() -> Self {
        Cap {
            rho: None,
            since: 0,
            available: true,
        }
    }

    /// The step to take after an accepted one that proposes `h` (> 0) at (t, x); `rejected`
    /// says whether a step was rejected since the last accepted one. `jacobian` fills the
    /// columns of ∂f/∂x and returns false where the system has none.
    pub(crate) fn limit<const N: usize>(
        &mut self,
        h: f64,
        rejected: bool,
        states: usize,
        jacobian: impl FnOnce(&mut [[f64; N]]) -> bool,
    ) -> f64 {
        self.since += 1;
        let near = self
            .rho
            .is_none_or(|rho| rejected || h * rho > 0.5 * RADIUS);
        if self.available && near && (self.rho.is_none() || self.since >= REFRESH) {
            let mut j = crate::stepper::columns::<N>(states);
            self.available = jacobian(&mut j);
            if self.available {
                // A Jacobian that is not finite keeps the last ρ.
                if let Some(rho) = spectral_radius(&j) {
                    self.rho = Some(rho);
                }
                self.since = 0;
            }
        }
        match self.rho {
            Some(rho) if rho > 0.0 => h.min(SAFETY * RADIUS / rho),
            _ => h,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tableau::{A, B, STEP_STAGES};
    use super::*;
    use proptest::prelude::{Just, prop_oneof};

    /// |R(z)| of the pair's step for y′ = λ y, z = h λ = (re, im).
    fn amplification(re: f64, im: f64) -> f64 {
        let mul = |(a, b): (f64, f64), (c, d): (f64, f64)| (a * c - b * d, a * d + b * c);
        let z = (re, im);
        let mut y = [(0.0, 0.0); STEP_STAGES];
        let mut sum = (0.0, 0.0);
        for i in 0..STEP_STAGES {
            let mut s = (0.0, 0.0);
            for j in 0..i {
                s = (s.0 + A[i][j] * y[j].0, s.1 + A[i][j] * y[j].1);
            }
            let zs = mul(z, s);
            y[i] = (1.0 + zs.0, zs.1);
            sum = (sum.0 + B[i] * y[i].0, sum.1 + B[i] * y[i].1);
        }
        let r = mul(z, sum);
        (1.0 + r.0).hypot(r.1)
    }

    #[test]
    fn the_decay_rate_is_the_largest_real_part() {
        // Columns of [[0, 1], [−k, −c]]: underdamped (c² < 4k) decays at c/2 whatever k;
        // overdamped at c/2 + √(c²/4 − k).
        let jac = |k: f64, c: f64| [[0.0, -k], [1.0, -c]];
        let under = largest_decay_rate(&jac(9e4, 10.0)).unwrap();
        assert!((under - 5.0).abs() < 1e-12, "{under}");
        let over = largest_decay_rate(&jac(9e4, 5000.0)).unwrap();
        let exact = 2500.0 + (2500.0_f64 * 2500.0 - 9e4).sqrt();
        assert!(
            (over - exact).abs() < 1e-9 * exact,
            "{over} against {exact}"
        );
        // Beyond two states, by the Schur form: diag(−3, −1 ± 7i) decays at 3 at most.
        let three = [[-3.0, 0.0, 0.0], [0.0, -1.0, -7.0], [0.0, 7.0, -1.0]];
        let r = largest_decay_rate(&three).unwrap();
        assert!((r - 3.0).abs() < 1e-12, "{r}");
        assert!(largest_decay_rate(&[[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
    }

    #[test]
    fn eigenvalues_outside_the_sector_are_found() {
        let jac = |k: f64, c: f64| [[0.0, -k], [1.0, -c]];
        let tan = 0.3057;
        // Overdamped: both real and negative, inside.
        assert_eq!(outside_sector(&jac(9e4, 5000.0), tan), Some(0.0));
        // λ = −5 ± 299.96i, |λ| = 300: outside.
        let under = outside_sector(&jac(9e4, 10.0), tan).unwrap();
        assert!((under - 300.0).abs() < 1e-12, "{under}");
        // λ = −10 ± 2i: within 11.3° of the axis, inside; −10 ± 4i (21.8°) outside.
        assert_eq!(outside_sector(&jac(104.0, 20.0), tan), Some(0.0));
        let wide = outside_sector(&jac(116.0, 20.0), tan).unwrap();
        assert!((wide - 116.0_f64.sqrt()).abs() < 1e-12, "{wide}");
        // λ = ±3: the growing one is outside.
        let saddle = outside_sector(&jac(-9.0, 0.0), tan).unwrap();
        assert!((saddle - 3.0).abs() < 1e-12, "{saddle}");
        // Beyond two states, by the Schur form: diag(−3, −1 ± 7i), |−1 + 7i| = √50.
        let three = [[-3.0, 0.0, 0.0], [0.0, -1.0, -7.0], [0.0, 7.0, -1.0]];
        let r = outside_sector(&three, tan).unwrap();
        assert!((r - 50.0_f64.sqrt()).abs() < 1e-12, "{r}");
        assert!(outside_sector(&[[f64::NAN, 0.0], [0.0, 1.0]], tan).is_none());
    }

    #[test]
    fn the_region_holds_the_left_half_disc_of_the_radius() {
        for a in 0..=360 {
            let theta = std::f64::consts::FRAC_PI_2 * (1.0 + f64::from(a) / 360.0);
            for r in 1..=590 {
                let r = RADIUS * f64::from(r) / 590.0;
                let g = amplification(r * theta.cos(), r * theta.sin());
                assert!(g <= 1.0 + 1e-12, "|R| = {g} at r = {r}, θ = {theta}");
            }
        }
        // And the radius is near the edge: the imaginary axis leaves the region by 6.0.
        assert!(amplification(0.0, 6.0) > 1.0);
        assert!(amplification(-6.5, 0.0) > 1.0);
    }

    #[test]
    fn the_spectral_radius_of_known_matrices() {
        // x″ = −ω² x − 2γ x′: λ = −γ ± i√(ω² − γ²), |λ| = ω.
        let (w, g) = (150.0, 6.0);
        let j = [[0.0, -w * w], [1.0, -2.0 * g]];
        assert!((spectral_radius(&j).unwrap() / w - 1.0).abs() < 1e-14);
        // Overdamped: λ = −γ ± √(γ² − ω²), the larger |λ| is γ + √(γ² − ω²).
        let (w, g) = (3.0, 5.0);
        let j = [[0.0, -w * w], [1.0, -2.0 * g]];
        assert!((spectral_radius(&j).unwrap() - 9.0).abs() < 1e-12);
        // A rotation block beside a fast decay, by the general path.
        let mut j = [[0.0; 4]; 4];
        j[0][1] = -2.0;
        j[1][0] = 2.0;
        j[2][2] = -40.0;
        j[3][3] = -0.5;
        j[3][2] = 7.0;
        assert!((spectral_radius(&j).unwrap() - 40.0).abs() < 1e-10);
        j[1][1] = f64::NAN;
        assert_eq!(spectral_radius(&j), None);
    }

    // Below the cap the proposed step passes unchanged, bit for bit.
    #[allow(clippy::float_cmp)]
    #[test]
    fn the_cap_works_rho_out_only_near_it() {
        let mut cap = Cap::new();
        let calls = std::cell::Cell::new(0);
        let jac = |j: &mut [[f64; 2]]| {
            calls.set(calls.get() + 1);
            crate::stepper::leading(j, [[0.0, -1e4], [1.0, 0.0]]); // ρ = 100
            true
        };
        // The first accepted step works ρ out; far below the cap, no more.
        assert_eq!(cap.limit(1e-4, false, 2, jac), 1e-4);
        for _ in 0..100 {
            assert_eq!(cap.limit(1e-4, false, 2, jac), 1e-4);
        }
        assert_eq!(calls.get(), 1);
        // A proposal above the cap is cut to it; near it, ρ is refreshed every REFRESH steps.
        let limit = SAFETY * RADIUS / 100.0;
        for _ in 0..(3 * REFRESH) {
            assert!((cap.limit(1.0, false, 2, jac) - limit).abs() < 1e-15);
        }
        assert_eq!(calls.get(), 4);
        // A system without a Jacobian is never capped, and never asked again.
        let mut none = Cap::new();
        let mut asked = 0;
        for _ in 0..50 {
            let h = none.limit::<2>(1.0, true, 2, |_| {
                asked += 1;
                false
            });
            assert_eq!(h, 1.0);
        }
        assert_eq!(asked, 1);
    }

    /// The three folds on `j` (of 6 states, its leading `k` columns) on a thread of their
    /// own, with the answer or None where they took longer than `bound`.
    fn folds_within(j: Vec<[f64; 6]>, bound: std::time::Duration) -> Option<[Option<f64>; 3]> {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let folds = [
                spectral_radius(&j),
                largest_decay_rate(&j),
                outside_sector(&j, 0.3),
            ];
            let _ = tx.send(folds);
        });
        rx.recv_timeout(bound).ok()
    }

    /// A matrix of a kind that stalls a QR iteration without a cap: 0 any, 1 zero, 2 rank
    /// one, 3 a nilpotent shift nudged by `eps` in its corner (its eigenvalues eps^(1/k) on a
    /// circle), 4 a permutation (every eigenvalue on the unit circle), 5 a rotation by π/2
    /// scaled by `scale`, repeated on the diagonal (each eigenvalue twice, defective pairs).
    fn kind_of(kind: u8, k: usize, e: &[f64], eps: f64, scale: f64) -> Vec<[f64; 6]> {
        let mut j = vec![[0.0; 6]; k];
        for c in 0..k {
            for r in 0..k {
                j[c][r] = match kind {
                    0 => scale * e[6 * c + r],
                    2 => scale * e[r] * e[6 + c],
                    3 if r == c + 1 => 1.0,
                    3 if r == 0 && c == k - 1 => eps,
                    4 if r == (c + 1) % k => 1.0,
                    5 if r / 2 == c / 2 && r != c && r < k - k % 2 => {
                        if r > c {
                            scale
                        } else {
                            -scale
                        }
                    }
                    _ => 0.0,
                };
            }
        }
        j
    }

    proptest::proptest! {
        // Every fold ends, on random, zero, degenerate and defective matrices, with a value
        // that the norm bound holds (or None for an entry that is not finite). The time bound
        // is for a hang (a creep run whose step cap never returned), not for speed.
        #[test]
        fn the_folds_end_on_any_matrix(
            kind in 0_u8..6,
            k in 2_usize..=6,
            e in proptest::collection::vec(-1.0_f64..1.0, 36),
            eps in prop_oneof![Just(0.0), 1e-300_f64..1e-12, 1e-12_f64..1.0],
            scale in prop_oneof![Just(1.0), 1e-12_f64..1e12],
        ) {
            let j = kind_of(kind, k, &e, eps, scale);
            let bound = norm_bound(&j);
            let folds = folds_within(j, std::time::Duration::from_secs(20));
            proptest::prop_assert!(folds.is_some(), "no answer within 20 s");
            for fold in folds.unwrap() {
                let v = fold.expect("finite entries give a value");
                proptest::prop_assert!(v >= 0.0 && v <= bound * (1.0 + 1e-9) + 1e-300, "{v} above {bound}");
            }
            if kind == 1 {
                proptest::prop_assert_eq!(spectral_radius(&kind_of(1, k, &e, eps, scale)), Some(0.0));
            }
        }
    }

    // Sums of small integers, exact.
    #[allow(clippy::float_cmp)]
    #[test]
    fn the_fallback_bound_holds_the_spectrum() {
        // diag(−3, −1 ± 7i): ‖·‖₁ = ‖·‖∞ = 8 ≥ |−1 ± 7i| = 7.07.
        let three = [[-3.0, 0.0, 0.0], [0.0, -1.0, -7.0], [0.0, 7.0, -1.0]];
        assert_eq!(norm_bound(&three), 8.0);
        // Only the leading block counts: a huge entry outside it is not seen.
        let mut j = [[0.0; 3]; 2];
        j[0][2] = 1e300;
        j[0][0] = -2.0;
        j[1][1] = -5.0;
        assert_eq!(norm_bound(&j), 5.0);
        assert!((spectral_radius(&j).unwrap() - 5.0).abs() < 1e-15);
    }
}
