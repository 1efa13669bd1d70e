//! The formulas on problems with closed forms: a stiff Prothero–Robinson equation, a heavily
//! damped oscillator (the overdamped film's kind of stiffness), an oscillator's root, the
//! rescaling of the backward differences, and BDF6's region of stability.

use super::*;
use std::cell::Cell;

/// x″ + 2 β x′ + ω² x = 0 from x = 1 at rest, overdamped (β > ω): x = (r₂ e^{r₁t} − r₁
/// e^{r₂t}) / (r₂ − r₁), r₁,₂ = −β ± √(β² − ω²). The root function x − 1/2 reaches zero where
/// the closed form says.
struct Damped {
    beta: f64,
    omega: f64,
    calls: Cell<u64>,
}

impl Damped {
    fn rates(&self) -> (f64, f64) {
        let s = (self.beta * self.beta - self.omega * self.omega).sqrt();
        (-self.beta + s, -self.beta - s)
    }
    fn exact(&self, t: f64) -> [f64; 2] {
        let (r1, r2) = self.rates();
        let x = (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r2 - r1);
        let v = r1 * r2 * ((r1 * t).exp() - (r2 * t).exp()) / (r2 - r1);
        [x, v]
    }
}

impl Ode<2> for Damped {
    fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        self.calls.set(self.calls.get() + 1);
        dx[0] = x[1];
        dx[1] = -2.0 * self.beta * x[1] - self.omega * self.omega * x[0];
    }
    fn roots(&self, _t: f64, x: &[f64; 2], g: &mut [f64]) {
        if let Some(g0) = g.first_mut() {
            *g0 = x[0] - 0.5;
        }
    }
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, _x: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        crate::stepper::leading(
            j,
            [[0.0, -self.omega * self.omega], [1.0, -2.0 * self.beta]],
        );
        true
    }
}

/// Prothero and Robinson's y′ = λ (y − g) + g′ with g = sin t and λ = −10⁴: y = sin t from
/// y(0) = 0, whatever the stiffness.
struct ProtheroRobinson {
    lambda: f64,
}

impl Ode<1> for ProtheroRobinson {
    fn derivative(&self, t: f64, x: &[f64; 1], dx: &mut [f64; 1]) {
        dx[0] = self.lambda * (x[0] - t.sin()) + t.cos();
    }
    fn roots(&self, _t: f64, _x: &[f64; 1], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, _x: &[f64; 1], j: &mut [[f64; 1]]) -> bool {
        j[0][0] = self.lambda;
        true
    }
}

fn settings(rtol: f64, roots: usize) -> Settings {
    Settings {
        rtol,
        atol: rtol,
        max_steps: 1_000_000,
        roots,
        pause_after: usize::MAX,
    }
}

/// The largest error against `exact` over 1000 samples in [0, t_end] (from the dense output
/// between steps), and the run's counts.
fn worst_error<const N: usize>(
    ode: &impl Ode<N>,
    y0: [f64; N],
    exact: impl Fn(f64) -> [f64; N],
    rtol: f64,
    t_end: f64,
) -> (f64, Counts) {
    let times: Vec<f64> = (0..=1000).map(|i| t_end * f64::from(i) / 1000.0).collect();
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let (end, counts) = integrate(
        ode,
        &settings(rtol, 0),
        y0,
        0.0,
        t_end,
        &mut |upto, interp| {
            while next < times.len() && times[next] <= upto {
                let t = times[next];
                let (x, e) = (interp(t), exact(t));
                for n in 0..N {
                    worst = worst.max((x[n] - e[n]).abs());
                }
                next += 1;
            }
        },
    )
    .unwrap();
    assert_eq!(end, End::Reached);
    assert_eq!(next, times.len());
    (worst, counts)
}

/// On the stiff Prothero–Robinson equation the formulas keep their accuracy with steps far
/// beyond an explicit method's stability limit (|h λ| ≤ 6 would need 16 667 steps over 10 s),
/// and the error falls as the tolerance does.
#[test]
fn a_stiff_equation_takes_long_steps_to_the_tolerance() {
    let ode = ProtheroRobinson { lambda: -1e4 };
    let mut previous = f64::INFINITY;
    for rtol in [1e-4, 1e-6, 1e-8] {
        let (err, counts) = worst_error(&ode, [0.0], |t| [t.sin()], rtol, 10.0);
        assert!(err < 10.0 * rtol, "rtol {rtol}: error {err:e}, {counts:?}");
        assert!(
            err < previous,
            "rtol {rtol}: error {err:e} after {previous:e}"
        );
        assert!(counts.accepted < 3000, "rtol {rtol}: {counts:?}");
        previous = err;
    }
}

/// The heavily damped oscillator (β/ω = 30, the fast rate 3600 times the slow one) follows
/// its closed form to about the tolerance, with about one force evaluation a step.
#[test]
fn a_heavily_damped_oscillator_follows_its_closed_form() {
    let ode = Damped {
        beta: 3000.0,
        omega: 100.0,
        calls: Cell::new(0),
    };
    for rtol in [1e-6, 1e-9] {
        ode.calls.set(0);
        let (err, counts) = worst_error(&ode, [1.0, 0.0], |t| ode.exact(t), rtol, 2.0);
        assert!(err < 20.0 * rtol, "rtol {rtol}: error {err:e}, {counts:?}");
        let per_step = ode.calls.get() as f64 / counts.accepted as f64;
        assert!(
            per_step < 2.5,
            "rtol {rtol}: {per_step} evaluations a step, {counts:?}"
        );
    }
}

/// The run stops where x first reaches 1/2, at the closed form's time.
#[test]
fn the_root_is_where_the_closed_form_says() {
    let ode = Damped {
        beta: 3000.0,
        omega: 100.0,
        calls: Cell::new(0),
    };
    // x(t) = 1/2 on the slow branch: solve the closed form by bisection.
    let (mut lo, mut hi) = (0.0, 10.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if ode.exact(m)[0] > 0.5 {
            lo = m;
        } else {
            hi = m;
        }
    }
    let (end, _) = integrate(
        &ode,
        &settings(1e-10, 1),
        [1.0, 0.0],
        0.0,
        10.0,
        &mut |_, _| {},
    )
    .unwrap();
    let End::Root { time, index, state } = end else {
        panic!("no root: {end:?}");
    };
    assert_eq!(index, 0);
    assert!(
        (time - lo).abs() < 1e-6 * lo,
        "root at {time}, closed form {lo}"
    );
    assert!((state[0] - 0.5).abs() < 1e-9, "{state:?}");
}

/// Rescaling the differences of a polynomial of degree k for another step and back again
/// gives the differences back; and for a new step they are those of the polynomial at the
/// new spacing (here the quadratic p(t) = t², differences at t = 0 with steps h and 2h).
#[test]
fn rescaled_differences_are_those_of_the_new_step() {
    // Backward differences of p at 0, 0 − h, 0 − 2h with h = 1: ∇⁰ = 0, ∇¹ = p(0) − p(−1)
    // = −1, ∇² = p(0) − 2 p(−1) + p(−2) = 2.
    let mut d = [[0.0; 1]; ROWS];
    d[1][0] = -1.0;
    d[2][0] = 2.0;
    let mut twice = d;
    let unit = change_matrix(2, 1.0);
    rescale(&mut twice, 2, 2.0, &unit);
    // With h = 2: ∇¹ = p(0) − p(−2) = −4, ∇² = p(0) − 2 p(−2) + p(−4) = 8.
    assert!((twice[0][0]).abs() < 1e-14);
    assert!((twice[1][0] + 4.0).abs() < 1e-14, "{twice:?}");
    assert!((twice[2][0] - 8.0).abs() < 1e-14, "{twice:?}");
    rescale(&mut twice, 2, 0.5, &unit);
    for k in 0..3 {
        assert!((twice[k][0] - d[k][0]).abs() < 1e-14, "{twice:?}");
    }
}

/// The interpolant through the differences of a quadratic is that quadratic.
#[test]
fn the_interpolant_reproduces_a_quadratic() {
    // p(t) = t² with the step ending at t = 3, h = 0.5: ∇⁰ = 9, ∇¹ = 9 − 6.25, ∇² = 9 − 2·6.25
    // + 4.
    let mut d = [[0.0; 1]; ROWS];
    d[0][0] = 9.0;
    d[1][0] = 2.75;
    d[2][0] = 0.5;
    for tau in [2.0, 2.2, 2.5, 2.9, 3.0] {
        let y = interpolate(&d, 2, 3.0, 0.5, tau);
        assert!((y[0] - tau * tau).abs() < 1e-13, "{tau}: {y:?}");
    }
}

/// The largest modulus of the roots ζ of BDF6's characteristic polynomial at h λ = z,
/// Σ_{j=1..6} (1/j) (ζ − 1)^j ζ^{6−j} = z ζ⁶, from the eigenvalues of its companion matrix.
fn bdf6_amplification(z: nalgebra::Complex<f64>) -> f64 {
    use nalgebra::Complex;
    // Coefficients of ζ^0..ζ^6.
    let mut p = [Complex::new(0.0, 0.0); 7];
    for j in 1..=6 {
        // (ζ − 1)^j ζ^{6−j} / j, by the binomial theorem.
        let mut binomial = 1.0;
        for m in 0..=j {
            let sign = if (j - m) % 2 == 0 { 1.0 } else { -1.0 };
            p[m + 6 - j] += Complex::new(sign * binomial / order_f64(j), 0.0);
            binomial *= order_f64(j - m) / order_f64(m + 1);
        }
    }
    p[6] -= z;
    let companion = nalgebra::DMatrix::from_fn(6, 6, |r, c| {
        if c == 5 {
            -p[r] / p[6]
        } else if r == c + 1 {
            Complex::new(1.0, 0.0)
        } else {
            Complex::new(0.0, 0.0)
        }
    });
    // Schur::new has no iteration cap (nalgebra issues 611, 764, 1528): try_new with one.
    let (_, t) = nalgebra::Schur::try_new(companion, f64::EPSILON, 10_000)
        .expect("the companion matrix's Schur form within 10 000 iterations")
        .unpack();
    (0..6).map(|i| t[(i, i)].norm()).fold(0.0, f64::max)
}

#[test]
fn bdf6_is_stable_where_order_six_is_taken() {
    let ray = |degrees_off_axis: f64, r: f64| {
        let a = std::f64::consts::PI - degrees_off_axis.to_radians();
        bdf6_amplification(nalgebra::Complex::from_polar(r, a))
    };
    // The stiff decay at z = −1 is damped, and the polynomial is right: ζ = 1 at z = 0.
    assert!(ray(0.0, 1.0) < 1.0);
    assert!((ray(0.0, 0.0) - 1.0).abs() < 1e-9);
    // Within SIXTH_TAN's 17° of the negative real axis, at every |h λ| up to 10⁴.
    assert!((SIXTH_TAN - 17.0_f64.to_radians().tan()).abs() < 1e-4);
    for a in 0..=68 {
        for e in 0..=70 {
            let r = 10f64.powf(-3.0 + 0.1 * f64::from(e));
            let g = ray(0.25 * f64::from(a), r);
            assert!(
                g <= 1.0 + 1e-9,
                "|ζ| = {g} at {}°, r = {r}",
                0.25 * f64::from(a)
            );
        }
    }
    // At every angle of the left half-plane up to 0.72 > SIXTH_RADIUS.
    for a in 0..=90 {
        for i in 1..=72 {
            let r = 0.01 * f64::from(i);
            let g = ray(f64::from(a), r);
            assert!(g <= 1.0 + 1e-9, "|ζ| = {g} at {a}°, r = {r}");
        }
    }
    // And the bounds are near the region's edge: 20° off the axis and 70° off it leave it.
    assert!(ray(20.0, 1.6) > 1.0);
    assert!(ray(70.0, 0.75) > 1.0);
}

/// x″ + 2 β x′ + ω² x = 0, lightly damped, with the round-off of a force evaluated at an
/// absolute position X0 + x: a deterministic pseudo-random error of ε X0 ω² in x″, which
/// changes with every bit of the state, as round-off does.
struct Noisy {
    beta: f64,
    omega: f64,
    origin: f64,
}

impl Noisy {
    /// The closed form from (x0, 0): x = x0 e^{−βt} (cos ω_d t + β/ω_d sin ω_d t).
    fn exact(&self, x0: f64, t: f64) -> f64 {
        let wd = (self.omega * self.omega - self.beta * self.beta).sqrt();
        x0 * (-self.beta * t).exp() * ((wd * t).cos() + self.beta / wd * (wd * t).sin())
    }
}

impl Ode<2> for Noisy {
    fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        // A hash of the state's bits, mapped to [−1, 1].
        let bits = x[0].to_bits() ^ x[1].to_bits().rotate_left(29);
        let hashed = bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
        #[allow(clippy::cast_precision_loss, reason = "53 bits, exact in f64")]
        let unit = 2.0 * (hashed as f64) / (1u64 << 53) as f64 - 1.0;
        let round_off = f64::EPSILON * self.origin * self.omega * self.omega * unit;
        dx[0] = x[1];
        dx[1] = -2.0 * self.beta * x[1] - self.omega * self.omega * x[0] + round_off;
    }
    fn roots(&self, _t: f64, _x: &[f64; 2], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
    fn jacobian(&self, _t: f64, _x: &[f64; 2], j: &mut [[f64; 2]]) -> bool {
        let w2 = self.omega * self.omega;
        crate::stepper::leading(j, [[0.0, -w2], [1.0, -2.0 * self.beta]]);
        true
    }
}

/// A motion of femtometres held to an absolute tolerance of 1e-14 m (a film whose stroke is
/// at the tolerance's floor, as a proptest of the viscous films drew): the Newton corrections
/// are then the force's round-off, their rate is about one, and the iteration must still end.
/// It follows the closed form to the tolerance.
#[test]
fn a_motion_at_the_tolerance_floor_ends_despite_the_force_round_off() {
    let ode = Noisy {
        beta: 30.0,
        omega: 300.0,
        origin: 0.5,
    };
    let x0 = 1e-15;
    let s = Settings {
        rtol: 1e-9,
        atol: 1e-14,
        ..settings(1e-9, 0)
    };
    let mut worst: f64 = 0.0;
    let (end, counts) = integrate(&ode, &s, [x0, 0.0], 0.0, 0.1, &mut |upto, interp| {
        let x = interp(upto)[0];
        worst = worst.max((x - ode.exact(x0, upto)).abs());
    })
    .unwrap();
    assert_eq!(end, End::Reached);
    assert!(worst < 10.0 * s.atol, "error {worst:e}, {counts:?}");
    // The round-off is a good part of the tolerance over a step of 1e-4 s, so the step stays
    // near that and is often rejected: some 1900 steps over 0.1 s. A floor of 1e-3 of the
    // tolerance took 6900, none took the step to 1e-18 s and failed.
    assert!(counts.accepted < 4000, "{counts:?}");
}
