//! Floquet multipliers: the eigenvalues of a 2×2 monodromy matrix, which decide the stability
//! of a periodic orbit (both inside the unit circle: stable), and whose product is
//! exp(−ζT/M) for the actuator (Liouville).

use serde::{Deserialize, Serialize};

/// A Floquet multiplier, an eigenvalue of the monodromy matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |μ|.
    #[must_use]
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// The eigenvalues of a real 2×2 matrix (row-major), the root of larger magnitude first.
///
/// # Example
/// ```
/// use dea_analysis::floquet::multipliers;
/// // A rotation by 90° scaled by 1/2: multipliers ±i/2.
/// let m = multipliers([[0.0, -0.5], [0.5, 0.0]]);
/// assert_eq!((m[0].re, m[0].im.abs()), (0.0, 0.5));
/// assert!(m.iter().all(|x| x.modulus() < 1.0));
/// ```
#[must_use]
pub fn multipliers(m: [[f64; 2]; 2]) -> [Multiplier; 2] {
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = 0.25 * tr * tr - det;
    if disc >= 0.0 {
        let s = disc.sqrt();
        // The root of larger magnitude first, the other from the product, for accuracy.
        let big = 0.5 * tr + s.copysign(tr);
        let small = if big == 0.0 { 0.0 } else { det / big };
        [
            Multiplier { re: big, im: 0.0 },
            Multiplier { re: small, im: 0.0 },
        ]
    } else {
        let s = (-disc).sqrt();
        [
            Multiplier {
                re: 0.5 * tr,
                im: s,
            },
            Multiplier {
                re: 0.5 * tr,
                im: -s,
            },
        ]
    }
}

/// Whether every multiplier lies strictly inside the unit circle.
///
/// # Example
/// ```
/// use dea_analysis::floquet::{is_stable, multipliers};
/// assert!(is_stable(&multipliers([[0.5, 0.0], [0.0, -0.9]])));
/// assert!(!is_stable(&multipliers([[1.0, 0.0], [0.0, 0.5]])));
/// ```
#[must_use]
pub fn is_stable(multipliers: &[Multiplier; 2]) -> bool {
    multipliers.iter().all(|m| m.modulus() < 1.0)
}
