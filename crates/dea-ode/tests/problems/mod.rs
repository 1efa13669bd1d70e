//! Standard test problems with published reference solutions, shared by the crate's tests:
//! each an [`Ode`] with its Jacobian, its span, and its reference values.
//!
//! Sources:
//! - Van der Pol, Robertson, HIRES: the Test Set for IVP Solvers of Mazzia and Magherini
//!   (University of Bari, release 2.4, 2008), and Hairer and Wanner, *Solving ODEs II*;
//! - the Brusselator and the Arenstorf orbit: Hairer, Nørsett and Wanner, *Solving ODEs I*,
//!   Sect. II.0 and II.10 (the Brusselator's value at t = 20 to 30 digits from Mathematica's
//!   `BrusselatorODE` at working precision 32).

#![allow(dead_code, clippy::unreadable_literal, clippy::excessive_precision)]

use dea_ode::Ode;

/// A problem: the system, where it starts and ends, and the reference at the end.
pub struct Problem<const N: usize, S> {
    pub name: &'static str,
    pub system: S,
    pub start: [f64; N],
    pub t_end: f64,
    pub reference: [f64; N],
}

/// Copies the leading `j.len()` columns of `all`.
fn leading<const N: usize>(j: &mut [[f64; N]], all: &[[f64; N]; N]) -> bool {
    let k = j.len();
    j.copy_from_slice(&all[..k]);
    true
}

/// The largest error relative to max(|reference|, floor), over the components.
pub fn relative_error<const N: usize>(got: &[f64; N], reference: &[f64; N], floor: f64) -> f64 {
    got.iter()
        .zip(reference)
        .map(|(g, r)| (g - r).abs() / r.abs().max(floor))
        .fold(0.0, f64::max)
}

/// Van der Pol's oscillator in the Test Set's scaling, y1′ = y2, y2′ = ((1 − y1²) y2 − y1)/ε,
/// ε = 10⁻⁶ (μ = 1000 in the unscaled time), on [0, 2] from (2, 0).
pub struct VanDerPol;
impl Ode<2> for VanDerPol {
    fn derivative(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
    }
    fn roots(&self, _t: f64, _y: &[f64; 2], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, y: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        leading(
            j,
            &[
                [0.0, (-2.0 * y[0] * y[1] - 1.0) / 1e-6],
                [1.0, (1.0 - y[0] * y[0]) / 1e-6],
            ],
        )
    }
}
pub fn van_der_pol() -> Problem<2, VanDerPol> {
    Problem {
        name: "Van der Pol, μ = 1000",
        system: VanDerPol,
        start: [2.0, 0.0],
        t_end: 2.0,
        reference: [0.1706167732170483e1, -0.8928097010247975e0],
    }
}

/// Robertson's chemical kinetics.
pub struct Robertson;
impl Ode<3> for Robertson {
    fn derivative(&self, _t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
        dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        dy[2] = 3e7 * y[1] * y[1];
        dy[1] = -dy[0] - dy[2];
    }
    fn roots(&self, _t: f64, _y: &[f64; 3], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, y: &[f64; 3], j: &mut [[f64; 3]]) -> bool {
        leading(
            j,
            &[
                [-0.04, 0.04, 0.0],
                [1e4 * y[2], -1e4 * y[2] - 6e7 * y[1], 6e7 * y[1]],
                [1e4 * y[1], -1e4 * y[1], 0.0],
            ],
        )
    }
}
/// Robertson to t = 40 (Hairer and Wanner) and to t = 10¹¹ (the Test Set).
pub fn robertson_40() -> Problem<3, Robertson> {
    Problem {
        name: "Robertson, t = 40",
        system: Robertson,
        start: [1.0, 0.0, 0.0],
        t_end: 40.0,
        reference: [0.7158270687193e0, 0.9185534764529e-5, 0.2841637457699e0],
    }
}
pub fn robertson_1e11() -> Problem<3, Robertson> {
    Problem {
        name: "Robertson, t = 1e11",
        system: Robertson,
        start: [1.0, 0.0, 0.0],
        t_end: 1e11,
        reference: [
            0.2083340149701255e-7,
            0.8333360770334713e-13,
            0.9999999791665050e0,
        ],
    }
}

/// HIRES, the high irradiance response of plant physiology (eight reactions).
pub struct Hires;
impl Ode<8> for Hires {
    fn derivative(&self, _t: f64, y: &[f64; 8], dy: &mut [f64; 8]) {
        dy[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
        dy[1] = 1.71 * y[0] - 8.75 * y[1];
        dy[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
        dy[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
        dy[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6];
        dy[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
        dy[6] = 280.0 * y[5] * y[7] - 1.81 * y[6];
        dy[7] = -dy[6];
    }
    fn roots(&self, _t: f64, _y: &[f64; 8], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, y: &[f64; 8], j: &mut [[f64; 8]]) -> bool {
        // Column c holds ∂f/∂y_c.
        let mut a = [[0.0; 8]; 8];
        let mut set = |row: usize, col: usize, v: f64| a[col][row] = v;
        set(0, 0, -1.71);
        set(0, 1, 0.43);
        set(0, 2, 8.32);
        set(1, 0, 1.71);
        set(1, 1, -8.75);
        set(2, 2, -10.03);
        set(2, 3, 0.43);
        set(2, 4, 0.035);
        set(3, 1, 8.32);
        set(3, 2, 1.71);
        set(3, 3, -1.12);
        set(4, 4, -1.745);
        set(4, 5, 0.43);
        set(4, 6, 0.43);
        set(5, 3, 0.69);
        set(5, 4, 1.71);
        set(5, 5, -280.0 * y[7] - 0.43);
        set(5, 6, 0.69);
        set(5, 7, -280.0 * y[5]);
        set(6, 5, 280.0 * y[7]);
        set(6, 6, -1.81);
        set(6, 7, 280.0 * y[5]);
        set(7, 5, -280.0 * y[7]);
        set(7, 6, 1.81);
        set(7, 7, -280.0 * y[5]);
        leading(j, &a)
    }
}
pub fn hires() -> Problem<8, Hires> {
    Problem {
        name: "HIRES",
        system: Hires,
        start: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057],
        t_end: 321.8122,
        reference: [
            0.7371312573325668e-3,
            0.1442485726316185e-3,
            0.5888729740967575e-4,
            0.1175651343283149e-2,
            0.2386356198831331e-2,
            0.6238968252742796e-2,
            0.2849998395185769e-2,
            0.2850001604814231e-2,
        ],
    }
}

/// The Brusselator, y1′ = 1 + y1² y2 − 4 y1, y2′ = 3 y1 − y1² y2, on [0, 20] from (1.5, 3).
pub struct Brusselator;
impl Ode<2> for Brusselator {
    fn derivative(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        let q = y[0] * y[0] * y[1];
        dy[0] = 1.0 + q - 4.0 * y[0];
        dy[1] = 3.0 * y[0] - q;
    }
    fn roots(&self, _t: f64, _y: &[f64; 2], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, y: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        let (a, b) = (2.0 * y[0] * y[1], y[0] * y[0]);
        leading(j, &[[a - 4.0, 3.0 - a], [b, -b]])
    }
}
pub fn brusselator() -> Problem<2, Brusselator> {
    Problem {
        name: "Brusselator",
        system: Brusselator,
        start: [1.5, 3.0],
        t_end: 20.0,
        reference: [
            0.4986370712683478291402659846476,
            4.596780349452011024598321237263,
        ],
    }
}

/// The Arenstorf orbit of the restricted three-body problem: (x, y, x′, y′), closed after one
/// period, so the reference is the start.
pub struct Arenstorf;
const MU: f64 = 0.012277471;
impl Ode<4> for Arenstorf {
    fn derivative(&self, _t: f64, s: &[f64; 4], ds: &mut [f64; 4]) {
        let [x, y, vx, vy] = *s;
        let earth = ((x + MU).powi(2) + y * y).powf(1.5);
        let moon = ((x - 1.0 + MU).powi(2) + y * y).powf(1.5);
        ds[0] = vx;
        ds[1] = vy;
        ds[2] = x + 2.0 * vy - (1.0 - MU) * (x + MU) / earth - MU * (x - 1.0 + MU) / moon;
        ds[3] = y - 2.0 * vx - (1.0 - MU) * y / earth - MU * y / moon;
    }
    fn roots(&self, _t: f64, _s: &[f64; 4], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
}
pub fn arenstorf() -> Problem<4, Arenstorf> {
    let start = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
    Problem {
        name: "Arenstorf orbit",
        system: Arenstorf,
        start,
        t_end: 17.0652165601579625588917206249,
        reference: start,
    }
}
